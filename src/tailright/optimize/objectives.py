"""Evaluating one design: the sweep's points (design, surface), then the metrics and constraints.

A design is a mapping of the spec's variables to values (SI floats or profile names). It is
evaluated as the points ``{**design, surface: s}`` of the spec's evaluation space
(:attr:`tailright.optimize.spec.OptimizeSpec.sweep`), through the sweep's own chunk runner
(:func:`tailright.sweep.chunk.chunk_rows`: the compiled batch path of the terrestrial model, a point that
raises becoming an error row), so a trial's per-surface rows are the rows ``tailright sweep`` writes
for the same points, point ids included. The quasi-static margin, when a spec asks for it, runs the
quasi-static model on the same resolved profiles (the same runner, the ``quasi-static`` model).

Metrics (:func:`tailright.optimize.metrics.metric_names`):

* ``worst.X`` / ``mean.X``: the largest / the mean of the per-surface output ``X`` over the surfaces.
  A surface where the robot does not right has no righting or settle time, and a surface whose point
  raised has no outputs at all; the aggregate is then undefined (``None``), never filled in.
* ``added_mass_g`` = tail mass + motor mass, ``tail_mass_g``, ``motor_mass_g``;
  ``righted_surfaces``; ``quasi_static_margin`` = stall torque over the largest quasi-static
  required torque (``motor-size``'s margin); ``peak_power_W``.
* with the electrical drive (a battery or a PID controller on every design), ``worst.`` / ``mean.``
  ``battery_energy_J`` (drawn from the battery over the maneuver) and ``peak_current_A`` (the
  motor's): the sweep's columns of the same names, defined on every surface, righted or not.

With an ``uncertain:`` block (:func:`monte_carlo_summary`) a design's points are ``samples`` trials per
surface, drawn as the Monte-Carlo sweep draws them, and each surface is summarised by the sweep's own
summary (:func:`tailright.sweep.montecarlo.summarize`): ``worst.`` / ``mean.success_probability`` and
``worst.success_ci_low`` over the surfaces (the worst case of a probability is the smallest); the times
per surface are the means over the successful trials, the other outputs the means over the trials that
ran; ``righted_all`` counts every trial that did not right.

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
from tailright.optimize.goals import Constraint
from tailright.optimize.metrics import DRIVE_OUTPUTS, MONTE_CARLO_METRICS, PER_SURFACE, metric_column
from tailright.optimize.spec import OptimizeSpec
from tailright.sweep.montecarlo import TIMES
from tailright.sweep.spec import PointBatch

UNDEFINED_OBJECTIVES = "undefined_objectives"
"""The constraint every study has: how many of a design's objectives are undefined."""

SURFACE_COLUMNS: tuple[str, ...] = ("outcome", "righting_time_ms", "settle_time_ms")
"""Per-surface table columns: ``outcome_<surface>`` (``righted`` or the reason), and the times."""
MONTE_CARLO_SURFACE_COLUMNS: tuple[str, ...] = ("success_probability", "success_ci_low")
"""Per-surface table columns of a Monte-Carlo evaluation (the sweep summary's, of that surface)."""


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
    from tailright.sweep.chunk import chunk_rows

    sweep = spec.sweep
    metrics: dict[str, float | None] = {}
    physical = spec.flight == "physical"
    quantities = [
        q
        for q, needs_physical in PER_SURFACE.items()
        if (physical or not needs_physical) and (q not in DRIVE_OUTPUTS or spec.drive)
    ]
    summary: MonteCarloSummary | None = None
    if spec.monte_carlo:
        summary = monte_carlo_summary(spec, design, index=index)
        rows = list(summary.rows)
        per_surface = {q: summary.per_surface(q) for q in quantities}
        probability = summary.success_probability
        metrics["worst.success_probability"] = _aggregate(probability, min)
        metrics["mean.success_probability"] = _aggregate(probability, None)
        metrics["worst.success_ci_low"] = _aggregate(summary.success_ci_low, min)
        righted = [surface_righted(row) for row in rows]  # every trial on every surface
        metrics["righted_surfaces"] = float(
            sum(all(surface_righted(row) for row in summary.trial_rows(k)) for k in range(len(spec.surfaces)))
        )  # (an error trial did not right)
    else:
        values = _on_each_surface(spec, design)
        rows = chunk_rows(
            sweep.resolver, PointBatch(index * len(spec.surfaces), sweep.point_ids(values, len(spec.surfaces)), values)
        )
        per_surface = {q: [surface_value(row, q) for row in rows] for q in quantities}
        righted = [surface_righted(row) for row in rows]
        metrics["righted_surfaces"] = float(sum(righted))
    for quantity in quantities:
        metrics[f"worst.{quantity}"] = _aggregate(per_surface[quantity], max)
        metrics[f"mean.{quantity}"] = _aggregate(per_surface[quantity], None)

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
    return Evaluation(metrics, violations, tuple(rows), _table_row(spec, design, metrics, violations, rows, summary))


