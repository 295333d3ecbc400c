"""The reference integrator: scipy ``solve_ivp`` driving the same compiled physics.

"Reference" means the integrator only: the right-hand side, the mode selection, the event
functions and the supervisor's decisions are the compiled kernels of
:mod:`tailright.physics.kernels` and :mod:`tailright.physics.hybrid`, called from Python. The
loop is :func:`tailright.physics.hybrid.simulate_core`'s, with each continuous phase handed to
``solve_ivp`` (``SimulationOptions.method``, DOP853 by default, rtol 1e-10, dense output, every
event function terminal and oriented positive at the segment start). A new mode's own
conditions start on their boundary; scipy cannot be told to bracket the first crossing after
they became positive, so each segment starts with a 1 us step instead (the compiled integrator
brackets by sampling its first step). Force statistics are sampled where the compiled
integrator samples them: at the segment start and at every accepted step's midpoint and end.

It also records trajectories: the dense output sampled every ``sample_step``.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from tailright.physics import hybrid, kernels, layout
from tailright.physics.decode import decode, label
from tailright.physics.integrate import (
    ON_BOUNDARY,
    STATUS_EVENT,
    STATUS_FAILED,
    STATUS_STEP_LIMIT,
    STATUS_TIMEOUT,
    simultaneous_cause,
)
from tailright.physics.layout import Parameters, parameter_vector
from tailright.physics.options import SimulationOptions, event_log_rows, option_vector
from tailright.physics.results import RightingResult, Trajectory

FIRST_STEP = 1e-6
"""First step of every segment (s)."""
MIN_FIRST_STEP = 1e-13
"""Smallest first step tried when an event that starts on its boundary fires at the start (s)."""
FIRST_STEP_REDUCTION = 1e-2
"""The factor on the first step of a segment retried because an event on its boundary fired at its start."""
ROOT_XTOL = 1e-15
"""Absolute time tolerance (s) of the root of an event scipy missed inside a step."""
CALLS_PER_STEP = 13
"""Right-hand-side calls counted as one step against the option ``max_steps`` (DOP853: 12 stages and the
error estimate's; scipy does not report its steps while it runs)."""


class _StepBudget(Exception):
    """The maneuver's right-hand-side calls reached ``CALLS_PER_STEP * max_steps``."""


class _Evaluator:
    """The compiled right-hand side and event values of one mode, cached for the last state
    (solve_ivp evaluates every event function at the points it evaluates the right-hand side)."""

    def __init__(
        self, prm: np.ndarray, opt: np.ndarray, table: np.ndarray, modes: np.ndarray, hs: np.ndarray, z: np.ndarray
    ):
        self.args = (prm, table, modes)
        self.hs, self.opt = hs, opt
        # the entries solve_ivp integrates: the mechanical state, and the drive's with the electrical model
        # (the others are held at their values in ``full``)
        self.n = kernels.N_STATE if prm[kernels.P_ELECTRICAL] != 0.0 else kernels.N_STATE_MECHANICAL
        self.full = z.copy()
        self.kin = np.empty((kernels.N_CONTACTS, kernels.N_KINEMATICS))
        self.sol = np.empty(kernels.N_SOLUTION)
        self.a = np.empty((kernels.N_UNKNOWNS, kernels.N_UNKNOWNS))
        self.b = np.empty(kernels.N_UNKNOWNS)
        self.kinds = np.empty(kernels.EVENT_SLOTS_PER_CONTACT * kernels.N_CONTACTS, dtype=np.int64)
        self._key: bytes | None = None
        self.dz = np.empty(kernels.N_STATE)
        self.g = np.ones(kernels.N_EVENTS)  # a disabled contact's slots stay 1 (kernels.conditions skips them)

    def _update(self, z: np.ndarray) -> None:
        key = z.tobytes()
        if key != self._key:
            prm, table, modes = self.args
            self.full[: self.n] = z[: self.n]
            kernels.evaluate_with_events(
                prm, table, modes, self.full, self.hs, self.opt,
                self.kin, self.sol, self.a, self.b, self.dz, self.g, self.kinds,
            )  # fmt: skip
            self._key = key

    calls: list[int] | None = None
    """The maneuver's right-hand-side calls left (shared by its segments), or None: no budget."""

    def rhs(self, _t: float, z: np.ndarray) -> np.ndarray:
        if self.calls is not None:
            self.calls[0] -= 1
            if self.calls[0] < 0:
                raise _StepBudget
        self._update(z)
        return self.dz[: self.n].copy()

    def state(self, y: np.ndarray) -> np.ndarray:
        """A full state vector from solve_ivp's ``y`` (the entries it does not integrate held)."""
        out = self.full.copy()
        out[: self.n] = y[: self.n]
        return out

    def events(self, z: np.ndarray) -> np.ndarray:
        self._update(z)
        return self.g

    def solution(self, z: np.ndarray) -> np.ndarray:
        self._update(z)
        return self.sol.copy()


@dataclass
class _Segment:
    t0: float
    t1: float
    modes: np.ndarray
    evaluator: _Evaluator
    dense: Callable[[float], np.ndarray]


def _event_functions(
    evaluator: _Evaluator, z0: np.ndarray, muted: frozenset[int] = frozenset()
) -> list[Callable[..., float]]:
    """The event functions of a segment for ``solve_ivp``, each shifted to start >= 0; a ``muted`` slot is
    constant (it sits on its boundary for the whole segment: :data:`ON_BOUNDARY_FOR_GOOD`)."""
    shift = np.minimum(evaluator.events(z0), 0.0).copy()
    fns: list[Callable[..., float]] = []
    for i in range(kernels.N_EVENTS):

        def event(_t: float, y: np.ndarray, _i: int = i) -> float:
            if _i in muted:
                return 1.0
            return float(evaluator.events(y)[_i] - shift[_i])

        event.terminal = True  # type: ignore[attr-defined]
        event.direction = -1  # type: ignore[attr-defined]
        fns.append(event)
    return fns


ON_BOUNDARY_FOR_GOOD = 1e-12
"""An event function (scaled, as :data:`~tailright.physics.integrate.SIMULTANEOUS`) within this of its start
value a whole first step after a segment start is held on its boundary, not crossing it."""


def _stays_on_boundary(evaluator: _Evaluator, z0: np.ndarray, sol: Any, slot: int, t_probe: float) -> bool:
    """Whether event function ``slot`` is still on its start value (to :data:`ON_BOUNDARY_FOR_GOOD`) at
    ``t_probe``, on the dense output ``sol`` of the segment from ``z0``."""
    start = evaluator.events(z0)[slot]
    later = evaluator.events(sol.sol(t_probe))[slot]
    return bool(abs(later - start) <= ON_BOUNDARY_FOR_GOOD)


def _segment(
    prm: np.ndarray,
    opt: np.ndarray,
    table: np.ndarray,
    z: np.ndarray,
    hs: np.ndarray,
    modes: np.ndarray,
    stats: np.ndarray,
    options: SimulationOptions,
    calls: list[int] | None = None,
) -> tuple[int, int, float, _Segment | None]:
    """One continuous phase with ``solve_ivp``; ``z`` is updated in place. (status, fired, t, segment).
    ``calls``: the maneuver's right-hand-side calls left (``STATUS_STEP_LIMIT`` when they run out)."""
    z_start = z.copy()
    from scipy.integrate import solve_ivp  # the fast path never needs scipy.integrate

    t0 = float(hs[kernels.H_TIME])
    evaluator = _Evaluator(prm, opt, table, modes.copy(), hs.copy(), z)
    evaluator.calls = calls
    n = evaluator.n
    weight = kernels.robot_weight(prm)
    contact_phase = bool(np.any(modes != kernels.OFF))
    seg_modes = evaluator.args[2]
    _sample(prm, stats, t0, evaluator.solution(z[:n]), seg_modes, weight, contact_phase)
    remaining = options.max_time - t0
    if not remaining > 0.0:  # the supervisor switched at the time limit itself: nothing is left to integrate
        return STATUS_TIMEOUT, -1, t0, None
    first_step = first_used = min(FIRST_STEP, options.max_step, remaining)
    start_values = evaluator.events(z[:n]) - np.minimum(evaluator.events(z[:n]), 0.0)
    first: tuple[Any, list[tuple[float, int]]] | None = None
    muted: set[int] = set()
    while True:
        try:
            sol = solve_ivp(
                evaluator.rhs,
                (t0, options.max_time),
                z[:n].copy(),
                method=options.method,
                rtol=options.effective_rtol,
                atol=options.effective_atol,
                max_step=options.max_step,
                first_step=first_step,
                events=_event_functions(evaluator, z[:n], frozenset(muted)),
                dense_output=True,
            )
        except _StepBudget:
            return STATUS_STEP_LIMIT, -1, t0, None
        if sol.status == -1:
            return STATUS_FAILED, -1, t0, None
        fired_events = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te)]
        # an event that started on its boundary and is found at the start itself (scipy sees the sign
        # change 0 -> negative over the first step): the crossing after it was positive lies inside
        # that first step (a contact leaving and driven straight back), so retry with a smaller one.
        # If none is found there, the first step's verdict stands: over the smallest steps a function
        # that starts on zero with zero rate (a leg just lifted) moves by less than its rounding, so
        # which of several zero functions "fires" at the start would be rounding noise -- over the
        # first step the one really going negative (the body passing 180 deg) is told apart from the
        # one rising (the leg), as the compiled integrator tells them apart by sampling its first step.
        if not fired_events:
            break
        t_first, i_first = min(fired_events)
        at_start = t_first <= t0 and start_values[i_first] <= ON_BOUNDARY
        if first is None:
            first = (sol, fired_events)
        if not at_start:
            break
        if first_step <= MIN_FIRST_STEP:
            sol, fired_events = first
            if i_first not in muted and _stays_on_boundary(evaluator, z[:n], sol, i_first, t0 + first_used):
                # it fires at the start at every first step and is still on its boundary (to rounding) a whole
                # first step later: it never becomes positive, so it has no crossing after it was positive (the
                # compiled integrator's rule) -- a slip velocity held at zero by the other contacts. Firing it would
                # be a zero-progress switch the mode selection answers with the same mode, again and again.
                muted.add(i_first)
                first_step, first = first_used, None
                continue
            break
        first_step *= FIRST_STEP_REDUCTION
    if fired_events and min(fired_events)[0] >= options.max_time - ROOT_XTOL:
        # an event on the time limit itself (a reflex step due exactly then) is the time limit: the compiled
        # integrator's last step ends there, where the event function is zero up to rounding
        fired_events = []
    if fired_events:
        t_end, fired = min(fired_events)
        z[:n] = sol.y_events[fired][0]
        status = STATUS_EVENT
        missed = _double_crossing(evaluator, z_start[:n], sol, t_end)
        if missed is not None:
            t_end, fired = missed
            z[:n] = sol.sol(t_end)
        if options.flight == "physical":
            start = evaluator.events(z_start[:n]).copy()
            shift = np.minimum(start, 0.0)
            fired = int(simultaneous_cause(evaluator.events(z[:n]).copy(), start, shift, fired))
    else:
        t_end, fired = float(sol.t[-1]), -1
        z[:n] = sol.y[:, -1]
        status = STATUS_TIMEOUT
    times = [t for t in sol.t if t < t_end] + [t_end]
    peak_before = stats[kernels.ST_BODY_NORMAL_PEAK]
    samples = [t0]
    for ta, tb in itertools.pairwise(times):
        for tk in (0.5 * (ta + tb), tb):
            zk = z[:n] if tk == t_end else sol.sol(tk)
            _sample(prm, stats, tk, evaluator.solution(zk), seg_modes, weight, contact_phase)
            samples.append(tk)
    if stats[kernels.ST_BODY_NORMAL_PEAK] > peak_before and len(samples) > 2:
        _locate_peak(evaluator, sol.sol, samples, stats, weight)
    return status, fired, float(t_end), _Segment(t0, float(t_end), seg_modes, evaluator, sol.sol)


