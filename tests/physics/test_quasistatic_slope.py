"""The quasi-static model on a slope (issue 13) and with a tail pivot offset (issue 11's convention).

Ground frame E1 along the ground, E2 its normal; gravity g (sin alpha, -cos alpha); alpha > 0: the robot
rights uphill. The statics are checked against geometry built here from the shell's outline (its lowest
point found numerically, not from the support function) and against a generic linear solve of the
balance equations, and the slope limits against their defining property.
"""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
from hypothesis import assume, given, settings
from scipy.optimize import brentq

from tailright.physics.outcome import balance_angle, locked_com_offset
from tailright.physics.quasistatic import (
    SLOPE_XTOL,
    QuasiStaticState,
    critical_angle,
    quasi_static_state,
    quasi_static_torque,
    slope_limits,
    start_angle,
)
from tailright.profiles.load import load_surface
from tailright.profiles.schema import GRAVITY, Robot, Surface

from .quasistatic_helpers import cross, robots_and_surfaces

REPO = Path(__file__).resolve().parents[2]
SLOPED = robots_and_surfaces(pivots=True, max_slope_deg=35.0)
"""Random robots (pivot offsets up to 1 cm) on random slopes within +-35 deg."""
TABLE_II = ("wood", "polystyrene", "tile", "low-pile-carpet", "high-pile-carpet", "fixed-rocks", "loose-rocks")


def _on_slope(surface: Surface, degrees: float) -> Surface:
    return dataclasses.replace(surface, slope=math.radians(degrees))


def _rotate(angle: float, x: float, y: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * x - s * y, s * x + c * y])


def _shell_contact(robot: Robot, body_angle: float) -> np.ndarray:
    """The shell's lowest point from the body C.o.M. (ground frame), from its outline alone.

    The shell is the lower half of the ellipse centred at (0, -h_c) in the body frame,
    (r_w cos phi, -h_c - r_h sin phi) for phi in [0, pi]. Turned by theta_b, its lowest point is
    bracketed on a fine grid (both edges phi = 0, pi included) and, inside the arc, located where
    the height's derivative in phi vanishes (the outline's tangent is along the ground).
    """
    shell = robot.shell
    sin_b, cos_b = math.sin(body_angle), math.cos(body_angle)

    def point(phi: float) -> np.ndarray:
        return _rotate(
            body_angle, shell.major_radius * math.cos(phi), -shell.offset - shell.minor_radius * math.sin(phi)
        )

    def slope(phi: float) -> float:  # d(height)/d(phi)
        return -sin_b * shell.major_radius * math.sin(phi) - cos_b * shell.minor_radius * math.cos(phi)

    grid = np.linspace(0.0, math.pi, 4001)
    slopes = -sin_b * shell.major_radius * np.sin(grid) - cos_b * shell.minor_radius * np.cos(grid)
    changes = np.flatnonzero(np.sign(slopes[:-1]) != np.sign(slopes[1:]))
    roots = [point(brentq(slope, float(grid[i]), float(grid[i + 1]), xtol=1e-15)) for i in changes]
    edge = min((point(0.0), point(math.pi)), key=lambda p: p[1])
    # an arc point level with an edge to rounding (the arc meeting the edge near 90 deg) is the tangency
    # the shell rolls on: its position along the ground is the well-determined one
    lowest = [p for p in roots if p[1] <= edge[1] + 1e-14 * shell.major_radius]
    return min(lowest, key=lambda p: p[1]) if lowest else edge


def _geometry(robot: Robot, body_angle: float, tail_angle: float) -> dict[str, np.ndarray]:
    """Points from the body C.o.M.: shell contact, pivot, tail tip, tail C.o.M., system C.o.M."""
    tail = robot.tail
    e = np.array([math.cos(tail_angle), math.sin(tail_angle)])
    pivot = _rotate(body_angle, tail.pivot_x, tail.pivot_y)
    tail_com = pivot + tail.com_distance * e
    return {
        "shell": _shell_contact(robot, body_angle),
        "pivot": pivot,
        "tip": pivot + tail.length * e,
        "tail_com": tail_com,
        "com": tail.mass / robot.total_mass * tail_com,
        "e": e,
    }


def _tail_angle_on_ground(robot: Robot, body_angle: float) -> float:
    """The tip on the ground (height of the shell contact), c >= 0 branch; where the tail is too short to
    reach, hanging vertically down (the model's convention for locating the critical angle)."""
    h = -_shell_contact(robot, body_angle)[1]
    pivot_y = _rotate(body_angle, robot.tail.pivot_x, robot.tail.pivot_y)[1]
    return -math.asin(min(1.0, (h + pivot_y) / robot.tail.length))


