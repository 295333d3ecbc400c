"""motor-size and the body mass: a candidate replaces the robot's own motor, whose mass m_b includes (issue 16)."""

from __future__ import annotations

import dataclasses
import json
import subprocess
from pathlib import Path

import pytest

from tailright.design.motor_size import SizingOptions, size_motors, surface_requirements
from tailright.profiles.load import load_motor, load_robot, load_surface
from tests.cli.helpers import run_cli


@pytest.fixture(scope="module")
def robot():
    return load_robot("velociroach")


@pytest.fixture(scope="module")
def wood():
    return load_surface("wood")


def test_the_stock_motor_changes_nothing(robot, wood) -> None:
    sizing = size_motors(robot, [wood], [robot.motor], SizingOptions())
    (evaluation,) = sizing.catalog
    assert evaluation.body_mass_change == 0.0
    assert evaluation.required_torque == surface_requirements(robot, [wood])[0].required_torque
    assert sizing.body_mass == 0.0767 and sizing.motor == "pololu-hp-30" and sizing.motor_mass == pytest.approx(0.010)


def test_a_heavier_motor_raises_the_body_mass_and_the_required_torque(robot, wood) -> None:
    heavy = dataclasses.replace(load_motor("pololu-hp-6v-30"), name="heavy", mass=0.025)
    same = load_motor("pololu-hp-6v-30")
    sizing = size_motors(robot, [wood], [heavy, same], SizingOptions())
    by_name = {e.motor.name: e for e in sizing.catalog}
    assert by_name["heavy"].body_mass_change == pytest.approx(0.015, rel=1e-12), "25 g - 10 g"
    assert by_name["pololu-hp-6v-30"].body_mass_change == 0.0
    heavier_robot = dataclasses.replace(robot, body=dataclasses.replace(robot.body, mass=robot.body.mass + 0.015))
    expected = surface_requirements(heavier_robot, [wood])[0].required_torque
    assert by_name["heavy"].required_torque == pytest.approx(expected, rel=1e-12)
    assert by_name["heavy"].required_torque > by_name["pololu-hp-6v-30"].required_torque
    assert by_name["heavy"].to_row()["body_mass_change_g"] == pytest.approx(15.0)


def test_an_unknown_motor_mass_is_an_unknown_change(robot, wood) -> None:
    mystery = dataclasses.replace(load_motor("pololu-hp-6v-30"), name="mystery", mass=None)
    (evaluation,) = size_motors(robot, [wood], [mystery], SizingOptions()).catalog
    assert evaluation.body_mass_change is None and evaluation.to_row()["body_mass_change_g"] is None


def test_cli_shows_the_mass_and_the_body_mass_change(tmp_path: Path) -> None:
    (tmp_path / "motors").mkdir()
    (tmp_path / "motors" / "heavy-30.yaml").write_text(
        "name: heavy-30\nstall_torque: 40 mN*m\nno_load_speed: 80 rad/s\nvoltage: 3.7 V\ngear_ratio: 30\nmass: 25 g\n"
    )

    def run(*args: str) -> subprocess.CompletedProcess[str]:
        return run_cli("motor-size", "-s", "wood", "--profiles", str(tmp_path), *args)

    text = run()
    assert text.returncode == 0, text.stderr
    assert "body mass m_b 76.7 g with its own motor pololu-hp-30 (10 g)" in text.stdout
    row = next(line for line in text.stdout.splitlines() if " heavy-30 " in line)
    assert " 25 " in row and "+15" in row, row
    data = json.loads(run("--json").stdout)
    assert data["body_mass_g"] == pytest.approx(76.7) and data["robot_motor_mass_g"] == pytest.approx(10.0)
    rows = {r["motor"]: r for r in data["motors"]}
    assert rows["heavy-30"]["body_mass_change_g"] == pytest.approx(15.0)
    assert rows["pololu-hp-30"]["body_mass_change_g"] == 0.0
