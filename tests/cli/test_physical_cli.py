"""The physical maneuver (issue 11) through the real command: simulate, motor-size, compare, plot, animate."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from PIL import Image

from .helpers import run_cli as run

OUTCOME_KEYS = (
    "outcome",
    "decided_time_ms",
    "settle_time_ms",
    "lock_time_ms",
    "impacts",
    "impact_loss_J",
    "lock_loss_J",
)

PAPER_RANKING = ["pololu-hp-6v-30", "pololu-lp-6v-50", "pololu-lp-6v-75", "pololu-hp-30", "pololu-lp-6v-30"]
"""``motor-size --flight paper`` on the paper's robot: the ranked motors, best first (docs: Motor sizing, issue 4)."""


def _json(*args: str) -> dict:
    proc = run(*args, "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


@pytest.fixture(scope="module")
def wood() -> dict:
    return _json("simulate", "--flight", "physical")


def test_simulate_physical_json_has_the_outcome_keys_and_the_ledger_closes(wood: dict) -> None:
    for key in OUTCOME_KEYS:
        assert key in wood, key
    assert wood["flight_model"] == "physical" and wood["outcome"] == "righted" and wood["reason"] is None
    assert wood["lock_time_ms"] < wood["decided_time_ms"] <= wood["settle_time_ms"] <= wood["final_time_ms"]
    assert wood["impacts"] >= 1 and wood["impact_loss_J"] > 0 and wood["lock_loss_J"] > 0
    ledger = (
        wood["motor_work_J"] - wood["friction_work_J"] - wood["impact_loss_J"] - wood["lock_loss_J"]
        - wood["energy_change_J"]
    )  # fmt: skip
    assert abs(ledger) <= 1e-9 and abs(wood["energy_residual_J"]) <= 1e-9, "issue 11: residual <= 1e-9 J"
    impacts = [e for e in wood["events"] if e["after"] == "impact"]
    assert len(impacts) == wood["impacts"], "every impact is in the event list"
    assert any(e["after"] == "lock" for e in wood["events"]), "so is the tail lock"


def test_simulate_physical_reports_over_rotation_of_a_strong_motor() -> None:
    # the paper's 30:1 gearmotor at its rated 6 V: 44 mN·m, 118 rad/s, 1.5x the torque and speed of the paper's 3.7 V
    data = _json("simulate", "--flight", "physical", "--set", "motor=pololu-hp-6v-30")
    assert (data["outcome"], data["reason"]) == ("not_righted", "over_rotated"), (data["outcome"], data["reason"])
    assert data["righted"] is False and data["decided_time_ms"] is not None
    assert abs(data["energy_residual_J"]) <= 1e-9


def test_simulate_physical_table_shows_the_outcome_times_and_the_energy_ledger() -> None:
    proc = run("simulate", "--flight", "physical", "-s", "tile")
    assert proc.returncode == 0, proc.stderr
    text = proc.stdout
    for label in ("outcome", "outcome decided", "at rest", "tail locks to the body", "impacts", "impact losses"):
        assert label in text, label
    ledger = next(line for line in text.splitlines() if "energy ledger" in line)
    assert "motor − friction − impacts − lock = ΔE" in ledger and "residual" in ledger


def test_simulate_paper_output_has_no_outcome_rows() -> None:
    proc = run("simulate")
    assert proc.returncode == 0, proc.stderr
    assert "outcome decided" not in proc.stdout and "righted" in proc.stdout
    assert "motor − friction = ΔE" in proc.stdout, "the paper's ledger has no impact or lock terms"


@pytest.fixture(scope="module")
def sizing_physical() -> dict:
    return _json("motor-size")


def test_motor_size_ranks_with_the_physical_maneuver_by_default(sizing_physical: dict) -> None:
    data = sizing_physical
    assert data["flight_model"] == "physical"
    rows = data["motors"]
    assert not any("lifted off" in (r["reason"] or "") for r in rows), "lifting off is no longer a verdict"
    over = [r for r in rows if r["outcome"] == "over_rotated"]
    assert over and all(not r["feasible"] and "over-rotated" in r["reason"] for r in over)
    ranked = sorted((r for r in rows if r["rank"] is not None), key=lambda r: r["rank"])
    assert ranked and data["best"] == ranked[0]["motor"]
    for r in ranked:
        assert all(r[f"outcome_{s}"] == "righted" for s in ("wood", "tile", "fixed_rocks", "loose_rocks")), r
        assert r["worst_decided_time_ms"] is not None
    keys = [(not r["meets_safety_factor"], r["worst_righting_time_ms"], r["worst_decided_time_ms"]) for r in ranked]
    assert keys == sorted(keys)
    assert [r["motor"] for r in ranked] != PAPER_RANKING, "the physical maneuver changes the paper's ranking"


def test_motor_size_flight_paper_reproduces_the_papers_ranking() -> None:
    data = _json("motor-size", "--flight", "paper")
    assert data["flight_model"] == "paper"
    ranked = sorted((r for r in data["motors"] if r["rank"] is not None), key=lambda r: r["rank"])
    assert [r["motor"] for r in ranked] == PAPER_RANKING
    assert sum(r["outcome"] == "lifted_without_rotation" for r in data["motors"]) == 16, "issue 11: 16 of 23 lift off"


def test_motor_size_table_shows_the_decision_column_and_over_rotation() -> None:
    proc = run("motor-size", "-s", "wood")
    assert proc.returncode == 0, proc.stderr
    assert "decided ms" in proc.stdout and "over-rotates" in proc.stdout and "lifts off" not in proc.stdout


def test_compare_uses_the_physical_maneuver_by_default() -> None:
    data = _json("compare", "-s", "wood")
    row = data["terrestrial"][0]
    assert row["flight_model"] == "physical" and row["outcome"] == "righted" and row["decided_time_ms"] > 0
    paper = _json("compare", "-s", "wood", "--flight", "paper")["terrestrial"][0]
    assert paper["outcome"] is None and abs(paper["righting_time_ms"] - 234.8) < 0.5, "Table II wood: 235 ms"


def test_plot_and_animate_mark_the_physical_maneuver(tmp_path: Path) -> None:
    traj = tmp_path / "physical.parquet"
    proc = run("simulate", "--flight", "physical", "--set", "surface.slope=-10deg", "--out", str(traj))
    assert proc.returncode == 0, proc.stderr
    meta = json.loads(pq.read_schema(traj).metadata[b"tailright"])
    recorded = meta["result"]
    assert recorded["outcome"] is not None and recorded["lock_time_ms"] is not None
    assert any(e["after"] == "impact" for e in recorded["events"]), "the file records the impacts"
    frame = pq.read_table(traj).to_pandas()
    assert frame["t_ms"].iloc[-1] >= recorded["decided_time_ms"], "the trajectory runs through the impacts"
    svg = tmp_path / "fig5.svg"
    proc = run("plot", "trajectory", "--trajectory", str(traj), "--out", str(svg))
    assert proc.returncode == 0, proc.stderr
    text = svg.read_text()
    assert "tail locks" in text and "landing" in text and "decided" in text
    gif = tmp_path / "physical.gif"
    proc = run("animate", "--trajectory", str(traj), "--out", str(gif), "--frame-step", "50ms", "--dpi", "30")
    assert proc.returncode == 0, proc.stderr
    with Image.open(gif) as image:
        assert image.n_frames >= int(frame["t_ms"].iloc[-1] // 50)


def test_simulate_swing_angle_changes_the_lock_and_is_checked() -> None:
    def physical(*args: str) -> subprocess.CompletedProcess[str]:
        return run("simulate", "--flight", "physical", *args)

    short, full = (json.loads(physical("--swing-angle", a, "--json").stdout) for a in ("120 deg", "180 deg"))
    assert short["lock_time_ms"] < full["lock_time_ms"]
    bad = physical("--swing-angle", "-3 deg")
    assert bad.returncode == 2
    assert bad.stderr.strip().splitlines() == ["error: --swing-angle: expected a positive angle such as '180 deg'"]
