"""Sweep tables: Parquet with typed columns and provenance in the schema metadata.

Layout of a table (one row per point, in the spec's point order):

``point_id``, ``point_index``
    the stable id (hash of the canonical inputs and the model version) and the position.
swept inputs
    one column per swept path, units in the name (``tail_length_cm``, ``mu_body``,
    ``surface``, ``initial_slip_cm_s``, ``end_mass_fraction``).
outputs
    the model's row (:attr:`tailright.sweep.models.model.Model.outputs`), named as in the
    model's JSON (``righted``, ``righting_time_ms``, ``required_torque_mNm``). An output
    with the same name as a swept input is left out (the input column holds it).
``status``, ``error``
    ``ok``, or ``error`` with the exception's message when evaluating the point raised.

The schema metadata holds pandas' own ``pandas`` key (so ``pd.read_parquet`` restores the
dtypes) and a ``tailright`` key: one JSON document with the tailright version, the git
commit, the spec text, the resolved profiles, the solver settings, the library versions
and the start and end time (:func:`tailright.io.read_metadata`). Plain pyarrow, pandas, polars
or duckdb read the tables without tailright.

The typed columns, the schema and its metadata, the atomic writes and the provenance's parts are
:mod:`tailright.io`'s, shared with every other table tailright writes; here are a sweep table's own
columns, the chunk columns' scattering, the assembly of the checkpoint parts, and the comparison of
two tables (``tailright table check``).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.io import Column, read_metadata

ID_COLUMNS: tuple[tuple[str, str], ...] = (("point_id", "string"), ("point_index", "int64"))
STATUS_COLUMNS: tuple[tuple[str, str], ...] = (("status", "string"), ("error", "string"))


def rows_to_columns(rows: Sequence[Mapping[str, Any]]) -> dict[str, list[Any]]:
    """Rows (dicts) as columns, named in the order the rows first use them; a missing key is null."""
    names = dict.fromkeys(name for row in rows for name in row)
    return {name: [row.get(name) for row in rows] for name in names}


def scatter(parts: Sequence[tuple[Sequence[int], Mapping[str, Column]]], rows: int) -> dict[str, Column]:
    """Columns of ``rows`` rows from parts that each hold the rows at their positions; null elsewhere.

    Numpy columns of one dtype stay numpy (masked arrays); any other mix becomes lists.
    """
    import numpy as np

    names = dict.fromkeys(name for _, columns in parts for name in columns)
    out: dict[str, Column] = {}
    for name in names:
        pieces = [(positions, columns[name]) for positions, columns in parts if name in columns]
        arrays = [(positions, c) for positions, c in pieces if isinstance(c, np.ndarray)]
        dtypes = {c.dtype for _, c in arrays}
        if len(dtypes) == 1 and len(arrays) == len(pieces):
            data = np.zeros(rows, dtype=dtypes.pop())
            mask = np.ones(rows, dtype=np.bool_)
            for positions, array in arrays:
                index = np.asarray(positions, dtype=np.intp)
                data[index] = np.ma.getdata(array)
                mask[index] = np.ma.getmaskarray(array)
            out[name] = np.ma.array(data, mask=mask)
            continue
        full: list[Any] = [None] * rows
        for positions, column in pieces:
            for position, value in zip(
                positions, column.tolist() if isinstance(column, np.ndarray) else column, strict=True
            ):
                full[position] = value
        out[name] = full
    return out


PART_OPTIONS: dict[str, Any] = {"use_dictionary": False, "write_statistics": False}
"""``pq.write_table`` options of a sweep's checkpoint parts, which are read back once, whole: no
dictionary pages and no column statistics (a third less time to write and to read, smaller files;
the same values). The assembled table is written with pyarrow's defaults."""


def assemble(parts: Iterable[Path], path: Path, schema: Any, in_memory: Mapping[Path, Any] | None = None) -> int:
    """Stream the part files into one table at ``path`` (atomically); returns the row count.

    Parts are read one at a time, so memory stays flat however many points the sweep has;
    ``in_memory`` holds tables of some parts already in memory (written by this process), which
    are used instead of reading their files back.
    """
    import pyarrow.parquet as pq

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    rows = 0
    try:
        with pq.ParquetWriter(tmp, schema) as writer:
            for part in parts:
                table = (in_memory or {}).get(part)
                if table is None:
                    table = pq.ParquetFile(part).read()  # (pq.read_table imports pandas)
                if not table.schema.equals(schema, check_metadata=False):  # (a cast imports pyarrow.compute)
                    table = table.cast(schema)
                rows += table.num_rows
                writer.write_table(table)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    return rows


# --------------------------------------------------------------------------------------
# Comparing tables


