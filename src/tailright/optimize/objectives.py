"""Evaluating one design: the sweep's points (design, surface), then the metrics and constraints.

A design is a mapping of the spec's variables to values (SI floats or profile names). It is
evaluated as the points ``{**design, surface: s}`` of the spec's evaluation space
(:attr:`tailright.optimize.spec.OptimizeSpec.sweep`), through the sweep's own chunk runner
(:func:`tailright.sweep.run.chunk_rows`: the compiled batch path of the terrestrial model, a point that
raises becoming an error row), so a trial's per-surface rows are the rows ``tailright sweep`` writes
for the same points, point ids included. The quasi-static margin, when a spec asks for it, runs the
quasi-static model on the same resolved profiles (the same runner, the ``quasi-static`` model).

Metrics (:func:`tailright.optimize.spec.metric_names`):

* ``worst.X`` / ``mean.X``: the largest / the mean of the per-surface output ``X`` over the surfaces.
  A surface where the robot does not right has no righting or settle time, and a surface whose point
  raised has no outputs at all; the aggregate is then undefined (``None``), never filled in.
* ``added_mass_g`` = tail mass + motor mass, ``tail_mass_g``, ``motor_mass_g``;
  ``righted_surfaces``; ``quasi_static_margin`` = stall torque over the largest quasi-static
  required torque (``motor-size``'s margin); ``peak_power_W``.
* with the electrical drive (a battery or a PID controller on every design), ``worst.`` / ``mean.``
  ``battery_energy_J`` (drawn from the battery over the maneuver) and ``peak_current_A`` (the
  motor's): the sweep's columns of the same names, defined on every surface, righted or not.

Constraint values are violations (feasible when <= 0, Optuna's convention). A design whose
objective is undefined violates the ``undefined_objectives`` constraint (the count of its undefined
objectives), which every study has: it is not a solution, whatever the samplers are told about its
value (``+inf`` when minimised, ``-inf`` when maximised: the worst possible).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tailright.design.motor_size import surface_column
from tailright.optimize.spec import DRIVE_OUTPUTS, PER_SURFACE, Constraint, OptimizeSpec, metric_column
from tailright.sweep.spec import PointBatch

UNDEFINED_OBJECTIVES = "undefined_objectives"
"""The constraint every study has: how many of a design's objectives are undefined."""

SURFACE_COLUMNS: tuple[str, ...] = ("outcome", "righting_time_ms", "settle_time_ms")
"""Per-surface table columns: ``outcome_<surface>`` (``righted`` or the reason), and the times."""


@dataclass(frozen=True)
class Evaluation:
    """What one design measured: metrics (display units; ``None`` when undefined), constraint violations,
    the per-surface rows of the sweep runner, and the flat table row."""

    metrics: dict[str, float | None]
    violations: dict[str, float]
    rows: tuple[dict[str, Any], ...]
    row: dict[str, Any]

    @property
    def feasible(self) -> bool:
        return all(v <= 0 for v in self.violations.values())

    def objective_values(self, spec: OptimizeSpec) -> list[float]:
        """The values Optuna is told: the metrics, the worst possible where undefined."""
        values = []
        for objective in spec.objectives:
            value = self.metrics.get(objective.metric)
            values.append(objective.sign * math.inf if value is None else float(value))
        return values


def surface_righted(row: Mapping[str, Any]) -> bool:
    """A sweep row's verdict: the physical maneuver's ``outcome`` when it has one, else ``righted``."""
    if row.get("status") != "ok":
        return False
    if "outcome" in row:
        return row["outcome"] == "righted"
    return bool(row.get("righted"))


def surface_value(row: Mapping[str, Any], quantity: str) -> float | None:
    """A per-surface output for the aggregates: times only where the robot righted, nothing from an error row."""
    if row.get("status") != "ok":
        return None
    if quantity in ("righting_time_ms", "settle_time_ms") and not surface_righted(row):
        return None
    value = row.get(quantity)
    return None if value is None or not math.isfinite(float(value)) else float(value)


