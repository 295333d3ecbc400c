"""The models a sweep can run: one registry entry per model, one function per model.

Every model is a :class:`Model` in :data:`MODELS`. Its ``evaluate(robot, surface, options)``
takes the profiles of one point (SI dataclasses) and the model's resolved options (SI
values, see :attr:`Model.options`) and returns one row: a flat dict of JSON-compatible
values named as in the model's JSON output (``righting_time_ms``, ``required_torque_mNm``).
Adding a model is one entry here; the sweep machinery never branches on the model name.

``version`` is part of every point id (:meth:`tailright.sweep.spec.SweepSpec.point_id`): bump it when
a model's results change, so that checkpoints and committed tables made by the old model
are not mistaken for the new one's.

``evaluate_batch`` runs a list of points and returns their outputs by column (one list or numpy
array per output, :data:`tailright.io.Column`); without a ``batch`` function of its own
a model's rows are turned into columns. The terrestrial model's batch runs the compiled solver
once per chunk and builds its columns straight from the result vectors and event logs.
"""

from __future__ import annotations

import itertools
import json
import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from tailright.errors import TailrightInputError
from tailright.profiles.schema import Robot, Surface

Row = dict[str, Any]
Columns = dict[str, Any]
"""Output name -> one value per point (a list, ``None`` for null, or a numpy array)."""
Evaluate = Callable[[Robot, Surface, Mapping[str, Any]], Row]
Batch = Callable[[Sequence[tuple[Robot, Surface, Mapping[str, Any]]]], Columns]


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
    conditional: tuple[tuple[Callable[[Mapping[str, Any]], bool], tuple[tuple[str, str], ...]], ...] = ()
    """``(when, columns)``: columns added after :attr:`outputs`, in this order, when some point's options
    select them (``when``): the physical maneuver's outputs, the roll's, so tables of the paper's flight
    keep their exact columns."""
    settings: Callable[[Mapping[str, Any]], dict[str, Any]] | None = None
    """Full solver settings for the table metadata (defaults included)."""
    uses_terrain: Callable[[Mapping[str, Any]], bool] | None = None
    """Whether points with these options meet the rough ground (``surface.roughness`` and its kin):
    ``None`` or false leaves those figures out of point ids (:func:`~tailright.profiles.schema.profile_data`),
    as results they cannot change."""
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
        then each group of :attr:`conditional` that some set selects."""
        sets = list(option_sets)
        columns = self.outputs
        for when, extra in self.conditional:
            if any(when(o) for o in sets):
                columns += extra
        return columns

    def evaluate_batch(self, points: Sequence[tuple[Robot, Surface, Mapping[str, Any]]]) -> Columns:
        """The outputs of many points by column (the model's own batch path when it has one)."""
        from tailright.sweep.tables import rows_to_columns

        if self.batch is not None:
            return self.batch(points)
        return rows_to_columns([self.evaluate(robot, surface, options) for robot, surface, options in points])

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
    ("first_180_ms", "float64"),
    ("turns", "int64"),
    ("travel_mm", "float64"),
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


_ROLL_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("roll_direction", "string"),
    ("uphill_righted", "bool"),
    ("uphill_righting_time_ms", "float64"),
    ("downhill_righted", "bool"),
    ("downhill_righting_time_ms", "float64"),
)
"""The roll's outputs (``options.roll`` downhill or best): the direction whose result the row holds, and
each direction's verdict and time (null for a direction not run)."""


def _is_physical(options: Mapping[str, Any]) -> bool:
    return options.get("flight") == "physical"


def _is_rolled(options: Mapping[str, Any]) -> bool:
    return options.get("roll", "uphill") != "uphill"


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
        max_steps=options["max_steps"],
        until=options.get("until", "decided"),
    )


