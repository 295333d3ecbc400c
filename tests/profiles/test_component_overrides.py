"""Swapping a robot's motor, tail or shell for another profile: ``--set motor=NAME|PATH`` (issue 16).

A robot's ``body.mass`` includes its motor, so a motor swap changes the body mass by the
difference of the motor masses; the stock motor gives exactly the paper's robot.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from tests.cli.helpers import assert_input_error, run_cli

from tailright.errors import TailrightInputError
from tailright.profiles.load import load_motor, load_robot, load_surface, load_tail
from tailright.profiles.overrides import apply_overrides, parse_override
from tailright.profiles.variants import motor_mass_change, with_component

HEAVY_MOTOR = (
    "name: heavy-30\nstall_torque: 40 mN*m\nno_load_speed: 80 rad/s\nvoltage: 3.7 V\ngear_ratio: 30\nmass: 25 g\n"
)
UNKNOWN_MASS_MOTOR = "name: mystery\nstall_torque: 40 mN*m\nno_load_speed: 80 rad/s\nvoltage: 3.7 V\n"


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    (tmp_path / "motors").mkdir()
    (tmp_path / "motors" / "heavy-30.yaml").write_text(HEAVY_MOTOR)
    (tmp_path / "motors" / "mystery.yaml").write_text(UNKNOWN_MASS_MOTOR)
    return tmp_path


def test_set_motor_to_a_catalog_name_swaps_the_motor() -> None:
    robot, _ = apply_overrides(load_robot("velociroach"), load_surface("wood"), ["motor=pololu-hp-6v-30"])
    assert robot.motor == load_motor("pololu-hp-6v-30")
    assert robot.body.mass == load_robot("velociroach").body.mass, "both motors weigh 10 g: body mass unchanged"


def test_the_stock_motor_gives_exactly_the_paper_robot() -> None:
    stock = load_robot("velociroach")
    assert motor_mass_change(stock, stock.motor) == 0.0
    swapped, _ = apply_overrides(stock, load_surface("wood"), ["motor=pololu-hp-30"])
    assert swapped == stock, "swapping in the stock motor must change nothing, bit for bit"
    assert swapped.body.mass == 0.0767, "m_b 76.7 g, Table I"


def test_a_heavier_motor_adds_its_mass_difference_to_the_body(folder: Path) -> None:
    stock = load_robot("velociroach")
    robot, _ = apply_overrides(stock, load_surface("wood"), ["motor=heavy-30"], [folder])
    assert robot.motor.name == "heavy-30"
    assert robot.body.mass == pytest.approx(0.0767 + 0.015, rel=1e-12), "76.7 g - 10 g stock motor + 25 g"
    assert robot.total_mass == pytest.approx(0.0767 + 0.015 + 0.0008, rel=1e-12)
    assert robot.body.inertia == stock.body.inertia, "the motor sits at the pivot (body C.o.M.): J_b unchanged"


def test_a_motor_file_path_works_and_is_relative_to_the_cwd(folder: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(folder)
    robot, _ = apply_overrides(load_robot("velociroach"), load_surface("wood"), ["motor=motors/heavy-30.yaml"])
    assert robot.motor.stall_torque == pytest.approx(0.040)


def test_an_unknown_motor_mass_leaves_the_body_mass_alone(folder: Path) -> None:
    stock = load_robot("velociroach")
    mystery = load_motor("mystery", [folder])
    assert motor_mass_change(stock, mystery) is None
    assert with_component(stock, "motor", mystery).body.mass == stock.body.mass


def test_later_overrides_apply_to_the_new_motor_in_order() -> None:
    robot, _ = apply_overrides(
        load_robot("velociroach"),
        load_surface("wood"),
        ["motor=pololu-hp-6v-30", "motor.gear_ratio=100.37", "motor.voltage=3.7 V"],
    )
    base = load_motor("pololu-hp-6v-30")
    expected = base.with_gear_ratio(100.37).at_voltage(3.7)
    assert robot.motor == expected
    # swapping after an override replaces the overridden motor
    robot, _ = apply_overrides(
        load_robot("velociroach"), load_surface("wood"), ["motor.stall_torque=50 mN*m", "motor=pololu-hp-30"]
    )
    assert robot.motor.stall_torque == pytest.approx(0.0295)


def test_tail_and_shell_swaps_and_the_result_is_validated(tmp_path: Path) -> None:
    (tmp_path / "tails").mkdir()
    (tmp_path / "shells").mkdir()
    (tmp_path / "tails" / "long.yaml").write_text(
        "mass: 1.2 g\ninertia: 300 g*cm^2\nlength: 14 cm\ncom_distance: 2 cm\n"
    )
    (tmp_path / "shells" / "tall.yaml").write_text("major_radius: 10 cm\nminor_radius: 9.5 cm\n")
    stock, wood = load_robot("velociroach"), load_surface("wood")
    robot, _ = apply_overrides(stock, wood, ["tail=long"], [tmp_path])
    assert robot.tail == load_tail("long", [tmp_path]) and robot.body == stock.body
    robot, _ = apply_overrides(stock, wood, ["shell=tall", "tail=long"], [tmp_path])
    assert robot.shell.minor_radius == pytest.approx(0.095)
    with pytest.raises(TailrightInputError, match=r"--set: tail.length: the tail \(9 cm\) is too short"):
        apply_overrides(stock, wood, ["shell=tall"], [tmp_path])


@pytest.mark.parametrize(
    ("override", "fragment"),
    [
        (
            "motor=pololu-hp-6v-3",
            "--set: motor: unknown motor profile 'pololu-hp-6v-3'; did you mean 'pololu-hp-6v-30'?",
        ),
        ("motr=pololu-hp-30", "--set: motr: unknown parameter path (did you mean 'motor'?)"),
        ("tail=carbon-99cm", "--set: tail: unknown tail profile 'carbon-99cm'; did you mean 'carbon-9cm'?"),
        ("motor.gear_ratio=0", "--set: motor.gear_ratio: expected a positive gear ratio"),
    ],
)
def test_bad_component_overrides_are_one_line(override: str, fragment: str) -> None:
    with pytest.raises(TailrightInputError) as info:
        apply_overrides(load_robot("velociroach"), load_surface("wood"), [override])
    assert fragment in str(info.value)


def test_parse_override_returns_component_references_as_text() -> None:
    assert parse_override("motor = pololu-hp-6v-30") == ("motor", "pololu-hp-6v-30")
    assert parse_override("motor.gear_ratio=50") == ("motor.gear_ratio", 50.0)


@pytest.mark.parametrize(
    ("command", "motor_key"),
    [
        (["simulate"], None),
        (["quasi-static"], None),
        (["aerial", "--tail-end-mass", "2g"], "motor"),
    ],
)
def test_cli_commands_take_set_motor(command: list[str], motor_key: str | None, folder: Path) -> None:
    """Every command resolves --set through the same loader; a user-folder motor by name, with --profiles."""
    stock = run_cli(*command, "--json")
    swapped = run_cli(*command, "--set", "motor=heavy-30", "--profiles", str(folder), "--json")
    assert stock.returncode == 0 and swapped.returncode == 0, swapped.stderr
    stock_data, swapped_data = json.loads(stock.stdout), json.loads(swapped.stdout)
    assert stock_data != swapped_data, "a 40 mN*m, 25 g motor must change the result"
    if motor_key:
        assert swapped_data[motor_key] == "heavy-30"


def test_cli_profiles_show_with_set_motor() -> None:
    result = run_cli("profiles", "show", "velociroach", "--set", "motor=pololu-hp-6v-100", "--json")
    assert result.returncode == 0, result.stderr
    rows = {row["path"]: row for row in json.loads(result.stdout)["parameters"]}
    assert rows["motor.gear_ratio"]["value"] == pytest.approx(100.37)
    assert rows["body.mass"]["value"] == pytest.approx(76.7)


def test_cli_unknown_motor_is_one_line_exit_2() -> None:
    assert_input_error(
        run_cli("simulate", "--set", "motor=pololu-hp-6v-3"), "--set", "motor", "did you mean 'pololu-hp-6v-30'"
    )
