"""The real command on issue 11's geometry and terrain paths: legs, tail pivot, slope.

``profiles show`` displays them (with the defaults they come from), ``--set`` takes them with
units and refuses bad values in one line, and a sweep over ``surface.slope`` and
``tail.pivot_y`` runs end to end and records both as columns.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from .helpers import assert_input_error, run_cli


def _parameters(*args: str) -> dict[str, dict]:
    result = run_cli("profiles", "show", *args, "--json")
    assert result.returncode == 0, result.stderr
    return {row["path"]: row for row in json.loads(result.stdout)["parameters"]}


def test_profiles_show_gives_the_legs_pivot_and_slope_with_their_defaults() -> None:
    rows = _parameters("velociroach")
    assert rows["body.leg_span"]["value"] == pytest.approx(7.5) and rows["body.leg_span"]["unit"] == "cm"
    assert rows["body.leg_span"]["provenance"] == "default: w", "Table I's width"
    assert rows["body.leg_height"]["value"] == pytest.approx(2.25)
    assert rows["body.leg_height"]["provenance"] == "default: h / 2", "half Table I's height"
    assert rows["tail.pivot_x"]["si"] == 0.0 and rows["tail.pivot_y"]["si"] == 0.0
    slope = _parameters("wood")["surface.slope"]
    assert (slope["value"], slope["unit"], slope["si_unit"]) == (0.0, "deg", "rad")


def test_profiles_show_with_set_marks_the_overrides() -> None:
    rows = _parameters("velociroach", "--set", "body.leg_height=3cm", "--set", "tail.pivot_y=-1cm")
    assert rows["body.leg_height"]["value"] == pytest.approx(3.0) and rows["body.leg_height"]["provenance"] == "--set"
    assert rows["tail.pivot_y"]["si"] == pytest.approx(-0.01) and rows["tail.pivot_y"]["provenance"] == "--set"
    slope = _parameters("wood", "--set", "surface.slope=-20deg")["surface.slope"]
    assert slope["value"] == pytest.approx(-20.0) and slope["si"] == pytest.approx(math.radians(-20))


def test_profiles_show_table_lists_the_new_rows() -> None:
    result = run_cli("profiles", "show", "velociroach")
    assert result.returncode == 0, result.stderr
    for path in ("body.leg_span", "body.leg_height", "tail.pivot_x", "tail.pivot_y"):
        assert path in result.stdout, path
    assert "default: h / 2" in result.stdout


@pytest.mark.parametrize(
    ("args", "fragments"),
    [
        (["--set", "surface.slope=10"], ["--set", "surface.slope", "angle with a unit", "'10 deg'"]),
        (["--set", "surface.slope=120deg"], ["--set", "surface.slope", "between -90 deg and 90 deg"]),
        (["--set", "body.leg_height=-1cm"], ["--set", "body.leg_height", "positive", "-1 cm"]),
        (["--set", "tail.pivot_y=6cm"], ["--set", "tail.pivot_y", "r_h + h_c + pivot_y = 9.5 cm"]),
        (["--set", "tail.pivot_x=1"], ["--set", "tail.pivot_x", "with a unit"]),
    ],
)
def test_bad_geometry_values_are_one_line_errors(args: list[str], fragments: list[str]) -> None:
    assert_input_error(run_cli("simulate", *args), *fragments)


def test_a_surface_file_with_a_bare_slope_names_the_file_and_key(tmp_path: Path) -> None:
    (tmp_path / "hill.yaml").write_text("mu_body: 0.4\nmu_tail: 0.5\nslope: 0.2\n")
    assert_input_error(
        run_cli("simulate", "--surface", "hill.yaml", cwd=tmp_path), "hill.yaml", "surface.slope", "angle with a unit"
    )


def test_a_sweep_over_slope_and_pivot_runs_and_records_the_columns(tmp_path: Path) -> None:
    (tmp_path / "terrain.yaml").write_text(
        "model: quasi-static\n"
        "robot: velociroach\n"
        "surface: wood\n"
        "set: {body.leg_span: 7 cm}\n"
        "axes:\n"
        "  surface.slope: [-10 deg, 0 deg, 10 deg]\n"
        "  tail.pivot_y: {from: -1 cm, to: 1 cm, num: 2}\n"
    )
    result = run_cli("sweep", "terrain.yaml", "--out", "terrain.parquet", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    table = pq.read_table(tmp_path / "terrain.parquet").to_pylist()
    assert len(table) == 6, "3 slopes x 2 pivots"
    points = [(row["slope_deg"], row["tail_pivot_y_cm"]) for row in table]
    assert points == [(s, p) for s in (-10.0, 0.0, 10.0) for p in (-1.0, 1.0)], "first axis slowest, display units"
    assert len({row["point_id"] for row in table}) == 6, "every point has its own id"
    assert all(row["status"] == "ok" for row in table), [row.get("error") for row in table]
    meta = json.loads(pq.read_metadata(tmp_path / "terrain.parquet").metadata[b"tailright"])
    assert "slope_deg" in meta["input_columns"] and "tail_pivot_y_cm" in meta["input_columns"]


def test_a_spec_with_a_bare_slope_is_refused_naming_the_axis(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text("model: quasi-static\naxes:\n  surface.slope: [0.1, 0.2]\n")
    assert_input_error(
        run_cli("sweep", "bad.yaml", "--out", "t.parquet", cwd=tmp_path), "bad.yaml", "surface.slope", "with a unit"
    )
