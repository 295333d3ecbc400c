"""Trajectory files: ``simulate --out`` refuses to overwrite, says which solver made the samples, records
its provenance, and ``animate``/``plot trajectory --trajectory`` draw the robot the file records."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd
import pytest
from typer.testing import CliRunner

from tailright.cli import app
from tailright.cli._maneuver import trajectory_inputs
from tailright.io import read_metadata
from tailright.plots.outline import RobotOutline, tail_tip
from tailright.trajectories import read_trajectory
from tests.cli.helpers import assert_input_error
from tests.cli.helpers import run_cli as run


@pytest.fixture(scope="module")
def long_tail(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A 15 cm tail's trajectory, simulated through the command line."""
    out = tmp_path_factory.mktemp("traj") / "t.parquet"
    proc = run("simulate", "--set", "tail.length=15cm", "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    return out


def _tip_height(path: Path, robot) -> float:
    frame = pd.read_parquet(path)
    x, y, tail = frame["x_cm"].iloc[0], frame["y_cm"].iloc[0], math.radians(frame["tail_angle_deg"].iloc[0])
    return tail_tip(RobotOutline.from_robot(robot), x, y, tail)[1]


def test_the_file_records_the_robot_the_overrides_the_solver_and_the_versions(long_tail: Path) -> None:
    meta = read_metadata(long_tail)
    assert meta["kind"] == "trajectory"
    assert meta["profiles"]["robot"]["tail"]["length"] == pytest.approx(0.15)
    assert meta["profiles"]["overrides"] == ["tail.length=15cm"]
    assert (meta["profiles"]["robot_ref"], meta["profiles"]["surface_ref"]) == ("velociroach", "wood")
    assert meta["profiles"]["surface"]["mu_tail"] == pytest.approx(0.5)
    assert meta["solver"] == "reference" and meta["options"]["flight"] == "paper"
    assert meta["result"]["righted"] is True
    assert {"python", "numpy", "scipy", "pandas", "pyarrow"} <= set(meta["libraries"])
    assert meta["tailright_version"]
    assert list(pd.read_parquet(long_tail).columns[:2]) == ["t_ms", "x_cm"], "plain pandas still reads it"


def test_simulate_refuses_to_overwrite_without_force(long_tail: Path) -> None:
    before = long_tail.read_bytes()
    proc = run("simulate", "--out", str(long_tail))
    assert_input_error(proc, "--out", str(long_tail), "already exists", "--force")
    assert long_tail.read_bytes() == before, "the file is untouched"


def test_fast_solver_with_out_says_the_reference_solver_made_it(tmp_path: Path) -> None:
    out = tmp_path / "fast.parquet"
    out.write_bytes(b"an older file")
    proc = run("simulate", "--solver", "fast", "--out", str(out), "--force", "--json")
    assert proc.returncode == 0, proc.stderr
    notes = [line for line in proc.stderr.splitlines() if line.startswith("note:")]
    assert len(notes) == 1 and "reference solver" in notes[0], proc.stderr
    assert '"solver": "reference"' in proc.stdout
    meta = read_metadata(out)
    assert (meta["solver"], meta["requested_solver"]) == ("reference", "fast")


def test_the_drawing_robot_comes_from_the_file_and_its_tail_touches_the_ground(long_tail: Path) -> None:
    _frame, meta = read_trajectory(long_tail)
    robot, surface, title = trajectory_inputs(long_tail, meta)
    assert robot.tail.length == pytest.approx(0.15), "the file's robot, not the 9 cm default"
    assert (surface.mu_body, surface.mu_tail) == (0.4, 0.5)
    assert "righted in" in title
    assert abs(_tip_height(long_tail, robot)) < 1e-6, "the tail tip rests on the ground at t = 0"


def test_an_explicit_set_overrides_the_file_with_a_note(long_tail: Path, capsys: pytest.CaptureFixture) -> None:
    _frame, meta = read_trajectory(long_tail)
    robot, _surface, _title = trajectory_inputs(long_tail, meta, sets=["tail.length=9cm"])
    assert robot.tail.length == pytest.approx(0.09)
    assert _tip_height(long_tail, robot) > 1.0, "a 9 cm tail drawn on a 15 cm motion floats"
    err = " ".join(capsys.readouterr().err.split())
    assert "note: drawing with --set tail.length=9cm instead of what t.parquet records" in err


def test_animate_from_the_file_draws_the_recorded_robot(long_tail: Path, tmp_path: Path) -> None:
    out = tmp_path / "t.gif"
    result = CliRunner().invoke(
        app, ["animate", "-t", str(long_tail), "--out", str(out), "--frame-step", "100ms", "--dpi", "30"]
    )
    assert result.exit_code == 0, (result.output, result.exception)
    assert "note" not in result.output, "nothing overridden, nothing to note"
    assert out.stat().st_size > 1000


def test_a_file_without_provenance_is_drawn_with_the_options_and_a_note(
    tmp_path: Path, long_tail: Path, capsys: pytest.CaptureFixture
) -> None:
    old = tmp_path / "old.parquet"
    pd.read_parquet(long_tail).to_parquet(old)  # as written before trajectories carried metadata
    frame, meta = read_trajectory(old)
    assert meta is None and len(frame)
    robot, _surface, _title = trajectory_inputs(old, meta, sets=["tail.length=15cm"])
    assert robot.tail.length == pytest.approx(0.15)
    assert "records no robot" in capsys.readouterr().err


def test_a_missing_or_foreign_trajectory_names_the_option(tmp_path: Path) -> None:
    proc = run("animate", "--trajectory", str(tmp_path / "nope.parquet"), "--out", str(tmp_path / "a.gif"))
    assert_input_error(proc, "--trajectory", "nope.parquet", "no such file")
    sweep_table = Path(__file__).resolve().parents[2] / "sweeps" / "fig4a.parquet"
    proc = run("plot", "trajectory", "--trajectory", str(sweep_table), "--out", str(tmp_path / "a.png"))
    assert_input_error(proc, "--trajectory", "fig4a.parquet", "not a trajectory")
