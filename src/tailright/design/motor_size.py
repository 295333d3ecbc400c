"""Actuator selection: which tail motor rights a robot, how fast, and with what torque margin.

Pure logic, no files and no terminal: :func:`size_motors` takes a robot, its surfaces
(profiles) and a list of :class:`~tailright.profiles.schema.Motor` candidates, and returns
a :class:`MotorSizing` of :class:`MotorEvaluation` rows. ``tailright motor-size`` loads the
catalog and renders the result.

For every candidate motor
-------------------------
* **Torque margin** (section II.C, Fig. 4): the quasi-static torque the motor must hold at
  stall is computed once per surface (it depends on the motor only through its mass, and is
  computed again for a candidate that changes the body mass); the motor's
  requirement is the largest over the surfaces, and ``margin = stall torque / required
  torque``. The design target is ``margin >= safety_factor`` (default :data:`SAFETY_FACTOR`,
  1.5: the quasi-static model ignores the dynamic loads, the gearbox losses at low speed and
  the spread of the measured friction coefficients, so a bare margin of 1 is thin).
* **Outcome and righting time** (section II.D): the terrestrial solver on each
  surface, from rest (or with a per-surface initial slip, such as the paper's 12.5 cm/s on
  Table II's starred surfaces: :data:`tailright.design.paper.PAPER_INITIAL_SLIP`). By default
  the solver runs the physical maneuver (``flight="physical"``: impacts, the tail lock,
  landing), whose outcome is ``righted``, ``not_righted`` (``over_rotated``: so strong a motor
  flips the robot past its legs; ``fell_back``; ``stalled``) or ``timeout``, decided at a
  ``decided_time``. ``flight="paper"`` is the paper's rule (the maneuver ends at 180 deg), which
  reproduces the paper's ranking; under it a motor strong enough to lift the shell on the stuck
  tail fails with ``lifted_without_rotation``, an artifact of that rule that the physical
  maneuver replaces with what then happens. The worst and the mean righting time over the
  surfaces are reported only when the motor rights the robot on every one of them.
* **Peak mechanical power** ``tau_s omega_nl / 4`` (the paper's 0.57 W), the mass and the
  stall current where the catalog knows them.
* **Body mass**: the candidate replaces the robot's own motor, whose mass the body mass
  includes, so the body mass changes by the difference of the motor masses
  (``body_mass_change``; zero for the stock motor and between catalog motors, all 10 g).
* **Feasible** when the motor can hold the quasi-static requirement at all (``margin >= 1``),
  the robot rights on every surface, and the optional limits hold (``max_mass``,
  ``max_stall_current``). A feasible motor whose margin is below the safety factor is kept,
  flagged (``meets_safety_factor`` false, with a ``warning``) and ranked after every motor that
  meets it: the safety factor is a design margin, not physics, and the paper's own motor
  (29.5 mN·m) sits just below 1.5 on the rock surfaces (mu_t 1.2, beyond Fig. 4a's range)
  although the paper's robot rights on them. A limit that
  cannot be checked because the value is unknown makes the motor infeasible, with that
  reason: an unknown stall current is not taken to be small. Every failed condition is
  named in ``reason``.

Ranking: a motor is ranked by its outcome on every surface (only a motor that rights the robot
on every surface is feasible, and only feasible motors get a rank), then (``SizingOptions.rank_by``,
default) its righting time -- or first its settle time or the battery energy it draws -- then
the time its outcome is decided: feasible motors that meet the safety factor first, then those
below it; within each, by worst-case righting time, then worst-case decided time (the physical
maneuver only; the paper's rule decides nothing after 180 deg), then mass (unknown mass last),
then name; ``rank`` 1 is the best. Catalog motors and a gear-ratio family are ranked separately
(``group``), so that the family's hypothetical gearboxes do not push real products out of
the ranking; the family's rank 1 is its best ratio.

Gear-ratio families (:func:`log_spaced_ratios`): a continuous family of one motor line is
sampled logarithmically (the torque and speed scale with the ratio, so equal ratio *steps*
are equal relative changes); 40 points over 5:1 to 300:1 is a step of about 11 %.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from tailright.profiles.schema import Motor, Robot, Surface
from tailright.profiles.variants import motor_mass_change, with_component

SAFETY_FACTOR = 1.5
"""Default factor on the quasi-static required torque that a motor's stall torque must reach."""

