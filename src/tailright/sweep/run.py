"""Run a sweep: chunks of points in local processes (joblib/loky) or on a Dask cluster, checkpointed, resumable.

* The points are cut into chunks of a fixed size (the model's
  :attr:`~tailright.sweep.models.model.Model.chunk_size` unless given). Chunk boundaries never
  depend on ``jobs`` or the backend and every point is computed on its own, so the table's
  data are bit-identical however the sweep ran.
* Each finished chunk is written, atomically, as ``TABLE.parquet.parts/chunk-NNNNNN.parquet``
  beside the output, with a ``manifest.json`` holding the spec's fingerprint. ``resume=True``
  skips the chunks already there and refuses parts made by a different spec
  (:mod:`tailright.sweep.checkpoints`).
* A chunk goes to its worker as a :class:`~tailright.sweep.points.PointBatch` (the points' values
  by column, and their ids); workers only compute and return its columns
  (:func:`tailright.sweep.chunk.run_chunk`); the parent process builds the tables and writes every
  file, so a dask cluster needs no shared filesystem.
* ``backend="loky"`` runs the chunks in this process or in local worker processes
  (:mod:`tailright.sweep.local`); ``backend="dask"`` drives dask.distributed directly (:mod:`tailright.sweep.cluster`:
  ``Client.submit`` of one pure task per chunk, ``as_completed``), never joblib's Dask backend,
  which runs the tasks in the calling process when the cluster has a single thread. Every chunk
  runs on a worker of the cluster. Losing the scheduler, or every worker for ``worker_timeout``
  seconds, raises :class:`SweepClusterLost` with the checkpoints kept.
* When every chunk is there, the parts are streamed into the output (temporary file + rename)
  and the parts folder is removed.
"""

from __future__ import annotations

import os
import shutil
import time
from collections.abc import Callable, Generator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from tailright.errors import TailrightInputError
from tailright.io import (
    Column,
    columns_to_table,
    git_commit,
    library_versions,
    read_metadata,
    table_schema,
    write_atomically,
)
from tailright.sweep.checkpoints import (
    Checkpoints,
    hold_after_checkpoint,
    open_checkpoints,
    part_path,
    parts_dir,
    saved_chunks,
    timestamp,
)
from tailright.sweep.cluster import ClusterGone, execute_dask, quiet_distributed
from tailright.sweep.local import execute_local, quiet_cancellation
from tailright.sweep.spec import SweepSpec, chunks
from tailright.sweep.tables import ID_COLUMNS, PART_OPTIONS, STATUS_COLUMNS, assemble

DEFAULT_MAX_POINTS = 1_000_000
WORK_PER_WORKER_S = 2.0
"""With ``jobs`` unset, a local sweep starts one worker per this much estimated work (up to the
cores): a worker costs about 1 s to start (Python, numpy, numba and its cached solver)."""
BACKENDS: tuple[str, ...] = ("loky", "dask")
DEFAULT_WORKER_TIMEOUT = 60.0
"""Seconds a Dask sweep waits while the cluster has no worker before it gives up."""


class SweepStopped(Exception):
    """The sweep stopped before the end with ``done`` of ``total`` chunks saved in ``parts``."""

    def __init__(self, done: int, total: int, parts: Path, message: str):
        self.done, self.total, self.parts = done, total, parts
        super().__init__(message)


class SweepInterrupted(SweepStopped):
    """The sweep stopped (Ctrl-C) with ``done`` of ``total`` chunks saved in ``parts``."""

    def __init__(self, done: int, total: int, parts: Path):
        super().__init__(done, total, parts, f"interrupted with {done} of {total} chunks saved in {parts}")


class SweepClusterLost(SweepStopped):
    """The Dask cluster went away (``reason``: the scheduler, or every worker) mid-sweep."""

    def __init__(self, reason: str, done: int, total: int, parts: Path):
        self.reason = reason
        super().__init__(done, total, parts, f"{reason}; {done} of {total} chunks saved in {parts}")


