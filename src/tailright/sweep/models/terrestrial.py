"""The terrestrial model of a sweep: the stick/slip hybrid simulation (eqs. 1-20), point by point or in
compiled batches.

:func:`terrestrial` is one point (``RightingResult.to_dict()``, the JSON of ``tailright simulate --json``);
:func:`terrestrial_batch` runs the points of a chunk whose options select the compiled integrator in one
compiled call per distinct option set, and builds their columns straight from the result vectors and event
logs (:func:`tailright.physics.decode.decode_runs`). The options' defaults are the solver's own
(:class:`~tailright.physics.options.SimulationOptions`).
"""

from __future__ import annotations

import dataclasses
import itertools
import json
import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from tailright.physics import layout
from tailright.physics.api import mirrored, simulate_many, simulate_profiles, simulate_roll
from tailright.physics.decode import decode_runs
from tailright.physics.layout import FLIGHT_MODELS, UNTIL, Parameters
from tailright.physics.options import SOLVERS, SimulationOptions
from tailright.physics.results import ROLLS, rights_first
from tailright.profiles.schema import Robot, Surface
from tailright.sweep.models.model import Columns, Model, OptionSpec, Row
from tailright.sweep.tables import rows_to_columns, scatter

_SOLVER_DEFAULTS: dict[str, Any] = {f.name: f.default for f in dataclasses.fields(SimulationOptions)}
"""The solver's defaults (:class:`~tailright.physics.options.SimulationOptions`' fields): the defaults of the
model options that set them."""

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
tail drive's last (null on the ideal torque law)."""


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


def simulation_options(options: Mapping[str, Any]) -> SimulationOptions:
    """The solver options of a point: every model option that is a field of
    :class:`~tailright.physics.options.SimulationOptions` (``roll`` is not)."""
    solver = {name: options[name] for name in _SOLVER_OPTIONS if name != "until"}
    return SimulationOptions(**solver, until=options.get("until", _SOLVER_DEFAULTS["until"]))


