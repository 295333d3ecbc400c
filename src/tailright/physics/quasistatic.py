"""Quasi-static tail torque required for righting, section II.C and Fig. 4, on level ground or a slope.

The motor holds the robot in static equilibrium at every body angle: the left-hand sides of
eqs. (10), (12) and (18) vanish, the shell rolls without slip (and pivots on its edge past 90
deg), the tail tip stays on the ground and slides with Coulomb friction, eq. (20). The
unknowns are ``(tau, F_b.E1, F_b.E2, F_t.E2)`` (the paper, section II.C).

Frames (issue 11): ground frame ``E1`` along the ground, ``E2`` its upward normal, angles
counterclockwise; on a slope ``alpha`` (``surface.slope``) gravity in the ground frame is
``g (sin alpha, -cos alpha)``; ``alpha > 0``: the ground rises toward ``-E1``, the side the robot
tips over while righting counterclockwise, so it rights **uphill**; ``alpha < 0`` downhill. The
paper's analysis is the level case ``alpha = 0``. The tail pivots at the body-frame offset
``p = (pivot_x, pivot_y)`` from the body C.o.M. (the paper: 0, 0), ``r_p = R(theta_b) p`` in
the ground frame.

Kinematics (see :mod:`tailright.physics.geometry`). With the support height ``h(theta_b)``,
``c = cos theta_t``, ``s = sin theta_t`` and ``m = m_b + m_t``:

* body contact point from the body C.o.M.: ``r_P,b/G,b = (-h', -h)`` (eq. 4);
* tail tip ``r_P,t/G,b = r_p + l_t (c, s)`` (eq. 15) on the ground, eq. (6) generalised to the
  pivot: ``l_t s = -(h + r_p.E2)``, on the branch ``c >= 0`` that continues from ``theta_t0``
  (tail pointing down and to the right);
* system C.o.M. from the body C.o.M.: ``r_G/G,b = (m_t / m) (r_p + l_G,t (c, s))`` (eq. 16);
* rolling, eq. (5): the body C.o.M. moves ``dx = -h dtheta_b``; differentiating the tip
  height gives ``dtheta_t = -(h' + r_p.E1) / (l_t c) dtheta_b``, so the tip moves along the
  ground by ``-(h + r_p.E2) L / (l_t c) dtheta_b``, where ``L = l_t c + h' + r_p.E1`` is the
  distance from the shell contact to the tip (both on the ground).

Statics, solved in closed form (``W = m g``):

* moment balance about the shell contact point (eq. 12 moved to P_b with eq. 10). Both
  contacts lie on the ground line, so the tail's friction force has no moment about P_b; the
  moment of gravity about P_b is ``-W x_G``::

      F_t.E2 L = W x_G,     x_G = (r_G/G,b - r_P,b/G,b) . (cos alpha, sin alpha)

  ``x_G`` is how far the system C.o.M. lies from the contact across gravity (along the true
  horizontal, positive toward the +E1 side: gravity resists righting); on level ground
  ``x_G = h' + (m_t / m)(r_p.E1 + l_G,t c)``;
* friction at the tip, eq. (20): ``F_t.E1 = -mu_t F_t.E2 sign(v_P,t.E1)``;
* force balance, eq. (10): ``F_b = -F_t - m g``, i.e. ``F_b.E1 = -F_t.E1 - W sin alpha`` and
  ``F_b.E2 = W cos alpha - F_t.E2``;
* tail moment balance about the pivot, eq. (18) with zero left-hand side::

      tau = -l_t (c F_t.E2 - s F_t.E1) + m_t g l_G,t (c cos alpha + s sin alpha).

Where the sweep of body angle runs (issue 13). The robot is held between a *start angle* and
the *critical angle* ``theta_b*``, where the system C.o.M. passes over the shell contact along
gravity (``x_G`` turns negative) and gravity tips the robot onto its legs (the paper, II.C).
On level ground and uphill ``x_G(0) > 0`` and the sweep starts inverted, at 0. On a downhill
slope the C.o.M. may start on the far side (``x_G(0) < 0``): the inverted robot first rolls
by itself, the tail unloaded, to its *resting angle*, the first angle where ``x_G`` is back to
0 (the tail touches the ground there with ``F_t.E2 = 0``), and the sweep starts there. On a
downhill slope steep enough that ``x_G < 0`` all the way, the robot rolls onto its legs by
itself and needs no torque (:attr:`QuasiStaticResult.rolls_by_itself`).

What must hold along the sweep, and is checked. The contacts only push: ``F_t.E2 >= 0`` and
``F_b.E2 >= 0``; otherwise the tail would have to pull, or the shell would lift and the robot
tip back over its tail, and quasi-static righting is not feasible. On level ground with the
paper's pivot this holds by construction before ``theta_b*``: ``x_G > 0`` implies ``L > 0``,
hence ``F_t.E2 >= 0`` and ``F_b.E2 = W c (l_t - m_t l_G,t / m) / L >= 0``. This also holds in floating
point (rounding is monotone, so the computed ``L >= x_G``, and ``0 <= F_t.E2 <= W``) as long as the sample has
``x_G >= 0``. The sweep ends at the critical angle found by ``brentq`` (to 1e-14 rad, on either side of
the crossing); just past the crossing the statics move by ``O(1e-14 W)`` where the lever is well
conditioned, but an ill-conditioned lever amplifies the overshoot. So where a contact pulls at the root by
more than the ``1e-12 W`` slack with ``x_G < 0`` there, the last sample is the critical angle's limit from
below: the last angle before the root (bisected to 1e-14 rad) with ``x_G >= 0``. A genuine violation
persists there; elsewhere the samples and the reported ``critical_angle`` (the root itself) are untouched,
bit for bit. That matters where the tail stands vertical at the shell's
90 deg kink with its tip at the shell contact (``l_t = r_w``): there ``x_G`` and ``L`` cross zero together
at rounding level, and a last sample just past the crossing gave ``F_t.E2 = W x_G / L =
W (-6.0e-17) / (-5.7e-17)`` (the shell pulling with ``-0.064 W``); from below the ratio of the two small
numbers lies in ``[0, 1]``. Where
``L = 0`` and ``x_G = 0`` exactly the load split between the coincident contacts is indeterminate and the
shell carries it. On a slope or with
a pivot offset it need not (uphill the tail carries more of the weight as ``alpha`` grows). The
shell's static force should stay inside its friction cone (``|F_b.E1| <= mu_b F_b.E2``); if it
does not, the shell would slide there and the rolling assumption does not hold (the result
says where, :attr:`QuasiStaticResult.cone_exit_angle`). The tip slides toward ``-E1`` (the
shell), so the friction force on the tail points ``+E1`` and ``tau`` is negative (clockwise), as
in Fig. 5.

A tail shorter than the largest support height cannot keep its tip on the ground all the
way: it stands vertical (``c = 0``) where ``h + r_p.E2 = l_t`` and cannot hold the body further.
The sweep then stops at that *reach angle* and the result says the quasi-static righting is not
feasible (beyond the reach angle the tail is taken to hang vertically down when locating the
critical angle).

:func:`slope_limits` searches the slope at which the robot stops being able to right
quasi-statically with its motor (``max_slope``, the shell allowed to slip) and at which the
shell leaves its friction cone (``max_slope_in_cone``).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from tailright.physics.geometry import support_height, support_height_array
from tailright.profiles.schema import GRAVITY, Robot, Surface

_SCAN_STEP = math.radians(0.25)
"""Grid step used to bracket the critical, resting and reach angles before root finding."""

SLOPE_BRACKET = math.radians(89.0)
"""The slope limits are searched over ``[-89, 89] deg`` (a slope must lie strictly within +-90 deg)."""
SLOPE_SCAN_STEP = math.radians(1.0)
"""Step of the scan from level ground that brackets a slope limit."""
SLOPE_XTOL = 1e-8
"""Bisection tolerance of a slope limit (rad, about 6e-7 deg)."""

SLOPE_FAILURES: tuple[str, ...] = ("tail_reach", "tail_normal", "body_normal", "stall_torque", "shell_cone")
"""What can end the slope range, in the order they are checked: the tail stops reaching the ground, the tail
would have to pull, the shell would lift, the motor's stall torque is exceeded, the shell leaves its cone."""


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


