"""The models a sweep can run: one registry entry per model, one function per model.

Every model is a :class:`Model` in :data:`MODELS`. Its ``evaluate(robot, surface, options)``
takes the profiles of one point (SI dataclasses) and the model's resolved options (SI
values, see :attr:`Model.options`) and returns one row: a flat dict of JSON-compatible
values named as in the model's JSON output (``righting_time_ms``, ``required_torque_mNm``).
Adding a model is one entry here; the sweep machinery never branches on the model name.

``version`` is part of every point id (:func:`tailright.sweep.spec.point_id`): bump it when
a model's results change, so that checkpoints and committed tables made by the old model
are not mistaken for the new one's.

``evaluate_batch`` runs a list of points; today it loops over ``evaluate``. A model with a
vectorised or compiled batch path (issue 7) can supply its own ``batch`` function with the
same contract and the sweep runner picks it up unchanged.
"""

from __future__ import annotations

import json
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from tailright.errors import TailrightInputError
from tailright.profiles.schema import Robot, Surface

Row = dict[str, Any]
Evaluate = Callable[[Robot, Surface, Mapping[str, Any]], Row]
Batch = Callable[[Sequence[tuple[Robot, Surface, Mapping[str, Any]]]], list[Row]]


# --------------------------------------------------------------------------------------
# Options


@dataclass(frozen=True)
class OptionSpec:
    """One model option, settable in a spec's ``options:`` block and sweepable as ``options.<name>``.

    ``kind`` is ``quantity`` (a value with a unit of ``dimension``; ``unit`` is the
    display unit of its table column), ``number`` (a plain positive or non-negative number),
    ``integer``, ``bool`` or ``choice`` (one of ``choices``). ``excludes`` names options
    that setting this one clears (``end_mass`` and ``end_mass_fraction``).
    """

    name: str
    kind: str
    default: Any
    help: str
    dimension: str | None = None
    unit: str | None = None
    factor: float = 1.0
    choices: tuple[str, ...] = ()
    minimum: float = 0.0
    strict: bool = False
    excludes: tuple[str, ...] = ()
    hashed_at_default: bool = True
    """False for options added after the committed tables were made (``swing_angle``): a sweep's
    point ids and fingerprint leave them out while they hold their default, so those tables keep
    their ids (:meth:`Model.canonical_options`)."""

    @property
    def column(self) -> str:
        """The table column of this option when it is swept (``initial_slip_cm_s``)."""
        if self.unit is None:
            return self.name
        suffix = self.unit.replace("/", "_").replace("*", "").replace("^", "")
        return f"{self.name}_{suffix}"

    def display(self, value: Any) -> Any:
        """The value as shown in a table column (SI -> ``unit``)."""
        if self.kind == "quantity" and value is not None:
            return float(f"{value * self.factor:.12g}")
        return value

    def parse(self, value: Any, *, source: str | None, key: str) -> Any:
        """Validate and convert one spec value (units -> SI)."""
        if self.kind == "quantity":
            from tailright.units import parse_quantity

            if isinstance(value, (int, float)) and not isinstance(value, bool) and value == 0:
                return 0.0
            si = parse_quantity(value, self.dimension or "", source=source, key=key)
            return _check_range(si, self, source, key, value)
        if self.kind in ("number", "integer"):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise TailrightInputError(f"expected a plain number, got {value!r}", source=source, key=key)
            if self.kind == "integer" and not float(value).is_integer():
                raise TailrightInputError(f"expected a whole number, got {value!r}", source=source, key=key)
            number = int(value) if self.kind == "integer" else float(value)
            return _check_range(number, self, source, key, value)
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise TailrightInputError(f"expected true or false, got {value!r}", source=source, key=key)
            return value
        if self.kind == "choice":
            if value not in self.choices:
                raise TailrightInputError(
                    f"expected one of {', '.join(self.choices)}, got {value!r}", source=source, key=key
                )
            return str(value)
        raise AssertionError(self.kind)  # pragma: no cover


