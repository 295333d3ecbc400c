"""Terrestrial tail-assisted self-righting: the planar stick/slip hybrid system (section II.B, II.D).

:func:`simulate_righting` integrates the equations of
:mod:`tailright.physics.dynamics` mode by mode. Every transition is an event
located by the integrator's root finder (scipy ``solve_ivp``, dense output):
a slip velocity reaching zero, a sticking force reaching its friction cone, a
normal force reaching zero, a contact touching down, the motor's torque-speed
kink, the body angle reaching 90 deg (shell edge pivot) and 180 deg (righted).
At each event :func:`tailright.physics.switching.select_mode` picks the unique
consistent mode or reports why there is none.

Flight models (``SimulationOptions.flight``):

``paper`` (default)
    The reading of section II.D that the paper's numbers follow: the ground
    contact phase ends when the shell leaves the ground (its normal force reaches
    zero), even if the tail still presses; body and tail then keep their angular
    velocities until the body reaches 180 deg.
``ballistic``
    Each contact is followed until it is lost on its own (the tail may keep
    pushing, pole-vault fashion, after the shell lifts); once both are off the
    robot flies ballistically (gravity on the C.o.M., motor still acting between
    tail and body, angular momentum about the C.o.M. changing only by it). A
    touchdown before 180 deg ends the run (``shell_touchdown``/``tail_touchdown``):
    there is no impact model.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tailright.physics.dynamics import (
    N_STATE,
    ModeSolution,
    Parameters,
    edge_region,
    kinematics,
    mechanical_energy,
    solve_mode,
    state_derivative,
    support,
)
from tailright.physics.geometry import HALF_PI, initial_tail_angle
from tailright.physics.modes import OFF, Mode, slip_directions
from tailright.physics.results import Event, RightingResult, Trajectory
from tailright.physics.switching import Tolerances, mode_conditions, select_mode
from tailright.profiles.schema import Robot, Surface

FLIGHT_MODELS = ("paper", "ballistic")


SOLVERS = ("fast", "reference")


@dataclass(frozen=True)
class SimulationOptions:
    """Solver options.

    ``solver`` is ``fast`` (default: the compiled twin in :mod:`tailright.physics.fast`,
    Dormand-Prince 5(4) with dense-output event location) or ``reference`` (scipy
    ``solve_ivp`` DOP853 calling the readable Python equations). ``rtol``/``atol``
    default per solver (fast 1e-9/1e-12, reference 1e-10/1e-12). A trajectory
    (``trajectory=True``) is always computed with the reference path.

    ``initial_slip`` is the initial horizontal velocity of the body C.o.M.
    (m/s, positive = +E1; the paper used 0.125 m/s on its high-friction
    surfaces). ``max_time`` bounds the simulated time; ``max_switches`` bounds the
    number of mode switches (no chattering). ``sample_step`` is the spacing of
    the statistics/trajectory samples.
    """

    flight: str = "paper"
    initial_slip: float = 0.0
    solver: str = "fast"
    rtol: float | None = None
    atol: float | None = None
    max_step: float = 2e-3
    max_time: float = 3.0
    max_switches: int = 200
    sample_step: float = 2e-4
    trajectory: bool = False
    tolerances: Tolerances = Tolerances()  # noqa: RUF009 (frozen, immutable default)
    method: str = "DOP853"

    def __post_init__(self) -> None:
        if self.flight not in FLIGHT_MODELS:
            raise ValueError(f"flight must be one of {FLIGHT_MODELS}, got {self.flight!r}")
        if self.solver not in SOLVERS:
            raise ValueError(f"solver must be one of {SOLVERS}, got {self.solver!r}")

    @property
    def effective_rtol(self) -> float:
        """Relative tolerance actually used."""
        if self.rtol is not None:
            return self.rtol
        return 1e-9 if self.solver == "fast" and not self.trajectory else 1e-10

    @property
    def effective_atol(self) -> float:
        """Absolute tolerance actually used."""
        return self.atol if self.atol is not None else 1e-12

    @property
    def uses_fast_path(self) -> bool:
        """Whether the compiled solver runs (it does not record trajectories)."""
        return self.solver == "fast" and not self.trajectory


@dataclass
class _Segment:
    t0: float
    t1: float
    mode: Mode
    edge: bool
    dense: Callable[[float], np.ndarray]


class _CachedSolver:
    """One-entry cache of a segment's mode solution and its event-condition values.

    The integrator evaluates every event function at the points it evaluates the RHS, so
    the mode's linear system and its conditions are computed once per state, not once per
    event function.
    """

    def __init__(self, p: Parameters, mode: Mode, edge: bool, tol: Tolerances):
        self.p, self.mode, self.edge, self.tol = p, mode, edge, tol
        self._key: bytes | None = None
        self._sol: ModeSolution | None = None
        self._conditions: list[float] | None = None

    def __call__(self, z: np.ndarray) -> ModeSolution:
        key = z.tobytes()
        if key != self._key:
            self._sol = solve_mode(self.p, self.mode, z, self.edge)
            self._conditions = None
            self._key = key
        assert self._sol is not None
        return self._sol

    def conditions(self, z: np.ndarray) -> list[float]:
        """The values of the mode's event conditions at ``z`` (see ``switching.mode_conditions``)."""
        sol = self(z)
        if self._conditions is None:
            conds = mode_conditions(self.p, self.mode, z, sol, self.edge, self.tol, at_switch=False) or []
            self._conditions = [c.value for c in conds]
        return self._conditions


