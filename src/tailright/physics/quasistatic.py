"""Quasi-static tail torque required for righting, section II.C and Fig. 4.

The motor holds the robot in static equilibrium at every body angle: the
left-hand sides of eqs. (10), (12) and (18) vanish, the shell rolls without slip
(and pivots on its edge past 90 deg), the tail tip stays on the ground and slides
with Coulomb friction, eq. (20). The unknowns are ``(tau, F_b.E1, F_b.E2, F_t.E2)``.

Kinematics (see :mod:`tailright.physics.geometry`). With the support height
``h(theta_b)`` and ``c = cos theta_t``, ``s = sin theta_t``:

* body contact point from the body C.o.M.: ``r_P,b/G,b = (-h', -h)`` (eq. 4);
* tail tip on the ground, eq. (6) generalised: ``l_t s = -h``, on the branch
  ``c >= 0`` that continues from ``theta_t0`` (tail pointing down and to the right);
* system C.o.M. from the body C.o.M.: ``r_G/G,b = (m_t l_G,t / m) (c, s)`` (eq. 16);
* rolling, eq. (5): the body C.o.M. moves ``dx = -h dtheta_b``; differentiating
  ``l_t s = -h`` gives ``dtheta_t = -h' / (l_t c) dtheta_b``, so the tip moves
  horizontally by ``d(x + l_t c) = -h (l_t c + h') / (l_t c) dtheta_b``.

Statics, solved in closed form:

* moment balance about the shell contact point (eq. 12 moved to P_b with eq. 10;
  the tail friction force acts along the ground through P_b and has no moment)::

      F_t.E2 (l_t c + h') = m g x_G,     x_G = h' + (m_t l_G,t / m) c

  where ``x_G`` is how far the system C.o.M. lies to the right of the contact;
* friction at the tip, eq. (20): ``F_t.E1 = -mu_t F_t.E2 sign(v_P,t.E1)``;
* force balance, eq. (10): ``F_b = m g E2 - F_t``;
* tail moment balance about the pivot, eq. (18) with zero left-hand side::

      tau = -l_t (c F_t.E2 - s F_t.E1) + m_t g l_G,t c.

Past the critical angle ``theta_b*`` (``x_G < 0``) gravity tips the robot onto its
legs; the sweep runs from 0 to ``theta_b*``. On that range ``x_G > 0`` implies
``l_t c + h' > 0``, hence ``F_t.E2 >= 0`` and ``F_b.E2 = m g c (l_t - m_t l_G,t/m) /
(l_t c + h') >= 0``: the tail never has to pull and the shell never has to stick
to the ground before the critical angle (a negative ``F_t.E2`` from
:func:`quasi_static_state` means the angle lies past ``theta_b*``). The tip
slides towards ``-E1`` there, so the friction force on the tail points ``+E1``
and ``tau`` is negative (clockwise), as in Fig. 5.

A tail shorter than the largest support height cannot keep its tip on the ground
all the way: it stands vertical (``c = 0``) where ``h = l_t`` and cannot hold the
body further. The sweep then stops at that *reach angle* and the result says the
quasi-static righting is not feasible (beyond the reach angle the tail is taken
to hang vertically down when locating the critical angle).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from tailright.physics.geometry import support_height, support_height_array
from tailright.profiles.schema import GRAVITY, Robot, Surface

_SCAN_STEP = math.radians(0.25)
"""Grid step used to bracket the critical and reach angles before root finding."""


@dataclass(frozen=True)
class QuasiStaticState:
    """Static equilibrium at one body angle (SI; forces on the robot from the ground).

    ``torque`` is the motor torque on the tail, eq. (19) sign convention (negative =
    clockwise relative to the body). ``tail_slip_direction`` is the sign of the tail
    tip's horizontal velocity as the body angle increases (-1: towards -E1).
    ``com_offset`` is ``x_G``, the horizontal distance from the shell contact point to
    the system C.o.M. (positive: the C.o.M. is right of the contact, gravity resists).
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
    """The equilibrium along the sweep, for plotting (arrays over ``body_angle``)."""

    body_angle: np.ndarray
    tail_angle: np.ndarray
    torque: np.ndarray
    body_force_horizontal: np.ndarray
    body_force_normal: np.ndarray
    tail_force_horizontal: np.ndarray
    tail_force_normal: np.ndarray