@dataclass(frozen=True)
class SlopeLimits:
    """The slopes up to which the robot rights quasi-statically with its motor (rad; ``None``: no slope in
    ``[-89, 89] deg`` does).

    * ``max_slope``: the steepest slope, going uphill from level ground, at which the required torque
      stays within the motor's stall torque with the tail reaching the ground and both normal forces
      non-negative. The shell may slip (its force may leave the friction cone), as it does on level wood
      in the paper's own dynamic simulation (Fig. 5). Negative when level ground already fails: then the
      gentlest downhill slope at which it works;
    * ``max_slope_in_cone``: the same, and the shell also stays inside its friction cone over the whole
      sweep (it rolls without slipping); never above ``max_slope``;
    * ``max_slope_limited_by``, ``max_slope_in_cone_limited_by``: what fails just past each limit (one of
      :data:`SLOPE_FAILURES`; ``None`` at the bracket's end).
    """

    max_slope: float | None
    max_slope_limited_by: str | None
    max_slope_in_cone: float | None
    max_slope_in_cone_limited_by: str | None


def tail_contact_angle(robot: Robot, body_angle: float) -> float:
    """Absolute tail angle with the tip on the ground, eq. (6): ``l_t sin theta_t = -(h + r_p.E2)``.

    On the branch ``cos theta_t >= 0`` that continues from ``theta_t0``. Where the tail
    is too short it is returned vertical (``-pi/2``); see :func:`tail_reaches`.
    """
    h = _support(robot, body_angle)[0]
    return -math.asin(min(1.0, (h + _pivot(robot, body_angle)[1]) / robot.tail.length))


