"""The hybrid supervisor: one small state machine over continuous phases (section II.D, issue 11).

::

    start ──► select ──(mode chosen)──► continuous phase (an integrator) ──► after_segment ──┐
                 ▲  └─(inconsistent | ambiguous | stalled | at rest | decided inverted | ...)─► finish
                 └──(event: a condition reached zero, shell region, 180 deg, swing end/lock, decision)┘

* :func:`select` -- at a switch. In the physical maneuver first :func:`_physical_switch`: the
  outcome decision (energy below both barriers, :mod:`~tailright.physics.outcome`), a plastic
  impact when a contact on the ground approaches it (:mod:`~tailright.physics.impact`, jointly on
  every contact closing or closed), the rest test. Then the mode selection
  (:func:`~tailright.physics.kernels.select_mode`), the projection of the velocities onto the
  chosen mode's constraints (physical maneuver), and the decisions taken before integrating: the
  paper's flight rule (the contact phase ends when the shell leaves the ground), stalled (every
  contact locked, or at rest), too many switches.
* :func:`after_segment` -- what a phase's end means: 180 deg (the paper's and the ballistic flight
  end; the physical maneuver records the righting time and goes on), the shell region changed,
  a touchdown (the run ends without the impact law under ``paper``/``ballistic``; the physical
  maneuver takes the impact at the next :func:`select`), the swing's end (the tail lock,
  :func:`_lock`), the decision, the far balance angle passed, the time limit, an integrator
  failure, else a mode switch.
* :func:`finish` -- the paper's constant-rate flight to 180 deg, the physical maneuver's outcome,
  and the result vector.

The state lives in flat arrays (layout.HYBRID ``hs``, the int mode array, the event log,
layout.STATS); both drivers run the same loop over these functions: :func:`simulate_core`
with the compiled integrator, :mod:`tailright.physics.reference` with scipy's.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from tailright.physics.impact import IMPACT_OK, IMPACT_RELATIVE_TOL, SPEED_FLOOR, plastic_impact
from tailright.physics.integrate import (
    FIRST_STEP,
    STATUS_FAILED,
    STATUS_STEP_LIMIT,
    STATUS_TIMEOUT,
    integrate_segment,
)
from tailright.physics.kernels import (
    C_KIND,
    C_MU,
    CONTACT_BODY,
    CONTACT_LEG_MINUS,
    CONTACT_LEG_PLUS,
    CONTROL_OPEN_LOOP,
    CONTROL_REFLEX,
    CONTROL_SWING,
    E_AFTER,
    E_BEFORE,
    E_CAUSE,
    E_CAUSE_STATE,
    E_TIME,
    EV_BODY_90,
    EV_DECIDED,
    EV_FAR_BALANCE,
    EV_MOTOR_KINK,
    EV_ORIENTATION,
    EV_REFERENCE_STEP,
    EV_RIGHTED,
    EV_SWING_END,
    EV_WINDUP,
    EVENT_SLOTS_PER_CONTACT,
    FLIGHT_PAPER,
    FLIGHT_PHYSICAL,
    H_ANGLE_AT_CONTACT_END,
    H_ATTEMPTS,
    H_BASINS,
    H_BEFORE,
    H_CAUSE,
    H_CAUSE_STATE,
    H_CONSISTENT_MASK,
    H_CONTACT_END_TIME,
    H_DECIDED_TIME,
    H_DECISION,
    H_DEFERRED,
    H_EDGE,
    H_FAR_ANGLE,
    H_FAR_BARRIER,
    H_HOLD_START_WORK,
    H_HOLD_TIME,
    H_HOLDING,
    H_IMPACT_LOSS,
    H_IMPACTS,
    H_INVERTED,
    H_INVERTED_CERTAIN,
    H_KINK_OFFSET,
    H_KINK_SIGN,
    H_LOCK_LOSS,
    H_LOCK_TIME,
    H_LOCKED,
    H_N_EVENTS,
    H_NEAR_ANGLE,
    H_NEAR_BARRIER,
    H_NEXT_STEP,
    H_PASSED_FAR,
    H_RATE_AT_CONTACT_END,
    H_REASON,
    H_REFERENCE,
    H_REGION_HI,
    H_REGION_LO,
    H_RIGHTING_OPEN,
    H_RIGHTING_TIME,
    H_SETTLE_TIME,
    H_SHELL_LIFTOFF_TIME,
    H_STEP,
    H_STEPS,
    H_SWING_TARGET,
    H_SWINGING,
    H_SWITCHES,
    H_TARGET,
    H_TIME,
    H_UPRIGHT_CERTAIN,
    H_WINDUP,
    H_WINDUP_SIDE,
    HALF_PI,
    KIN_JAC_N0,
    KIN_JAC_T0,
    KIN_POS_N,
    KIND_DISABLED,
    LABEL_AMBIGUOUS_CONTACT,
    LABEL_DECIDED,
    LABEL_FLIGHT,
    LABEL_HOLD,
    LABEL_IMPACT,
    LABEL_INCONSISTENT_CONTACT,
    LABEL_INVERTED,
    LABEL_LOCK,
    LABEL_REFERENCE,
    LABEL_RELEASE,
    LABEL_REST,
    LABEL_RIGHTED,
    LABEL_SETTLED,
    LABEL_SHELL_TOUCHDOWN,
    LABEL_TAIL_TOUCHDOWN,
    LABEL_UNDECIDED,
    LABEL_UPRIGHT,
    N_CONTACT_ROW,
    N_CONTACTS,
    N_EVENT_LOG,
    N_HYBRID,
    N_KINEMATICS,
    N_Q,
    N_RESULTS,
    N_SOLUTION,
    N_STATE,
    N_STATS,
    N_UNKNOWNS,
    O_FLIGHT,
    O_INITIAL_SLIP,
    O_MAX_STEP,
    O_MAX_SWITCHES,
    O_SWING_ANGLE,
    O_TOL_ACCELERATION,
    O_TOL_FORCE,
    O_TOL_GAP,
    O_TOL_VELOCITY,
    O_UNTIL,
    OFF,
    OUTCOME_NONE,
    OUTCOME_NOT_RIGHTED,
    OUTCOME_RIGHTED,
    OUTCOME_TIMEOUT,
    P_BODY_MASS,
    P_CONTROLLER,
    P_ELECTRICAL,
    P_GRAVITY,
    P_KI,
    P_LEG_HEIGHT,
    P_LEG_SPAN,
    P_MAJOR_RADIUS,
    P_MINOR_RADIUS,
    P_MU_BODY,
    P_PIVOT_X,
    P_PIVOT_Y,
    P_REFLEX_AMPLITUDE,
    P_REFLEX_CENTRE,
    P_REFLEX_PERIOD,
    P_ROUGHNESS,
    P_SHELL_OFFSET,
    P_SLOPE,
    P_TAIL_COM_DISTANCE,
    P_TAIL_LENGTH,
    P_TAIL_MASS,
    R_ATTEMPTS,
    R_BATTERY_ENERGY,
    R_BODY_ANGLE_AT_CONTACT_END,
    R_BODY_NORMAL_PEAK,
    R_BODY_NORMAL_PEAK_TIME,
    R_BODY_TANGENTIAL_MAX,
    R_BODY_TANGENTIAL_MIN,
    R_CONSISTENT_MASK,
    R_CONTACT_END_TIME,
    R_DECIDED_TIME,
    R_DRIVETRAIN_LOSS,
    R_ENERGY_CHANGE,
    R_FINAL_TIME,
    R_FIRST_180_TIME,
    R_FRICTION_WORK,
    R_HOLD_TIME,
    R_HOLD_WORK,
    R_IMPACT_LOSS,
    R_IMPACTS,
    R_JOULE_LOSS,
    R_LOCK_LOSS,
    R_LOCK_TIME,
    R_MIN_TERMINAL_VOLTAGE,
    R_MOTOR_WORK,
    R_N_EVENTS,
    R_OUTCOME,
    R_PEAK_CURRENT,
    R_REASON,
    R_RIGHTED,
    R_RIGHTING_TIME,
    R_SETTLE_TIME,
    R_SHELL_LIFTOFF_TIME,
    R_STEPS,
    R_SWITCHES,
    R_TAIL_NORMAL_MAX,
    R_TAIL_NORMAL_MIN,
    R_TAIL_TANGENTIAL_MAX,
    R_TAIL_TANGENTIAL_MIN,
    R_TRAVEL,
    R_TURNS,
    REASON_AMBIGUOUS_CONTACT,
    REASON_FELL_BACK,
    REASON_IMPACT,
    REASON_INCONSISTENT_CONTACT,
    REASON_INCONSISTENT_IMPACT,
    REASON_INTEGRATION_FAILED,
    REASON_LIFTED_WITHOUT_ROTATION,
    REASON_NONE,
    REASON_OUT_OF_ATTEMPTS,
    REASON_OVER_ROTATED,
    REASON_PROPPED,
    REASON_SHELL_TOUCHDOWN,
    REASON_STALLED,
    REASON_TAIL_TOUCHDOWN,
    REASON_TIMEOUT,
    REASON_TOO_MANY_STEPS,
    REASON_TOO_MANY_SWITCHES,
    REASON_TUMBLING,
    SLIDE_NEG,
    SLIDE_POS,
    ST_BODY_NORMAL_PEAK,
    ST_BODY_NORMAL_PEAK_TIME,
    ST_BODY_TANGENTIAL_MAX,
    ST_BODY_TANGENTIAL_MIN,
    ST_MIN_TERMINAL_VOLTAGE,
    ST_PEAK_CURRENT,
    ST_TAIL_NORMAL_MAX,
    ST_TAIL_NORMAL_MIN,
    ST_TAIL_SAMPLED,
    ST_TAIL_TANGENTIAL_MAX,
    ST_TAIL_TANGENTIAL_MIN,
    STICK,
    TWO_PI,
    Z_BATTERY_ENERGY,
    Z_DRIVETRAIN_LOSS,
    Z_JOULE_LOSS,
    borrowed,
    contact_kinematics,
    contact_table,
    drive_torque,
    evaluate,
    gap_rate,
    generalized_forces,
    initial_state,
    initial_tail_angle,
    mass_matrix,
    mechanical_energy,
    motor_kink_offset,
    motor_kink_sign,
    region_of,
    select_mode,
    support,
    terrain_active,
    windup_margin,
    windup_rate,
)
from tailright.physics.outcome import (
    FELL_BACK,
    OVER_ROTATED,
    PROPPED,
    RIGHTED,
    UNDECIDED,
    balance_angle,
    barrier_energy,
    basins_certain,
    decide,
    inverted_verdict,
    locked_com_offset,
    rest_verdict,
    turns_of,
)

# --- BEGIN GENERATED by tailright.physics.layout (python -m tailright.physics.layout); do not edit
# digest of kernels.py, integrate.py, impact.py, outcome.py: a change there changes this file, so numba recompiles it
DEPENDENCY_DIGEST = "a3a87f43e766d7c3"
# --- END GENERATED

CONTINUE, END = 0, 1

REST_PROBE = 1e-3
"""Rest test: the velocity the robot would gain in this time (s) from gravity alone must be stopped by
the contacts (a plastic impact of that impulse leaves every rate at zero)."""

LOCK_IMPACT_TOL = 1e-6
"""The zero thresholds handed to the impact of the tail lock alone: unused (it has only equality rows, no
unilateral contact whose impulse or velocity sign is tested), any positive value."""

UPRIGHT_ANGLE_TOL = 1e-6
"""A body angle within this of 180 deg (rad) at the 90-deg event is the upright bound, not the edge's."""


