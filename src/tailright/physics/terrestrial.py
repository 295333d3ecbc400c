"""Terrestrial tail-assisted self-righting: the planar stick/slip hybrid system (section II.B, II.D).

:func:`simulate_righting` runs one maneuver. The physics is written once, compiled
(:mod:`tailright.physics.kernels`: points, mass matrix, contact rows, mode solve, conditions,
events, energy); the hybrid supervisor (:mod:`tailright.physics.hybrid`) chooses the contact
mode at every switch and decides what an event means; two interchangeable integrators drive
both:

``solver="fast"`` (default)
    the compiled Dormand-Prince 5(4) loop with dense-output event location
    (:mod:`tailright.physics.integrate`), rtol 1e-9;
``solver="reference"``
    scipy ``solve_ivp`` (``method``, DOP853 by default, rtol 1e-10) over the same compiled
    right-hand side, mode selection and event functions (:mod:`tailright.physics.reference`).
    It also records trajectories (``trajectory=True`` always takes this path).

Flight models (``SimulationOptions.flight``):

``paper`` (default)
    The reading of section II.D that the paper's numbers follow: the ground contact phase ends
    when the shell leaves the ground (its normal force reaches zero), even if the tail still
    presses; body and tail then keep their angular velocities until the body reaches 180 deg.
``ballistic``
    Each contact is followed until it is lost on its own (the tail may keep pushing, pole-vault
    fashion, after the shell lifts); once both are off the robot flies ballistically. A
    touchdown before 180 deg ends the run (``shell_touchdown``/``tail_touchdown``), and so does
    180 deg. Kept as it was (its numbers are in tests and examples); the physical maneuver is the
    same model carried on through impacts, the lock and the landing.
``physical``
    The whole maneuver (issue 11): the motor (eq. 19) drives the tail until it has swung
    ``swing_angle`` relative to the body, then the tail locks (a bilateral plastic impact) and robot
    and tail move as one body; lift-off, flight, touchdowns (plastic impacts with Coulomb friction,
    :mod:`tailright.physics.impact`), landing on the legs and rocking are integrated, and the
    outcome is decided by :mod:`tailright.physics.outcome`'s rule: ``righted`` (then followed until
    at rest: ``settle_time``), ``not_righted`` (``over_rotated``, ``fell_back``, ``stalled``, ...)
    or ``timeout``. ``righting_time`` is still the first time the body reaches 180 deg.
"""

from __future__ import annotations

import dataclasses
import itertools
import math
from dataclasses import dataclass

import numpy as np

from tailright.physics import layout
from tailright.physics.layout import FLIGHT_MODELS, Parameters, parameter_vector
from tailright.physics.modes import Mode, slip_directions
from tailright.physics.results import ROLLS, Event, RightingResult, RollResult, rights_first
from tailright.profiles.schema import CONTROLLER_KINDS, Robot, Surface

SOLVERS = ("fast", "reference")
REFERENCE_METHODS = ("DOP853", "RK45", "RK23", "Radau", "BDF", "LSODA")


@dataclass(frozen=True)
class Tolerances:
    """Zero thresholds used to classify contacts at a switch (SI, forces in weights)."""

    force: float = 1e-9  # fraction of the robot's weight
    velocity: float = 1e-7  # m/s
    gap: float = 1e-8  # m
    acceleration: float = 1e-7  # m/s^2
    lookahead: float = 1e-7  # s