def initial_state(p: Parameters, initial_slip: float = 0.0) -> np.ndarray:
    """(x, y, theta_b, theta_t, rates..., works) at t = 0: (0, 0, theta_t0, 0), theta_t0 from eq. (6)."""
    z = np.zeros(N_STATE)
    h, _, _ = support(p, 0.0, False)
    z[1] = h
    z[3] = initial_tail_angle(p.tail_length, p.minor_radius, p.shell_offset)
    z[4] = initial_slip
    return z


def simulate_righting(robot: Robot, surface: Surface, options: SimulationOptions | None = None) -> RightingResult:
    """Simulate one righting maneuver of ``robot`` on ``surface`` (paper eqs. 1-20).

    Returns a :class:`RightingResult`; a failure to right is a result with a
    ``reason`` (``stalled``, ``timeout``, ``inconsistent_contact``,
    ``ambiguous_contact``, ``too_many_switches``, ``shell_touchdown``,
    ``tail_touchdown``, ``fell_back``), never an exception.
    """
    return simulate_parameters(Parameters.from_profiles(robot, surface), options or SimulationOptions())


def simulate_parameters(p: Parameters, options: SimulationOptions) -> RightingResult:
    """:func:`simulate_righting` on a flat parameter set."""
    if options.uses_fast_path:
        from tailright.physics.fast_api import simulate_fast

        return simulate_fast(p, options)
    return simulate_reference(p, options)


def simulate_reference(p: Parameters, options: SimulationOptions) -> RightingResult:
    """The reference path: scipy ``solve_ivp`` over the Python equations of :mod:`dynamics`."""
    from scipy.integrate import solve_ivp  # imported here: the fast path never needs scipy.integrate

    tol = options.tolerances
    z = initial_state(p, options.initial_slip)
    t = 0.0
    edge = False
    events: list[Event] = []
    segments: list[_Segment] = []
    contact_end: float | None = None
    shell_liftoff: float | None = None
    z_contact_end: np.ndarray | None = None
    reason: str | None = None
    detail = ""
    righting_time: float | None = None
    cause = "start"
    before = "rest"
    mode: Mode | None = None
    switches = 0

    while True:
        selection = select_mode(p, z, edge, tol)
        if selection.mode is None:
            if selection.problem == "impact":
                reason = "impact"
            else:
                reason = selection.problem
                detail = "consistent modes: " + (", ".join(m.label for m in selection.consistent) or "none")
            events.append(Event(t, cause, before, reason or "?"))
            break
        mode = selection.mode
        events.append(Event(t, cause, before, mode.label))
        switches += 1
        if mode.body == OFF and shell_liftoff is None:
            shell_liftoff = t
        if options.flight == "paper" and mode.body == OFF:
            contact_end, z_contact_end = t, z.copy()
            break
        if mode.airborne and contact_end is None:
            contact_end, z_contact_end = t, z.copy()
        if mode.locked or _at_rest(p, mode, z, edge, tol):
            reason = "stalled"
            detail = f"the motor cannot move the robot in mode '{mode.label}'"
            break
        if switches > options.max_switches:
            reason = "too_many_switches"
            detail = f"more than {options.max_switches} mode switches"
            break

        seg_solver = _CachedSolver(p, mode, edge, tol)
        event_fns, names = _segment_events(p, mode, edge, z, seg_solver, tol)

        def rhs(_t: float, y: np.ndarray, _s: _CachedSolver = seg_solver, _edge: bool = edge) -> np.ndarray:
            return state_derivative(p, y, _s(y), _edge)

        sol = solve_ivp(
            rhs,
            (t, options.max_time),
            z,
            method=options.method,
            rtol=options.effective_rtol,
            atol=options.effective_atol,
            max_step=options.max_step,
            # a new mode's own conditions start on their boundary: a tiny first step lets them
            # become clearly positive before any step can bracket a later crossing
            first_step=min(1e-6, options.max_step),
            events=event_fns,
            dense_output=True,
        )
        if sol.status == -1:
            reason = "integration_failed"
            detail = sol.message
            break
        fired = [(te[0], i) for i, te in enumerate(sol.t_events) if len(te)]
        if not fired:
            segments.append(_Segment(t, float(sol.t[-1]), mode, edge, sol.sol))
            t, z = float(sol.t[-1]), sol.y[:, -1].copy()
            reason = "timeout"
            detail = f"not righted within {options.max_time:g} s"
            break
        t_event, index = min(fired)
        z = sol.y_events[index][0].copy()
        segments.append(_Segment(t, float(t_event), mode, edge, sol.sol))
        t = float(t_event)
        cause = names[index]
        before = mode.label
        if cause == "righted":
            righting_time = t
            events.append(Event(t, cause, before, "righted"))
            break
        if cause in ("body_touchdown", "tail_touchdown"):
            which = "shell" if cause.startswith("body") else "tail"
            reason = f"{which}_touchdown"
            detail = f"the {which} touched down at body angle {math.degrees(z[2]):.1f} deg (no impact model)"
            events.append(Event(t, cause, before, reason))
            break
        edge = (not edge) if cause == "body_90" else edge_region(z[2], z[6])

    if options.flight == "paper" and z_contact_end is not None and righting_time is None and reason is None:
        body_angle, body_rate = z_contact_end[2], z_contact_end[6]
        if body_angle >= math.pi:
            righting_time = t
        elif body_rate > 0:
            righting_time = float(t + (math.pi - body_angle) / body_rate)
            events.append(Event(righting_time, "righted", "flight (constant rates)", "righted"))
        else:
            reason = "lifted_without_rotation"
            detail = (
                f"the shell left the ground at {t * 1e3:.1f} ms with body rate {body_rate:.3g} rad/s; "
                "the paper's constant-rate flight never reaches 180 deg (try --flight ballistic)"
            )

    return _build_result(
        p,
        options,
        segments,
        events,
        z,
        reason,
        detail,
        righting_time,
        contact_end,
        z_contact_end,
        switches,
        shell_liftoff,
    )