PEAK_XTOL = 1e-9
"""Time tolerance (s) of the shell normal force's peak located between its samples (:func:`_locate_peak`)."""


def _locate_peak(
    evaluator: _Evaluator, dense: Callable[[float], np.ndarray], samples: list[float], stats: np.ndarray, weight: float
) -> None:
    """The shell normal force's largest sample was found in this segment: locate the maximum itself between
    the samples on either side of it (the root of its derivative, by bounded Brent on the dense output). The
    peak is flat (its time moves by tenths of a millisecond between neighbouring samples of nearly equal
    force), so a sampled time depends on where the steps fell; the located one does not."""
    from scipy.optimize import minimize_scalar

    k = (
        samples.index(stats[kernels.ST_BODY_NORMAL_PEAK_TIME])
        if stats[kernels.ST_BODY_NORMAL_PEAK_TIME] in samples
        else -1
    )
    if k <= 0 or k >= len(samples) - 1:
        return  # at the segment's ends: a mode switch bounds the peak, the sample is the maximum there
    body = 5 + 2 * kernels.CONTACT_BODY

    def minus_normal(t: float) -> float:
        return -float(evaluator.solution(evaluator.state(dense(t)))[body]) / weight

    found = minimize_scalar(minus_normal, bounds=(samples[k - 1], samples[k + 1]), method="bounded",
                            options={"xatol": PEAK_XTOL})  # fmt: skip
    if found.success and -found.fun >= stats[kernels.ST_BODY_NORMAL_PEAK]:
        stats[kernels.ST_BODY_NORMAL_PEAK] = -found.fun
        stats[kernels.ST_BODY_NORMAL_PEAK_TIME] = float(found.x)


