"""The results of a study: the trial table (Parquet with provenance) and its best designs.

The table has one row per trial (:func:`tailright.optimize.study.trial_rows`; columns
:func:`tailright.optimize.study.trial_columns`) and is written like a sweep table
(:mod:`tailright.sweep.tables`: typed columns, atomically, pandas' schema key kept and a ``tailright``
key holding the provenance: version, git commit, spec text and fingerprint, profiles, options and solver
settings, libraries, the study's storage and name, how it ran).
"""

from __future__ import annotations

import dataclasses
import datetime
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from tailright.optimize.spec import OptimizeSpec


def provenance(spec: OptimizeSpec, info: Any, run: Mapping[str, Any]) -> dict[str, Any]:
    """The ``tailright`` metadata document of a trial table (the sweep tables' keys where they apply)."""
    from tailright import __version__
    from tailright.io import git_commit, library_versions

    sweep = spec.sweep
    libraries = library_versions()
    try:
        from importlib import metadata

        libraries["optuna"] = metadata.version("optuna")
    except Exception:  # pragma: no cover - optuna is installed when a study ran
        pass
    return {
        "kind": "optimize",
        "tailright_version": __version__,
        "git_commit": git_commit(),
        "model": sweep.model.name,
        "model_version": sweep.model.version,
        "model_description": sweep.model.description,
        "spec_file": spec.source,
        "spec_text": spec.text,
        "spec_fingerprint": spec.fingerprint(),
        "description": spec.description,
        "surfaces": list(spec.surfaces),
        "variables": [{"column": v.column, **v.canonical()} for v in spec.variables],
        "objectives": [{"metric": o.metric, "direction": o.direction, "column": o.column} for o in spec.objectives],
        "constraints": [
            {"name": c.name, "kind": c.kind, "metric": c.metric, "limit": c.limit, "sense": c.sense, "column": c.column}
            for c in spec.constraints
        ],
        "profiles": {
            "robot_ref": sweep.robot_ref,
            "robot": dataclasses.asdict(sweep.robot),
            "surfaces": {name: dataclasses.asdict(s) for name, s in sweep.surfaces.items()},
            **({"components": sweep.components_dict()} if sweep.components else {}),
            "profile_dirs": sweep.profiles_dirs,
        },
        "set": sweep.fixed,
        "options": sweep.options,
        "solver_settings": sweep.model.solver_settings(sweep.options),
        "libraries": libraries,
        "study": {
            "storage": info.storage,
            "name": info.study_name,
            "sampler": spec.sampler,
            "sampler_options": spec.sampler_options,
            "seed": spec.seed,
            **({"uncertain": sweep.trials.canonical()} if sweep.trials is not None else {}),
        },
        "run": dict(run),
        "finished_at": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }


def write_results(
    spec: OptimizeSpec, rows: Sequence[Mapping[str, Any]], out: Path, metadata: Mapping[str, Any]
) -> Path:
    """Write the trial table to ``out`` atomically: Parquet, or CSV/JSON by its suffix
    (:func:`tailright.export.write_table`)."""
    from tailright.export import write_table
    from tailright.io import rows_to_table, table_schema
    from tailright.optimize.study import trial_columns

    schema = table_schema(trial_columns(spec), dict(metadata))
    write_table(rows_to_table(rows, schema), out)
    return out


def best_rows(spec: OptimizeSpec, rows: Sequence[Mapping[str, Any]], limit: int = 10) -> list[dict[str, Any]]:
    """The designs to show: the Pareto front (several objectives) or the best feasible trials (one),
    ordered by the first objective, each distinct design once (its first trial; ``repeats``: how many
    later trials drew the same design); at most ``limit``."""
    first = spec.objectives[0]
    feasible = [r for r in rows if r.get("feasible") and r.get(first.column) is not None]
    if len(spec.objectives) > 1:
        feasible = [r for r in feasible if r.get("pareto")]
    ordered = sorted(feasible, key=lambda r: (first.sign * float(r[first.column]), r["trial"]))
    distinct: dict[tuple[Any, ...], dict[str, Any]] = {}
    for row in ordered:
        design = tuple(row.get(v.column) for v in spec.variables)
        if design in distinct:
            distinct[design]["repeats"] += 1
        else:
            distinct[design] = {**row, "repeats": 0}
    return list(distinct.values())[:limit]


__all__ = ["best_rows", "provenance", "write_results"]
