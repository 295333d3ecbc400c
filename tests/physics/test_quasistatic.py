"""Quasi-static torque requirement, section II.C and Fig. 4 of Casarez & Fearing."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import assume, example, given, settings

from tailright.physics.geometry import contact_offset_eq4, support_height
from tailright.physics.quasistatic import (
    com_offset,
    critical_angle,
    quasi_static_state,
    quasi_static_torque,
    tail_contact_angle,
)
from tailright.profiles.schema import GRAVITY, Body, Motor, Robot, Shell, Surface, Tail

from .quasistatic_helpers import cross, robots_and_surfaces

TAIL_LENGTHS_CM = range(5, 16)
FRICTIONS = (0.0, 0.5, 1.0)
MN_M = 1e3  # N m -> mN m for messages


def _with_tail_length(robot: Robot, length_cm: float) -> Robot:
    return dataclasses.replace(robot, tail=dataclasses.replace(robot.tail, length=length_cm / 100))


def _with_shell(robot: Robot, minor_radius_cm: float, offset_cm: float) -> Robot:
    shell = dataclasses.replace(robot.shell, minor_radius=minor_radius_cm / 100, offset=offset_cm / 100)
    return dataclasses.replace(robot, shell=shell)


def _uniform(mu: float) -> Surface:
    return Surface(name=f"mu={mu}", mu_body=mu, mu_tail=mu)


@pytest.fixture(scope="module")
def fig_4a(paper_robot: Robot) -> dict[tuple[int, float], object]:
    robot = paper_robot
    return {
        (length, mu): quasi_static_torque(_with_tail_length(robot, length), _uniform(mu))
        for length in TAIL_LENGTHS_CM
        for mu in FRICTIONS
    }


def _torques(fig_4a, mu: float, lengths=TAIL_LENGTHS_CM) -> list[float]:
    return [fig_4a[length, mu].required_torque for length in lengths]


def _table(values: list[float]) -> str:
    return ", ".join(f"{v * MN_M:.2f}" for v in values) + " mN m"


# ----------------------------------------------------------------------------- Fig. 4a


def test_torque_rises_with_friction_at_every_tail_length(fig_4a):
    for length in TAIL_LENGTHS_CM:
        torques = [fig_4a[length, mu].required_torque for mu in FRICTIONS]
        assert torques[0] < torques[1] < torques[2], (
            f"paper Fig. 4a: 'the tail torque required increases with mu' (strictly, at l_t = {length} cm); "
            f"got {_table(torques)} for mu = {FRICTIONS}"
        )


def test_torque_rises_with_tail_length_without_friction(fig_4a):
    torques = _torques(fig_4a, 0.0)
    assert all(np.diff(torques) > 0), (
        f"paper Fig. 4a: 'for mu = 0, torque required increases with tail length' (strictly, 5-15 cm); "
        f"got {_table(torques)}"
    )


def test_torque_falls_with_tail_length_at_high_friction(fig_4a):
    torques = _torques(fig_4a, 1.0)
    assert all(np.diff(torques) < 0), (
        f"paper Fig. 4a: 'for mu = 1 the relationship is inverted: shorter tails need more torque' "
        f"(strictly, 5-15 cm); got {_table(torques)}"
    )


def test_tail_length_matters_little_at_moderate_friction(fig_4a):
    feasible = range(6, 16)  # the 5 cm tail cannot reach the ground past 57 deg, see below
    spread = {mu: np.ptp(_torques(fig_4a, mu, feasible)) for mu in FRICTIONS}
    mean = float(np.mean(_torques(fig_4a, 0.5, feasible)))
    assert spread[0.5] < 0.05 * mean, (
        f"paper Fig. 4a: 'for mu = 0.5 tail length has a relatively minor effect'; tolerance: spread over 6-15 cm "
        f"below 5% of the mean; got {_table(_torques(fig_4a, 0.5, feasible))}"
    )
    assert spread[0.5] < 0.25 * min(spread[0.0], spread[1.0]), (
        f"paper Fig. 4a: tail length matters far less at mu = 0.5 than at mu = 0 or 1; tolerance: under a quarter "
        f"of their spread; spreads (mN m): { {mu: round(v * MN_M, 2) for mu, v in spread.items()} }"
    )


def test_five_cm_tail_cannot_reach_the_ground_up_to_the_critical_angle(fig_4a):
    result = fig_4a[5, 0.5]
    # h reaches l_t where r_h^2 + (r_w^2 - r_h^2) sin^2 = l_t^2: sin^2 = (25 - 12.25) / 18.
    expected = math.asin(math.sqrt((25 - 12.25) / 18))
    assert not result.feasible and not result.tail_reaches, "a 5 cm tail is shorter than r_w = 5.5 cm"
    assert result.reach_angle == pytest.approx(expected, abs=1e-9), (
        f"tail stands vertical where h(theta_b) = l_t: {math.degrees(expected):.2f} deg; "
        f"got {math.degrees(result.reach_angle):.2f} deg"
    )
    assert all(fig_4a[length, mu].feasible for length in range(6, 16) for mu in FRICTIONS)


def test_paper_motor_suffices_at_nine_cm_for_every_friction(fig_4a, paper_robot):
    stall = paper_robot.motor.stall_torque
    for mu in FRICTIONS:
        result = fig_4a[9, mu]
        assert result.feasible and result.required_torque < stall, (
            f"paper II.C: the 29.5 mN m motor 'provides enough torque to quasi-statically self-right over the range "
            f"of considered friction conditions' (l_t = 9 cm); mu = {mu}: "
            f"needs {result.required_torque * MN_M:.2f} mN m"
        )
        assert result.shell_in_cone, f"mu = {mu}: the shell should roll without slip (static force inside its cone)"


def test_critical_angle_lies_just_past_ninety_degrees_for_the_paper_robot(paper_robot):
    angle = critical_angle(paper_robot)
    assert math.radians(90) < angle < math.radians(91), (
        f"edge pivot past 90 deg; the tail's weight holds the system C.o.M. right of the edge a little longer; "
        f"got {math.degrees(angle):.3f} deg"
    )
    assert com_offset(paper_robot, angle) == pytest.approx(0.0, abs=1e-12)


# ----------------------------------------------------------------------------- Fig. 4b

MINOR_RADII_CM = (2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5)
OFFSETS_CM = (0.0, 0.5, 1.0, 1.5, 2.0)


@pytest.fixture(scope="module")
def fig_4b(paper_robot: Robot) -> dict[tuple[float, float], float]:
    robot = paper_robot
    return {
        (r_h, h_c): quasi_static_torque(_with_shell(robot, r_h, h_c), _uniform(0.5)).required_torque
        for r_h in MINOR_RADII_CM
        for h_c in OFFSETS_CM
    }


def test_torque_falls_as_the_shell_gets_taller(fig_4b):
    for h_c in OFFSETS_CM:
        torques = [fig_4b[r_h, h_c] for r_h in MINOR_RADII_CM]
        assert all(np.diff(torques) < 0), (
            f"paper Fig. 4b: torque 'decreases as r_h increases' (strictly, l_t 9 cm, mu 0.5, h_c = {h_c} cm); "
            f"got {_table(torques)} for r_h = {MINOR_RADII_CM} cm"
        )
    for r_h in MINOR_RADII_CM:
        torques = [fig_4b[r_h, h_c] for h_c in OFFSETS_CM]
        assert all(np.diff(torques) < 0), (
            f"paper Fig. 4b: torque 'decreases as h_c increases' (strictly, r_h = {r_h} cm); "
            f"got {_table(torques)} for h_c = {OFFSETS_CM} cm"
        )


def test_circular_shell_needs_no_torque_but_to_hold_the_tail(fig_4b, paper_robot):
    circle = fig_4b[5.5, 0.0]
    table_i = fig_4b[3.5, 0.0]
    tail = paper_robot.tail
    own_weight = tail.mass * GRAVITY * tail.com_distance  # moment of the tail's own weight about its pivot
    assert circle <= own_weight * (1 + 1e-9), (
        "paper Fig. 4b: as r_h -> r_w (h_c = 0) 'the robot tends to tip towards its legs with no applied tail "
        f"torque'; only the tail's own weight moment m_t g l_G,t = {own_weight * MN_M:.3f} mN m remains; "
        f"got {circle * MN_M:.3f} mN m"
    )
    assert circle < 0.01 * table_i, (
        f"tolerance: under 1% of the Table I shell's {table_i * MN_M:.2f} mN m; got {circle * MN_M:.3f} mN m"
    )


# ----------------------------------------------------------------------------- invariants


@settings(max_examples=60, deadline=None)
@given(robots_and_surfaces())
def test_static_balance_holds_along_the_sweep(case):
    """Eqs. (10), (12), (18) with zero left-hand sides, (6) and (20), checked literally."""
    robot, surface, where = case
    result = quasi_static_torque(robot, surface, num_angles=41)
    body_angle = where * float(result.curve.body_angle[-1])
    state = quasi_static_state(robot, surface, body_angle)
    shell, tail, m = robot.shell, robot.tail, robot.total_mass
    h, dh, _ = support_height(body_angle, shell.major_radius, shell.minor_radius, shell.offset)
    if body_angle <= math.pi / 2:  # independent check of the contact point against eq. (4)
        assert np.allclose(
            contact_offset_eq4(body_angle, shell.major_radius, shell.minor_radius, shell.offset), (-dh, -h)
        )
    e = np.array([math.cos(state.tail_angle), math.sin(state.tail_angle)])
    r_pb = np.array([-dh, -h])  # eq. (4)
    r_pt = tail.length * e  # eq. (15)
    r_g = tail.mass * tail.com_distance / m * e  # eq. (16)
    f_b = np.array([state.body_force_horizontal, state.body_force_normal])
    f_t = np.array([state.tail_force_horizontal, state.tail_force_normal])
    gravity = np.array([0.0, -GRAVITY])
    scale_f, scale_m = robot.weight, robot.weight * tail.length
    assert r_pt[1] == pytest.approx(-h, abs=1e-12), "eq. (6): tail tip on the ground"
    assert np.allclose(f_b + f_t + m * gravity, 0.0, atol=1e-12 * scale_f), "eq. (10) statics"
    assert abs(cross(r_pb - r_g, f_b) + cross(r_pt - r_g, f_t)) < 1e-12 * scale_m, "eq. (12) statics about G"
    tail_moment = state.torque + cross(r_pt, f_t) - tail.com_distance * cross(e, tail.mass * (-gravity))
    assert abs(tail_moment) < 1e-12 * scale_m, "eq. (18) statics"
    # eq. (20): the friction opposes the tip's slip, whose direction comes from a finite difference of
    # the rolling kinematics (x_G,b advances by -h dtheta_b).
    step = 1e-7
    tip_motion = -h * step + tail.length * (math.cos(tail_contact_angle(robot, body_angle + step)) - e[0])
    assert state.tail_slip_direction == np.sign(tip_motion)
    assert f_t[0] == pytest.approx(-surface.mu_tail * f_t[1] * np.sign(tip_motion), abs=1e-12 * scale_f)


# Hypothesis's counterexample: the tail exactly as long as the shell's half-width (l_t = r_w) and a shell offset
# of 1e-15 m. Near 90 deg the support height rounds to l_t, the tail is clamped vertical with its tip at the shell
# contact, and x_G and the lever L both cross zero there at rounding level (~1e-16 m): a critical angle landing on
# the far side of the crossing (x_G < 0) made F_t.E2 = W x_G / L = 1.06 W and F_b.E2 = -0.064 W.
_TIP_AT_THE_SHELL_EDGE = (
    Robot(
        name="random",
        body=Body(mass=0.25, inertia=0.0008818213114019042, width=0.07, height=0.04),
        shell=Shell(major_radius=0.0625, minor_radius=0.03125, offset=1e-15),
        tail=Tail(mass=0.015625, inertia=1e-05, length=0.0625, com_distance=0.0625),
        motor=Motor(name="m", stall_torque=0.03, no_load_speed=77.0, voltage=3.7),
    ),
    Surface(name="s", mu_body=0.0, mu_tail=0.0),
    0.0,
)


@settings(max_examples=40, deadline=None)
@given(robots_and_surfaces())
@example(_TIP_AT_THE_SHELL_EDGE)
def test_normal_forces_push_and_cone_flag_matches_the_forces(case):
    _check_normal_forces_and_cone(*case[:2])


@pytest.mark.parametrize("offset", [0.0, 1e-15, 1e-12])
def test_shell_keeps_pushing_at_the_critical_angle_with_the_tail_tip_at_the_shell_edge(offset):
    """Regression: l_t = r_w puts the vertical tail's tip at the shell contact at 90 deg (the statics' lever
    L -> 0 with x_G); the sweep's last sample is the critical angle from below (x_G >= 0), so 0 <= F_t.E2 <= W there."""
    robot, surface, _ = _TIP_AT_THE_SHELL_EDGE
    robot = dataclasses.replace(robot, shell=dataclasses.replace(robot.shell, offset=offset))
    _check_normal_forces_and_cone(robot, surface)
    result = quasi_static_torque(robot, surface, num_angles=81)
    last = float(result.curve.body_angle[-1])
    assert com_offset(robot, last) >= 0.0, "the last sample is not past the crossing of x_G"
    assert result.critical_angle - 1e-13 <= last <= result.critical_angle, "the critical angle from below"
    assert result.critical_angle == pytest.approx(math.pi / 2, abs=1e-9), "critical angle at the 90 deg kink"
    weight = robot.weight
    assert 0.0 <= result.curve.tail_force_normal[-1] <= weight, "0 <= F_t.E2 <= W at the critical angle"
    assert result.curve.body_force_normal[-1] >= 0.0, "the shell pushes at the critical angle"
    assert result.feasible


