"""Monte-Carlo sweeps: what a successful trial is, and the per-design summary table.

A spec with an ``uncertain:`` block (:mod:`tailright.sweep.uncertain`) runs ``samples`` trials per
design point into the trial table (``--out T.parquet``, one row per trial); :func:`write_summary`
then derives ``T.summary.parquet`` from it (one row per design point, :data:`SUMMARY_STATISTICS`),
written atomically, with the trial table's provenance and ``kind: montecarlo-summary``.

Success (:func:`success`, the one definition): the trial's model outcome is righted — the
``outcome`` column equals ``righted`` where the model reports one (the terrestrial model with
``flight: physical``: the robot ends upright and settled, not just past the upright once), else
the ``righted`` flag (the paper's and the ballistic flight, the aerial model). A trial whose
evaluation raised (status ``error``) has no success value and is left out of ``trials``; the
summary counts it in ``error_trials``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from tailright.sweep.uncertain import wilson_interval

TRIAL_COLUMNS: tuple[tuple[str, str], ...] = (("design_id", "string"), ("design_index", "int64"), ("trial", "int64"))
"""Columns a Monte-Carlo trial table adds after ``point_id``, ``point_index``."""
SUCCESS_COLUMN: tuple[str, str] = ("success", "bool")
"""The trial table's success column (:func:`success`), after the outputs."""
TIMES: tuple[str, ...] = ("righting_time_ms", "settle_time_ms")
"""The trial columns summarised among the successes."""
SUMMARY_STATISTICS: tuple[str, ...] = ("mean", "std", "p05", "p50", "p95")
"""The statistics of each of :data:`TIMES`: the mean, the sample standard deviation (``ddof=1``; NaN below
two successes) and numpy's linear-interpolation percentiles 5, 50 and 95 (NaN without successes, and
wherever the column is absent, e.g. ``settle_time_ms`` outside ``flight: physical``)."""
SUMMARY_KIND = "montecarlo-summary"


def summary_path(out: Path) -> Path:
    """``T.parquet`` -> ``T.summary.parquet`` (``T.csv`` -> ``T.summary.csv``, ``T.json`` -> ``T.summary.json``)."""
    return out.with_name(out.name[: -len(out.suffix)] + ".summary" + out.suffix)


def success(columns: Mapping[str, Sequence[Any]], status: Sequence[str]) -> list[bool | None]:
    """Each trial's success (see the module docstring); ``None`` for an error row."""
    import numpy as np

    outcome = columns.get("outcome")
    righted = columns.get("righted")
    result: list[bool | None] = []
    for k, state in enumerate(status):
        if state != "ok":
            result.append(None)
        elif outcome is not None and outcome[k] is not None:
            result.append(outcome[k] == "righted")
        else:
            value = None if righted is None else righted[k]
            result.append(bool(value) if value is not None and not np.ma.is_masked(value) else False)
    return result


def summary_columns(design_columns: Sequence[tuple[str, str]]) -> list[tuple[str, str]]:
    """The summary table's ``(column, type)`` list: the design, the counts, the success probability
    with its Wilson 95 % interval, then :data:`SUMMARY_STATISTICS` of :data:`TIMES`."""
    columns = [
        ("design_id", "string"),
        ("design_index", "int64"),
        *design_columns,
        ("trials", "int64"),
        ("successes", "int64"),
        ("error_trials", "int64"),
        ("success_probability", "float64"),
        ("success_ci_low", "float64"),
        ("success_ci_high", "float64"),
    ]
    columns += [(f"{time}_{stat}", "float64") for time in TIMES for stat in SUMMARY_STATISTICS]
    return columns


