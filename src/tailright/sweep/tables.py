"""Sweep tables: Parquet with typed columns and provenance in the schema metadata.

Layout of a table (one row per point, in the spec's point order):

``point_id``, ``point_index``
    the stable id (hash of the canonical inputs and the model version) and the position.
swept inputs
    one column per swept path, units in the name (``tail_length_cm``, ``mu_body``,
    ``surface``, ``initial_slip_cm_s``, ``end_mass_fraction``).
outputs
    the model's row (:attr:`tailright.sweep.models.Model.outputs`), named as in the
    model's JSON (``righted``, ``righting_time_ms``, ``required_torque_mNm``). An output
    with the same name as a swept input is left out (the input column holds it).
``status``, ``error``
    ``ok``, or ``error`` with the exception's message when evaluating the point raised.

The schema metadata holds pandas' own ``pandas`` key (so ``pd.read_parquet`` restores the
dtypes) and a ``tailright`` key: one JSON document with the tailright version, the git
commit, the spec text, the resolved profiles, the solver settings, the library versions
and the start and end time (:func:`read_metadata`). Plain pyarrow, pandas, polars or duckdb
read the tables without tailright.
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

METADATA_KEY = b"tailright"
"""Schema-metadata key of tailright's provenance document."""

ID_COLUMNS: tuple[tuple[str, str], ...] = (("point_id", "string"), ("point_index", "int64"))
STATUS_COLUMNS: tuple[tuple[str, str], ...] = (("status", "string"), ("error", "string"))


def arrow_type(name: str) -> Any:
    """The pyarrow type for one of ``bool``, ``float64``, ``int64``, ``string``."""
    import pyarrow as pa

    return {"bool": pa.bool_(), "float64": pa.float64(), "int64": pa.int64(), "string": pa.string()}[name]


def table_schema(columns: Sequence[tuple[str, str]], metadata: Mapping[str, Any] | None = None) -> Any:
    """A pyarrow schema for ``(name, type)`` columns; with ``metadata``, merged with pandas' key."""
    import pyarrow as pa

    schema = pa.schema([pa.field(name, arrow_type(kind)) for name, kind in columns])
    if metadata is None:
        return schema
    merged = {b"pandas": pandas_metadata(schema)}
    merged[METADATA_KEY] = json.dumps(metadata, sort_keys=True, default=str).encode()
    return schema.with_metadata(merged)


_PANDAS_TYPES: dict[str, tuple[str, str]] = {
    "bool": ("bool", "bool"),
    "double": ("float64", "float64"),
    "int64": ("int64", "int64"),
    "string": ("empty", "object"),
}
"""Arrow type -> (``pandas_type``, ``numpy_type``) of an empty column of that type in a pandas < 3 DataFrame."""


def pandas_metadata(schema: Any) -> bytes:
    """pandas' schema key for ``schema``: what ``pa.Schema.from_pandas`` writes for its empty table as a
    DataFrame (``preserve_index=False``), byte for byte.

    Built from pyarrow's layout of that key without importing pandas (0.2 s, a fifth of a sweep's
    fixed cost) when the installed pandas is 1.x or 2.x, whose empty text columns are ``object``
    columns; with any other pandas, or another column type, pandas itself writes it.
    ``tests/sweep/test_sweep_tables.py`` checks the two agree.
    """
    import pyarrow as pa

    version = _installed_version("pandas")
    types = [_PANDAS_TYPES.get(str(f.type)) for f in schema]
    if version is None or version.split(".")[0] not in ("1", "2") or None in types:
        pandas_schema = pa.Schema.from_pandas(schema.empty_table().to_pandas(), preserve_index=False)
        return (pandas_schema.metadata or {})[b"pandas"]
    columns = [
        {"name": f.name, "field_name": f.name, "pandas_type": kind, "numpy_type": dtype, "metadata": None}
        for f, (kind, dtype) in zip(schema, types, strict=True)
    ]
    return json.dumps(
        {
            "index_columns": [],
            "column_indexes": [],
            "columns": columns,
            "attributes": {},
            "creator": {"library": "pyarrow", "version": pa.__version__},
            "pandas_version": version,
        }
    ).encode("utf8")


def _installed_version(name: str) -> str | None:
    from importlib import metadata

    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return None


Column = Sequence[Any]
"""A table column: a list (``None`` is null) or a numpy array (a masked array for nulls); a float64
column's non-finite values are nulls too."""