@dataclass(frozen=True)
class QuasiStaticResult:
    """Quasi-static torque requirement (section II.C).

    * ``required_torque``: largest ``|tau|`` over the swept range (N m), the quasi-static
      lower limit on the stall torque ``tau_s``;
    * ``peak_angle``: body angle where it occurs (rad);
    * ``critical_angle``: ``theta_b*``, past which gravity tips the robot onto its legs;
    * ``shell_in_cone``: the shell's static force stays inside its friction cone
      (``|F_b.E1| <= mu_b F_b.E2``, ``F_b.E2 >= 0``) over the sweep; if not,
      ``cone_exit_angle`` is the first swept angle where it leaves it (the shell would
      slide there and the no-slip assumption of the model does not hold);
    * ``tail_reaches``: the tail tip reaches the ground up to the critical angle; if not,
      ``reach_angle`` is where the tail stands vertical and the sweep stops;
    * ``feasible``: quasi-static righting is possible (the tail reaches);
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


def tail_contact_angle(robot: Robot, body_angle: float) -> float:
    """Absolute tail angle with the tip on the ground, eq. (6): ``l_t sin theta_t = -h``.

    On the branch ``cos theta_t >= 0`` that continues from ``theta_t0``. Where the tail
    is too short (``h > l_t``) it is returned vertical (``-pi/2``); see :func:`tail_reaches`.
    """
    h = _support(robot, body_angle)[0]
    return -math.asin(min(1.0, h / robot.tail.length))


def tail_reaches(robot: Robot, body_angle: float) -> bool:
    """Whether the tail tip can touch the ground at this body angle (``h <= l_t``)."""
    return _support(robot, body_angle)[0] <= robot.tail.length


def com_offset(robot: Robot, body_angle: float) -> float:
    """Horizontal distance from the shell contact to the system C.o.M., ``x_G`` (m).

    ``x_G = h' + (m_t l_G,t / m) cos theta_t`` from eqs. (4) and (16); positive while
    gravity holds the robot back towards the inverted pose.
    """
    dh = _support(robot, body_angle)[1]
    tail = robot.tail
    return dh + tail.mass * tail.com_distance / robot.total_mass * math.cos(tail_contact_angle(robot, body_angle))


def tail_slip_direction(robot: Robot, body_angle: float) -> float:
    """Sign of the tail tip's horizontal velocity ``v_P,t.E1`` as ``theta_b`` increases.

    From rolling without slip: ``d(x_G,b + l_t cos theta_t)/dtheta_b = -h (l_t c + h')/(l_t c)``;
    the factor ``1/(l_t c)`` is non-negative on the ``c >= 0`` branch (taken as ``c -> 0+``
    at the reach limit). Returns -1, 0 or +1.
    """
    h, dh, _ = _support(robot, body_angle)
    lever = robot.tail.length * math.cos(tail_contact_angle(robot, body_angle)) + dh
    return float(-np.sign(h * lever))


def critical_angle(robot: Robot) -> float:
    """Critical body angle ``theta_b*``: the first angle past which ``x_G < 0`` (rad).

    Past it the system C.o.M. is left of the shell contact and gravity tips the robot
    onto its legs. It lies slightly past 90 deg for the paper's robot (shell edge pivot,
    the tail's weight to the right), and is 0 when the inverted pose is already
    unstable (e.g. a large shell offset ``h_c``).
    """
    return _first_crossing(
        lambda a: com_offset(robot, a), strict=True, vectorised=lambda a: _com_offset_array(robot, a)
    )


def reach_angle(robot: Robot) -> float | None:
    """First body angle at which the support height reaches the tail length, or ``None``."""
    length = robot.tail.length
    angle = _first_crossing(
        lambda a: length - _support(robot, a)[0],
        strict=False,
        vectorised=lambda a: length - _support_array(robot, a)[0],
    )
    return None if angle >= math.pi else angle


def quasi_static_state(robot: Robot, surface: Surface, body_angle: float) -> QuasiStaticState:
    """Static equilibrium at ``body_angle``: eqs. (10), (12), (18) with zero left sides and (20).

    See the module docstring for the closed-form solution. The tail tip slides with
    friction ``mu_tail`` in the direction the rolling kinematics give.
    """
    h, dh, _ = _support(robot, body_angle)
    tail = robot.tail
    weight = robot.weight
    tail_angle = tail_contact_angle(robot, body_angle)
    c, s = math.cos(tail_angle), math.sin(tail_angle)
    x_g = com_offset(robot, body_angle)
    lever = tail.length * c + dh  # tip minus shell contact, horizontally
    tail_normal = weight * x_g / lever if lever != 0.0 else math.copysign(math.inf, x_g)
    direction = tail_slip_direction(robot, body_angle)
    tail_horizontal = -surface.mu_tail * tail_normal * direction
    torque = -tail.length * (c * tail_normal - s * tail_horizontal) + tail.mass * GRAVITY * tail.com_distance * c
    return QuasiStaticState(
        body_angle=body_angle,
        tail_angle=tail_angle,
        torque=torque,
        body_force_horizontal=-tail_horizontal,
        body_force_normal=weight - tail_normal,
        tail_force_horizontal=tail_horizontal,
        tail_force_normal=tail_normal,
        tail_slip_direction=direction,
        com_offset=x_g,
        tail_reaches=h <= tail.length,
    )


def quasi_static_torque(robot: Robot, surface: Surface, *, num_angles: int = 721) -> QuasiStaticResult:
    """Quasi-static torque requirement over ``0 <= theta_b <= min(theta_b*, reach angle)``.

    The curve is sampled at ``num_angles`` evenly spaced body angles; the peak is then
    refined by a bounded scalar search, so ``required_torque`` does not depend on the grid.
    """
    if num_angles < 3:
        raise ValueError(f"num_angles must be at least 3, got {num_angles}")
    critical = critical_angle(robot)
    reach = reach_angle(robot)
    reaches = reach is None or reach >= critical
    end = critical if reaches else float(reach)  # type: ignore[arg-type]
    angles = np.linspace(0.0, end, num_angles)
    states = _states_array(robot, surface, angles)
    torque = states["torque"]
    body_horizontal = states["body_force_horizontal"]
    body_normal = states["body_force_normal"]

    peak_index = int(np.argmax(np.abs(torque)))
    peak_angle, required = float(angles[peak_index]), float(abs(torque[peak_index]))
    if end > 0.0:
        lo, hi = angles[max(peak_index - 1, 0)], angles[min(peak_index + 1, num_angles - 1)]
        refined = minimize_scalar(
            lambda a: -abs(quasi_static_state(robot, surface, a).torque),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-10},
        )
        if -refined.fun > required:
            peak_angle, required = float(refined.x), float(-refined.fun)

    slack = 1e-12 * robot.weight
    outside = (np.abs(body_horizontal) > surface.mu_body * body_normal + slack) | (body_normal < -slack)
    exit_angle = float(angles[int(np.argmax(outside))]) if outside.any() else None

    reason = (
        ""
        if reaches
        else (
            f"the tail ({robot.tail.length * 100:g} cm) stands vertical at body angle {math.degrees(end):.1f} deg "
            f"and cannot hold the body up to the critical angle {math.degrees(critical):.1f} deg"
        )
    )
    curve = QuasiStaticCurve(
        body_angle=angles,
        tail_angle=states["tail_angle"],
        torque=torque,
        body_force_horizontal=body_horizontal,
        body_force_normal=body_normal,
        tail_force_horizontal=states["tail_force_horizontal"],
        tail_force_normal=states["tail_force_normal"],
    )
    return QuasiStaticResult(
        required_torque=required,
        peak_angle=peak_angle,
        critical_angle=critical,
        shell_in_cone=exit_angle is None,
        cone_exit_angle=exit_angle,
        tail_reaches=reaches,
        reach_angle=None if reaches else end,
        feasible=reaches,
        reason=reason,
        curve=curve,
    )


def _support_array(robot: Robot, angles: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`tailright.physics.geometry.support_height_array` for this robot's shell."""
    shell = robot.shell
    return support_height_array(angles, shell.major_radius, shell.minor_radius, shell.offset)


def _com_offset_array(robot: Robot, angles: np.ndarray) -> np.ndarray:
    """:func:`com_offset` over an array of body angles."""
    h, dh, _ = _support_array(robot, angles)
    tail = robot.tail
    tail_angle = -np.arcsin(np.minimum(1.0, h / tail.length))
    return dh + tail.mass * tail.com_distance / robot.total_mass * np.cos(tail_angle)


def _states_array(robot: Robot, surface: Surface, angles: np.ndarray) -> dict[str, np.ndarray]:
    """:func:`quasi_static_state` over an array of body angles (the same closed form, vectorised)."""
    h, dh, _ = _support_array(robot, angles)
    tail = robot.tail
    weight = robot.weight
    tail_angle = -np.arcsin(np.minimum(1.0, h / tail.length))
    c, s = np.cos(tail_angle), np.sin(tail_angle)
    x_g = dh + tail.mass * tail.com_distance / robot.total_mass * c
    lever = tail.length * c + dh
    with np.errstate(divide="ignore", invalid="ignore"):
        tail_normal = np.where(
            lever != 0.0, weight * x_g / np.where(lever != 0.0, lever, 1.0), np.copysign(np.inf, x_g)
        )
    direction = -np.sign(h * lever)
    tail_horizontal = -surface.mu_tail * tail_normal * direction
    torque = -tail.length * (c * tail_normal - s * tail_horizontal) + tail.mass * GRAVITY * tail.com_distance * c
    return {
        "tail_angle": tail_angle,
        "torque": torque,
        "body_force_horizontal": -tail_horizontal,
        "body_force_normal": weight - tail_normal,
        "tail_force_horizontal": tail_horizontal,
        "tail_force_normal": tail_normal,
    }


def _support(robot: Robot, body_angle: float) -> tuple[float, float, float]:
    shell = robot.shell
    return support_height(body_angle, shell.major_radius, shell.minor_radius, shell.offset)


def _first_crossing(
    func: Callable[[float], float],
    *,
    strict: bool,
    vectorised: Callable[[np.ndarray], np.ndarray] | None = None,
) -> float:
    """First angle in (0, pi] where ``func`` turns negative (``strict``) or non-positive; pi if none.

    The bracketing scan evaluates ``vectorised`` (the same function over an array) on the
    whole grid at once when given; the root inside the bracket is found with ``func``.
    """
    angles = np.arange(_SCAN_STEP, math.pi + _SCAN_STEP / 2, _SCAN_STEP)
    previous_angle, previous_value = 0.0, func(0.0)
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


__all__ = [
    "QuasiStaticCurve",
    "QuasiStaticResult",
    "QuasiStaticState",
    "com_offset",
    "critical_angle",
    "quasi_static_state",
    "quasi_static_torque",
    "reach_angle",
    "tail_contact_angle",
    "tail_reaches",
    "tail_slip_direction",
]