def tail_reaches(robot: Robot, body_angle: float) -> bool:
    """Whether the tail tip can touch the ground at this body angle (``h + r_p.E2 <= l_t``)."""
    return _support(robot, body_angle)[0] + _pivot(robot, body_angle)[1] <= robot.tail.length


def com_offset(robot: Robot, body_angle: float, slope: float = 0.0) -> float:
    """Distance across gravity from the shell contact to the system C.o.M., ``x_G`` (m).

    ``x_G = (r_G/G,b - r_P,b/G,b) . (cos alpha, sin alpha)`` from eqs. (4) and (16); on level ground
    ``h' + (m_t / m)(r_p.E1 + l_G,t cos theta_t)``. Positive while gravity holds the robot back
    towards the inverted pose.
    """
    h, dh, _ = _support(robot, body_angle)
    tail = robot.tail
    pivot_x, pivot_y = _pivot(robot, body_angle)
    share = tail.mass / robot.total_mass
    angle = tail_contact_angle(robot, body_angle)
    along = dh + tail.mass * tail.com_distance / robot.total_mass * math.cos(angle) + share * pivot_x
    across = h + tail.mass * tail.com_distance / robot.total_mass * math.sin(angle) + share * pivot_y
    return math.cos(slope) * along + math.sin(slope) * across


def tail_slip_direction(robot: Robot, body_angle: float) -> float:
    """Sign of the tail tip's velocity along the ground ``v_P,t.E1`` as ``theta_b`` increases.

    From rolling without slip: ``d(tip)/dtheta_b = -(h + r_p.E2) L / (l_t c)``; the factor
    ``1/(l_t c)`` is non-negative on the ``c >= 0`` branch (taken as ``c -> 0+`` at the reach
    limit). Returns -1, 0 or +1.
    """
    h, dh, _ = _support(robot, body_angle)
    pivot_x, pivot_y = _pivot(robot, body_angle)
    lever = robot.tail.length * math.cos(tail_contact_angle(robot, body_angle)) + dh + pivot_x
    return float(-np.sign((h + pivot_y) * lever))