@njit(cache=True)
def mode_code(modes: np.ndarray) -> int:
    """The event log's code of a mode (layout.mode_code)."""
    code = 0
    for c in range(N_CONTACTS):
        code = 4 * code + modes[c] + 1
    return code


@njit(cache=True)
def log_rows(opt: np.ndarray) -> int:
    """Rows of an event log: one per switch plus the start, the end and the paper's flight; the physical
    maneuver also logs impacts (one per switch at most), the lock, the decision and the rest."""
    if opt[O_FLIGHT] == FLIGHT_PHYSICAL:  # a controller's hold, release and reference steps need more
        return 3 * int(opt[O_MAX_SWITCHES]) + 16
    return int(opt[O_MAX_SWITCHES]) + 4


@njit(cache=True)
def _log(hs: np.ndarray, events: np.ndarray, t: float, cause: float, state: float, before: float, after: float) -> None:
    k = int(hs[H_N_EVENTS])
    if k < events.shape[0]:
        events[k, E_TIME] = t
        events[k, E_CAUSE] = cause
        events[k, E_CAUSE_STATE] = state
        events[k, E_BEFORE] = before
        events[k, E_AFTER] = after
        hs[H_N_EVENTS] = k + 1


@njit(cache=True)
def _set_region(hs: np.ndarray, z: np.ndarray, full_turn: bool) -> None:
    region, lo, hi = region_of(z[2], z[6], full_turn)
    hs[H_EDGE] = region
    hs[H_REGION_LO] = lo
    hs[H_REGION_HI] = hi


@njit(cache=True)
def start(
    prm: np.ndarray, opt: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray, stats: np.ndarray
) -> None:
    """t = 0: the initial state (eq. 6), the contact table, an empty log and statistics."""
    physical = opt[O_FLIGHT] == FLIGHT_PHYSICAL
    contact_table(prm, physical, table)
    initial_state(prm, opt[O_INITIAL_SLIP], terrain_active(prm, physical), z)
    for k in range(N_HYBRID):
        hs[k] = 0.0
    hs[H_CAUSE] = -1.0
    hs[H_CAUSE_STATE] = -1.0
    hs[H_BEFORE] = LABEL_REST
    hs[H_RIGHTING_TIME] = np.nan
    hs[H_CONTACT_END_TIME] = np.nan
    hs[H_ANGLE_AT_CONTACT_END] = np.nan
    hs[H_SHELL_LIFTOFF_TIME] = np.nan
    hs[H_STEP] = min(FIRST_STEP, opt[O_MAX_STEP])
    _set_region(hs, z, physical)
    hs[H_RIGHTING_OPEN] = 1.0
    # the swing ends when theta_t - theta_b has decreased by the swing angle (physical maneuver only)
    hs[H_SWING_TARGET] = (z[3] - z[2]) - opt[O_SWING_ANGLE] if physical else np.inf
    hs[H_LOCK_TIME] = np.nan
    hs[H_NEAR_ANGLE] = np.nan
    hs[H_FAR_ANGLE] = np.inf
    hs[H_NEAR_BARRIER] = np.inf
    hs[H_FAR_BARRIER] = np.inf
    hs[H_DECIDED_TIME] = np.nan
    hs[H_SETTLE_TIME] = np.nan
    hs[H_REFERENCE] = np.nan
    hs[H_NEXT_STEP] = np.inf
    hs[H_HOLD_TIME] = np.nan
    hs[H_ATTEMPTS] = 1.0
    controller = prm[P_CONTROLLER]
    if controller != CONTROL_OPEN_LOOP:  # a PID replaces the open-loop swing and its lock
        hs[H_SWING_TARGET] = np.inf
        if controller == CONTROL_SWING:  # a step of the swing angle clockwise (the paper's experiments)
            hs[H_REFERENCE] = (z[3] - z[2]) - opt[O_SWING_ANGLE]
        else:  # the reflex starts inverted, swinging clockwise first (the open-loop direction)
            hs[H_INVERTED] = 1.0
            hs[H_SWINGING] = 1.0
            hs[H_TARGET] = 1.0
            hs[H_REFERENCE] = reflex_reference(prm, 1)
            hs[H_NEXT_STEP] = 0.5 * prm[P_REFLEX_PERIOD]
    stats[ST_PEAK_CURRENT] = 0.0
    stats[ST_MIN_TERMINAL_VOLTAGE] = np.inf
    stats[ST_BODY_NORMAL_PEAK] = -np.inf
    stats[ST_BODY_NORMAL_PEAK_TIME] = 0.0
    stats[ST_BODY_TANGENTIAL_MIN] = np.inf
    stats[ST_BODY_TANGENTIAL_MAX] = -np.inf
    stats[ST_TAIL_NORMAL_MIN] = np.inf
    stats[ST_TAIL_NORMAL_MAX] = -np.inf
    stats[ST_TAIL_TANGENTIAL_MIN] = np.inf
    stats[ST_TAIL_TANGENTIAL_MAX] = -np.inf
    stats[ST_TAIL_SAMPLED] = 0.0


@njit(cache=True)
def reflex_reference(prm: np.ndarray, target: int) -> float:
    """The reflex's target ``target`` (1: centre + amplitude, the clockwise one; 0: centre - amplitude) as a
    tail angle relative to the body; the profile's angles are measured clockwise from the initial one
    (Fig. 8's zero), so ``theta_t - theta_b = theta_t0 - (centre +/- amplitude)``."""
    side = 1.0 if target == 1 else -1.0
    return initial_tail_angle(prm) - (prm[P_REFLEX_CENTRE] + side * prm[P_REFLEX_AMPLITUDE])


# ------------------------------------------------------------------------------ impacts, lock, rest, outcome


