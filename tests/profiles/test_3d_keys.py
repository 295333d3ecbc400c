"""Issue 26's 3D geometry keys: in profiles, --set paths and validation; left out of profile data (point ids)
at their defaults, so the committed tables keep their ids."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from tailright.errors import ProfileError
from tailright.profiles.load import load_robot, load_shell, load_surface, load_tail
from tailright.profiles.parameters import PARAMETER_PATHS, column_name
from tailright.profiles.schema import profile_data
from tailright.profiles.variants import with_parameters

KEYS = (
    "shell.length",
    "shell.end_radius",
    "tail.mount_x",
    "tail.shaft_tilt",
    "body.inertia_xx",
    "body.inertia_yy",
    "body.leg_base",
)


def test_the_3d_keys_are_parameter_paths_with_columns() -> None:
    for key in KEYS:
        assert key in PARAMETER_PATHS
    assert column_name("tail.shaft_tilt") == "tail_shaft_tilt_deg"
    assert column_name("shell.end_radius") == "shell_end_radius_cm"


def test_at_their_defaults_the_3d_keys_leave_the_profile_data_unchanged() -> None:
    robot = load_robot("velociroach")
    data = profile_data(robot)
    for part, keys in (("shell", ("length", "end_radius")), ("tail", ("mount_x", "shaft_tilt"))):
        assert not set(keys) & set(data[part]), (part, data[part])
    assert not {"inertia_xx", "inertia_yy", "leg_base"} & set(data["body"])
    moved, _ = with_parameters(robot, load_surface("wood"), {"tail.mount_x": 0.05})
    assert profile_data(moved)["tail"]["mount_x"] == 0.05


def test_profile_files_take_the_3d_keys_with_units(tmp_path: Path) -> None:
    shell = tmp_path / "shell.yaml"
    shell.write_text("major_radius: 5.5 cm\nminor_radius: 3.5 cm\nlength: 12 cm\nend_radius: 2 cm\n")
    loaded = load_shell(str(shell))
    assert (loaded.length, loaded.end_radius) == (pytest.approx(0.12), pytest.approx(0.02))
    tail = tmp_path / "tail.yaml"
    tail.write_text(
        "mass: 0.8 g\ninertia: 135 g*cm^2\nlength: 9 cm\ncom_distance: 1.5 cm\nmount_x: -5 cm\nshaft_tilt: 10 deg\n"
    )
    loaded_tail = load_tail(str(tail))
    assert loaded_tail.mount_x == pytest.approx(-0.05)
    assert loaded_tail.shaft_tilt == pytest.approx(math.radians(10.0))


@pytest.mark.parametrize(
    ("values", "key", "fragment"),
    [
        ({"shell.length": 0.1, "shell.end_radius": 0.06}, "shell.end_radius", "do not fit"),
        ({"tail.shaft_tilt": math.radians(95.0)}, "tail.shaft_tilt", "below 90 deg"),
        ({"shell.end_radius": -0.01}, "shell.end_radius", "non-negative"),
        ({"body.leg_base": -0.01}, "body.leg_base", "positive"),
        ({"body.inertia_xx": 0.0}, "body.inertia_xx", "positive"),
    ],
)
def test_bad_3d_values_name_the_key(values: dict[str, float], key: str, fragment: str) -> None:
    with pytest.raises(ProfileError, match=fragment) as caught:
        with_parameters(load_robot("velociroach"), load_surface("wood"), values)
    assert caught.value.key == key