def _check_range(number: Any, spec: OptionSpec, source: str | None, key: str, raw: Any) -> Any:
    if not math.isfinite(number) or number < spec.minimum or (spec.strict and number == spec.minimum):
        bound = f"greater than {spec.minimum:g}" if spec.strict else f"at least {spec.minimum:g}"
        raise TailrightInputError(f"expected a value {bound}, got {raw!r}", source=source, key=key)
    return number


# --------------------------------------------------------------------------------------
# The registry entry


@dataclass(frozen=True)
class Model:
    """A sweepable model: its function, version, output columns and options."""

    name: str
    version: str
    evaluate: Evaluate
    outputs: tuple[tuple[str, str], ...]
    """``(column, type)`` in table order; types are ``bool``, ``float64``, ``int64``, ``string``."""
    options: Mapping[str, OptionSpec]
    chunk_size: int
    """Points per task: big enough to amortise dispatch, small enough to checkpoint often."""
    description: str
    option_paths: Mapping[str, str] = field(default_factory=dict)
    """Extra sweep-only axis paths that set an option (``aerial.end_mass`` -> ``end_mass``)."""
    batch: Batch | None = None
    conditional_outputs: tuple[tuple[str, str], ...] = ()
    """Columns added after :attr:`outputs` when some point's options select them (:attr:`conditional_when`):
    the physical maneuver's outputs, so tables of the paper's flight keep their exact columns."""
    conditional_when: Callable[[Mapping[str, Any]], bool] | None = None
    settings: Callable[[Mapping[str, Any]], dict[str, Any]] | None = None
    """Full solver settings for the table metadata (defaults included)."""
    point_seconds: Callable[[Mapping[str, Any]], float] | None = None
    """Rough cost of one point on one core (s) with these options: only for choosing how many
    workers a sweep is worth (``--jobs`` unset), never for results."""

    def resolve_options(self, given: Mapping[str, Any]) -> dict[str, Any]:
        """Defaults overlaid with ``given`` (already parsed)."""
        options = {name: spec.default for name, spec in self.options.items()}
        for name, value in given.items():
            options = set_option(self, options, name, value)
        return options

    def canonical_options(self, options: Mapping[str, Any]) -> dict[str, Any]:
        """``options`` as point ids and fingerprints hash them: without the options that are not
        hashed at their default (:attr:`OptionSpec.hashed_at_default`) while they hold it."""
        return {
            name: value
            for name, value in options.items()
            if name not in self.options or self.options[name].hashed_at_default or value != self.options[name].default
        }

    def table_outputs(self, option_sets: Iterable[Mapping[str, Any]]) -> tuple[tuple[str, str], ...]:
        """The output columns of a table whose points take these (resolved) option sets: :attr:`outputs`,
        then :attr:`conditional_outputs` if any set selects them."""
        if self.conditional_when is not None and any(self.conditional_when(o) for o in option_sets):
            return self.outputs + self.conditional_outputs
        return self.outputs

    def evaluate_batch(self, points: Sequence[tuple[Robot, Surface, Mapping[str, Any]]]) -> list[Row]:
        """Rows for many points (the model's own batch path when it has one)."""
        if self.batch is not None:
            return self.batch(points)
        return [self.evaluate(robot, surface, options) for robot, surface, options in points]

    def work_seconds(self, options: Mapping[str, Any], points: int) -> float:
        """Rough single-core time for ``points`` points (:attr:`point_seconds`; 1 ms each if unset)."""
        return points * (self.point_seconds(options) if self.point_seconds is not None else 1e-3)

    def solver_settings(self, options: Mapping[str, Any]) -> dict[str, Any]:
        """What the table metadata records as solver settings."""
        return self.settings(options) if self.settings is not None else dict(options)


def set_option(model: Model, options: Mapping[str, Any], name: str, value: Any) -> dict[str, Any]:
    """``options`` with ``name`` set to ``value``, clearing the options it excludes."""
    result = dict(options)
    for other in model.options[name].excludes:
        result[other] = None
    result[name] = value
    return result


# --------------------------------------------------------------------------------------
# terrestrial