def rows_to_columns(rows: Sequence[Mapping[str, Any]]) -> dict[str, list[Any]]:
    """Rows (dicts) as columns, named in the order the rows first use them; a missing key is null."""
    names = dict.fromkeys(name for row in rows for name in row)
    return {name: [row.get(name) for row in rows] for name in names}


def columns_to_rows(columns: Mapping[str, Column]) -> list[dict[str, Any]]:
    """The rows of ``columns`` as a table of them holds them: Python values, ``None`` for a null (a masked
    value, a non-finite float)."""
    import numpy as np

    cells: dict[str, list[Any]] = {}
    for name, column in columns.items():
        if isinstance(column, np.ndarray):
            null = np.ma.getmaskarray(column)
            if column.dtype.kind == "f":
                null = null | ~np.isfinite(np.ma.getdata(column))
            values = np.ma.getdata(column).tolist()
            cells[name] = [None if n else v for v, n in zip(values, null.tolist(), strict=True)]
        else:
            cells[name] = [_clean(v) for v in column]
    count = len(next(iter(cells.values()))) if cells else 0
    return [{name: values[k] for name, values in cells.items()} for k in range(count)]


def scatter(parts: Sequence[tuple[Sequence[int], Mapping[str, Column]]], rows: int) -> dict[str, Column]:
    """Columns of ``rows`` rows from parts that each hold the rows at their positions; null elsewhere.

    Numpy columns of one dtype stay numpy (masked arrays); any other mix becomes lists.
    """
    import numpy as np

    names = dict.fromkeys(name for _, columns in parts for name in columns)
    out: dict[str, Column] = {}
    for name in names:
        pieces = [(positions, columns[name]) for positions, columns in parts if name in columns]
        dtypes = {c.dtype for _, c in pieces if isinstance(c, np.ndarray)}
        if len(dtypes) == 1 and all(isinstance(c, np.ndarray) for _, c in pieces):
            data = np.zeros(rows, dtype=dtypes.pop())
            mask = np.ones(rows, dtype=np.bool_)
            for positions, column in pieces:
                index = np.asarray(positions, dtype=np.intp)
                data[index] = np.ma.getdata(column)
                mask[index] = np.ma.getmaskarray(column)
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


def rows_to_table(rows: Sequence[Mapping[str, Any]], schema: Any) -> Any:
    """Rows (dicts) as a pyarrow table of ``schema``; missing keys are nulls, non-finite floats nulls."""
    return columns_to_table({f.name: [row.get(f.name) for row in rows] for f in schema}, len(rows), schema)


def columns_to_table(columns: Mapping[str, Column], rows: int, schema: Any) -> Any:
    """Columns of ``rows`` values as a pyarrow table of ``schema``; a column not given is all null."""
    import pyarrow as pa

    arrays = [column_array(columns.get(f.name), f.type, rows) for f in schema]
    return pa.Table.from_arrays(arrays, schema=schema)


def column_array(values: Column | None, arrow: Any, rows: int) -> Any:
    """One Arrow column of type ``arrow`` (bool, float64, int64 or string) from ``rows`` values.

    Built from numpy buffers (``pa.Array.from_buffers``): ``pa.array`` imports pandas (0.2 s) the
    first time it runs, to look for pandas objects among its inputs. Values of another Python type
    than the column's (an int in a text column) take ``pa.array``, which converts or refuses them.
    Equal to ``pa.array(values, type=arrow)`` with non-finite floats as nulls.
    """
    import numpy as np
    import pyarrow as pa

    kind = str(arrow)
    if values is None:
        values = [None] * rows
    if isinstance(values, np.ndarray):
        valid = ~np.ma.getmaskarray(values)
        data = np.ma.getdata(values)
        if kind == "double":
            data = data.astype(np.float64, copy=False)
            valid &= np.isfinite(data)
        elif kind in ("int64", "bool"):
            data = data.astype(np.int64 if kind == "int64" else np.bool_, copy=False)
        else:
            return column_array(
                [None if not ok else v for v, ok in zip(data.tolist(), valid, strict=True)], arrow, rows
            )
        return _from_buffers(arrow, data, valid)
    types = set(map(type, values))
    if not types <= _PYTHON_TYPES.get(kind, set()):
        return pa.array([_clean(v) for v in values], type=arrow)
    if type(None) in types:
        valid = np.fromiter((v is not None for v in values), dtype=np.bool_, count=len(values))
    else:
        valid = np.ones(len(values), dtype=np.bool_)
    if kind == "string":
        return _string_array(values, valid)
    if kind == "double":
        data = np.array(values, dtype=np.float64)  # (None -> NaN)
        valid &= np.isfinite(data)
    else:
        data = np.array([0 if v is None else v for v in values], dtype=np.int64 if kind == "int64" else np.bool_)
    return _from_buffers(arrow, data, valid)