@dataclass(frozen=True)
class Tolerance:
    """``|fresh - reference| <= abs + rel * |reference|``."""

    abs: float = 1e-6
    rel: float = 1e-6

    def accepts(self, fresh: float, reference: float) -> bool:
        return abs(fresh - reference) <= self.abs + self.rel * abs(reference)


DEFAULT_TOLERANCES: dict[str, Tolerance] = {
    "_ms": Tolerance(abs=1e-3, rel=1e-6),
    "_deg": Tolerance(abs=1e-6, rel=1e-6),
    "_mNm": Tolerance(abs=1e-6, rel=1e-6),
    "_J": Tolerance(abs=1e-9, rel=1e-6),
}
"""Default tolerances by column-name suffix; other float columns use :class:`Tolerance`'s defaults.

Strings, booleans and integers must match exactly.
"""


_SAMPLED = Tolerance(abs=2e-3, rel=0.0)
COLUMN_TOLERANCES: dict[str, Tolerance] = {
    # force statistics are maxima/minima over the solver's samples (its step ends and midpoints),
    # so they move with the step sequence: fractions of weight to 0.2 %, the peak's time to 1 ms
    "body_normal_peak": _SAMPLED,
    "body_normal_peak_ms": Tolerance(abs=1.0, rel=0.0),
    "body_tangential_min": _SAMPLED,
    "body_tangential_max": _SAMPLED,
    "tail_normal_min": _SAMPLED,
    "tail_normal_max": _SAMPLED,
    "tail_tangential_min": _SAMPLED,
    "tail_tangential_max": _SAMPLED,
}
"""Tolerances of particular columns (before the suffix defaults)."""

EVENT_TIME_TOLERANCE = Tolerance(abs=1e-3, rel=0.0)
"""``events`` (JSON text) match when their causes and modes are equal and their times within this (ms)."""


def tolerance_for(column: str, overrides: Mapping[str, Tolerance] | None = None) -> Tolerance:
    """The tolerance of ``column``: an override, else its column or suffix default, else the general default."""
    if overrides and column in overrides:
        return overrides[column]
    if column in COLUMN_TOLERANCES:
        return COLUMN_TOLERANCES[column]
    for suffix, tol in DEFAULT_TOLERANCES.items():
        if column.endswith(suffix):
            return tol
    return Tolerance()


def parse_tolerance(text: str) -> tuple[str, Tolerance]:
    """``"righting_time_ms=0.5"`` (absolute) or ``"required_torque_mNm=0:1e-3"`` (absolute:relative)."""
    if "=" not in text:
        raise TailrightInputError(f"expected COLUMN=ABS or COLUMN=ABS:REL, got {text!r}", source="--tol")
    column, value = (p.strip() for p in text.split("=", 1))
    try:
        parts = [float(v) for v in value.split(":")]
    except ValueError:
        raise TailrightInputError(f"expected numbers, got {value!r}", source="--tol", key=column) from None
    if len(parts) > 2 or any(p < 0 or not math.isfinite(p) for p in parts):
        raise TailrightInputError(f"expected ABS or ABS:REL, non-negative, got {value!r}", source="--tol", key=column)
    return column, Tolerance(abs=parts[0], rel=parts[1] if len(parts) == 2 else 0.0)


@dataclass
class Difference:
    """One differing cell (or a missing/extra row when ``column`` is ``"(row)"``)."""

    point_id: str
    inputs: dict[str, Any]
    column: str
    fresh: Any
    reference: Any


@dataclass
class Comparison:
    """The result of comparing a fresh table with its reference."""

    fresh: str
    reference: str
    rows: int = 0
    differences: list[Difference] = field(default_factory=list)
    problems: list[str] = field(default_factory=list)
    """Table-level mismatches: columns missing or extra, a different model."""
    notes: list[str] = field(default_factory=list)
    """Why rows may not match (a different model version or spec); not failures by themselves."""

    @property
    def missing_rows(self) -> int:
        """Reference rows with no fresh row of the same ``point_id``."""
        return sum(1 for d in self.differences if d.column == "(row)" and d.fresh is None)

    @property
    def extra_rows(self) -> int:
        """Fresh rows with no reference row of the same ``point_id``."""
        return sum(1 for d in self.differences if d.column == "(row)" and d.reference is None)

    @property
    def ok(self) -> bool:
        return not self.differences and not self.problems


_SKIP_COLUMNS = {"point_index", "design_index"}