@njit(cache=True)
def _plastic(
    prm: np.ndarray,
    opt: np.ndarray,
    table: np.ndarray,
    z: np.ndarray,
    kin: np.ndarray,
    velocity: np.ndarray,
    bilateral: bool,
    out_velocity: np.ndarray,
    impulses: np.ndarray,
) -> int:
    """:func:`~tailright.physics.impact.plastic_impact` of ``velocity`` jointly on every enabled contact
    on the ground (gap <= tol), with the tail lock as a bilateral row when ``bilateral``; ``impulses``
    (N_CONTACTS, 2): each contact's (tangential, normal) impulse."""
    m = np.empty((N_Q, N_Q))
    mass_matrix(prm, z, m)
    normal_rows = np.zeros((N_CONTACTS, N_Q))
    tangent_rows = np.zeros((N_CONTACTS, N_Q))
    mu = np.zeros(N_CONTACTS)
    part = np.zeros(N_CONTACTS, dtype=np.bool_)
    speed = SPEED_FLOOR
    for i in range(N_Q):
        speed = max(speed, abs(velocity[i]))
    for c in range(N_CONTACTS):
        if table[c, C_KIND] == KIND_DISABLED or kin[c, KIN_POS_N] > opt[O_TOL_GAP]:
            continue
        part[c] = True
        mu[c] = table[c, C_MU]
        vn = 0.0
        vt = 0.0
        for i in range(N_Q):
            normal_rows[c, i] = kin[c, KIN_JAC_N0 + i]
            tangent_rows[c, i] = kin[c, KIN_JAC_T0 + i]
            vn += normal_rows[c, i] * velocity[i]
            vt += tangent_rows[c, i] * velocity[i]
        speed = max(speed, abs(vn), abs(vt))
    bilateral_rows = np.zeros((1 if bilateral else 0, N_Q))
    if bilateral:
        bilateral_rows[0, 2] = -1.0
        bilateral_rows[0, 3] = 1.0
    scale = 0.0
    for i in range(N_Q):
        for j in range(N_Q):
            scale = max(scale, abs(m[i, j]))
    states = np.zeros(N_CONTACTS, dtype=np.int64)
    out_bilateral = np.zeros(bilateral_rows.shape[0])
    return plastic_impact(
        m, velocity, normal_rows, tangent_rows, mu, part, bilateral_rows,
        IMPACT_RELATIVE_TOL * speed, IMPACT_RELATIVE_TOL * scale * speed, out_velocity, impulses, states, out_bilateral,
    )  # fmt: skip


@njit(cache=True)
def _kinetic(prm: np.ndarray, z: np.ndarray, velocity: np.ndarray) -> float:
    m = np.empty((N_Q, N_Q))
    mass_matrix(prm, z, m)
    kinetic = 0.0
    for i in range(N_Q):
        for j in range(N_Q):
            kinetic += 0.5 * m[i, j] * velocity[i] * velocity[j]
    return kinetic


@njit(cache=True)
def _jump(prm: np.ndarray, opt: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray, lock: bool) -> float:
    """A plastic impact on the state (section 3 of issue 11): the velocities jump, the loss is returned
    (NaN when no consistent combination exists). ``lock``: the tail lock's bilateral row takes part
    (the lock itself, or any impact once the tail is locked)."""
    kin = np.empty((N_CONTACTS, N_KINEMATICS))
    contact_kinematics(prm, table, z, int(hs[H_EDGE]), kin)
    before = np.empty(N_Q)
    after = np.empty(N_Q)
    for i in range(N_Q):
        before[i] = z[4 + i]
    if _plastic(prm, opt, table, z, kin, before, lock, after, np.zeros((N_CONTACTS, 2))) != IMPACT_OK:
        return np.nan
    for i in range(N_Q):
        z[4 + i] = after[i]
    return _kinetic(prm, z, before) - _kinetic(prm, z, after)


@njit(cache=True)
def _project(prm: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray, modes: np.ndarray) -> float:
    """Put the velocities exactly on the chosen mode's constraints (each contact on the ground: no normal
    velocity; sticking: no slip; the lock): the mode selection accepts a contact on the ground within the
    velocity tolerance, and such a residual would otherwise be integrated as constraint drift, with the
    normal force doing work the ledger does not count. The projection is the plastic impact law with
    those rows bilateral (the M-orthogonal projection: kinetic energy can only fall); returns the loss."""
    kin = np.empty((N_CONTACTS, N_KINEMATICS))
    contact_kinematics(prm, table, z, int(hs[H_EDGE]), kin)
    locked = hs[H_LOCKED] != 0.0
    n_rows = 1 if locked else 0
    for c in range(N_CONTACTS):
        if modes[c] == STICK:
            n_rows += 2
        elif modes[c] != OFF:
            n_rows += 1
    if n_rows == 0:
        return 0.0
    rows = np.zeros((n_rows, N_Q))
    r = 0
    for c in range(N_CONTACTS):
        if modes[c] == OFF:
            continue
        for i in range(N_Q):
            rows[r, i] = kin[c, KIN_JAC_N0 + i]
        r += 1
        if modes[c] == STICK:
            for i in range(N_Q):
                rows[r, i] = kin[c, KIN_JAC_T0 + i]
            r += 1
    if locked:
        rows[r, 2] = -1.0
        rows[r, 3] = 1.0
    m = np.empty((N_Q, N_Q))
    mass_matrix(prm, z, m)
    before = np.empty(N_Q)
    for i in range(N_Q):
        before[i] = z[4 + i]
    after = np.empty(N_Q)
    none = np.zeros((0, N_Q))
    status = plastic_impact(
        m, before, none, none, np.zeros(0), np.zeros(0, dtype=np.bool_), rows, LOCK_IMPACT_TOL, LOCK_IMPACT_TOL,
        after, np.zeros((0, 2)), np.zeros(0, dtype=np.int64), np.zeros(n_rows),
    )  # fmt: skip
    if status != IMPACT_OK:
        return 0.0  # dependent rows the least-squares solution cannot meet: leave the state as it is
    for i in range(N_Q):
        z[4 + i] = after[i]
    return _kinetic(prm, z, before) - _kinetic(prm, z, after)


@njit(cache=True)
def _approaching(prm: np.ndarray, opt: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray) -> bool:
    """Whether an enabled contact on the ground (gap <= tol) approaches it (an impact): faster than the
    velocity tolerance, or at all when the switch is its own touchdown (a grazing touchdown left to the
    mode selection would fire again at once, Zeno fashion; the plastic impact ends the approach)."""
    kin = np.empty((N_CONTACTS, N_KINEMATICS))
    contact_kinematics(prm, table, z, int(hs[H_EDGE]), kin)
    cause = int(hs[H_CAUSE])
    touched = -1
    if 0 <= cause < EVENT_SLOTS_PER_CONTACT * N_CONTACTS and cause % EVENT_SLOTS_PER_CONTACT == 0:
        if hs[H_CAUSE_STATE] == OFF:
            touched = cause // EVENT_SLOTS_PER_CONTACT
    for c in range(N_CONTACTS):
        if table[c, C_KIND] == KIND_DISABLED or kin[c, KIN_POS_N] > opt[O_TOL_GAP]:
            continue
        rate = gap_rate(kin, c, z)
        if rate < -opt[O_TOL_VELOCITY] or (c == touched and rate < 0.0):
            return True
    return False


@njit(cache=True)
def _at_rest(
    prm: np.ndarray, opt: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray, loads: np.ndarray
) -> bool:
    """At rest: every rate below tolerance, and the contacts on the ground hold the robot in an all-stick
    (zero-velocity) state -- the plastic impact of the velocity gravity would add in ``REST_PROBE``
    leaves every rate below tolerance. This is the static Coulomb feasibility of the support, found by
    the one impact law (redundant supports included); ``loads`` (per contact) is then 1 where that
    impact's normal impulse is positive -- the contact carries weight (:func:`_loaded`)."""
    for i in range(4, 8):
        if abs(z[i]) > opt[O_TOL_VELOCITY]:
            return False
    locked = hs[H_LOCKED] != 0.0
    m = np.empty((N_Q, N_Q))
    mass_matrix(prm, z, m)
    q = np.zeros(N_Q)
    generalized_forces(prm, z, drive_torque(prm, z, hs), q)
    gain = np.linalg.solve(m, q)
    probe = np.empty(N_Q)
    for i in range(N_Q):
        probe[i] = z[4 + i] + REST_PROBE * gain[i]
    kin = np.empty((N_CONTACTS, N_KINEMATICS))
    contact_kinematics(prm, table, z, int(hs[H_EDGE]), kin)
    after = np.empty(N_Q)
    impulses = np.zeros((N_CONTACTS, 2))
    if _plastic(prm, opt, table, z, kin, probe, locked, after, impulses) != IMPACT_OK:
        return False
    for i in range(N_Q):
        if abs(after[i]) > opt[O_TOL_VELOCITY]:
            return False
    floor = opt[O_TOL_FORCE] * _weight(prm) * REST_PROBE
    for c in range(N_CONTACTS):
        loads[c] = 1.0 if impulses[c, 1] > floor else 0.0
    return True


@njit(cache=True)
def _weight(prm: np.ndarray) -> float:
    """The robot's weight (m_b + m_t) g."""
    return (prm[P_BODY_MASS] + prm[P_TAIL_MASS]) * prm[P_GRAVITY]


@njit(cache=True)
def _loaded(prm: np.ndarray, opt: np.ndarray, modes: np.ndarray, sol: np.ndarray, loads: np.ndarray) -> None:
    """Which contacts carry weight in a mode's solution: on the ground with a normal force above the
    force tolerance (``loads`` per contact, 1 or 0)."""
    floor = opt[O_TOL_FORCE] * _weight(prm)
    for c in range(N_CONTACTS):
        loads[c] = 1.0 if (modes[c] != OFF and sol[5 + 2 * c] > floor) else 0.0