def summarize(trials: Any, design_columns: Sequence[tuple[str, str]]) -> dict[str, list[Any]]:
    """The summary's columns from the trial table ``trials`` (a pyarrow table), one row per design."""
    import numpy as np

    data = {name: trials.column(name).to_pylist() for name in trials.column_names}
    index = np.asarray(data["design_index"], dtype=np.int64)
    designs = np.unique(index)
    ok = np.array([s == "ok" for s in data["status"]])
    won = np.array([bool(s) for s in data["success"]]) & ok
    first = {d: int(np.flatnonzero(index == d)[0]) for d in designs.tolist()}
    out: dict[str, list[Any]] = {
        "design_id": [data["design_id"][first[d]] for d in designs.tolist()],
        "design_index": designs.tolist(),
    }
    for name, _ in design_columns:
        out[name] = [data[name][first[d]] for d in designs.tolist()]
    counted = [int(np.count_nonzero(ok & (index == d))) for d in designs.tolist()]
    wins = [int(np.count_nonzero(won & (index == d))) for d in designs.tolist()]
    out["trials"], out["successes"] = counted, wins
    out["error_trials"] = [int(np.count_nonzero(~ok & (index == d))) for d in designs.tolist()]
    with np.errstate(invalid="ignore", divide="ignore"):
        out["success_probability"] = (np.array(wins, dtype=float) / np.array(counted, dtype=float)).tolist()
    low, high = wilson_interval(wins, counted)
    out["success_ci_low"], out["success_ci_high"] = low.tolist(), high.tolist()
    for time in TIMES:
        values = np.array([np.nan if v is None else v for v in data.get(time, [None] * len(index))], dtype=float)
        stats: dict[str, list[float]] = {stat: [] for stat in SUMMARY_STATISTICS}
        for d in designs.tolist():
            x = values[won & (index == d)]
            x = x[np.isfinite(x)]
            stats["mean"].append(float(np.mean(x)) if x.size else np.nan)
            stats["std"].append(float(np.std(x, ddof=1)) if x.size > 1 else np.nan)
            for stat, q in (("p05", 5), ("p50", 50), ("p95", 95)):
                stats[stat].append(float(np.percentile(x, q)) if x.size else np.nan)
        for stat, column in stats.items():
            out[f"{time}_{stat}"] = column
    return out


def write_summary(out: Path, design_columns: Sequence[tuple[str, str]], target: Path | None = None) -> Path:
    """Derive ``T.summary.parquet`` (or ``target``: a CSV/JSON one by its suffix, :func:`tailright.export.write_table`)
    from the trial table ``out`` (atomically); returns its path.

    Its metadata is the trial table's provenance with ``kind: montecarlo-summary``, ``trial_table``
    (the file name), ``row_key: design_id`` (what ``tailright table check`` matches rows on) and
    ``input_columns`` the design columns.
    """
    import pyarrow.parquet as pq

    from tailright.export import write_table
    from tailright.io import columns_to_table, read_metadata, table_schema

    metadata = dict(read_metadata(out))
    trials = pq.ParquetFile(out).read()
    columns = summarize(trials, design_columns)
    target = summary_path(out) if target is None else target
    trial_table = summary_path_inverse(target)
    metadata.update(
        kind=SUMMARY_KIND,
        trial_table=trial_table,
        row_key="design_id",
        input_columns=[name for name, _ in design_columns],
    )
    schema = table_schema(summary_columns(design_columns), metadata)
    write_table(columns_to_table(columns, len(columns["design_id"]), schema), target)
    return target


def summary_path_inverse(summary: Path) -> str:
    """The trial table's file name of a summary ``T.summary.EXT``: ``T.EXT``."""
    stem = summary.name[: -len(summary.suffix)]
    return stem[: -len(".summary")] + summary.suffix if stem.endswith(".summary") else summary.name


__all__ = [
    "SUCCESS_COLUMN",
    "SUMMARY_KIND",
    "SUMMARY_STATISTICS",
    "TIMES",
    "TRIAL_COLUMNS",
    "success",
    "summarize",
    "summary_columns",
    "summary_path",
    "write_summary",
]
