"""Issue 11's geometry and terrain keys: legs (body.leg_span/leg_height), tail pivot (tail.pivot_x/pivot_y)
and ground slope (surface.slope), in profiles, --set paths, table columns and validation."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import pytest

from tailright.errors import ProfileError, TailrightInputError
from tailright.profiles.load import load_robot, load_surface, load_tail
from tailright.profiles.overrides import apply_overrides, parse_override
from tailright.profiles.parameters import PARAMETER_PATHS, column_name, display_value, get_parameter
from tailright.profiles.schema import profile_data
from tailright.profiles.validation import validate
from tailright.profiles.variants import with_parameters

BODY = "  mass: 76.7 g\n  inertia: 583 g*cm^2\n  width: 7.5 cm\n  height: 4.5 cm\n"
PARTS = "shell: velociroach-shell\ntail: carbon-9cm\nmotor: pololu-hp-30\n"
TAIL = "mass: 0.8 g\ninertia: 135 g*cm^2\nlength: 9 cm\ncom_distance: 1.5 cm\n"


def test_paper_defaults_are_table_i_legs_a_centred_pivot_and_level_ground() -> None:
    robot, wood = load_robot("velociroach"), load_surface("wood")
    assert robot.body.leg_span is None and robot.body.leg_height is None, "left at the defaults in the profile"
    assert robot.body.leg_tip_span == pytest.approx(0.075), "leg span defaults to Table I's width 7.5 cm"
    assert robot.body.leg_tip_height == pytest.approx(0.0225), "leg height defaults to Table I's h / 2 = 2.25 cm"
    assert (robot.tail.pivot_x, robot.tail.pivot_y) == (0.0, 0.0), "the paper pivots the tail at the body C.o.M."
    assert wood.slope == 0.0, "the paper's surfaces are level"
    assert get_parameter(robot, wood, "body.leg_span") == pytest.approx(0.075), "--set paths read the value in use"
    assert get_parameter(robot, wood, "body.leg_height") == pytest.approx(0.0225)


def test_every_table_ii_surface_is_level() -> None:
    for name in ("wood", "polystyrene", "tile", "low-pile-carpet", "high-pile-carpet", "fixed-rocks", "loose-rocks"):
        assert load_surface(name).slope == 0.0, name


def test_keys_load_with_units(tmp_path: Path) -> None:
    robot_file = tmp_path / "robot.yaml"
    robot_file.write_text("body:\n" + BODY + "  leg_span: 6 cm\n  leg_height: 20 mm\n" + PARTS)
    robot = load_robot(robot_file)
    assert (robot.body.leg_span, robot.body.leg_height) == pytest.approx((0.06, 0.02))
    assert (robot.body.leg_tip_span, robot.body.leg_tip_height) == pytest.approx((0.06, 0.02))
    tail_file = tmp_path / "tail.yaml"
    tail_file.write_text(TAIL + "pivot_x: -1 cm\npivot_y: 5 mm\n")
    tail = load_tail(tail_file)
    assert (tail.pivot_x, tail.pivot_y) == pytest.approx((-0.01, 0.005)), "offsets of either sign"
    surface_file = tmp_path / "slope.yaml"
    surface_file.write_text("mu_body: 0.4\nmu_tail: 0.5\nslope: 10 deg\n")
    assert load_surface(surface_file).slope == pytest.approx(math.radians(10))


def test_surface_collection_defaults_apply_to_every_surface(tmp_path: Path) -> None:
    path = tmp_path / "hills.yaml"
    path.write_text(
        "defaults: {slope: 15 deg}\nsurfaces:\n  up: {mu_body: 0.4, mu_tail: 0.5}\n"
        "  down: {mu_body: 0.4, mu_tail: 0.5, slope: -5 deg}\n"
    )
    folder = tmp_path / "profiles"
    (folder / "surfaces").mkdir(parents=True)
    path.rename(folder / "surfaces" / "hills.yaml")
    assert load_surface("up", [folder]).slope == pytest.approx(math.radians(15)), "the collection default"
    assert load_surface("down", [folder]).slope == pytest.approx(math.radians(-5)), "an entry's own value wins"


@pytest.mark.parametrize(
    ("file", "text", "fragments"),
    [
        ("robot.yaml", "body:\n" + BODY + "  leg_height: -1 cm\n" + PARTS, ["body.leg_height", "positive"]),
        ("robot.yaml", "body:\n" + BODY + "  leg_span: 0 cm\n" + PARTS, ["body.leg_span", "positive"]),
        ("robot.yaml", "body:\n" + BODY + "  leg_span: 6 g\n" + PARTS, ["body.leg_span", "expected length"]),
        ("tail.yaml", TAIL + "pivot_y: 1\n", ["tail.pivot_y", "with a unit"]),
        ("slope.yaml", "mu_body: 0.4\nmu_tail: 0.5\nslope: 10\n", ["slope", "angle with a unit", "10 deg"]),
        ("slope.yaml", "mu_body: 0.4\nmu_tail: 0.5\nslope: 90 deg\n", ["slope", "between -90 deg and 90 deg"]),
        ("slope.yaml", "mu_body: 0.4\nmu_tail: 0.5\nslope: 3 cm\n", ["slope", "expected angle"]),
        ("slope.yaml", "mu_body: 0.4\nmu_tail: 0.5\nslop: 3 deg\n", ["slop", "did you mean 'slope'"]),
    ],
)
def test_bad_values_name_the_file_and_key(tmp_path: Path, file: str, text: str, fragments: list[str]) -> None:
    path = tmp_path / file
    path.write_text(text)
    loader = {"robot.yaml": load_robot, "tail.yaml": load_tail, "slope.yaml": load_surface}[file]
    with pytest.raises(TailrightInputError) as info:
        loader(path)
    message = str(info.value)
    assert "\n" not in message and file in message, message
    for fragment in fragments:
        assert fragment in message, (fragment, message)


def test_a_raised_pivot_that_puts_the_ground_out_of_reach_names_the_pivot(tmp_path: Path) -> None:
    robot, wood = load_robot("velociroach"), load_surface("wood")
    # l_t = 9 cm reaches r_h + h_c = 3.5 cm from the C.o.M.; from 5.5 cm higher it reaches only just not
    with pytest.raises(ProfileError, match=r"^--set: tail.pivot_y: .*r_h \+ h_c \+ pivot_y = 9 cm$"):
        apply_overrides(robot, wood, ["tail.pivot_y=5.5cm"])
    reached, _ = apply_overrides(robot, wood, ["tail.pivot_y=5.4cm"])
    assert reached.tail.pivot_y == pytest.approx(0.054), "a tail 9 cm long reaches 3.5 + 5.4 cm below its pivot"
    lowered, _ = apply_overrides(robot, wood, ["tail.pivot_y=-2cm", "tail.length=2cm"])
    assert lowered.tail.length == pytest.approx(0.02), "a lowered pivot lets a tail shorter than r_h + h_c reach"
    with pytest.raises(ProfileError, match=r"tail.length: .*r_h \+ h_c \+ pivot_y = 1.5 cm"):
        apply_overrides(robot, wood, ["tail.pivot_y=-2cm", "tail.length=1.5cm"])
    # the same rule from a file
    path = tmp_path / "robot.yaml"
    path.write_text(
        "body:\n"
        + BODY
        + "shell: velociroach-shell\ntail: {"
        + TAIL.strip().replace("\n", ", ")
        + ", pivot_y: 6 cm}\nmotor: pololu-hp-30\n"
    )
    with pytest.raises(ProfileError, match=r"robot.yaml: tail.pivot_y: .*cannot reach the ground"):
        load_robot(path)


def test_set_paths_take_units_and_refuse_a_bare_slope() -> None:
    assert parse_override("surface.slope=10deg") == ("surface.slope", pytest.approx(math.radians(10)))
    assert parse_override("surface.slope=-0.1 rad") == ("surface.slope", pytest.approx(-0.1))
    assert parse_override("tail.pivot_x=-1.5cm") == ("tail.pivot_x", pytest.approx(-0.015))
    assert parse_override("body.leg_height=2 cm") == ("body.leg_height", pytest.approx(0.02))
    with pytest.raises(
        TailrightInputError, match=r"^--set: surface.slope: expected an angle with a unit, e.g. '10 deg'"
    ):
        parse_override("surface.slope=10")
    robot, wood = load_robot("velociroach"), load_surface("wood")
    for text, key in [
        ("body.leg_span=-7cm", "body.leg_span"),
        ("body.leg_height=0cm", "body.leg_height"),
        ("surface.slope=-91deg", "surface.slope"),
    ]:
        with pytest.raises(ProfileError, match=rf"^--set: {key}: "):
            apply_overrides(robot, wood, [text])


def test_display_units_and_table_columns() -> None:
    expected = {
        "body.leg_span": ("length", "cm", "body_leg_span_cm"),
        "body.leg_height": ("length", "cm", "body_leg_height_cm"),
        "tail.pivot_x": ("length", "cm", "tail_pivot_x_cm"),
        "tail.pivot_y": ("length", "cm", "tail_pivot_y_cm"),
        "surface.slope": ("angle", "deg", "slope_deg"),
    }
    for path, (dimension, unit, column) in expected.items():
        assert PARAMETER_PATHS[path] == (dimension, unit), path
        assert column_name(path) == column, path
    assert display_value("surface.slope", math.radians(12.5)) == "12.5 deg"
    assert display_value("tail.pivot_y", 0.01) == "1 cm"


def test_with_parameters_sets_every_new_path() -> None:
    robot, wood = load_robot("velociroach"), load_surface("wood")
    values = {
        "body.leg_span": 0.06,
        "body.leg_height": 0.03,
        "tail.pivot_x": -0.01,
        "tail.pivot_y": 0.005,
        "surface.slope": math.radians(-20),
    }
    new_robot, new_surface = with_parameters(robot, wood, values)
    for path, value in values.items():
        assert get_parameter(new_robot, new_surface, path) == pytest.approx(value), path
    validate(new_robot, new_surface)


def test_profile_data_leaves_the_new_fields_out_only_at_their_defaults() -> None:
    """Sweep point ids hash this data: a profile that does not use legs, pivot or slope hashes as before."""
    robot, wood = load_robot("velociroach"), load_surface("wood")
    data = profile_data(robot)
    assert "leg_span" not in data["body"] and "leg_height" not in data["body"]
    assert "pivot_x" not in data["tail"] and "pivot_y" not in data["tail"]
    assert "slope" not in profile_data(wood)
    assert data["body"] == {k: v for k, v in dataclasses.asdict(robot.body).items() if v is not None}
    electrical = {"assumed_stall_current"}  # the electrical model's figures: hashed only with a drive
    motor = {k: v for k, v in dataclasses.asdict(robot.motor).items() if k not in electrical}
    assert data["motor"] == motor, "the other parts are asdict's data"
    moved, tilted = with_parameters(robot, wood, {"tail.pivot_y": 0.01, "surface.slope": 0.1, "body.leg_span": 0.07})
    assert profile_data(moved)["tail"]["pivot_y"] == 0.01
    assert profile_data(moved)["body"]["leg_span"] == 0.07
    assert profile_data(tilted)["slope"] == 0.1
