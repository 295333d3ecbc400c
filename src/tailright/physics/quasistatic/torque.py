"""The quasi-static tail torque needed to right (section II.C, Fig. 4): the statics at each body
angle and the curve over the maneuver."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import minimize_scalar

from tailright.physics.quasistatic.angles import (
    _critical_from_below,
    critical_angle,
    reach_angle,
    start_angle,
)
from tailright.physics.quasistatic.geometry import (
    _com_offset_array,
    _pivot,
    _support,
    _support_array,
    _tail_angle_array,
    com_offset,
    tail_contact_angle,
    tail_reaches,
    tail_slip_direction,
)
from tailright.profiles.schema import GRAVITY, Robot, Surface


@dataclass(frozen=True)
class QuasiStaticState:
    """Static equilibrium at one body angle (SI; forces on the robot from the ground, ground frame).

    ``torque`` is the motor torque on the tail, eq. (19) sign convention (negative =
    clockwise relative to the body). ``tail_slip_direction`` is the sign of the tail
    tip's velocity along the ground as the body angle increases (-1: towards -E1).
    ``com_offset`` is ``x_G``, the distance across gravity from the shell contact point to
    the system C.o.M. (positive: the C.o.M. is on the +E1 side of the contact, gravity resists).
    """

    body_angle: float
    tail_angle: float
    torque: float
    body_force_horizontal: float
    body_force_normal: float
    tail_force_horizontal: float
    tail_force_normal: float
    tail_slip_direction: float
    com_offset: float
    tail_reaches: bool


@dataclass(frozen=True)
class QuasiStaticCurve:
    """The equilibrium along the sweep, for plotting (arrays over ``body_angle``; empty when the robot rolls
    onto its legs by itself)."""

    body_angle: np.ndarray
    tail_angle: np.ndarray
    torque: np.ndarray
    body_force_horizontal: np.ndarray
    body_force_normal: np.ndarray
    tail_force_horizontal: np.ndarray
    tail_force_normal: np.ndarray


@dataclass(frozen=True)
class QuasiStaticResult:
    """Quasi-static torque requirement (section II.C), on the surface's slope.

    * ``required_torque``: largest ``|tau|`` over the swept range (N m), the quasi-static
      lower limit on the stall torque ``tau_s``;
    * ``peak_angle``: body angle where it occurs (rad);
    * ``critical_angle``: ``theta_b*``, past which gravity tips the robot onto its legs;
    * ``start_angle``: where the sweep starts: 0 (inverted), or on a downhill slope the resting
      angle the robot rolls to by itself first;
    * ``rolls_by_itself``: on a steep downhill slope gravity rolls the robot onto its legs from
      the inverted pose: no torque is needed and there is no curve (the shell's cone is not checked:
      nothing is static);
    * ``shell_in_cone``: the shell's static force stays inside its friction cone
      (``|F_b.E1| <= mu_b F_b.E2``, ``F_b.E2 >= 0``) over the sweep; if not,
      ``cone_exit_angle`` is the first swept angle where it leaves it (the shell would
      slide there and the no-slip assumption of the model does not hold);
    * ``tail_reaches``: the tail tip reaches the ground up to the critical angle; if not,
      ``reach_angle`` is where the tail stands vertical and the sweep stops (if that is before the
      resting angle downhill there is no sweep: an empty curve and a NaN ``required_torque``);
    * ``body_normal_min``, ``tail_normal_min``: the smallest normal forces over the sweep (N;
      NaN when the robot rolls by itself); ``normals_push``: both stay non-negative;
    * ``feasible``: quasi-static righting is possible (the tail reaches and both contacts push);
      ``reason`` says why not.
    """

    required_torque: float
    peak_angle: float
    critical_angle: float
    shell_in_cone: bool
    cone_exit_angle: float | None
    tail_reaches: bool
    reach_angle: float | None
    feasible: bool
    reason: str
    curve: QuasiStaticCurve = field(repr=False, compare=False)
    slope: float = 0.0
    start_angle: float = 0.0
    rolls_by_itself: bool = False
    body_normal_min: float = math.nan
    tail_normal_min: float = math.nan
    normals_push: bool = True


def quasi_static_state(robot: Robot, surface: Surface, body_angle: float) -> QuasiStaticState:
    """Static equilibrium at ``body_angle``: eqs. (10), (12), (18) with zero left sides and (20).

    On the surface's slope; see the module docstring for the closed-form solution. The tail tip
    slides with friction ``mu_tail`` in the direction the rolling kinematics give.
    """
    dh = _support(robot, body_angle)[1]
    tail = robot.tail
    weight = robot.weight
    cos_slope, sin_slope = math.cos(surface.slope), math.sin(surface.slope)
    pivot_x, _ = _pivot(robot, body_angle)
    tail_angle = tail_contact_angle(robot, body_angle)
    c, s = math.cos(tail_angle), math.sin(tail_angle)
    x_g = com_offset(robot, body_angle, surface.slope)
    lever = tail.length * c + dh + pivot_x  # tip minus shell contact, along the ground
    tail_normal = weight * x_g / lever if lever != 0.0 else _unlevered_tail_normal(x_g)
    direction = tail_slip_direction(robot, body_angle)
    tail_horizontal = -surface.mu_tail * tail_normal * direction
    torque = -tail.length * (c * tail_normal - s * tail_horizontal) + tail.mass * GRAVITY * tail.com_distance * (
        c * cos_slope + s * sin_slope
    )
    return QuasiStaticState(
        body_angle=body_angle,
        tail_angle=tail_angle,
        torque=torque,
        body_force_horizontal=-tail_horizontal - weight * sin_slope,
        body_force_normal=weight * cos_slope - tail_normal,
        tail_force_horizontal=tail_horizontal,
        tail_force_normal=tail_normal,
        tail_slip_direction=direction,
        com_offset=x_g,
        tail_reaches=tail_reaches(robot, body_angle),
    )


def quasi_static_torque(robot: Robot, surface: Surface, *, num_angles: int = 721) -> QuasiStaticResult:
    """Quasi-static torque requirement over ``start <= theta_b <= min(theta_b*, reach angle)``.

    The curve is sampled at ``num_angles`` evenly spaced body angles; the peak is then
    refined by a bounded scalar search, so ``required_torque`` does not depend on the grid.
    The normal forces and the friction cone are checked on the grid.
    """
    if num_angles < 3:
        raise ValueError(f"num_angles must be at least 3, got {num_angles}")
    slope = surface.slope
    start = start_angle(robot, slope)
    if start is None:
        return _rolling_by_itself(robot, slope)
    critical = critical_angle(robot, slope, start)
    reach = reach_angle(robot)
    reaches = reach is None or reach >= critical
    if reach is not None and reach < start:
        return _without_reach(robot, slope, start, critical, reach)
    end = critical if reaches else float(reach)  # type: ignore[arg-type]
    angles = np.linspace(start, end, num_angles)
    states = _states_array(robot, surface, angles)
    slack = 1e-12 * robot.weight
    if reaches and end > start and min(states["tail_force_normal"][-1], states["body_force_normal"][-1]) < -slack:
        below = _critical_from_below(robot, slope, float(angles[-2]), critical)
        if below != critical:
            angles[-1] = below
            for key, value in _states_array(robot, surface, angles[-1:]).items():
                states[key][-1] = value[0]
    torque = states["torque"]
    body_horizontal = states["body_force_horizontal"]
    body_normal = states["body_force_normal"]
    tail_normal = states["tail_force_normal"]

    peak_index = int(np.argmax(np.abs(torque)))
    peak_angle, required = float(angles[peak_index]), float(abs(torque[peak_index]))
    if end > start:
        lo, hi = angles[max(peak_index - 1, 0)], angles[min(peak_index + 1, num_angles - 1)]
        refined = minimize_scalar(
            lambda a: -abs(quasi_static_state(robot, surface, a).torque),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-10},
        )
        if -refined.fun > required:
            peak_angle, required = float(refined.x), float(-refined.fun)

    outside = (np.abs(body_horizontal) > surface.mu_body * body_normal + slack) | (body_normal < -slack)
    exit_angle = float(angles[int(np.argmax(outside))]) if outside.any() else None
    pulls = tail_normal < -slack
    lifts = body_normal < -slack
    normals_push = not (pulls.any() or lifts.any())

    reason = ""
    if not reaches:
        reason = (
            f"the tail ({robot.tail.length * 100:g} cm) stands vertical at body angle {math.degrees(end):.1f} deg "
            f"and cannot hold the body up to the critical angle {math.degrees(critical):.1f} deg"
        )
    elif pulls.any():
        where = math.degrees(angles[int(np.argmax(pulls))])
        reason = (
            f"the tail would have to pull on the ground at body angle {where:.1f} deg "
            "(its tip has passed to the -E1 side of the shell contact)"
        )
    elif lifts.any():
        where = math.degrees(angles[int(np.argmax(lifts))])
        reason = (
            f"the shell lifts off at body angle {where:.1f} deg: the tail "
            "carries more than the weight's normal component and the robot tips back over its tail"
        )
    curve = QuasiStaticCurve(
        body_angle=angles,
        tail_angle=states["tail_angle"],
        torque=torque,
        body_force_horizontal=body_horizontal,
        body_force_normal=body_normal,
        tail_force_horizontal=states["tail_force_horizontal"],
        tail_force_normal=tail_normal,
    )
    return QuasiStaticResult(
        required_torque=required,
        peak_angle=peak_angle,
        critical_angle=critical,
        shell_in_cone=exit_angle is None,
        cone_exit_angle=exit_angle,
        tail_reaches=reaches,
        reach_angle=None if reaches else end,
        feasible=reaches and normals_push,
        reason=reason,
        curve=curve,
        slope=slope,
        start_angle=start,
        body_normal_min=float(np.min(body_normal)),
        tail_normal_min=float(np.min(tail_normal)),
        normals_push=normals_push,
    )


def _rolling_by_itself(robot: Robot, slope: float) -> QuasiStaticResult:
    """The result on a downhill slope where gravity rolls the inverted robot onto its legs (no equilibrium)."""
    return _without_sweep(slope, start=0.0, critical=0.0, required=0.0, reach=None, rolls=True, reason="")


def _without_reach(robot: Robot, slope: float, start: float, critical: float, reach: float) -> QuasiStaticResult:
    """The result when the tail stops reaching the ground before the resting angle the robot rolls to downhill."""
    reason = (
        f"the tail ({robot.tail.length * 100:g} cm) cannot reach the ground at the resting angle "
        f"{math.degrees(start):.1f} deg the robot rolls to (it stands vertical from {math.degrees(reach):.1f} deg)"
    )
    return _without_sweep(
        slope, start=start, critical=critical, required=math.nan, reach=reach, rolls=False, reason=reason
    )


def _without_sweep(
    slope: float, *, start: float, critical: float, required: float, reach: float | None, rolls: bool, reason: str
) -> QuasiStaticResult:
    """A result with no equilibrium to sweep (an empty curve): rolling by itself, or a tail out of reach."""
    empty = np.empty(0)
    return QuasiStaticResult(
        required_torque=required,
        peak_angle=start,
        critical_angle=critical,
        shell_in_cone=True,
        cone_exit_angle=None,
        tail_reaches=reach is None,
        reach_angle=reach,
        feasible=rolls,
        reason=reason,
        curve=QuasiStaticCurve(empty, empty, empty, empty, empty, empty, empty),
        slope=slope,
        start_angle=start,
        rolls_by_itself=rolls,
    )


def _states_array(robot: Robot, surface: Surface, angles: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`quasi_static_state` over an array of body angles (the same closed form, vectorised)."""
    h, dh, _ = _support_array(robot, angles)
    tail = robot.tail
    weight = robot.weight
    cos_slope, sin_slope = math.cos(surface.slope), math.sin(surface.slope)
    pivot_x, pivot_y = _pivot(robot, angles)
    tail_angle = _tail_angle_array(robot, h, pivot_y)
    c, s = np.cos(tail_angle), np.sin(tail_angle)
    x_g = _com_offset_array(robot, angles, surface.slope)
    lever = tail.length * c + dh + pivot_x
    with np.errstate(divide="ignore", invalid="ignore"):
        tail_normal = np.where(
            lever != 0.0,
            weight * x_g / np.where(lever != 0.0, lever, 1.0),
            np.where(x_g == 0.0, 0.0, np.copysign(np.inf, x_g)),
        )
    direction = -np.sign((h + pivot_y) * lever)
    tail_horizontal = -surface.mu_tail * tail_normal * direction
    torque = -tail.length * (c * tail_normal - s * tail_horizontal) + tail.mass * GRAVITY * tail.com_distance * (
        c * cos_slope + s * sin_slope
    )
    return {
        "tail_angle": tail_angle,
        "torque": torque,
        "body_force_horizontal": -tail_horizontal - weight * sin_slope,
        "body_force_normal": weight * cos_slope - tail_normal,
        "tail_force_horizontal": tail_horizontal,
        "tail_force_normal": tail_normal,
    }


def _unlevered_tail_normal(x_g: float) -> float:
    """``F_t.E2`` when the tip sits at the shell contact (``L = 0``): the moment balance ``F_t.E2 L = W x_G`` has
    no solution unless ``x_G = 0`` (the tail would have to hold an infinite force); with ``x_G = 0`` the split of
    the load between the two coincident contacts is indeterminate and the shell takes it all (``F_t.E2 = 0``)."""
    return 0.0 if x_g == 0.0 else math.copysign(math.inf, x_g)