_TERRESTRIAL_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("righted", "bool"),
    ("righting_time_ms", "float64"),
    ("reason", "string"),
    ("detail", "string"),
    ("flight_model", "string"),
    ("contact_end_ms", "float64"),
    ("shell_liftoff_ms", "float64"),
    ("body_angle_at_contact_end_deg", "float64"),
    ("body_normal_peak", "float64"),
    ("body_normal_peak_ms", "float64"),
    ("body_tangential_min", "float64"),
    ("body_tangential_max", "float64"),
    ("tail_normal_min", "float64"),
    ("tail_normal_max", "float64"),
    ("tail_tangential_min", "float64"),
    ("tail_tangential_max", "float64"),
    ("motor_work_J", "float64"),
    ("friction_work_J", "float64"),
    ("energy_change_J", "float64"),
    ("energy_residual_J", "float64"),
    ("body_slip_directions", "string"),
    ("tail_slip_directions", "string"),
    ("switches", "int64"),
    ("final_time_ms", "float64"),
    ("events", "string"),
)

_PHYSICAL_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("outcome", "string"),
    ("decided_time_ms", "float64"),
    ("settle_time_ms", "float64"),
    ("lock_time_ms", "float64"),
    ("impacts", "int64"),
    ("impact_loss_J", "float64"),
    ("lock_loss_J", "float64"),
    ("attempts", "int64"),
    ("hold_time_ms", "float64"),
    ("hold_work_J", "float64"),
    ("battery_energy_J", "float64"),
    ("joule_loss_J", "float64"),
    ("gearbox_loss_J", "float64"),
    ("electrical_residual_J", "float64"),
    ("peak_current_A", "float64"),
    ("min_terminal_voltage_V", "float64"),
)
"""The physical maneuver's outputs (``RightingResult.to_dict``'s extra keys under ``flight: physical``), the
tail drive's last (issue 12; null on the ideal torque law)."""


def _is_physical(options: Mapping[str, Any]) -> bool:
    return options.get("flight") == "physical"


def _simulation_options(options: Mapping[str, Any]) -> Any:
    from tailright.physics.terrestrial import SimulationOptions

    return SimulationOptions(
        flight=options["flight"],
        initial_slip=options["initial_slip"],
        solver=options["solver"],
        rtol=options["rtol"],
        atol=options["atol"],
        max_step=options["max_step"],
        max_time=options["max_time"],
        max_switches=options["max_switches"],
        swing_angle=options["swing_angle"],
    )