def start_angle(robot: Robot, slope: float = 0.0) -> float | None:
    """Body angle the quasi-static sweep starts from (rad): 0, or the resting angle downhill.

    0 when gravity holds the inverted robot back (``x_G(0) >= 0``: level ground, uphill). Otherwise
    (downhill) the robot rolls by itself, the tail unloaded, to the first angle where ``x_G`` is
    back to 0; ``None`` when there is none before 180 deg (it rolls onto its legs by itself).
    """
    if com_offset(robot, 0.0, slope) >= 0.0:
        return 0.0
    angle = _first_crossing(
        lambda a: -com_offset(robot, a, slope),
        strict=False,
        vectorised=lambda a: -_com_offset_array(robot, a, slope),
    )
    return None if angle >= math.pi else angle


def critical_angle(robot: Robot, slope: float = 0.0, start: float | None = None) -> float:
    """Critical body angle ``theta_b*``: the first angle past ``start`` past which ``x_G < 0`` (rad).

    Past it the system C.o.M. is on the far side of the shell contact along gravity and gravity tips
    the robot onto its legs. It lies slightly past 90 deg for the paper's robot on level ground
    (shell edge pivot, the tail's weight to the right), and is 0 when the inverted pose is already
    unstable (e.g. a large shell offset ``h_c``, or a steep downhill slope). ``start`` defaults to
    :func:`start_angle`.
    """
    if start is None:
        start = start_angle(robot, slope)
        if start is None:
            return 0.0
    return _first_crossing(
        lambda a: com_offset(robot, a, slope),
        strict=True,
        vectorised=lambda a: _com_offset_array(robot, a, slope),
        start=start,
    )


def reach_angle(robot: Robot) -> float | None:
    """First body angle at which the pivot's height above the ground reaches the tail length, or ``None``.

    Besides the sign changes of the clearance ``l_t - (h + r_p.E2)`` on the scan grid, its local minima
    between grid angles are refined: a shell offset ``h_c > 0`` lifts ``h`` a little above ``r_w`` just
    before 90 deg, so a tail about as long as ``r_w`` can stop reaching over a window narrower than the
    grid step.
    """
    length = robot.tail.length

    def clearance(a: float) -> float:
        return length - (_support(robot, a)[0] + _pivot(robot, a)[1])

    def clearances(a: np.ndarray) -> np.ndarray:
        return length - (_support_array(robot, a)[0] + _pivot(robot, a)[1])

    angle = min(
        _first_crossing(clearance, strict=False, vectorised=clearances), _first_narrow_dip(clearance, clearances)
    )
    return None if angle >= math.pi else angle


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


def slope_limits(robot: Robot, surface: Surface, *, num_angles: int = 721) -> SlopeLimits:
    """The steepest slopes at which quasi-static righting works with the robot's motor (:class:`SlopeLimits`).

    ``surface.slope`` is ignored (the slope is what is searched). At each slope the whole quasi-static
    sweep is run (:func:`quasi_static_torque` with ``num_angles``) and checked for
    :data:`SLOPE_FAILURES`. The search starts on level ground and scans uphill (or downhill, when level
    ground already fails) in steps of :data:`SLOPE_SCAN_STEP` over ``[-89, 89] deg``
    (:data:`SLOPE_BRACKET`) to the first step where the answer changes, then bisects that bracket to
    :data:`SLOPE_XTOL`. A failure window narrower than the scan step could be missed.
    """
    failures: dict[float, str | None] = {}

    def failure(slope: float) -> str | None:
        if slope not in failures:
            failures[slope] = _slope_failure(robot, dataclasses.replace(surface, slope=slope), num_angles)
        return failures[slope]

    def only_slipping_allowed(slope: float) -> str | None:
        found = failure(slope)
        return None if found == "shell_cone" else found

    max_slope, limited_by = _slope_limit(only_slipping_allowed)
    in_cone, in_cone_limited_by = _slope_limit(failure)
    return SlopeLimits(max_slope, limited_by, in_cone, in_cone_limited_by)


