"""``tailright motor-size`` through the real command line."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest

from .helpers import run_cli as run

COLUMNS = (
    "motor", "voltage_V", "gear_ratio", "stall_torque_mNm", "no_load_speed_rad_s", "required_torque_mNm", "margin",
    "feasible", "reason", "worst_righting_time_ms", "mean_righting_time_ms", "peak_power_W", "mass_g", "rank",
)  # fmt: skip


@pytest.fixture(scope="module")
def full(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict, Path]:
    out = tmp_path_factory.mktemp("motor-size") / "motors.parquet"
    # the paper's rule, whose ranking these tests pin down (the physical default: test_physical_cli.py)
    proc = run(
        "motor-size",
        "--robot",
        "velociroach",
        "--flight",
        "paper",
        "--gear-ratios",
        "5:300",
        "--out",
        str(out),
        "--json",
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout), out


def test_json_lists_every_catalog_motor_with_the_documented_columns(full) -> None:
    data, _ = full
    assert len(data["motors"]) == 23 and len(data["family"]["motors"]) == 40
    for row in data["motors"] + data["family"]["motors"]:
        for column in COLUMNS:
            assert column in row, column
    paper = next(r for r in data["motors"] if r["motor"] == "pololu-hp-30")
    assert paper["voltage_V"] == 3.7 and paper["stall_torque_mNm"] == pytest.approx(29.5)
    assert paper["peak_power_W"] == pytest.approx(0.57, abs=0.005), "Table III: 0.57 W"
    assert abs(paper["worst_righting_time_ms"] - 234.8) < 1
    # At the default safety factor 1.5 the rocks (mu_tail 1.2, 20.4 mN·m) need 30.6 mN·m: 29.5 falls 4 % short,
    # so the paper's motor is feasible (issue 4) but flagged and ranked after the motors that meet 1.5.
    assert paper["feasible"] is True and paper["meets_safety_factor"] is False and paper["rank"] == 4
    assert paper["warning"].startswith("margin 1.44 < safety factor 1.5 on ")


def test_ranking_order(full) -> None:
    data, _ = full
    feasible = [r for r in data["motors"] if r["feasible"]]
    assert [r["rank"] for r in feasible] == list(range(1, len(feasible) + 1))
    keys = [(not r["meets_safety_factor"], r["worst_righting_time_ms"], r["mass_g"]) for r in feasible]
    assert keys == sorted(keys)
    assert data["best"] == feasible[0]["motor"] == "pololu-hp-6v-30"
    assert all(r["rank"] is None for r in data["motors"] if not r["feasible"])


def test_weak_motor_infeasible_with_reason(full) -> None:
    data, _ = full
    weak = next(r for r in data["motors"] if r["motor"] == "pololu-hp-6v-5")
    assert weak["feasible"] is False and "stalled (too little torque)" in weak["reason"]
    assert weak["margin"] < 1 and weak["worst_righting_time_ms"] is None


def test_family_stalls_low_and_lifts_off_high_with_a_best_ratio(full) -> None:
    data, _ = full
    family = data["family"]
    assert family["line"] == "pololu-micro-metal-hp-6v" and family["base_motor"] == "pololu-hp-6v-30"
    ratios = [r["gear_ratio"] for r in family["motors"]]
    assert ratios[0] == 5 and ratios[-1] == 300 and ratios == sorted(ratios)
    assert family["motors"][0]["outcome"] == "stalled"
    assert family["motors"][-1]["outcome"] == "lifted_without_rotation"
    trend = family["trend"]
    assert trend["stalls_up_to"] < family["best_gear_ratio"] < trend["lifts_from"]
    assert family["best"]["rank"] == 1 and family["best"]["feasible"]


def test_parquet_table_is_readable_by_pandas(full) -> None:
    _, out = full
    frame = pd.read_parquet(out)
    assert len(frame) == 63 and set(COLUMNS) <= set(frame.columns)
    assert frame["feasible"].dtype == bool and str(frame["rank"].dtype) in ("Int64", "float64", "int64")
    assert sorted(frame["group"].unique()) == ["catalog", "family"]
    meta = json.loads(pq.read_schema(out).metadata[b"tailright"])
    assert meta["command"] == "motor-size" and meta["options"]["safety_factor"] == 1.5
    assert not list(out.parent.glob(".*.tmp")), "atomic write leaves no temporary file"


def test_voltage_safety_factor_surfaces_and_limits() -> None:
    proc = run(
        "motor-size", "-s", "wood", "-s", "tile", "--voltage", "3.7V", "--safety-factor", "1.4",
        "--max-stall-current", "0.5A", "--json",
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert [s["surface"] for s in data["surfaces"]] == ["wood", "tile"]
    assert all(r["voltage_V"] == pytest.approx(3.7) for r in data["motors"])
    for row in data["motors"]:
        if row["feasible"]:
            assert row["stall_current_A"] is not None and row["stall_current_A"] <= 0.5
    paper = next(r for r in data["motors"] if r["motor"] == "pololu-hp-30")
    assert "stall current unknown" in paper["reason"]
    hp = next(r for r in data["motors"] if r["motor"] == "pololu-hp-6v-30")
    assert "stall current 0.925 A > 0.5 A" in hp["reason"], "1.5 A at 6 V scales to 0.925 A at 3.7 V"


def test_paper_motor_feasible_at_safety_factor_1_4_and_its_rank() -> None:
    proc = run("motor-size", "--safety-factor", "1.4", "--flight", "paper", "--json")
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    paper = next(r for r in data["motors"] if r["motor"] == "pololu-hp-30")
    assert paper["feasible"] and paper["rank"] == 2, paper
    assert data["best"] == "pololu-hp-6v-30"


@pytest.mark.parametrize(
    ("args", "start"),
    [
        (("--gear-ratios", "300:5"), "error: --gear-ratios:"),
        (("--gear-ratios", "5-300"), "error: --gear-ratios:"),
        (("--voltage", "3.7"), "error: --voltage:"),
        (("--max-mass", "-1g"), "error: --max-mass:"),
        (("--gear-ratios", "5:300", "--line", "nope"), "error: --line:"),
        (("--set", "motor.stall_torque=20mN*m"), "error: --set:"),
        (("--out", "motors.txt"), "error: --out:"),  # (.parquet, .csv and .json are tables)
    ],
)
def test_bad_input_is_one_line_and_exit_2(args: tuple[str, ...], start: str) -> None:
    proc = run("motor-size", *args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(start), proc.stderr
