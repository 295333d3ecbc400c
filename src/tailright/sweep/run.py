"""Run a sweep: chunks of points in local processes (joblib/loky) or on a Dask cluster, checkpointed, resumable.

* The points are cut into chunks of a fixed size (the model's
  :attr:`~tailright.sweep.models.model.Model.chunk_size` unless given). Chunk boundaries never
  depend on ``jobs`` or the backend and every point is computed on its own, so the table's
  data are bit-identical however the sweep ran.
* Each finished chunk is written, atomically, as ``TABLE.parquet.parts/chunk-NNNNNN.parquet``
  beside the output, with a ``manifest.json`` holding the spec's fingerprint. ``resume=True``
  skips the chunks already there and refuses parts made by a different spec.
* A chunk goes to its worker as a :class:`~tailright.sweep.spec.PointBatch` (the points' values
  by column, and their ids); workers only compute and return its columns
  (:func:`run_chunk`); the parent process builds the tables and writes every file, so a dask
  cluster needs no shared filesystem.
* ``backend="dask"`` drives dask.distributed directly (:mod:`tailright.sweep.cluster`:
  ``Client.submit`` of one pure task per chunk, ``as_completed``), never joblib's Dask backend,
  which runs the tasks in the calling process when the cluster has a single thread. Every chunk
  runs on a worker of the cluster. Losing the scheduler, or every worker for ``worker_timeout``
  seconds, raises :class:`SweepClusterLost` with the checkpoints kept.
* When every chunk is there, the parts are streamed into the output (temporary file + rename)
  and the parts folder is removed.
"""

from __future__ import annotations

import contextlib
import json
import os
import shutil
import time
import warnings
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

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
from tailright.sweep.cluster import _ClusterGone, _execute_dask, _quiet_distributed
from tailright.sweep.spec import PointBatch, Resolver, SweepSpec, chunks
from tailright.sweep.tables import ID_COLUMNS, PART_OPTIONS, STATUS_COLUMNS, assemble, rows_to_columns, scatter

DEFAULT_MAX_POINTS = 1_000_000
WORK_PER_WORKER_S = 2.0
"""With ``jobs`` unset, a local sweep starts one worker per this much estimated work (up to the
cores): a worker costs about 1 s to start (Python, numpy, numba and its cached solver)."""
ASSEMBLY_MEMORY = 32 * 2**20
"""Bytes of the chunk tables a run keeps in memory to assemble the output without reading their
parts back (a 10,000-point terrestrial grid takes about 5 MB); the others are read from their parts."""
BACKENDS: tuple[str, ...] = ("loky", "dask")
MANIFEST = "manifest.json"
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


def parts_dir(out: Path) -> Path:
    """Where the checkpoints of ``out`` live: ``TABLE.parquet.parts/``."""
    return out.with_name(out.name + ".parts")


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


def run_chunk(resolver: Resolver, batch: PointBatch) -> dict[str, Column]:
    """Evaluate one chunk of points; its table's columns (ids, swept inputs, outputs, status), by name.

    A point that raises becomes an error row (status ``error``, the exception's message, no
    outputs). Runs in the worker. Pure: the same points give the same columns in any process.
    """
    import numpy as np

    from tailright.sweep.models import MODELS

    model = MODELS[resolver.model_name]
    count = len(batch)
    columns: dict[str, Column] = {
        "point_id": batch.point_ids,
        "point_index": np.arange(batch.start, batch.start + count, dtype=np.int64),
        **batch.trial_columns,
    }
    for axis in resolver.axis_paths:
        columns[axis.column] = axis.display_column(batch.values[axis.path])
    status: list[str] = ["ok"] * count
    error: list[str | None] = [None] * count
    resolved = resolver.resolve_batch(batch.values, count)
    for k, point in enumerate(resolved):
        if isinstance(point, Exception):
            status[k], error[k] = "error", _message(point)
    positions = [k for k, point in enumerate(resolved) if not isinstance(point, Exception)]
    points = [resolved[k] for k in positions]
    try:
        outputs = model.evaluate_batch(points) if points else {}  # type: ignore[arg-type]
    except Exception:  # one bad point in a batch: evaluate them one by one
        rows: list[dict[str, Any]] = []
        kept: list[int] = []
        for k, (robot, surface, options) in zip(positions, points, strict=True):  # type: ignore[misc]
            try:
                rows.append(model.evaluate(robot, surface, options))
                kept.append(k)
            except Exception as exc:
                status[k], error[k] = "error", _message(exc)
        positions, outputs = kept, rows_to_columns(rows)
    if len(positions) < count:
        outputs = scatter([(positions, outputs)], count)
    for name, column in outputs.items():
        columns.setdefault(name, column)  # (an output named like a swept input: the input column holds it)
    if batch.trial_columns:
        from tailright.sweep.montecarlo import success

        columns["success"] = success(outputs, status)
    columns["status"], columns["error"] = status, error
    return columns