@njit(cache=True)
def _lock(prm: np.ndarray, opt: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray) -> bool:
    """The end of the swing: the tail locks to the body (a bilateral plastic impact equalising the tail
    and body rates, jointly with the contacts on the ground), and the balance angles and barriers of
    the locked robot (:mod:`~tailright.physics.outcome`) are computed from this configuration.

    Barriers: the potential energy with the edge on the ground and the combined C.o.M. above it,
    ``m g (-sin(alpha) x_edge + |G - edge|)``. On level ground this is exact and independent of where
    the edge lands. On a slope ``x_edge`` is approximated by the edge's ground coordinate at the lock
    (the near edge is the pivot of the maneuver's second half, so this is where it stands; the far
    edge is taken straight below its position at the lock), not by rolling the shell to balance.
    """
    loss = _jump(prm, opt, table, z, hs, True)
    if math.isnan(loss):
        return False
    hs[H_LOCKED] = 1.0
    hs[H_LOCK_TIME] = hs[H_TIME]
    hs[H_LOCK_LOSS] = loss
    turn = TWO_PI * math.floor((z[2] - HALF_PI) / TWO_PI + 0.5) if z[2] > 1.5 * math.pi else 0.0
    _set_basins(prm, z, hs, z[3] - z[2], turn)
    return True


@njit(cache=True)
def _set_basins(prm: np.ndarray, z: np.ndarray, hs: np.ndarray, tail_angle: float, turn: float) -> None:
    """The balance angles and barriers of the robot with its tail fixed at ``tail_angle`` relative to the
    body (:func:`_lock`'s, and a PID's hold at its target), the upright basin's turn ``turn``."""
    mb = prm[P_BODY_MASS]
    mt = prm[P_TAIL_MASS]
    cx, cy = locked_com_offset(mb, mt, prm[P_PIVOT_X], prm[P_PIVOT_Y], prm[P_TAIL_COM_DISTANCE], tail_angle)
    rw = prm[P_MAJOR_RADIUS]
    hc = prm[P_SHELL_OFFSET]
    slope = prm[P_SLOPE]
    near = balance_angle(cx, cy, -rw, -hc, slope, HALF_PI + turn)
    far = balance_angle(cx, cy, rw, -hc, slope, 1.5 * math.pi + turn)
    c = math.cos(z[2])
    s = math.sin(z[2])
    near_x = z[0] + c * -rw - s * -hc
    far_x = z[0] + c * rw - s * -hc
    m = mb + mt
    g = prm[P_GRAVITY]
    hs[H_NEAR_ANGLE] = near
    hs[H_FAR_ANGLE] = far
    hs[H_NEAR_BARRIER] = barrier_energy(m, g, cx, cy, -rw, -hc, -math.sin(slope) * near_x)
    hs[H_FAR_BARRIER] = barrier_energy(m, g, cx, cy, rw, -hc, -math.sin(slope) * far_x)
    if z[2] >= far:
        hs[H_PASSED_FAR] = 1.0
    hs[H_BASINS] = 1.0
    points = np.empty((5, 2))
    half_span = 0.5 * prm[P_LEG_SPAN]
    points[0, 0], points[0, 1] = -rw, -hc
    points[1, 0], points[1, 1] = rw, -hc
    points[2, 0], points[2, 1] = -half_span, prm[P_LEG_HEIGHT]
    points[3, 0], points[3, 1] = half_span, prm[P_LEG_HEIGHT]
    points[4, 0] = prm[P_PIVOT_X] + prm[P_TAIL_LENGTH] * math.cos(tail_angle)
    points[4, 1] = prm[P_PIVOT_Y] + prm[P_TAIL_LENGTH] * math.sin(tail_angle)
    upright_ok, inverted_ok = basins_certain(points, 2, cx, cy, rw, prm[P_MINOR_RADIUS], hc, near, far)
    hs[H_UPRIGHT_CERTAIN] = 1.0 if upright_ok else 0.0
    hs[H_INVERTED_CERTAIN] = 1.0 if inverted_ok else 0.0
    # on a slope the barriers' edge positions are not bounded by the energy (decide's docstring): the
    # outcome waits for rest
    hs[H_DEFERRED] = 1.0 if slope != 0.0 else 0.0


@njit(cache=True)
def _hold_switch(prm: np.ndarray, z: np.ndarray, hs: np.ndarray, events: np.ndarray, before: float) -> float:
    """A PID's tail entering its target's tolerance (the hold: the lock's part in the outcome rule, the basins
    of the robot with the tail at its target) or leaving it; returns the label logged."""
    t = hs[H_TIME]
    if hs[H_HOLDING] != 0.0:
        hs[H_HOLDING] = 0.0
        _log(hs, events, t, EV_SWING_END, -1.0, before, LABEL_RELEASE)
        return LABEL_RELEASE
    hs[H_HOLDING] = 1.0
    if math.isnan(hs[H_HOLD_TIME]):
        hs[H_HOLD_TIME] = t
        hs[H_HOLD_START_WORK] = z[8]
    if hs[H_DECISION] == 0.0:  # the upright basin nearest the body angle
        turn = TWO_PI * math.floor((z[2] - math.pi) / TWO_PI + 0.5)
        _set_basins(prm, z, hs, hs[H_REFERENCE], turn)
    _log(hs, events, t, EV_SWING_END, -1.0, before, LABEL_HOLD)
    return LABEL_HOLD


@njit(cache=True)
def _reflex_step(prm: np.ndarray, hs: np.ndarray, events: np.ndarray, before: float) -> None:
    """The reflex's next reference step: the other target, a new swing."""
    hs[H_TARGET] = 1.0 - hs[H_TARGET]
    hs[H_REFERENCE] = reflex_reference(prm, int(hs[H_TARGET]))
    hs[H_NEXT_STEP] += 0.5 * prm[P_REFLEX_PERIOD]
    hs[H_ATTEMPTS] += 1.0
    _log(hs, events, hs[H_TIME], EV_REFERENCE_STEP, -1.0, before, LABEL_REFERENCE)


@njit(cache=True)
def _orientation(prm: np.ndarray, hs: np.ndarray, events: np.ndarray, before: float) -> float:
    """The reflex's robot turning upright (it holds the target of its swing) or inverted again (it swings
    on, with the clock's reference: targets alternate every half period from t = 0); returns the label."""
    t = hs[H_TIME]
    if hs[H_INVERTED] != 0.0:
        hs[H_INVERTED] = 0.0
        hs[H_SWINGING] = 0.0
        _log(hs, events, t, EV_ORIENTATION, -1.0, before, LABEL_UPRIGHT)
        return LABEL_UPRIGHT
    hs[H_INVERTED] = 1.0
    hs[H_SWINGING] = 1.0
    hs[H_HOLDING] = 0.0
    hs[H_BASINS] = 0.0
    hs[H_DECISION] = 0.0
    hs[H_DECIDED_TIME] = np.nan
    half = 0.5 * prm[P_REFLEX_PERIOD]
    k = math.floor(t / half)
    target = 1.0 if k % 2 == 0 else 0.0
    if target != hs[H_TARGET]:
        hs[H_TARGET] = target
        hs[H_REFERENCE] = reflex_reference(prm, int(target))
        hs[H_ATTEMPTS] += 1.0
    hs[H_NEXT_STEP] = (k + 1) * half
    _log(hs, events, t, EV_ORIENTATION, -1.0, before, LABEL_INVERTED)
    return LABEL_INVERTED


@njit(cache=True)
def _decide(prm: np.ndarray, opt: np.ndarray, z: np.ndarray, hs: np.ndarray, events: np.ndarray, forced: bool) -> int:
    """The early outcome rule (:func:`~tailright.physics.outcome.decide`) once locked: decided when the
    energy is below both barriers (``forced``: it is -- the decision event fired) and the basin's verdict is
    certain (:func:`~tailright.physics.outcome.basins_certain`); otherwise the decision is ``deferred`` to
    rest (:func:`_settle`). Returns END when the run stops here: decided inverted, with ``until`` decided.

    With a PID the tail's hold plays the lock's part (decided while holding); the reflex's decisions in the
    inverted basin are not final, it swings again."""
    if hs[H_DECISION] != 0.0 or hs[H_DEFERRED] != 0.0:
        return CONTINUE
    if hs[H_LOCKED] == 0.0 and hs[H_HOLDING] == 0.0:
        return CONTINUE
    energy = -np.inf if forced else mechanical_energy(prm, z)
    verdict = decide(energy, hs[H_NEAR_BARRIER], hs[H_FAR_BARRIER], z[2], hs[H_NEAR_ANGLE], hs[H_FAR_ANGLE])
    if verdict == UNDECIDED:
        return CONTINUE
    certain = hs[H_UPRIGHT_CERTAIN] if verdict == RIGHTED else hs[H_INVERTED_CERTAIN]
    if certain == 0.0:
        hs[H_DEFERRED] = 1.0
        return CONTINUE
    return _record_decision(prm, opt, hs, events, verdict, EV_DECIDED)


