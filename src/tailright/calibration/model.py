"""What the model predicts for an experiment at given parameter values, through the sweep's batch path.

:func:`predict` evaluates many parameter vectors of many experiments at once: every (experiment, vector)
becomes one point (a Monte-Carlo experiment: ``samples`` points, the same draws at every vector) of the
experiment's sweep (:class:`tailright.calibration.spec.Experiment`), and the points of one experiment run as
one batch through :func:`tailright.sweep.chunk.run_chunk` — in this process, on local workers (joblib/loky,
``jobs``) or on a Dask cluster — so a calibration's simulations are exactly the rows ``tailright sweep``
writes for the same points. Telemetry needs the body angle against time, which only the reference integrator
records (:attr:`tailright.physics.options.SimulationOptions.trajectory`): those runs are
:func:`tailright.physics.api.simulate_righting` on the point's resolved profiles, sampled every millisecond and
followed to rest.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tailright.calibration.spec import Experiment

TRACE_SAMPLE_EVERY = 1e-3
"""Sampling of the simulated body angle compared with telemetry (s); linear interpolation in between."""


@dataclass(frozen=True)
class Prediction:
    """The model's prediction for one experiment at one parameter vector (times in ms)."""

    success_probability: float
    """1 or 0 (a deterministic experiment: did it right), the fraction of trials that righted (Monte-Carlo)."""
    time_ms: float | None
    """The righting time; a Monte-Carlo experiment's mean over the trials that righted; ``None``: none did."""
    trials: int
    reason: str
    """``righted`` or why not (a Monte-Carlo experiment's most common reason)."""
    trace: tuple[Any, Any] | None = None
    """(time s, body angle rad) for telemetry."""


class Runner:
    """Where the batches run: ``jobs`` local processes (1: this one) or a Dask cluster (``backend="dask"``,
    ``scheduler`` an address or ``None`` for a local cluster of ``jobs`` workers)."""

    def __init__(self, jobs: int = 1, backend: str = "local", scheduler: str | None = None):
        self.jobs = max(1, int(jobs))
        self.backend = backend
        self.scheduler = scheduler
        self._client: Any = None
        self._cluster: Any = None
        self.simulations = 0

    def map(self, function: Any, items: Sequence[Any]) -> list[Any]:
        """``[function(*item) for item in items]``, in order, on the runner's workers."""
        if self.backend == "dask":
            client = self._dask()
            futures = client.map(function, *zip(*items, strict=True), pure=False)
            return list(client.gather(futures))
        if self.jobs == 1 or len(items) == 1:
            return [function(*item) for item in items]
        from joblib import Parallel, delayed

        return list(Parallel(n_jobs=self.jobs, backend="loky")(delayed(function)(*item) for item in items))

    def _dask(self) -> Any:
        if self._client is None:
            from tailright.sweep.cluster import dask_client

            self._client, self._cluster = dask_client(self.scheduler, self.jobs)
        return self._client

    def close(self) -> None:
        if self._client is not None:
            self._client.close()
        if self._cluster is not None:
            self._cluster.close()
        self._client = self._cluster = None


def _rows(resolver: Any, batch: Any) -> list[dict[str, Any]]:
    from tailright.sweep.chunk import chunk_rows

    return chunk_rows(resolver, batch)


def _trace(resolver: Any, values: Mapping[str, Any]) -> tuple[Any, Any, bool, float | None, str]:
    """One run with its trajectory: (time s, body angle rad, righted, righting time s, reason)."""
    from tailright.errors import TailrightInputError
    from tailright.physics.api import simulate_righting
    from tailright.sweep.models.terrestrial import simulation_options

    try:
        robot, surface, options = resolver.resolve(values)
    except TailrightInputError as exc:
        return None, None, False, None, f"error: {exc}"
    simulation = dataclasses.replace(
        simulation_options(options), trajectory=True, until="decided", sample_every=TRACE_SAMPLE_EVERY
    )
    result = simulate_righting(robot, surface, simulation)
    righted = result.outcome == "righted" if result.outcome is not None else bool(result.righted)
    trajectory = result.trajectory
    assert trajectory is not None
    return trajectory.time, trajectory.body_angle, righted, result.righting_time, str(result.reason or "righted")