@dataclass(frozen=True)
class SimulationOptions:
    """Solver options.

    ``solver`` is ``fast`` (the compiled integrator) or ``reference`` (scipy ``solve_ivp``); both
    drive the same compiled physics. ``rtol``/``atol`` default per solver (fast 1e-9/1e-12,
    reference 1e-10/1e-12). ``method`` is the scipy method of the reference integrator
    (``DOP853``); the compiled integrator is always Dormand-Prince 5(4), so another ``method``
    with the fast solver is an error rather than silently ignored. A trajectory
    (``trajectory=True``) is always computed with the reference integrator.

    ``initial_slip`` is the initial horizontal velocity of the body C.o.M. (m/s, positive = +E1;
    the paper used 0.125 m/s on its high-friction surfaces). ``max_time`` bounds the simulated
    time; ``max_switches`` bounds the number of mode switches (no chattering). ``sample_step`` is
    the spacing of the trajectory samples within each segment (both ends kept: an event's time appears
    twice); ``sample_every`` instead samples the run on the grid ``k * sample_every`` (evenly spaced from
    t = 0, strictly increasing), with the event rows (each segment's ends, the state after the last jump)
    only with ``event_rows``. ``swing_angle`` (rad, physical maneuver only) is how far
    the tail swings relative to the body before it locks (the experiments' open-loop 180 deg).
    ``until`` (physical maneuver only) is where the run stops: ``decided`` ends it as soon as a
    not-righted outcome is proved (a righted robot is always followed to rest); ``rest`` integrates
    every run on to rest or ``max_time`` and reads the outcome off the final state.
    """

    flight: str = "paper"
    initial_slip: float = 0.0
    solver: str = "fast"
    rtol: float | None = None
    atol: float | None = None
    max_step: float = 2e-3
    max_time: float = 3.0
    max_switches: int = 200
    max_steps: int = 1_000_000
    sample_step: float = 2e-4
    sample_every: float | None = None
    event_rows: bool = True
    trajectory: bool = False
    tolerances: Tolerances = Tolerances()
    method: str = "DOP853"
    swing_angle: float = math.pi
    until: str = "decided"

    def __post_init__(self) -> None:
        if self.flight not in FLIGHT_MODELS:
            raise ValueError(f"flight must be one of {FLIGHT_MODELS}, got {self.flight!r}")
        if self.solver not in SOLVERS:
            raise ValueError(f"solver must be one of {SOLVERS}, got {self.solver!r}")
        if self.method not in REFERENCE_METHODS:
            raise ValueError(f"method must be one of {REFERENCE_METHODS} (scipy solve_ivp), got {self.method!r}")
        if self.sample_every is not None and not (math.isfinite(self.sample_every) and self.sample_every > 0.0):
            raise ValueError(f"sample_every must be a positive time (s), got {self.sample_every!r}")
        if self.until not in layout.UNTIL:
            raise ValueError(f"until must be one of {layout.UNTIL}, got {self.until!r}")
        if not (math.isfinite(self.swing_angle) and self.swing_angle > 0.0):
            raise ValueError(f"swing_angle must be a positive angle (rad), got {self.swing_angle!r}")
        if self.uses_fast_path and self.method != "DOP853":
            raise ValueError(
                f"method={self.method!r} selects a scipy integrator: use solver='reference' "
                "(the fast solver is always the compiled Dormand-Prince 5(4))"
            )

    @property
    def effective_rtol(self) -> float:
        """Relative tolerance actually used."""
        if self.rtol is not None:
            return self.rtol
        return 1e-9 if self.uses_fast_path else 1e-10

    @property
    def effective_atol(self) -> float:
        """Absolute tolerance actually used."""
        return self.atol if self.atol is not None else 1e-12

    @property
    def uses_fast_path(self) -> bool:
        """Whether the compiled integrator runs (it does not record trajectories)."""
        return self.solver == "fast" and not self.trajectory


_OPTION_VALUES = {
    "flight": lambda o: float(FLIGHT_MODELS.index(o.flight)),
    "initial_slip": lambda o: o.initial_slip,
    "rtol": lambda o: o.effective_rtol,
    "atol": lambda o: o.effective_atol,
    "max_step": lambda o: o.max_step,
    "max_time": lambda o: o.max_time,
    "max_switches": lambda o: float(o.max_switches),
    "tol_force": lambda o: o.tolerances.force,
    "tol_velocity": lambda o: o.tolerances.velocity,
    "tol_gap": lambda o: o.tolerances.gap,
    "tol_acceleration": lambda o: o.tolerances.acceleration,
    "tol_lookahead": lambda o: o.tolerances.lookahead,
    "swing_angle": lambda o: o.swing_angle,
    "max_steps": lambda o: float(o.max_steps),
    "until": lambda o: float(layout.UNTIL.index(o.until)),
}


def option_vector(options: SimulationOptions) -> np.ndarray:
    """The flat option vector of the kernels (order of :data:`tailright.physics.layout.OPTIONS`)."""
    return np.array([_OPTION_VALUES[name](options) for name in layout.OPTIONS], dtype=np.float64)


def event_log_rows(options: SimulationOptions) -> int:
    """Rows of an event log (:func:`tailright.physics.hybrid.log_rows`)."""
    from tailright.physics import hybrid

    return int(hybrid.log_rows(option_vector(options)))


