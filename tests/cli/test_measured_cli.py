"""``--measured TELEMETRY.csv`` of ``simulate``, ``plot trajectory`` and ``plot telemetry`` (issue 24, item 5):
telemetry written from a simulated trajectory deviates from it by ~0, and by 10 deg when shifted by 10 deg."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pandas as pd
import pytest
from PIL import Image

from .helpers import assert_input_error, run_cli

MANEUVER = ("-s", "wood", "--flight", "physical")
"""The maneuver the telemetry is written from (and compared with): the physical one on wood, through the rest."""


def _telemetry(trajectory: Path, out: Path, *, shift_deg: float = 0.0, trials: int = 1, every: int = 3) -> Path:
    """A telemetry CSV from a ``simulate --out`` trajectory: every ``every``-th sample (each time once), the
    body angle shifted by ``shift_deg``, ``trials`` copies, with the tail angle, current and voltage it has."""
    frame = pd.read_parquet(trajectory).drop_duplicates("t_ms", keep="last").iloc[::every]
    columns = [c for c in ("t_ms", "body_angle_deg", "tail_angle_deg", "current_A", "voltage_V") if c in frame]
    parts = []
    for k in range(trials):
        part = frame[columns].copy()
        part["body_angle_deg"] += shift_deg
        part.insert(0, "trial", f"T{k + 1}")
        parts.append(part)
    pd.concat(parts).to_csv(out, index=False)
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder with ``traj.parquet`` (the physical maneuver on wood) and telemetry from it: ``same.csv``
    (2 trials, as simulated), ``shifted.csv`` (+10 deg)."""
    folder = tmp_path_factory.mktemp("measured")
    proc = run_cli("simulate", *MANEUVER, "--out", "traj.parquet", "--json", cwd=folder)
    assert proc.returncode == 0, proc.stderr
    _telemetry(folder / "traj.parquet", folder / "same.csv", trials=2)
    _telemetry(folder / "traj.parquet", folder / "shifted.csv", shift_deg=10.0)
    return folder


def _samples(path: Path) -> int:
    return len(pd.read_csv(path))


def test_simulate_measured_json_gives_the_rms_of_the_body_angle(runs: Path) -> None:
    for name, expected, trials in (("same.csv", 0.0, 2), ("shifted.csv", 10.0, 1)):
        proc = run_cli("simulate", *MANEUVER, "--measured", name, "--json", cwd=runs)
        assert proc.returncode == 0, proc.stderr
        measured = json.loads(proc.stdout)["measured"]
        assert set(measured) == {"file", "trials", "samples", "body_angle_rms_deg"}, measured
        assert measured["file"] == name and measured["trials"] == trials
        assert measured["samples"] == _samples(runs / name)
        assert measured["body_angle_rms_deg"] == pytest.approx(expected, abs=0.5), (
            f"{name}: RMS {measured['body_angle_rms_deg']:.3f} deg, expected {expected} +- 0.5 deg"
        )


def test_simulate_measured_prints_the_rms_in_its_summary(runs: Path) -> None:
    proc = run_cli("simulate", *MANEUVER, "--measured", "shifted.csv", cwd=runs)
    assert proc.returncode == 0, proc.stderr
    row = next(line for line in proc.stdout.splitlines() if "measured (shifted.csv)" in line)
    found = re.search(r"1 trial, (\d+) samples: body angle RMS deviation ([\d.]+)°", row)
    assert found, row
    assert int(found.group(1)) == _samples(runs / "shifted.csv")
    assert float(found.group(2)) == pytest.approx(10.0, abs=0.5)


def test_simulate_without_measured_has_no_measured_key(runs: Path) -> None:
    proc = run_cli("simulate", "-s", "wood", "--json", cwd=runs)
    assert proc.returncode == 0, proc.stderr
    assert "measured" not in json.loads(proc.stdout)


def _printed_rms(stdout: str, name: str) -> float:
    found = re.search(rf"measured {re.escape(name)}: .*body angle RMS deviation ([\d.]+)° from the simulation", stdout)
    assert found, stdout
    return float(found.group(1))


