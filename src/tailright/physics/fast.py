"""The fast terrestrial solver: the same hybrid system, compiled with numba.

This is a line-by-line compiled twin of the reference path
(:mod:`tailright.physics.dynamics`, :mod:`tailright.physics.switching`,
:mod:`tailright.physics.terrestrial`): the same generalised coordinates, the
same mode equations, the same consistency conditions and event functions, the
same flight models. What differs is the integrator: an embedded Dormand-Prince
5(4) pair with its 4th-order dense output (the coefficients of scipy's
``RK45``) and event location by the Illinois method on the dense output, all in
one compiled loop, instead of scipy's ``solve_ivp`` calling back into Python.
The reference path stays the specification (``--solver reference``); tests check
that both agree (righting times within 0.1 ms, identical verdicts and event
sequences) and both obey the same invariants.

Compiled functions are cached on disk (numba ``cache=True``), so only the very
first use on a machine pays the compilation.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

# ---------------------------------------------------------------------------- layout
# Parameter vector
MB, JB, MT, JT, LT, LG, RW, RH, HC, TS, WNL, MUB, MUT, GRAV = range(14)
N_PARAMS = 14
# Options vector
(O_FLIGHT, O_SLIP, O_RTOL, O_ATOL, O_MAXSTEP, O_MAXTIME, O_MAXSW, O_TF, O_TV, O_TG, O_TA, O_TL) = range(12)
N_OPTIONS = 12
# Result vector
(
    R_RIGHTED,
    R_TIME,
    R_REASON,
    R_CONTACT_END,
    R_LIFTOFF,
    R_ANGLE_END,
    R_BN_PEAK,
    R_BN_PEAK_T,
    R_BT_MIN,
    R_BT_MAX,
    R_TN_MIN,
    R_TN_MAX,
    R_TT_MIN,
    R_TT_MAX,
    R_WORK,
    R_FRICTION,
    R_DENERGY,
    R_SWITCHES,
    R_FINAL_T,
    R_NEVENTS,
    R_CONSISTENT_MASK,
    R_STEPS,
) = range(22)
N_RESULTS = 22

STICK, SLIDE_POS, SLIDE_NEG, OFF = 0, 1, -1, 2

REASONS = (
    None,
    "stalled",
    "timeout",
    "inconsistent_contact",
    "ambiguous_contact",
    "too_many_switches",
    "shell_touchdown",
    "tail_touchdown",
    "lifted_without_rotation",
    "impact",
    "integration_failed",
)
# event slots: 0-2 shell conditions, 3-5 tail conditions, 6 body at 90 deg, 7 righted, 8 motor kink
N_EVENTS = 9
CAUSE_START = -1

AFTER_RIGHTED, AFTER_IMPACT, AFTER_INCONSISTENT, AFTER_AMBIGUOUS, AFTER_SHELL_TD, AFTER_TAIL_TD = (
    100,
    101,
    102,
    103,
    104,
    105,
)
BEFORE_REST, BEFORE_FLIGHT = 200, 201

# Dormand-Prince 5(4) (scipy RK45's tableau and dense-output matrix)
_C = np.array([0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0])
_A = np.array(
    [
        [0.0, 0.0, 0.0, 0.0, 0.0],
        [1 / 5, 0.0, 0.0, 0.0, 0.0],
        [3 / 40, 9 / 40, 0.0, 0.0, 0.0],
        [44 / 45, -56 / 15, 32 / 9, 0.0, 0.0],
        [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0.0],
        [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
    ]
)
_B = np.array([35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84])
_E = np.array([-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40])
_P = np.array(
    [
        [1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432],
        [0.0, 0.0, 0.0, 0.0],
        [0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799],
        [0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072],
        [0.0, 127303824393 / 49829197408, -318862633887 / 49829197408, 701980252875 / 199316789632],
        [0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844],
        [0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423],
    ]
)

N_STATE = 11
HALF_PI = 0.5 * math.pi


# ---------------------------------------------------------------------------- mechanics
@njit(cache=True)
def support(prm: np.ndarray, body_angle: float, edge: bool) -> tuple[float, float, float]:
    """Support height h and derivatives (see geometry.support_height / dynamics.support)."""
    c = math.cos(body_angle)
    s = math.sin(body_angle)
    hc = prm[HC]
    if edge:
        r = prm[RW]
        return r * s + hc * c, r * c - hc * s, -r * s - hc * c
    rw2 = prm[RW] * prm[RW]
    rh2 = prm[RH] * prm[RH]
    root = math.sqrt(rw2 * s * s + rh2 * c * c)
    k = rw2 - rh2
    d1 = k * s * c / root
    d2 = (k * (c * c - s * s) - d1 * d1) / root
    return hc * c + root, -hc * s + d1, -hc * c + d2


@njit(cache=True)
def motor_torque(prm: np.ndarray, relative_speed: float) -> float:
    """Eq. (19)."""
    if relative_speed < 0.0:
        return -prm[TS] * (1.0 + relative_speed / prm[WNL])
    return -prm[TS]


@njit(cache=True)
def _gauss_solve(a: np.ndarray, b: np.ndarray, n: int) -> bool:
    """Solve a[:n,:n] x = b[:n] in place (partial pivoting); x is left in b."""
    scale = 0.0
    for i in range(n):
        for j in range(n):
            v = abs(a[i, j])
            if v > scale:
                scale = v
    for k in range(n):
        piv = k
        best = abs(a[k, k])
        for i in range(k + 1, n):
            v = abs(a[i, k])
            if v > best:
                best = v
                piv = i
        if best <= 1e-14 * scale or not math.isfinite(best):
            return False
        if piv != k:
            for j in range(n):
                tmp = a[k, j]
                a[k, j] = a[piv, j]
                a[piv, j] = tmp
            tmp = b[k]
            b[k] = b[piv]
            b[piv] = tmp
        inv = 1.0 / a[k, k]
        for i in range(k + 1, n):
            f = a[i, k] * inv
            if f != 0.0:
                for j in range(k, n):
                    a[i, j] -= f * a[k, j]
                b[i] -= f * b[k]
    for k in range(n - 1, -1, -1):
        acc = b[k]
        for j in range(k + 1, n):
            acc -= a[k, j] * b[j]
        b[k] = acc / a[k, k]
    return True


@njit(cache=True)
def _add_constraint(
    a: np.ndarray,
    b: np.ndarray,
    n: int,
    d0: float,
    d1: float,
    d2: float,
    d3: float,
    r0: float,
    r1: float,
    r2: float,
    r3: float,
    rhs: float,
) -> None:
    a[0, n] = -d0
    a[1, n] = -d1
    a[2, n] = -d2
    a[3, n] = -d3
    a[n, 0] = r0
    a[n, 1] = r1
    a[n, 2] = r2
    a[n, 3] = r3
    b[n] = rhs


@njit(cache=True)
def solve_mode(prm: np.ndarray, bm: int, tm: int, z: np.ndarray, edge: bool, out: np.ndarray) -> bool:
    """Accelerations and forces of a mode (dynamics.solve_mode).

    ``out`` = (x'', y'', theta_b'', theta_t'', F_b.E1, F_b.E2, F_t.E1, F_t.E2, tau).
    """
    return solve_mode_ws(prm, bm, tm, z, edge, out, np.empty((8, 8)), np.empty(8))


@njit(cache=True)
def solve_mode_ws(
    prm: np.ndarray, bm: int, tm: int, z: np.ndarray, edge: bool, out: np.ndarray, a: np.ndarray, b: np.ndarray
) -> bool:
    """:func:`solve_mode` with caller-provided work arrays ``a`` (8 x 8) and ``b`` (8)."""
    tb = z[2]
    tt = z[3]
    wb = z[6]
    wt = z[7]
    mb = prm[MB]
    mt = prm[MT]
    lg = prm[LG]
    lt = prm[LT]
    g = prm[GRAV]
    m = mb + mt
    ct = math.cos(tt)
    st = math.sin(tt)
    tau = motor_torque(prm, wt - wb)
    h, dh, d2h = support(prm, tb, edge)
    a[:, :] = 0.0
    b[:] = 0.0
    a[0, 0] = m
    a[0, 3] = -mt * lg * st
    a[1, 1] = m
    a[1, 3] = mt * lg * ct
    a[2, 2] = prm[JB]
    a[3, 0] = -mt * lg * st
    a[3, 1] = mt * lg * ct
    a[3, 3] = prm[JT] + mt * lg * lg
    b[0] = mt * lg * ct * wt * wt
    b[1] = -m * g + mt * lg * st * wt * wt
    b[2] = -tau
    b[3] = tau - mt * g * lg * ct
    n = 4
    ibn = -1
    ibt = -1
    fb = 0.0
    if bm != OFF:
        if bm == STICK:
            _add_constraint(a, b, n, 0.0, 1.0, -dh, 0.0, 0.0, 1.0, -dh, 0.0, d2h * wb * wb)
            ibn = n
            n += 1
            _add_constraint(a, b, n, 1.0, 0.0, h, 0.0, 1.0, 0.0, h, 0.0, -dh * wb * wb)
            ibt = n
            n += 1
        else:
            fb = -prm[MUB] * (1.0 if bm > 0 else -1.0)
            _add_constraint(a, b, n, fb, 1.0, -dh + fb * h, 0.0, 0.0, 1.0, -dh, 0.0, d2h * wb * wb)
            ibn = n
            n += 1
    itn = -1
    itt = -1
    ft = 0.0
    if tm != OFF:
        if tm == STICK:
            _add_constraint(a, b, n, 0.0, 1.0, 0.0, lt * ct, 0.0, 1.0, 0.0, lt * ct, lt * st * wt * wt)
            itn = n
            n += 1
            _add_constraint(a, b, n, 1.0, 0.0, 0.0, -lt * st, 1.0, 0.0, 0.0, -lt * st, lt * ct * wt * wt)
            itt = n
            n += 1
        else:
            ft = -prm[MUT] * (1.0 if tm > 0 else -1.0)
            _add_constraint(a, b, n, ft, 1.0, 0.0, lt * ct - ft * lt * st, 0.0, 1.0, 0.0, lt * ct, lt * st * wt * wt)
            itn = n
            n += 1
    ok = _gauss_solve(a, b, n)
    for i in range(4):
        out[i] = b[i]
    out[4] = 0.0
    out[5] = 0.0
    out[6] = 0.0
    out[7] = 0.0
    if ibn >= 0:
        out[5] = b[ibn]
        out[4] = b[ibt] if ibt >= 0 else fb * b[ibn]
    if itn >= 0:
        out[7] = b[itn]
        out[6] = b[itt] if itt >= 0 else ft * b[itn]
    out[8] = tau
    if not ok:
        return False
    for i in range(n):
        if not math.isfinite(b[i]):
            return False
    return True


@njit(cache=True)
def derivative(prm: np.ndarray, z: np.ndarray, sol: np.ndarray, edge: bool, dz: np.ndarray) -> None:
    """dz/dt (dynamics.state_derivative)."""
    h, _, _ = support(prm, z[2], edge)
    lt = prm[LT]
    for i in range(4):
        dz[i] = z[4 + i]
        dz[4 + i] = sol[i]
    dz[8] = sol[8] * (z[7] - z[6])
    dz[9] = -sol[4] * (z[4] + h * z[6])
    dz[10] = -sol[6] * (z[4] - lt * math.sin(z[3]) * z[7])


@njit(cache=True)
def energy(prm: np.ndarray, z: np.ndarray) -> float:
    """T + V (dynamics.mechanical_energy)."""
    mb = prm[MB]
    mt = prm[MT]
    lg = prm[LG]
    m = mb + mt
    ct = math.cos(z[3])
    st = math.sin(z[3])
    xd, yd, wb, wt = z[4], z[5], z[6], z[7]
    kinetic = 0.5 * m * (xd * xd + yd * yd) + mt * lg * wt * (-st * xd + ct * yd)
    kinetic += 0.5 * (prm[JT] + mt * lg * lg) * wt * wt + 0.5 * prm[JB] * wb * wb
    return kinetic + prm[GRAV] * (m * z[1] + mt * lg * st)


@njit(cache=True)
def _contact_kinematics(prm: np.ndarray, z: np.ndarray, edge: bool, tail: bool) -> tuple[float, float, float]:
    """(gap, gap rate, slip velocity) of the shell or the tail tip."""
    if not tail:
        h, dh, _ = support(prm, z[2], edge)
        return z[1] - h, z[5] - dh * z[6], z[4] + h * z[6]
    lt = prm[LT]
    ct = math.cos(z[3])
    st = math.sin(z[3])
    return z[1] + lt * st, z[5] + lt * ct * z[7], z[4] - lt * st * z[7]


@njit(cache=True)
def _contact_accelerations(
    prm: np.ndarray, z: np.ndarray, sol: np.ndarray, edge: bool, tail: bool
) -> tuple[float, float]:
    """(gap acceleration, slip acceleration) under a mode's accelerations."""
    if not tail:
        h, dh, d2h = support(prm, z[2], edge)
        wb = z[6]
        return sol[1] - dh * sol[2] - d2h * wb * wb, sol[0] + h * sol[2] + dh * wb * wb
    lt = prm[LT]
    ct = math.cos(z[3])
    st = math.sin(z[3])
    wt = z[7]
    return sol[1] + lt * ct * sol[3] - lt * st * wt * wt, sol[0] - lt * st * sol[3] - lt * ct * wt * wt