def terrestrial(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """One terrestrial righting simulation (:func:`tailright.physics.terrestrial.simulate_righting`).

    The row is ``RightingResult.to_dict()`` (the JSON of ``tailright simulate --json``) with
    the slip-direction lists as text (``"+1,-1"``) and the events as a JSON string.
    """
    from tailright.physics.terrestrial import simulate_righting

    return _terrestrial_row(simulate_righting(robot, surface, _simulation_options(options)))


def _terrestrial_row(result: Any) -> Row:
    data = result.to_dict()
    for key in ("body_slip_directions", "tail_slip_directions"):
        data[key] = ",".join(f"{int(d):+d}" for d in data[key])
    data["events"] = json.dumps(data["events"], separators=(",", ":"))
    return data


def terrestrial_batch(points: Sequence[tuple[Robot, Surface, Mapping[str, Any]]]) -> list[Row]:
    """Many terrestrial points: the same rows as :func:`terrestrial`.

    Points whose options select the compiled integrator run through its batch path
    (:func:`tailright.physics.terrestrial.simulate_many`: one compiled call per distinct option
    set, rows built straight from the result vectors and event logs); the others one by one.
    """
    from tailright.physics.layout import Parameters
    from tailright.physics.terrestrial import simulate_righting

    groups: dict[tuple[tuple[str, Any], ...], list[int]] = {}
    for k, (_, _, options) in enumerate(points):
        groups.setdefault(tuple(sorted(options.items())), []).append(k)
    rows: list[Row | None] = [None] * len(points)
    for indices in groups.values():
        simulation = _simulation_options(points[indices[0]][2])
        if simulation.uses_fast_path:
            parameters = [Parameters.from_profiles(points[k][0], points[k][1]) for k in indices]
            for k, row in zip(indices, _compiled_rows(parameters, simulation), strict=True):
                rows[k] = row
        else:
            for k in indices:
                rows[k] = _terrestrial_row(simulate_righting(points[k][0], points[k][1], simulation))
    return [row for row in rows if row is not None]


def _compiled_rows(parameters: list[Any], simulation: Any) -> list[Row]:
    """Table rows (:func:`_terrestrial_row`'s) from one compiled batch, without per-point result objects."""
    import numpy as np

    from tailright.physics import layout
    from tailright.physics import terrestrial as tr
    from tailright.physics.modes import Mode, slip_directions

    results, logs = tr.simulate_many(parameters, simulation)
    col = {name: i for i, name in enumerate(layout.RESULTS)}
    ev = {name: i for i, name in enumerate(layout.EVENT_LOG)}

    def column(name: str, scale: float = 1.0) -> list[Any]:
        values = results[:, col[name]] * scale
        return [None if not math.isfinite(v) else v for v in values.tolist()]

    righted = (results[:, col["righted"]] != 0).tolist()
    physical = simulation.flight == "physical"
    righting_ms = column("righting_time", 1e3)
    reasons = [layout.REASONS[int(code)] for code in results[:, col["reason"]].tolist()]
    contact_end = column("contact_end_time", 1e3)
    liftoff = column("shell_liftoff_time", 1e3)
    angle = [None if math.isnan(v) else math.degrees(v) for v in results[:, col["body_angle_at_contact_end"]].tolist()]
    plain = {
        key: results[:, col[name]].tolist()
        for key, name in (
            ("body_normal_peak", "body_normal_peak"),
            ("body_tangential_min", "body_tangential_min"),
            ("body_tangential_max", "body_tangential_max"),
            ("tail_normal_min", "tail_normal_min"),
            ("tail_normal_max", "tail_normal_max"),
            ("tail_tangential_min", "tail_tangential_min"),
            ("tail_tangential_max", "tail_tangential_max"),
            ("motor_work_J", "motor_work"),
            ("friction_work_J", "friction_work"),
            ("energy_change_J", "energy_change"),
        )
    }
    peak_ms = (results[:, col["body_normal_peak_time"]] * 1e3).tolist()
    final_ms = (results[:, col["final_time"]] * 1e3).tolist()
    switches = results[:, col["switches"]].astype(np.int64).tolist()
    n_events = results[:, col["n_events"]].astype(np.int64).tolist()
    masks = results[:, col["consistent_mask"]].astype(np.int64).tolist()

    impact_loss = results[:, col["impact_loss"]].tolist()
    lock_loss = results[:, col["lock_loss"]].tolist()
    losses = [a + b for a, b in zip(impact_loss, lock_loss, strict=True)] if physical else [0.0] * len(impact_loss)
    extra: dict[str, list[Any]] = {}
    if physical:
        extra = {
            "outcome": [layout.OUTCOMES[int(code)] for code in results[:, col["outcome"]].tolist()],
            "decided_time_ms": column("decided_time", 1e3),
            "settle_time_ms": column("settle_time", 1e3),
            "lock_time_ms": column("lock_time", 1e3),
            "impacts": results[:, col["impacts"]].astype(np.int64).tolist(),
            "impact_loss_J": impact_loss,
            "lock_loss_J": lock_loss,
            **_drive_columns(results, col, column),
        }

    entry_cache: dict[tuple[int, int, int, int], str] = {}
    slip_cache: dict[tuple[tuple[int, ...], ...], tuple[str, str]] = {}

    def entry(cause: int, state: int, before: int, after: int) -> str:
        key = (cause, state, before, after)
        text = entry_cache.get(key)
        if text is None:
            names = {"cause": tr.cause_name(cause, state), "before": tr.label(before), "after": tr.label(after)}
            text = entry_cache[key] = json.dumps(names, separators=(",", ":"))[1:]
        return text

    rows: list[Row] = []
    for k in range(len(parameters)):
        reason = reasons[k]
        log = logs[k, : n_events[k]]
        codes = log[:, [ev["cause"], ev["cause_state"], ev["before"], ev["after"]]].astype(np.int64).tolist()
        times = (log[:, ev["time"]] * 1e3).tolist()
        events = "[" + ",".join(f'{{"t_ms":{t!r},' + entry(*c) for t, c in zip(times, codes, strict=True)) + "]"
        modes = tuple(tr.integrated_modes(log, n_events[k], reason))
        slips = slip_cache.get(modes)
        if slips is None:
            body, tail = slip_directions(Mode(*m) for m in modes)
            slips = slip_cache[modes] = (",".join(f"{d:+d}" for d in body), ",".join(f"{d:+d}" for d in tail))
        ok = righted[k]
        detail = tr.detail_text(reason, simulation, masks[k], tr.last_mode_label(log, n_events[k]))
        motor, friction, change = plain["motor_work_J"][k], plain["friction_work_J"][k], plain["energy_change_J"][k]
        row: Row = {
            "righted": ok,
            "righting_time_ms": righting_ms[k] if (ok or physical) else None,
            "reason": None if ok else (reason or "unknown"),
            "detail": detail or None,
            "flight_model": simulation.flight,
            "contact_end_ms": contact_end[k],
            "shell_liftoff_ms": liftoff[k],
            "body_angle_at_contact_end_deg": angle[k],
            "body_normal_peak": plain["body_normal_peak"][k],
            "body_normal_peak_ms": peak_ms[k],
        }
        for key in ("body_tangential_min", "body_tangential_max", "tail_normal_min", "tail_normal_max",
                    "tail_tangential_min", "tail_tangential_max"):  # fmt: skip
            row[key] = plain[key][k]
        row.update(
            motor_work_J=motor,
            friction_work_J=friction,
            energy_change_J=change,
            energy_residual_J=motor - friction - losses[k] - change,
            body_slip_directions=slips[0],
            tail_slip_directions=slips[1],
            switches=switches[k],
            final_time_ms=final_ms[k],
            events=events,
        )
        if physical:
            row.update({key: extra[key][k] for key, _ in _PHYSICAL_OUTPUTS})
        rows.append(row)
    return rows


def _drive_columns(results: Any, col: Mapping[str, int], column: Callable[..., list[Any]]) -> dict[str, list[Any]]:
    """The tail drive's columns of a compiled batch (``RightingResult.to_dict``'s keys)."""
    battery, joule, drivetrain = column("battery_energy"), column("joule_loss"), column("drivetrain_loss")
    motor = results[:, col["motor_work"]].tolist()
    residual = [
        None if b is None else b - j - d - m for b, j, d, m in zip(battery, joule, drivetrain, motor, strict=True)
    ]
    return {
        "attempts": results[:, col["attempts"]].astype("int64").tolist(),
        "hold_time_ms": column("hold_time", 1e3),
        "hold_work_J": column("hold_work"),
        "battery_energy_J": battery,
        "joule_loss_J": joule,
        "gearbox_loss_J": drivetrain,
        "electrical_residual_J": residual,
        "peak_current_A": column("peak_current"),
        "min_terminal_voltage_V": column("min_terminal_voltage"),
    }


def _terrestrial_point_seconds(options: Mapping[str, Any]) -> float:
    """Measured in sweeps of the paper's grids: ~0.5 ms with the compiled solver, ~0.1 s with the reference."""
    return 0.1 if options.get("solver") == "reference" else 5e-4


def _terrestrial_settings(options: Mapping[str, Any]) -> dict[str, Any]:
    import dataclasses

    simulation = _simulation_options(options)
    settings = dataclasses.asdict(simulation)
    settings["effective_rtol"] = simulation.effective_rtol
    settings["effective_atol"] = simulation.effective_atol
    settings["model"] = "tailright.physics.terrestrial.simulate_righting"
    return settings


# --------------------------------------------------------------------------------------
# quasi-static


_QUASI_STATIC_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("feasible", "bool"),
    ("reason", "string"),
    ("required_torque_mNm", "float64"),
    ("peak_angle_deg", "float64"),
    ("critical_angle_deg", "float64"),
    ("shell_in_cone", "bool"),
    ("cone_exit_angle_deg", "float64"),
    ("tail_reaches", "bool"),
    ("reach_angle_deg", "float64"),
)


