"""The impact law: a perfectly plastic impact with Coulomb friction on several contacts at once.

When a contact closes with an approaching normal velocity, the velocities jump. The law
(Moreau's plastic impact with Coulomb friction on the impulses) is written once here, over
plain arrays, so that every integrator and the tail lock use the same code:

* generalised velocities before and after, ``u_minus`` and ``u_plus``, and the mass matrix
  ``M`` of the generalised coordinates;
* per contact ``i`` a normal row ``n_i`` and a tangent row ``t_i`` (the contact point's
  velocity is ``(t_i . u, n_i . u)``), a friction coefficient ``mu_i`` and a flag saying
  whether the contact takes part (it is closing or closed);
* optionally bilateral rows ``b_j`` that must hold after the impact (the tail lock:
  tail rate equal to body rate) with impulses of either sign.

Post-impact velocities are ``u_plus = u_minus + M^-1 (sum_i n_i P_n,i + t_i P_t,i + sum_j b_j P_j)``,
and each taking-part contact is in exactly one of three states:

* **separating**: ``P = 0`` and post normal velocity ``>= 0``;
* **sticking**: post normal and tangential velocity ``0``, ``P_n >= 0``, ``|P_t| <= mu P_n``;
* **sliding** in direction ``s = +-1``: post normal velocity ``0``, ``P_n >= 0``,
  ``P_t = -mu P_n s`` and ``s * (post tangential velocity) >= 0``.

Among the consistent combinations the one with the fewest separating contacts, then the fewest
sliding ones, is taken (the preference of the continuous mode selection); ties go to the first
in a fixed enumeration order, so the result is deterministic.

Energy: with ``u_minus = u_plus - M^-1 J^T P`` the kinetic energy changes by
``P . (J u_plus) - 1/2 P^T J M^-1 J^T P``; complementarity makes ``P_n v_n+ = 0``, friction
makes ``P_t v_t+ = -mu P_n |v_t+| <= 0`` and the bilateral rows have ``v+ = 0``, so the kinetic
energy never increases at an impact (tests check it, with hypothesis, on random systems).

When no combination is consistent (a Painleve-type paradox at the velocity level, or a
rank-deficient system whose minimum-norm impulses violate the cones) the status says so;
the caller reports it, nothing is guessed.

Redundant contacts (more constraints than the body has freedoms, e.g. two legs and the tail
tip on a locked robot) are handled by the enumeration: the system is solved in the least-squares
sense (minimum-norm impulses, exact post-impact velocities when the constraints are compatible),
and a redundant contact that would need a pulling impulse is found consistent as separating with
zero impulse and zero normal velocity.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

STICK, SLIDE_POS, SLIDE_NEG, SEPARATE = 0, 1, -1, 2
"""Contact states after an impact (the continuous modes' codes; ``SEPARATE`` is their ``OFF``)."""

IMPACT_OK, IMPACT_INCONSISTENT, IMPACT_TOO_MANY_CONTACTS = 0, 1, 2
"""Status codes of :func:`plastic_impact`."""

MAX_CONTACTS = 6
"""The enumeration is 4**k combinations; the robot has at most shell, tail tip and two legs."""


@njit(cache=True)
def _state(code: int, slot: int) -> int:
    digit = (code >> (2 * slot)) & 3
    if digit == 0:
        return SEPARATE
    if digit == 1:
        return STICK
    if digit == 2:
        return SLIDE_POS
    return SLIDE_NEG


@njit(cache=True)
def kinetic_energy(mass_matrix: np.ndarray, velocity: np.ndarray) -> float:
    """``1/2 u^T M u``."""
    return 0.5 * float(velocity @ (mass_matrix @ velocity))


@njit(cache=True)
def _try_combination(
    code: int,
    members: np.ndarray,
    n_members: int,
    inverse_mass: np.ndarray,
    velocity: np.ndarray,
    normal_rows: np.ndarray,
    tangent_rows: np.ndarray,
    mu: np.ndarray,
    bilateral_rows: np.ndarray,
    velocity_tol: float,
    impulse_tol: float,
    out_velocity: np.ndarray,
    out_impulses: np.ndarray,
    out_bilateral: np.ndarray,
) -> bool:
    """Solve one assignment of contact states; True (outputs written) when it is consistent."""
    n = velocity.shape[0]
    n_bilateral = bilateral_rows.shape[0]
    m = n_bilateral
    for j in range(n_members):
        state = _state(code, j)
        if state == STICK:
            m += 2
        elif state != SEPARATE:
            m += 1
    rows = np.zeros((m, n))
    cols = np.zeros((n, m))
    r = 0
    for j in range(n_bilateral):
        rows[r, :] = bilateral_rows[j]
        cols[:, r] = bilateral_rows[j]
        r += 1
    for j in range(n_members):
        i = members[j]
        state = _state(code, j)
        if state == SEPARATE:
            continue
        if state == STICK:
            rows[r, :] = normal_rows[i]
            cols[:, r] = normal_rows[i]
            r += 1
            rows[r, :] = tangent_rows[i]
            cols[:, r] = tangent_rows[i]
            r += 1
        else:
            sign = 1.0 if state == SLIDE_POS else -1.0
            rows[r, :] = normal_rows[i]
            cols[:, r] = normal_rows[i] - mu[i] * sign * tangent_rows[i]
            r += 1
    if m > 0:
        response = inverse_mass @ cols  # M^-1 W
        delassus = rows @ response  # A M^-1 W
        rhs = -(rows @ velocity)
        impulses = np.linalg.lstsq(delassus, rhs, -1.0)[0]
        u_plus = velocity + response @ impulses
        # the constraints must hold exactly (compatible system), not only in the least-squares sense
        residual = rows @ u_plus
        for a in range(m):
            if abs(residual[a]) > velocity_tol:
                return False
    else:
        impulses = np.zeros(0)
        u_plus = velocity.copy()
    # check every member's state conditions
    r = n_bilateral
    for j in range(n_members):
        i = members[j]
        state = _state(code, j)
        normal_velocity = float(normal_rows[i] @ u_plus)
        tangent_velocity = float(tangent_rows[i] @ u_plus)
        if state == SEPARATE:
            if normal_velocity < -velocity_tol:
                return False
            out_impulses[i, 0] = 0.0
            out_impulses[i, 1] = 0.0
            continue
        if state == STICK:
            p_normal = impulses[r]
            p_tangent = impulses[r + 1]
            r += 2
            if p_normal < -impulse_tol or abs(p_tangent) > mu[i] * max(p_normal, 0.0) + impulse_tol:
                return False
        else:
            sign = 1.0 if state == SLIDE_POS else -1.0
            p_normal = impulses[r]
            p_tangent = -mu[i] * sign * p_normal
            r += 1
            if p_normal < -impulse_tol or sign * tangent_velocity < -velocity_tol:
                return False
        out_impulses[i, 0] = p_tangent
        out_impulses[i, 1] = p_normal
    out_velocity[:] = u_plus
    for j in range(n_bilateral):
        out_bilateral[j] = impulses[j]
    return True


@njit(cache=True)
def plastic_impact(
    mass_matrix: np.ndarray,
    velocity: np.ndarray,
    normal_rows: np.ndarray,
    tangent_rows: np.ndarray,
    mu: np.ndarray,
    taking_part: np.ndarray,
    bilateral_rows: np.ndarray,
    velocity_tol: float,
    impulse_tol: float,
    out_velocity: np.ndarray,
    out_impulses: np.ndarray,
    out_states: np.ndarray,
    out_bilateral: np.ndarray,
) -> int:
    """Post-impact velocities of a plastic impact with Coulomb friction (module docstring).

    Shapes: ``mass_matrix`` (n, n); ``velocity`` (n,); ``normal_rows``, ``tangent_rows`` (k, n);
    ``mu`` (k,); ``taking_part`` (k,) booleans; ``bilateral_rows`` (b, n). Outputs:
    ``out_velocity`` (n,), ``out_impulses`` (k, 2) as ``(P_t, P_n)``, ``out_states`` (k,)
    (``SEPARATE`` for contacts not taking part), ``out_bilateral`` (b,). Returns a status code.
    """
    k = normal_rows.shape[0]
    members = np.zeros(k, dtype=np.int64)
    n_members = 0
    for i in range(k):
        out_states[i] = SEPARATE
        out_impulses[i, 0] = 0.0
        out_impulses[i, 1] = 0.0
        if taking_part[i]:
            members[n_members] = i
            n_members += 1
    if n_members > MAX_CONTACTS:
        return IMPACT_TOO_MANY_CONTACTS
    inverse_mass = np.linalg.inv(mass_matrix)
    n_codes = 1 << (2 * n_members)
    for n_separating in range(n_members + 1):
        for n_sliding in range(n_members - n_separating + 1):
            for code in range(n_codes):
                seps = 0
                slides = 0
                for j in range(n_members):
                    state = _state(code, j)
                    if state == SEPARATE:
                        seps += 1
                    elif state != STICK:
                        slides += 1
                if seps != n_separating or slides != n_sliding:
                    continue
                if _try_combination(
                    code,
                    members,
                    n_members,
                    inverse_mass,
                    velocity,
                    normal_rows,
                    tangent_rows,
                    mu,
                    bilateral_rows,
                    velocity_tol,
                    impulse_tol,
                    out_velocity,
                    out_impulses,
                    out_bilateral,
                ):
                    for j in range(n_members):
                        out_states[members[j]] = _state(code, j)
                    return IMPACT_OK
    return IMPACT_INCONSISTENT


IMPACT_RELATIVE_TOL = 1e-9
"""An impact's velocity and impulse zero thresholds, relative to its contact-velocity and momentum scales."""
SPEED_FLOOR = 1e-12
"""The smallest velocity scale (m/s or rad/s) an impact's tolerances are taken relative to (a robot at rest)."""
MOMENTUM_FLOOR = 1e-300
"""The smallest momentum scale (keeps the impulse tolerance positive)."""


def impact_tolerances(
    mass_matrix: np.ndarray, velocity: np.ndarray, normal_rows: np.ndarray, tangent_rows: np.ndarray
) -> tuple[float, float]:
    """Default ``(velocity_tol, impulse_tol)``: :data:`IMPACT_RELATIVE_TOL` of the contact-velocity and
    momentum scales."""
    contact_speed = 0.0
    if normal_rows.size:
        contact_speed = float(max(np.max(np.abs(normal_rows @ velocity)), np.max(np.abs(tangent_rows @ velocity))))
    speed_scale = max(contact_speed, float(np.max(np.abs(velocity))) if velocity.size else 0.0, SPEED_FLOOR)
    momentum_scale = float(np.max(np.abs(mass_matrix))) * speed_scale
    return IMPACT_RELATIVE_TOL * speed_scale, IMPACT_RELATIVE_TOL * max(momentum_scale, MOMENTUM_FLOOR)


@dataclass(frozen=True)
class ImpactResult:
    """One impact, decoded: post-impact velocities, impulses ``(P_t, P_n)`` per contact, states."""

    status: int
    velocity: np.ndarray
    impulses: np.ndarray
    states: tuple[int, ...]
    bilateral_impulses: np.ndarray
    energy_loss: float
    """Kinetic energy before minus after (J); never negative for a consistent impact."""

    @property
    def ok(self) -> bool:
        return self.status == IMPACT_OK


def resolve_impact(
    mass_matrix: np.ndarray,
    velocity: np.ndarray,
    normal_rows: np.ndarray,
    tangent_rows: np.ndarray,
    mu: np.ndarray,
    taking_part: np.ndarray | None = None,
    bilateral_rows: np.ndarray | None = None,
) -> ImpactResult:
    """Python entry to :func:`plastic_impact` with default tolerances (tests, plots, the API)."""
    mass_matrix = np.ascontiguousarray(mass_matrix, dtype=np.float64)
    velocity = np.ascontiguousarray(velocity, dtype=np.float64)
    n = velocity.shape[0]
    normal_rows = np.ascontiguousarray(np.reshape(normal_rows, (-1, n)), dtype=np.float64)
    tangent_rows = np.ascontiguousarray(np.reshape(tangent_rows, (-1, n)), dtype=np.float64)
    k = normal_rows.shape[0]
    mu = np.ascontiguousarray(np.broadcast_to(mu, (k,)), dtype=np.float64)
    part = np.ones(k, dtype=np.bool_) if taking_part is None else np.asarray(taking_part, dtype=np.bool_)
    bilateral = (
        np.zeros((0, n))
        if bilateral_rows is None
        else np.ascontiguousarray(np.reshape(bilateral_rows, (-1, n)), dtype=np.float64)
    )
    velocity_tol, impulse_tol = impact_tolerances(mass_matrix, velocity, normal_rows, tangent_rows)
    out_velocity = np.zeros(n)
    out_impulses = np.zeros((k, 2))
    out_states = np.zeros(k, dtype=np.int64)
    out_bilateral = np.zeros(bilateral.shape[0])
    status = plastic_impact(
        mass_matrix,
        velocity,
        normal_rows,
        tangent_rows,
        mu,
        part,
        bilateral,
        velocity_tol,
        impulse_tol,
        out_velocity,
        out_impulses,
        out_states,
        out_bilateral,
    )
    if status != IMPACT_OK:
        out_velocity = velocity.copy()
    loss = kinetic_energy(mass_matrix, velocity) - kinetic_energy(mass_matrix, out_velocity)
    return ImpactResult(
        status=int(status),
        velocity=out_velocity,
        impulses=out_impulses,
        states=tuple(int(s) for s in out_states),
        bilateral_impulses=out_bilateral,
        energy_loss=float(loss),
    )