# kinds of condition slots (to compare like with like in the look-ahead)
K_NONE, K_NORMAL, K_CONE_POS, K_CONE_NEG, K_SLIP_START, K_SLIP_STOP, K_SEPARATION, K_TOUCHDOWN = 0, 1, 2, 3, 4, 5, 6, 7


@njit(cache=True)
def conditions(
    prm: np.ndarray,
    bm: int,
    tm: int,
    z: np.ndarray,
    sol: np.ndarray,
    edge: bool,
    opt: np.ndarray,
    at_switch: bool,
    values: np.ndarray,
    kinds: np.ndarray,
) -> bool:
    """Mode inequalities (switching.mode_conditions) in slots 0-5; False if inadmissible."""
    weight = (prm[MB] + prm[MT]) * prm[GRAV]
    g = prm[GRAV]
    v_scale = math.sqrt(prm[GRAV] * prm[LT])
    tol_v = opt[O_TV]
    tol_gap = opt[O_TG]
    for k in range(6):
        values[k] = 1.0
        kinds[k] = K_NONE
    for c in range(2):
        tail = c == 1
        cm = tm if tail else bm
        mu = prm[MUT] if tail else prm[MUB]
        fn = sol[7] if tail else sol[5]
        fx = sol[6] if tail else sol[4]
        base = 3 * c
        gap, gap_rate, slip = _contact_kinematics(prm, z, edge, tail)
        if cm == OFF:
            if not at_switch:
                values[base] = gap / prm[LT]
                kinds[base] = K_TOUCHDOWN
                continue
            if gap > tol_gap:
                continue
            if gap_rate < -tol_v:
                return False
            if gap_rate <= tol_v:
                gacc, _ = _contact_accelerations(prm, z, sol, edge, tail)
                values[base] = gacc / g
                kinds[base] = K_SEPARATION
            continue
        if at_switch and (abs(gap) > tol_gap or abs(gap_rate) > tol_v):
            return False
        normal = fn / weight
        tangential = fx / weight
        values[base] = normal
        kinds[base] = K_NORMAL
        if cm == STICK:
            if at_switch and abs(slip) > tol_v:
                return False
            values[base + 1] = mu * normal - tangential
            kinds[base + 1] = K_CONE_POS
            values[base + 2] = mu * normal + tangential
            kinds[base + 2] = K_CONE_NEG
        else:
            sigma = 1.0 if cm > 0 else -1.0
            if at_switch and abs(slip) <= tol_v:
                _, sacc = _contact_accelerations(prm, z, sol, edge, tail)
                values[base + 1] = sigma * sacc / g
                kinds[base + 1] = K_SLIP_START
            elif at_switch and sigma * slip < 0:
                return False
            else:
                values[base + 1] = sigma * slip / v_scale
                kinds[base + 1] = K_SLIP_STOP
    return True