def _batch(experiment: Experiment, vectors: Sequence[Mapping[str, float]]) -> Any:
    """The points of ``experiment`` at the parameter ``vectors`` (path -> SI value each), by column."""
    import numpy as np

    from tailright.sweep.points import PointBatch

    sweep = experiment.sweep
    trials = sweep.trials
    repeat = 1 if trials is None else trials.samples
    count = len(vectors) * repeat
    values: dict[str, list[Any]] = {
        path: [float(v[path]) for v in vectors for _ in range(repeat)] for path in experiment.paths
    }
    if trials is None:
        return PointBatch(0, sweep.point_ids(values, count), values)
    trial = np.tile(np.arange(repeat, dtype=np.int64), len(vectors))
    values.update(zip(trials.paths, trials.columns(trial), strict=True))
    return PointBatch(0, sweep.point_ids(values, count, trials=trial.tolist()), values)


def _split(rows: Sequence[Mapping[str, Any]], jobs: int) -> list[tuple[int, int]]:
    size = max(1, -(-len(rows) // max(1, jobs * 2)))
    return [(start, min(start + size, len(rows))) for start in range(0, len(rows), size)]


def _row_outcome(row: Mapping[str, Any]) -> tuple[bool, float | None, str]:
    """(righted, righting time ms, ``righted`` or why not) of a sweep row (its verdict: the optimiser's
    :func:`~tailright.optimize.objectives.surface_righted`)."""
    from tailright.optimize.objectives import surface_righted

    if row.get("status") != "ok":
        return False, None, "error"
    righted = surface_righted(row)
    time = row.get("righting_time_ms")
    reason = "righted" if righted else str(row.get("reason") or row.get("outcome") or "not_righted")
    return righted, (float(time) if righted and time is not None else None), reason


def predict(
    requests: Sequence[tuple[Experiment, Mapping[str, float]]], runner: Runner, *, traces: bool = True
) -> list[Prediction]:
    """The predictions for ``(experiment, parameter values)`` pairs, in order; ``traces``: also the body angle
    against time for experiments with telemetry."""
    from collections import Counter

    from tailright.sweep.points import PointBatch

    by_experiment: dict[str, list[int]] = {}
    for k, (experiment, _) in enumerate(requests):
        by_experiment.setdefault(experiment.name, []).append(k)
    out: list[Prediction | None] = [None] * len(requests)
    jobs: list[tuple[Any, Any]] = []
    spans: list[tuple[str, int, int]] = []  # (experiment, first row, last row) of each job
    batches: dict[str, Any] = {}
    for name, indexes in by_experiment.items():
        experiment = requests[indexes[0]][0]
        batch = _batch(experiment, [requests[k][1] for k in indexes])
        batches[name] = batch
        for start, stop in _split(batch.point_ids, runner.jobs):
            part = PointBatch(start, batch.point_ids[start:stop], {p: c[start:stop] for p, c in batch.values.items()})
            jobs.append((experiment.sweep.resolver, part))
            spans.append((name, start, stop))
    results = runner.map(_rows, jobs)
    runner.simulations += sum(len(batch) for batch in batches.values())
    rows: dict[str, list[dict[str, Any]]] = {name: [] for name in by_experiment}
    for (name, _, _), part_rows in zip(spans, results, strict=True):
        rows[name].extend(part_rows)
    trace_jobs = []
    trace_index = []
    for name, indexes in by_experiment.items():
        experiment = requests[indexes[0]][0]
        repeat = 1 if experiment.sweep.trials is None else experiment.sweep.trials.samples
        for j, k in enumerate(indexes):
            outcomes = [_row_outcome(r) for r in rows[name][j * repeat : (j + 1) * repeat]]
            righted = [o for o in outcomes if o[0]]
            times = [t for _, t, _ in righted if t is not None]
            reason = (
                "righted"
                if righted and len(righted) == len(outcomes)
                else Counter(o[2] for o in outcomes if not o[0]).most_common(1)[0][0]
            )
            out[k] = Prediction(
                len(righted) / len(outcomes), sum(times) / len(times) if times else None, len(outcomes), reason
            )
            if traces and experiment.telemetry is not None:
                trace_jobs.append((experiment.sweep.resolver, {p: float(requests[k][1][p]) for p in experiment.paths}))
                trace_index.append(k)
    if trace_jobs:
        runner.simulations += len(trace_jobs)
        for k, (time, angle, *_rest) in zip(trace_index, runner.map(_trace, trace_jobs), strict=True):
            prediction = out[k]
            assert prediction is not None
            out[k] = dataclasses.replace(prediction, trace=None if time is None else (time, angle))
    assert all(p is not None for p in out)
    return [p for p in out if p is not None]


__all__ = ["TRACE_SAMPLE_EVERY", "Prediction", "Runner", "predict"]