@njit(cache=True)
def _record_decision(
    prm: np.ndarray, opt: np.ndarray, hs: np.ndarray, events: np.ndarray, verdict: int, cause: float
) -> int:
    """Take a proved early verdict (the reflex's inverted ones are not final: it swings again); END when the
    run stops here -- not righted, with ``until`` decided."""
    if verdict != RIGHTED and prm[P_CONTROLLER] == CONTROL_REFLEX:
        return CONTINUE
    t = hs[H_TIME]
    hs[H_DECISION] = verdict
    hs[H_DECIDED_TIME] = t
    _log(hs, events, t, cause, -1.0, hs[H_BEFORE], LABEL_DECIDED)
    hs[H_BEFORE] = LABEL_DECIDED
    return CONTINUE if (verdict == RIGHTED or opt[O_UNTIL] != 0.0) else END


ROLL_STEP = 2e-3
"""Body-angle step (rad) of :func:`_rolls_forever`'s march along the rolling path."""
ROLL_MARGIN = 1e-3
"""Margin of :func:`_rolls_forever`'s tests: the normal force above this share of the weight, the friction
force below ``1 - ROLL_MARGIN`` of the cone."""
ROLL_GAP = 1e-6
"""Clearance (m) the other contacts (tail tip, legs) keep above the ground along :func:`_rolls_forever`'s path."""


@njit(cache=True)
def _rolling_state(prm: np.ndarray, zk: np.ndarray, energy: float, m: np.ndarray) -> bool:
    """Give ``zk`` (its coordinates set on the rolling path, velocities zero) the rate of rolling without slip
    at ``energy``: ``u = w theta_dot`` with ``w = (-h, h', 1, 1)`` (eq. 5, the locked tail turning with the
    body) and ``w^T M w theta_dot^2 / 2 = energy - V``. False past a turning point (``V >= energy``)."""
    potential = mechanical_energy(prm, zk)
    if potential >= energy:
        return False
    h, dh, _ = support(prm, zk[2], 0)
    w = np.array([-h, dh, 1.0, 1.0])
    mass_matrix(prm, zk, m)
    inertia = 0.0
    for i in range(N_Q):
        for j in range(N_Q):
            inertia += w[i] * m[i, j] * w[j]
    rate = math.sqrt(2.0 * (energy - potential) / inertia)
    for i in range(N_Q):
        zk[4 + i] = w[i] * rate
    return True


@njit(cache=True)
def _com_inertia(prm: np.ndarray, zk: np.ndarray, m: np.ndarray) -> float:
    """The locked robot's inertia about its combined C.o.M. (kg m^2): the least kinetic energy of a body rate
    of 1 rad/s over every translation, ``c - b^T A^-1 b`` of the mass matrix with the tail turning with the
    body (A: the translations' block, b: their coupling to the rotation, c: the rotation's)."""
    mass_matrix(prm, zk, m)
    a11, a12, a22 = m[0, 0], m[0, 1], m[1, 1]
    b1, b2 = m[0, 2] + m[0, 3], m[1, 2] + m[1, 3]
    c = m[2, 2] + m[2, 3] + m[3, 2] + m[3, 3]
    det = a11 * a22 - a12 * a12
    return c - (a22 * b1 * b1 - 2.0 * a12 * b1 * b2 + a11 * b2 * b2) / det


@njit(cache=True)
def _rolls_forever(
    prm: np.ndarray, opt: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray, modes: np.ndarray,
    slipping: bool = False,
) -> bool:  # fmt: skip
    """Whether the locked robot, on its shell's arc with nothing else on the ground, stays on its back for
    ever: inverted for good, whatever the slope (a numerical certificate; two of them).

    ``slipping`` False -- rolling without slip (the shell sticking now). Rolling on the arc is conservative
    (no slip, no impact), so the motion is the one-degree-of-freedom oscillation of the rolling path
    ``x(theta) = x - int h dtheta, y = h(theta)`` (eqs. 3, 5) at the current energy. Marching from the
    current body angle both ways (step :data:`ROLL_STEP`) to the turning points (potential = energy), it
    holds when the path stays on the arc (never reaches an edge), and at every step short of a turning
    point the rolling mode's contact force stays inside the friction cone with a positive normal force and
    the tail tip and the legs stay off the ground (margins :data:`ROLL_MARGIN`, :data:`ROLL_GAP`). Then no
    event can end the rolling mode: the robot rocks on its back for ever (there is no rolling resistance in
    the model).

    ``slipping`` True -- slips allowed (the shell sticking or sliding now, flat ground). With ``s`` the
    contact's slip from the rolling path and ``U(theta)`` the potential on the path, ``W = E + m g sin(a) s
    = T + U(theta)`` changes only while the contact slides, at the rate ``|s'| (m g |sin a| s' / |s'| -
    mu N) <= |s'| (m g |sin a| - mu N)``: while every sliding state has ``mu N > m g |sin a|``, ``W`` never
    grows, so ``theta`` stays where ``U <= W`` now -- the same march. Its states: the body rate up to
    ``2 (W - U) / J_G`` squared (``J_G``: the inertia about the combined C.o.M., the least kinetic energy of a
    rate), where the contact forces, affine in the rate squared, are checked at both ends in the sticking and
    both sliding modes: a positive normal force (no lift-off), ``mu N`` above the weight's slope component
    in the sliding ones; the tail tip and the legs off the ground (their gaps depend on theta alone on flat
    ground). It rocks, slipping, or comes to rest on its back. Otherwise, nothing is claimed."""
    if hs[H_LOCKED] == 0.0 or int(hs[H_EDGE]) != 0 or modes[CONTACT_BODY] == OFF:
        return False
    if not slipping and modes[CONTACT_BODY] != STICK:
        return False
    if slipping and prm[P_ROUGHNESS] > 0.0:
        return False  # on rough ground a point's gap depends on where along the ground it is
    for c in range(N_CONTACTS):
        if c != CONTACT_BODY and modes[c] != OFF:
            return False
    energy = mechanical_energy(prm, z)
    base = TWO_PI * math.floor((z[2] + HALF_PI) / TWO_PI)
    lowest, highest = base - HALF_PI, base + HALF_PI
    lock_angle = z[3] - z[2]
    weight = _weight(prm)
    floor = ROLL_MARGIN * weight
    drive = (1.0 + ROLL_MARGIN) * weight * abs(math.sin(prm[P_SLOPE]))
    mu = prm[P_MU_BODY]
    zk = z.copy()
    m = np.empty((N_Q, N_Q))
    kin = np.empty((N_CONTACTS, N_KINEMATICS))
    sol = np.empty(N_SOLUTION)
    a = np.empty((N_UNKNOWNS, N_UNKNOWNS))
    b = np.empty(N_UNKNOWNS)
    dz = np.empty(N_STATE)
    trial = modes.copy()
    for direction in (1.0, -1.0):
        x = z[0]
        angle = z[2]
        height = support(prm, angle, 0)[0]
        while True:
            following = angle + direction * ROLL_STEP
            if following <= lowest or following >= highest:
                return False  # the path reaches a shell edge: the robot may pivot over it
            next_height = support(prm, following, 0)[0]
            x -= direction * ROLL_STEP * 0.5 * (height + next_height)
            angle, height = following, next_height
            zk[0], zk[1], zk[2], zk[3] = x, height, angle, angle + lock_angle
            for i in range(4, 8):
                zk[i] = 0.0
            if not slipping:
                if not _rolling_state(prm, zk, energy, m):
                    break  # past the turning point: the robot does not get here
                if not evaluate(prm, table, modes, zk, hs, kin, sol, a, b, dz):
                    return False
                normal = sol[5 + 2 * CONTACT_BODY]
                if normal <= floor or abs(sol[4 + 2 * CONTACT_BODY]) > (1.0 - ROLL_MARGIN) * mu * normal:
                    return False
            else:
                spare = energy - mechanical_energy(prm, zk)
                if spare <= 0.0:
                    break
                h, dh, _ = support(prm, angle, 0)
                top = math.sqrt(2.0 * spare / _com_inertia(prm, zk, m))
                for rate in (0.0, top):
                    zk[4], zk[5], zk[6], zk[7] = -h * rate, dh * rate, rate, rate
                    for state in (STICK, SLIDE_POS, SLIDE_NEG):
                        trial[CONTACT_BODY] = state
                        if not evaluate(prm, table, trial, zk, hs, kin, sol, a, b, dz):
                            return False
                        normal = sol[5 + 2 * CONTACT_BODY]
                        if normal <= floor or (state != STICK and mu * normal <= drive):
                            return False
            for c in range(N_CONTACTS):
                if c != CONTACT_BODY and table[c, C_KIND] != KIND_DISABLED and kin[c, KIN_POS_N] <= ROLL_GAP:
                    return False
    return True