def chunk_rows(resolver: Resolver, batch: PointBatch) -> list[dict[str, Any]]:
    """:func:`run_chunk`'s table rows, row by row (Python values, ``None`` for null), for callers that
    evaluate a few points and read them as rows (``tailright optimize``'s designs)."""
    from tailright.io import columns_to_rows

    return columns_to_rows(run_chunk(resolver, batch))


def _message(exc: BaseException) -> str:
    text = " ".join(str(exc).split())
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def _task(resolver: Resolver, chunk: int, batch: PointBatch) -> tuple[int, dict[str, Column]]:
    """One chunk's columns (the parent turns them into a table and writes it)."""
    return chunk, run_chunk(resolver, batch)


_GC_FROZEN = False


def _ignore_interrupts() -> None:
    """A local loky worker's initializer: Ctrl-C is the parent's to handle.

    A terminal's Ctrl-C reaches the whole process group. Inside a task loky would hand the worker's
    ``KeyboardInterrupt`` back quietly, but between tasks (loky's memory check after the first one)
    the worker died printing a traceback under the parent's one-line "interrupted" message. The
    parent stops its workers itself (closing the joblib generator terminates them), so the
    workers ignore SIGINT from their start.
    """
    import signal

    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _loky_task(resolver: Resolver, chunk: int, batch: PointBatch) -> tuple[int, dict[str, Column]]:
    """:func:`_task` in a local loky worker: its first chunk with the collector paused
    (:func:`_collector_paused`), then ``gc.freeze()`` once.

    That takes the objects of the imports (numba's registries, the compiled solver) out of the
    cyclic collector's reach, as ``gc.freeze`` is meant for, so the worker's shutdown at the end
    of the sweep, which the parent waits for, takes 0.03 s instead of 0.3 s. Objects created
    later are collected as usual. In-process (``--jobs 1``: the caller's process) the freeze is
    undone after the last chunk (:func:`_in_process`); not done on Dask workers (long-lived
    processes of somebody else's cluster).
    """
    global _GC_FROZEN
    if _GC_FROZEN:
        return _task(resolver, chunk, batch)
    import gc

    with _collector_paused():
        result = _task(resolver, chunk, batch)
    gc.freeze()
    _GC_FROZEN = True
    return result


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """The cyclic garbage collector paused (then restored as it was), for a process's first chunk.

    That chunk imports numba and loads the compiled solver: some 100,000 objects that live as long as
    the process. Collecting while they are made finds nothing to free and costs 0.1 s (two full
    collections and a few hundred young ones); what the chunk leaves for the collector is collected
    once it runs again.
    """
    import gc

    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


HOLD_ENV = "TAILRIGHT_HOLD_AFTER_CHECKPOINT"
"""A file's path: while that file exists, the sweep waits after each chunk it checkpoints (before the next).

A test hook, for the tests of an interrupted sweep: they create the file, start the sweep, signal it once the
first checkpoint is on disk -- the sweep cannot finish first, however fast or loaded the machine -- and remove
the file. Nothing else reads it; unset (the default) it costs one environment lookup per chunk."""


def _hold_after_checkpoint() -> None:
    """Wait while the file named by :data:`HOLD_ENV` exists (a Ctrl-C still interrupts the wait)."""
    hold = os.environ.get(HOLD_ENV)
    while hold and os.path.exists(hold):
        time.sleep(0.01)


def _part_path(parts: Path, chunk: int) -> Path:
    return parts / f"chunk-{chunk:06d}.parquet"


def _saved(parts: Path, all_chunks: list[tuple[int, int, int]]) -> int:
    """The chunks checkpointed on disk, what ``--resume`` reuses (:meth:`_Checkpoints.read`). Counted there, not
    from the run's own tally: a Ctrl-C between a chunk's atomic write and its tally had said one chunk fewer."""
    return sum(1 for c, _, _ in all_chunks if _part_path(parts, c).exists())