def test_plot_trajectory_measured_draws_the_file_and_prints_the_rms(runs: Path) -> None:
    for name, expected in (("same.csv", 0.0), ("shifted.csv", 10.0)):
        out = runs / f"{Path(name).stem}.png"
        proc = run_cli(
            "plot", "trajectory", "--trajectory", "traj.parquet", "--measured", name, "--out", out.name, cwd=runs
        )
        assert proc.returncode == 0, proc.stderr
        assert _printed_rms(proc.stdout, name) == pytest.approx(expected, abs=0.5)
        assert out.stat().st_size > 5_000
        with Image.open(out) as image:
            assert image.size == (800, 800)


def test_plot_trajectory_measured_svg_labels_the_trials(runs: Path) -> None:
    proc = run_cli("plot", "trajectory", *MANEUVER, "--measured", "same.csv", "--out", "same.svg", cwd=runs)
    assert proc.returncode == 0, proc.stderr
    text = (runs / "same.svg").read_text(encoding="utf-8")
    # the file has the tail angle too: both are drawn, each labelled once with the number of trials
    assert "measured body (2 trials)" in text and "measured tail (2 trials)" in text
    assert _printed_rms(proc.stdout, "same.csv") < 0.5


def test_plot_telemetry_measured_draws_angles_current_and_voltage(runs: Path) -> None:
    proc = run_cli("simulate", *MANEUVER, "--controller", "swing", "--out", "swing.parquet", "--json", cwd=runs)
    assert proc.returncode == 0, proc.stderr
    _telemetry(runs / "swing.parquet", runs / "swing.csv", trials=2)
    assert {"current_A", "voltage_V"} <= set(pd.read_csv(runs / "swing.csv").columns)
    proc = run_cli(
        "plot", "telemetry", "--trajectory", "swing.parquet", "--measured", "swing.csv", "--out", "swing.svg", cwd=runs
    )
    assert proc.returncode == 0, proc.stderr
    assert _printed_rms(proc.stdout, "swing.csv") < 0.5
    text = (runs / "swing.svg").read_text(encoding="utf-8")
    for label in ("measured (2 trials)", "measured motor voltage (2 trials)", "measured motor current (2 trials)"):
        assert label in text, label


BAD_FILES = {
    "backwards.csv": (
        "trial,t_ms,body_angle_deg\n1,0,0\n1,2,1\n1,1,2\n",
        ("backwards.csv", "row 4: t_ms", "time must increase"),
    ),
    "no-angle.csv": (
        "trial,t_ms,tail_angle_deg\n1,0,0\n",
        ("no-angle.csv", "missing column body_angle_deg"),
    ),
    "not-a-number.csv": (
        "trial,t_ms,body_angle_deg\n1,0,0\n1,1,x\n",
        ("not-a-number.csv", "row 3: body_angle_deg", "expected a number"),
    ),
}


@pytest.mark.parametrize("name", sorted(BAD_FILES))
@pytest.mark.parametrize(
    "command",
    [("simulate",), ("plot", "trajectory", "--trajectory", "traj.parquet", "--out", "bad.png")],
    ids=["simulate", "plot-trajectory"],
)
def test_a_bad_telemetry_file_is_one_line_naming_the_file_row_and_column(runs: Path, name: str, command) -> None:
    text, fragments = BAD_FILES[name]
    (runs / name).write_text(text, encoding="utf-8")
    assert_input_error(run_cli(*command, "--measured", name, cwd=runs), *fragments)
    assert not (runs / "bad.png").exists()


def test_a_missing_telemetry_file_names_the_option(runs: Path) -> None:
    assert_input_error(run_cli("simulate", "--measured", "nope.csv", cwd=runs), "--measured", "nope.csv")


def test_measured_compares_the_uphill_roll_only(runs: Path) -> None:
    proc = run_cli("simulate", "--measured", "same.csv", "--roll", "best", cwd=runs)
    assert_input_error(proc, "--roll best", "drop --measured or --roll")