@njit(cache=True)
def _settle(prm: np.ndarray, z: np.ndarray, hs: np.ndarray, events: np.ndarray, loads: np.ndarray) -> int:
    """At rest: the outcome by what carries the weight (:func:`~tailright.physics.outcome.rest_verdict`),
    the final word -- it replaces an early decision it disagrees with (that decision's time with the rest's);
    the run ends. Before the swing ended (no basins) a robot at rest that is not upright has stalled."""
    t = hs[H_TIME]
    legs = loads[CONTACT_LEG_MINUS] != 0.0 or loads[CONTACT_LEG_PLUS] != 0.0
    verdict = rest_verdict(loads[CONTACT_BODY] != 0.0, int(hs[H_EDGE]) == 0, legs, z[2], hs[H_FAR_ANGLE])
    basins = hs[H_LOCKED] != 0.0 or hs[H_BASINS] != 0.0
    if not basins and verdict != RIGHTED:
        hs[H_REASON] = REASON_STALLED
        verdict = UNDECIDED
    if verdict != hs[H_DECISION] or math.isnan(hs[H_DECIDED_TIME]):
        hs[H_DECISION] = verdict
        hs[H_DECIDED_TIME] = t
        if verdict != UNDECIDED:
            _log(hs, events, t, hs[H_CAUSE], hs[H_CAUSE_STATE], hs[H_BEFORE], LABEL_DECIDED)
            hs[H_BEFORE] = LABEL_DECIDED
    hs[H_SETTLE_TIME] = t
    _log(hs, events, t, hs[H_CAUSE], hs[H_CAUSE_STATE], hs[H_BEFORE], LABEL_SETTLED)
    return END


@njit(cache=True)
def _physical_switch(
    prm: np.ndarray, opt: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray, events: np.ndarray
) -> int:
    """Before the mode selection of the physical maneuver: the outcome decision, an impact if a contact
    approaches the ground (jointly on every contact closing or closed), then the rest test."""
    if _decide(prm, opt, z, hs, events, False) == END:
        return END
    locked = hs[H_LOCKED] != 0.0
    if _approaching(prm, opt, table, z, hs):
        loss = _jump(prm, opt, table, z, hs, locked)
        t = hs[H_TIME]
        if math.isnan(loss):
            hs[H_REASON] = REASON_INCONSISTENT_IMPACT
            _log(hs, events, t, hs[H_CAUSE], hs[H_CAUSE_STATE], hs[H_BEFORE], LABEL_INCONSISTENT_CONTACT)
            return END
        hs[H_IMPACTS] += 1.0
        hs[H_IMPACT_LOSS] += loss
        _log(hs, events, t, hs[H_CAUSE], hs[H_CAUSE_STATE], hs[H_BEFORE], LABEL_IMPACT)
        hs[H_BEFORE] = LABEL_IMPACT
        if _decide(prm, opt, z, hs, events, False) == END:
            return END
    # at rest before the swing ended: the motor stalls (at t = 0 the mode selection decides); the reflex
    # waits for its next swing instead
    basins = locked or hs[H_BASINS] != 0.0
    loads = np.zeros(N_CONTACTS)
    if hs[H_SWINGING] == 0.0 and _at_rest(prm, opt, table, z, hs, loads) and (basins or hs[H_TIME] > 0.0):
        return _settle(prm, z, hs, events, loads)
    return CONTINUE


@njit(cache=True)
def select(
    prm: np.ndarray,
    opt: np.ndarray,
    table: np.ndarray,
    z: np.ndarray,
    hs: np.ndarray,
    modes: np.ndarray,
    events: np.ndarray,
) -> int:
    """At a switch: choose the mode, log it, and decide whether a continuous phase follows."""
    physical = opt[O_FLIGHT] == FLIGHT_PHYSICAL
    if physical and _physical_switch(prm, opt, table, z, hs, events) == END:
        return END
    t = hs[H_TIME]
    locked = hs[H_LOCKED] != 0.0
    _windup_side(prm, z, hs)  # the drive's branch the mode selection sees
    problem, mask = select_mode(prm, table, z, hs, opt, modes)
    if problem != 0:
        if problem == 1:
            hs[H_REASON] = REASON_IMPACT
            after = LABEL_IMPACT
        elif problem == 2:
            hs[H_REASON] = REASON_INCONSISTENT_CONTACT
            after = LABEL_INCONSISTENT_CONTACT
        else:
            hs[H_REASON] = REASON_AMBIGUOUS_CONTACT
            after = LABEL_AMBIGUOUS_CONTACT
        hs[H_CONSISTENT_MASK] = mask
        _log(hs, events, t, hs[H_CAUSE], hs[H_CAUSE_STATE], hs[H_BEFORE], after)
        return END
    _log(hs, events, t, hs[H_CAUSE], hs[H_CAUSE_STATE], hs[H_BEFORE], mode_code(modes))
    hs[H_SWITCHES] += 1.0
    if physical:
        hs[H_IMPACT_LOSS] += _project(prm, table, z, hs, modes)
    if modes[CONTACT_BODY] == OFF and math.isnan(hs[H_SHELL_LIFTOFF_TIME]):
        hs[H_SHELL_LIFTOFF_TIME] = t
    if opt[O_FLIGHT] == FLIGHT_PAPER and modes[CONTACT_BODY] == OFF:
        # the paper's flight rule: the contact phase ends when the shell leaves the ground
        hs[H_CONTACT_END_TIME] = t
        hs[H_ANGLE_AT_CONTACT_END] = z[2]
        hs[H_RATE_AT_CONTACT_END] = z[6]
        return END
    airborne = True
    constraints = 1 if locked else 0
    for c in range(N_CONTACTS):
        if modes[c] != OFF:
            airborne = False
        if modes[c] == STICK:
            constraints += 2
    if airborne and math.isnan(hs[H_CONTACT_END_TIME]):
        hs[H_CONTACT_END_TIME] = t
        hs[H_ANGLE_AT_CONTACT_END] = z[2]
    kin = np.empty((N_CONTACTS, N_KINEMATICS))
    sol = np.empty(N_SOLUTION)
    a = np.empty((N_UNKNOWNS, N_UNKNOWNS))
    b = np.empty(N_UNKNOWNS)
    dz = np.empty(N_STATE)
    evaluate(prm, table, modes, z, hs, kin, sol, a, b, dz)
    if (
        physical
        and hs[H_DEFERRED] != 0.0
        and hs[H_DECISION] == 0.0
        and (_rolls_forever(prm, opt, table, z, hs, modes) or _rolls_forever(prm, opt, table, z, hs, modes, True))
        and _record_decision(prm, opt, hs, events, inverted_verdict(z[2], hs[H_FAR_ANGLE]), hs[H_CAUSE]) == END
    ):
        return END
    loads = np.zeros(N_CONTACTS)
    _loaded(prm, opt, modes, sol, loads)
    if hs[H_SWINGING] != 0.0:  # the reflex at rest waits for its next swing
        pass
    elif constraints >= N_Q:  # locked: as many sticking constraints as coordinates
        return _settle(prm, z, hs, events, loads)
    at_rest = hs[H_SWINGING] == 0.0
    for i in range(4, 8):
        if abs(z[i]) > opt[O_TOL_VELOCITY]:
            at_rest = False
    if at_rest:
        scale = prm[P_GRAVITY] / prm[P_TAIL_LENGTH]
        tol_a = opt[O_TOL_ACCELERATION]
        if (
            abs(sol[0]) <= tol_a
            and abs(sol[1]) <= tol_a
            and abs(sol[2]) <= tol_a * scale
            and (abs(sol[3]) <= tol_a * scale)
        ):
            return _settle(prm, z, hs, events, loads)
    if hs[H_SWITCHES] > opt[O_MAX_SWITCHES]:
        hs[H_REASON] = REASON_TOO_MANY_SWITCHES
        return END
    at_kink = int(hs[H_CAUSE]) == EV_MOTOR_KINK
    hs[H_KINK_SIGN] = motor_kink_sign(z, sol, at_kink)
    hs[H_KINK_OFFSET] = motor_kink_offset(prm, opt, sol, at_kink)
    _windup_switch(prm, z, hs, sol)
    return CONTINUE


WINDUP_ON_SURFACE = 1e-9
"""The PID command within this of a saturation limit (scaled by the supply voltage) is on the anti-windup
surface (an event's root is located to 1e-14 s)."""
WINDUP_PINNED_TOL = 1e-6
"""A command that slides on the surface stays pinned at a switch while within this of the limit (the
integral's integration error only; an impact's jump of the rate, the reflex's reference step move it off)."""


@njit(cache=True)
def _windup_side(prm: np.ndarray, z: np.ndarray, hs: np.ndarray) -> bool:
    """Off the anti-windup surface (or with no surface: no integral term, open loop, locked): the side the
    command lies on, ``windup_side`` (the drive's branch), and the integral not pinned. Returns whether
    it is on the surface (then :func:`_windup_switch` decides, with the mode's accelerations)."""
    if prm[P_ELECTRICAL] == 0.0 or prm[P_KI] == 0.0 or prm[P_CONTROLLER] == CONTROL_OPEN_LOOP or (hs[H_LOCKED] != 0.0):
        hs[H_WINDUP] = 0.0
        hs[H_WINDUP_SIDE] = 0.0
        return False
    margin, _ = windup_margin(prm, z, hs)
    if abs(margin) > (WINDUP_PINNED_TOL if hs[H_WINDUP] != 0.0 else WINDUP_ON_SURFACE):
        hs[H_WINDUP] = 0.0
        hs[H_WINDUP_SIDE] = 1.0 if margin > 0.0 else -1.0
        return False
    return True