def terrestrial(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """One terrestrial righting simulation (:func:`tailright.physics.terrestrial.simulate_righting`).

    The row is ``RightingResult.to_dict()`` (the JSON of ``tailright simulate --json``) with
    the slip-direction lists as text (``"+1,-1"``) and the events as a JSON string.
    """
    from tailright.physics.terrestrial import simulate_roll

    roll = options.get("roll", "uphill")
    rolled = simulate_roll(robot, surface, _simulation_options(options), roll)
    row = _terrestrial_row(rolled.result)
    if roll != "uphill":
        up = rolled.uphill if roll == "best" else None
        down = rolled.downhill if roll == "best" else rolled.result
        row.update(roll_direction=rolled.direction)
        for name, result in (("uphill", up), ("downhill", down)):
            cells = None if result is None else _terrestrial_row(result)
            row[f"{name}_righted"] = None if cells is None else cells["righted"]
            row[f"{name}_righting_time_ms"] = None if cells is None else cells["righting_time_ms"]
    return row


def _terrestrial_row(result: Any) -> Row:
    data = result.to_dict()
    for key in ("body_slip_directions", "tail_slip_directions"):
        data[key] = ",".join(f"{int(d):+d}" for d in data[key])
    data["events"] = json.dumps(data["events"], separators=(",", ":"))
    return data


def terrestrial_batch(points: Sequence[tuple[Robot, Surface, Mapping[str, Any]]]) -> Columns:
    """Many terrestrial points: :func:`terrestrial`'s rows, by column.

    Points whose options select the compiled integrator run through its batch path
    (:func:`tailright.physics.terrestrial.simulate_many`: one compiled call per distinct option
    set, columns built straight from the result vectors and event logs, :func:`_compiled_columns`);
    the others one by one.
    """
    from tailright.physics.layout import Parameters
    from tailright.sweep.tables import rows_to_columns, scatter

    by_object: dict[int, tuple[Mapping[str, Any], list[int]]] = {}
    for k, (_, _, options) in enumerate(points):  # (a chunk's points share few option dicts)
        by_object.setdefault(id(options), (options, []))[1].append(k)
    groups: dict[tuple[tuple[str, Any], ...], list[int]] = {}
    for options, indices in by_object.values():
        groups.setdefault(tuple(sorted(options.items())), []).extend(indices)
    parts: list[tuple[list[int], Columns]] = []
    for indices in groups.values():
        indices.sort()
        simulation = _simulation_options(points[indices[0]][2])
        roll = points[indices[0]][2].get("roll", "uphill")
        if simulation.uses_fast_path:
            parameters = [Parameters.from_profiles(points[k][0], points[k][1]) for k in indices]
            columns = (
                _compiled_columns(parameters, simulation)
                if roll == "uphill"
                else _rolled_columns(parameters, simulation, roll)
            )
            parts.append((indices, columns))
        else:
            rows = [terrestrial(points[k][0], points[k][1], points[k][2]) for k in indices]
            parts.append((indices, rows_to_columns(rows)))
    if len(parts) == 1:
        return parts[0][1]
    return scatter(parts, len(points))


def _rolled_columns(parameters: list[Any], simulation: Any, roll: str) -> Columns:
    """:func:`_compiled_columns` of the downhill roll (the mirrored parameters) or of the best of both,
    with the roll's columns (:data:`_ROLL_OUTPUTS`), as :func:`terrestrial` gives them one by one."""
    import numpy as np

    from tailright.physics.results import rights_first
    from tailright.physics.terrestrial import mirrored

    count = len(parameters)
    down = _compiled_columns([mirrored(p) for p in parameters], simulation)
    nulls: list[Any] = [None] * count
    if roll == "downhill":
        return {
            **down,
            "roll_direction": ["downhill"] * count,
            "uphill_righted": nulls,
            "uphill_righting_time_ms": nulls,
            "downhill_righted": down["righted"],
            "downhill_righting_time_ms": down["righting_time_ms"],
        }
    up = _compiled_columns(parameters, simulation)
    directions = [
        rights_first(ur, ut, dr, dt)
        for ur, ut, dr, dt in zip(
            up["righted"].tolist(),
            up["righting_time_ms"].tolist(),
            down["righted"].tolist(),
            down["righting_time_ms"].tolist(),
            strict=True,
        )
    ]
    pick = np.array([d == "downhill" for d in directions], dtype=bool)
    columns: Columns = {}
    for name, column in up.items():
        other = down[name]
        if isinstance(column, np.ndarray) and isinstance(other, np.ndarray):
            columns[name] = np.where(pick, other, column)
        else:
            columns[name] = [b if k else a for a, b, k in zip(column, other, pick.tolist(), strict=True)]
    columns.update(
        {
            "roll_direction": directions,
            "uphill_righted": up["righted"],
            "uphill_righting_time_ms": up["righting_time_ms"],
            "downhill_righted": down["righted"],
            "downhill_righting_time_ms": down["righting_time_ms"],
        }
    )
    return columns


def _compiled_columns(parameters: list[Any], simulation: Any) -> Columns:
    """:func:`_terrestrial_row`'s values by column, from one compiled batch (no per-point result objects).

    The batch is decoded once (:func:`tailright.physics.decode.decode_runs`, the decoder of
    :func:`tailright.physics.terrestrial.decode`); the numbers are whole-column numpy operations on
    the result vectors, and the events' JSON is written once per distinct event.
    """
    import numpy as np

    from tailright.physics import layout
    from tailright.physics import terrestrial as tr
    from tailright.physics.decode import decode_runs

    results, logs = tr.simulate_many(parameters, simulation)
    runs = decode_runs(simulation, results, logs)
    count = len(parameters)
    physical = simulation.flight == "physical"
    value = runs.value
    losses = value("impact_loss") + value("lock_loss") if physical else 0.0

    entries = {
        key: json.dumps({"cause": cause, "before": before, "after": after}, separators=(",", ":"))[1:]
        for key, (cause, before, after) in runs.event_names.items()
    }
    texts = [
        '{"t_ms":' + repr(t * 1e3) + "," + entries[key]
        for t, key in zip(runs.event_times, runs.event_keys, strict=True)
    ]
    bounds = runs.event_bounds
    events = ["[" + ",".join(texts[a:b]) + "]" for a, b in itertools.pairwise(bounds)]
    slips = {slip: [",".join(f"{d:+d}" for d in part) for part in slip] for slip in dict.fromkeys(runs.slips)}

    motor, friction, change = value("motor_work"), value("friction_work"), value("energy_change")
    columns: Columns = {
        "righted": np.array(runs.righted, dtype=np.bool_),
        "righting_time_ms": np.array(runs.righting_time) * 1e3,
        "reason": runs.reasons,
        "detail": [detail or None for detail in runs.details],
        "flight_model": [simulation.flight] * count,
        "contact_end_ms": value("contact_end_time") * 1e3,
        "shell_liftoff_ms": value("shell_liftoff_time") * 1e3,
        "body_angle_at_contact_end_deg": value("body_angle_at_contact_end") * (180.0 / math.pi),  # math.degrees
        "body_normal_peak": value("body_normal_peak"),
        "body_normal_peak_ms": value("body_normal_peak_time") * 1e3,
        "body_tangential_min": value("body_tangential_min"),
        "body_tangential_max": value("body_tangential_max"),
        "tail_normal_min": value("tail_normal_min"),
        "tail_normal_max": value("tail_normal_max"),
        "tail_tangential_min": value("tail_tangential_min"),
        "tail_tangential_max": value("tail_tangential_max"),
        "motor_work_J": motor,
        "friction_work_J": friction,
        "energy_change_J": change,
        "energy_residual_J": motor - friction - losses - change,
        "body_slip_directions": [slips[slip][0] for slip in runs.slips],
        "tail_slip_directions": [slips[slip][1] for slip in runs.slips],
        "switches": value("switches").astype(np.int64),
        "final_time_ms": value("final_time") * 1e3,
        "events": events,
    }
    if physical:
        columns.update(
            {
                "outcome": [layout.OUTCOMES[code] for code in value("outcome").astype(np.int64).tolist()],
                "first_180_ms": value("first_180_time") * 1e3,
                "turns": value("turns").astype(np.int64),
                "travel_mm": value("travel") * 1e3,
                "decided_time_ms": value("decided_time") * 1e3,
                "settle_time_ms": value("settle_time") * 1e3,
                "lock_time_ms": value("lock_time") * 1e3,
                "impacts": value("impacts").astype(np.int64),
                "impact_loss_J": value("impact_loss"),
                "lock_loss_J": value("lock_loss"),
                **_drive_columns(value),
            }
        )
    return columns


def _drive_columns(value: Callable[[str], Any]) -> Columns:
    """The tail drive's columns of a compiled batch (``RightingResult.to_dict``'s keys), from the result
    vectors' columns (``value(name)``; non-finite values are nulls)."""
    import numpy as np

    battery, joule, drivetrain = value("battery_energy"), value("joule_loss"), value("drivetrain_loss")
    return {
        "attempts": value("attempts").astype(np.int64),
        "hold_time_ms": value("hold_time") * 1e3,
        "hold_work_J": value("hold_work"),
        "battery_energy_J": battery,
        "joule_loss_J": joule,
        "gearbox_loss_J": drivetrain,
        "electrical_residual_J": battery - joule - drivetrain - value("motor_work"),
        "peak_current_A": value("peak_current"),
        "min_terminal_voltage_V": value("min_terminal_voltage"),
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

_QUASI_STATIC_SLOPE_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("start_angle_deg", "float64"),
    ("rolls_by_itself", "bool"),
    ("body_normal_min", "float64"),
    ("tail_normal_min", "float64"),
    ("max_slope_deg", "float64"),
    ("max_slope_limited_by", "string"),
    ("max_slope_in_cone_deg", "float64"),
    ("max_slope_in_cone_limited_by", "string"),
)
"""The slope outputs (option ``slope_limits: true``): where the sweep starts (the resting angle downhill), the
smallest normal forces (x weight), and the slope limits of :func:`tailright.physics.quasistatic.slope_limits`;
tables without the option (the paper's Fig. 4) keep their exact columns."""


def _has_slope_limits(options: Mapping[str, Any]) -> bool:
    return bool(options.get("slope_limits"))


def _deg(value: float | None) -> float | None:
    return None if value is None else math.degrees(value)


def _quasi_static_point_seconds(options: Mapping[str, Any]) -> float:
    """~2,000 evaluations per second at the default 721 angles, proportional to the angle count; the slope
    limits search ~50 slopes more."""
    return 5e-4 * (options.get("num_angles") or 721) / 721 * (50 if _has_slope_limits(options) else 1)


def quasi_static(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """Quasi-static torque requirement (:func:`tailright.physics.quasistatic.quasi_static_torque`) on the
    surface's slope; with ``options["slope_limits"]`` also the slope outputs (:data:`_QUASI_STATIC_SLOPE_OUTPUTS`)."""
    from tailright.physics.quasistatic import quasi_static_torque, slope_limits

    result = quasi_static_torque(robot, surface, num_angles=options["num_angles"])
    row: Row = {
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
    if _has_slope_limits(options):
        limits = slope_limits(robot, surface, num_angles=options["num_angles"])
        row.update(
            start_angle_deg=None if result.rolls_by_itself else math.degrees(result.start_angle),
            rolls_by_itself=result.rolls_by_itself,
            body_normal_min=_finite(result.body_normal_min / robot.weight),
            tail_normal_min=_finite(result.tail_normal_min / robot.weight),
            max_slope_deg=_deg(limits.max_slope),
            max_slope_limited_by=limits.max_slope_limited_by,
            max_slope_in_cone_deg=_deg(limits.max_slope_in_cone),
            max_slope_in_cone_limited_by=limits.max_slope_in_cone_limited_by,
        )
    return row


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
                "flight",
                "choice",
                "paper",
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
                "max_step",
                "quantity",
                2e-3,
                "largest integrator step",
                dimension="time",
                unit="ms",
                factor=1e3,
                strict=True,
            ),
            "max_time": OptionSpec(
                "max_time", "quantity", 3.0, "give up after this long", dimension="time", unit="s", strict=True
            ),
            "max_switches": OptionSpec("max_switches", "integer", 200, "most mode switches", minimum=1),
            "max_steps": OptionSpec(
                "max_steps",
                "integer",
                1_000_000,
                "most accepted integration steps of one maneuver",
                minimum=1,
                hashed_at_default=False,
            ),
            "swing_angle": OptionSpec(
                "swing_angle",
                "quantity",
                math.pi,
                "tail swing relative to the body before it locks (physical flight only; the experiments' 180 deg)",
                dimension="angle",
                unit="deg",
                factor=180.0 / math.pi,
                hashed_at_default=False,
            ),
            "until": OptionSpec(
                "until",
                "choice",
                "decided",
                "physical flight: stop once a not-righted outcome is proved (decided), or always follow the run "
                "to rest or max_time (rest)",
                choices=("decided", "rest"),
                hashed_at_default=False,
            ),
            "roll": OptionSpec(
                "roll",
                "choice",
                "uphill",
                "roll direction: uphill (the model's), downhill (its mirror image), best (both; the one that "
                "rights first)",
                choices=("uphill", "downhill", "best"),
                hashed_at_default=False,
            ),
        },
        chunk_size=250,
        point_seconds=_terrestrial_point_seconds,
        description="terrestrial righting simulation (stick/slip hybrid model, eqs. 1-20)",
        settings=_terrestrial_settings,
        batch=terrestrial_batch,
        conditional=((_is_physical, _PHYSICAL_OUTPUTS), (_is_rolled, _ROLL_OUTPUTS)),
        uses_terrain=_is_physical,
    ),
    "quasi-static": Model(
        name="quasi-static",
        version="quasi-static-1",
        evaluate=quasi_static,
        outputs=_QUASI_STATIC_OUTPUTS,
        options={
            "num_angles": OptionSpec("num_angles", "integer", 721, "body angles sampled before refining", minimum=3),
            "slope_limits": OptionSpec(
                "slope_limits",
                "bool",
                False,
                "add the slope columns: start angle, smallest normal forces, max_slope_deg (the shell may slip) and "
                "max_slope_in_cone_deg (it rolls without slipping); a search over slope, ~50x the work per point",
                hashed_at_default=False,
            ),
        },
        chunk_size=32,
        point_seconds=_quasi_static_point_seconds,
        description="quasi-static tail torque required for righting (section II.C, Fig. 4)",
        conditional=((_has_slope_limits, _QUASI_STATIC_SLOPE_OUTPUTS),),
    ),
    "aerial": Model(
        name="aerial",
        version="aerial-1",
        evaluate=aerial,
        outputs=_AERIAL_OUTPUTS,
        options={
            "end_mass": OptionSpec(
                "end_mass",
                "quantity",
                None,
                "tail end mass",
                dimension="mass",
                unit="g",
                factor=1e3,
                excludes=("end_mass_fraction",),
            ),
            "end_mass_fraction": OptionSpec(
                "end_mass_fraction",
                "number",
                None,
                "tail end mass as a fraction of the robot's total mass",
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