def evaluate_design(spec: OptimizeSpec, design: Mapping[str, Any], *, index: int = 0) -> Evaluation:
    """Evaluate ``design`` (variable path -> SI value or profile name) on every surface of ``spec``."""
    from tailright.sweep.run import chunk_rows

    sweep = spec.sweep
    values = _on_each_surface(spec, design)
    rows = chunk_rows(sweep.resolver, PointBatch(index * len(spec.surfaces),
                                                 sweep.point_ids(values, len(spec.surfaces)), values))

    metrics: dict[str, float | None] = {}
    physical = spec.flight == "physical"
    for quantity, needs_physical in PER_SURFACE.items():
        if (needs_physical and not physical) or (quantity in DRIVE_OUTPUTS and not spec.drive):
            continue
        per = [surface_value(row, quantity) for row in rows]
        defined = [v for v in per if v is not None]
        complete = len(defined) == len(per) and bool(per)
        metrics[f"worst.{quantity}"] = max(defined) if complete else None
        metrics[f"mean.{quantity}"] = sum(defined) / len(defined) if complete else None
    righted = [surface_righted(row) for row in rows]
    metrics["righted_surfaces"] = float(sum(righted))

    robot = _resolved_robot(spec, design)
    if robot is None:  # the design itself is not physical (every row says why)
        metrics.update(added_mass_g=None, tail_mass_g=None, motor_mass_g=None, peak_power_W=None)
    else:
        motor_mass = robot.motor.mass
        metrics["tail_mass_g"] = robot.tail.mass * 1e3
        metrics["motor_mass_g"] = None if motor_mass is None else motor_mass * 1e3
        metrics["added_mass_g"] = None if motor_mass is None else (robot.tail.mass + motor_mass) * 1e3
        metrics["peak_power_W"] = robot.motor.peak_power
    if spec.needs_quasi_static:
        metrics["quasi_static_margin"] = _quasi_static_margin(spec, design, robot)

    violations = {c.name: _violation(c, metrics, righted) for c in spec.constraints}
    violations[UNDEFINED_OBJECTIVES] = float(sum(metrics.get(o.metric) is None for o in spec.objectives))
    return Evaluation(metrics, violations, tuple(rows), _table_row(spec, design, metrics, violations, rows))


def _on_each_surface(spec: OptimizeSpec, design: Mapping[str, Any]) -> dict[str, list[Any]]:
    """The points ``{**design, surface: s}`` for the spec's surfaces, by column (a sweep's PointBatch values)."""
    count = len(spec.surfaces)
    return {**{path: [value] * count for path, value in design.items()}, "surface": list(spec.surfaces)}


def _resolved_robot(spec: OptimizeSpec, design: Mapping[str, Any]) -> Any:
    from tailright.errors import TailrightInputError

    try:
        robot, _, _ = spec.sweep.resolve({**design, "surface": spec.surfaces[0]})
    except TailrightInputError:
        return None
    return robot


def _quasi_static_margin(spec: OptimizeSpec, design: Mapping[str, Any], robot: Any) -> float | None:
    """Stall torque / the largest quasi-static required torque over the surfaces (``None``: not computable)."""
    from tailright.sweep.models import MODELS
    from tailright.sweep.run import chunk_rows

    if robot is None:
        return None
    model = MODELS["quasi-static"]
    resolver = dataclasses.replace(
        spec.sweep.resolver,
        model_name=model.name,
        options=model.resolve_options({}),
        axis_paths=tuple(p for p in spec.sweep.resolver.axis_paths if p.kind != "option"),
    )
    rows = chunk_rows(resolver, PointBatch(0, [""] * len(spec.surfaces), _on_each_surface(spec, design)))
    if any(row.get("status") != "ok" for row in rows):
        return None
    if not all(row.get("feasible") for row in rows):
        return 0.0  # the quasi-static model finds no torque that rights it: no margin at all
    required = max(float(row["required_torque_mNm"]) for row in rows) * 1e-3
    return robot.motor.stall_torque / required if required > 0 else math.inf