@njit(cache=True)
def _windup_switch(prm: np.ndarray, z: np.ndarray, hs: np.ndarray, sol: np.ndarray) -> None:
    """The PID integral's anti-windup mode for the next segment (``sol``: the chosen mode's solution at ``z``).

    Anti-windup by clamping freezes the integral above a saturation limit and integrates the error below
    it: the integral's rate is discontinuous on the surface ``u_c = u_lim``. Where both sides push the
    command onto the surface (the Filippov condition ``0 < dI/dt_eq < e``, :func:`kernels.windup_rate`)
    the integral slides on it (``windup`` = the limit's side), like a sticking contact; it leaves when the
    equivalent rate reaches 0 (it goes back above the limit, frozen) or ``e`` (below it, integrating), which
    the event :data:`EV_WINDUP` watches. Off the surface the event watches the margin, oriented by
    ``windup_side``; a crossing where the sides do not both push onto the surface passes straight through.
    """
    if not _windup_side(prm, z, hs):
        return
    _, side = windup_margin(prm, z, hs)
    pinned = hs[H_WINDUP]
    rate = side * windup_rate(prm, z, sol, side)
    error = side * ((z[3] - z[2]) - hs[H_REFERENCE])
    if pinned != 0.0 and int(hs[H_CAUSE]) == EV_WINDUP:
        # the sliding mode's consistency reached zero: leave on the side the equivalent rate points to
        hs[H_WINDUP] = 0.0
        hs[H_WINDUP_SIDE] = -1.0 if rate < error - rate else 1.0
        return
    if 0.0 < rate < error:
        hs[H_WINDUP] = side
        return
    # the command crosses the surface: it goes where both sides' rates of the margin take it
    # (ki dI/dt_eq above the limit, frozen, and ki (dI/dt_eq - e) below it, integrating)
    hs[H_WINDUP] = 0.0
    if error > 0.0:
        hs[H_WINDUP_SIDE] = -1.0 if rate <= 0.0 else 1.0
    else:
        hs[H_WINDUP_SIDE] = 1.0 if rate > error else -1.0


@njit(cache=True)
def after_segment(
    prm: np.ndarray,
    opt: np.ndarray,
    table: np.ndarray,
    z: np.ndarray,
    hs: np.ndarray,
    modes: np.ndarray,
    events: np.ndarray,
    status: int,
    fired: int,
    t: float,
) -> int:
    """The end of a continuous phase at ``t``: the event ``fired`` (or the integrator's ``status``)."""
    hs[H_TIME] = t
    if status == STATUS_TIMEOUT:
        hs[H_REASON] = REASON_TIMEOUT
        return END
    if status == STATUS_FAILED:
        hs[H_REASON] = REASON_INTEGRATION_FAILED
        return END
    if status == STATUS_STEP_LIMIT:
        hs[H_REASON] = REASON_TOO_MANY_STEPS
        return END
    physical = opt[O_FLIGHT] == FLIGHT_PHYSICAL
    before = mode_code(modes)
    contact = fired // EVENT_SLOTS_PER_CONTACT
    state = modes[contact] if contact < N_CONTACTS else -1
    if fired == EV_RIGHTED:
        hs[H_RIGHTING_TIME] = t
        _log(hs, events, t, fired, state, before, LABEL_RIGHTED)
        if not physical:
            return END
        # the physical maneuver goes on: the paper's righting time is only the first time at 180 deg
        hs[H_RIGHTING_OPEN] = 0.0
        before = LABEL_RIGHTED
    elif fired == EV_BODY_90:
        if physical:
            if hs[H_RIGHTING_OPEN] != 0.0 and abs(z[2] - math.pi) < UPRIGHT_ANGLE_TOL and z[6] > 0.0:
                hs[H_RIGHTING_TIME] = t  # 180 deg is also a shell-region bound
                hs[H_RIGHTING_OPEN] = 0.0
            _set_region(hs, z, True)
        elif hs[H_EDGE] != 0.0:
            hs[H_EDGE], hs[H_REGION_LO], hs[H_REGION_HI] = 0.0, -np.inf, HALF_PI
        else:
            hs[H_EDGE], hs[H_REGION_LO], hs[H_REGION_HI] = 1.0, HALF_PI, np.inf
    elif contact < N_CONTACTS and fired % EVENT_SLOTS_PER_CONTACT == 0 and state == OFF and not physical:
        # a touchdown without the impact law (paper, ballistic): the run ends here
        shell = contact == CONTACT_BODY
        hs[H_REASON] = REASON_SHELL_TOUCHDOWN if shell else REASON_TAIL_TOUCHDOWN
        _log(hs, events, t, fired, state, before, LABEL_SHELL_TOUCHDOWN if shell else LABEL_TAIL_TOUCHDOWN)
        return END
    elif fired == EV_SWING_END and prm[P_CONTROLLER] != CONTROL_OPEN_LOOP:
        before = _hold_switch(prm, z, hs, events, before)
    elif fired == EV_SWING_END:
        if not _lock(prm, opt, table, z, hs):
            hs[H_REASON] = REASON_INCONSISTENT_IMPACT
            _log(hs, events, t, fired, state, before, LABEL_INCONSISTENT_CONTACT)
            return END
        _log(hs, events, t, fired, state, before, LABEL_LOCK)
        before = LABEL_LOCK
    elif fired == EV_DECIDED and hs[H_DECISION] != 0.0:
        # the PID's hold did work that lifted the energy back over a barrier: the decision is withdrawn
        hs[H_DECISION] = 0.0
        hs[H_DECIDED_TIME] = np.nan
        _log(hs, events, t, fired, -1.0, before, LABEL_UNDECIDED)
        before = LABEL_UNDECIDED
    elif fired == EV_DECIDED:
        hs[H_BEFORE] = before
        if _decide(prm, opt, z, hs, events, True) == END:
            return END
        before = LABEL_DECIDED if hs[H_DECISION] != 0.0 else before
    elif fired == EV_FAR_BALANCE:
        hs[H_PASSED_FAR] = 1.0
    elif fired == EV_REFERENCE_STEP:
        _reflex_step(prm, hs, events, before)
        before = LABEL_REFERENCE
    elif fired == EV_ORIENTATION:
        before = _orientation(prm, hs, events, before)
    elif fired == EV_WINDUP:
        pass  # the PID integral's anti-windup surface: the next select decides (_windup_switch)
    else:
        _set_region(hs, z, physical)
    hs[H_CAUSE] = fired
    hs[H_CAUSE_STATE] = state
    hs[H_BEFORE] = before
    return CONTINUE