def check_parameters(p: Parameters, options: SimulationOptions | None = None) -> None:
    """Input errors the kernels would only report as NaN: a tail that cannot reach the ground (eq. 6);
    the reflex outside the physical maneuver (it swings until the robot is upright, which only the
    physical maneuver follows)."""
    from tailright.physics.kernels import inverted_reach

    reach = inverted_reach(p.minor_radius, p.shell_offset, p.pivot_y)
    if p.tail_length <= reach:
        raise ValueError(
            f"tail length {p.tail_length} m does not reach the ground (needs > r_h + h_c + pivot_y = {reach} m)"
        )
    if options is not None and options.flight == "physical" and not (p.leg_span > 0.0 and p.leg_height > 0.0):
        raise ValueError(
            f"the physical maneuver lands on the legs: leg_span and leg_height must be positive lengths (m), got "
            f"{p.leg_span!r} and {p.leg_height!r} (Parameters.from_profiles takes them from the body profile)"
        )
    if options is not None and p.controller == CONTROLLER_KINDS.index("reflex") and options.flight != "physical":
        raise ValueError(
            "the reflex controller needs flight='physical' (it swings until the robot is upright), "
            f"got {options.flight!r}"
        )


def simulate_righting(robot: Robot, surface: Surface, options: SimulationOptions | None = None) -> RightingResult:
    """Simulate one righting maneuver of ``robot`` on ``surface`` (paper eqs. 1-20).

    Returns a :class:`RightingResult`; a failure to right is a result with a ``reason``
    (``stalled``, ``timeout``, ``inconsistent_contact``, ``ambiguous_contact``,
    ``too_many_switches``, ``shell_touchdown``, ``tail_touchdown``, ``lifted_without_rotation``,
    ``impact``, ``integration_failed``, ``too_many_steps``; under ``flight="physical"`` also ``over_rotated``,
    ``fell_back`` and ``inconsistent_impact``, with ``outcome`` set), never an exception. A tail
    that cannot reach the ground is an input error (``ValueError``).
    """
    return simulate_parameters(Parameters.from_profiles(robot, surface), options or SimulationOptions())


def mirrored(p: Parameters) -> Parameters:
    """The downhill roll as the model's own (uphill) direction: the mirror image x -> -x of robot and ground.

    The slope changes sign, the pivot's body-frame x offset too, and the rough profile is read as
    h(-x) (``terrain_mirror``: the same ground, seen from the other side). The legs are symmetric and
    the shell too, so nothing else moves. ``initial_slip`` is not mirrored: it is taken in the rolling
    robot's frame (the paper's numerical kick along its roll), so on level flat ground with a centred
    pivot the two directions are the same run.
    """
    return dataclasses.replace(p, slope=-p.slope, pivot_x=-p.pivot_x, terrain_mirror=1.0 - p.terrain_mirror)


def simulate_roll(
    robot: Robot, surface: Surface, options: SimulationOptions | None = None, roll: str = "uphill"
) -> RollResult:
    """:func:`simulate_righting` in a roll direction (:data:`~tailright.physics.results.ROLLS`)."""
    return simulate_roll_parameters(Parameters.from_profiles(robot, surface), options or SimulationOptions(), roll)


def simulate_roll_parameters(p: Parameters, options: SimulationOptions, roll: str) -> RollResult:
    """:func:`simulate_roll` on a flat parameter set: ``downhill`` runs :func:`mirrored`, ``best`` both."""
    if roll not in ROLLS:
        raise ValueError(f"roll must be one of {ROLLS}, got {roll!r}")
    if roll == "uphill":
        return RollResult(roll, "uphill", simulate_parameters(p, options))
    downhill = simulate_parameters(mirrored(p), options)
    if roll == "downhill":
        return RollResult(roll, "downhill", downhill)
    uphill = simulate_parameters(p, options)
    direction = rights_first(uphill.righted, uphill.righting_time, downhill.righted, downhill.righting_time)
    return RollResult(roll, direction, uphill if direction == "uphill" else downhill, uphill, downhill)


def simulate_parameters(p: Parameters, options: SimulationOptions) -> RightingResult:
    """:func:`simulate_righting` on a flat parameter set."""
    check_parameters(p, options)
    if options.uses_fast_path:
        return simulate_fast(p, options)
    from tailright.physics.reference import simulate_reference

    return simulate_reference(p, options)