def _check_normal_forces_and_cone(robot: Robot, surface: Surface) -> None:
    result = quasi_static_torque(robot, surface, num_angles=81)
    curve = result.curve
    slack = 1e-9 * robot.weight
    assert (curve.tail_force_normal >= -slack).all(), "the tail never has to pull before the critical angle"
    assert (curve.body_force_normal >= -slack).all(), "the shell never has to pull before the critical angle"
    inside = np.abs(curve.body_force_horizontal) <= surface.mu_body * curve.body_force_normal + 1e-12 * robot.weight
    assert result.shell_in_cone == bool(inside.all())
    if not result.shell_in_cone:
        assert result.cone_exit_angle == pytest.approx(float(curve.body_angle[int(np.argmin(inside))]))
    assert result.required_torque >= float(np.max(np.abs(curve.torque))) - 1e-15
    assert 0.0 <= result.peak_angle <= float(curve.body_angle[-1]) + 1e-12
    if result.feasible and result.critical_angle > 0.0:
        # The critical angle is the first crossing of x_G from >= 0 to < 0. x_G may jump there (at the
        # tail's reach limit the tail stops holding the C.o.M. right of the contact) and may stay at 0
        # (a circular shell with the tail's mass on the pivot is neutral), so check the crossing itself.
        tol = 1e-9 * robot.shell.major_radius
        eps = 1e-7
        assert com_offset(robot, result.critical_angle - eps) >= -tol
        if result.critical_angle < math.pi:
            assert com_offset(robot, result.critical_angle + eps) <= tol
        assert (np.array([com_offset(robot, a) for a in curve.body_angle[1:-1]]) >= -tol).all()


