"""``tailright simulate`` through the real command line."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from .helpers import run_cli as run


def test_simulate_json_is_one_object_with_the_documented_keys() -> None:
    proc = run("simulate", "--robot", "velociroach", "--surface", "wood", "--json")
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)  # nothing else on stdout
    for key in (
        "righted",
        "righting_time_ms",
        "reason",
        "contact_end_ms",
        "body_normal_peak",
        "body_normal_peak_ms",
        "tail_normal_min",
        "tail_normal_max",
        "motor_work_J",
        "friction_work_J",
        "energy_change_J",
        "events",
    ):
        assert key in data, key
    assert data["righted"] is True and data["reason"] is None
    assert abs(data["righting_time_ms"] - 235) <= 5, f"Fig. 5: 235 ms (+/- 5), got {data['righting_time_ms']:.1f}"
    assert [e["cause"] for e in data["events"]] == ["start", "body_normal", "righted"]
    assert set(data["events"][0]) == {"t_ms", "cause", "before", "after"}


def test_simulate_initial_slip_and_overrides(tmp_path: Path) -> None:
    out = tmp_path / "traj.parquet"
    proc = run(
        "simulate",
        "-s",
        "high-pile-carpet",
        "--initial-slip",
        "12.5cm/s",
        "--set",
        "tail.length=12cm",
        "--flight",
        "ballistic",
        "--out",
        str(out),
        "--json",
    )
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["flight_model"] == "ballistic"
    assert data["events"][0]["after"] == "shell slip+ / tail slip+"  # the initial +E1 slip drags both contacts
    frame = pd.read_parquet(out)
    assert len(frame) > 100 and frame["t_ms"].is_monotonic_increasing
    assert {"body_angle_deg", "tail_angle_deg", "body_force_E2_N", "motor_torque_mNm", "mode"} <= set(frame.columns)


def test_simulate_not_righted_reports_reason() -> None:
    proc = run("simulate", "-s", "wood", "--set", "motor.stall_torque=2mN*m", "--max-time", "1s", "--json")
    assert proc.returncode == 0, proc.stderr
    data = json.loads(proc.stdout)
    assert data["righted"] is False and data["righting_time_ms"] is None and data["reason"] == "stalled"


def test_simulate_human_summary_shows_events() -> None:
    proc = run("simulate", "-s", "tile")
    assert proc.returncode == 0, proc.stderr
    assert "righted" in proc.stdout and "body_normal" in proc.stdout and "Events" in proc.stdout


def test_simulate_bad_initial_slip_is_one_line_exit_2() -> None:
    proc = run("simulate", "--initial-slip", "12")
    assert proc.returncode == 2
    assert "--initial-slip" in proc.stderr and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1


def test_simulate_bad_out_suffix_is_refused_before_running(tmp_path: Path) -> None:
    proc = run("simulate", "--out", str(tmp_path / "traj.txt"))  # (.parquet and .csv are trajectory files)
    assert proc.returncode == 2 and "--out" in proc.stderr and "Traceback" not in proc.stderr
    assert "expected a .parquet or .csv file name" in proc.stderr
    assert not (tmp_path / "traj.txt").exists()