def simulate_fast(p: Parameters, options: SimulationOptions) -> RightingResult:
    """One maneuver with the compiled integrator (:func:`tailright.physics.hybrid.simulate_core`)."""
    from tailright.physics import hybrid

    result = np.empty(len(layout.RESULTS))
    events = np.zeros((event_log_rows(options), len(layout.EVENT_LOG)))
    hybrid.simulate_core(parameter_vector(p), option_vector(options), result, events)
    return decode(options, result, events)


def simulate_many(parameters: list[Parameters], options: SimulationOptions) -> tuple[np.ndarray, np.ndarray]:
    """Many maneuvers with the compiled integrator in one call (the sweeps' batch path).

    Returns the result vectors (n, layout.RESULTS) and the event logs (n, rows, layout.EVENT_LOG);
    row k is bit-identical to :func:`simulate_fast` on ``parameters[k]``.
    """
    from tailright.physics import hybrid

    if not options.uses_fast_path:
        raise ValueError("simulate_many runs the compiled integrator: solver='fast' without a trajectory")
    for p in parameters:
        check_parameters(p, options)
    results = np.empty((len(parameters), len(layout.RESULTS)))
    events = np.zeros((len(parameters), event_log_rows(options), len(layout.EVENT_LOG)))
    hybrid.simulate_batch_with_events(layout.parameter_matrix(parameters), option_vector(options), results, events)
    return results, events


# ------------------------------------------------------------------------------ decoding

_R = {name: i for i, name in enumerate(layout.RESULTS)}
_E = {name: i for i, name in enumerate(layout.EVENT_LOG)}


def label(code: int) -> str:
    """Text of an event log's before/after code: a mode's label or a special label."""
    if code < 0:
        return layout.LABELS[-code - 1]
    return Mode(*layout.mode_states(code)).label


def cause_name(slot: int, state: int) -> str:
    """Text of an event log's cause."""
    return "start" if slot < 0 else layout.event_slot_name(slot, state)


def consistent_labels(mask: int) -> str:
    """The modes of a consistent-mode bit mask (bit = the code of the shell and tail states), as text."""
    states = [code for _, code in layout.CONTACT_STATES]
    modes = itertools.product(states, repeat=2)  # the mode selection's order (shell, tail)
    labels = [Mode(*mode).label for mode in modes if mask >> layout.mode_code(mode) & 1]
    return ", ".join(labels) or "none"


def decode_events(events: np.ndarray, n_events: int) -> list[Event]:
    """The event log as :class:`Event` objects."""
    return [
        Event(
            float(row[_E["time"]]),
            cause_name(int(row[_E["cause"]]), int(row[_E["cause_state"]])),
            label(int(row[_E["before"]])),
            label(int(row[_E["after"]])),
        )
        for row in events[:n_events]
    ]


def detail_text(reason: str | None, options: SimulationOptions, consistent_mask: int, last_mode: str) -> str:
    """The one-line explanation of a failure ``reason`` (``last_mode``: the last mode entered)."""
    if reason in ("ambiguous_contact", "inconsistent_contact"):
        return "consistent modes: " + consistent_labels(consistent_mask)
    if reason == "stalled":
        return f"the motor cannot move the robot in mode '{last_mode}'"
    if reason == "timeout":
        return f"not righted within {options.max_time:g} s"
    if reason == "too_many_switches":
        return f"more than {options.max_switches} mode switches"
    if reason == "too_many_steps":
        return f"more than {options.max_steps} integration steps (the step size collapsed?)"
    if reason in ("shell_touchdown", "tail_touchdown"):
        return f"the {reason.split('_')[0]} touched down (no impact model)"
    if reason == "lifted_without_rotation":
        return "the shell left the ground without forward body rotation; try --flight ballistic"
    if reason == "integration_failed":
        return "step size underflow"
    if reason == "over_rotated":
        return "the robot rolled on past its legs over the far shell edge"
    if reason == "fell_back":
        return "the robot fell back onto its shell"
    if reason == "inconsistent_impact":
        return "no impulses satisfy the plastic impact law with Coulomb friction"
    return ""