FAMILY_POINTS = 40
"""Default number of gear ratios sampled in a family (logarithmically spaced)."""

RANK_BY: tuple[str, ...] = ("righting_time", "settle_time", "battery_energy")
"""What feasible motors are ranked by first: the worst righting time (180 deg), the worst settle time (at rest
on the legs), or the most battery energy a maneuver draws (the tail drive's electrical model)."""

DEFAULT_FLIGHT = "physical"
"""The flight rule candidates are judged with: the whole physical maneuver (``paper``: the paper's rule)."""

REASON_HELP: dict[str, str] = {
    "stalled": "stalled (too little torque)",
    "over_rotated": "over-rotated (so much torque that the robot flips past its legs into the inverted basin)",
    "fell_back": "fell back (never got past the balance angle on the shell edge)",
    "propped": "came to rest propped on a shell edge and its tail tip or a leg (neither upright nor inverted)",
    "tumbling": "still tumbling at the time limit (more than a full turn)",
    "lifted_without_rotation": "lifted off without rotating (so much torque that the stuck tail lifts the shell)",
    "shell_touchdown": "shell touched down before 180 deg",
    "tail_touchdown": "tail touched down before 180 deg",
    "timeout": "too slow (timed out)",
    "too_many_switches": "the solver gave up (too many contact-mode switches)",
    "ambiguous_contact": "undecided: several contact modes move the robot differently (the model cannot say)",
    "out_of_attempts": "not righted by any of the reflex's swings within the time budget",
}
"""Readable forms of the terrestrial solver's failure reasons."""


def _simulation_default(name: str) -> Any:
    """The default of the field ``name`` of :class:`~tailright.physics.options.SimulationOptions`, read
    when it is needed (the command line imports this module, and the physics brings numpy with it)."""
    from tailright.physics.options import SimulationOptions

    return getattr(SimulationOptions(), name)


@dataclass(frozen=True)
class SizingOptions:
    """How candidates are judged.

    ``safety_factor`` multiplies the quasi-static required torque; ``max_mass`` (kg) and
    ``max_stall_current`` (A) are optional limits; ``initial_slip`` maps a surface name to
    its initial horizontal body velocity (m/s, default 0: from rest); ``flight``,
    ``solver``, ``max_time`` (s) and ``roll`` go to the terrestrial solver (``solver`` and ``max_time``
    default to its own defaults, :class:`~tailright.physics.options.SimulationOptions`).
    """

    safety_factor: float = SAFETY_FACTOR
    max_mass: float | None = None
    max_stall_current: float | None = None
    initial_slip: Mapping[str, float] = field(default_factory=dict)
    flight: str = DEFAULT_FLIGHT
    solver: str = field(default_factory=lambda: _simulation_default("solver"))
    max_time: float = field(default_factory=lambda: _simulation_default("max_time"))
    rank_by: str = "righting_time"
    """The first ranking criterion after the safety factor (:data:`RANK_BY`)."""
    roll: str = "uphill"
    """Roll direction of every run (:data:`tailright.physics.results.ROLLS`; ``best``: per surface and motor,
    the direction that rights first)."""
    model: str = "planar"
    """``planar`` (the planar core) or ``3d`` (:func:`tailright.threed.simulate.simulate_3d`: the physical
    maneuver in 3D on MuJoCo, flat ground, the paper's torque law; ``flight`` must be ``physical``)."""

    def __post_init__(self) -> None:
        if not (math.isfinite(self.safety_factor) and self.safety_factor > 0):
            raise ValueError(f"safety_factor must be positive, got {self.safety_factor!r}")
        if self.rank_by not in RANK_BY:
            raise ValueError(f"rank_by must be one of {RANK_BY}, got {self.rank_by!r}")
        from tailright.physics.results import ROLLS

        if self.roll not in ROLLS:
            raise ValueError(f"roll must be one of {ROLLS}, got {self.roll!r}")
        if self.model not in ("planar", "3d"):
            raise ValueError(f"model must be planar or 3d, got {self.model!r}")
        if self.model == "3d" and (
            self.flight != "physical" or self.roll != "uphill" or any(self.initial_slip.values())
        ):
            raise ValueError(
                "the 3D model runs the physical maneuver uphill from rest: flight physical, no roll or slip"
            )