@njit(cache=True)
def _threshold(kind: int, opt: np.ndarray) -> float:
    if kind == K_SEPARATION or kind == K_SLIP_START:
        return opt[O_TA] / 9.81
    return opt[O_TF]


@njit(cache=True)
def consistency(prm: np.ndarray, bm: int, tm: int, z: np.ndarray, edge: bool, opt: np.ndarray) -> int:
    """1 consistent, 0 not, -1 inadmissible (switching.is_consistent)."""
    sol = np.empty(9)
    if not solve_mode(prm, bm, tm, z, edge, sol):
        return 0
    values = np.empty(6)
    kinds = np.empty(6, dtype=np.int64)
    if not conditions(prm, bm, tm, z, sol, edge, opt, True, values, kinds):
        return -1
    any_marginal = False
    for k in range(6):
        if kinds[k] == K_NONE:
            continue
        thr = _threshold(kinds[k], opt)
        if values[k] < -thr:
            return 0
        if values[k] <= thr:
            any_marginal = True
    if not any_marginal:
        return 1
    dz = np.empty(N_STATE)
    derivative(prm, z, sol, edge, dz)
    ahead = z + opt[O_TL] * dz
    sol2 = np.empty(9)
    if not solve_mode(prm, bm, tm, ahead, edge, sol2):
        return 0
    values2 = np.empty(6)
    kinds2 = np.empty(6, dtype=np.int64)
    conditions(prm, bm, tm, ahead, sol2, edge, opt, True, values2, kinds2)
    for k in range(6):
        if kinds[k] == K_NONE:
            continue
        thr = _threshold(kinds[k], opt)
        if values[k] <= thr and kinds2[k] == kinds[k] and values2[k] < values[k] - 1e-14:
            return 0
    return 1


