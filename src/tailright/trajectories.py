"""Trajectory files (``tailright simulate --out FILE.parquet``): the samples plus their provenance.

A trajectory file is a Parquet table, one row per sample (``t_ms``, ``x_cm``, ... ``mode``,
``phase``: :meth:`tailright.physics.results.Trajectory.to_pandas`), whose schema metadata holds
pandas' own key and the same ``tailright`` key as a sweep table
(:mod:`tailright.io`), with ``"kind": "trajectory"``:

``profiles``
    ``robot_ref`` and ``surface_ref`` as given (``--robot``, ``--surface``), ``overrides`` (the
    ``--set`` texts in order), ``profile_dirs``, and the resolved ``robot`` and ``surface``
    (every field in SI, after the overrides): what drew the motion.
``options``
    the simulation options; ``solver`` is the solver that produced the samples and
    ``requested_solver`` the one asked for (trajectories always come from the reference solver).
``result``
    ``righted``, ``righting_time_ms``, ``reason``.
``tailright_version``, ``git_commit``, ``libraries``, ``written_at``.

:func:`robot_from_metadata` rebuilds the robot, so ``tailright animate --trajectory`` and
``tailright plot trajectory --trajectory`` draw the geometry the file was simulated with.
"""

from __future__ import annotations

import dataclasses
import types
import typing
from collections.abc import Mapping, Sequence
from datetime import UTC
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError

KIND = "trajectory"
"""The ``kind`` of a trajectory file's metadata (sweep tables have a ``model`` instead)."""

REQUIRED_COLUMNS = ("t_ms", "mode")


def trajectory_metadata(  # noqa: PLR0913  (public API: the provenance fields, keyword-only)
    robot: Any,
    surface: Any,
    options: Any,
    *,
    solver: str,
    requested_solver: str,
    robot_ref: str,
    surface_ref: str,
    overrides: Sequence[str] | None = None,
    profile_dirs: Sequence[str | Path] | None = None,
    result: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The ``tailright`` metadata document of a trajectory file (see the module docstring)."""
    from datetime import datetime

    from tailright import __version__
    from tailright.io import git_commit, library_versions

    return {
        "kind": KIND,
        "tailright_version": __version__,
        "git_commit": git_commit(),
        "profiles": {
            "robot_ref": robot_ref,
            "surface_ref": surface_ref,
            "overrides": list(overrides or []),
            "profile_dirs": [str(d) for d in profile_dirs or []],
            "robot": dataclasses.asdict(robot),
            "surface": dataclasses.asdict(surface),
        },
        "options": (
            dataclasses.asdict(options)
            if dataclasses.is_dataclass(options) and not isinstance(options, type)
            else dict(options)
        ),
        "solver": solver,
        "requested_solver": requested_solver,
        "result": dict(result or {}),
        "libraries": library_versions(),
        "written_at": datetime.now(UTC).isoformat(timespec="seconds"),
    }


def write_trajectory(frame: Any, path: Path, metadata: Mapping[str, Any]) -> None:
    """Write a trajectory DataFrame with its metadata to ``path`` (atomically, like sweep tables)."""
    import pyarrow as pa

    from tailright.io import table_schema, write_atomically

    kinds = {"float64": "float64", "int64": "int64", "bool": "bool"}
    columns = [(name, kinds.get(str(dtype), "string")) for name, dtype in frame.dtypes.items()]
    schema = table_schema(columns, metadata)
    table = pa.Table.from_pandas(frame, schema=schema, preserve_index=False).replace_schema_metadata(schema.metadata)
    write_atomically(table, path)


def read_trajectory(path: Path, source: str = "--trajectory") -> tuple[Any, dict[str, Any] | None]:
    """``(frame, metadata)`` of a trajectory file; ``metadata`` is ``None`` for a file written before
    trajectories carried it. Errors name ``source`` (the option) and the file."""
    import pandas as pd
    import pyarrow.parquet as pq

    from tailright.io import METADATA_KEY, read_metadata

    where = f"{source} {path}"
    if not path.is_file():
        raise TailrightInputError("no such file", source=where)
    try:
        schema = pq.read_schema(path)
        frame = pd.read_parquet(path)
    except Exception as exc:  # pyarrow's errors
        raise TailrightInputError(f"not a Parquet file: {exc}", source=where) from None
    if any(column not in frame.columns for column in REQUIRED_COLUMNS):
        raise TailrightInputError("not a trajectory (written by `tailright simulate --out`)", source=where)
    if METADATA_KEY not in (schema.metadata or {}):
        return frame, None
    metadata = read_metadata(path)
    if metadata.get("kind") != KIND:
        raise TailrightInputError(
            f"not a trajectory: its metadata is of a {metadata.get('model', 'sweep')} table", source=where
        )
    return frame, metadata


def robot_from_metadata(metadata: Mapping[str, Any], source: str = "trajectory") -> Any:
    """The resolved robot recorded in a trajectory file's metadata."""
    from tailright.profiles.schema import Robot

    return _build(Robot, _profile(metadata, "robot", source), f"{source}: metadata profiles.robot")


def surface_from_metadata(metadata: Mapping[str, Any], source: str = "trajectory") -> Any:
    """The resolved surface recorded in a trajectory file's metadata."""
    from tailright.profiles.schema import Surface

    return _build(Surface, _profile(metadata, "surface", source), f"{source}: metadata profiles.surface")


def _profile(metadata: Mapping[str, Any], kind: str, source: str) -> Mapping[str, Any]:
    data = metadata.get("profiles", {}).get(kind)
    if not isinstance(data, Mapping):
        raise TailrightInputError(f"no {kind} in the file's metadata", source=source, key=f"profiles.{kind}")
    return data


def _build(cls: type, data: Mapping[str, Any], where: str) -> Any:
    """A (nested) dataclass from its ``asdict`` form; keys it does not know are ignored."""
    hints = typing.get_type_hints(cls)
    values: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        if f.name not in data:
            continue
        value, kind = data[f.name], hints.get(f.name)
        if typing.get_origin(kind) in (typing.Union, types.UnionType):  # ``Controller | None``: the dataclass
            kind = next((a for a in typing.get_args(kind) if dataclasses.is_dataclass(a)), kind)
        if isinstance(kind, type) and dataclasses.is_dataclass(kind) and isinstance(value, Mapping):
            value = _build(kind, value, f"{where}.{f.name}")
        elif isinstance(value, list) and typing.get_origin(kind) is tuple:
            value = tuple(value)
        values[f.name] = value
    try:
        return cls(**values)
    except (TypeError, ValueError) as exc:
        raise TailrightInputError(f"cannot rebuild the {cls.__name__.lower()}: {exc}", source=where) from None


__all__ = [
    "KIND",
    "read_trajectory",
    "robot_from_metadata",
    "surface_from_metadata",
    "trajectory_metadata",
    "write_trajectory",
]
