"""Parquet tables (tailright.io): Arrow columns from numpy buffers and pandas' schema key, both without
importing pandas."""

from __future__ import annotations

import json
import math

import numpy as np
import pyarrow as pa
import pytest
from hypothesis import given
from hypothesis import strategies as st

from tailright.io import column_array, columns_to_table, pandas_metadata, rows_to_table, table_schema

pa.array([0])  # (pa.array imports pandas the first time: here, not inside a timed example)

KINDS = {"bool": pa.bool_(), "float64": pa.float64(), "int64": pa.int64(), "string": pa.string()}
VALUES = {
    "bool": st.booleans(),
    "float64": st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-(2**53), 2**53)),
    "int64": st.integers(-(2**63), 2**63 - 1),
    "string": st.text(max_size=12),
}


def _reference(values: list, kind: str) -> pa.Array:
    """``pa.array`` of the values, non-finite floats as nulls (what the tables always held)."""
    clean = [None if isinstance(v, float) and not math.isfinite(v) else v for v in values]
    return pa.array(clean, type=KINDS[kind])


@given(
    case=st.sampled_from(sorted(KINDS)).flatmap(
        lambda kind: st.tuples(st.just(kind), st.lists(st.one_of(st.none(), VALUES[kind]), max_size=40))
    )
)
def test_a_column_of_python_values_equals_pa_array(case: tuple[str, list]) -> None:
    kind, values = case
    array = column_array(values, KINDS[kind], len(values))
    array.validate(full=True)
    assert array.equals(_reference(values, kind)), values


NUMPY_VALUES = {"bool": st.booleans(), "float64": st.floats(), "int64": VALUES["int64"]}


@given(
    case=st.sampled_from(sorted(NUMPY_VALUES)).flatmap(
        lambda kind: st.tuples(st.just(kind), st.lists(st.tuples(NUMPY_VALUES[kind], st.booleans()), max_size=40))
    )
)
def test_a_numpy_column_with_masked_values_equals_pa_array(case: tuple[str, list]) -> None:
    kind, pairs = case
    values, mask = [v for v, _ in pairs], [m for _, m in pairs]
    dtype = {"bool": np.bool_, "float64": np.float64, "int64": np.int64}[kind]
    array = column_array(np.ma.array(np.array(values, dtype=dtype), mask=mask), KINDS[kind], len(values))
    array.validate(full=True)
    expected = _reference([None if m else v for v, m in zip(values, mask, strict=True)], kind)
    assert array.equals(expected)


def test_values_of_another_type_take_pa_array_and_its_errors() -> None:
    assert column_array([1, None], pa.float64(), 2).equals(pa.array([1.0, None]))
    assert column_array([np.float64(2.5), float("nan")], pa.float64(), 2).equals(pa.array([2.5, None]))
    with pytest.raises(pa.ArrowTypeError):
        column_array(["text", 3], pa.string(), 2)


def test_a_missing_column_is_all_null_and_rows_match_columns() -> None:
    schema = table_schema([("a", "float64"), ("b", "string"), ("c", "int64"), ("d", "bool")])
    rows = [{"a": 1.5, "b": "x", "c": 3, "d": True}, {"a": float("inf")}, {"b": "é", "d": False}]
    table = rows_to_table(rows, schema)
    assert table.to_pylist() == [
        {"a": 1.5, "b": "x", "c": 3, "d": True},
        {"a": None, "b": None, "c": None, "d": None},
        {"a": None, "b": "é", "c": None, "d": False},
    ]
    assert columns_to_table({"a": np.array([1.0, 2.0])}, 2, schema).column("b").null_count == 2


def test_pandas_key_is_the_one_pandas_writes() -> None:
    schema = table_schema([("point_id", "string"), ("n", "int64"), ("x_ms", "float64"), ("ok", "bool")])
    pandas_schema = pa.Schema.from_pandas(schema.empty_table().to_pandas(), preserve_index=False)
    assert pandas_metadata(schema) == pandas_schema.metadata[b"pandas"]
    written = table_schema([("n", "int64")], {"model": "m"}).metadata
    assert list(written) == [b"pandas", b"tailright"] and json.loads(written[b"tailright"]) == {"model": "m"}