def _gravity(slope: float) -> np.ndarray:
    return GRAVITY * np.array([math.sin(slope), -math.cos(slope)])


def _com_across_gravity(robot: Robot, body_angle: float, slope: float) -> float:
    """How far the system C.o.M. lies from the shell contact, across gravity (+: on the +E1 side)."""
    g = _geometry(robot, body_angle, _tail_angle_on_ground(robot, body_angle))
    return float((g["com"] - g["shell"]) @ np.array([math.cos(slope), math.sin(slope)]))


def _solve_statics(
    g: dict[str, np.ndarray], robot: Robot, gravity: np.ndarray, mu_tail: float, slip: float
) -> tuple[np.ndarray, np.ndarray, float]:
    """Generic statics: unknowns (F_b.E1, F_b.E2, F_t.E2, tau), F_t.E1 = -mu_t F_t.E2 slip (eq. 20).

    Rows: the force balance (eq. 10, two rows), moments of the contact forces about the system C.o.M.
    (eq. 12), the tail's moments about its pivot (eq. 18). Nothing about which way the robot rights.
    """
    m, m_t = robot.total_mass, robot.tail.mass
    r_b, r_t = g["shell"] - g["com"], g["tip"] - g["com"]
    arm, arm_com = g["tip"] - g["pivot"], g["tail_com"] - g["pivot"]
    f_t = np.array([-mu_tail * slip, 1.0])  # the tail force per unit normal force
    a = np.array(
        [
            [1.0, 0.0, f_t[0], 0.0],
            [0.0, 1.0, 1.0, 0.0],
            [-r_b[1], r_b[0], cross(r_t, f_t), 0.0],
            [0.0, 0.0, cross(arm, f_t), 1.0],
        ]
    )
    b = np.array([-m * gravity[0], -m * gravity[1], 0.0, -cross(arm_com, m_t * gravity)])
    fb1, fb2, ft2, tau = np.linalg.solve(a, b)
    return np.array([fb1, fb2]), ft2 * f_t, float(tau)


def _state_along_the_sweep(robot: Robot, surface: Surface, where: float) -> tuple[float, QuasiStaticState]:
    """The body angle a fraction ``where`` along the quasi-static sweep and the state there; examples
    without a sweep or at a zero lever (the tip at the shell contact) are skipped."""
    result = quasi_static_torque(robot, surface, num_angles=41)
    assume(result.curve.body_angle.size > 0)  # not rolling by itself, not a tail out of reach at rest
    angles = result.curve.body_angle
    body_angle = float(angles[0] + where * (angles[-1] - angles[0]))
    state = quasi_static_state(robot, surface, body_angle)
    assume(abs(state.tail_force_normal) < 1e3 * robot.weight)
    return body_angle, state


# ----------------------------------------------------------------------------- level ground: today's model


@pytest.mark.parametrize("name", ["fig4a", "fig4b"])
def test_level_ground_reproduces_the_committed_fig4_tables_bit_for_bit(name: str) -> None:
    from tailright.sweep.models import MODELS
    from tailright.sweep.spec import load_spec

    spec = load_spec(REPO / "sweeps" / f"{name}.yaml")
    committed = {row["point_id"]: row for row in pq.read_table(REPO / "sweeps" / f"{name}.parquet").to_pylist()}
    model = MODELS["quasi-static"]
    columns = [column for column, _ in model.outputs]
    assert [column for column, _ in model.table_outputs([spec.options])] == columns, "no slope columns by default"
    for point in spec.points():
        assert point.point_id in committed, "the point ids of the committed table are unchanged"
        robot, surface, options = spec.resolve(point.values)
        assert surface.slope == 0.0
        row = model.evaluate(robot, surface, options)
        reference = committed[point.point_id]
        for column in columns:
            assert row[column] == reference[column], (name, point.values, column, row[column], reference[column])


# ----------------------------------------------------------------------------- statics