def _sample(
    prm: np.ndarray,
    stats: np.ndarray,
    t: float,
    solution: np.ndarray,
    modes: np.ndarray,
    weight: float,
    contact_phase: bool,
) -> None:
    """Fold one sample into the statistics, as the compiled integrator does (forces; the drive's too)."""
    kernels.sample_forces(stats, t, solution, modes, weight, contact_phase)
    if prm[kernels.P_ELECTRICAL] != 0.0:
        kernels.sample_drive(stats, solution)


WITNESS_SAMPLES = 8
"""Dense-output samples per accepted step at which every event function is checked (scipy sees an
event only as a sign change between step ends, so one that dips below zero and comes back within a
step -- a slip that reverses and recovers -- would be missed: the known solve_ivp trap)."""


WITNESS_FLOOR = 1e-9
"""A crossing between samples counts once the function had risen above this (scaled values, as
:data:`~tailright.physics.integrate.SIMULTANEOUS`): a function that starts on zero (a contact just left
with zero normal velocity) is not taken to cross on rounding noise."""


def _double_crossing(evaluator: _Evaluator, z_start: np.ndarray, sol: Any, t_end: float) -> tuple[float, int] | None:
    """The first event crossing before ``t_end`` that scipy missed inside a step, or None."""
    from scipy.optimize import brentq

    shift = np.minimum(evaluator.events(z_start), 0.0).copy()
    times = [t for t in sol.t if t < t_end] + [t_end]
    previous_t = times[0]
    previous = evaluator.events(sol.sol(previous_t)) - shift
    for ta, tb in itertools.pairwise(times):
        for tk in np.linspace(ta, tb, WITNESS_SAMPLES + 2)[1:-1]:
            values = evaluator.events(sol.sol(tk)) - shift
            crossed = [i for i in range(kernels.N_EVENTS) if previous[i] > WITNESS_FLOOR and values[i] < 0.0]
            if crossed:
                roots = []
                for i in crossed:
                    root = brentq(
                        lambda t, _i=i: float(evaluator.events(sol.sol(t))[_i] - shift[_i]), previous_t, tk,
                        xtol=ROOT_XTOL, rtol=4 * np.finfo(float).eps,
                    )  # fmt: skip
                    roots.append((root, i))
                return min(roots)
            previous_t, previous = tk, values
        previous_t, previous = tb, evaluator.events(sol.sol(tb)) - shift
    return None