def _deg(value: float | None) -> float | None:
    return None if value is None else math.degrees(value)


def _quasi_static_point_seconds(options: Mapping[str, Any]) -> float:
    """~2,000 evaluations per second at the default 721 angles, proportional to the angle count."""
    return 5e-4 * (options.get("num_angles") or 721) / 721


def quasi_static(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """Quasi-static torque requirement (:func:`tailright.physics.quasistatic.quasi_static_torque`)."""
    from tailright.physics.quasistatic import quasi_static_torque

    result = quasi_static_torque(robot, surface, num_angles=options["num_angles"])
    return {
        "feasible": result.feasible,
        "reason": result.reason or None,
        "required_torque_mNm": result.required_torque * 1e3,
        "peak_angle_deg": math.degrees(result.peak_angle),
        "critical_angle_deg": math.degrees(result.critical_angle),
        "shell_in_cone": result.shell_in_cone,
        "cone_exit_angle_deg": _deg(result.cone_exit_angle),
        "tail_reaches": result.tail_reaches,
        "reach_angle_deg": _deg(result.reach_angle),
    }


# --------------------------------------------------------------------------------------
# aerial


_AERIAL_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("righted", "bool"),
    ("righting_time_ms", "float64"),
    ("reason", "string"),
    ("tail_revolutions", "float64"),
    ("needs_multiple_revolutions", "bool"),
    ("end_mass_g", "float64"),
    ("end_mass_fraction", "float64"),
    ("tail_inertia_gcm2", "float64"),
    ("time_constant_ms", "float64"),
)


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


