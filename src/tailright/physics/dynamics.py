"""Equations of motion of the tailed robot in the roll plane, eqs. (5)-(20).

The paper writes the balance laws (10), (12) and (18) with the contact
kinematics (5)-(8) substituted for one particular contact case. Here the same
Newton-Euler equations are written once, in the generalised coordinates

    q = (x, y, theta_b, theta_t)

(body C.o.M. position, body angle, absolute tail angle; the tail pivots at the
body C.o.M.), and every contact case is a choice of which contact constraints
are active. For a given :class:`~tailright.physics.modes.Mode` the unknowns are
``q_ddot`` and the contact forces of the active constraints; the equations are

    M(q) q_ddot = Q(q, q_dot) + sum_i  W_i lambda_i        (balance: eqs. 10, 12, 18)
    A_j(q) q_ddot = b_j(q, q_dot)                          (contact kinematics: eqs. 5-8)

with, per contact,

* on the ground (normal constraint, acceleration level: gap'' = 0),
* sticking (no slip; for the shell this is rolling without slip, eq. 5),
* sliding: the tangential force is ``-mu N sign(slip)`` (eq. 20), so only N is unknown.

Mass matrix (body mass m_b and inertia J_b, tail mass m_t, inertia J_t about its
own C.o.M. at l_G,t from the pivot, m = m_b + m_t)::

    M = [[m, 0, 0, -m_t l_G sin th_t],
         [0, m, 0,  m_t l_G cos th_t],
         [0, 0, J_b, 0],
         [., ., 0, J_t + m_t l_G^2]]   (symmetric)

Eliminating the pivot force gives exactly the paper's eqs. (10), (12) with (11)
and (18); the angular momentum about the system C.o.M. has the reduced-mass
term of eq. (11).

Contact geometry (see :mod:`tailright.physics.geometry`): the shell touches the
ground where the body C.o.M. height equals the support height h(theta_b), the
contact point is ``(-h', -h)`` from the body C.o.M., so

* body gap ``g_b = y - h``; normal row ``(0, 1, -h', 0)``, rhs ``h'' w_b^2``;
* body slip velocity ``s_b = x_dot + h w_b``; row ``(1, 0, h, 0)``, rhs ``-h' w_b^2``;
* tail gap ``g_t = y + l_t sin th_t``; row ``(0, 1, 0, l_t cos th_t)``, rhs ``l_t sin th_t w_t^2``;
* tail slip ``s_t = x_dot - l_t sin th_t w_t``; row ``(1, 0, 0, -l_t sin th_t)``, rhs ``l_t cos th_t w_t^2``.

The force directions are the transposes of the same rows (virtual work), so the
model is energy-consistent: motor work minus friction dissipation equals the
change of kinetic plus potential energy.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tailright.physics.geometry import HALF_PI, support_height
from tailright.physics.modes import OFF, STICK, Mode
from tailright.physics.motor import motor_torque
from tailright.profiles.schema import GRAVITY, Robot, Surface

N_Q = 4  # generalised coordinates (x, y, theta_b, theta_t)
N_STATE = 8 + 3  # q, q_dot, motor work, body friction work, tail friction work


@dataclass(frozen=True)
class Parameters:
    """The model's parameters as SI floats (Table I symbols, spelled out)."""

    body_mass: float
    body_inertia: float
    tail_mass: float
    tail_inertia: float
    tail_length: float
    tail_com_distance: float
    major_radius: float
    minor_radius: float
    shell_offset: float
    stall_torque: float
    no_load_speed: float
    mu_body: float
    mu_tail: float
    gravity: float = GRAVITY

    @classmethod
    def from_profiles(cls, robot: Robot, surface: Surface) -> Parameters:
        """Collect the parameters of a robot on a surface."""
        return cls(
            body_mass=robot.body.mass,
            body_inertia=robot.body.inertia,
            tail_mass=robot.tail.mass,
            tail_inertia=robot.tail.inertia,
            tail_length=robot.tail.length,
            tail_com_distance=robot.tail.com_distance,
            major_radius=robot.shell.major_radius,
            minor_radius=robot.shell.minor_radius,
            shell_offset=robot.shell.offset,
            stall_torque=robot.motor.stall_torque,
            no_load_speed=robot.motor.no_load_speed,
            mu_body=surface.mu_body,
            mu_tail=surface.mu_tail,
        )

    @property
    def total_mass(self) -> float:
        """m = m_b + m_t."""
        return self.body_mass + self.tail_mass

    @property
    def weight(self) -> float:
        """m g, the unit of reported contact forces."""
        return self.total_mass * self.gravity