def _at_rest(p: Parameters, mode: Mode, z: np.ndarray, edge: bool, tol: Tolerances) -> bool:
    """Velocities and accelerations all zero: a static equilibrium the motor cannot leave."""
    if np.max(np.abs(z[4:8])) > tol.velocity:
        return False
    sol = solve_mode(p, mode, z, edge)
    scale = p.gravity / p.tail_length
    return bool(
        np.max(np.abs(sol.qdd[[0, 1]])) <= tol.acceleration
        and np.max(np.abs(sol.qdd[[2, 3]])) <= tol.acceleration * scale
    )


def _segment_events(
    p: Parameters, mode: Mode, edge: bool, z0: np.ndarray, solver: _CachedSolver, tol: Tolerances
) -> tuple[list[Callable[[float, np.ndarray], float]], list[str]]:
    """Event functions of one segment, each oriented positive (or zero and rising) at its start."""
    sol0 = solver(z0)
    conds0 = mode_conditions(p, mode, z0, sol0, edge, tol, at_switch=False) or []
    names = [c.name for c in conds0]

    def condition(index: int) -> Callable[[np.ndarray], float]:
        return lambda y: solver.conditions(y)[index]

    raw: list[Callable[[np.ndarray], float]] = [condition(i) for i in range(len(conds0))]

    raw.append(lambda y: (y[2] - HALF_PI) if edge else (HALF_PI - y[2]))
    names.append("body_90")
    raw.append(lambda y: math.pi - y[2])
    names.append("righted")
    w0 = z0[7] - z0[6]
    if abs(w0) > 1e-12:
        sign = math.copysign(1.0, w0)
    else:
        qdd = sol0.qdd
        sign = math.copysign(1.0, qdd[3] - qdd[2]) if abs(qdd[3] - qdd[2]) > 0 else -1.0
    raw.append(lambda y, s=sign: s * (y[7] - y[6]))
    names.append("motor_kink")

    fns: list[Callable[[float, np.ndarray], float]] = []
    for f in raw:
        shift = min(f(z0), 0.0)

        def event(_t: float, y: np.ndarray, _f: Callable[[np.ndarray], float] = f, _shift: float = shift) -> float:
            return _f(y) - _shift

        event.terminal = True  # type: ignore[attr-defined]
        event.direction = -1  # type: ignore[attr-defined]
        fns.append(event)
    return fns, names


def _sample_times(t0: float, t1: float, step: float) -> np.ndarray:
    n = max(2, math.ceil((t1 - t0) / step) + 1)
    return np.linspace(t0, t1, n)


