"""Aerial inertial-tail righting, the comparison model of Fig. 6a (Johnson, Libby et al. 2012)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tailright.physics.aerial import (
    aerial_righting,
    aerial_righting_ode,
    aerial_tail_inertia,
    end_mass_fraction,
    end_mass_from_fraction,
    relative_tail_angle,
    robot_mass,
)
from tailright.profiles.schema import Robot

TOLERANCE_MS = 3.0


def _ms(seconds: float) -> float:
    return seconds * 1e3


@pytest.mark.parametrize(("fraction", "paper_ms"), [(0.026, 223.0), (0.103, 146.0)])
def test_righting_time_matches_fig_6a_at_nine_cm(paper_robot: Robot, fraction: float, paper_ms: float):
    result = aerial_righting(paper_robot, end_mass_from_fraction(paper_robot, fraction))
    assert result.righted
    assert abs(_ms(result.righting_time) - paper_ms) <= TOLERANCE_MS, (
        f"paper II.D / Fig. 6a: about {paper_ms:g} ms at l_t = 9 cm with an end mass of {fraction:.1%} of the robot "
        f"mass; tolerance +/- {TOLERANCE_MS:g} ms; got {_ms(result.righting_time):.2f} ms"
    )


def test_end_mass_fraction_refers_to_the_robot_mass(paper_robot: Robot):
    assert robot_mass(paper_robot) == pytest.approx(77.5e-3), "paper abstract: a 77.5 g robot (m_b + m_t)"
    assert end_mass_from_fraction(paper_robot, 0.026) == pytest.approx(2.015e-3)
    assert end_mass_fraction(paper_robot, 8e-3) == pytest.approx(0.1032, abs=1e-4), "8 g is Fig. 6a's 10.3%"


@pytest.mark.parametrize("fraction", [0.026, 0.05, 0.103])
@pytest.mark.parametrize("length_cm", [5.0, 9.0, 15.0])
def test_closed_form_equals_the_ode(paper_robot: Robot, fraction: float, length_cm: float):
    mass = end_mass_from_fraction(paper_robot, fraction)
    closed = aerial_righting(paper_robot, mass, tail_length=length_cm / 100)
    ode = aerial_righting_ode(paper_robot, mass, tail_length=length_cm / 100)
    assert abs(_ms(closed.righting_time) - _ms(ode.righting_time)) < 0.01, (
        f"closed form {_ms(closed.righting_time):.6f} ms vs solve_ivp {_ms(ode.righting_time):.6f} ms; "
        "tolerance 0.01 ms"
    )
    assert closed.tail_revolutions == pytest.approx(ode.tail_revolutions, rel=1e-7)


def test_righting_time_falls_with_tail_length_and_end_mass(paper_robot: Robot):
    lengths = np.linspace(0.05, 0.15, 11)
    fractions = np.linspace(0.026, 0.103, 8)
    times = np.array(
        [
            [
                aerial_righting(paper_robot, end_mass_from_fraction(paper_robot, f), tail_length=lt).righting_time
                for f in fractions
            ]
            for lt in lengths
        ]
    )
    assert (np.diff(times, axis=0) < 0).all(), "paper II.D: for aerial righting t_r decreases as l_t increases"
    assert (np.diff(times, axis=1) < 0).all(), "paper II.D: for aerial righting t_r decreases as m_t increases"
    drop_short = times[0, 0] - times[5, 0]  # 5 -> 10 cm
    drop_long = times[5, 0] - times[10, 0]  # 10 -> 15 cm
    assert drop_short > drop_long, (
        f"paper II.D: 'greater effects on t_r for tails with l_t ranging from 5 cm to 10 cm'; "
        f"5->10 cm: -{_ms(drop_short):.1f} ms, 10->15 cm: -{_ms(drop_long):.1f} ms (2.6% end mass)"
    )


def test_light_or_short_tails_need_more_than_one_revolution(paper_robot: Robot):
    light = aerial_righting(paper_robot, end_mass_from_fraction(paper_robot, 0.026))
    heavy = aerial_righting(paper_robot, end_mass_from_fraction(paper_robot, 0.103))
    long_heavy = aerial_righting(paper_robot, end_mass_from_fraction(paper_robot, 0.103), tail_length=0.15)
    assert light.needs_multiple_revolutions and light.tail_revolutions == pytest.approx(2.333, abs=1e-3), (
        f"9 cm, 2.6%: the tail turns {light.tail_revolutions:.3f} times relative to the body"
    )
    # At 9 cm the 10.3% end mass is almost exactly where I_t = J_b (one relative turn).
    assert not heavy.needs_multiple_revolutions and heavy.tail_revolutions == pytest.approx(0.998, abs=1e-3)
    assert long_heavy.tail_revolutions < heavy.tail_revolutions < light.tail_revolutions


def test_body_and_tail_keep_zero_angular_momentum(paper_robot: Robot):
    result = aerial_righting(paper_robot, 4e-3)
    inertia = aerial_tail_inertia(paper_robot, 4e-3, paper_robot.tail.length)
    assert result.tail_inertia == pytest.approx(inertia)
    # theta_b = I_t / (J_b + I_t) |phi| at righting, and |phi| from the closed form reaches it exactly then.
    body_inertia = paper_robot.body.inertia
    phi = relative_tail_angle(result.righting_time, paper_robot.motor.no_load_speed, result.time_constant)
    assert inertia / (body_inertia + inertia) * phi == pytest.approx(math.pi, rel=1e-12)
    assert result.tail_revolutions == pytest.approx((body_inertia + inertia) / (2 * inertia), rel=1e-12)
    reduced = paper_robot.body.mass * 4e-3 / (paper_robot.body.mass + 4e-3)
    assert inertia == pytest.approx(reduced * paper_robot.tail.length**2), "eq. (11) reduced-mass term, point end mass"


def test_tail_rod_reading_is_far_from_the_paper(paper_robot: Robot):
    """Including the Table I rod (J_t 135 g cm^2) would give 171 ms, not 223 ms: Fig. 6a leaves it out."""
    with_rod = aerial_righting(paper_robot, end_mass_from_fraction(paper_robot, 0.026), include_tail_rod=True)
    assert _ms(with_rod.righting_time) == pytest.approx(170.7, abs=0.1)
    rod_only = aerial_tail_inertia(paper_robot, 0.0, paper_robot.tail.length, include_tail_rod=True)
    tail = paper_robot.tail
    mb = paper_robot.body.mass
    assert rod_only == pytest.approx(tail.inertia + mb * tail.mass / (mb + tail.mass) * tail.com_distance**2)


def test_no_end_mass_cannot_right(paper_robot: Robot):
    result = aerial_righting(paper_robot, 0.0)
    assert not result.righted and math.isinf(result.righting_time) and result.reason


@settings(max_examples=15, deadline=None)
@given(
    end_mass=st.floats(1e-4, 0.05),
    length=st.floats(0.02, 0.3),
    body_inertia=st.floats(1e-5, 1e-3),
    stall_torque=st.floats(5e-3, 0.2),
    no_load_speed=st.floats(10.0, 300.0),
)
def test_closed_form_matches_ode_for_random_robots(end_mass, length, body_inertia, stall_torque, no_load_speed):
    from tailright.profiles.schema import Body, Motor, Shell, Tail

    robot = Robot(
        name="random",
        body=Body(mass=0.08, inertia=body_inertia, width=0.07, height=0.04),
        shell=Shell(0.05, 0.03),
        tail=Tail(mass=1e-3, inertia=1e-6, length=length, com_distance=0.0),
        motor=Motor(name="m", stall_torque=stall_torque, no_load_speed=no_load_speed, voltage=3.7),
    )
    closed = aerial_righting(robot, end_mass)
    ode = aerial_righting_ode(robot, end_mass)
    assert closed.righting_time == pytest.approx(ode.righting_time, rel=1e-7)
    faster = aerial_righting(
        dataclasses.replace(robot, motor=dataclasses.replace(robot.motor, stall_torque=2 * stall_torque)), end_mass
    )
    assert faster.righting_time < closed.righting_time
