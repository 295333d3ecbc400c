"""Aerial righting with an inertial tail, the comparison model of Fig. 6a.

Johnson, Libby et al., "Tail assisted dynamic self righting" (CLAWAR 2012), as used
by the paper for Fig. 6a: body and tail in free flight (no contact, gravity acts only
on the C.o.M. and does not rotate anything), zero total angular momentum about the
system C.o.M., the tail driven by the same motor law, eq. (19).

Tail model. The inertial tail is an end (point) mass ``m_e`` at ``l_t`` from the pivot,
which is the body C.o.M. By default the light tail rod of Table I (``m_t``, ``J_t``,
``l_G,t``) is *not* included: Fig. 6a varies only the end mass and the length, and the
Table I tail is what the terrestrial model uses instead. ``include_tail_rod=True``
lumps the rod with the end mass into one rigid tail (see :func:`aerial_tail_inertia`);
its ``J_t = 135 g cm^2`` is a quarter of ``J_b`` and would bring the 9 cm righting times
down to 170.7 ms (2.6%) and 142.5 ms (10.3%), far from the paper's 223 ms and 146 ms,
whereas the bare end mass gives 222.9 ms and 146.5 ms.

Angular momentum, as in eq. (11) with the tail C.o.M. at distance ``d`` from the pivot
(``d = l_t`` and ``J_T = 0`` for the bare end mass)::

    H = J_b theta_b_dot + I_t theta_t_dot = 0,   I_t = J_T + m_b M_T / (m_b + M_T) d^2.

The pivot is at the body C.o.M., so the pivot force has no moment about it:
``J_b theta_b_ddot = -tau`` and hence ``I_t theta_t_ddot = tau``. The relative angle
``phi = theta_t - theta_b`` then obeys ``I phi_ddot = tau`` with the reduced inertia
``I = J_b I_t / (J_b + I_t)``, and ``theta_b = -I_t / (J_b + I_t) phi`` at all times.

Closed form. From rest the motor turns the tail clockwise relative to the body
(``phi_dot < 0``), where eq. (19) is linear: ``tau = -tau_s (1 + phi_dot / omega_nl)``.
With ``u = -phi_dot``::

    I u_dot = tau_s (1 - u / omega_nl)  =>  u = omega_nl (1 - exp(-t / T)),  T = I omega_nl / tau_s,
    |phi|(t) = omega_nl (t - T (1 - exp(-t / T))).

Righting (body roll of 180 deg) is reached when ``|phi| = pi (J_b + I_t) / I_t``, solved
for ``t`` with Brent's method; the tail turns ``(J_b + I_t) / (2 I_t)`` revolutions
relative to the body meanwhile, more than one when ``I_t < J_b``.
:func:`aerial_righting_ode` integrates the same equations numerically as a cross-check.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from tailright.physics.motor import motor_torque
from tailright.profiles.schema import Robot

RIGHTED_ANGLE = math.pi
"""Body roll that counts as righted (rad)."""


@dataclass(frozen=True)
class AerialResult:
    """Aerial righting with an inertial tail (SI).

    ``righting_time``: time for the body to roll 180 deg from rest (s; ``inf`` when it
    cannot). ``tail_revolutions``: tail rotation relative to the body at that time, in
    turns. ``needs_multiple_revolutions``: more than one relative turn is needed (a tail
    with a limited sweep could not right this way). ``tail_inertia`` is ``I_t`` (the
    tail's inertia term in H), ``reduced_inertia`` is ``J_b I_t / (J_b + I_t)`` and
    ``time_constant`` is the motor's spin-up time ``T``.
    """

    righted: bool
    righting_time: float
    tail_revolutions: float
    needs_multiple_revolutions: bool
    reason: str
    end_mass: float
    tail_length: float
    tail_inertia: float
    reduced_inertia: float
    time_constant: float

    @property
    def righting_time_ms(self) -> float:
        """Righting time in ms (display only)."""
        return self.righting_time * 1e3


def robot_mass(robot: Robot) -> float:
    """The mass that tail end-mass fractions refer to: the robot's total mass ``m_b + m_t`` (kg).

    The paper calls the 77.5 g of body and tail the robot's mass (abstract, section
    III.A), and Fig. 6a's "end mass ranging from 2.6% to 10.3% robot mass" are then the
    round 2 g and 8 g (2.58% and 10.32% of 77.5 g; of the 76.7 g body they would read
    2.6% and 10.4%). At 9 cm this model gives 222.9 ms and 146.5 ms against the paper's
    223 ms and 146 ms (fractions of ``m_b`` instead: 224.2 ms and 146.7 ms). The light
    Table I tail rod is not part of the aerial model (see the module docstring), so the
    reduced mass of eq. (11) pairs the end mass with the body mass ``m_b``.
    """
    return robot.total_mass


def end_mass_from_fraction(robot: Robot, fraction: float) -> float:
    """Tail end mass (kg) that is ``fraction`` of :func:`robot_mass` (0.026 for 2.6%)."""
    return fraction * robot_mass(robot)


def end_mass_fraction(robot: Robot, end_mass: float) -> float:
    """Tail end mass as a fraction of :func:`robot_mass`."""
    return end_mass / robot_mass(robot)


def aerial_tail_inertia(robot: Robot, end_mass: float, tail_length: float, *, include_tail_rod: bool = False) -> float:
    """The tail term ``I_t`` of the angular momentum, eq. (11) with the tail's C.o.M. at ``d``.

    ``I_t = J_T + m_b M_T / (m_b + M_T) d^2`` for a tail of mass ``M_T`` and inertia ``J_T``
    about its own C.o.M. at ``d`` from the pivot. The bare end mass has ``M_T = m_e``,
    ``d = l_t``, ``J_T = 0``. With the rod, ``M_T = m_t + m_e``,
    ``d = (m_t l_G,t + m_e l_t) / M_T`` and ``J_T = J_t + m_t (l_G,t - d)^2 + m_e (l_t - d)^2``.
    """
    if include_tail_rod:
        tail = robot.tail
        rod_mass, rod_distance, rod_inertia = tail.mass, tail.com_distance, tail.inertia
    else:
        rod_mass, rod_distance, rod_inertia = 0.0, 0.0, 0.0
    tail_mass = rod_mass + end_mass
    if tail_mass <= 0.0:
        return rod_inertia
    distance = (rod_mass * rod_distance + end_mass * tail_length) / tail_mass
    own_inertia = rod_inertia + rod_mass * (rod_distance - distance) ** 2 + end_mass * (tail_length - distance) ** 2
    body_mass = robot.body.mass
    return own_inertia + body_mass * tail_mass / (body_mass + tail_mass) * distance**2


def relative_tail_angle(time: float, no_load_speed: float, time_constant: float) -> float:
    """``|theta_t - theta_b|`` after ``time`` s from rest: ``omega_nl (t - T (1 - exp(-t/T)))``."""
    return no_load_speed * (time + time_constant * math.expm1(-time / time_constant))


def aerial_righting(
    robot: Robot,
    end_mass: float,
    *,
    tail_length: float | None = None,
    include_tail_rod: bool = False,
) -> AerialResult:
    """Aerial righting time from rest, closed form (module docstring) and Brent's method.

    ``tail_length`` defaults to the robot's tail length; ``end_mass`` in kg (see
    :func:`end_mass_from_fraction`).
    """
    length, inertia, reduced, time_constant, target = _setup(robot, end_mass, tail_length, include_tail_rod)
    if inertia <= 0.0:
        return _not_righted(end_mass, length, inertia, "the tail has no inertia to push against")
    omega = robot.motor.no_load_speed
    # omega (t - T) <= |phi| < omega (t - T (1 - exp(-t/T))): the root lies in [target/omega, target/omega + T];
    # widen by T on each side so that rounding cannot close the bracket.
    lower, upper = max(0.0, target / omega - time_constant), target / omega + 2.0 * time_constant
    time = float(
        brentq(lambda t: relative_tail_angle(t, omega, time_constant) - target, lower, upper, xtol=1e-15, rtol=1e-15)
    )
    return _righted(time, target, end_mass, length, inertia, reduced, time_constant)


def aerial_righting_ode(
    robot: Robot,
    end_mass: float,
    *,
    tail_length: float | None = None,
    include_tail_rod: bool = False,
    rtol: float = 1e-11,
    method: str | None = None,
) -> AerialResult:
    """The same model integrated numerically (``solve_ivp``, event at 180 deg).

    State ``(theta_b, theta_t, theta_b_dot, theta_t_dot)``; ``J_b theta_b_ddot = -tau``,
    ``I_t theta_t_ddot = tau`` with ``tau`` from eq. (19) on ``theta_t_dot - theta_b_dot``.
    A cross-check of :func:`aerial_righting`. The relative speed relaxes with the time
    constant ``T``; when ``T`` is tiny against the righting time the problem is stiff, so
    ``method=None`` picks the implicit ``Radau`` there (``T`` below 1% of ``pi (J_b + I_t) /
    (I_t omega_nl)``) and the explicit ``DOP853`` otherwise.
    """
    length, inertia, reduced, time_constant, target = _setup(robot, end_mass, tail_length, include_tail_rod)
    if inertia <= 0.0:
        return _not_righted(end_mass, length, inertia, "the tail has no inertia to push against")
    body_inertia = robot.body.inertia
    motor = robot.motor

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        tau = motor_torque(y[3] - y[2], motor.stall_torque, motor.no_load_speed)
        return [y[2], y[3], -tau / body_inertia, tau / inertia]

    def righted(_t: float, y: np.ndarray) -> float:
        return y[0] - RIGHTED_ANGLE

    righted.terminal = True  # type: ignore[attr-defined]
    righted.direction = 1.0  # type: ignore[attr-defined]
    horizon = 2.0 * (target / motor.no_load_speed + time_constant)
    if method is None:
        method = "Radau" if time_constant < 0.01 * target / motor.no_load_speed else "DOP853"
    solution = solve_ivp(
        rhs,
        (0.0, horizon),
        [0.0, 0.0, 0.0, 0.0],
        method=method,
        events=righted,
        rtol=rtol,
        atol=1e-14,
        max_step=horizon / 200.0,
    )
    if not solution.t_events[0].size:
        return _not_righted(end_mass, length, inertia, f"no 180 deg roll within {horizon:g} s (ODE)")
    time = float(solution.t_events[0][0])
    state = solution.y_events[0][0]
    return _righted(time, abs(state[1] - state[0]), end_mass, length, inertia, reduced, time_constant)


def _setup(
    robot: Robot, end_mass: float, tail_length: float | None, include_tail_rod: bool
) -> tuple[float, float, float, float, float]:
    if not (math.isfinite(end_mass) and end_mass >= 0.0):
        raise ValueError(f"end mass must be a non-negative mass in kg, got {end_mass!r}")
    length = robot.tail.length if tail_length is None else tail_length
    if not (math.isfinite(length) and length > 0.0):
        raise ValueError(f"tail length must be positive, got {length!r} m")
    inertia = aerial_tail_inertia(robot, end_mass, length, include_tail_rod=include_tail_rod)
    body_inertia = robot.body.inertia
    if inertia <= 0.0:
        return length, inertia, 0.0, 0.0, math.inf
    reduced = body_inertia * inertia / (body_inertia + inertia)
    time_constant = reduced * robot.motor.no_load_speed / robot.motor.stall_torque
    target = RIGHTED_ANGLE * (body_inertia + inertia) / inertia
    return length, inertia, reduced, time_constant, target


def _righted(
    time: float,
    relative_angle: float,
    end_mass: float,
    length: float,
    inertia: float,
    reduced: float,
    time_constant: float,
) -> AerialResult:
    revolutions = relative_angle / (2.0 * math.pi)
    return AerialResult(
        righted=True,
        righting_time=time,
        tail_revolutions=revolutions,
        needs_multiple_revolutions=revolutions > 1.0,
        reason="",
        end_mass=end_mass,
        tail_length=length,
        tail_inertia=inertia,
        reduced_inertia=reduced,
        time_constant=time_constant,
    )


def _not_righted(end_mass: float, length: float, inertia: float, reason: str) -> AerialResult:
    return AerialResult(
        righted=False,
        righting_time=math.inf,
        tail_revolutions=math.inf,
        needs_multiple_revolutions=True,
        reason=reason,
        end_mass=end_mass,
        tail_length=length,
        tail_inertia=inertia,
        reduced_inertia=0.0,
        time_constant=0.0,
    )


__all__ = [
    "RIGHTED_ANGLE",
    "AerialResult",
    "aerial_righting",
    "aerial_righting_ode",
    "aerial_tail_inertia",
    "end_mass_fraction",
    "end_mass_from_fraction",
    "relative_tail_angle",
    "robot_mass",
]
