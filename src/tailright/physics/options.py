"""Solver options of the terrestrial maneuver (:class:`SimulationOptions`), their flat vector for the kernels,
and the checks of parameters the kernels would only report as NaN."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from tailright.physics import layout
from tailright.physics.layout import FLIGHT_MODELS, Parameters
from tailright.profiles.schema import CONTROLLER_KINDS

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
    every run on to rest or ``max_time`` and reads the outcome off the final state; ``outcome`` ends it as
    soon as any outcome is proved, a righted one included (no settle time; layout.UNTIL).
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
