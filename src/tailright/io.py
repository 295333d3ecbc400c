"""Parquet tables with typed columns and provenance, for every table tailright writes.

Sweep tables (:mod:`tailright.sweep.tables`), trajectory files (:mod:`tailright.trajectories`), study
results (:mod:`tailright.optimize.results`), the motor-sizing table and the exports
(:mod:`tailright.export`) are built and written with these helpers:

* a schema of ``(name, type)`` columns (``bool``, ``float64``, ``int64``, ``string``), whose metadata
  holds pandas' own ``pandas`` key (so ``pd.read_parquet`` restores the dtypes) and a ``tailright`` key:
  one JSON document of provenance (:func:`table_schema`, :func:`read_metadata`);
* columns (lists, or numpy arrays, masked for nulls; non-finite floats are nulls) or rows as pyarrow
  tables of that schema, and back as rows (:func:`columns_to_table`, :func:`rows_to_table`,
  :func:`columns_to_rows`);
* an atomic write (:func:`write_atomically`) and the provenance's parts: the git commit and the
  library versions (:func:`git_commit`, :func:`library_versions`).

Plain pyarrow, pandas, polars or duckdb read the tables without tailright.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, TypeAlias, Union

from tailright.errors import TailrightInputError

if TYPE_CHECKING:
    import numpy as np

METADATA_KEY = b"tailright"
"""Schema-metadata key of tailright's provenance document."""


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
    known = [t for t in types if t is not None]  # every one of them, by the test above
    columns = [
        {"name": f.name, "field_name": f.name, "pandas_type": kind, "numpy_type": dtype, "metadata": None}
        for f, (kind, dtype) in zip(schema, known, strict=True)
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


Column: TypeAlias = Union[Sequence[Any], "np.ndarray"]
"""A table column: a list (``None`` is null) or a numpy array (a masked array for nulls); a float64
column's non-finite values are nulls too."""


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


def write_text_atomically(text: str, path: Path) -> None:
    """Write ``text`` (UTF-8) to ``path`` through a temporary file and a rename: a half-written file never
    replaces a previous one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text, encoding="utf-8")
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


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


__all__ = [
    "METADATA_KEY",
    "Column",
    "arrow_type",
    "column_array",
    "columns_to_rows",
    "columns_to_table",
    "git_commit",
    "library_versions",
    "pandas_metadata",
    "read_metadata",
    "rows_to_table",
    "table_schema",
    "write_atomically",
    "write_text_atomically",
]