def _aerial_point_seconds(options: Mapping[str, Any]) -> float:
    """A closed form: ~60,000 points per second in a sweep."""
    return 2e-5


def aerial(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """Aerial righting with an inertial end mass (:func:`tailright.physics.aerial.aerial_righting`).

    The end mass is ``options["end_mass"]`` (kg) or ``options["end_mass_fraction"]`` of the
    robot's total mass (:func:`tailright.physics.aerial.robot_mass`); ``surface`` is unused.
    """
    from tailright.physics.aerial import aerial_righting, end_mass_fraction, end_mass_from_fraction

    if options.get("end_mass") is not None:
        end_mass = float(options["end_mass"])
    elif options.get("end_mass_fraction") is not None:
        end_mass = end_mass_from_fraction(robot, float(options["end_mass_fraction"]))
    else:
        raise TailrightInputError(
            "the aerial model needs a tail end mass: set options.end_mass or options.end_mass_fraction, "
            "or sweep aerial.end_mass / aerial.end_mass_fraction",
            key="options",
        )
    result = aerial_righting(robot, end_mass, include_tail_rod=bool(options["include_tail_rod"]))
    return {
        "righted": result.righted,
        "righting_time_ms": _finite(result.righting_time * 1e3),
        "reason": result.reason or None,
        "tail_revolutions": _finite(result.tail_revolutions),
        "needs_multiple_revolutions": result.needs_multiple_revolutions,
        "end_mass_g": end_mass * 1e3,
        "end_mass_fraction": end_mass_fraction(robot, end_mass),
        "tail_inertia_gcm2": result.tail_inertia * 1e7,
        "time_constant_ms": result.time_constant * 1e3,
    }


# --------------------------------------------------------------------------------------
# Registry

MODELS: dict[str, Model] = {
    "terrestrial": Model(
        name="terrestrial",
        version="terrestrial-1",
        evaluate=terrestrial,
        outputs=_TERRESTRIAL_OUTPUTS,
        options={
            "flight": OptionSpec(
                "flight", "choice", "paper",
                "flight model: paper, ballistic, or physical (impacts, tail lock, landing, outcome)",
                choices=("paper", "ballistic", "physical"),
            ),
            "initial_slip": OptionSpec(
                "initial_slip",
                "quantity",
                0.0,
                "initial horizontal body velocity (the paper: 12.5 cm/s on carpet and rocks)",
                dimension="velocity",
                unit="cm/s",
                factor=100.0,
                minimum=-math.inf,
            ),
            "solver": OptionSpec(
                "solver", "choice", "fast", "fast (compiled) or reference (scipy)", choices=("fast", "reference")
            ),
            "rtol": OptionSpec(
                "rtol", "number", None, "integrator relative tolerance [default: the solver's]", strict=True
            ),
            "atol": OptionSpec(
                "atol", "number", None, "integrator absolute tolerance [default: the solver's]", strict=True
            ),
            "max_step": OptionSpec(
                "max_step", "quantity", 2e-3, "largest integrator step", dimension="time", unit="ms", factor=1e3,
                strict=True,
            ),
            "max_time": OptionSpec(
                "max_time", "quantity", 3.0, "give up after this long", dimension="time", unit="s", strict=True
            ),
            "max_switches": OptionSpec("max_switches", "integer", 200, "most mode switches", minimum=1),
            "swing_angle": OptionSpec(
                "swing_angle", "quantity", math.pi,
                "tail swing relative to the body before it locks (physical flight only; the experiments' 180 deg)",
                dimension="angle", unit="deg", factor=180.0 / math.pi, hashed_at_default=False,
            ),
        },
        chunk_size=250,
        point_seconds=_terrestrial_point_seconds,
        description="terrestrial righting simulation (stick/slip hybrid model, eqs. 1-20)",
        settings=_terrestrial_settings,
        batch=terrestrial_batch,
        conditional_outputs=_PHYSICAL_OUTPUTS,
        conditional_when=_is_physical,
    ),
    "quasi-static": Model(
        name="quasi-static",
        version="quasi-static-1",
        evaluate=quasi_static,
        outputs=_QUASI_STATIC_OUTPUTS,
        options={
            "num_angles": OptionSpec("num_angles", "integer", 721, "body angles sampled before refining", minimum=3),
        },
        chunk_size=32,
        point_seconds=_quasi_static_point_seconds,
        description="quasi-static tail torque required for righting (section II.C, Fig. 4)",
    ),
    "aerial": Model(
        name="aerial",
        version="aerial-1",
        evaluate=aerial,
        outputs=_AERIAL_OUTPUTS,
        options={
            "end_mass": OptionSpec(
                "end_mass", "quantity", None, "tail end mass", dimension="mass", unit="g", factor=1e3,
                excludes=("end_mass_fraction",),
            ),
            "end_mass_fraction": OptionSpec(
                "end_mass_fraction", "number", None, "tail end mass as a fraction of the robot's total mass",
                excludes=("end_mass",),
            ),
            "include_tail_rod": OptionSpec(
                "include_tail_rod", "bool", False, "lump the Table I tail rod with the end mass"
            ),
        },
        chunk_size=256,
        point_seconds=_aerial_point_seconds,
        description="aerial righting with an inertial tail end mass (Fig. 6a)",
        option_paths={"aerial.end_mass": "end_mass", "aerial.end_mass_fraction": "end_mass_fraction"},
    ),
}
"""Model name (the spec's ``model:``) -> :class:`Model`."""


def get_model(name: str, *, source: str | None = None) -> Model:
    """The registered model ``name``; an unknown name is a one-line input error."""
    if name not in MODELS:
        import difflib

        close = difflib.get_close_matches(str(name), MODELS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise TailrightInputError(
            f"unknown model {name!r}{hint}; known models: {', '.join(MODELS)}", source=source, key="model"
        )
    return MODELS[name]


__all__ = ["MODELS", "Model", "OptionSpec", "aerial", "get_model", "quasi_static", "set_option", "terrestrial"]