def terrestrial(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """One terrestrial righting simulation (:func:`tailright.physics.api.simulate_righting`).

    The row is ``RightingResult.to_dict()`` (the JSON of ``tailright simulate --json``) with
    the slip-direction lists as text (``"+1,-1"``) and the events as a JSON string.
    """
    roll = options.get("roll", "uphill")
    rolled = simulate_roll(robot, surface, simulation_options(options), roll)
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
    (:func:`tailright.physics.api.simulate_many`: one compiled call per distinct option
    set, columns built straight from the result vectors and event logs, :func:`_compiled_columns`);
    the others one by one.
    """
    by_object: dict[int, tuple[Mapping[str, Any], list[int]]] = {}
    for k, (_, _, options) in enumerate(points):  # (a chunk's points share few option dicts)
        by_object.setdefault(id(options), (options, []))[1].append(k)
    groups: dict[tuple[tuple[str, Any], ...], list[int]] = {}
    for options, indices in by_object.values():
        groups.setdefault(tuple(sorted(options.items())), []).extend(indices)
    parts: list[tuple[list[int], Columns]] = []
    for indices in groups.values():
        indices.sort()
        simulation = simulation_options(points[indices[0]][2])
        roll = points[indices[0]][2].get("roll", "uphill")
        if simulation.uses_fast_path and roll == "uphill":
            pairs = [(points[k][0], points[k][1]) for k in indices]
            parts.append((indices, _compiled_columns(simulate_profiles(pairs, simulation), simulation)))
        elif simulation.uses_fast_path:
            parameters = [Parameters.from_profiles(points[k][0], points[k][1]) for k in indices]
            parts.append((indices, _rolled_columns(parameters, simulation, roll)))
        else:
            rows = [terrestrial(points[k][0], points[k][1], points[k][2]) for k in indices]
            parts.append((indices, rows_to_columns(rows)))
    if len(parts) == 1:
        return parts[0][1]
    return scatter(parts, len(points))


def _rolled_columns(parameters: list[Any], simulation: Any, roll: str) -> Columns:
    """:func:`_compiled_columns` of the downhill roll (the mirrored parameters) or of the best of both,
    with the roll's columns (:data:`_ROLL_OUTPUTS`), as :func:`terrestrial` gives them one by one."""
    count = len(parameters)
    down = _compiled_columns(simulate_many([mirrored(p) for p in parameters], simulation), simulation)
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
    up = _compiled_columns(simulate_many(parameters, simulation), simulation)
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


def _compiled_columns(batch: tuple[np.ndarray, np.ndarray], simulation: Any) -> Columns:
    """:func:`_terrestrial_row`'s values by column, from one compiled batch (``(results, logs)`` of
    :func:`~tailright.physics.api.simulate_many`; no per-point result objects).

    The batch is decoded once (:func:`tailright.physics.decode.decode_runs`, the decoder of
    :func:`tailright.physics.decode.decode`); the numbers are whole-column numpy operations on
    the result vectors, and the events' JSON is written once per distinct event.
    """
    results, logs = batch
    runs = decode_runs(simulation, results, logs)
    count = len(results)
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
    simulation = simulation_options(options)
    settings = dataclasses.asdict(simulation)
    settings["effective_rtol"] = simulation.effective_rtol
    settings["effective_atol"] = simulation.effective_atol
    settings["model"] = "tailright.physics.api.simulate_righting"
    return settings


MODEL = Model(
    name="terrestrial",
    version="terrestrial-1",
    evaluate=terrestrial,
    outputs=_TERRESTRIAL_OUTPUTS,
    options={
        "flight": OptionSpec(
            "flight",
            "choice",
            _SOLVER_DEFAULTS["flight"],
            "flight model: paper, ballistic, or physical (impacts, tail lock, landing, outcome)",
            choices=FLIGHT_MODELS,
        ),
        "initial_slip": OptionSpec(
            "initial_slip",
            "quantity",
            _SOLVER_DEFAULTS["initial_slip"],
            "initial horizontal body velocity (the paper: 12.5 cm/s on carpet and rocks)",
            dimension="velocity",
            unit="cm/s",
            factor=100.0,
            minimum=-math.inf,
        ),
        "solver": OptionSpec(
            "solver",
            "choice",
            _SOLVER_DEFAULTS["solver"],
            "fast (compiled) or reference (scipy)",
            choices=SOLVERS,
        ),
        "rtol": OptionSpec(
            "rtol",
            "number",
            _SOLVER_DEFAULTS["rtol"],
            "integrator relative tolerance [default: the solver's]",
            strict=True,
        ),
        "atol": OptionSpec(
            "atol",
            "number",
            _SOLVER_DEFAULTS["atol"],
            "integrator absolute tolerance [default: the solver's]",
            strict=True,
        ),
        "max_step": OptionSpec(
            "max_step",
            "quantity",
            _SOLVER_DEFAULTS["max_step"],
            "largest integrator step",
            dimension="time",
            unit="ms",
            factor=1e3,
            strict=True,
        ),
        "max_time": OptionSpec(
            "max_time",
            "quantity",
            _SOLVER_DEFAULTS["max_time"],
            "give up after this long",
            dimension="time",
            unit="s",
            strict=True,
        ),
        "max_switches": OptionSpec(
            "max_switches", "integer", _SOLVER_DEFAULTS["max_switches"], "most mode switches", minimum=1
        ),
        "max_steps": OptionSpec(
            "max_steps",
            "integer",
            _SOLVER_DEFAULTS["max_steps"],
            "most accepted integration steps of one maneuver",
            minimum=1,
            hashed_at_default=False,
        ),
        "swing_angle": OptionSpec(
            "swing_angle",
            "quantity",
            _SOLVER_DEFAULTS["swing_angle"],
            "tail swing relative to the body before it locks (physical flight only; the experiments' 180 deg)",
            dimension="angle",
            unit="deg",
            factor=180.0 / math.pi,
            hashed_at_default=False,
        ),
        "until": OptionSpec(
            "until",
            "choice",
            _SOLVER_DEFAULTS["until"],
            "physical flight: stop once a not-righted outcome is proved (decided), always follow the run "
            "to rest or max_time (rest), or stop once any outcome is proved (outcome: no settle time)",
            choices=UNTIL,
            hashed_at_default=False,
        ),
        "roll": OptionSpec(
            "roll",
            "choice",
            "uphill",
            "roll direction: uphill (the model's), downhill (its mirror image), best (both; the one that rights first)",
            choices=ROLLS,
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
)
"""The terrestrial model's registry entry."""

_SOLVER_OPTIONS: tuple[str, ...] = tuple(name for name in MODEL.options if name in _SOLVER_DEFAULTS)
"""The model options that are solver options (all but ``roll``)."""


__all__ = ["MODEL", "terrestrial", "terrestrial_batch"]
