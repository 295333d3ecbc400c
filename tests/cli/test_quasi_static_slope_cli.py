"""``tailright quasi-static`` on a slope, its slope sweep columns and ``tailright plot slope``, run for real."""

from __future__ import annotations

import json
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from PIL import Image

from .helpers import assert_input_error, run_cli

SLOPE_KEYS = (
    "slope_deg",
    "start_angle_deg",
    "rolls_by_itself",
    "body_normal_min",
    "tail_normal_min",
    "max_slope_deg",
    "max_slope_limited_by",
    "max_slope_in_cone_deg",
    "max_slope_in_cone_limited_by",
)


def quasi_static_json(*args: str) -> dict:
    result = run_cli("quasi-static", *args, "--json")
    assert result.returncode == 0, result.stderr
    return json.loads(result.stdout)


@pytest.fixture(scope="module")
def level() -> dict:
    return quasi_static_json()


def test_uphill_slope_needs_more_torque_and_reports_the_slope_limits(level: dict) -> None:
    data = quasi_static_json("--set", "surface.slope=10deg")
    for key in SLOPE_KEYS:
        assert key in data, key
    assert data["slope_deg"] == pytest.approx(10.0)
    assert data["required_torque_mNm"] > level["required_torque_mNm"], "righting uphill needs more torque"
    assert data["start_angle_deg"] == 0.0 and data["rolls_by_itself"] is False, "uphill it starts inverted"
    assert data["critical_angle_deg"] > level["critical_angle_deg"], "the C.o.M. passes the edge later uphill"
    assert data["feasible"] and data["body_normal_min"] > 0 and data["tail_normal_min"] >= -1e-12
    assert data["max_slope_in_cone_deg"] <= data["max_slope_deg"]
    assert data["max_slope_deg"] > 10.0 and data["max_slope_limited_by"] == "stall_torque", "the motor suffices at 10"
    assert data["max_slope_in_cone_deg"] < 10.0 and not data["shell_in_cone"], "the shell slips at 10 deg on wood"
    for key in ("max_slope_deg", "max_slope_in_cone_deg"):  # the limits search the slope: the same at any slope
        assert data[key] == level[key], key


def test_downhill_slope_needs_less_torque_and_starts_from_rest(level: dict) -> None:
    data = quasi_static_json("--set", "surface.slope=-10deg")
    assert data["required_torque_mNm"] < level["required_torque_mNm"]
    assert data["start_angle_deg"] > 0.0, "downhill the robot first rolls by itself to its resting angle"
    steep = quasi_static_json("--set", "surface.slope=-40deg")
    assert steep["rolls_by_itself"] is True and steep["required_torque_mNm"] == 0.0 and steep["start_angle_deg"] is None


def test_table_output_names_the_slope_and_its_limits() -> None:
    result = run_cli("quasi-static", "--set", "surface.slope=-10deg")
    assert result.returncode == 0, result.stderr
    for text in ("slope -10°", "rests at", "max slope (shell may slip)", "max slope, rolling", "stall torque"):
        assert text in result.stdout, text


@pytest.mark.parametrize(
    ("value", "fragments"),
    [
        ("surface.slope=10", ["--set", "surface.slope", "angle with a unit", "'10 deg'"]),
        ("surface.slope=95deg", ["--set", "surface.slope", "between -90 deg and 90 deg"]),
        ("surface.slope=10cm", ["--set", "surface.slope"]),
    ],
)
def test_bad_slope_is_a_one_line_error(value: str, fragments: list[str]) -> None:
    assert_input_error(run_cli("quasi-static", "--set", value, "--json"), *fragments)


SPEC = """model: quasi-static
robot: velociroach
{options}axes:
  surface: [wood, fixed-rocks]
  surface.slope: [-10 deg, 0 deg, 10 deg]
"""


def test_slope_sweep_adds_the_slope_columns_only_when_asked(tmp_path: Path) -> None:
    (tmp_path / "plain.yaml").write_text(SPEC.format(options=""))
    (tmp_path / "limits.yaml").write_text(SPEC.format(options="options: {slope_limits: true}\n"))
    for name in ("plain", "limits"):
        result = run_cli("sweep", f"{name}.yaml", "--out", f"{name}.parquet", cwd=tmp_path)
        assert result.returncode == 0, result.stderr
    plain = pq.read_table(tmp_path / "plain.parquet").to_pylist()
    limits = pq.read_table(tmp_path / "limits.parquet").to_pylist()
    assert all(key not in plain[0] for key in SLOPE_KEYS[1:]), "without the option: the columns of today's tables"
    assert all(row["status"] == "ok" for row in limits), [row.get("error") for row in limits]
    by_point = {(row["surface"], row["slope_deg"]): row for row in limits}
    for row in plain:  # the same physics either way
        assert by_point[row["surface"], row["slope_deg"]]["required_torque_mNm"] == row["required_torque_mNm"]
    wood = [by_point["wood", s] for s in (-10.0, 0.0, 10.0)]
    assert wood[0]["required_torque_mNm"] < wood[1]["required_torque_mNm"] < wood[2]["required_torque_mNm"]
    assert wood[0]["start_angle_deg"] > 0.0 and wood[2]["start_angle_deg"] == 0.0
    assert len({row["max_slope_deg"] for row in wood}) == 1, "one limit per surface, whatever the point's slope"
    rocks = by_point["fixed-rocks", 0.0]
    assert rocks["max_slope_deg"] < wood[1]["max_slope_deg"], "more tail friction on rocks: a gentler limit"
    assert rocks["max_slope_in_cone_deg"] <= rocks["max_slope_deg"]

    out = tmp_path / "from-table.png"
    result = run_cli("plot", "slope", "limits.parquet", "--out", out.name, "--size", "6x4", "--dpi", "50", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    with Image.open(out) as image:
        assert image.size == (300, 200)


def test_plot_slope_computes_the_curves_of_several_surfaces(tmp_path: Path) -> None:
    out = tmp_path / "slope.svg"
    result = run_cli(
        "plot",
        "slope",
        "-s",
        "wood",
        "-s",
        "polystyrene",
        "--from",
        "-5deg",
        "--to",
        "10deg",
        "--step",
        "5deg",
        "--out",
        str(out),
    )
    assert result.returncode == 0, result.stderr
    text = out.read_text()
    for label in ("wood", "polystyrene", "max slope (shell may slip)", "max slope, rolling", "stall torque"):
        assert label in text, label


@pytest.mark.parametrize(
    ("args", "fragments"),
    [
        (["--from", "-5"], ["--from", "angle with a unit", "'-5 deg'"]),
        (["--from", "10deg", "--to", "5deg"], ["--from/--to/--step", "--from < --to"]),
        (["--step", "0deg"], ["--from/--to/--step", "positive --step"]),
    ],
)
def test_plot_slope_refuses_a_bad_range_in_one_line(tmp_path: Path, args: list[str], fragments: list[str]) -> None:
    assert_input_error(run_cli("plot", "slope", *args, "--out", str(tmp_path / "x.png")), *fragments)
