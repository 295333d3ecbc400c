"""Profile loading: shipped profiles, Table I round trip, name/path resolution, overrides."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from tailright.errors import ProfileError, TailrightInputError
from tailright.profiles.load import (
    KINDS,
    list_profiles,
    load_any,
    load_motor,
    load_profile_of_kind,
    load_robot,
    load_surface,
    shipped_configs_dir,
)
from tailright.profiles.overrides import apply_overrides, parse_override
from tailright.units import parse_quantity

PAPER_SURFACES = {  # Table II: mu_body / mu_tail
    "wood": (0.4, 0.5),
    "polystyrene": (0.3, 0.3),
    "tile": (0.35, 0.45),
    "low-pile-carpet": (0.25, 1.0),
    "high-pile-carpet": (0.35, 1.0),
    "fixed-rocks": (0.35, 1.2),
    "loose-rocks": (0.35, 1.2),
}


def test_every_shipped_profile_loads() -> None:
    entries = [e for e in list_profiles() if e.origin == "shipped"]
    assert {e.kind for e in entries} == set(KINDS)
    for entry in entries:
        profile = load_profile_of_kind(entry.kind, entry.name)
        assert profile.name == entry.name, entry
        assert entry.source, f"{entry.kind} {entry.name} cites no source"


def test_shipped_configs_are_the_repository_configs_in_a_checkout() -> None:
    assert (shipped_configs_dir() / "robots" / "velociroach.yaml").is_file()


def test_velociroach_round_trips_table_i() -> None:
    robot = load_robot("velociroach")
    assert robot.body.mass == pytest.approx(0.0767), "m_b 76.7 g"
    assert robot.body.inertia == pytest.approx(5.83e-5), "J_b 583 g cm^2"
    assert (robot.body.width, robot.body.height) == pytest.approx((0.075, 0.045)), "(w, h) = (7.5, 4.5) cm"
    assert (robot.shell.major_radius, robot.shell.minor_radius) == pytest.approx((0.055, 0.035)), "(r_w, r_h)"
    assert robot.shell.offset == 0.0, "h_c = 0 cm"
    assert robot.tail.mass == pytest.approx(0.0008), "m_t 0.8 g"
    assert robot.tail.inertia == pytest.approx(1.35e-5), "J_t 135 g cm^2"
    assert (robot.tail.length, robot.tail.com_distance) == pytest.approx((0.09, 0.015)), "(l_t, l_G,t) = (9, 1.5) cm"
    assert robot.motor.stall_torque == pytest.approx(0.0295), "tau_s 29.5 mN m"
    assert robot.motor.no_load_speed == pytest.approx(77.0), "omega_nl 77 rad/s"
    assert robot.motor.voltage == pytest.approx(3.7), "3.7 V (section II.C)"
    assert robot.total_mass == pytest.approx(0.0775), "77.5 g total (section III.A)"
    assert robot.motor.peak_power == pytest.approx(0.57, abs=0.005), "0.57 W peak power (Table III)"


def test_rpm_is_accepted_for_speeds() -> None:
    assert parse_quantity("735 rpm", "angular_velocity") == pytest.approx(735 * 2 * math.pi / 60)
    assert parse_quantity("735 rpm", "angular_velocity") == pytest.approx(77.0, abs=0.05), "735 rpm ~ 77 rad/s"


def test_all_seven_table_ii_surfaces() -> None:
    for name, (mu_body, mu_tail) in PAPER_SURFACES.items():
        surface = load_surface(name)
        assert (surface.mu_body, surface.mu_tail) == (mu_body, mu_tail), f"{name}: Table II {mu_body}/{mu_tail}"
        assert "Table II" in surface.source and "inclined-plane" in surface.source


def test_user_folder_is_searched_before_shipped(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "surfaces").mkdir()
    (tmp_path / "surfaces" / "lab.yaml").write_text("name: wood\nmu_body: 0.9\nmu_tail: 0.9\n")
    assert load_surface("wood", [tmp_path]).mu_body == 0.9
    assert load_surface("wood").mu_body == 0.4
    monkeypatch.setenv("TAILRIGHT_PROFILES", str(tmp_path))
    assert load_surface("wood").mu_body == 0.9
    shadowed = [e for e in list_profiles(kind="surface") if e.name == "wood"]
    assert [(e.origin, e.shadowed) for e in shadowed] == [("user", False), ("shipped", True)]


def test_robot_with_inline_parts_and_relative_path(tmp_path: Path) -> None:
    (tmp_path / "tail.yaml").write_text("mass: 2 g\ninertia: 200 g*cm^2\nlength: 12 cm\ncom_distance: 6 cm\n")
    (tmp_path / "bot.yaml").write_text(
        "body: {mass: 50 g, inertia: 300 g*cm^2, width: 6 cm, height: 4 cm}\n"
        "shell: {major_radius: 4 cm, minor_radius: 3 cm}\n"
        "tail: ./tail.yaml\n"
        "motor: {profile: pololu-hp-6v-30, voltage: 3.7 V}\n"
    )
    robot = load_robot(str(tmp_path / "bot.yaml"))
    assert robot.name == "bot"
    assert robot.tail.length == pytest.approx(0.12)
    assert robot.motor.voltage == pytest.approx(3.7)
    assert robot.motor.stall_torque == pytest.approx(load_motor("pololu-hp-6v-30").stall_torque * 3.7 / 6)


def test_load_any_reports_kind_and_file() -> None:
    kind, motor, path = load_any("pololu-hp-30")
    assert (kind, motor.name, path.name) == ("motor", "pololu-hp-30", "pololu-hp-30.yaml")


def test_parse_override_with_units_inside_the_value() -> None:
    assert parse_override("tail.length=12cm") == ("tail.length", pytest.approx(0.12))
    assert parse_override("motor.stall_torque = 20mN*m") == ("motor.stall_torque", pytest.approx(0.02))
    assert parse_override("surface.mu_tail=0.8") == ("surface.mu_tail", 0.8)
    assert parse_override("body.inertia=583 g*cm^2") == ("body.inertia", pytest.approx(5.83e-5))


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        ("tail.lenght=12cm", "did you mean 'tail.length'"),
        ("tail.length=12 g", "expected length"),
        ("tail.length=12", "with a unit"),
        ("surface.mu_tail=0.8 m", "plain number"),
        ("tail.length", "PATH=VALUE"),
        ("tail.length=", "missing value"),
    ],
)
def test_bad_override_is_a_clear_error(text: str, fragment: str) -> None:
    with pytest.raises(TailrightInputError, match="--set") as info:
        parse_override(text)
    assert fragment in str(info.value)


def test_apply_overrides_in_order_and_revalidates() -> None:
    robot, surface = load_robot("velociroach"), load_surface("wood")
    new_robot, new_surface = apply_overrides(robot, surface, ["tail.length=12cm", "surface.mu_tail=0.8"])
    assert new_robot.tail.length == pytest.approx(0.12) and new_surface.mu_tail == 0.8
    assert robot.tail.length == pytest.approx(0.09), "originals are untouched (frozen)"
    volted, _ = apply_overrides(robot, surface, ["motor.voltage=7.4V"])
    assert volted.motor.stall_torque == pytest.approx(0.059), "motor.voltage scales the motor linearly"
    with pytest.raises(ProfileError, match=r"--set: tail.length: .*too short"):
        apply_overrides(robot, surface, ["tail.length=3cm"])