@settings(max_examples=80, deadline=None)
@given(SLOPED)
def test_static_balance_holds_on_slopes_with_pivot_offsets(case):
    """Eqs. (10), (12), (18) with zero left sides, (6) and (20), from geometry built here."""
    robot, surface, where = case
    body_angle, state = _state_along_the_sweep(robot, surface, where)
    g = _geometry(robot, body_angle, state.tail_angle)
    gravity = _gravity(surface.slope)
    m, m_t, tail = robot.total_mass, robot.tail.mass, robot.tail
    f_b = np.array([state.body_force_horizontal, state.body_force_normal])
    f_t = np.array([state.tail_force_horizontal, state.tail_force_normal])
    scale_f, scale_m = robot.weight, robot.weight * tail.length
    assert g["tip"][1] == pytest.approx(g["shell"][1], abs=1e-9 * tail.length), "eq. (6): tip on the ground"
    assert np.allclose(f_b + f_t + m * gravity, 0.0, atol=1e-9 * scale_f), "eq. (10) statics"
    moment = cross(g["shell"] - g["com"], f_b) + cross(g["tip"] - g["com"], f_t)
    assert abs(moment) < 1e-9 * scale_m, "eq. (12) statics about the system C.o.M."
    tail_moment = state.torque + cross(g["tip"] - g["pivot"], f_t) + cross(g["tail_com"] - g["pivot"], m_t * gravity)
    assert abs(tail_moment) < 1e-9 * scale_m, "eq. (18) statics about the pivot"
    # eq. (20): the friction opposes the tip's slip; the tip's motion along the ground from rolling
    # without slip (the body C.o.M. advances by -h dtheta_b, eq. 5) and the geometry here.
    step = 1e-6
    h = -g["shell"][1]
    later = _geometry(robot, body_angle + step, _tail_angle_on_ground(robot, body_angle + step))
    tip_motion = -h * step + (later["tip"][0] - g["tip"][0])
    assume(abs(tip_motion) > 1e-6 * step * tail.length)
    assert state.tail_slip_direction == np.sign(tip_motion)
    assert f_t[0] == pytest.approx(-surface.mu_tail * f_t[1] * np.sign(tip_motion), abs=1e-9 * scale_f)


@settings(max_examples=60, deadline=None)
@given(SLOPED)
def test_generic_solve_and_its_mirror_image_agree_with_the_closed_form(case):
    """The closed form equals a generic linear solve; the mirror image (x -> -x, alpha -> -alpha, the slip
    reversed) has the same normal forces and the opposite tangential forces and torque."""
    robot, surface, where = case
    body_angle, state = _state_along_the_sweep(robot, surface, where)
    g = _geometry(robot, body_angle, state.tail_angle)
    slip = state.tail_slip_direction
    f_b, f_t, tau = _solve_statics(g, robot, _gravity(surface.slope), surface.mu_tail, slip)
    scale_f, scale_m = robot.weight, robot.weight * robot.tail.length
    assert np.allclose(f_b, [state.body_force_horizontal, state.body_force_normal], atol=1e-9 * scale_f)
    assert np.allclose(f_t, [state.tail_force_horizontal, state.tail_force_normal], atol=1e-9 * scale_f)
    assert tau == pytest.approx(state.torque, abs=1e-9 * scale_m)
    mirror = {key: value * np.array([-1.0, 1.0]) for key, value in g.items()}
    mf_b, mf_t, mtau = _solve_statics(mirror, robot, _gravity(-surface.slope), surface.mu_tail, -slip)
    assert np.allclose(mf_b, f_b * [-1.0, 1.0], atol=1e-9 * scale_f)
    assert np.allclose(mf_t, f_t * [-1.0, 1.0], atol=1e-9 * scale_f)
    assert mtau == pytest.approx(-tau, abs=1e-9 * scale_m)


@settings(max_examples=60, deadline=None)
@given(SLOPED)
def test_contacts_push_where_feasible_and_the_flags_match_the_forces(case):
    robot, surface, _ = case
    result = quasi_static_torque(robot, surface, num_angles=81)
    curve = result.curve
    if result.rolls_by_itself:
        assert result.feasible and result.required_torque == 0.0 and curve.body_angle.size == 0
        return
    if curve.body_angle.size == 0:  # downhill, the tail stops reaching before the resting angle
        assert not result.feasible and not result.tail_reaches and result.reach_angle < result.start_angle
        assert math.isnan(result.required_torque) and "resting angle" in result.reason
        return
    slack = 1e-12 * robot.weight
    pushes = bool((curve.tail_force_normal >= -slack).all() and (curve.body_force_normal >= -slack).all())
    assert result.normals_push == pushes
    assert result.feasible == (result.tail_reaches and pushes)
    assert result.tail_normal_min == float(curve.tail_force_normal.min())
    assert result.body_normal_min == float(curve.body_force_normal.min())
    inside = (np.abs(curve.body_force_horizontal) <= surface.mu_body * curve.body_force_normal + slack) & (
        curve.body_force_normal >= -slack
    )
    assert result.shell_in_cone == bool(inside.all())
    assert result.required_torque >= float(np.max(np.abs(curve.torque))) - 1e-15
    assert result.start_angle <= result.peak_angle <= float(curve.body_angle[-1]) + 1e-12


# ----------------------------------------------------------------------------- where the sweep runs