@dataclass(frozen=True)
class SweepReport:
    """What a run did."""

    out: Path
    points: int
    computed: int
    reused: int
    errors: int
    seconds: float
    already_complete: bool = False
    workers: int | None = 1
    """Local worker processes the run used (1: in-process; with ``jobs`` unset see
    :func:`auto_jobs`); with Dask the ``jobs`` asked for, the most chunks on the cluster at
    once (``None``: two per thread of the cluster)."""
    compute_seconds: float = 0.0
    """Wall time from handing out the first chunk to writing the last one (starting the
    workers included); ``seconds`` adds the checks before it and the assembly after it."""
    dask_workers: tuple[dict[str, Any], ...] = ()
    """With Dask: each worker that computed chunks in this run (``address``, ``host``, ``pid``,
    ``chunks``)."""

    @property
    def rate(self) -> float:
        """Points computed in this run per second of its compute phase (:attr:`compute_seconds`).

        The one definition of a sweep's rate: the progress bar shows the same number (points
        done since the run started computing, over the time since then) and ``--json`` reports
        it as ``points_per_second``. The checks before and the assembly after are left out.
        """
        return self.computed / self.compute_seconds if self.compute_seconds > 0 else float("inf")


def column_types(spec: SweepSpec) -> list[tuple[str, str]]:
    """The table's ``(column, type)`` list: ids, swept inputs, model outputs, status."""
    from tailright.sweep.montecarlo import SUCCESS_COLUMN, TRIAL_COLUMNS

    columns: list[tuple[str, str]] = list(ID_COLUMNS)
    if spec.trials is not None:
        columns += list(TRIAL_COLUMNS)
    columns += [(axis.column, axis.column_type) for axis in spec.axis_paths]
    taken = {name for name, _ in columns}
    columns += [(name, kind) for name, kind in spec.model.table_outputs(option_sets(spec)) if name not in taken]
    if spec.trials is not None:
        columns.append(SUCCESS_COLUMN)
    columns += list(STATUS_COLUMNS)
    return columns


def design_columns(spec: SweepSpec) -> list[tuple[str, str]]:
    """A Monte-Carlo spec's design columns (the swept inputs but the uncertain ones)."""
    return [(axis.column, axis.column_type) for axis in spec.design_spec.axis_paths]


def option_sets(spec: SweepSpec) -> list[dict[str, Any]]:
    """:meth:`SweepSpec.option_sets` (what decides a model's conditional columns, e.g. ``flight: physical``)."""
    return spec.option_sets()


