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
import math
from dataclasses import dataclass

import numpy as np

from tailright.physics import layout
from tailright.physics.decode import RESULT_INDEX, decode_runs
from tailright.physics.decode import label as label  # (tailright.physics.reference imports it from here)
from tailright.physics.layout import FLIGHT_MODELS, Parameters, parameter_vector
from tailright.physics.results import ROLLS, RightingResult, RollResult, rights_first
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

_R = RESULT_INDEX


def _nan_to_none(value: float) -> float | None:
    return None if math.isnan(value) else float(value)


def decode(options: SimulationOptions, result: np.ndarray, events: np.ndarray) -> RightingResult:
    """A :class:`RightingResult` from a result vector and an event log (either integrator's), through the
    decoder of many runs (:func:`tailright.physics.decode.decode_runs`)."""
    runs = decode_runs(options, result[np.newaxis], events[np.newaxis])
    body_dirs, tail_dirs = runs.slips[0]
    return RightingResult(
        righted=bool(runs.righted[0]),
        righting_time=_nan_to_none(runs.righting_time[0]),
        reason=runs.reasons[0],
        flight_model=options.flight,
        events=runs.events(0),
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
        detail=runs.details[0],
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
