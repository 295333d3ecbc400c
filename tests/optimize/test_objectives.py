"""A design is evaluated as the sweep's points (design, surface): the same rows as ``tailright sweep``."""

from __future__ import annotations

import pytest
import yaml

from tailright.optimize.objectives import UNDEFINED_OBJECTIVES, evaluate_design
from tailright.optimize.spec import parse_optimize_spec
from tailright.sweep.run import chunk_rows
from tailright.sweep.spec import parse_spec

SURFACES = ["wood", "loose-rocks"]


def spec(extra: str = ""):
    text = (
        "surfaces: [wood, loose-rocks]\n"
        "variables:\n  tail.length: {from: 5 cm, to: 15 cm}\n  motor: {choice: [pololu-hp-30, pololu-hp-6v-150]}\n"
        "objectives: [{minimize: worst.settle_time_ms}, {minimize: added_mass_g}]\n"
        "constraints: [righted_all, {mass_budget: 12 g}, {quasi_static_margin: 1.5}]\n" + extra
    )
    return parse_optimize_spec(yaml.safe_load(text), source="spec.yaml")


@pytest.fixture(scope="module")
def opt():
    return spec()


def sweep_rows(tail_cm: float, motor: str):
    """What ``tailright sweep`` computes for the same points (a sweep spec written by hand; optimize runs the
    rough surfaces on their mean plane unless its spec sets a terrain seed: ``surface.roughness: 0 m``)."""
    sweep = parse_spec({
        "model": "terrestrial", "options": {"flight": "physical"}, "set": {"surface.roughness": "0 m"},
        "axes": {"surface": SURFACES, "motor": [motor], "tail.length": [f"{tail_cm} cm"]},
    })
    return chunk_rows(sweep.resolver, sweep.batch(0, sweep.count))


def test_rows_are_the_sweep_rows_of_the_same_points(opt):
    evaluation = evaluate_design(opt, {"tail.length": 0.09, "motor": "pololu-hp-30"})
    reference = sweep_rows(9.0, "pololu-hp-30")
    keys = ("outcome", "righting_time_ms", "settle_time_ms", "motor_work_J", "events")
    for ours, theirs in zip(evaluation.rows, reference, strict=True):
        assert ours["surface"] == theirs["surface"]
        assert {k: ours[k] for k in keys} == {k: theirs[k] for k in keys}


def test_metrics_aggregate_the_surfaces(opt):
    evaluation = evaluate_design(opt, {"tail.length": 0.09, "motor": "pololu-hp-30"})
    settle = [row["settle_time_ms"] for row in evaluation.rows]
    assert all(row["outcome"] == "righted" for row in evaluation.rows)
    m = evaluation.metrics
    assert m["worst.settle_time_ms"] == max(settle)
    assert m["mean.settle_time_ms"] == pytest.approx(sum(settle) / 2)
    assert m["added_mass_g"] == pytest.approx(0.8 + 10.0)  # carbon-9cm tail 0.8 g + the 10 g motor
    assert m["righted_surfaces"] == 2
    # the paper's motor: 29.5 mN*m over the rocks' quasi-static 20.4 mN*m (README motor sizing): margin 1.44
    assert m["quasi_static_margin"] == pytest.approx(1.44, abs=0.01)
    v = evaluation.violations
    assert v["righted_all"] == 0 and v["mass_budget"] == pytest.approx(10.8 - 12.0)
    assert v["quasi_static_margin"] == pytest.approx(1.5 - m["quasi_static_margin"])
    assert v[UNDEFINED_OBJECTIVES] == 0
    assert not evaluation.feasible  # margin below 1.5
    assert evaluation.objective_values(opt) == [max(settle), pytest.approx(10.8)]


def test_a_design_that_does_not_right_everywhere_has_no_worst_time_and_is_infeasible(opt):
    evaluation = evaluate_design(opt, {"tail.length": 0.05, "motor": "pololu-hp-30"})
    outcomes = [row["outcome"] for row in evaluation.rows]
    assert outcomes.count("righted") < 2, outcomes  # the 5 cm tail falls back on wood (README, issue 11)
    assert evaluation.metrics["worst.settle_time_ms"] is None
    assert evaluation.violations["righted_all"] >= 1 and evaluation.violations[UNDEFINED_OBJECTIVES] == 1
    assert evaluation.objective_values(opt)[0] == float("inf")
    row = evaluation.row
    assert row["feasible"] is False and row["outcome_wood"] in ("fell_back", "over_rotated", "stalled")