def _build_result(
    p: Parameters,
    options: SimulationOptions,
    segments: list[_Segment],
    events: list[Event],
    z_final: np.ndarray,
    reason: str | None,
    detail: str,
    righting_time: float | None,
    contact_end: float | None,
    z_contact_end: np.ndarray | None,
    switches: int,
    shell_liftoff: float | None,
) -> RightingResult:
    weight = p.weight
    rows: list[tuple[float, np.ndarray, ModeSolution, Mode, str]] = []
    body_dirs, tail_dirs = slip_directions(seg.mode for seg in segments)
    for seg in segments:
        if seg.t1 <= seg.t0:
            continue
        for tk in _sample_times(seg.t0, seg.t1, options.sample_step):
            zk = seg.dense(tk)
            rows.append(
                (
                    float(tk),
                    zk,
                    solve_mode(p, seg.mode, zk, seg.edge),
                    seg.mode,
                    "contact" if not seg.mode.airborne else "flight",
                )
            )

    body_n = np.array([r[2].body_force[1] for r in rows]) / weight if rows else np.zeros(1)
    body_t = np.array([r[2].body_force[0] for r in rows]) / weight if rows else np.zeros(1)
    tail_on = [r for r in rows if r[3].tail != OFF and r[4] == "contact"]
    tail_n = np.array([r[2].tail_force[1] for r in tail_on]) / weight if tail_on else np.zeros(1)
    tail_t = np.array([r[2].tail_force[0] for r in tail_on]) / weight if tail_on else np.zeros(1)
    times = np.array([r[0] for r in rows]) if rows else np.zeros(1)
    peak = int(np.argmax(body_n))

    z_end = z_final
    motor_work = float(z_end[8])
    friction_work = float(z_end[9] + z_end[10])
    z0 = initial_state(p, options.initial_slip)
    energy_change = mechanical_energy(p, z_end) - mechanical_energy(p, z0)

    trajectory = None
    if options.trajectory:
        trajectory = _trajectory(p, options, rows, z_contact_end, contact_end, righting_time)

    righted = righting_time is not None and reason is None
    return RightingResult(
        righted=righted,
        righting_time=righting_time if righted else None,
        reason=None if righted else (reason or "unknown"),
        flight_model=options.flight,
        events=events,
        contact_end_time=contact_end,
        shell_liftoff_time=shell_liftoff,
        body_angle_at_contact_end=None if z_contact_end is None else float(z_contact_end[2]),
        body_normal_peak=float(body_n[peak]),
        body_normal_peak_time=float(times[peak]),
        body_tangential_range=(float(body_t.min()), float(body_t.max())),
        tail_normal_min=float(tail_n.min()),
        tail_normal_max=float(tail_n.max()),
        tail_tangential_range=(float(tail_t.min()), float(tail_t.max())),
        motor_work=motor_work,
        friction_work=friction_work,
        energy_change=float(energy_change),
        body_slip_directions=body_dirs,
        tail_slip_directions=tail_dirs,
        switches=switches,
        final_time=float(righting_time if righting_time is not None else (segments[-1].t1 if segments else 0.0)),
        detail=detail,
        trajectory=trajectory,
    )


def _trajectory(
    p: Parameters,
    options: SimulationOptions,
    rows: list[tuple[float, np.ndarray, ModeSolution, Mode, str]],
    z_contact_end: np.ndarray | None,
    contact_end: float | None,
    righting_time: float | None,
) -> Trajectory:
    times = [r[0] for r in rows]
    states = [r[1] for r in rows]
    sols = [r[2] for r in rows]
    modes = [r[3].label for r in rows]
    phases = [r[4] for r in rows]
    if (
        options.flight == "paper"
        and z_contact_end is not None
        and contact_end is not None
        and righting_time is not None
    ):
        # Kinematic flight of the paper's model: constant angular velocities.
        for tk in _sample_times(contact_end, righting_time, options.sample_step)[1:]:
            zk = z_contact_end.copy()
            dt = tk - contact_end
            zk[2] += zk[6] * dt
            zk[3] += zk[7] * dt
            times.append(float(tk))
            states.append(zk)
            sols.append(ModeSolution(np.zeros(4), (0.0, 0.0), (0.0, 0.0), 0.0))
            modes.append("flight (constant rates)")
            phases.append("flight")
    arr = np.array(states) if states else np.zeros((0, N_STATE))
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
        body_force_tangential=np.array([s.body_force[0] for s in sols]),
        body_force_normal=np.array([s.body_force[1] for s in sols]),
        tail_force_tangential=np.array([s.tail_force[0] for s in sols]),
        tail_force_normal=np.array([s.tail_force[1] for s in sols]),
        motor_torque=np.array([s.torque for s in sols]),
        mode=modes,
        phase=phases,
    )


__all__ = [
    "FLIGHT_MODELS",
    "SimulationOptions",
    "initial_state",
    "kinematics",
    "simulate_parameters",
    "simulate_righting",
]
