"""The optimiser against an exhaustive grid of the sweep machinery over motors (issue 14's done-when, reduced).

Both run the same physics through the same runner, so on a design both visit they agree bit for bit; on a
small discrete space the optimiser must find the grid's optimum within the stated budget, and on a
continuous tail length it must do at least as well as a 1 cm grid.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest
import yaml

from tailright.optimize import study as st
from tailright.optimize.spec import parse_optimize_spec
from tailright.sweep.run import run_sweep
from tailright.sweep.spec import parse_spec

SURFACES = ["wood", "tile"]
MOTORS = ["pololu-hp-30", "pololu-hp-6v-100", "pololu-hp-6v-150", "pololu-lp-6v-50"]


def grid_best(tmp_path: Path, lengths: dict) -> tuple[pd.DataFrame, pd.Series]:
    """Every design of the grid (a sweep over surface x motor x tail.length) and the best feasible one."""
    sweep = parse_spec(
        {
            "model": "terrestrial",
            "options": {"flight": "physical"},
            "axes": {"surface": SURFACES, "motor": MOTORS, "tail.length": lengths},
        }
    )
    out = tmp_path / "grid.parquet"
    run_sweep(sweep, out, jobs=1)
    frame = pd.read_parquet(out)
    frame["ok"] = (frame["status"] == "ok") & (frame["outcome"] == "righted")
    designs = (
        frame.groupby(["motor", "tail_length_cm"]).agg(ok=("ok", "all"), worst=("settle_time_ms", "max")).reset_index()
    )
    feasible = designs[designs["ok"]]
    return designs, feasible.loc[feasible["worst"].idxmin()]


def optimise(tmp_path: Path, length: str, trials: int) -> pd.DataFrame:
    text = (
        f"surfaces: {SURFACES}\nvariables:\n  tail.length: {length}\n  motor: {{choice: {MOTORS}}}\n"
        f"objectives: [{{minimize: worst.settle_time_ms}}]\nconstraints: [righted_all]\ntrials: {trials}\nseed: 1\n"
    )
    spec = parse_optimize_spec(yaml.safe_load(text), source="spec.yaml", text=text)
    info = st.prepare_study(spec, f"sqlite:///{tmp_path / 'opt.db'}", "grid", resume=False, force=False, join=False)
    st.run_study(spec, info, trials)
    return pd.DataFrame(st.trial_rows(spec, st.load_study(spec, info)))


@pytest.mark.slow
def test_optimiser_finds_the_grid_optimum_of_a_small_discrete_space(tmp_path: Path):
    designs, best = grid_best(tmp_path, {"from": "6 cm", "to": "12 cm", "num": 4})
    assert len(designs) == 16
    trials = optimise(tmp_path, "{from: 6 cm, to: 12 cm, step: 2 cm}", trials=24)  # budget 1.5 x the grid
    found = trials[trials["feasible"]].sort_values("worst_settle_time_ms").iloc[0]
    assert (found["motor"], found["tail_length_cm"]) == (best["motor"], best["tail_length_cm"])
    assert found["worst_settle_time_ms"] == best["worst"]
    # every design the optimiser evaluated has the grid's value, bit for bit
    merged = trials.merge(designs, on=["motor", "tail_length_cm"])
    assert len(merged) == len(trials)
    righted = merged[merged["ok"]]
    assert (righted["worst_settle_time_ms"] == righted["worst"]).all()
    assert (merged["feasible"] == merged["ok"]).all()


@pytest.mark.slow
def test_optimiser_on_a_continuous_tail_length_is_within_the_grid_resolution_of_a_1_cm_grid(tmp_path: Path):
    designs, best = grid_best(tmp_path, {"from": "5 cm", "to": "15 cm", "num": 11})
    assert len(designs) == 44
    trials = optimise(tmp_path, "{from: 5 cm, to: 15 cm}", trials=44)  # the grid's number of designs
    found = trials[trials["feasible"]].sort_values("worst_settle_time_ms").iloc[0]
    # what the grid resolution allows: how much the objective moves from the grid's best to a neighbour 1 cm away
    same = designs[(designs["motor"] == best["motor"]) & designs["ok"]]
    near = same[(same["tail_length_cm"] - best["tail_length_cm"]).abs().between(0.5, 1.5)]
    resolution = float((near["worst"] - best["worst"]).abs().max())
    assert found["worst_settle_time_ms"] <= best["worst"] + resolution, (found.to_dict(), best.to_dict(), resolution)
    assert found["motor"] == best["motor"]