@njit(cache=True)
def finish(
    prm: np.ndarray,
    opt: np.ndarray,
    z: np.ndarray,
    hs: np.ndarray,
    modes: np.ndarray,
    events: np.ndarray,
    stats: np.ndarray,
    result: np.ndarray,
) -> None:
    """The paper's flight (constant body rate to 180 deg after the contact phase), the physical
    maneuver's outcome, and the result vector."""
    t = hs[H_TIME]
    reason = int(hs[H_REASON])
    righting_time = hs[H_RIGHTING_TIME]
    contact_end = hs[H_CONTACT_END_TIME]
    physical = opt[O_FLIGHT] == FLIGHT_PHYSICAL
    if (
        opt[O_FLIGHT] == FLIGHT_PAPER
        and reason == REASON_NONE
        and not math.isnan(contact_end)
        and (math.isnan(righting_time))
    ):
        angle_end = hs[H_ANGLE_AT_CONTACT_END]
        rate_end = hs[H_RATE_AT_CONTACT_END]
        if angle_end >= math.pi:
            righting_time = t
        elif rate_end > 0:
            righting_time = t + (math.pi - angle_end) / rate_end
            _log(hs, events, righting_time, EV_RIGHTED, -1.0, LABEL_FLIGHT, LABEL_RIGHTED)
        else:
            reason = REASON_LIFTED_WITHOUT_ROTATION
    for k in range(N_RESULTS):
        result[k] = 0.0
    z0 = np.empty(N_STATE)
    initial_state(prm, opt[O_INITIAL_SLIP], terrain_active(prm, physical), z0)
    outcome = OUTCOME_NONE
    first_180 = righting_time
    if physical:
        verdict = int(hs[H_DECISION])
        outcome, reason = _physical_outcome(prm, verdict, reason, _tumbled(hs, z[2]))
        result[R_RIGHTED] = 1.0 if outcome == OUTCOME_RIGHTED else 0.0
        if outcome != OUTCOME_RIGHTED:
            righting_time = np.nan  # a time at 180 deg is a righting time only if the robot stays righted
        result[R_TURNS] = turns_of(verdict, z[2])
    else:
        result[R_RIGHTED] = 1.0 if (reason == REASON_NONE and not math.isnan(righting_time)) else 0.0
    result[R_RIGHTING_TIME] = righting_time
    result[R_FIRST_180_TIME] = first_180
    result[R_TRAVEL] = z[0] - z0[0]
    result[R_REASON] = reason
    result[R_CONTACT_END_TIME] = contact_end
    result[R_SHELL_LIFTOFF_TIME] = hs[H_SHELL_LIFTOFF_TIME]
    result[R_BODY_ANGLE_AT_CONTACT_END] = hs[H_ANGLE_AT_CONTACT_END]
    if stats[ST_BODY_NORMAL_PEAK] == -np.inf:  # nothing was integrated: no forces were sampled
        result[R_BODY_NORMAL_PEAK] = 0.0
        result[R_BODY_NORMAL_PEAK_TIME] = 0.0
        result[R_BODY_TANGENTIAL_MIN] = 0.0
        result[R_BODY_TANGENTIAL_MAX] = 0.0
    else:
        result[R_BODY_NORMAL_PEAK] = stats[ST_BODY_NORMAL_PEAK]
        result[R_BODY_NORMAL_PEAK_TIME] = stats[ST_BODY_NORMAL_PEAK_TIME]
        result[R_BODY_TANGENTIAL_MIN] = stats[ST_BODY_TANGENTIAL_MIN]
        result[R_BODY_TANGENTIAL_MAX] = stats[ST_BODY_TANGENTIAL_MAX]
    if stats[ST_TAIL_SAMPLED] > 0:
        result[R_TAIL_NORMAL_MIN] = stats[ST_TAIL_NORMAL_MIN]
        result[R_TAIL_NORMAL_MAX] = stats[ST_TAIL_NORMAL_MAX]
        result[R_TAIL_TANGENTIAL_MIN] = stats[ST_TAIL_TANGENTIAL_MIN]
        result[R_TAIL_TANGENTIAL_MAX] = stats[ST_TAIL_TANGENTIAL_MAX]
    result[R_MOTOR_WORK] = z[8]
    friction = 0.0
    for c in range(N_CONTACTS):
        friction += z[9 + c]
    result[R_FRICTION_WORK] = friction
    result[R_ENERGY_CHANGE] = mechanical_energy(prm, z) - mechanical_energy(prm, z0)
    result[R_SWITCHES] = hs[H_SWITCHES]
    result[R_FINAL_TIME] = t if (physical or math.isnan(righting_time)) else righting_time
    result[R_N_EVENTS] = hs[H_N_EVENTS]
    result[R_CONSISTENT_MASK] = hs[H_CONSISTENT_MASK]
    result[R_STEPS] = hs[H_STEPS]
    result[R_OUTCOME] = outcome
    result[R_DECIDED_TIME] = hs[H_DECIDED_TIME]
    result[R_SETTLE_TIME] = hs[H_SETTLE_TIME]
    result[R_LOCK_TIME] = hs[H_LOCK_TIME]
    result[R_IMPACTS] = hs[H_IMPACTS]
    result[R_IMPACT_LOSS] = hs[H_IMPACT_LOSS]
    result[R_LOCK_LOSS] = hs[H_LOCK_LOSS]
    result[R_ATTEMPTS] = hs[H_ATTEMPTS]
    result[R_HOLD_TIME] = hs[H_HOLD_TIME]
    result[R_HOLD_WORK] = z[8] - hs[H_HOLD_START_WORK] if not math.isnan(hs[H_HOLD_TIME]) else np.nan
    if prm[P_ELECTRICAL] != 0.0:
        result[R_BATTERY_ENERGY] = z[Z_BATTERY_ENERGY]
        result[R_JOULE_LOSS] = z[Z_JOULE_LOSS]
        result[R_DRIVETRAIN_LOSS] = z[Z_DRIVETRAIN_LOSS]
        result[R_PEAK_CURRENT] = stats[ST_PEAK_CURRENT]
        result[R_MIN_TERMINAL_VOLTAGE] = stats[ST_MIN_TERMINAL_VOLTAGE]
    else:  # the ideal source: no electrical quantities
        for k in (R_BATTERY_ENERGY, R_JOULE_LOSS, R_DRIVETRAIN_LOSS, R_PEAK_CURRENT, R_MIN_TERMINAL_VOLTAGE):
            result[k] = np.nan


@njit(cache=True)
def _physical_outcome(prm: np.ndarray, verdict: int, reason: int, tumbled: bool) -> tuple[int, int]:
    """The physical maneuver's (outcome, reason) from the decision (early and proved, or at rest) and the
    reason the run ended: undecided at the time limit (or out of switches) it is ``tumbling`` when the body
    turned more than a full turn (``tumbled``, :func:`_tumbled`; moving, no basin certain), ``out_of_attempts``
    for the reflex, else ``timeout``."""
    if verdict == RIGHTED:
        return OUTCOME_RIGHTED, REASON_NONE
    if verdict == FELL_BACK:
        return OUTCOME_NOT_RIGHTED, REASON_FELL_BACK
    if verdict == OVER_ROTATED:
        return OUTCOME_NOT_RIGHTED, REASON_OVER_ROTATED
    if verdict == PROPPED:
        return OUTCOME_NOT_RIGHTED, REASON_PROPPED
    if reason == REASON_TIMEOUT or reason == REASON_NONE:
        if prm[P_CONTROLLER] == CONTROL_REFLEX:
            return OUTCOME_NOT_RIGHTED, REASON_OUT_OF_ATTEMPTS  # the time budget ran out
        if tumbled:
            return OUTCOME_NOT_RIGHTED, REASON_TUMBLING
        return OUTCOME_TIMEOUT, REASON_TIMEOUT
    if reason == REASON_TOO_MANY_STEPS:
        return OUTCOME_TIMEOUT, reason  # undecided when the step budget ran out
    if reason == REASON_TOO_MANY_SWITCHES and tumbled:
        return OUTCOME_NOT_RIGHTED, REASON_TUMBLING  # a long tumble spends the switch budget, not chattering
    return OUTCOME_NOT_RIGHTED, reason


@njit(cache=True)
def _tumbled(hs: np.ndarray, body_angle: float) -> bool:
    """Whether an undecided robot is tumbling: its body has turned more than a full turn -- past the inverted
    basin of its first over-rotation onto its legs again, or back past the basin it started in (the balance
    angles a turn on); before the basins are known, more than a full turn from the start (0: inverted at
    rest). A robot rocking on its back after one over-rotation is not tumbling."""
    if hs[H_BASINS] == 0.0 and hs[H_LOCKED] == 0.0:
        return abs(body_angle) > TWO_PI
    return body_angle > hs[H_NEAR_ANGLE] + TWO_PI or body_angle < hs[H_FAR_ANGLE] - TWO_PI


@njit(cache=True)
def _simulate_borrowed(
    prm: np.ndarray,
    opt: np.ndarray,
    result: np.ndarray,
    events: np.ndarray,
    table: np.ndarray,
    z: np.ndarray,
    hs: np.ndarray,
    stats: np.ndarray,
    modes: np.ndarray,
) -> None:
    """:func:`simulate_core` over its state arrays, every one borrowed (kernels.borrowed)."""
    prm = borrowed(prm)
    opt = borrowed(opt)
    result = borrowed(result)
    events = borrowed(events)
    table = borrowed(table)
    z = borrowed(z)
    hs = borrowed(hs)
    stats = borrowed(stats)
    modes = borrowed(modes)
    start(prm, opt, table, z, hs, stats)
    while select(prm, opt, table, z, hs, modes, events) == CONTINUE:
        status, fired, t, h, steps = integrate_segment(prm, table, modes, hs, opt, hs[H_TIME], z, hs[H_STEP], stats)
        hs[H_STEP] = h
        hs[H_STEPS] += steps
        if after_segment(prm, opt, table, z, hs, modes, events, status, fired, t) == END:
            break
    finish(prm, opt, z, hs, modes, events, stats, result)


@njit(cache=True)
def simulate_core(prm: np.ndarray, opt: np.ndarray, result: np.ndarray, events: np.ndarray) -> None:
    """One righting maneuver with the compiled integrator; ``events`` is the log (rows layout.EVENT_LOG)."""
    _simulate_borrowed(
        prm,
        opt,
        result,
        events,
        np.empty((N_CONTACTS, N_CONTACT_ROW)),
        np.empty(N_STATE),
        np.empty(N_HYBRID),
        np.empty(N_STATS),
        np.zeros(N_CONTACTS, dtype=np.int64),
    )


@njit(cache=True)
def simulate_batch(prms: np.ndarray, opt: np.ndarray) -> np.ndarray:
    """Many maneuvers (rows of ``prms``) in one compiled call; returns (n, N_RESULTS), no event logs."""
    n = prms.shape[0]
    out = np.empty((n, N_RESULTS))
    events = np.empty((log_rows(opt), N_EVENT_LOG))
    for k in range(n):
        simulate_core(prms[k], opt, out[k], events)
    return out


@njit(cache=True)
def simulate_batch_with_events(prms: np.ndarray, opt: np.ndarray, results: np.ndarray, events: np.ndarray) -> None:
    """Many maneuvers with their event logs: ``results`` (n, N_RESULTS), ``events`` (n, rows, N_EVENT_LOG)."""
    for k in range(prms.shape[0]):
        simulate_core(prms[k], opt, results[k], events[k])