def support(p: Parameters, body_angle: float, edge: bool) -> tuple[float, float, float]:
    """Support height h and its derivatives, with the region chosen explicitly.

    ``edge`` selects the edge-pivot branch (past 90 deg); the caller decides the
    region per integration segment so that the kink at exactly 90 deg is never
    evaluated on the wrong side.
    """
    return support_height(body_angle, p.major_radius, p.minor_radius, p.shell_offset, edge=edge)


def edge_region(body_angle: float, body_rate: float) -> bool:
    """Whether a segment starting at this body angle lies past 90 deg (edge pivot)."""
    if abs(body_angle - HALF_PI) < 1e-12:
        return body_rate > 0.0
    return body_angle > HALF_PI


@dataclass(frozen=True)
class ModeSolution:
    """Accelerations and contact forces of one mode at one state (world frame)."""

    qdd: np.ndarray  # (x_ddot, y_ddot, theta_b_ddot, theta_t_ddot)
    body_force: tuple[float, float]  # (F_b.E1, F_b.E2)
    tail_force: tuple[float, float]  # (F_t.E1, F_t.E2)
    torque: float  # motor torque on the tail, eq. (19)
    ok: bool = True  # False when the mode's linear system is singular


@dataclass(frozen=True)
class Kinematics:
    """Contact gaps, gap rates and slip velocities at a state."""

    body_gap: float
    body_gap_rate: float
    body_slip: float
    tail_gap: float
    tail_gap_rate: float
    tail_slip: float
    relative_speed: float


def kinematics(p: Parameters, z: np.ndarray, edge: bool) -> Kinematics:
    """Gaps (contact heights), their rates, and slip velocities (positive = +E1)."""
    _, y, tb, tt, xd, yd, wb, wt = z[:8]
    h, dh, _ = support(p, tb, edge)
    ct, st = math.cos(tt), math.sin(tt)
    lt = p.tail_length
    return Kinematics(
        body_gap=y - h,
        body_gap_rate=yd - dh * wb,
        body_slip=xd + h * wb,
        tail_gap=y + lt * st,
        tail_gap_rate=yd + lt * ct * wt,
        tail_slip=xd - lt * st * wt,
        relative_speed=wt - wb,
    )