def _slope_failure(robot: Robot, surface: Surface, num_angles: int) -> str | None:
    """The first of :data:`SLOPE_FAILURES` that the quasi-static sweep on ``surface`` (its slope) shows."""
    result = quasi_static_torque(robot, surface, num_angles=num_angles)
    slack = 1e-12 * robot.weight
    if not result.tail_reaches:
        return "tail_reach"
    if result.tail_normal_min < -slack:
        return "tail_normal"
    if result.body_normal_min < -slack:
        return "body_normal"
    if result.required_torque > robot.motor.stall_torque:
        return "stall_torque"
    if not result.shell_in_cone:
        return "shell_cone"
    return None


def _slope_limit(failure: Callable[[float], str | None]) -> tuple[float | None, str | None]:
    """The largest slope of the working range next to level ground, and what fails just past it.

    Scan from 0 in :data:`SLOPE_SCAN_STEP` steps (uphill if level ground works, else downhill) to the
    first change, then bisect to :data:`SLOPE_XTOL`, keeping ``works`` and ``fails`` on either side.
    """
    steps = round(SLOPE_BRACKET / SLOPE_SCAN_STEP)
    if failure(0.0) is None:
        works = 0.0
        for k in range(1, steps + 1):
            slope = k * SLOPE_SCAN_STEP
            if failure(slope) is not None:
                return _bisect_limit(failure, works, slope)
            works = slope
        return works, None
    fails = 0.0
    for k in range(1, steps + 1):
        slope = -k * SLOPE_SCAN_STEP
        if failure(slope) is None:
            return _bisect_limit(failure, slope, fails)
        fails = slope
    return None, None


def _bisect_limit(failure: Callable[[float], str | None], works: float, fails: float) -> tuple[float, str | None]:
    """Bisect between a working slope ``works`` and a failing one ``fails`` (``works < fails``) to
    :data:`SLOPE_XTOL`; returns the working end and the failure at the failing end."""
    while fails - works > SLOPE_XTOL:
        middle = 0.5 * (works + fails)
        if failure(middle) is None:
            works = middle
        else:
            fails = middle
    return works, failure(fails)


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


def _pivot(robot: Robot, body_angle: float | np.ndarray) -> tuple[float | np.ndarray, float | np.ndarray]:
    """The tail pivot from the body C.o.M. in the ground frame, ``R(theta_b) (pivot_x, pivot_y)``
    (:func:`tailright.physics.kernels.pivot_offset`; exactly 0 for the paper's pivot)."""
    tail = robot.tail
    if tail.pivot_x == 0.0 and tail.pivot_y == 0.0:
        return 0.0, 0.0
    cos_b, sin_b = np.cos(body_angle), np.sin(body_angle)
    return cos_b * tail.pivot_x - sin_b * tail.pivot_y, sin_b * tail.pivot_x + cos_b * tail.pivot_y