def _violation(constraint: Constraint, metrics: Mapping[str, float | None], righted: Sequence[bool]) -> float:
    """How far ``constraint`` is violated (<= 0: satisfied); an undefined output violates it infinitely."""
    if constraint.kind == "righted_all":
        return float(sum(not r for r in righted))
    assert constraint.metric is not None and constraint.limit is not None
    value = metrics.get(constraint.metric)
    if value is None:
        return math.inf
    return value - constraint.limit if constraint.sense == "max" else constraint.limit - value


def metric_columns(spec: OptimizeSpec) -> list[str]:
    """The metrics every trial row carries, in table order (objectives first)."""
    names = [o.metric for o in spec.objectives]
    names += [c.metric for c in spec.constraints if c.metric is not None]
    physical = spec.flight == "physical"
    quantities = ["settle_time_ms", "righting_time_ms", "decided_time_ms", "motor_work_J"]
    if spec.drive:
        quantities += DRIVE_OUTPUTS
    for quantity in quantities:
        if PER_SURFACE[quantity] and not physical:
            continue
        names += [f"worst.{quantity}", f"mean.{quantity}"]
    names += ["added_mass_g", "tail_mass_g", "motor_mass_g", "righted_surfaces", "peak_power_W"]
    if spec.needs_quasi_static:
        names.append("quasi_static_margin")
    return list(dict.fromkeys(names))


def violation_columns(spec: OptimizeSpec) -> list[tuple[str, str]]:
    """``(constraint name, column)`` of every constraint, the study's own ``undefined_objectives`` last."""
    return [(c.name, c.column) for c in spec.constraints] + [(UNDEFINED_OBJECTIVES, UNDEFINED_OBJECTIVES)]


def surface_columns(spec: OptimizeSpec) -> list[str]:
    """``outcome_wood``, ``righting_time_ms_wood``, ``settle_time_ms_wood``, ... (settle: physical only)."""
    quantities = [q for q in SURFACE_COLUMNS if q != "settle_time_ms" or spec.flight == "physical"]
    return [surface_column(s, q) for q in quantities for s in spec.surfaces]


def _table_row(
    spec: OptimizeSpec,
    design: Mapping[str, Any],
    metrics: Mapping[str, float | None],
    violations: Mapping[str, float],
    rows: Sequence[Mapping[str, Any]],
) -> dict[str, Any]:
    row: dict[str, Any] = {v.column: v.axis.display(design[v.path]) for v in spec.variables}
    for name in metric_columns(spec):
        row[metric_column(name)] = metrics.get(name)
    for name, column in violation_columns(spec):
        row[column] = violations[name]
    row["feasible"] = all(v <= 0 for v in violations.values())
    for surface, surface_row in zip(spec.surfaces, rows, strict=True):
        if surface_row.get("status") != "ok":
            outcome = "error"
        elif surface_righted(surface_row):
            outcome = "righted"
        else:
            outcome = surface_row.get("reason") or surface_row.get("outcome") or "not_righted"
        row[surface_column(surface, "outcome")] = outcome
        row[surface_column(surface, "righting_time_ms")] = surface_value(surface_row, "righting_time_ms")
        if spec.flight == "physical":
            row[surface_column(surface, "settle_time_ms")] = surface_value(surface_row, "settle_time_ms")
    errors = [f"{s}: {r.get('error')}" for s, r in zip(spec.surfaces, rows, strict=True) if r.get("status") != "ok"]
    row["error"] = "; ".join(errors) or None
    return row


__all__ = [
    "UNDEFINED_OBJECTIVES",
    "Evaluation",
    "evaluate_design",
    "metric_columns",
    "surface_columns",
    "surface_righted",
    "surface_value",
    "violation_columns",
]