def solve_mode(p: Parameters, mode: Mode, z: np.ndarray, edge: bool) -> ModeSolution:
    """Solve the balance laws and the mode's contact constraints for accelerations and forces."""
    _, _, tb, tt, _, _, wb, wt = z[:8]
    mb, mt, lg, lt = p.body_mass, p.tail_mass, p.tail_com_distance, p.tail_length
    m = mb + mt
    ct, st = math.cos(tt), math.sin(tt)
    tau = motor_torque(wt - wb, p.stall_torque, p.no_load_speed)
    h, dh, d2h = support(p, tb, edge)

    # Balance laws: M q_ddot - W lambda = Q - c
    n_unknown = N_Q
    cols: list[tuple[tuple[float, float, float, float], int]] = []  # (force direction, kind)
    rows: list[tuple[tuple[float, float, float, float], float]] = []
    body_n = (0.0, 1.0, -dh, 0.0)
    body_t = (1.0, 0.0, h, 0.0)
    tail_n = (0.0, 1.0, 0.0, lt * ct)
    tail_t = (1.0, 0.0, 0.0, -lt * st)
    body_rhs_n, body_rhs_t = d2h * wb * wb, -dh * wb * wb
    tail_rhs_n, tail_rhs_t = lt * st * wt * wt, lt * ct * wt * wt

    layout: list[tuple[str, str, float]] = []  # (contact, component, friction factor)
    for contact, cmode, n_dir, t_dir, rhs_n, rhs_t, mu in (
        ("body", mode.body, body_n, body_t, body_rhs_n, body_rhs_t, p.mu_body),
        ("tail", mode.tail, tail_n, tail_t, tail_rhs_n, tail_rhs_t, p.mu_tail),
    ):
        if cmode == OFF:
            continue
        if cmode == STICK:
            cols.append((n_dir, 0))
            rows.append((n_dir, rhs_n))
            layout.append((contact, "n", 0.0))
            cols.append((t_dir, 0))
            rows.append((t_dir, rhs_t))
            layout.append((contact, "t", 0.0))
        else:  # sliding with sign +1/-1: F_t = -mu sigma N
            sigma = 1.0 if cmode > 0 else -1.0
            f = -mu * sigma
            cols.append((tuple(a + f * b for a, b in zip(n_dir, t_dir, strict=True)), 0))  # type: ignore[arg-type]
            rows.append((n_dir, rhs_n))
            layout.append((contact, "slide", f))
    n = n_unknown + len(cols)
    a = np.zeros((n, n))
    rhs = np.zeros(n)
    a[0, 0] = m
    a[0, 3] = -mt * lg * st
    a[1, 1] = m
    a[1, 3] = mt * lg * ct
    a[2, 2] = p.body_inertia
    a[3, 0] = -mt * lg * st
    a[3, 1] = mt * lg * ct
    a[3, 3] = p.tail_inertia + mt * lg * lg
    g = p.gravity
    rhs[0] = mt * lg * ct * wt * wt
    rhs[1] = -m * g + mt * lg * st * wt * wt
    rhs[2] = -tau
    rhs[3] = tau - mt * g * lg * ct
    for j, ((direction, _), (row, r)) in enumerate(zip(cols, rows, strict=True)):
        k = N_Q + j
        for i in range(N_Q):
            a[i, k] = -direction[i]
            a[k, i] = row[i]
        rhs[k] = r
    try:
        u = np.linalg.solve(a, rhs)
        ok = bool(np.all(np.isfinite(u)))
    except np.linalg.LinAlgError:
        u = np.full(n, np.nan)
        ok = False
    forces = {"body": [0.0, 0.0], "tail": [0.0, 0.0]}
    for j, (contact, comp, f) in enumerate(layout):
        lam = float(u[N_Q + j])
        if comp == "n":
            forces[contact][1] = lam
        elif comp == "t":
            forces[contact][0] = lam
        else:
            forces[contact][1] = lam
            forces[contact][0] = f * lam
    return ModeSolution(
        qdd=u[:N_Q].copy(),
        body_force=(forces["body"][0], forces["body"][1]),
        tail_force=(forces["tail"][0], forces["tail"][1]),
        torque=tau,
        ok=ok,
    )


def state_derivative(p: Parameters, z: np.ndarray, sol: ModeSolution, edge: bool) -> np.ndarray:
    """dz/dt: velocities, accelerations, motor power and friction dissipation rates."""
    kin = kinematics(p, z, edge)
    out = np.empty(N_STATE)
    out[0:4] = z[4:8]
    out[4:8] = sol.qdd
    out[8] = sol.torque * kin.relative_speed  # motor power into the mechanism
    out[9] = -sol.body_force[0] * kin.body_slip  # power dissipated at the shell (>= 0 when sliding)
    out[10] = -sol.tail_force[0] * kin.tail_slip  # power dissipated at the tail tip
    return out


def mechanical_energy(p: Parameters, z: np.ndarray) -> float:
    """Kinetic plus potential energy T + V (J), ground at height 0."""
    _, y, _, tt, xd, yd, wb, wt = z[:8]
    mb, mt, lg = p.body_mass, p.tail_mass, p.tail_com_distance
    m = mb + mt
    ct, st = math.cos(tt), math.sin(tt)
    kinetic = 0.5 * m * (xd * xd + yd * yd) + mt * lg * wt * (-st * xd + ct * yd)
    kinetic += 0.5 * (p.tail_inertia + mt * lg * lg) * wt * wt + 0.5 * p.body_inertia * wb * wb
    potential = p.gravity * (m * y + mt * lg * st)
    return kinetic + potential