@settings(max_examples=40, deadline=None)
@given(SLOPED)
def test_sweep_runs_where_gravity_holds_the_robot_back(case):
    """From the start (0, or the resting angle) to the critical angle the system C.o.M. lies on the +E1
    side of the shell contact across gravity; before a resting angle it is on the far side (the robot
    rolls by itself), and it changes sides at the critical angle."""
    robot, surface, _ = case
    result = quasi_static_torque(robot, surface, num_angles=41)
    tol = 1e-9 * robot.shell.major_radius
    if result.rolls_by_itself:
        grid = np.linspace(0.0, math.pi, 181)[:-1]
        assert all(_com_across_gravity(robot, a, surface.slope) < tol for a in grid)
        return
    assume(result.tail_reaches)
    start, critical = result.start_angle, result.critical_angle
    assume(critical - start > 1e-6)
    inside = np.linspace(start, critical, 23)[1:-1]
    assert all(_com_across_gravity(robot, a, surface.slope) >= -tol for a in inside)
    if critical < math.pi:
        assert _com_across_gravity(robot, critical + 1e-7, surface.slope) <= tol
    if start > 0.0:
        assert _com_across_gravity(robot, start, surface.slope) == pytest.approx(0.0, abs=tol)
        assert all(_com_across_gravity(robot, a, surface.slope) <= tol for a in np.linspace(0.0, start, 12)[:-1])


@pytest.mark.parametrize("degrees", [-10.0, -5.0, -1.0])
def test_downhill_robot_rests_first_with_the_tail_unloaded(paper_robot, wood, degrees):
    surface = _on_slope(wood, degrees)
    result = quasi_static_torque(paper_robot, surface)
    assert result.start_angle > 0.0, "downhill the inverted robot first rolls by itself"
    assert start_angle(paper_robot, surface.slope) == result.start_angle
    first = quasi_static_state(paper_robot, surface, result.start_angle)
    weight = paper_robot.weight
    assert abs(first.tail_force_normal) < 1e-9 * weight, "the tail touches the ground unloaded at the resting angle"
    # with the tail unloaded the shell carries the whole weight: its force is -m g, at the incline's ratio
    assert first.body_force_horizontal / first.body_force_normal == pytest.approx(-math.tan(surface.slope), rel=1e-6)
    assert result.curve.body_angle[0] == result.start_angle


def test_steep_downhill_robot_rolls_onto_its_legs_by_itself(paper_robot, wood):
    result = quasi_static_torque(paper_robot, _on_slope(wood, -40.0))
    assert result.rolls_by_itself and result.feasible and result.required_torque == 0.0
    assert start_angle(paper_robot, math.radians(-40.0)) is None
    assert critical_angle(paper_robot, math.radians(-40.0)) == 0.0


@pytest.mark.parametrize("degrees", [0.0, 5.0, 10.0, 20.0, 30.0])
@pytest.mark.parametrize("pivot", [(0.0, 0.0), (0.01, -0.005)])
def test_critical_angle_is_the_dynamic_models_balance_angle_over_the_edge(paper_robot, wood, degrees, pivot):
    """Past 90 deg the critical angle is where the C.o.M. is above the shell edge (-r_w, -h_c) along gravity:
    :func:`tailright.physics.outcome.balance_angle` with the tail held at its angle there."""
    tail = dataclasses.replace(paper_robot.tail, pivot_x=pivot[0], pivot_y=pivot[1])
    robot = dataclasses.replace(paper_robot, tail=tail)
    surface = _on_slope(wood, degrees)
    critical = critical_angle(robot, surface.slope)
    assert critical > math.pi / 2
    lock = quasi_static_state(robot, surface, critical).tail_angle - critical
    com = locked_com_offset(robot.body.mass, tail.mass, tail.pivot_x, tail.pivot_y, tail.com_distance, lock)
    edge = (-robot.shell.major_radius, -robot.shell.offset)
    expected = balance_angle(com[0], com[1], edge[0], edge[1], surface.slope, math.pi / 2)
    assert critical == pytest.approx(expected, abs=1e-9), (math.degrees(critical), math.degrees(expected))


# ----------------------------------------------------------------------------- torque and slope limits


@pytest.mark.parametrize("name", TABLE_II)
def test_required_torque_rises_uphill_and_falls_downhill(paper_robot, name):
    surface = load_surface(name)
    slopes = np.arange(-20.0, 25.5, 1.0)
    torques = [quasi_static_torque(paper_robot, _on_slope(surface, a)).required_torque for a in slopes]
    assert all(np.diff(torques) > 0), f"{name}: required torque strictly increasing over -20..25 deg: {torques}"