_PYTHON_TYPES: dict[str, set[type]] = {
    "double": {float, int, type(None)},
    "int64": {int, type(None)},
    "bool": {bool, type(None)},
    "string": {str, type(None)},
}
"""The Python types :func:`column_array` builds each column type from itself (``None``: null)."""


def _validity(valid: Any) -> tuple[Any, int]:
    """The validity bitmap of ``valid`` (``None`` when nothing is null) and the null count."""
    import numpy as np
    import pyarrow as pa

    nulls = int(valid.size - np.count_nonzero(valid))
    return (pa.py_buffer(np.packbits(valid, bitorder="little")) if nulls else None), nulls


def _from_buffers(arrow: Any, data: Any, valid: Any) -> Any:
    import numpy as np
    import pyarrow as pa

    bitmap, nulls = _validity(valid)
    if data.dtype == np.bool_:
        buffer = pa.py_buffer(np.packbits(data, bitorder="little"))
    else:
        buffer = pa.py_buffer(np.ascontiguousarray(data))
    return pa.Array.from_buffers(arrow, len(data), [bitmap, buffer], null_count=nulls)


def _string_array(values: Sequence[str | None], valid: Any) -> Any:
    import numpy as np
    import pyarrow as pa

    encoded = [b"" if v is None else v.encode("utf-8") for v in values]
    offsets = np.zeros(len(encoded) + 1, dtype=np.int32)
    np.cumsum(np.fromiter(map(len, encoded), dtype=np.int32, count=len(encoded)), out=offsets[1:])
    bitmap, nulls = _validity(valid)
    return pa.Array.from_buffers(
        pa.string(), len(encoded), [bitmap, pa.py_buffer(offsets), pa.py_buffer(b"".join(encoded))], null_count=nulls
    )


def _clean(value: Any) -> Any:
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


PART_OPTIONS: dict[str, Any] = {"use_dictionary": False, "write_statistics": False}
"""``pq.write_table`` options of a sweep's checkpoint parts, which are read back once, whole: no
dictionary pages and no column statistics (a third less time to write and to read, smaller files;
the same values). The assembled table is written with pyarrow's defaults."""


def write_atomically(table: Any, path: Path, **options: Any) -> None:
    """Write a table to ``path`` (``pq.write_table`` ``options``) through a temporary file and a rename:
    never half-written."""
    import pyarrow.parquet as pq

    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        pq.write_table(table, tmp, **options)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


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
# Provenance


def git_commit() -> str | None:
    """The commit of the tailright checkout (``+dirty`` when it has local changes), or ``None``."""
    import subprocess

    here = Path(__file__).resolve().parent
    try:
        commit = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=here, capture_output=True, text=True, timeout=5, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--", ":/src"],
            cwd=here,
            capture_output=True,
            text=True,
            timeout=5,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return f"{commit}+dirty" if dirty else commit or None


def library_versions() -> dict[str, str]:
    """Versions of Python and the libraries that shape the results."""
    import platform
    from importlib import metadata

    versions = {"python": platform.python_version()}
    for name in ("numpy", "scipy", "pandas", "pyarrow", "joblib", "pint", "dask", "distributed"):
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return versions


def read_metadata(path: str | Path) -> dict[str, Any]:
    """The ``tailright`` provenance document of a table (plain pyarrow, no tailright needed to do the same)."""
    import pyarrow.parquet as pq

    source = str(path)
    if not Path(path).is_file():
        raise TailrightInputError("no such file", source=source)
    try:
        schema = pq.read_schema(path)
    except Exception as exc:  # pyarrow raises ArrowInvalid and friends
        raise TailrightInputError(f"not a Parquet file: {exc}", source=source) from None
    raw = (schema.metadata or {}).get(METADATA_KEY)
    if raw is None:
        raise TailrightInputError("no tailright metadata: not a table written by `tailright sweep`", source=source)
    return json.loads(raw)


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
    "METADATA_KEY",
    "Comparison",
    "Difference",
    "Tolerance",
    "assemble",
    "compare_tables",
    "git_commit",
    "library_versions",
    "parse_tolerance",
    "read_metadata",
    "rows_to_table",
    "table_pairs",
    "table_schema",
    "tolerance_for",
    "write_atomically",
]
