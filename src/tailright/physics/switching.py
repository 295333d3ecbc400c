"""The mode logic of the hybrid system: one small state machine.

A mode is *consistent* at a state when its solution obeys Coulomb friction and
unilateral contact:

* every contact on the ground has a normal force >= 0;
* a sticking contact's force lies inside its friction cone, |F_t| <= mu F_n;
* a sliding contact slides in the direction its friction opposes
  (at zero slip velocity: the slip acceleration points that way);
* a contact off the ground but touching it (zero gap and gap rate) separates:
  its gap acceleration is >= 0.

The same inequalities, written as functions that are positive inside the mode,
are the integrator's event functions (:func:`mode_conditions`), so a mode ends
exactly when one of its conditions reaches zero. At a switch,
:func:`select_mode` enumerates every mode the geometry allows, keeps the
consistent ones and returns the unique one. Quantities that are zero at the
switch itself (the force that just reached its cone, the slip velocity that just
vanished) are decided by their trend along the candidate mode's own flow
(a look-ahead of ``lookahead`` seconds): the candidate must not immediately
violate its own conditions. No consistent mode is an *inconsistent* contact
problem (Painleve's paradox); several consistent modes an *ambiguous* one. Both
are reported, never guessed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tailright.physics.dynamics import (
    Kinematics,
    ModeSolution,
    Parameters,
    kinematics,
    solve_mode,
    state_derivative,
    support,
)
from tailright.physics.modes import ALL_MODES, OFF, STICK, Mode


@dataclass(frozen=True)
class Tolerances:
    """Zero thresholds used to classify contacts at a switch (SI, forces in weights)."""

    force: float = 1e-9  # fraction of the robot's weight
    velocity: float = 1e-7  # m/s
    gap: float = 1e-8  # m
    acceleration: float = 1e-7  # m/s^2
    lookahead: float = 1e-7  # s


@dataclass(frozen=True)
class Condition:
    """One inequality of a mode, value >= 0 inside the mode."""

    name: str
    value: float


def gap_acceleration(p: Parameters, z: np.ndarray, sol: ModeSolution, edge: bool, contact: str) -> float:
    """Second time derivative of a contact's gap under a mode's accelerations."""
    _, _, tb, tt, _, _, wb, wt = z[:8]
    _, ydd, tbdd, ttdd = sol.qdd
    if contact == "body":
        _, dh, d2h = support(p, tb, edge)
        return float(ydd - dh * tbdd - d2h * wb * wb)
    lt = p.tail_length
    return float(ydd + lt * math.cos(tt) * ttdd - lt * math.sin(tt) * wt * wt)


def slip_acceleration(p: Parameters, z: np.ndarray, sol: ModeSolution, edge: bool, contact: str) -> float:
    """Time derivative of a contact's slip velocity under a mode's accelerations."""
    _, _, tb, tt, _, _, wb, wt = z[:8]
    xdd, _, tbdd, ttdd = sol.qdd
    if contact == "body":
        h, dh, _ = support(p, tb, edge)
        return float(xdd + h * tbdd + dh * wb * wb)
    lt = p.tail_length
    return float(xdd - lt * math.sin(tt) * ttdd - lt * math.cos(tt) * wt * wt)


def _contact_terms(kin: Kinematics, contact: str) -> tuple[float, float, float]:
    if contact == "body":
        return kin.body_gap, kin.body_gap_rate, kin.body_slip
    return kin.tail_gap, kin.tail_gap_rate, kin.tail_slip


def mode_conditions(
    p: Parameters, mode: Mode, z: np.ndarray, sol: ModeSolution, edge: bool, tol: Tolerances, *, at_switch: bool
) -> list[Condition] | None:
    """The inequalities that must hold in ``mode`` at state ``z``.

    With ``at_switch`` the contact's kinematic state decides which modes are
    admissible at all (``None`` is returned for an inadmissible one: a contact
    on the ground that is not touching, a sliding direction against the slip).
    During integration (``at_switch=False``) the conditions are the event
    functions of the segment.
    """
    kin = kinematics(p, z, edge)
    weight = p.weight
    g_scale = p.gravity
    v_scale = math.sqrt(p.gravity * p.tail_length)
    out: list[Condition] = []
    for contact, cmode, mu, force in (
        ("body", mode.body, p.mu_body, sol.body_force),
        ("tail", mode.tail, p.mu_tail, sol.tail_force),
    ):
        gap, gap_rate, slip = _contact_terms(kin, contact)
        if cmode == OFF:
            if not at_switch:
                out.append(Condition(f"{contact}_touchdown", gap / p.tail_length))
                continue
            if gap > tol.gap:
                continue  # clearly in the air
            if gap_rate < -tol.velocity:
                return None  # approaching the ground: an impact, not a mode choice
            if gap_rate <= tol.velocity:
                out.append(Condition(f"{contact}_separation", gap_acceleration(p, z, sol, edge, contact) / g_scale))
            continue
        if at_switch and (abs(gap) > tol.gap or abs(gap_rate) > tol.velocity):
            return None  # cannot be on the ground
        normal = force[1] / weight
        tangential = force[0] / weight
        out.append(Condition(f"{contact}_normal", normal))
        if cmode == STICK:
            if at_switch and abs(slip) > tol.velocity:
                return None
            out.append(Condition(f"{contact}_cone_pos", mu * normal - tangential))
            out.append(Condition(f"{contact}_cone_neg", mu * normal + tangential))
        else:
            sigma = 1.0 if cmode > 0 else -1.0
            if at_switch and abs(slip) <= tol.velocity:
                out.append(
                    Condition(f"{contact}_slip_start", sigma * slip_acceleration(p, z, sol, edge, contact) / g_scale)
                )
            elif at_switch and sigma * slip < 0:
                return None
            else:
                out.append(Condition(f"{contact}_slip_stop", sigma * slip / v_scale))
    return out


@dataclass(frozen=True)
class Selection:
    """Outcome of a mode selection at a switch."""

    mode: Mode | None
    consistent: tuple[Mode, ...]
    problem: str | None  # None, "inconsistent_contact", "ambiguous_contact", "impact"


def _threshold(name: str, tol: Tolerances) -> float:
    if name.endswith(("_separation", "_slip_start")):
        return tol.acceleration / 9.81
    return tol.force


def is_consistent(p: Parameters, mode: Mode, z: np.ndarray, edge: bool, tol: Tolerances) -> bool | None:
    """Whether ``mode`` is consistent at ``z`` (``None`` if it is not even admissible)."""
    sol = solve_mode(p, mode, z, edge)
    if not sol.ok:
        return False
    conds = mode_conditions(p, mode, z, sol, edge, tol, at_switch=True)
    if conds is None:
        return None
    marginal: list[int] = []
    for i, cond in enumerate(conds):
        thr = _threshold(cond.name, tol)
        if cond.value < -thr:
            return False
        if cond.value <= thr:
            marginal.append(i)
    if not marginal:
        return True
    # Decide marginal conditions by their trend along this mode's own flow.
    z_ahead = z + tol.lookahead * state_derivative(p, z, sol, edge)
    sol_ahead = solve_mode(p, mode, z_ahead, edge)
    if not sol_ahead.ok:
        return False
    ahead = mode_conditions(p, mode, z_ahead, sol_ahead, edge, tol, at_switch=True)
    if ahead is None or len(ahead) != len(conds):
        # The look-ahead changed the admissible set (e.g. slip left zero): judge by the
        # same-named conditions only.
        ahead_by_name = {c.name: c.value for c in (ahead or [])}
        for i in marginal:
            name = conds[i].name
            if name in ahead_by_name and ahead_by_name[name] < conds[i].value - 1e-14:
                return False
        return True
    return all(ahead[i].value >= conds[i].value - 1e-14 for i in marginal)


def select_mode(p: Parameters, z: np.ndarray, edge: bool, tol: Tolerances) -> Selection:
    """Enumerate the admissible modes at a switch and return the consistent one."""
    consistent: list[Mode] = []
    admissible = 0
    for mode in ALL_MODES:
        verdict = is_consistent(p, mode, z, edge, tol)
        if verdict is None:
            continue
        admissible += 1
        if verdict:
            consistent.append(mode)
    if admissible == 0:
        return Selection(None, (), "impact")
    if len(consistent) == 1:
        return Selection(consistent[0], tuple(consistent), None)
    if not consistent:
        return Selection(None, (), "inconsistent_contact")
    return Selection(None, tuple(consistent), "ambiguous_contact")