def simulate_reference(p: Parameters, options: SimulationOptions) -> RightingResult:
    """One maneuver: the hybrid supervisor's loop with scipy's integrator."""
    run = hybrid.RunState(
        parameter_vector(p), option_vector(options), np.zeros((event_log_rows(options), kernels.N_EVENT_LOG))
    )
    segments: list[_Segment] = []
    calls = [CALLS_PER_STEP * options.max_steps]

    def scipy_segment(run: hybrid.RunState) -> tuple[int, int, float]:
        z_start = run.z.copy()
        status, fired, t, segment = _segment(
            run.prm, run.opt, run.table, run.z, run.hs, run.modes, run.stats, options, calls
        )
        if segment is not None:
            segments.append(segment)
        else:
            run.z[:] = z_start
        return status, fired, t

    hybrid.supervise(run, scipy_segment)
    prm, opt, table, z, hs, modes = run.prm, run.opt, run.table, run.z, run.hs, run.modes
    decoded = decode(options, run.result, run.events)
    if not options.trajectory:
        return decoded
    electrical = bool(prm[kernels.P_ELECTRICAL] != 0.0)
    end = _final_sample(prm, opt, table, z, hs, modes) if options.flight == "physical" else None
    return dataclasses.replace(decoded, trajectory=_trajectory(options, segments, z, decoded, electrical, end))


