"""``tailright simulate --model 3d``, ``tailright export mjcf`` and a ``terrestrial-3d`` sweep, end to end."""

from __future__ import annotations

import json
from pathlib import Path

import mujoco
import pandas as pd

from tests.cli.helpers import assert_input_error, run_cli


def test_simulate_3d_rights_the_paper_robot_and_reports_the_3d_extras() -> None:
    result = run_cli("simulate", "--model", "3d", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["model"] == "3d" and data["outcome"] == "righted" and data["reason"] is None
    assert 190.0 < data["righting_time_ms"] < 210.0  # the planar physical maneuver: 197.8 ms
    for key in ("decided_time_ms", "settle_time_ms", "max_pitch_deg", "max_yaw_deg", "lateral_travel_mm"):
        assert data[key] is not None and data[key] >= 0.0
    table = run_cli("simulate", "--model", "3d")
    assert table.returncode == 0 and "righting time (180° of roll)" in table.stdout


def test_simulate_3d_refuses_what_it_does_not_model() -> None:
    assert_input_error(run_cli("simulate", "--model", "3d", "--flight", "paper"), "--model 3d", "physical maneuver")
    assert_input_error(run_cli("simulate", "--model", "3d", "--solver", "fast"), "--model 3d", "--solver")
    assert_input_error(run_cli("simulate", "--model", "3d", "--controller", "swing"), "--model 3d", "torque-speed law")


def test_export_mjcf_loads_in_mujoco_and_keeps_an_existing_file(tmp_path: Path) -> None:
    out = tmp_path / "robot.xml"
    result = run_cli("export", "mjcf", "--out", str(out), "--set", "tail.mount_x=5cm", "--set", "shell.end_radius=2cm")
    assert result.returncode == 0, result.stderr
    model = mujoco.MjModel.from_xml_path(str(out))
    assert model.nu == 1 and model.neq == 1
    tail = model.body("tail")
    assert tail.pos[2] == 0.05  # the mount along the long axis
    before = out.read_text()
    assert_input_error(run_cli("export", "mjcf", "--out", str(out)), "--out", "exists")
    assert out.read_text() == before


def test_a_3d_sweep_runs_the_model_per_point(tmp_path: Path) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text("model: terrestrial-3d\nsurface: wood\naxes:\n  tail.mount_x: [0 cm, 4 cm]\n")
    result = run_cli("sweep", str(spec), "--out", str(tmp_path / "s.parquet"), "--jobs", "1")
    assert result.returncode == 0, result.stderr
    table = pd.read_parquet(tmp_path / "s.parquet")
    assert list(table["outcome"]) == ["righted", "righted"]
    pitch = table["max_pitch_deg"].tolist()
    assert pitch[1] > 15.0 and pitch[1] > 2 * pitch[0]  # the tail off the C.o.M.'s roll plane pitches the body


def test_animate_3d_writes_a_gif(tmp_path: Path) -> None:
    out = tmp_path / "3d.gif"
    result = run_cli("animate", "--model", "3d", "--out", str(out), "--frame-step", "100ms")
    assert result.returncode == 0, result.stderr
    from PIL import Image

    with Image.open(out) as image:
        assert image.n_frames >= 5  # 0.6 s of maneuver at one frame per 100 ms
    assert_input_error(
        run_cli("animate", "--model", "3d", "--flight", "physical", "--out", str(out)), "--model 3d", "--flight"
    )


def test_simulate_3d_writes_its_trajectory_with_provenance(tmp_path: Path) -> None:
    out = tmp_path / "traj3d.parquet"
    result = run_cli("simulate", "--model", "3d", "--out", str(out), "--set", "tail.mount_x=-5cm")
    assert result.returncode == 0, result.stderr
    frame = pd.read_parquet(out)
    assert {"t_ms", "body_angle_deg", "pitch_deg", "yaw_deg", "qw", "qz"} <= set(frame.columns)
    assert frame["t_ms"].is_monotonic_increasing and frame["body_angle_deg"].max() > 180.0
    info = run_cli("table", "info", str(out))
    assert info.returncode == 0 and "mujoco" in info.stdout
    gif = tmp_path / "again.gif"
    again = run_cli("animate", "--model", "3d", "--trajectory", str(out), "--out", str(gif), "--frame-step", "100ms")
    assert again.returncode == 0 and gif.stat().st_size > 0, again.stderr


def test_motor_size_3d_judges_the_catalog_in_3d() -> None:
    result = run_cli("motor-size", "--model", "3d", "-s", "wood", "--max-mass", "10g", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["model"] == "3d"
    assert data["best"] and any(entry["feasible"] for entry in data["motors"])
    assert_input_error(run_cli("motor-size", "--model", "3d", "--paper-slip"), "--model 3d", "--paper-slip")


def test_simulate_3d_on_the_rocks_meets_the_rough_ground() -> None:
    """The shell, legs and tail on the rough profile (seed 4: the robot rights; 5 s or so of one core)."""
    result = run_cli("simulate", "--model", "3d", "-s", "fixed-rocks", "--terrain-seed", "4", "--json")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    assert data["outcome"] == "righted" and 180.0 < data["righting_time_ms"] < 260.0