def _aggregate(values: Sequence[float | None], worst: Any) -> float | None:
    """``worst(values)`` (``max``, ``min``) or their mean (``None``); undefined unless every surface's value is."""
    if not values or any(v is None for v in values):
        return None
    defined = [float(v) for v in values if v is not None]
    return worst(defined) if worst is not None else sum(defined) / len(defined)


@dataclass(frozen=True)
class MonteCarloSummary:
    """A design's Monte-Carlo evaluation: its trial rows (``samples`` per surface, surface by surface) and
    the sweep's per-design summary (:func:`tailright.sweep.montecarlo.summarize`) with one design per surface."""

    surfaces: tuple[str, ...]
    rows: tuple[dict[str, Any], ...]
    summary: dict[str, list[Any]]

    def _column(self, name: str) -> list[float | None]:
        return [None if v is None or not math.isfinite(float(v)) else float(v) for v in self.summary[name]]

    @property
    def success_probability(self) -> list[float | None]:
        """Per surface: successes / trials that ran (``None`` when none ran)."""
        return self._column("success_probability")

    @property
    def success_ci_low(self) -> list[float | None]:
        return self._column("success_ci_low")

    def trial_rows(self, surface: int) -> list[dict[str, Any]]:
        return [row for row in self.rows if row["design_index"] == surface]

    def per_surface(self, quantity: str) -> list[float | None]:
        """Per surface: the mean of ``quantity`` over the trials where it is defined (:func:`surface_value`):
        the righting and settle times over the successful trials (the summary's ``*_mean``), the other
        outputs over the trials that ran; ``None`` where no trial defines it."""
        if quantity in TIMES:
            return self._column(f"{quantity}_mean")
        result: list[float | None] = []
        for k in range(len(self.surfaces)):
            defined = [v for v in (surface_value(row, quantity) for row in self.trial_rows(k)) if v is not None]
            result.append(sum(defined) / len(defined) if defined else None)
        return result


def monte_carlo_batch(spec: OptimizeSpec, design: Mapping[str, Any], *, index: int = 0) -> PointBatch:
    """The sweep points of ``design``'s Monte-Carlo evaluation: for each surface, trials ``0 .. samples-1``
    of the ``uncertain:`` block, drawn as the sweep draws them (the same values for every design: common
    random numbers), with the sweep's point ids; ``design_index`` is the surface's position."""
    import numpy as np

    sweep = spec.sweep
    trials = sweep.trials
    assert trials is not None
    count = len(spec.surfaces) * trials.samples
    trial = np.tile(np.arange(trials.samples, dtype=np.int64), len(spec.surfaces))
    values: dict[str, list[Any]] = {path: [value] * count for path, value in design.items()}
    values["surface"] = [s for s in spec.surfaces for _ in range(trials.samples)]
    values.update(zip(trials.paths, trials.columns(trial), strict=True))
    design_spec = sweep.design_spec
    trial_columns = {
        "design_id": design_spec.point_ids({p.path: values[p.path] for p in design_spec.axis_paths}, count),
        "design_index": np.repeat(np.arange(len(spec.surfaces), dtype=np.int64), trials.samples),
        "trial": trial,
    }
    return PointBatch(index * count, sweep.point_ids(values, count, trials=trial.tolist()), values, trial_columns)


def monte_carlo_summary(spec: OptimizeSpec, design: Mapping[str, Any], *, index: int = 0) -> MonteCarloSummary:
    """Run :func:`monte_carlo_batch` through the sweep's chunk runner and summarise it per surface with the
    sweep's own summary (the table ``tailright sweep`` writes as ``T.summary.parquet``)."""
    from tailright.io import columns_to_rows, columns_to_table, table_schema
    from tailright.sweep.chunk import run_chunk
    from tailright.sweep.montecarlo import summarize
    from tailright.sweep.run import column_types

    batch = monte_carlo_batch(spec, design, index=index)
    columns = run_chunk(spec.sweep.resolver, batch)
    table = columns_to_table(columns, len(batch), table_schema(column_types(spec.sweep)))
    return MonteCarloSummary(tuple(spec.surfaces), tuple(columns_to_rows(columns)), summarize(table, []))