def _write_json_atomically(data: dict[str, Any], path: Path) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True, default=str) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def check_size(spec: SweepSpec, max_points: int) -> None:
    """Refuse a spec with more than ``max_points`` points, saying how many it has."""
    if spec.count > max_points:
        raise TailrightInputError(
            f"the spec has {spec.count:,} points, more than --max-points {max_points:,}; "
            "shrink the axes or raise --max-points",
            source=spec.source,
        )


def run_sweep(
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
    the checkpoints (:func:`_open_checkpoints`); compute the missing chunks (:func:`_compute`);
    assemble the table with its metadata (:func:`_metadata`), and a Monte-Carlo spec's summary.

    ``on_progress(done_points, total_points)`` is called as chunks finish (and once, right
    before the compute phase starts, with the points already checkpointed). Raises
    :class:`SweepInterrupted` on Ctrl-C and :class:`SweepClusterLost` when the Dask scheduler
    is lost or the cluster has had no worker for ``worker_timeout`` seconds (``None``:
    :data:`DEFAULT_WORKER_TIMEOUT`; given, it needs the Dask backend); both keep the checkpoints.
    """
    started = time.perf_counter()
    size = _check_arguments(
        spec,
        out,
        backend=backend,
        scheduler=scheduler,
        max_points=max_points,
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
    manifest = _open_checkpoints(spec, parts, fingerprint, size)

    all_chunks = list(chunks(spec.count, size))
    state = _Checkpoints.read(parts, all_chunks)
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
    files = [_part_path(parts, c) for c, _, _ in all_chunks]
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
    max_points: int,
    chunk_size: int | None,
    worker_timeout: float | None,
    resume: bool = False,
    force: bool = False,
) -> int:
    """Refuse bad arguments of :func:`run_sweep` (named as the CLI options); the chunk size to use.
    A ``worker_timeout`` given needs the Dask backend (the local workers have no cluster to lose)."""
    check_size(spec, max_points)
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


def _open_checkpoints(spec: SweepSpec, parts: Path, fingerprint: str, size: int) -> dict[str, Any]:
    """Create the parts folder, or check that its checkpoints are this sweep's; its manifest, written."""
    manifest = {
        "spec_fingerprint": fingerprint,
        "chunk_size": size,
        "point_count": spec.count,
        "model": spec.model.name,
        "model_version": spec.model.version,
        "spec_file": spec.source,
        "started_at": _now(),
    }
    if parts.exists():
        old = json.loads((parts / MANIFEST).read_text()) if (parts / MANIFEST).exists() else {}
        for key in ("spec_fingerprint", "chunk_size", "point_count"):
            if old.get(key) != manifest[key]:
                raise TailrightInputError(
                    f"the checkpoints in {parts} belong to a different sweep ({key} {old.get(key)} != "
                    f"{manifest[key]}); pass --force to start over",
                    source="--resume",
                )
        manifest["started_at"] = old.get("started_at", manifest["started_at"])
        manifest["resumed_at"] = [*old.get("resumed_at", []), _now()]
    parts.mkdir(parents=True, exist_ok=True)
    _write_json_atomically(manifest, parts / MANIFEST)
    return manifest


@dataclass
class _Checkpoints:
    """What the parts folder holds as a run goes: chunks done, points done and reused, error rows, the
    Dask workers that computed chunks, and the tables of parts kept in memory for the assembly."""

    done: set[int]
    reused: int
    completed: int
    errors: int
    computed_by: dict[str, dict[str, Any]] = field(default_factory=dict)
    kept: dict[Path, Any] = field(default_factory=dict)
    """The tables of parts written by this run, up to :data:`ASSEMBLY_MEMORY` bytes."""
    kept_bytes: int = 0

    @classmethod
    def read(cls, parts: Path, all_chunks: list[tuple[int, int, int]]) -> _Checkpoints:
        """The chunks already checkpointed in ``parts`` (a resumed run), with their error rows."""
        done = {c for c, _, _ in all_chunks if _part_path(parts, c).exists()}
        reused = sum(stop - start for c, start, stop in all_chunks if c in done)
        errors = sum(_errors_in(_part_path(parts, c)) for c in sorted(done))
        return cls(done, reused, reused, errors)

    def add(self, part: Path, chunk: int, table: Any, columns: dict[str, Column], where: dict[str, Any] | None) -> None:
        """Count the chunk just written to ``part`` (its ``table``, computed on the Dask worker ``where``)."""
        if self.kept_bytes + table.nbytes <= ASSEMBLY_MEMORY:
            self.kept[part] = table
            self.kept_bytes += table.nbytes
        self.done.add(chunk)
        self.completed += len(columns["status"])
        self.errors += columns["status"].count("error")
        if where is not None:
            self.computed_by.setdefault(where["address"], {**where, "chunks": 0})["chunks"] += 1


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
    state: _Checkpoints,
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
        with _quiet_cancellation(), _quiet_distributed(run.backend == "dask") as logs:
            try:
                for chunk, columns, where in results:
                    table = columns_to_table(columns, len(columns["status"]), schema)
                    write_atomically(table, _part_path(parts, chunk), **PART_OPTIONS)
                    state.add(_part_path(parts, chunk), chunk, table, columns, where)
                    if on_progress:
                        on_progress(state.completed, spec.count)
                    _hold_after_checkpoint()
                    last_written = time.perf_counter()
            except _ClusterGone:
                logs.drop()  # distributed's own account of the loss: said in one line instead
                raise
            finally:
                results.close()  # stop the workers (loky) or cancel the futures (Dask) here, quietly
    except KeyboardInterrupt:
        raise SweepInterrupted(_saved(parts, run.all_chunks), len(run.all_chunks), parts) from None
    except _ClusterGone as exc:
        raise SweepClusterLost(str(exc), _saved(parts, run.all_chunks), len(run.all_chunks), parts) from None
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
        "finished_at": _now(),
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


def _errors_in(part: Path) -> int:
    """Error rows of a checkpointed chunk (read back when resuming)."""
    import pyarrow.parquet as pq

    return pq.ParquetFile(part).read(columns=["status"]).column("status").to_pylist().count("error")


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
) -> Iterator[tuple[int, dict[str, Column], dict[str, Any] | None]]:
    """Yield ``(chunk, columns, where)`` as chunks finish (any order); ``where`` is the Dask worker, else ``None``.

    Close the generator to stop early: it stops the loky workers or cancels the Dask futures.
    """
    if not todo:
        return
    if backend == "dask":
        yield from _execute_dask(
            spec, todo, jobs=jobs, scheduler=scheduler, key_prefix=key_prefix, worker_timeout=worker_timeout
        )
        return
    resolver = spec.resolver
    if jobs == 1:  # ``jobs``: the worker count run_sweep resolved; 1 is in-process (no start-up, same results)
        yield from _in_process(resolver, spec, todo)
        return
    from joblib import Parallel, delayed, parallel_config

    local = (delayed(_loky_task)(resolver, c, spec.batch(start, stop)) for c, start, stop in todo)
    with parallel_config(backend="loky", n_jobs=jobs, initializer=_ignore_interrupts):
        outputs = Parallel(return_as="generator_unordered", pre_dispatch="2*n_jobs")(local)
        with contextlib.closing(outputs):
            for chunk, rows in outputs:
                yield chunk, rows, None


