"""Run a sensitivity study: the design through the sweep runner, then the indices of each output.

:func:`run_sensitivity` runs the design's sweep (:attr:`~tailright.sensitivity.spec.SensitivitySpec.sweep`)
with :func:`tailright.sweep.run.run_sweep` into a Parquet table (jobs, checkpoints, ``resume`` and
provenance as for any sweep; resuming a complete table re-reads it without computing anything), reads
back the columns it needs and hands them to :func:`analyze`.

The design must be complete (SALib's estimators use every row in the sampler's order):

* a point whose status is ``error`` is an error listing the point ids (the table keeps them);
* a time output (``righting_time_ms``, ``settle_time_ms``, ...) where a point did not right has no
  value there, and is an error saying how many and which points, pointing to the ``success`` output
  or narrower ranges. No value is made up for them (a censored time would be a different function
  of the inputs, and its indices would mostly measure where the censoring sits).

``success`` is 1 where the robot rights (the physical maneuver's ``outcome`` is ``righted``; under the
other flight rules ``righted``) and 0 elsewhere: its indices apportion the variance of the success
indicator, i.e. which inputs decide whether the robot rights.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.sensitivity.indices import DEFAULT_RESAMPLES, IncompleteDesign, OutputIndices, indices
from tailright.sensitivity.spec import SensitivitySpec

SUCCESS = "success"
"""The output that is 1 where the robot rights and 0 where it does not."""
DEFAULT_OUTPUTS: dict[str, tuple[str, ...]] = {
    "terrestrial": ("righting_time_ms", "settle_time_ms", SUCCESS),
    "aerial": ("righting_time_ms", SUCCESS),
    "quasi-static": ("required_torque_mNm",),
}
"""Outputs analysed when none is named (those a spec's table has: ``settle_time_ms`` needs ``flight: physical``)."""
RIGHTED_ONLY: tuple[str, ...] = ("righting_time_ms", "settle_time_ms")
"""Outputs that mean something only where the robot rights: the time it first reaches 180 deg in a run that
stays upright, the time a righted robot comes to rest. Elsewhere they are undefined, whatever the table holds
(a stalled or propped robot has a rest time too, which is not a settle time of a righting)."""
NUMERIC_TYPES: tuple[str, ...] = ("float64", "int64", "bool")
SHOWN_IDS = 10
"""Point ids an error lists before ``and N more``."""


@dataclass(frozen=True)
class SensitivityResult:
    """The indices of every output analysed, and the design they come from."""

    outputs: dict[str, OutputIndices]
    paths: tuple[str, ...]
    samples: int
    points: int
    second_order: bool = False
    skipped: dict[str, str] = field(default_factory=dict)
    """Default outputs left out, each with why (a time undefined where a point did not right)."""

    def to_dict(self) -> dict[str, Any]:
        """``{"outputs": {OUTPUT: {PATH: {"S1", "S1_conf", "ST", "ST_conf"}}}}`` (``None``: undefined); with
        second-order indices also ``{"second_order": {OUTPUT: {"PATH_A,PATH_B": {"S2", "S2_conf"}}}}``."""
        data: dict[str, Any] = {
            "outputs": {
                name: {path: values.as_dict() for path, values in found.paths.items()}
                for name, found in self.outputs.items()
            }
        }
        if self.second_order:
            data["second_order"] = {
                name: {f"{a},{b}": {"S2": s2, "S2_conf": conf} for (a, b), (s2, conf) in found.second_order.items()}
                for name, found in self.outputs.items()
            }
        return data


def output_names(spec: SensitivitySpec) -> list[str]:
    """Every output a spec's design can be analysed for: its table's numeric outputs, and ``success``."""
    from tailright.sweep.run import option_sets

    taken = set(spec.base.input_columns)  # (an output named like a swept input: the column holds the input)
    names = [
        name
        for name, kind in spec.base.model.table_outputs(option_sets(spec.base))
        if kind in NUMERIC_TYPES and name not in taken
    ]
    return [*names, SUCCESS] if "righted" in names else names


def default_outputs(spec: SensitivitySpec) -> list[str]:
    """:data:`DEFAULT_OUTPUTS` of the spec's model that its table has."""
    available = output_names(spec)
    return [name for name in DEFAULT_OUTPUTS.get(spec.base.model.name, ()) if name in available]


_SELECTED_BY = {
    "_is_physical": "options: {flight: physical} in the spec",
    "_is_rolled": "options: {roll: downhill} or {roll: best} in the spec",
}
"""What selects a conditional output group of the terrestrial model (:attr:`Model.conditional`), in words."""


def check_outputs(spec: SensitivitySpec, names: Sequence[str] | None) -> list[str]:
    """The outputs to analyse (``names``, or the defaults), each checked; an unknown one is an error."""
    if not names:
        chosen = default_outputs(spec)
        if not chosen:
            raise TailrightInputError(
                f"name the outputs of the {spec.base.model.name} model to analyse", source="--output"
            )
        return chosen
    available = output_names(spec)
    chosen = []
    for name in names:
        if name not in available:
            selector = next((when for when, extra in spec.base.model.conditional if name in dict(extra)), None)
            if selector is not None:
                needs = _SELECTED_BY.get(
                    getattr(selector, "__name__", ""),
                    "the model options that select it in the spec (the sweep spec reference)",
                )
                raise TailrightInputError(
                    f"{name!r} is not an output of this spec: it needs {needs}", source="--output"
                )
            close = difflib.get_close_matches(name, available, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise TailrightInputError(
                f"unknown output {name!r}{hint}; outputs: {', '.join(available)}", source="--output"
            )
        if name not in chosen:
            chosen.append(name)
    return chosen


def needed_columns(spec: SensitivitySpec, outputs: Sequence[str]) -> list[str]:
    """The table columns :func:`analyze` reads for ``outputs``."""
    columns = ["point_id", "point_index", "status", "error"]
    from tailright.sweep.run import option_sets

    table = dict(spec.base.model.table_outputs(option_sets(spec.base)))
    verdicts = [c for c in ("righted", "outcome", "reason") if c in table]
    return list(dict.fromkeys([*columns, *verdicts, *(o for o in outputs if o != SUCCESS)]))


def analyze(
    spec: SensitivitySpec,
    table: Mapping[str, Sequence[Any]],
    outputs: Sequence[str],
    *,
    resamples: int = DEFAULT_RESAMPLES,
    where: str | None = None,
    skip_undefined: bool = False,
) -> SensitivityResult:
    """The indices of ``outputs`` from the design's table (columns by name, rows in point order).

    ``where`` names the table in the errors. Raises a one-line :class:`TailrightInputError` when a
    point failed, or when a time output is undefined at points that did not right (:data:`RIGHTED_ONLY`
    outputs are undefined wherever the robot does not right); with ``skip_undefined`` (the default outputs)
    such an output is left out instead, its reason in ``skipped``.
    """
    import numpy as np

    source = where or spec.source
    count = len(table["point_id"])
    if count != spec.count or list(table["point_index"]) != list(range(spec.count)):
        raise TailrightInputError(f"holds {count} points, not the design's {spec.count}", source=source)
    ids = list(table["point_id"])
    failed = [k for k, status in enumerate(table["status"]) if status != "ok"]
    if failed:
        first = table["error"][failed[0]]
        raise TailrightInputError(
            f"{_counted(failed, count)} failed (status error), and SALib's estimators need every point of the "
            f"design: point ids {_listing(ids, failed)}; the first: {first}. Narrow the ranges (or fix the "
            "profiles) and run again",
            source=source,
        )
    righted = np.asarray(_success(table), dtype=bool)
    found: dict[str, OutputIndices] = {}
    skipped: dict[str, str] = {}
    for output in outputs:
        values = righted.astype(float) if output == SUCCESS else _floats(table[output])
        if output in RIGHTED_ONLY:
            values = [v if ok else float("nan") for v, ok in zip(values, righted.tolist(), strict=True)]
        try:
            found[output] = indices(
                spec.problem, output, values, second_order=spec.second_order, resamples=resamples, seed=spec.seed
            )
        except IncompleteDesign as exc:
            not_righted = [k for k in exc.rows if not righted[k]]
            if len(not_righted) == len(exc.rows):
                reasons = _reasons(table, not_righted)
                if skip_undefined:
                    skipped[output] = f"{_counted(not_righted, count)} did not right{reasons}"
                    continue
                raise TailrightInputError(
                    f"{_counted(not_righted, count)} did not right{reasons}, so {output} is undefined there: "
                    f"point ids {_listing(ids, not_righted)}; analyse whether it rights (--output success) "
                    "or narrow the ranges so that every point rights",
                    source=source,
                ) from None
            raise TailrightInputError(
                f"{output} has no value at {_counted(exc.rows, count)}: point ids {_listing(ids, exc.rows)}",
                source=source,
            ) from None
    return SensitivityResult(found, spec.problem.paths, spec.samples, spec.count, spec.second_order, skipped)


def read_design_table(spec: SensitivitySpec, path: Path, outputs: Sequence[str]) -> dict[str, list[Any]]:
    """The columns :func:`analyze` needs, from the table at ``path``, in point order."""
    import pyarrow as pa
    import pyarrow.compute as pc
    import pyarrow.parquet as pq

    if path.suffix == ".parquet":
        table = pq.read_table(path, columns=needed_columns(spec, outputs))
    else:  # a CSV or JSON design table (tailright.export)
        from tailright.export import read_frame

        frame = read_frame(path)[0][needed_columns(spec, outputs)]
        table = pa.Table.from_pandas(frame, preserve_index=False)
    table = table.take(pc.sort_indices(table, sort_keys=[("point_index", "ascending")]))
    return {name: table.column(name).to_pylist() for name in table.column_names}


def run_sensitivity(
    spec: SensitivitySpec,
    out: Path,
    outputs: Sequence[str],
    *,
    resamples: int = DEFAULT_RESAMPLES,
    on_progress: Callable[[int, int], None] | None = None,
    skip_undefined: bool = False,
    **sweep_options: Any,
) -> tuple[Any, SensitivityResult]:
    """Evaluate the design into the table ``out`` (:func:`~tailright.sweep.run.run_sweep`, with
    ``sweep_options``: ``jobs``, ``resume``, ``force``, ...) and analyse ``outputs`` (``skip_undefined``:
    :func:`analyze`'s): ``(sweep report, result)``."""
    from tailright.sweep.run import run_sweep

    report = run_sweep(spec.sweep, out, on_progress=on_progress, **sweep_options)
    table = read_design_table(spec, out, outputs)
    return report, analyze(spec, table, outputs, resamples=resamples, where=str(out), skip_undefined=skip_undefined)


def _success(table: Mapping[str, Sequence[Any]]) -> list[bool]:
    """Whether each point rights: the physical maneuver's ``outcome``, else ``righted`` (no column: all)."""
    if "outcome" in table:
        return [outcome == "righted" for outcome in table["outcome"]]
    if "righted" in table:
        return [bool(r) for r in table["righted"]]
    return [True] * len(table["point_id"])


def _floats(column: Sequence[Any]) -> list[float]:
    return [float("nan") if v is None else float(v) for v in column]


def _reasons(table: Mapping[str, Sequence[Any]], rows: Sequence[int]) -> str:
    """`` (reason: count, ...)`` of the points ``rows`` that did not right, most frequent first."""
    from collections import Counter

    column = table.get("outcome") or table.get("reason")
    if column is None:
        return ""
    counts = Counter(str(column[k]) for k in rows)
    return " (" + ", ".join(f"{reason}: {n}" for reason, n in counts.most_common()) + ")"


def _counted(rows: Sequence[int], count: int) -> str:
    return f"{len(rows)} of {count} points"


def _listing(ids: Sequence[str], rows: Sequence[int]) -> str:
    shown = ", ".join(ids[k] for k in rows[:SHOWN_IDS])
    more = len(rows) - SHOWN_IDS
    return shown + (f" and {more} more (the table's point_id column)" if more > 0 else "")


__all__ = [
    "DEFAULT_OUTPUTS",
    "SUCCESS",
    "SensitivityResult",
    "analyze",
    "check_outputs",
    "default_outputs",
    "needed_columns",
    "output_names",
    "read_design_table",
    "run_sensitivity",
]