@settings(max_examples=40, deadline=None)
@given(robots_and_surfaces(pivots=True, max_slope_deg=35.0))
def test_vectorised_curve_equals_the_scalar_statics(case):
    """The sweep's curve is computed over an array; it must equal quasi_static_state point by point
    (on slopes and with pivot offsets too)."""
    robot, surface, _ = case
    result = quasi_static_torque(robot, surface, num_angles=25)
    assume(not result.rolls_by_itself)
    for k in (0, 7, 12, 24):
        state = quasi_static_state(robot, surface, float(result.curve.body_angle[k]))
        scale = robot.weight * robot.tail.length
        assert result.curve.torque[k] == pytest.approx(state.torque, rel=1e-9, abs=1e-12 * scale)
        assert result.curve.tail_force_normal[k] == pytest.approx(state.tail_force_normal, rel=1e-9, abs=1e-12)
        assert result.curve.body_force_horizontal[k] == pytest.approx(state.body_force_horizontal, rel=1e-9, abs=1e-12)
        assert result.curve.tail_angle[k] == pytest.approx(state.tail_angle, rel=1e-12, abs=1e-12)


def test_a_tail_as_long_as_the_shell_is_wide_stops_reaching_in_a_window_narrower_than_the_scan(paper_robot):
    """h_c > 0 lifts h a hair above r_w just before 90 deg (h = h_c cos + sqrt(r_w^2 sin^2 + r_h^2 cos^2)):
    a tail of exactly r_w cannot reach there, though every 0.25 deg scan angle says it can."""
    shell = dataclasses.replace(paper_robot.shell, major_radius=0.0625, minor_radius=0.0188, offset=1e-5)
    robot = dataclasses.replace(
        paper_robot, shell=shell, tail=dataclasses.replace(paper_robot.tail, length=0.0625, com_distance=0.0)
    )
    result = quasi_static_torque(robot, _uniform(0.0))
    assert not result.tail_reaches and not result.feasible
    reach = result.reach_angle
    assert math.radians(89.9) < reach < result.critical_angle < math.pi / 2
    h = support_height(reach, shell.major_radius, shell.minor_radius, shell.offset)[0]
    assert h == pytest.approx(robot.tail.length, abs=1e-15), "the tail stands vertical at the reach angle"
    assert (result.curve.tail_force_normal >= 0.0).all(), "no pulling tail from a tail that cannot reach"


def test_coincident_contacts_without_a_moment_leave_the_tail_unloaded():
    """``L = 0`` (tip at the shell contact): ``F_t.E2 L = W x_G`` is 0 = 0 with ``x_G = 0`` (the shell carries the
    load, not ``inf``) and unsolvable otherwise."""
    from tailright.physics.quasistatic.torque import _unlevered_tail_normal

    assert _unlevered_tail_normal(0.0) == 0.0
    assert _unlevered_tail_normal(1e-18) == math.inf
    assert _unlevered_tail_normal(-1e-18) == -math.inf
