"""Controller and battery profiles (issue 12): loading, robot keys, provenance, hashing."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest

from tailright.errors import TailrightInputError
from tailright.profiles.load import load_battery, load_controller, load_robot, load_surface, shipped_configs_dir
from tailright.profiles.overrides import apply_overrides
from tailright.profiles.parameters import get_parameter
from tailright.profiles.schema import profile_data
from tailright.profiles.variants import with_component


def test_shipped_controllers_and_battery() -> None:
    swing, reflex, open_loop = load_controller("swing"), load_controller("reflex"), load_controller("open-loop")
    assert (swing.kind, reflex.kind, open_loop.kind) == ("swing", "reflex", "open-loop")
    assert swing.battery is not None and swing.battery.name == "lipo-1s-300mah"
    assert open_loop.battery is None and not open_loop.closed_loop
    assert reflex.period == pytest.approx(0.4)
    assert reflex.amplitude == pytest.approx(2.0943951, rel=1e-6)  # 120 deg
    assert reflex.centre == pytest.approx(1.5707963, rel=1e-6)  # 90 deg
    lipo = load_battery("lipo-1s-300mah")
    assert lipo.voltage == 3.7 and lipo.capacity == pytest.approx(1080.0) and "internal_resistance" in lipo.assumed


def test_a_robot_file_may_name_its_controller_and_battery(tmp_path: Path) -> None:
    robots = tmp_path / "robots"
    robots.mkdir()
    text = (shipped_configs_dir() / "robots" / "velociroach.yaml").read_text()
    (robots / "tailed.yaml").write_text(
        text.replace("name: velociroach", "name: tailed") + "controller: swing\nbattery: ideal\n"
    )
    robot = load_robot(robots / "tailed.yaml")
    assert robot.controller.kind == "swing" and robot.supply.name == "ideal" and robot.has_drive


def test_the_battery_in_use_and_its_paths() -> None:
    robot = with_component(load_robot("velociroach"), "controller", load_controller("swing"))
    wood = load_surface("wood")
    assert robot.battery is None and robot.supply.name == "lipo-1s-300mah"
    assert get_parameter(robot, wood, "battery.internal_resistance") == pytest.approx(0.3)
    changed, _ = apply_overrides(robot, wood, ["battery.internal_resistance=0.1ohm", "controller.kd=0.2V*s/rad"])
    assert changed.battery.internal_resistance == pytest.approx(0.1) and changed.controller.kd == pytest.approx(0.2)
    assert "internal_resistance" not in changed.battery.assumed  # a --set value is no longer the assumption


def test_open_loop_without_a_battery_has_no_drive_and_hashes_without_the_electrical_figures() -> None:
    plain = load_robot("velociroach")
    open_loop = with_component(plain, "controller", load_controller("open-loop"))
    swing = with_component(plain, "controller", load_controller("swing"))
    assert not plain.has_drive and not open_loop.has_drive and swing.has_drive
    assert "assumed_stall_current" not in profile_data(open_loop)["motor"]
    assert profile_data(swing)["motor"]["assumed_stall_current"] == pytest.approx(0.925)
    assert profile_data(swing)["controller"]["kind"] == "swing"
    limited = dataclasses.replace(open_loop, controller=dataclasses.replace(open_loop.controller, current_limit=1.0))
    assert limited.has_drive


def test_the_gains_need_their_units() -> None:
    with pytest.raises(TailrightInputError, match="unit"):
        apply_overrides(
            with_component(load_robot("velociroach"), "controller", load_controller("swing")),
            load_surface("wood"),
            ["controller.ki=5"],
        )