def _final_sample(
    prm: np.ndarray, opt: np.ndarray, table: np.ndarray, z: np.ndarray, hs: np.ndarray, modes: np.ndarray
) -> tuple[float, np.ndarray, np.ndarray, str, str]:
    """The physical maneuver's last state, after the supervisor's last jumps (the impact that decided or
    settled the run is applied after the last segment ends): time, state, the forces there in the contact
    mode the mode selection finds consistent at that state (the forces that hold the robot at rest; zero,
    labelled by the last mode, where it finds none), the mode's label and its phase."""
    chosen = modes.copy()
    problem, _ = kernels.select_mode(prm, table, z, hs, opt, chosen)
    kin = np.empty((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    sol = np.zeros(kernels.N_SOLUTION)
    a = np.empty((kernels.N_UNKNOWNS, kernels.N_UNKNOWNS))
    b = np.empty(kernels.N_UNKNOWNS)
    dz = np.empty(kernels.N_STATE)
    if problem != kernels.SELECTED:
        chosen = modes
    elif not kernels.evaluate(prm, table, chosen, z, hs, kin, sol, a, b, dz):
        sol[:] = 0.0
    phase = "contact" if np.any(chosen != kernels.OFF) else "flight"
    return float(hs[kernels.H_TIME]), z.copy(), sol, label(layout.mode_code(tuple(int(m) for m in chosen))), phase


def _sample_times(t0: float, t1: float, step: float) -> np.ndarray:
    n = max(2, math.ceil((t1 - t0) / step) + 1)
    return np.linspace(t0, t1, n)


def _times(options: SimulationOptions, t0: float, t1: float, *, last: bool) -> np.ndarray:
    """A segment's sample times: ``sample_step`` apart with both ends (``sample_every`` unset); else the run's
    grid ``k * sample_every`` in ``[t0, t1)`` (``[t0, t1]`` for the ``last`` segment), each grid time once,
    and the segment's ends too with ``event_rows``."""
    if options.sample_every is None:
        return _sample_times(t0, t1, options.sample_step)
    step = options.sample_every
    first, final = math.ceil(t0 / step - 1e-9), math.floor(t1 / step + 1e-9)
    grid = [k * step for k in range(first, final + 1)]
    grid = [t for t in grid if t0 - 1e-12 <= t and (t < t1 - 1e-12 or (last and t <= t1 + 1e-12))]
    if options.event_rows:
        grid = sorted({t0, *grid, t1})
    return np.array([min(max(t, t0), t1) for t in grid])


def _trajectory(
    options: SimulationOptions,
    segments: list[_Segment],
    z_end: np.ndarray,
    result: RightingResult,
    electrical: bool,
    end: tuple[float, np.ndarray, np.ndarray, str, str] | None = None,
) -> Trajectory:
    """The dense output of every segment every ``sample_step`` (both ends included, so an event's time
    appears twice: before and after its jump), then the paper's kinematic flight or ``end``: the physical
    maneuver's state after its last jump, so that the file's energies close the result's ledger. With
    ``sample_every`` the samples are the run's grid ``k * sample_every`` (strictly increasing, each from the
    dense output of the segment that holds it: no interpolation of samples), with the event rows only with
    ``event_rows``."""
    times: list[float] = []
    states: list[np.ndarray] = []
    sols: list[np.ndarray] = []
    modes: list[str] = []
    phases: list[str] = []
    references: list[float] = []
    contact_end = result.contact_end_time
    kinematic = options.flight == "paper" and contact_end is not None and result.righting_time is not None
    kept = [seg for seg in segments if seg.t1 > seg.t0]
    for number, seg in enumerate(kept):
        mode_label = label(layout.mode_code(tuple(int(m) for m in seg.modes)))
        phase = "contact" if np.any(seg.modes != kernels.OFF) else "flight"
        for tk in _times(options, seg.t0, seg.t1, last=number == len(kept) - 1 and not kinematic):
            zk = seg.evaluator.state(seg.dense(tk))
            times.append(float(tk))
            states.append(zk)
            sols.append(seg.evaluator.solution(zk))
            references.append(float(seg.evaluator.hs[kernels.H_REFERENCE]))
            modes.append(mode_label)
            phases.append(phase)
    if kinematic:
        # the paper's kinematic flight: constant angular velocities from the end of the contact phase
        assert contact_end is not None and result.righting_time is not None  # kinematic says so
        flight = _times(options, contact_end, result.righting_time, last=True)
        for tk in flight[1:] if (options.sample_every is None or options.event_rows) else flight:
            zk = np.empty_like(z_end)
            hybrid.paper_flight_state(z_end, tk - contact_end, zk)
            times.append(float(tk))
            states.append(zk)
            sols.append(np.zeros(kernels.N_SOLUTION))
            modes.append("flight (constant rates)")
            phases.append("flight")
            references.append(math.nan)
    if end is not None and times and (options.sample_every is None or options.event_rows):
        t_end, state, solution, mode_label, phase = end
        if t_end > times[-1] or not np.array_equal(state[:8], states[-1][:8]):
            times.append(t_end)
            states.append(state)
            sols.append(solution)
            references.append(references[-1])
            modes.append(mode_label)
            phases.append(phase)
    arr = np.array(states) if states else np.zeros((0, kernels.N_STATE))
    sol_arr = np.array(sols) if sols else np.zeros((0, kernels.N_SOLUTION))
    body, tail = 4 + 2 * kernels.CONTACT_BODY, 4 + 2 * kernels.CONTACT_TAIL
    leg_minus, leg_plus = 4 + 2 * kernels.CONTACT_LEG_MINUS, 4 + 2 * kernels.CONTACT_LEG_PLUS
    return Trajectory(
        time=np.array(times),
        x=arr[:, 0],
        y=arr[:, 1],
        body_angle=arr[:, 2],
        tail_angle=arr[:, 3],
        x_rate=arr[:, 4],
        y_rate=arr[:, 5],
        body_rate=arr[:, 6],
        tail_rate=arr[:, 7],
        body_force_tangential=sol_arr[:, body],
        body_force_normal=sol_arr[:, body + 1],
        tail_force_tangential=sol_arr[:, tail],
        tail_force_normal=sol_arr[:, tail + 1],
        leg_minus_force_tangential=sol_arr[:, leg_minus],
        leg_minus_force_normal=sol_arr[:, leg_minus + 1],
        leg_plus_force_tangential=sol_arr[:, leg_plus],
        leg_plus_force_normal=sol_arr[:, leg_plus + 1],
        motor_torque=sol_arr[:, kernels.S_TORQUE],
        mode=modes,
        phase=phases,
        **(_drive_columns(sol_arr, np.array(references)) if electrical else {}),
    )


def _drive_columns(sol_arr: np.ndarray, references: np.ndarray) -> dict[str, Any]:
    """The trajectory's electrical columns (the drive's voltage, currents, reference)."""
    return {
        "voltage": sol_arr[:, kernels.S_VOLTAGE],
        "current": sol_arr[:, kernels.S_CURRENT],
        "terminal_voltage": sol_arr[:, kernels.S_TERMINAL_VOLTAGE],
        "battery_current": sol_arr[:, kernels.S_BATTERY_CURRENT],
        "reference": references,
    }