@dataclass(frozen=True)
class SurfaceRequirement:
    """The quasi-static torque requirement on one surface (independent of the motor; SI)."""

    surface: str
    required_torque: float
    peak_angle: float
    shell_in_cone: bool
    feasible: bool
    reason: str


@dataclass(frozen=True)
class SurfaceRun:
    """One terrestrial righting of one candidate on one surface (SI)."""

    surface: str
    righted: bool
    righting_time: float | None
    reason: str | None
    initial_slip: float
    outcome: str = ""
    """``righted``, ``not_righted`` or ``timeout`` (under the paper's rule: from ``righted`` and ``reason``)."""
    decided_time: float | None = None
    """When the physical maneuver's outcome was decided (s); ``None`` under the paper's rule."""
    settle_time: float | None = None
    """When a righted robot came to rest (s); ``None`` if it did not (or under the paper's rule)."""
    battery_energy: float | None = None
    """Energy drawn from the battery (J); ``None`` on the ideal torque law (no controller, no battery)."""

    @classmethod
    def from_result(cls, surface: str, result: Any, initial_slip: float) -> SurfaceRun:
        """The run of a :class:`~tailright.physics.results.RightingResult` on ``surface``."""
        outcome = result.outcome or (
            "righted" if result.righted else "timeout" if result.reason == "timeout" else "not_righted"
        )
        righted = outcome == "righted"
        return cls(
            surface=surface,
            righted=righted,
            righting_time=result.righting_time if righted else None,
            reason=None if righted else result.reason,
            initial_slip=initial_slip,
            outcome=outcome,
            decided_time=result.decided_time,
            settle_time=result.settle_time,
            battery_energy=getattr(result, "battery_energy", None),
        )