def compare_tables(
    fresh: str | Path, reference: str | Path, tolerances: Mapping[str, Tolerance] | None = None
) -> Comparison:
    """Compare ``fresh`` with ``reference`` row by row (matched on ``point_id``, or the metadata's ``row_key``:
    a Monte-Carlo summary's ``design_id``), column by column."""
    import pyarrow.parquet as pq

    result = Comparison(str(fresh), str(reference))
    fresh_meta, reference_meta = read_metadata(fresh), read_metadata(reference)  # clear errors if not tables
    result.notes = _provenance_notes(fresh_meta, reference_meta)
    fresh_table = pq.read_table(fresh)
    reference_table = pq.read_table(reference)
    fresh_cols, ref_cols = set(fresh_table.column_names), set(reference_table.column_names)
    for name in sorted(ref_cols - fresh_cols):
        result.problems.append(f"column {name!r} is missing from the fresh table")
    for name in sorted(fresh_cols - ref_cols):
        result.problems.append(f"column {name!r} is new (not in the reference)")
    input_columns = reference_meta.get("input_columns", [])
    key = reference_meta.get("row_key", "point_id")  # (a Monte-Carlo summary: design_id)
    fresh_rows = {r.get(key): r for r in fresh_table.to_pylist()}
    ref_rows = {r[key]: r for r in reference_table.to_pylist()}
    result.rows = len(ref_rows)
    for pid, ref in ref_rows.items():
        inputs = {c: ref.get(c) for c in input_columns}
        new = fresh_rows.get(pid)
        if new is None:
            result.differences.append(Difference(pid, inputs, "(row)", None, "present"))
            continue
        for column in reference_table.column_names:
            if column in _SKIP_COLUMNS or column not in fresh_cols:
                continue
            a, b = new.get(column), ref.get(column)
            if column == "events" and isinstance(a, str) and isinstance(b, str):
                same = _same_events(a, b, (tolerances or {}).get(column, EVENT_TIME_TOLERANCE))
            else:
                same = _same(a, b, tolerance_for(column, tolerances))
            if not same:
                result.differences.append(Difference(pid, inputs, column, a, b))
    for pid, new in fresh_rows.items():
        if pid not in ref_rows:
            inputs = {c: new.get(c) for c in input_columns}
            result.differences.append(Difference(pid, inputs, "(row)", "present", None))
    return result


def _provenance_notes(fresh: Mapping[str, Any], reference: Mapping[str, Any]) -> list[str]:
    """What differs in how the two tables were made that explains unmatched rows.

    A point's id hashes the model version, the profiles and the point's inputs, so a new model
    version or a changed profile gives every point a new id, and a changed axis new points.
    """
    notes = []
    if fresh.get("model") != reference.get("model"):
        notes.append(f"different models: {fresh.get('model')} (fresh) vs {reference.get('model')} (reference)")
    elif fresh.get("model_version") != reference.get("model_version"):
        notes.append(
            f"model version {fresh.get('model_version')} (fresh) vs {reference.get('model_version')} (reference): "
            "point ids include the model version, so no row can match"
        )
    if fresh.get("spec_fingerprint") != reference.get("spec_fingerprint"):
        notes.append(
            f"made from different specs (fingerprint {fresh.get('spec_fingerprint')} vs "
            f"{reference.get('spec_fingerprint')}): different axes, profiles or options give different points"
        )
    return notes


def _same_events(a: str, b: str, tol: Tolerance) -> bool:
    """Event lists (JSON) with equal causes and modes and times within ``tol`` (ms)."""
    try:
        fresh, reference = json.loads(a), json.loads(b)
    except ValueError:
        return a == b
    if len(fresh) != len(reference):
        return False
    for x, y in zip(fresh, reference, strict=True):
        if {k: v for k, v in x.items() if k != "t_ms"} != {k: v for k, v in y.items() if k != "t_ms"}:
            return False
        if not tol.accepts(float(x["t_ms"]), float(y["t_ms"])):
            return False
    return True


def _same(a: Any, b: Any, tol: Tolerance) -> bool:
    if a is None or b is None:
        return a is None and b is None
    if isinstance(a, float) and isinstance(b, float):
        if math.isnan(a) or math.isnan(b):
            return math.isnan(a) and math.isnan(b)
        return tol.accepts(a, b)
    return bool(a == b)


def table_pairs(fresh: Path, reference: Path) -> list[tuple[Path, Path]]:
    """``(fresh, reference)`` file pairs: two files, or two folders matched by ``*.parquet`` name."""
    if fresh.is_dir() != reference.is_dir():
        raise TailrightInputError("give two tables or two folders of tables", source=str(fresh))
    if not fresh.is_dir():
        return [(fresh, reference)]
    references = sorted(reference.glob("*.parquet"))
    if not references:
        raise TailrightInputError("no *.parquet tables in this folder", source=str(reference))
    return [(fresh / r.name, r) for r in references]


__all__ = [
    "DEFAULT_TOLERANCES",
    "ID_COLUMNS",
    "PART_OPTIONS",
    "STATUS_COLUMNS",
    "Comparison",
    "Difference",
    "Tolerance",
    "assemble",
    "compare_tables",
    "parse_tolerance",
    "rows_to_columns",
    "scatter",
    "table_pairs",
    "tolerance_for",
]
