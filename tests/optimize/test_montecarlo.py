"""Monte-Carlo designs (an ``uncertain:`` block): a design's success probability is the Monte-Carlo sweep's
summary of the same points, a probability constraint marks the unlikely designs infeasible, and a seeded
study on one worker is reproducible."""

from __future__ import annotations

from pathlib import Path

import pyarrow.parquet as pq
import pytest
import yaml

from tailright.optimize import study as st
from tailright.optimize.objectives import evaluate_design
from tailright.optimize.spec import parse_optimize_spec
from tailright.sweep.montecarlo import summary_path
from tailright.sweep.run import run_sweep
from tailright.sweep.spec import parse_spec

SURFACES = ["wood", "fixed-rocks"]
UNCERTAIN = {
    "surface.mu_tail": {"dist": "normal", "mean": 1.2, "std": 0.12},
    "surface.mu_body": {"dist": "uniform", "low": 0.3, "high": 0.4},
}


def mc_spec(constraints: str = "", trials: int = 4, samples: int = 8):
    text = (
        f"surfaces: {SURFACES}\n"
        "variables:\n  tail.length: {from: 5 cm, to: 15 cm}\n  motor: {choice: [pololu-hp-30, pololu-hp-6v-150]}\n"
        "objectives: [{maximize: worst.success_ci_low}, {minimize: added_mass_g}]\n"
        f"{constraints}"
        f"uncertain: {UNCERTAIN}\nsamples: {samples}\nuncertain_seed: 7\ntrials: {trials}\nseed: 3\n"
    )
    return parse_optimize_spec(yaml.safe_load(text), source="spec.yaml", text=text)


def sweep_summary(tmp_path: Path, tail_m: float, motor: str, samples: int = 8) -> dict[str, dict]:
    """The Monte-Carlo sweep of the same design, written by hand and run by ``tailright sweep``'s runner:
    its summary table, by surface."""
    sweep = parse_spec(
        {
            "model": "terrestrial",
            "options": {"flight": "physical"},
            "axes": {"surface": SURFACES, "tail.length": [f"{tail_m!r} m"], "motor": [motor]},
            "uncertain": UNCERTAIN,
            "samples": samples,
            "seed": 7,
        }
    )
    out = tmp_path / "mc.parquet"
    run_sweep(sweep, out, jobs=1)
    summary = pq.read_table(summary_path(out)).to_pylist()
    trials = pq.read_table(out).to_pylist()
    return {row["surface"]: row for row in summary}, trials


@pytest.mark.parametrize(("tail_m", "motor"), [(0.06, "pololu-hp-6v-150"), (0.09, "pololu-hp-30")])
def test_success_probability_is_the_monte_carlo_sweep_summary_of_the_design(tmp_path: Path, tail_m, motor):
    spec = mc_spec()
    evaluation = evaluate_design(spec, {"tail.length": tail_m, "motor": motor})
    summary, trials = sweep_summary(tmp_path, tail_m, motor)
    row, m = evaluation.row, evaluation.metrics
    for surface in SURFACES:
        column = surface.replace("-", "_")
        assert row[f"success_probability_{column}"] == summary[surface]["success_probability"]
        assert row[f"success_ci_low_{column}"] == summary[surface]["success_ci_low"]
        assert row[f"settle_time_ms_{column}"] == pytest.approx(summary[surface]["settle_time_ms_mean"], nan_ok=True)
    assert m["worst.success_probability"] == min(s["success_probability"] for s in summary.values())
    assert m["mean.success_probability"] == pytest.approx(sum(s["success_probability"] for s in summary.values()) / 2)
    assert m["worst.success_ci_low"] == min(s["success_ci_low"] for s in summary.values())
    # the very same trials: the sweep's point ids and draws (common random numbers)
    assert [r["point_id"] for r in evaluation.rows] == [r["point_id"] for r in trials]
    assert [r["mu_tail"] for r in evaluation.rows] == [r["mu_tail"] for r in trials]


def test_every_design_gets_the_same_draws():
    spec = mc_spec()
    a = evaluate_design(spec, {"tail.length": 0.06, "motor": "pololu-hp-30"}).rows
    b = evaluate_design(spec, {"tail.length": 0.12, "motor": "pololu-hp-6v-150"}, index=5).rows
    for path in ("mu_tail", "mu_body", "terrain_seed"):
        assert [r[path] for r in a] == [r[path] for r in b]
    assert len(a) == 2 * 8 and {r["surface"] for r in a} == set(SURFACES)


def test_a_probability_constraint_marks_unlikely_designs_infeasible():
    spec = mc_spec("constraints: [{success_probability: 0.99}, {worst.success_ci_low: {min: 0.05}}, righted_all]\n")
    evaluations = [
        evaluate_design(spec, {"tail.length": length, "motor": "pololu-hp-30"}) for length in (0.05, 0.09, 0.14)
    ]
    for e in evaluations:
        worst = e.metrics["worst.success_probability"]
        assert e.violations["success_probability"] == pytest.approx(0.99 - worst)
        assert e.violations["worst.success_ci_low.min"] == pytest.approx(0.05 - e.metrics["worst.success_ci_low"])
        failed = sum(r["outcome"] != "righted" or r["status"] != "ok" for r in e.rows)
        assert e.violations["righted_all"] == failed  # every trial on every surface must right
        assert e.metrics["righted_surfaces"] == sum(
            all(r["outcome"] == "righted" for r in e.rows if r["surface"] == s) for s in SURFACES
        )
        assert e.feasible == (worst >= 0.99 and e.metrics["worst.success_ci_low"] >= 0.05 and failed == 0)
        assert e.row["feasible"] == e.feasible
    assert {e.feasible for e in evaluations} == {True, False}, [
        e.metrics["worst.success_probability"] for e in evaluations
    ]


def test_a_seeded_monte_carlo_study_on_one_worker_is_reproducible(tmp_path: Path):
    spec = mc_spec(trials=4, samples=4)
    tables = []
    for name in ("a", "b"):
        info = st.prepare_study(spec, f"sqlite:///{tmp_path / name}.db", "s", resume=False, force=False, join=False)
        st.run_study(spec, info, spec.trials, jobs=1, poll=0.1)
        rows = st.trial_rows(spec, st.load_study(spec, info))
        tables.append([{k: v for k, v in r.items() if k not in ("worker", "started_at", "duration_s")} for r in rows])
    assert tables[0] == tables[1] and len(tables[0]) == 4
    assert all(r["state"] == "complete" and r["worst_success_probability"] is not None for r in tables[0])


def test_without_the_block_the_success_outputs_name_it():
    text = "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{maximize: worst.success_probability}]\n"
    with pytest.raises(Exception, match="add an uncertain: block with samples: and uncertain_seed:"):
        parse_optimize_spec(yaml.safe_load(text), source="spec.yaml")