@dataclass(frozen=True)
class MotorEvaluation:
    """One candidate motor judged over all surfaces."""

    motor: Motor
    group: str
    required_torque: float
    required_surface: str
    safety_factor: float
    runs: tuple[SurfaceRun, ...]
    feasible: bool
    reason: str
    rank: int | None = None
    body_mass_change: float | None = 0.0
    """How much the robot's body mass changes with this motor in place of its own (kg; ``None``:
    unknown because a motor mass is unknown). See :func:`~tailright.profiles.variants.with_component`."""
    driven: Motor | None = None
    """The motor as the robot's drive runs it (a controller and battery: the battery's voltage through its
    and the driver's resistance and the current limit, :func:`~tailright.physics.motor.driven_figures`);
    ``None`` on the ideal torque law, which runs the catalog's figures."""

    @property
    def shown(self) -> Motor:
        """The motor the robot runs: :attr:`driven` with a drive, else the catalog's."""
        return self.driven if self.driven is not None else self.motor

    @property
    def margin(self) -> float:
        """Stall torque (as the drive runs the motor) over the largest quasi-static required torque."""
        return self.shown.stall_torque / self.required_torque if self.required_torque > 0 else math.inf

    @property
    def meets_safety_factor(self) -> bool:
        """``margin >= safety_factor`` on every surface."""
        return self.margin >= self.safety_factor

    @property
    def warning(self) -> str | None:
        """Why a feasible motor ranks after those that meet the safety factor."""
        if self.meets_safety_factor:
            return None
        needed = self.safety_factor * self.required_torque * 1e3
        return (
            f"margin {self.margin:.2f} < safety factor {self.safety_factor:g} on {self.required_surface} "
            f"(needs {needed:.1f} mN·m)"
        )

    @property
    def righted_everywhere(self) -> bool:
        """The robot rights on every surface."""
        return all(run.righted for run in self.runs)

    @property
    def worst_righting_time(self) -> float | None:
        """Longest righting time over the surfaces (s); ``None`` unless it rights on all of them."""
        if not self.righted_everywhere or not self.runs:
            return None
        return max(run.righting_time for run in self.runs if run.righting_time is not None)

    @property
    def mean_righting_time(self) -> float | None:
        """Mean righting time over the surfaces (s); ``None`` unless it rights on all of them."""
        if not self.righted_everywhere or not self.runs:
            return None
        return sum(run.righting_time or 0.0 for run in self.runs) / len(self.runs)

    @property
    def worst_decided_time(self) -> float | None:
        """Latest time an outcome was decided over the surfaces (s); ``None`` unless every run was decided."""
        times = [run.decided_time for run in self.runs]
        if not times or any(t is None for t in times):
            return None
        return max(t for t in times if t is not None)

    @property
    def worst_settle_time(self) -> float | None:
        """Latest settle time over the surfaces (s); ``None`` unless it rights and settles on all of them."""
        times = [run.settle_time for run in self.runs]
        if not self.righted_everywhere or not times or any(t is None for t in times):
            return None
        return max(t for t in times if t is not None)

    @property
    def worst_battery_energy(self) -> float | None:
        """Most battery energy drawn over the surfaces (J); ``None`` unless it rights and every run has one."""
        energies = [run.battery_energy for run in self.runs]
        if not self.righted_everywhere or not energies or any(e is None for e in energies):
            return None
        return max(e for e in energies if e is not None)

    @property
    def worst_surface(self) -> str | None:
        """The surface of the worst righting time."""
        if self.worst_righting_time is None:
            return None
        return max(self.runs, key=lambda run: run.righting_time or 0.0).surface

    @property
    def outcome(self) -> str:
        """``righted`` everywhere, else the commonest failure (``stalled``, ``over_rotated``, ``fell_back``,
        ``timeout``; under the paper's rule also ``lifted_without_rotation``)."""
        failures = [run.reason or "failed" for run in self.runs if not run.righted]
        if not failures:
            return "righted"
        return max(dict.fromkeys(failures), key=failures.count)

    def to_row(self, surface_columns: bool = True) -> dict[str, Any]:
        """The table row (display units in the column names)."""
        motor = self.motor
        worst, mean = self.worst_righting_time, self.mean_righting_time
        decided, settle = self.worst_decided_time, self.worst_settle_time
        shown = self.shown
        row: dict[str, Any] = {
            "rank": self.rank,
            "motor": motor.name,
            "group": self.group,
            "line": motor.line or None,
            "voltage_V": shown.voltage,
            "gear_ratio": motor.gear_ratio,
            "stall_torque_mNm": shown.stall_torque * 1e3,
            "no_load_speed_rad_s": shown.no_load_speed,
            "required_torque_mNm": self.required_torque * 1e3,
            "required_surface": self.required_surface,
            "safety_factor": self.safety_factor,
            "margin": self.margin,
            "meets_safety_factor": self.meets_safety_factor,
            "feasible": self.feasible,
            "reason": self.reason or None,
            "warning": self.warning,
            "outcome": self.outcome,
            "worst_righting_time_ms": None if worst is None else worst * 1e3,
            "worst_surface": self.worst_surface,
            "mean_righting_time_ms": None if mean is None else mean * 1e3,
            "worst_decided_time_ms": None if decided is None else decided * 1e3,
            "worst_settle_time_ms": None if settle is None else settle * 1e3,
            "worst_battery_energy_J": self.worst_battery_energy,
            "righted_surfaces": sum(run.righted for run in self.runs),
            "peak_power_W": motor.peak_power,
            "mass_g": None if motor.mass is None else motor.mass * 1e3,
            "body_mass_change_g": None if self.body_mass_change is None else self.body_mass_change * 1e3,
            "stall_current_A": motor.stall_current,
        }
        if surface_columns:
            for run in self.runs:
                time = None if run.righting_time is None else run.righting_time * 1e3
                row[surface_column(run.surface)] = time
            for run in self.runs:
                row[surface_column(run.surface, "outcome")] = run.outcome if run.righted else run.reason or run.outcome
            for run in self.runs:
                time = None if run.decided_time is None else run.decided_time * 1e3
                row[surface_column(run.surface, "decided_time_ms")] = time
        return row


