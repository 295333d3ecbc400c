"""Motor catalog: the paper's motor, the Pololu lines, provenance, voltage scaling and re-gearing."""

from __future__ import annotations

import pytest

from tailright.profiles.catalog import catalog, gear_ratio_family, motor_line, provenance
from tailright.profiles.load import load_motor
from tailright.units import parse_quantity

POLOLU_RATIOS = [4.995, 9.96, 29.86, 51.45, 75.81, 100.37, 150.58, 210.59, 248.98, 297.92, 986.41]
# Published LP 6V figures (Pololu datasheet Rev 2.0): ratio -> (no-load RPM, stall torque kgf*mm).
LP_6V = {
    29.86: (450, 2.9),
    51.45: (270, 4.4),
    75.81: (180, 6.4),
    100.37: (130, 7.4),
    150.58: (90, 11),
    210.59: (65, 16),
    248.98: (54, 17),
    297.92: (45, 20),
    986.41: (13, 55),
}
LP_SPEED_LOW = {4.995: 2500, 9.96: 1300}
HP_ANCHORS = {75.81: (450, 1.0), 100.37: (330, 1.3)}  # HPCB 12V product pages at 12 V: RPM, kgf*cm


def test_paper_motor_is_table_i() -> None:
    motor = load_motor("pololu-hp-30")
    assert motor.stall_torque == pytest.approx(0.0295), "Table I tau_s 29.5 mN m"
    assert motor.no_load_speed == pytest.approx(77.0), "Table I omega_nl 77 rad/s"
    assert motor.voltage == pytest.approx(3.7) and motor.rated_voltage == pytest.approx(6.0)
    assert motor.gear_ratio == pytest.approx(29.86)
    assert motor.stall_current is None, "not published for 3.7 V: unknown, not invented"
    assert {"stall_torque", "no_load_speed", "voltage"} <= set(motor.published)
    assert "Table I" in motor.source


def test_hp_6v_line_has_every_pololu_ratio_at_6_v() -> None:
    line = motor_line("pololu-micro-metal-hp-6v")
    assert [m.gear_ratio for m in line] == POLOLU_RATIOS
    for motor in line:
        assert motor.voltage == 6.0 and motor.rated_voltage == 6.0
        assert motor.mass == pytest.approx(0.010), "~10 g (Pololu datasheet)"
        assert motor.stall_current == pytest.approx(1.5), "2 x 0.75 A of the HPCB 12V twin"
        assert provenance(motor)["stall_torque"] == "derived"
        assert provenance(motor)["gear_ratio"] == "published"
    assert load_motor("pololu-hp-30") not in line, "the 3.7 V paper motor is not a rated-voltage line entry"


def test_hp_6v_derived_values_follow_their_documented_rule() -> None:
    """The YAML numbers equal: nearest anchor x LP(g) / LP(anchor); 5:1 and 10:1 re-geared from 29.86:1."""
    kgfcm = parse_quantity("1 kgf*cm", "torque")
    rpm = parse_quantity("1 rpm", "angular_velocity")
    for motor in motor_line("pololu-micro-metal-hp-6v"):
        ratio = motor.gear_ratio
        anchor = 75.81 if ratio <= 75.81 else 100.37
        speed_a, torque_a = HP_ANCHORS[anchor]
        lp_speed = LP_6V.get(ratio, (LP_SPEED_LOW.get(ratio), None))[0]
        speed = speed_a * lp_speed / LP_6V[anchor][0]
        if ratio in LP_6V:
            torque = torque_a * LP_6V[ratio][1] / LP_6V[anchor][1]
        else:
            torque = HP_ANCHORS[75.81][1] * LP_6V[29.86][1] / LP_6V[75.81][1] * ratio / 29.86
        assert motor.no_load_speed == pytest.approx(speed * rpm, rel=0.005), motor.name
        assert motor.stall_torque == pytest.approx(torque * kgfcm, rel=0.005), motor.name


def test_published_lines_mark_everything_published() -> None:
    for motor in catalog(line="pololu-micro-metal-lp-6v") + catalog(line="pololu-micro-metal-hpcb-12v"):
        origin = provenance(motor)
        assert all(origin[f] == "published" for f in ("stall_torque", "no_load_speed", "stall_current")), motor.name


def test_voltage_scaling_is_linear() -> None:
    motor = load_motor("pololu-hp-6v-30")
    half = motor.at_voltage(3.0)
    assert half.stall_torque == pytest.approx(motor.stall_torque / 2)
    assert half.no_load_speed == pytest.approx(motor.no_load_speed / 2)
    assert half.stall_current == pytest.approx(0.75)
    assert half.peak_power == pytest.approx(motor.peak_power / 4), "power scales with V^2"
    changed = {"stall_torque", "no_load_speed", "stall_current", "voltage"}
    assert not changed & set(half.published), "the re-evaluated figures are derived"
    assert set(half.published) == set(motor.published) - changed, "the others stay published"
    assert provenance(half)["gear_ratio"] == provenance(motor)["gear_ratio"] == "published"


def test_regearing_trades_speed_for_torque() -> None:
    motor = load_motor("pololu-hp-6v-30")
    family = gear_ratio_family(motor, [29.86 * 2, 29.86 / 2])
    assert family[0].stall_torque == pytest.approx(2 * motor.stall_torque)
    assert family[0].no_load_speed == pytest.approx(motor.no_load_speed / 2)
    assert family[1].no_load_speed == pytest.approx(2 * motor.no_load_speed)
    lossy = motor.with_gear_ratio(59.72, gearbox_efficiency=0.5)
    assert lossy.stall_torque == pytest.approx(motor.stall_torque), "x2 ratio at half efficiency"
    assert family[0].peak_power == pytest.approx(motor.peak_power), "an ideal gearbox keeps the power"
    origin, before = provenance(family[0]), provenance(motor)
    assert before["voltage"] == before["rated_voltage"] == before["mass"] == "published"
    assert origin["voltage"] == origin["rated_voltage"] == "published", "the motor side is unchanged"
    assert origin["stall_current"] == before["stall_current"], "unchanged by the gearbox, and so is its origin"
    assert origin["gear_ratio"] == origin["mass"] == "derived", "a gearbox nobody published (same mass assumed)"
