"""One chunk of a sweep's points evaluated in a worker: its table's columns (:func:`run_chunk`).

Every backend runs this: the local one (:mod:`tailright.sweep.local`: in this process or in loky workers)
and the Dask one (:mod:`tailright.sweep.cluster`); the parent process (:mod:`tailright.sweep.run`) turns
the columns into the chunk's table and writes every file. :func:`chunk_rows` is the same for callers that
evaluate a few points and read them as rows (``tailright optimize``'s designs).
"""

from __future__ import annotations

from typing import Any

from tailright.io import Column
from tailright.sweep.points import PointBatch, Resolver
from tailright.sweep.tables import rows_to_columns, scatter


def run_chunk(resolver: Resolver, batch: PointBatch) -> dict[str, Column]:
    """Evaluate one chunk of points; its table's columns (ids, swept inputs, outputs, status), by name.

    A point that raises becomes an error row (status ``error``, the exception's message, no
    outputs). Runs in the worker. Pure: the same points give the same columns in any process.
    """
    import numpy as np

    from tailright.sweep.models import MODELS

    model = MODELS[resolver.model_name]
    count = len(batch)
    columns: dict[str, Column] = {
        "point_id": batch.point_ids,
        "point_index": np.arange(batch.start, batch.start + count, dtype=np.int64),
        **batch.trial_columns,
    }
    for axis in resolver.axis_paths:
        columns[axis.column] = axis.display_column(batch.values[axis.path])
    status: list[str] = ["ok"] * count
    error: list[str | None] = [None] * count
    resolved = resolver.resolve_batch(batch.values, count)
    for k, point in enumerate(resolved):
        if isinstance(point, Exception):
            status[k], error[k] = "error", error_message(point)
    positions = [k for k, point in enumerate(resolved) if not isinstance(point, Exception)]
    points = [resolved[k] for k in positions]
    try:
        outputs = model.evaluate_batch(points) if points else {}  # type: ignore[arg-type]
    except Exception:  # one bad point in a batch: evaluate them one by one
        rows: list[dict[str, Any]] = []
        kept: list[int] = []
        for k, (robot, surface, options) in zip(positions, points, strict=True):  # type: ignore[misc]
            try:
                rows.append(model.evaluate(robot, surface, options))
                kept.append(k)
            except Exception as exc:
                status[k], error[k] = "error", error_message(exc)
        positions, outputs = kept, rows_to_columns(rows)
    if len(positions) < count:
        outputs = scatter([(positions, outputs)], count)
    for name, column in outputs.items():
        columns.setdefault(name, column)  # (an output named like a swept input: the input column holds it)
    if batch.trial_columns:
        from tailright.sweep.montecarlo import success

        columns["success"] = success(outputs, status)
    columns["status"], columns["error"] = status, error
    return columns


def chunk_rows(resolver: Resolver, batch: PointBatch) -> list[dict[str, Any]]:
    """:func:`run_chunk`'s table rows, row by row (Python values, ``None`` for null), for callers that
    evaluate a few points and read them as rows (``tailright optimize``'s designs)."""
    from tailright.io import columns_to_rows

    return columns_to_rows(run_chunk(resolver, batch))


def error_message(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def chunk_task(resolver: Resolver, chunk: int, batch: PointBatch) -> tuple[int, dict[str, Column]]:
    """One chunk's columns (the parent turns them into a table and writes it)."""
    return chunk, run_chunk(resolver, batch)


__all__ = ["chunk_rows", "chunk_task", "error_message", "run_chunk"]
