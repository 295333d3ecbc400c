"""The local backend of a sweep (:func:`tailright.sweep.run.run_sweep` with ``backend="loky"``): the chunks
in this process (one worker) or in joblib's loky worker processes, as they finish (:func:`execute_local`).

A loky worker leaves Ctrl-C to the parent, which stops its workers itself; the first chunk of a process runs
with the cyclic garbage collector paused, and what it loaded (numba's registries, the compiled solver) is then
frozen out of the collector's reach.
"""

from __future__ import annotations

import contextlib
import warnings
from collections.abc import Iterator

from tailright.io import Column
from tailright.sweep.chunk import chunk_task
from tailright.sweep.points import PointBatch, Resolver
from tailright.sweep.spec import SweepSpec

_GC_FROZEN = False
"""Whether this (loky worker) process has frozen what its first chunk loaded (:func:`_loky_task`)."""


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
    """:func:`~tailright.sweep.chunk.chunk_task` in a local loky worker: its first chunk with the collector
    paused (:func:`_collector_paused`), then ``gc.freeze()`` once.

    That takes the objects of the imports (numba's registries, the compiled solver) out of the
    cyclic collector's reach, as ``gc.freeze`` is meant for, so the worker's shutdown at the end
    of the sweep, which the parent waits for, takes 0.03 s instead of 0.3 s. Objects created
    later are collected as usual. In-process (``--jobs 1``: the caller's process) the freeze is
    undone after the last chunk (:func:`_in_process`); not done on Dask workers (long-lived
    processes of somebody else's cluster).
    """
    global _GC_FROZEN
    if _GC_FROZEN:
        return chunk_task(resolver, chunk, batch)
    import gc

    with _collector_paused():
        result = chunk_task(resolver, chunk, batch)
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


def execute_local(
    spec: SweepSpec, todo: list[tuple[int, int, int]], jobs: int | None
) -> Iterator[tuple[int, dict[str, Column], None]]:
    """Yield ``(chunk, columns, None)`` as the chunks ``todo`` finish (any order) on ``jobs`` local workers.

    Close the generator to stop early: it stops the loky workers.
    """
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
                    columns = chunk_task(resolver, c, spec.batch(start, stop))[1]
                if gc.isenabled() and gc.get_freeze_count() == 0:
                    gc.freeze()
                    frozen = True
            else:
                columns = chunk_task(resolver, c, spec.batch(start, stop))[1]
            yield c, columns, None
    finally:
        if frozen:
            gc.unfreeze()


@contextlib.contextmanager
def quiet_cancellation() -> Iterator[None]:
    """No joblib warning that stopping early (Ctrl-C) cancelled or discarded tasks: the
    one-line message says what was saved. Other warnings pass."""
    with warnings.catch_warnings():
        warnings.filterwarnings(
            "ignore",
            message=r"\d+ tasks (have been successfully executed|which were still being processed)",
            category=UserWarning,
        )
        yield


__all__ = ["execute_local", "quiet_cancellation"]