@njit(cache=True)
def select_mode(prm: np.ndarray, z: np.ndarray, edge: bool, opt: np.ndarray) -> tuple[int, int, int, int]:
    """(body mode, tail mode, problem, consistent-mode bit mask); problem 0 ok, 1 impact, 2 none, 3 several."""
    states = (STICK, SLIDE_POS, SLIDE_NEG, OFF)
    count = 0
    admissible = 0
    mask = 0
    cb = 0
    ct = 0
    for i in range(4):
        for j in range(4):
            v = consistency(prm, states[i], states[j], z, edge, opt)
            if v < 0:
                continue
            admissible += 1
            if v == 1:
                count += 1
                mask |= 1 << (4 * i + j)
                cb = states[i]
                ct = states[j]
    if admissible == 0:
        return 0, 0, 1, 0
    if count == 1:
        return cb, ct, 0, mask
    if count == 0:
        return 0, 0, 2, 0
    return 0, 0, 3, mask


@njit(cache=True)
def event_values(
    prm: np.ndarray,
    bm: int,
    tm: int,
    z: np.ndarray,
    sol: np.ndarray,
    edge: bool,
    opt: np.ndarray,
    kink_sign: float,
    out: np.ndarray,
    kinds: np.ndarray,
) -> None:
    """The segment's event functions (terrestrial._segment_events), unshifted; ``kinds`` is work space."""
    conditions(prm, bm, tm, z, sol, edge, opt, False, out, kinds)
    out[6] = (z[2] - HALF_PI) if edge else (HALF_PI - z[2])
    out[7] = math.pi - z[2]
    out[8] = kink_sign * (z[7] - z[6])


