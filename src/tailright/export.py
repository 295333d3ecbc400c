"""Tables leaving tailright: CSV and JSON copies of any Parquet table it wrote, and selections of its rows.

Parquet stays the reference (typed columns, the provenance in its schema metadata, what ``table check``
compares). The exports are for spreadsheets, MATLAB and scripts:

* **CSV** (``.csv``): a header row of the column names (units in the names: ``righting_time_ms``), one row
  per table row, empty cells for nulls, floats written in full (``repr``: they read back to the bit). The
  provenance goes to a sidecar ``FILE.csv.json`` (the Parquet table's ``tailright`` metadata, as ``table
  info`` shows it), not into ``#`` comment lines, which spreadsheets and ``readtable`` would read as data.
* **JSON** (``.json``): ``{"metadata": {...}, "columns": [...], "rows": [{...}, ...]}``, nulls as ``null``.

Every write goes through a temporary file and a rename: an existing file is never left half-written.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError

FORMATS: tuple[str, ...] = (".csv", ".json")
"""The export formats, by file suffix."""


def read_frame(path: Path) -> tuple[Any, dict[str, Any]]:
    """A table written by tailright as a pandas DataFrame, and its provenance (``{}`` without any): Parquet,
    or one of its exports (a CSV with its sidecar, read back to the bit; a JSON document)."""
    import pyarrow.parquet as pq

    from tailright.io import METADATA_KEY

    source = str(path)
    if not path.is_file():
        raise TailrightInputError("no such file", source=source)
    if path.suffix.lower() in FORMATS:
        return _read_export(path)
    try:
        table = pq.read_table(path)
    except Exception as exc:  # pyarrow raises ArrowInvalid and friends
        raise TailrightInputError(f"not a Parquet file: {exc}", source=source) from None
    raw = (table.schema.metadata or {}).get(METADATA_KEY)
    metadata = json.loads(raw) if raw is not None else {}
    return table.replace_schema_metadata(None).to_pandas(), metadata


def _read_export(path: Path) -> tuple[Any, dict[str, Any]]:
    import pandas as pd

    try:
        if path.suffix.lower() == ".csv":
            frame = pd.read_csv(path, float_precision="round_trip")
            side = sidecar(path)
            return frame, (json.loads(side.read_text(encoding="utf-8")) if side.is_file() else {})
        document = json.loads(path.read_text(encoding="utf-8"))
        return pd.DataFrame(document["rows"], columns=document["columns"]), document.get("metadata", {})
    except (ValueError, KeyError, TypeError, pd.errors.ParserError) as exc:
        raise TailrightInputError(f"not a table exported by tailright: {exc}", source=str(path)) from None


def select(
    frame: Any, *, columns: Sequence[str] | None = None, where: str | None = None, head: int | None = None
) -> Any:
    """The rows of ``frame`` where the pandas expression ``where`` holds (``DataFrame.query``: ``righted and
    tail_length_cm > 8``), its ``columns`` in that order, the first ``head`` rows."""
    if columns:
        unknown = [c for c in columns if c not in frame.columns]
        if unknown:
            raise TailrightInputError(
                f"no column {unknown[0]!r}; columns: {', '.join(map(str, frame.columns))}", source="--columns"
            )
    if where:
        try:
            mask = frame.eval(where)
        except Exception as exc:  # pandas raises UndefinedVariableError, SyntaxError, TypeError, ...
            message = " ".join(str(exc).split()) or type(exc).__name__
            raise TailrightInputError(f"cannot evaluate {where!r}: {message}", source="--where") from None
        if getattr(getattr(mask, "dtype", None), "kind", None) != "b":
            raise TailrightInputError(
                f"{where!r} is not a condition (true or false per row), e.g. 'righted and tail_length_cm > 8'",
                source="--where",
            )
        frame = frame[mask]
    if columns:
        frame = frame[list(columns)]
    if head is not None:
        frame = frame.head(head)
    return frame


def _cell(value: Any) -> Any:
    """A table cell as JSON: numpy scalars as Python, NaN and missing as None."""
    if value is None:
        return None
    if hasattr(value, "item"):
        value = value.item()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


def _atomically(path: Path, write: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with tmp.open("w", encoding="utf-8", newline="") as handle:
            write(handle)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def _full(value: float) -> str:
    """A float as it reads back to the bit (Python's shortest round-trip ``repr``)."""
    return repr(float(value))


def sidecar(path: Path) -> Path:
    """The provenance file of a CSV export: ``FILE.csv.json``."""
    return path.with_name(path.name + ".json")


def export(frame: Any, metadata: dict[str, Any], out: Path) -> list[Path]:
    """Write ``frame`` to ``out`` as its suffix says (:data:`FORMATS`); returns the files written."""
    suffix = out.suffix.lower()
    if suffix not in FORMATS:
        raise TailrightInputError(
            f"expected a file ending in {' or '.join(FORMATS)}, got {str(out)!r}", source=str(out)
        )
    if suffix == ".csv":
        _atomically(out, lambda handle: frame.to_csv(handle, index=False, float_format=_full, lineterminator="\n"))
        _atomically(sidecar(out), lambda handle: json.dump(metadata, handle, indent=1, default=str))
        return [out, sidecar(out)]
    rows = [{k: _cell(v) for k, v in row.items()} for row in frame.to_dict(orient="records")]
    document = {"metadata": metadata, "columns": [str(c) for c in frame.columns], "rows": rows}
    _atomically(out, lambda handle: json.dump(document, handle, indent=1, default=str))
    return [out]


def write_table(table: Any, path: Path) -> list[Path]:
    """Write a tailright table (pyarrow, its provenance in the schema metadata) to ``path``: Parquet, or as
    its suffix says (:data:`FORMATS`, the provenance beside a CSV); returns the files written."""
    if path.suffix.lower() in FORMATS:
        from tailright.io import METADATA_KEY

        raw = (table.schema.metadata or {}).get(METADATA_KEY)
        return export(table.replace_schema_metadata(None).to_pandas(), json.loads(raw) if raw else {}, path)
    from tailright.io import write_atomically

    write_atomically(table, path)
    return [path]


TABLE_SUFFIXES: tuple[str, ...] = (".parquet", *FORMATS)
"""What a command that writes one table takes as its ``--out``."""


__all__ = ["FORMATS", "TABLE_SUFFIXES", "export", "read_frame", "select", "sidecar", "write_table"]