def _support_array(robot: Robot, angles: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`tailright.physics.geometry.support_height_array` for this robot's shell."""
    shell = robot.shell
    return support_height_array(angles, shell.major_radius, shell.minor_radius, shell.offset)


def _tail_angle_array(robot: Robot, h: np.ndarray, pivot_y: float | np.ndarray) -> np.ndarray:
    """:func:`tail_contact_angle` over an array, from the support heights ``h``."""
    return -np.arcsin(np.minimum(1.0, (h + pivot_y) / robot.tail.length))


def _com_offset_array(robot: Robot, angles: np.ndarray, slope: float = 0.0) -> np.ndarray:
    """:func:`com_offset` over an array of body angles."""
    h, dh, _ = _support_array(robot, angles)
    tail = robot.tail
    pivot_x, pivot_y = _pivot(robot, angles)
    share = tail.mass / robot.total_mass
    tail_angle = _tail_angle_array(robot, h, pivot_y)
    along = dh + tail.mass * tail.com_distance / robot.total_mass * np.cos(tail_angle) + share * pivot_x
    across = h + tail.mass * tail.com_distance / robot.total_mass * np.sin(tail_angle) + share * pivot_y
    return math.cos(slope) * along + math.sin(slope) * across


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


def _support(robot: Robot, body_angle: float) -> tuple[float, float, float]:
    shell = robot.shell
    return support_height(body_angle, shell.major_radius, shell.minor_radius, shell.offset)


def _first_crossing(
    func: Callable[[float], float],
    *,
    strict: bool,
    vectorised: Callable[[np.ndarray], np.ndarray] | None = None,
    start: float = 0.0,
) -> float:
    """First angle in (start, pi] where ``func`` turns negative (``strict``) or non-positive; pi if none.

    The bracketing scan evaluates ``vectorised`` (the same function over an array) on the
    whole grid at once when given; the root inside the bracket is found with ``func``.
    """
    angles = np.arange(start + _SCAN_STEP, math.pi + _SCAN_STEP / 2, _SCAN_STEP)
    previous_angle, previous_value = start, func(start)
    if vectorised is not None:
        values = vectorised(angles)
        crossed_all = values < 0.0 if strict else values <= 0.0
        if not crossed_all.any():
            return math.pi
        first = int(np.argmax(crossed_all))
        if first > 0:
            previous_angle, previous_value = float(angles[first - 1]), float(func(float(angles[first - 1])))
        angles = angles[first:]
    for angle in angles:
        value = func(float(angle))
        crossed = value < 0.0 if strict else value <= 0.0
        if crossed:
            if previous_value < 0.0 or (not strict and previous_value <= 0.0):
                return previous_angle
            if value == 0.0:
                return float(angle)
            return float(brentq(func, previous_angle, float(angle), xtol=1e-14))
        previous_angle, previous_value = float(angle), value
    return math.pi


def _critical_from_below(robot: Robot, slope: float, before: float, critical: float) -> float:
    """The critical angle from below: ``critical`` if ``x_G >= 0`` there, else the last angle before it (within
    1e-14 rad) where ``x_G >= 0`` (the root finder may put it just past the crossing, where the statics of the
    module docstring no longer guarantee pushing contacts); ``before``: the previous sample."""

    def offset(angle: float) -> float:
        return com_offset(robot, angle, slope)

    if offset(critical) >= 0.0 or offset(before) < 0.0:
        return critical
    return _before_crossing(offset, before, critical, strict=True)


def _before_crossing(func: Callable[[float], float], before: float, root: float, *, strict: bool) -> float:
    """``root`` if ``func`` has not crossed there yet, else the uncrossed end of a bisection of ``[before, root]``
    (``func(before)`` not crossed) down to 1e-14 rad or adjacent floats."""

    def crossed(angle: float) -> bool:
        value = func(angle)
        return value < 0.0 if strict else value <= 0.0

    if not crossed(root):
        return root
    lo, hi = before, root
    while hi - lo > 1e-14:
        middle = 0.5 * (lo + hi)
        if middle in (lo, hi):
            break
        if crossed(middle):
            hi = middle
        else:
            lo = middle
    return lo


def _first_narrow_dip(func: Callable[[float], float], vectorised: Callable[[np.ndarray], np.ndarray]) -> float:
    """First angle in (0, pi] where ``func`` turns negative inside a dip the scan grid does not see; pi if none.

    At each interior local minimum of ``func`` on the :func:`_first_crossing` grid that is not negative, the
    minimum is refined between its neighbours; if it is negative there, the crossing before it is located.
    """
    angles = np.arange(_SCAN_STEP, math.pi + _SCAN_STEP / 2, _SCAN_STEP)
    values = vectorised(angles)
    interior = np.flatnonzero((values[1:-1] <= values[:-2]) & (values[1:-1] <= values[2:]) & (values[1:-1] >= 0.0))
    for i in interior + 1:
        lo, hi = float(angles[i - 1]), float(angles[i + 1])
        lowest = minimize_scalar(func, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        if lowest.fun < 0.0 and func(lo) > 0.0:
            return float(brentq(func, lo, float(lowest.x), xtol=1e-14))
    return math.pi


__all__ = [
    "SLOPE_FAILURES",
    "QuasiStaticCurve",
    "QuasiStaticResult",
    "QuasiStaticState",
    "SlopeLimits",
    "com_offset",
    "critical_angle",
    "quasi_static_state",
    "quasi_static_torque",
    "reach_angle",
    "slope_limits",
    "start_angle",
    "tail_contact_angle",
    "tail_reaches",
    "tail_slip_direction",
]