def integrated_modes(events: np.ndarray, n_events: int, reason: str | None) -> list[tuple[int, ...]]:
    """The modes that were integrated: every mode entered and followed by another event (or by the
    time limit or an integrator failure), as contact-state tuples."""
    after = events[:n_events, _E["after"]].astype(int).tolist()
    open_end = reason in ("timeout", "integration_failed", "too_many_steps")
    return [layout.mode_states(code) for k, code in enumerate(after) if code >= 0 and (k + 1 < n_events or open_end)]


def last_mode_label(events: np.ndarray, n_events: int) -> str:
    """The label of the last entry of the log's after column that is not ``righted``."""
    righted = -(layout.LABELS.index("righted") + 1)
    for code in events[:n_events, _E["after"]].astype(int)[::-1].tolist():
        if code != righted:
            return label(code)
    return "?"


def _nan_to_none(value: float) -> float | None:
    return None if math.isnan(value) else float(value)


def decode(options: SimulationOptions, result: np.ndarray, events: np.ndarray) -> RightingResult:
    """A :class:`RightingResult` from a result vector and an event log (either integrator's)."""
    n_events = int(result[_R["n_events"]])
    reason = layout.REASONS[int(result[_R["reason"]])]
    event_list = decode_events(events, n_events)
    body_dirs, tail_dirs = slip_directions(Mode(*m) for m in integrated_modes(events, n_events, reason))
    righted = bool(result[_R["righted"]])
    physical = options.flight == "physical"
    righting_time = _nan_to_none(result[_R["righting_time"]])
    return RightingResult(
        righted=righted,
        righting_time=righting_time if (righted or physical) else None,
        reason=None if righted else (reason or "unknown"),
        flight_model=options.flight,
        events=event_list,
        contact_end_time=_nan_to_none(result[_R["contact_end_time"]]),
        shell_liftoff_time=_nan_to_none(result[_R["shell_liftoff_time"]]),
        body_angle_at_contact_end=_nan_to_none(result[_R["body_angle_at_contact_end"]]),
        body_normal_peak=float(result[_R["body_normal_peak"]]),
        body_normal_peak_time=float(result[_R["body_normal_peak_time"]]),
        body_tangential_range=(float(result[_R["body_tangential_min"]]), float(result[_R["body_tangential_max"]])),
        tail_normal_min=float(result[_R["tail_normal_min"]]),
        tail_normal_max=float(result[_R["tail_normal_max"]]),
        tail_tangential_range=(float(result[_R["tail_tangential_min"]]), float(result[_R["tail_tangential_max"]])),
        motor_work=float(result[_R["motor_work"]]),
        friction_work=float(result[_R["friction_work"]]),
        energy_change=float(result[_R["energy_change"]]),
        body_slip_directions=body_dirs,
        tail_slip_directions=tail_dirs,
        switches=int(result[_R["switches"]]),
        final_time=float(result[_R["final_time"]]),
        detail=detail_text(reason, options, int(result[_R["consistent_mask"]]), last_mode_label(events, n_events)),
        trajectory=None,
        outcome=layout.OUTCOMES[int(result[_R["outcome"]])],
        first_180_time=_nan_to_none(result[_R["first_180_time"]]),
        turns=int(result[_R["turns"]]),
        travel=float(result[_R["travel"]]),
        decided_time=_nan_to_none(result[_R["decided_time"]]),
        settle_time=_nan_to_none(result[_R["settle_time"]]),
        lock_time=_nan_to_none(result[_R["lock_time"]]),
        impacts=int(result[_R["impacts"]]),
        impact_loss=float(result[_R["impact_loss"]]),
        lock_loss=float(result[_R["lock_loss"]]),
        attempts=int(result[_R["attempts"]]),
        battery_energy=_nan_to_none(result[_R["battery_energy"]]),
        joule_loss=_nan_to_none(result[_R["joule_loss"]]),
        drivetrain_loss=_nan_to_none(result[_R["drivetrain_loss"]]),
        peak_current=_nan_to_none(result[_R["peak_current"]]),
        min_terminal_voltage=_nan_to_none(result[_R["min_terminal_voltage"]]),
        hold_time=_nan_to_none(result[_R["hold_time"]]),
        hold_work=_nan_to_none(result[_R["hold_work"]]),
    )


__all__ = [
    "FLIGHT_MODELS",
    "Parameters",
    "SimulationOptions",
    "Tolerances",
    "decode",
    "option_vector",
    "simulate_many",
    "simulate_parameters",
    "simulate_righting",
]