@njit(cache=True)
def _cause_code(slot: int, bm: int, tm: int) -> int:
    """Event cause: 100 + 10 * slot + (state of the contact the slot belongs to, + 1)."""
    state = bm if slot < 3 else (tm if slot < 6 else -1)
    return 100 + 10 * slot + state + 1


@njit(cache=True)
def _mode_code(bm: int, tm: int) -> int:
    return (bm + 1) * 4 + (tm + 1)


@njit(cache=True)
def _dense(z_old: np.ndarray, h: float, q: np.ndarray, theta: float, out: np.ndarray) -> None:
    p1 = theta
    p2 = theta * theta
    p3 = p2 * theta
    p4 = p3 * theta
    for i in range(N_STATE):
        out[i] = z_old[i] + h * (q[i, 0] * p1 + q[i, 1] * p2 + q[i, 2] * p3 + q[i, 3] * p4)


@njit(cache=True)
def _update_stats(
    stats: np.ndarray, t: float, sol: np.ndarray, bm: int, tm: int, weight: float, contact_phase: bool
) -> None:
    # stats: bn_peak, bn_peak_t, bt_min, bt_max, tn_min, tn_max, tt_min, tt_max, have_tail
    bn = sol[5] / weight
    if bn > stats[0]:
        stats[0] = bn
        stats[1] = t
    bt = sol[4] / weight
    stats[2] = min(stats[2], bt)
    stats[3] = max(stats[3], bt)
    if tm != OFF and contact_phase:
        tn = sol[7] / weight
        tx = sol[6] / weight
        stats[4] = min(stats[4], tn)
        stats[5] = max(stats[5], tn)
        stats[6] = min(stats[6], tx)
        stats[7] = max(stats[7], tx)
        stats[8] = 1.0