def _in_process(
    resolver: Resolver, spec: SweepSpec, todo: list[tuple[int, int, int]]
) -> Iterator[tuple[int, dict[str, Column], None]]:
    """The chunks computed in this process, the first with the garbage collector paused
    (:func:`_collector_paused`) and then, unless the caller froze objects of its own, what it loaded
    frozen (``gc.freeze``) until the last chunk is done: the collections between chunks then leave
    numba's objects alone (0.06 s of full collections per sweep)."""
    import gc

    frozen = False
    try:
        for n, (c, start, stop) in enumerate(todo):
            if n == 0:
                with _collector_paused():
                    columns = _task(resolver, c, spec.batch(start, stop))[1]
                if gc.isenabled() and gc.get_freeze_count() == 0:
                    gc.freeze()
                    frozen = True
            else:
                columns = _task(resolver, c, spec.batch(start, stop))[1]
            yield c, columns, None
    finally:
        if frozen:
            gc.unfreeze()


@contextlib.contextmanager
def _quiet_cancellation() -> Iterator[None]:
    """No joblib warning that stopping early (Ctrl-C) cancelled or discarded tasks: the
    one-line message says what was saved. Other warnings pass."""
    with warnings.catch_warnings():
        warnings.filterwarnings(
            "ignore",
            message=r"\d+ tasks (have been successfully executed|which were still being processed)",
            category=UserWarning,
        )
        yield


__all__ = [
    "BACKENDS",
    "DEFAULT_MAX_POINTS",
    "SweepClusterLost",
    "SweepInterrupted",
    "SweepReport",
    "SweepStopped",
    "auto_jobs",
    "check_size",
    "chunk_rows",
    "column_types",
    "parts_dir",
    "run_chunk",
    "run_sweep",
]
