"""Sweeps of the tail drive (issue 12): controller and battery axes, controller.* / battery.* paths, its columns,
the compiled batch rows equal to the Python path's, and point ids of specs without a drive unchanged."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from tailright.sweep.models import terrestrial as terrestrial_model
from tailright.sweep.spec import parse_spec

DRIVE_COLUMNS = [
    name
    for name, _ in terrestrial_model._PHYSICAL_OUTPUTS[
        terrestrial_model._PHYSICAL_OUTPUTS.index(("attempts", "int64")) :
    ]
]


def _spec(text: str, tmp_path: Path):
    import yaml

    return parse_spec(yaml.safe_load(text), source=str(tmp_path / "spec.yaml"))


def test_controller_and_battery_are_profile_axes_and_their_values_parameter_paths(tmp_path: Path) -> None:
    spec = _spec(
        "model: terrestrial\nrobot: velociroach\nsurface: wood\noptions: {flight: physical}\n"
        "set: {controller: swing}\naxes:\n  battery: [ideal, lipo-1s-300mah]\n  controller.kp: [20 V/rad, 40 V/rad]\n",
        tmp_path,
    )
    points = list(spec.points())
    assert len(points) == 4 and len({p.point_id for p in points}) == 4
    resolved = [spec.resolve(p.values) for p in points]
    assert {r.controller.kp for r, _, _ in resolved} == {20.0, 40.0}
    assert {r.supply.name for r, _, _ in resolved} == {"ideal", "lipo-1s-300mah"}


def test_compiled_rows_equal_the_python_rows_with_each_controller(tmp_path: Path) -> None:
    spec = _spec(
        "model: terrestrial\nrobot: velociroach\nsurface: wood\noptions: {flight: physical}\n"
        "axes:\n  controller: [open-loop, swing, reflex]\n  surface: [wood, polystyrene]\n",
        tmp_path,
    )
    points = [spec.resolve(p.values) for p in spec.points()]
    from tailright.io import columns_to_rows

    batch = columns_to_rows(terrestrial_model.terrestrial_batch(points))  # (the cells a table holds)
    single = [terrestrial_model.terrestrial(*p) for p in points]
    for a, b in zip(batch, single, strict=True):
        for column in [*DRIVE_COLUMNS, "outcome", "righting_time_ms", "events"]:
            x, y = a[column], b[column]
            if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
                continue
            assert x == y, column
    swing = [row for row, p in zip(batch, points, strict=True) if p[0].controller.kind == "swing"]
    assert all(row["outcome"] == "righted" and row["battery_energy_J"] > 0 for row in swing)
    open_loop = [row for row, p in zip(batch, points, strict=True) if p[0].controller.kind == "open-loop"]
    assert all(row["battery_energy_J"] is None and row["attempts"] == 1 for row in open_loop)


def test_specs_without_a_drive_keep_their_point_ids(tmp_path: Path) -> None:
    """The paper motor's assumed stall current is left out of the hash of a robot without a drive."""
    base = "model: terrestrial\nrobot: velociroach\nsurface: wood\naxes:\n  tail.length: [9 cm]\n"
    plain = next(_spec(base, tmp_path).points()).point_id
    open_loop = next(_spec(base + "set: {controller: open-loop}\n", tmp_path).points()).point_id
    swing = next(_spec(base + "set: {controller: swing}\n", tmp_path).points()).point_id
    assert len({plain, open_loop, swing}) == 3
    from tailright.profiles.load import load_robot
    from tailright.profiles.schema import profile_data

    assert "assumed_stall_current" not in profile_data(load_robot("velociroach"))["motor"]


@pytest.mark.parametrize("path", ["controller.ki", "battery.internal_resistance"])
def test_drive_paths_name_their_columns(path: str, tmp_path: Path) -> None:
    value = "10 V/rad/s" if path == "controller.ki" else "0.1 ohm"
    spec = _spec(
        "model: terrestrial\nrobot: velociroach\nsurface: wood\noptions: {flight: physical}\n"
        f"set: {{controller: swing}}\naxes:\n  {path}: [{value}]\n",
        tmp_path,
    )
    columns = [p.column for g in spec.groups for p in g.paths]
    assert columns == ["controller_ki_V_rad_s" if path == "controller.ki" else "battery_internal_resistance_ohm"]
