"""``tailright sensitivity`` and ``tailright plot sensitivity`` through the real command, on real files."""

from __future__ import annotations

import json
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from .helpers import assert_input_error, run_cli

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "sensitivity.yaml"
PATHS = ["tail.length", "tail.mass", "surface.mu_body", "surface.mu_tail", "motor.stall_torque"]
SPEC = """\
model: terrestrial
robot: velociroach
surface: wood
options: {flight: paper}
axes:
  tail.length: {from: 7 cm, to: 11 cm}
  tail.mass: {from: 0.6 g, to: 1.0 g}
  surface.mu_body: {from: 0.3, to: 0.5}
  surface.mu_tail: {from: 0.4, to: 0.6}
  motor.stall_torque: {from: 24 mN*m, to: 35 mN*m}
samples: 64
seed: 1
"""


def write(folder: Path, text: str, name: str = "sens.yaml") -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def test_five_paper_inputs_give_indices_that_sum_sensibly(tmp_path: Path) -> None:
    spec = write(tmp_path, SPEC)
    result = run_cli(
        "sensitivity", str(spec), "--output", "righting_time_ms", "--output", "success", "--json", "--jobs", "1"
    )
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)  # stdout is the JSON alone
    assert list(data) == ["outputs"] and list(data["outputs"]) == ["righting_time_ms", "success"]
    times = data["outputs"]["righting_time_ms"]
    assert list(times) == PATHS
    assert all(list(v) == ["S1", "S1_conf", "ST", "ST_conf"] for v in times.values())
    s1_sum = sum(v["S1"] for v in times.values())
    s1_half = sum(v["S1_conf"] ** 2 for v in times.values()) ** 0.5
    assert s1_sum <= 1 + s1_half, f"sum of S1 {s1_sum:.3f} ± {s1_half:.3f} exceeds 1"
    for path, v in times.items():
        assert v["ST"] >= v["S1"] - (v["S1_conf"] + v["ST_conf"]), f"{path}: ST {v['ST']:.3f} < S1 {v['S1']:.3f}"
        assert v["ST"] >= -v["ST_conf"], f"{path}: ST {v['ST']:.3f} ± {v['ST_conf']:.3f} below zero"
    ranked = sorted(times, key=lambda p: -times[p]["ST"])
    assert ranked[0] == "motor.stall_torque", ranked  # the motor sets the paper flight's pace (eq. 19)
    # every point rights over these ranges: success is constant, its indices undefined (null), not zero
    assert all(
        v == {"S1": None, "S1_conf": None, "ST": None, "ST_conf": None} for v in data["outputs"]["success"].values()
    )
    table = pq.read_table(tmp_path / "sens.parquet")  # default: next to the spec
    assert table.num_rows == 64 * 7 and set(table.column("status").to_pylist()) == {"ok"}
    metadata = json.loads(table.schema.metadata[b"tailright"])
    assert metadata["spec_text"] == SPEC and metadata["point_count"] == 64 * 7

    again = run_cli(
        "sensitivity", str(spec), "--output", "righting_time_ms", "--output", "success", "--json", "--resume"
    )
    assert again.returncode == 0, again.stderr
    assert json.loads(again.stdout) == data  # re-read, the same bits

    shown = run_cli("sensitivity", str(spec), "--resume", "--plot", str(tmp_path / "bars.png"))
    assert shown.returncode == 0, shown.stderr
    assert "(re-read)" in shown.stdout and "ranked by ST" in shown.stdout and "sum of S1" in shown.stdout
    lines = [line for line in shown.stdout.splitlines() if "│" in line]
    assert "motor.stall_torque" in lines[0], shown.stdout
    assert "success: 1 at every point, no variance to apportion" in shown.stdout
    assert (tmp_path / "bars.png").stat().st_size > 0

    (tmp_path / "sobol.json").write_text(result.stdout, encoding="utf-8")
    plotted = run_cli("plot", "sensitivity", str(tmp_path / "sobol.json"), "--out", str(tmp_path / "p.svg"))
    assert plotted.returncode == 0, plotted.stderr
    assert (tmp_path / "p.svg").read_text().startswith("<?xml")


def test_points_that_do_not_right_are_an_error_naming_them_and_success_still_works(tmp_path: Path) -> None:
    spec = write(tmp_path, SPEC.replace("24 mN*m", "5 mN*m").replace("samples: 64", "samples: 16"))
    # the default outputs leave the undefined time out, with a note, and analyse the rest
    default = run_cli("sensitivity", str(spec), "--jobs", "1")
    assert default.returncode == 0, default.stderr
    note = " ".join(default.stderr.split())
    assert (
        "note: righting_time_ms left out of the default outputs: 28 of 112 points did not right (stalled: 28)" in note
    )
    assert "success (mean 0.75" in default.stdout
    # named, it is the error naming the points
    result = run_cli("sensitivity", str(spec), "--jobs", "1", "--resume", "--output", "righting_time_ms")
    assert_input_error(
        result,
        "sens.parquet",
        "points did not right (stalled: ",
        "righting_time_ms is undefined",
        "point ids ",
        "--output success",
        "narrow the ranges",
    )
    success = run_cli("sensitivity", str(spec), "--resume", "--output", "success", "--json")
    assert success.returncode == 0, success.stderr
    torque = json.loads(success.stdout)["outputs"]["success"]["motor.stall_torque"]
    assert torque["ST"] > 0.5, torque  # whether it rights is the motor's business


def test_failed_points_are_an_error_listing_their_ids(tmp_path: Path) -> None:
    spec = write(tmp_path, SPEC.replace("from: 7 cm", "from: 2 cm").replace("samples: 64", "samples: 8"))
    result = run_cli("sensitivity", str(spec), "--jobs", "1")
    assert_input_error(
        result,
        "points failed (status error)",
        "SALib's estimators need every point",
        "point ids ",
        "too short to reach the ground",
    )
    ids = pq.read_table(tmp_path / "sens.parquet").to_pandas().query("status == 'error'")["point_id"]
    assert ids.iloc[0] in result.stderr


@pytest.mark.parametrize(
    ("change", "args", "fragments"),
    [
        (("samples: 64", "samples: 100"), (), ("sens.yaml: samples: expected a power of two",)),
        (("{from: 7 cm, to: 11 cm}", "{from: 7 cm}"), (), ("sens.yaml: axes.tail.length.to: missing range key",)),
        (("", ""), ("--output", "righting_tim_ms"), ("--output: unknown output", "did you mean 'righting_time_ms'")),
        (("", ""), ("--output", "settle_time_ms"), ("--output: ", "needs options: {flight: physical}")),
        (("", ""), ("--plot", "bars.pdf"), ("--plot: expected a .png or .svg",)),
    ],
)
def test_bad_input_is_one_line_and_exit_2(
    tmp_path: Path, change: tuple[str, str], args: tuple[str, ...], fragments: tuple[str, ...]
) -> None:
    spec = write(tmp_path, SPEC.replace(*change) if change[0] else SPEC)
    assert_input_error(run_cli("sensitivity", str(spec), *args, cwd=tmp_path), *fragments)
    assert not (tmp_path / "sens.parquet").exists()


def test_the_example_spec_is_valid(tmp_path: Path) -> None:
    result = run_cli("sensitivity", str(EXAMPLE), "--dry-run", "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)
    assert (summary["points"], summary["samples"], summary["paths"]) == (256 * 7, 256, PATHS)
    assert summary["outputs"] == ["righting_time_ms", "success"]