def _on_each_surface(spec: OptimizeSpec, design: Mapping[str, Any]) -> dict[str, list[Any]]:
    """The points ``{**design, surface: s}`` for the spec's surfaces, by column (a sweep's PointBatch values)."""
    count = len(spec.surfaces)
    return {**{path: [value] * count for path, value in design.items()}, "surface": list(spec.surfaces)}


def _resolved_robot(spec: OptimizeSpec, design: Mapping[str, Any]) -> Any:
    from tailright.errors import TailrightInputError

    try:
        robot, _, _ = spec.sweep.design_spec.resolve({**design, "surface": spec.surfaces[0]})  # (nominal values)
    except TailrightInputError:
        return None
    return robot


def _quasi_static_margin(spec: OptimizeSpec, design: Mapping[str, Any], robot: Any) -> float | None:
    """Stall torque / the largest quasi-static required torque over the surfaces (``None``: not computable)."""
    from tailright.sweep.chunk import chunk_rows
    from tailright.sweep.models import MODELS

    if robot is None:
        return None
    model = MODELS["quasi-static"]
    resolver = dataclasses.replace(
        spec.sweep.resolver,
        model_name=model.name,
        options=model.resolve_options({}),
        axis_paths=tuple(
            p
            for p in spec.sweep.resolver.axis_paths  # (the nominal values: no uncertain path)
            if p.kind != "option" and (p.path in design or p.path == "surface")
        ),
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
    if spec.monte_carlo:
        names += list(MONTE_CARLO_METRICS)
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
    if spec.monte_carlo:
        quantities += list(MONTE_CARLO_SURFACE_COLUMNS)
    return [surface_column(s, q) for q in quantities for s in spec.surfaces]


def _table_row(
    spec: OptimizeSpec,
    design: Mapping[str, Any],
    metrics: Mapping[str, float | None],
    violations: Mapping[str, float],
    rows: Sequence[Mapping[str, Any]],
    summary: MonteCarloSummary | None = None,
) -> dict[str, Any]:
    row: dict[str, Any] = {v.column: v.axis.display(design[v.path]) for v in spec.variables}
    for name in metric_columns(spec):
        row[metric_column(name)] = metrics.get(name)
    for name, column in violation_columns(spec):
        row[column] = violations[name]
    row["feasible"] = all(v <= 0 for v in violations.values())
    if summary is not None:
        return _monte_carlo_table_row(spec, row, summary)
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


def _monte_carlo_table_row(spec: OptimizeSpec, row: dict[str, Any], summary: MonteCarloSummary) -> dict[str, Any]:
    """The per-surface columns of a Monte-Carlo design: ``outcome_<surface>`` is ``righted`` when every
    trial righted, else ``K/N righted``; the times are means over the successful trials."""
    probability, low = summary.success_probability, summary.success_ci_low
    times = {q: summary.per_surface(q) for q in ("righting_time_ms", "settle_time_ms")}
    errors = []
    for k, surface in enumerate(spec.surfaces):
        trials = summary.trial_rows(k)
        wins = sum(surface_righted(r) for r in trials)
        failed = [r for r in trials if r.get("status") != "ok"]
        row[surface_column(surface, "outcome")] = "righted" if wins == len(trials) else f"{wins}/{len(trials)} righted"
        row[surface_column(surface, "righting_time_ms")] = times["righting_time_ms"][k]
        if spec.flight == "physical":
            row[surface_column(surface, "settle_time_ms")] = times["settle_time_ms"][k]
        row[surface_column(surface, "success_probability")] = probability[k]
        row[surface_column(surface, "success_ci_low")] = low[k]
        if failed:
            errors.append(f"{surface}: {len(failed)} error trials ({failed[0].get('error')})")
    row["error"] = "; ".join(errors) or None
    return row


__all__ = [
    "UNDEFINED_OBJECTIVES",
    "Evaluation",
    "MonteCarloSummary",
    "evaluate_design",
    "metric_columns",
    "monte_carlo_batch",
    "monte_carlo_summary",
    "surface_columns",
    "surface_righted",
    "surface_value",
    "violation_columns",
]