@njit(cache=True)
def simulate_core(prm: np.ndarray, opt: np.ndarray, result: np.ndarray, events: np.ndarray) -> None:
    """One righting maneuver (terrestrial.simulate_parameters), compiled.

    ``events`` has shape (max_switches + 4, 4): time, cause slot, mode before, mode after.
    """
    paper = opt[O_FLIGHT] == 0.0
    rtol = opt[O_RTOL]
    atol = opt[O_ATOL]
    max_step = opt[O_MAXSTEP]
    max_time = opt[O_MAXTIME]
    max_switches = int(opt[O_MAXSW])
    weight = (prm[MB] + prm[MT]) * prm[GRAV]
    max_events = events.shape[0]

    z = np.zeros(N_STATE)
    h0, _, _ = support(prm, 0.0, False)
    z[1] = h0
    z[3] = -math.asin((prm[RH] + prm[HC]) / prm[LT])
    z[4] = opt[O_SLIP]
    e0 = energy(prm, z)

    for k in range(N_RESULTS):
        result[k] = 0.0
    result[R_CONTACT_END] = np.nan
    result[R_LIFTOFF] = np.nan
    result[R_ANGLE_END] = np.nan
    result[R_TIME] = np.nan
    stats = np.array([-np.inf, 0.0, np.inf, -np.inf, np.inf, -np.inf, np.inf, -np.inf, 0.0])

    t = 0.0
    edge = False
    n_events = 0
    cause = CAUSE_START
    before = BEFORE_REST
    reason = 0
    switches = 0
    righting_time = np.nan
    contact_end = np.nan
    angle_end = np.nan
    rate_end = 0.0
    steps = 0
    h = min(1e-4, max_step)
    bm = 0
    tm = 0
    sol = np.empty(9)
    k_stages = np.empty((7, N_STATE))
    zs = np.empty(N_STATE)
    z_new = np.empty(N_STATE)
    q = np.empty((N_STATE, 4))
    g_old = np.empty(N_EVENTS)
    g_new = np.empty(N_EVENTS)
    shift = np.empty(N_EVENTS)
    g_tmp = np.empty(N_EVENTS)
    z_root = np.empty(N_STATE)
    sol_new = np.empty(9)
    sol_mid = np.empty(9)
    kinds_ws = np.empty(6, dtype=np.int64)
    wa = np.empty((8, 8))
    wb_ = np.empty(8)

    while True:
        nb, nt, problem, mask = select_mode(prm, z, edge, opt)
        if problem != 0:
            after = AFTER_IMPACT if problem == 1 else (AFTER_INCONSISTENT if problem == 2 else AFTER_AMBIGUOUS)
            reason = 9 if problem == 1 else (3 if problem == 2 else 4)
            result[R_CONSISTENT_MASK] = mask
            if n_events < max_events:
                events[n_events, 0] = t
                events[n_events, 1] = cause
                events[n_events, 2] = before
                events[n_events, 3] = after
                n_events += 1
            break
        bm = nb
        tm = nt
        if n_events < max_events:
            events[n_events, 0] = t
            events[n_events, 1] = cause
            events[n_events, 2] = before
            events[n_events, 3] = _mode_code(bm, tm)
            n_events += 1
        switches += 1
        if bm == OFF and not (result[R_LIFTOFF] == result[R_LIFTOFF]):
            result[R_LIFTOFF] = t
        if paper and bm == OFF:
            contact_end = t
            angle_end = z[2]
            rate_end = z[6]
            break
        if bm == OFF and tm == OFF and not (contact_end == contact_end):
            contact_end = t
            angle_end = z[2]
        solve_mode_ws(prm, bm, tm, z, edge, sol, wa, wb_)
        if bm == STICK and tm == STICK:
            reason = 1
            break
        at_rest = True
        for i in range(4, 8):
            if abs(z[i]) > opt[O_TV]:
                at_rest = False
        if at_rest:
            scale = prm[GRAV] / prm[LT]
            if (
                abs(sol[0]) <= opt[O_TA]
                and abs(sol[1]) <= opt[O_TA]
                and abs(sol[2]) <= opt[O_TA] * scale
                and abs(sol[3]) <= opt[O_TA] * scale
            ):
                reason = 1
                break
        if switches > max_switches:
            reason = 5
            break

        # --- orient the segment's event functions
        w0 = z[7] - z[6]
        if abs(w0) > 1e-12:
            kink_sign = 1.0 if w0 > 0 else -1.0
        else:
            dq = sol[3] - sol[2]
            kink_sign = 1.0 if dq > 0 else -1.0
        event_values(prm, bm, tm, z, sol, edge, opt, kink_sign, g_old, kinds_ws)
        for i in range(N_EVENTS):
            shift[i] = min(g_old[i], 0.0)
            g_old[i] -= shift[i]
        derivative(prm, z, sol, edge, k_stages[0])
        contact_phase = not (bm == OFF and tm == OFF)
        _update_stats(stats, t, sol, bm, tm, weight, contact_phase)

        fired = -1
        t_fire = 0.0
        h = min(h, 1e-4)  # a new mode starts with a small step (its conditions start at their boundary)
        while True:
            if t >= max_time:
                break
            h = min(h, max_step, max_time - t)
            # Dormand-Prince stages
            for s in range(1, 6):
                for i in range(N_STATE):
                    acc = 0.0
                    for j in range(s):
                        acc += _A[s, j] * k_stages[j, i]
                    zs[i] = z[i] + h * acc
                solve_mode_ws(prm, bm, tm, zs, edge, sol, wa, wb_)
                derivative(prm, zs, sol, edge, k_stages[s])
            for i in range(N_STATE):
                acc = 0.0
                for j in range(6):
                    acc += _B[j] * k_stages[j, i]
                z_new[i] = z[i] + h * acc
            ok = solve_mode_ws(prm, bm, tm, z_new, edge, sol_new, wa, wb_)
            derivative(prm, z_new, sol_new, edge, k_stages[6])
            err = 0.0
            for i in range(N_STATE):
                e = 0.0
                for j in range(7):
                    e += _E[j] * k_stages[j, i]
                sc = atol + max(abs(z[i]), abs(z_new[i])) * rtol
                r = h * e / sc
                err += r * r
            err = math.sqrt(err / N_STATE)
            if not ok or not (err == err):
                err = 1e10
            if err > 1.0:
                h *= max(0.2, 0.9 * err**-0.2)
                if h < 1e-14:
                    reason = 10
                    break
                continue
            steps += 1
            # dense output coefficients q = K^T P
            for i in range(N_STATE):
                for c in range(4):
                    acc = 0.0
                    for j in range(7):
                        acc += k_stages[j, i] * _P[j, c]
                    q[i, c] = acc
            event_values(prm, bm, tm, z_new, sol_new, edge, opt, kink_sign, g_new, kinds_ws)
            earliest = 2.0
            for i in range(N_EVENTS):
                gn = g_new[i] - shift[i]
                if g_old[i] >= 0.0 and gn <= 0.0:
                    # Illinois root finding on the dense output
                    a_lo = 0.0
                    f_lo = g_old[i]
                    a_hi = 1.0
                    f_hi = gn
                    if f_lo <= 1e-9:
                        # The function started on its boundary (the mode was just entered): it may rise
                        # and come back within the step. Bracket the first crossing after it was
                        # positive by sampling, so the root at the start is not taken for it.
                        for k in range(1, 9):
                            th = k / 8.0
                            if k < 8:
                                _dense(z, h, q, th, z_root)
                                solve_mode_ws(prm, bm, tm, z_root, edge, sol_mid, wa, wb_)
                                event_values(prm, bm, tm, z_root, sol_mid, edge, opt, kink_sign, g_tmp, kinds_ws)
                                fk = g_tmp[i] - shift[i]
                            else:
                                fk = gn
                            if fk <= 0.0:
                                a_hi = th
                                f_hi = fk
                                break
                            a_lo = th
                            f_lo = fk
                    side = 0
                    th = 1.0
                    for _ in range(60):
                        if f_lo == f_hi:
                            th = a_hi
                            break
                        th = (a_lo * f_hi - a_hi * f_lo) / (f_hi - f_lo)
                        _dense(z, h, q, th, z_root)
                        solve_mode_ws(prm, bm, tm, z_root, edge, sol_mid, wa, wb_)
                        event_values(prm, bm, tm, z_root, sol_mid, edge, opt, kink_sign, g_tmp, kinds_ws)
                        fm = g_tmp[i] - shift[i]
                        if fm > 0.0:
                            a_lo = th
                            f_lo = fm
                            if side == -1:
                                f_hi *= 0.5
                            side = -1
                        elif fm < 0.0:
                            a_hi = th
                            f_hi = fm
                            if side == 1:
                                f_lo *= 0.5
                            side = 1
                        else:
                            a_hi = th
                            break
                        if (a_hi - a_lo) * h < 1e-14:
                            break
                    th = a_hi
                    if th < earliest:
                        earliest = th
                        fired = i
            if fired >= 0:
                t_fire = t + earliest * h
                _dense(z, h, q, earliest, z_root)
                # statistics inside the step up to the event
                _dense(z, h, q, 0.5 * earliest, zs)
                solve_mode_ws(prm, bm, tm, zs, edge, sol_mid, wa, wb_)
                _update_stats(stats, t + 0.5 * earliest * h, sol_mid, bm, tm, weight, contact_phase)
                solve_mode_ws(prm, bm, tm, z_root, edge, sol_mid, wa, wb_)
                _update_stats(stats, t_fire, sol_mid, bm, tm, weight, contact_phase)
                for i in range(N_STATE):
                    z[i] = z_root[i]
                t = t_fire
                break
            _dense(z, h, q, 0.5, zs)
            solve_mode_ws(prm, bm, tm, zs, edge, sol_mid, wa, wb_)
            _update_stats(stats, t + 0.5 * h, sol_mid, bm, tm, weight, contact_phase)
            _update_stats(stats, t + h, sol_new, bm, tm, weight, contact_phase)
            t = t + h
            for i in range(N_STATE):
                z[i] = z_new[i]
                k_stages[0, i] = k_stages[6, i]
            for i in range(N_EVENTS):
                g_old[i] = g_new[i] - shift[i]
            factor = 10.0 if err == 0.0 else min(10.0, max(0.2, 0.9 * err**-0.2))
            h *= factor
        if reason != 0:
            break
        if fired < 0:
            reason = 2  # timeout
            break
        before = _mode_code(bm, tm)
        if fired == 7:
            righting_time = t
            if n_events < max_events:
                events[n_events, 0] = t
                events[n_events, 1] = _cause_code(7, bm, tm)
                events[n_events, 2] = before
                events[n_events, 3] = AFTER_RIGHTED
                n_events += 1
            break
        if fired == 6:
            edge = not edge
        elif (fired == 0 and bm == OFF) or (fired == 3 and tm == OFF):
            reason = 6 if fired == 0 else 7
            if n_events < max_events:
                events[n_events, 0] = t
                events[n_events, 1] = _cause_code(fired, bm, tm)
                events[n_events, 2] = before
                events[n_events, 3] = AFTER_SHELL_TD if fired == 0 else AFTER_TAIL_TD
                n_events += 1
            break
        else:
            if abs(z[2] - HALF_PI) < 1e-12:
                edge = z[6] > 0.0
            else:
                edge = z[2] > HALF_PI
        # tag the cause with the mode it ended (for naming): encode slot + 10 * (contact state)
        cause = _cause_code(fired, bm, tm)

    if paper and reason == 0 and contact_end == contact_end and not (righting_time == righting_time):
        if angle_end >= math.pi:
            righting_time = t
        elif rate_end > 0:
            righting_time = t + (math.pi - angle_end) / rate_end
            if n_events < max_events:
                events[n_events, 0] = righting_time
                events[n_events, 1] = _cause_code(7, bm, tm)
                events[n_events, 2] = BEFORE_FLIGHT
                events[n_events, 3] = AFTER_RIGHTED
                n_events += 1
        else:
            reason = 8
    result[R_RIGHTED] = 1.0 if (reason == 0 and righting_time == righting_time) else 0.0
    result[R_TIME] = righting_time
    result[R_REASON] = reason
    result[R_CONTACT_END] = contact_end
    result[R_ANGLE_END] = angle_end
    if stats[0] == -np.inf:  # nothing was integrated: no forces were sampled
        for k in range(8):
            stats[k] = 0.0
    result[R_BN_PEAK] = stats[0]
    result[R_BN_PEAK_T] = stats[1]
    result[R_BT_MIN] = stats[2]
    result[R_BT_MAX] = stats[3]
    if stats[8] > 0:
        result[R_TN_MIN] = stats[4]
        result[R_TN_MAX] = stats[5]
        result[R_TT_MIN] = stats[6]
        result[R_TT_MAX] = stats[7]
    result[R_WORK] = z[8]
    result[R_FRICTION] = z[9] + z[10]
    result[R_DENERGY] = energy(prm, z) - e0
    result[R_SWITCHES] = switches
    result[R_FINAL_T] = righting_time if righting_time == righting_time else t
    result[R_NEVENTS] = n_events
    result[R_STEPS] = steps


@njit(cache=True)
def simulate_batch(prms: np.ndarray, opt: np.ndarray) -> np.ndarray:
    """Many maneuvers (rows of ``prms``) in one compiled call; returns (n, N_RESULTS)."""
    n = prms.shape[0]
    out = np.empty((n, N_RESULTS))
    events = np.empty((int(opt[O_MAXSW]) + 4, 4))
    for k in range(n):
        simulate_core(prms[k], opt, out[k], events)
    return out