def auto_jobs(spec: SweepSpec, points: int, cores: int | None = None) -> int:
    """Local workers for ``points`` points of ``spec`` when ``--jobs`` is not given.

    All the cores for a big sweep; fewer, down to one (in-process), when the estimated work
    (:meth:`~tailright.sweep.models.model.Model.work_seconds`) would not pay for starting them.
    """
    cores = cores or os.cpu_count() or 1
    work = spec.model.work_seconds(spec.options, points)
    return max(1, min(cores, int(work // WORK_PER_WORKER_S)))


class CountedSpec(Protocol):
    """A spec of ``count`` points read from ``source``: a sweep's, a sensitivity analysis's."""

    @property
    def count(self) -> int: ...

    @property
    def source(self) -> str: ...


def check_size(spec: CountedSpec, max_points: int) -> None:
    """Refuse a spec with more than ``max_points`` points, saying how many it has."""
    if spec.count > max_points:
        raise TailrightInputError(
            f"the spec has {spec.count:,} points, more than --max-points {max_points:,}; "
            "shrink the axes or raise --max-points",
            source=spec.source,
        )


def run_sweep(  # noqa: PLR0913  (public API: the options of `tailright sweep`, keyword-only)
    spec: SweepSpec,
    out: Path,
    *,
    jobs: int | None = None,
    backend: str = "loky",
    scheduler: str | None = None,
    resume: bool = False,
    force: bool = False,
    max_points: int = DEFAULT_MAX_POINTS,
    chunk_size: int | None = None,
    on_progress: Callable[[int, int], None] | None = None,
    worker_timeout: float | None = None,
) -> SweepReport:
    """Run ``spec`` into the Parquet table ``out``.

    The steps: check the arguments; clear (``force``), refuse or resume what is at ``out``; open
    the checkpoints (:func:`open_checkpoints`); compute the missing chunks (:func:`_compute`);
    assemble the table with its metadata (:func:`_metadata`), and a Monte-Carlo spec's summary.

    ``on_progress(done_points, total_points)`` is called as chunks finish (and once, right
    before the compute phase starts, with the points already checkpointed). Raises
    :class:`SweepInterrupted` on Ctrl-C and :class:`SweepClusterLost` when the Dask scheduler
    is lost or the cluster has had no worker for ``worker_timeout`` seconds (``None``:
    :data:`DEFAULT_WORKER_TIMEOUT`; given, it needs the Dask backend); both keep the checkpoints.
    """
    started = time.perf_counter()
    check_size(spec, max_points)
    size = _check_arguments(
        spec,
        out,
        backend=backend,
        scheduler=scheduler,
        chunk_size=chunk_size,
        worker_timeout=worker_timeout,
        resume=resume,
        force=force,
    )
    worker_timeout = DEFAULT_WORKER_TIMEOUT if worker_timeout is None else worker_timeout
    parts = parts_dir(out)
    fingerprint = spec.fingerprint()
    _clear_or_refuse(out, parts, force=force, resume=resume)
    if resume and out.exists() and not parts.exists():
        return _already_complete(spec, out, fingerprint)
    reference = _reference_path(out)
    new_parts = not parts.exists()
    manifest = open_checkpoints(spec, parts, fingerprint, size)

    all_chunks = list(chunks(spec.count, size))
    state = Checkpoints.read(parts, all_chunks)
    todo = [(c, start, stop) for c, start, stop in all_chunks if c not in state.done]
    workers = _workers(spec, backend, jobs, spec.count - state.reused, len(todo))
    run = _Run(
        spec,
        parts,
        all_chunks,
        backend=backend,
        scheduler=scheduler,
        worker_timeout=worker_timeout,
        key_prefix=f"tailright-{spec.model.name}-{fingerprint}-{size}",
        new_parts=new_parts,
    )
    compute_seconds = _compute(run, state, todo, workers, on_progress)
    dask_workers = tuple(state.computed_by[a] for a in sorted(state.computed_by))

    metadata = _metadata(
        spec,
        out,
        fingerprint,
        manifest,
        errors=state.errors,
        run={
            "backend": backend,
            "jobs": jobs,
            "workers": workers,
            "chunk_size": size,
            "scheduler": scheduler,
            **({"dask_workers": list(dask_workers)} if backend == "dask" else {}),
        },
    )
    files = [part_path(parts, c) for c, _, _ in all_chunks]
    rows = assemble(files, reference, table_schema(column_types(spec), metadata), state.kept)
    if spec.trials is not None:
        from tailright.sweep.montecarlo import summary_path, write_summary

        write_summary(reference, design_columns(spec), target=summary_path(out))
    if reference != out:  # a CSV or JSON table: the Parquet it was assembled into, exported (then removed)
        import pyarrow.parquet as pq

        from tailright.export import write_table

        write_table(pq.read_table(reference), out)
        reference.unlink()
    shutil.rmtree(parts)
    return SweepReport(
        out,
        rows,
        spec.count - state.reused,
        state.reused,
        state.errors,
        time.perf_counter() - started,
        compute_seconds=compute_seconds,
        workers=workers,
        dask_workers=dask_workers,
    )


def _check_arguments(
    spec: SweepSpec,
    out: Path,
    *,
    backend: str,
    scheduler: str | None,
    chunk_size: int | None,
    worker_timeout: float | None,
    resume: bool = False,
    force: bool = False,
) -> int:
    """Refuse bad arguments of :func:`run_sweep` (named as the CLI options; the size of the spec is
    checked before, :func:`check_size`); the chunk size to use.
    A ``worker_timeout`` given needs the Dask backend (the local workers have no cluster to lose)."""
    if backend not in BACKENDS:
        raise TailrightInputError(f"expected one of {', '.join(BACKENDS)}, got {backend!r}", source="--backend")
    if scheduler is not None and backend != "dask":
        raise TailrightInputError("--scheduler needs --backend dask", source="--scheduler")
    from tailright.export import TABLE_SUFFIXES

    if out.suffix not in TABLE_SUFFIXES:
        raise TailrightInputError(
            f"expected a file name ending in {', '.join(TABLE_SUFFIXES)}, got {str(out)!r}", source="--out"
        )
    if resume and force:
        raise TailrightInputError("give --resume or --force, not both", source="--force")
    size = spec.model.chunk_size if chunk_size is None else chunk_size
    if size < 1:
        raise TailrightInputError(f"expected a positive chunk size, got {size}", source="--chunk-size")
    if worker_timeout is not None and backend != "dask":
        raise TailrightInputError(
            "needs --backend dask (the local workers have no cluster to lose)",
            source="--worker-timeout",
        )
    if worker_timeout is not None and not worker_timeout > 0:
        raise TailrightInputError(
            f"expected a positive number of seconds, got {worker_timeout}", source="--worker-timeout"
        )
    return size


def _reference_path(out: Path) -> Path:
    """Where the table is assembled: ``out`` itself (Parquet), or beside a CSV/JSON ``out`` a hidden
    ``.T.csv.parquet`` the export is made from (and that is removed after it)."""
    return out if out.suffix == ".parquet" else out.with_name(f".{out.name}.parquet")


def _clear_or_refuse(out: Path, parts: Path, *, force: bool, resume: bool) -> None:
    """``force``: remove the table and its checkpoints; else, without ``resume``, refuse to overwrite them."""
    if force:
        if parts.exists():
            shutil.rmtree(parts)
        from tailright.export import sidecar

        for path in (out, sidecar(out) if out.suffix == ".csv" else out):
            if path.exists():
                path.unlink()
    elif not resume and (out.exists() or parts.exists()):
        what = str(out) if out.exists() else f"{parts} (an interrupted run)"
        raise TailrightInputError(
            f"{what} already exists; pass --resume to complete it or --force to overwrite it", source="--out"
        )


def _already_complete(spec: SweepSpec, out: Path, fingerprint: str) -> SweepReport:
    """Resuming a finished table: nothing to do if it is this spec's (a Monte-Carlo summary is rewritten)."""
    if out.suffix == ".parquet":
        previous = read_metadata(out)
    else:
        from tailright.export import read_frame

        previous = read_frame(out)[1]
    if previous.get("spec_fingerprint") != fingerprint:
        raise TailrightInputError(
            f"{out} holds a different sweep (fingerprint {previous.get('spec_fingerprint')} != {fingerprint}); "
            "pass --force to overwrite it",
            source="--resume",
        )
    if spec.trials is not None and out.suffix == ".parquet":
        from tailright.sweep.montecarlo import write_summary

        write_summary(out, design_columns(spec))  # (a CSV or JSON summary was written with its table)
    return SweepReport(out, spec.count, 0, spec.count, int(previous.get("error_count", 0)), 0.0, True)


def _workers(spec: SweepSpec, backend: str, jobs: int | None, points: int, chunk_count: int) -> int | None:
    """The local worker processes for ``points`` points in ``chunk_count`` chunks (``jobs`` unset:
    :func:`auto_jobs`; ``-1``: every core; never more than the chunks); with Dask ``jobs`` as given
    (``None``: every worker of the cluster)."""
    workers: int | None = jobs
    if backend == "loky":
        if jobs is None:
            workers = auto_jobs(spec, points)
        elif jobs == -1:
            workers = os.cpu_count() or 1
        workers = max(1, min(workers or 1, chunk_count))
    return workers


@dataclass(frozen=True)
class _Run:
    """How :func:`_compute` runs a sweep's chunks and where it checkpoints them."""

    spec: SweepSpec
    parts: Path
    all_chunks: list[tuple[int, int, int]]
    backend: str
    scheduler: str | None
    worker_timeout: float
    key_prefix: str
    new_parts: bool
    """Whether this run created the parts folder (removed again when it fails before a checkpoint)."""


def _compute(
    run: _Run,
    state: Checkpoints,
    todo: list[tuple[int, int, int]],
    workers: int | None,
    on_progress: Callable[[int, int], None] | None,
) -> float:
    """Compute the chunks ``todo``, writing each as a part as it comes and counting it in ``state``; the
    compute phase's seconds (from handing out the first chunk to writing the last one).

    Ctrl-C raises :class:`SweepInterrupted`, a lost cluster :class:`SweepClusterLost`, both with the
    checkpoints kept; an input error (an unreachable ``--scheduler``) removes a parts folder this run
    created and left empty."""
    spec, parts = run.spec, run.parts
    schema = table_schema(column_types(spec))
    if on_progress:
        on_progress(state.completed, spec.count)
    compute_started = last_written = time.perf_counter()
    results = _execute(
        spec,
        todo,
        jobs=workers,
        backend=run.backend,
        scheduler=run.scheduler,
        key_prefix=run.key_prefix,
        worker_timeout=run.worker_timeout,
    )
    try:
        with quiet_cancellation(), quiet_distributed(run.backend == "dask") as logs:
            try:
                for chunk, columns, where in results:
                    table = columns_to_table(columns, len(columns["status"]), schema)
                    write_atomically(table, part_path(parts, chunk), **PART_OPTIONS)
                    state.add(part_path(parts, chunk), chunk, table, columns, where)
                    if on_progress:
                        on_progress(state.completed, spec.count)
                    hold_after_checkpoint()
                    last_written = time.perf_counter()
            except ClusterGone:
                logs.drop()  # distributed's own account of the loss: said in one line instead
                raise
            finally:
                results.close()  # stop the workers (loky) or cancel the futures (Dask) here, quietly
    except KeyboardInterrupt:
        raise SweepInterrupted(saved_chunks(parts, run.all_chunks), len(run.all_chunks), parts) from None
    except ClusterGone as exc:
        raise SweepClusterLost(str(exc), saved_chunks(parts, run.all_chunks), len(run.all_chunks), parts) from None
    except TailrightInputError:  # (an unreachable --scheduler): leave no "interrupted run" behind
        if run.new_parts and not any(parts.glob("chunk-*.parquet")):
            shutil.rmtree(parts)
        raise
    return last_written - compute_started  # (not the cluster's or the workers' shutdown after it)


def _metadata(
    spec: SweepSpec, out: Path, fingerprint: str, manifest: dict[str, Any], *, errors: int, run: dict[str, Any]
) -> dict[str, Any]:
    """The table's provenance: versions, the spec and its profiles, options, solver settings,
    libraries, how it ran (``run``), when, and its error rows."""
    return {
        "tailright_version": _version(),
        "git_commit": git_commit(),
        "model": spec.model.name,
        "model_version": spec.model.version,
        "model_description": spec.model.description,
        "spec_file": spec.source,
        "spec_text": spec.text,
        "spec_fingerprint": fingerprint,
        "description": spec.description,
        "point_count": spec.count,
        "input_columns": spec.input_columns,
        "axes": [[p.path for p in g.paths] for g in spec.groups],
        **({"montecarlo": _montecarlo_metadata(spec, out)} if spec.trials is not None else {}),
        "profiles": {
            "robot_ref": spec.robot_ref,
            "surface_ref": spec.surface_ref,
            "robot": _asdict(spec.robot),
            "surface": _asdict(spec.surface),
            "surfaces": {name: _asdict(s) for name, s in spec.surfaces.items()},
            **({"components": spec.components_dict()} if spec.components else {}),
            "profile_dirs": spec.profiles_dirs,
        },
        "options": spec.options,
        "solver_settings": spec.model.solver_settings(spec.options),
        "libraries": library_versions(),
        "run": run,
        "started_at": manifest["started_at"],
        "resumed_at": manifest.get("resumed_at", []),
        "finished_at": timestamp(),
        "error_count": errors,
    }


def _montecarlo_metadata(spec: SweepSpec, out: Path) -> dict[str, Any]:
    """What the metadata says of a Monte-Carlo spec's trials."""
    from tailright.sweep.montecarlo import summary_path

    assert spec.trials is not None
    return {
        **spec.trials.canonical(),
        "design_count": spec.design_spec.count,
        "design_columns": [name for name, _ in design_columns(spec)],
        "summary_table": summary_path(out).name,
    }


def _asdict(obj: Any) -> dict[str, Any]:
    from dataclasses import asdict

    return asdict(obj)


def _version() -> str:
    from tailright import __version__

    return __version__


def _execute(
    spec: SweepSpec,
    todo: list[tuple[int, int, int]],
    *,
    jobs: int | None,
    backend: str,
    scheduler: str | None,
    key_prefix: str,
    worker_timeout: float,
) -> Generator[tuple[int, dict[str, Column], dict[str, Any] | None], None, None]:
    """Yield ``(chunk, columns, where)`` as chunks finish (any order); ``where`` is the Dask worker, else ``None``.

    Close the generator to stop early: it stops the loky workers or cancels the Dask futures.
    """
    if not todo:
        return
    if backend == "dask":
        yield from execute_dask(
            spec, todo, jobs=jobs, scheduler=scheduler, key_prefix=key_prefix, worker_timeout=worker_timeout
        )
        return
    yield from execute_local(spec, todo, jobs)  # (``jobs``: the worker count run_sweep resolved; 1: in-process)


__all__ = [
    "BACKENDS",
    "DEFAULT_MAX_POINTS",
    "SweepClusterLost",
    "SweepInterrupted",
    "SweepReport",
    "SweepStopped",
    "auto_jobs",
    "check_size",
    "column_types",
    "run_sweep",
]