@dataclass(frozen=True)
class MotorSizing:
    """The result of :func:`size_motors`: requirements, ranked catalog, and the optional family."""

    robot: str
    requirements: tuple[SurfaceRequirement, ...]
    catalog: tuple[MotorEvaluation, ...]
    family: tuple[MotorEvaluation, ...]
    family_line: str | None
    family_base: str | None
    options: SizingOptions
    body_mass: float | None = None
    """The robot's body mass m_b with its own motor (kg)."""
    motor: str = ""
    """The robot's own motor, whose mass ``body_mass`` includes."""
    motor_mass: float | None = None
    """That motor's mass (kg; ``None``: unknown)."""

    @property
    def best(self) -> MotorEvaluation | None:
        """The catalog's rank-1 motor."""
        return _best(self.catalog)

    @property
    def family_best(self) -> MotorEvaluation | None:
        """The family's best gear ratio."""
        return _best(self.family)

    @property
    def evaluations(self) -> tuple[MotorEvaluation, ...]:
        """Catalog rows, then family rows."""
        return self.catalog + self.family

    def rows(self) -> list[dict[str, Any]]:
        """Every evaluation as a table row."""
        return [evaluation.to_row() for evaluation in self.evaluations]

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``tailright motor-size --json``."""
        best, family_best = self.best, self.family_best
        return {
            "robot": self.robot,
            "body_mass_g": None if self.body_mass is None else self.body_mass * 1e3,
            "robot_motor": self.motor,
            "robot_motor_mass_g": None if self.motor_mass is None else self.motor_mass * 1e3,
            "safety_factor": self.options.safety_factor,
            "limits": {
                "max_mass_g": None if self.options.max_mass is None else self.options.max_mass * 1e3,
                "max_stall_current_A": self.options.max_stall_current,
            },
            "flight_model": self.options.flight,
            "model": self.options.model,
            "roll": self.options.roll,
            "surfaces": [
                {
                    "surface": req.surface,
                    "required_torque_mNm": req.required_torque * 1e3,
                    "peak_angle_deg": math.degrees(req.peak_angle),
                    "shell_in_cone": req.shell_in_cone,
                    "feasible": req.feasible,
                    "reason": req.reason or None,
                    "initial_slip_cm_s": self.options.initial_slip.get(req.surface, 0.0) * 100.0,
                }
                for req in self.requirements
            ],
            "best": None if best is None else best.motor.name,
            "motors": [evaluation.to_row() for evaluation in self.catalog],
            "family": None
            if self.family_line is None
            else {
                "line": self.family_line,
                "base_motor": self.family_base,
                "best_gear_ratio": None if family_best is None else family_best.motor.gear_ratio,
                "best": None if family_best is None else family_best.to_row(),
                "trend": family_trend(self.family),
                "motors": [evaluation.to_row() for evaluation in self.family],
            },
        }


def surface_column(surface: str, quantity: str = "righting_time_ms") -> str:
    """A per-surface column: ``righting_time_ms_low_pile_carpet``, ``outcome_wood``, ``decided_time_ms_tile``."""
    return f"{quantity}_" + "".join(c if c.isalnum() else "_" for c in surface)


def log_spaced_ratios(low: float, high: float, num: int = FAMILY_POINTS) -> list[float]:
    """``num`` gear ratios from ``low`` to ``high`` (both included), equally spaced in log, 4 significant digits."""
    if not (0 < low <= high and math.isfinite(high)):
        raise ValueError(f"expected 0 < low <= high, got {low!r}:{high!r}")
    if num < 1 or (num == 1 and low != high):
        raise ValueError(f"expected at least 2 ratios for a range, got {num!r}")
    if num == 1:
        return [float(f"{low:.4g}")]
    step = math.log(high / low) / (num - 1)
    return [float(f"{low * math.exp(step * i):.4g}") for i in range(num)]


def family_base(line_motors: Sequence[Motor], near_ratio: float | None) -> Motor:
    """The motor of a line to re-gear from: the one whose ratio is nearest ``near_ratio`` (in log), else the first."""
    geared = [m for m in line_motors if m.gear_ratio]
    if not geared:
        raise ValueError("the line has no motor with a gear ratio")
    if near_ratio is None or near_ratio <= 0:
        return geared[0]
    return min(geared, key=lambda m: abs(math.log(float(m.gear_ratio or 1.0) / near_ratio)))


def surface_requirements(robot: Robot, surfaces: Sequence[Surface]) -> list[SurfaceRequirement]:
    """The quasi-static required torque on each surface (:func:`~tailright.physics.quasistatic.quasi_static_torque`)."""
    from tailright.physics.quasistatic import quasi_static_torque

    requirements = []
    for surface in surfaces:
        result = quasi_static_torque(robot, surface)
        requirements.append(
            SurfaceRequirement(
                surface=surface.name,
                required_torque=result.required_torque,
                peak_angle=result.peak_angle,
                shell_in_cone=result.shell_in_cone,
                feasible=result.feasible,
                reason=result.reason,
            )
        )
    return requirements


def evaluate_motor(
    robot: Robot,
    motor: Motor,
    surfaces: Sequence[Surface],
    requirements: Sequence[SurfaceRequirement],
    options: SizingOptions,
    group: str = "catalog",
) -> MotorEvaluation:
    """Judge one motor on ``robot`` over ``surfaces`` (``requirements`` from :func:`surface_requirements`).

    The motor replaces the robot's own (:func:`~tailright.profiles.variants.with_component`): the body
    mass changes by the difference of the motor masses, and when it does the quasi-static
    requirements are computed again for the heavier or lighter robot.
    """
    from tailright.physics.api import simulate_roll
    from tailright.physics.options import SimulationOptions

    candidate = with_component(robot, "motor", motor)
    mass_change = motor_mass_change(robot, motor)
    driven = None
    if candidate.has_drive:
        from tailright.physics.motor import drive_of, driven_figures

        volts, stall, speed = driven_figures(drive_of(candidate))
        driven = dataclasses.replace(motor, voltage=volts, stall_torque=stall, no_load_speed=speed)
    if candidate.body != robot.body:
        requirements = surface_requirements(candidate, surfaces)
    runs = []
    for surface in surfaces:
        if options.model == "3d":
            runs.append(_run_3d(candidate, surface, options))
            continue
        slip = float(options.initial_slip.get(surface.name, 0.0))
        simulation = SimulationOptions(
            flight=options.flight, initial_slip=slip, solver=options.solver, max_time=options.max_time
        )
        result = simulate_roll(candidate, surface, simulation, options.roll).result
        runs.append(SurfaceRun.from_result(surface.name, result, slip))
    worst_requirement = max(requirements, key=lambda req: req.required_torque)
    evaluation = MotorEvaluation(
        motor=motor,
        group=group,
        required_torque=worst_requirement.required_torque,
        required_surface=worst_requirement.surface,
        safety_factor=options.safety_factor,
        runs=tuple(runs),
        feasible=False,
        reason="",
        body_mass_change=mass_change,
        driven=driven,
    )
    reasons = _infeasibility(evaluation, requirements, options)
    return dataclasses.replace(evaluation, feasible=not reasons, reason="; ".join(reasons))


def _run_3d(candidate: Robot, surface: Surface, options: SizingOptions) -> SurfaceRun:
    """One 3D run (:func:`tailright.threed.simulate.simulate_3d`, which refuses what it does not model)."""
    from tailright.threed.simulate import simulate_3d

    r = simulate_3d(candidate, surface, max_time=options.max_time)
    time = r.righting_time if r.righted else None
    return SurfaceRun(surface.name, r.righted, time, r.reason, 0.0, r.outcome, r.decided_time, r.settle_time)


def _infeasibility(
    evaluation: MotorEvaluation, requirements: Sequence[SurfaceRequirement], options: SizingOptions
) -> list[str]:
    """Every failed condition, in words."""
    motor, reasons = evaluation.motor, []
    for req in requirements:
        if not req.feasible:
            reasons.append(f"quasi-static on {req.surface}: {req.reason}")
    short = [req for req in requirements if evaluation.shown.stall_torque < req.required_torque]
    if short:
        worst = max(short, key=lambda req: req.required_torque)
        names = ", ".join(req.surface for req in short)
        reasons.append(
            f"stall torque {evaluation.shown.stall_torque * 1e3:.1f} mN·m below the quasi-static requirement "
            f"{worst.required_torque * 1e3:.1f} mN·m on {names}"
        )
    failures: dict[str, list[str]] = {}
    for run in evaluation.runs:
        if not run.righted:
            failures.setdefault(run.reason or "failed", []).append(run.surface)
    for reason, surfaces in failures.items():
        reasons.append(f"{REASON_HELP.get(reason, reason)} on {', '.join(surfaces)}")
    if options.max_mass is not None:
        if motor.mass is None:
            reasons.append(f"mass unknown (limit {options.max_mass * 1e3:g} g)")
        elif motor.mass > options.max_mass:
            reasons.append(f"mass {motor.mass * 1e3:g} g > {options.max_mass * 1e3:g} g")
    if options.max_stall_current is not None:
        if motor.stall_current is None:
            reasons.append(f"stall current unknown (limit {options.max_stall_current:g} A)")
        elif motor.stall_current > options.max_stall_current:
            reasons.append(f"stall current {motor.stall_current:.3g} A > {options.max_stall_current:g} A")
    return reasons


def rank(evaluations: Sequence[MotorEvaluation], by: str = "righting_time") -> list[MotorEvaluation]:
    """Feasible motors first (those meeting the safety factor before those below it), by ``by`` (:data:`RANK_BY`;
    unknown last), then worst righting time, then worst decided time, then mass (unknown last), then name,
    numbered from 1; infeasible ones after them in their given order, without a rank."""
    feasible = sorted((e for e in evaluations if e.feasible), key=lambda e: _rank_key(e, by))
    ranked = [dataclasses.replace(e, rank=i) for i, e in enumerate(feasible, start=1)]
    return ranked + [dataclasses.replace(e, rank=None) for e in evaluations if not e.feasible]


def _rank_key(evaluation: MotorEvaluation, by: str = "righting_time") -> tuple[bool, float, float, float, float, str]:
    mass, decided = evaluation.motor.mass, evaluation.worst_decided_time
    first = {
        "righting_time": evaluation.worst_righting_time,
        "settle_time": evaluation.worst_settle_time,
        "battery_energy": evaluation.worst_battery_energy,
    }[by]
    return (
        not evaluation.meets_safety_factor,
        math.inf if first is None else first,
        evaluation.worst_righting_time or math.inf,
        math.inf if decided is None else decided,  # None for every motor under the paper's rule: no effect
        math.inf if mass is None else mass,
        evaluation.motor.name,
    )


def _best(evaluations: Sequence[MotorEvaluation]) -> MotorEvaluation | None:
    return next((e for e in evaluations if e.rank == 1), None)


def size_motors(
    robot: Robot,
    surfaces: Sequence[Surface],
    motors: Sequence[Motor],
    options: SizingOptions | None = None,
    *,
    family: Sequence[Motor] = (),
    family_line: str | None = None,
    family_base_name: str | None = None,
) -> MotorSizing:
    """Evaluate and rank ``motors`` (and a gear-ratio ``family``) for ``robot`` over ``surfaces``."""
    if not surfaces:
        raise ValueError("size_motors needs at least one surface")
    options = options or SizingOptions()
    requirements = surface_requirements(robot, surfaces)
    catalog_rows = [evaluate_motor(robot, m, surfaces, requirements, options, "catalog") for m in motors]
    family_rows = [evaluate_motor(robot, m, surfaces, requirements, options, "family") for m in family]
    ranked_family = rank(family_rows, options.rank_by)
    return MotorSizing(
        robot=robot.name,
        requirements=tuple(requirements),
        catalog=tuple(rank(catalog_rows, options.rank_by)),
        family=tuple(sorted(ranked_family, key=lambda e: float(e.motor.gear_ratio or 0.0))),
        family_line=family_line if family else None,
        family_base=family_base_name if family else None,
        options=options,
        body_mass=robot.body.mass,
        motor=robot.motor.name,
        motor_mass=robot.motor.mass,
    )


def family_trend(family: Sequence[MotorEvaluation]) -> dict[str, Any]:
    """How the worst righting time of a gear-ratio family varies with the ratio.

    ``stalls_up_to``: the largest ratio at which the robot stalls on some surface (too little
    torque); ``over_rotates_from``: the smallest ratio at which the robot over-rotates on some
    surface (so much torque that it flips past its legs; the physical maneuver);
    ``lifts_from``: the smallest ratio at which the stall torque lifts the shell off on the stuck
    tail (the paper's rule only); ``fastest_gear_ratio`` and its worst-case time;
    ``slower_above_fastest``: the righting time rises again past the fastest ratio before the
    window closes (too little speed); ``window``: the ratios that right on every surface.
    """
    by_ratio = sorted(family, key=lambda e: float(e.motor.gear_ratio or 0.0))
    righted = [e for e in by_ratio if e.worst_righting_time is not None]
    stalled = [e for e in by_ratio if any(run.reason == "stalled" for run in e.runs)]
    lifted = [e for e in by_ratio if e.outcome == "lifted_without_rotation"]
    over = [e for e in by_ratio if any(run.reason == "over_rotated" for run in e.runs)]
    fastest = min(righted, key=lambda e: e.worst_righting_time or math.inf) if righted else None
    after = [e for e in righted if fastest is not None and (e.motor.gear_ratio or 0) > (fastest.motor.gear_ratio or 0)]
    return {
        "stalls_up_to": max((e.motor.gear_ratio or 0.0 for e in stalled), default=None),
        "over_rotates_from": min((e.motor.gear_ratio or 0.0 for e in over), default=None),
        "lifts_from": min((e.motor.gear_ratio or 0.0 for e in lifted), default=None),
        "window": None if not righted else [righted[0].motor.gear_ratio, righted[-1].motor.gear_ratio],
        "fastest_gear_ratio": None if fastest is None else fastest.motor.gear_ratio,
        "fastest_worst_righting_time_ms": None
        if fastest is None or fastest.worst_righting_time is None
        else fastest.worst_righting_time * 1e3,
        "slower_above_fastest": bool(after),
        "slowest_above_fastest_ms": max(((e.worst_righting_time or 0.0) * 1e3 for e in after), default=None),
    }


__all__ = [
    "DEFAULT_FLIGHT",
    "FAMILY_POINTS",
    "REASON_HELP",
    "SAFETY_FACTOR",
    "MotorEvaluation",
    "MotorSizing",
    "SizingOptions",
    "SurfaceRequirement",
    "SurfaceRun",
    "evaluate_motor",
    "family_base",
    "family_trend",
    "log_spaced_ratios",
    "rank",
    "size_motors",
    "surface_column",
    "surface_requirements",
]