@pytest.fixture(scope="module")
def table_ii_limits(paper_robot):
    return {name: slope_limits(paper_robot, load_surface(name)) for name in TABLE_II}


@pytest.mark.parametrize("name", TABLE_II)
def test_slope_limits_hold_at_the_limit_and_fail_just_past_it(paper_robot, table_ii_limits, name):
    from tailright.physics.quasistatic.slopes import _slope_failure

    surface = load_surface(name)
    limits = table_ii_limits[name]
    assert limits.max_slope is not None and limits.max_slope_in_cone is not None
    assert limits.max_slope_in_cone <= limits.max_slope
    at_limit = _slope_failure(paper_robot, _on_slope(surface, math.degrees(limits.max_slope)), 721)
    assert at_limit in (None, "shell_cone"), "max_slope works (the shell may slip)"
    past = _slope_failure(paper_robot, dataclasses.replace(surface, slope=limits.max_slope + 2 * SLOPE_XTOL), 721)
    assert past == limits.max_slope_limited_by and past not in (None, "shell_cone")
    in_cone = _slope_failure(paper_robot, dataclasses.replace(surface, slope=limits.max_slope_in_cone), 721)
    assert in_cone is None, "max_slope_in_cone works with the shell in its cone"
    just_past = dataclasses.replace(surface, slope=limits.max_slope_in_cone + 2 * SLOPE_XTOL)
    past = _slope_failure(paper_robot, just_past, 721)
    assert past == limits.max_slope_in_cone_limited_by and past is not None


def test_paper_robot_on_wood_is_torque_limited_at_its_max_slope(paper_robot, wood, table_ii_limits):
    limits = table_ii_limits["wood"]
    assert limits.max_slope_limited_by == "stall_torque"
    at_limit = quasi_static_torque(paper_robot, dataclasses.replace(wood, slope=limits.max_slope))
    assert at_limit.required_torque == pytest.approx(paper_robot.motor.stall_torque, rel=1e-6), (
        "at max_slope the required torque is the 29.5 mN m stall torque"
    )
    assert 20.0 < math.degrees(limits.max_slope) < 30.0, math.degrees(limits.max_slope)
    assert limits.max_slope_in_cone_limited_by == "shell_cone"
    assert 0.0 < math.degrees(limits.max_slope_in_cone) < math.degrees(limits.max_slope)


def test_low_pile_carpet_slips_on_level_ground_so_its_rolling_limit_is_downhill(paper_robot, table_ii_limits):
    """mu_body 0.25 against mu_tail 1: the tail's friction pushes the shell out of its cone on level ground."""
    assert not quasi_static_torque(paper_robot, load_surface("low-pile-carpet")).shell_in_cone
    assert table_ii_limits["low-pile-carpet"].max_slope_in_cone < 0.0


def test_a_steep_uphill_slope_lifts_the_shell(paper_robot, wood):
    """With a strong motor the limit is the shell lifting: the tail takes more than the weight's normal part."""
    strong = dataclasses.replace(paper_robot, motor=dataclasses.replace(paper_robot.motor, stall_torque=1.0))
    limits = slope_limits(strong, wood)
    assert limits.max_slope_limited_by == "body_normal", limits
    assert 45.0 < math.degrees(limits.max_slope) < 60.0, math.degrees(limits.max_slope)
    below = quasi_static_torque(strong, dataclasses.replace(wood, slope=limits.max_slope - 1e-6))
    assert below.feasible and below.body_normal_min == pytest.approx(0.0, abs=1e-4 * strong.weight)
    past = quasi_static_torque(strong, dataclasses.replace(wood, slope=limits.max_slope + 1e-6))
    assert not past.feasible and "shell lifts off" in past.reason, past.reason


def test_slope_limits_ignore_the_surfaces_own_slope(paper_robot, wood, table_ii_limits):
    assert slope_limits(paper_robot, _on_slope(wood, 12.0)) == table_ii_limits["wood"]


def test_weak_motor_reports_a_downhill_limit(paper_robot, wood):
    weak = dataclasses.replace(paper_robot, motor=dataclasses.replace(paper_robot.motor, stall_torque=10e-3))
    level = quasi_static_torque(weak, wood)
    assert level.required_torque > weak.motor.stall_torque
    limits = slope_limits(weak, wood)
    assert limits.max_slope is not None and limits.max_slope < 0.0 and limits.max_slope_limited_by == "stall_torque"
    at_limit = quasi_static_torque(weak, dataclasses.replace(wood, slope=limits.max_slope))
    assert at_limit.required_torque == pytest.approx(10e-3, rel=1e-6)
