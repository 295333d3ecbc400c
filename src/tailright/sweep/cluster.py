"""The Dask backend of a sweep (:func:`tailright.sweep.run.run_sweep` with ``backend="dask"``).

dask.distributed is driven directly: one pure task per chunk (:func:`_dask_task`) submitted with
``Client.submit``, at most a few per thread of the cluster at a time, collected with ``as_completed``
(:func:`execute_dask`), never through joblib's Dask backend, which runs the tasks in the calling
process when the cluster has a single thread. The cluster is watched while the sweep runs
(:class:`_ClusterWatch`): losing the scheduler, or every worker for ``worker_timeout`` seconds, raises
:class:`ClusterGone`, which :mod:`tailright.sweep.run` turns into
:class:`~tailright.sweep.run.SweepClusterLost` with the checkpoints kept. distributed's own log is held
while the sweep runs (:func:`quiet_distributed`).
"""

from __future__ import annotations

import contextlib
import itertools
import logging
import os
import time
from collections.abc import Iterator
from typing import Any

from tailright.errors import TailrightInputError
from tailright.io import Column
from tailright.sweep.chunk import chunk_task, error_message
from tailright.sweep.points import PointBatch, Resolver
from tailright.sweep.spec import SweepSpec

TASK_RETRIES = 2
"""``retries=`` of each chunk's Dask task: reruns of a task that *raised* on a worker (a point's
own error is an error row, so this is a worker-side failure such as a MemoryError). A worker
that dies mid-task is a different matter: the scheduler reruns the task elsewhere by itself,
up to ``distributed.scheduler.allowed-failures`` (3) deaths, then fails it with KilledWorker."""
_POLL_S = 0.05
_HEALTH_S = 1.0


class ClusterGone(Exception):
    """Raised inside :func:`execute_dask`; :func:`~tailright.sweep.run.run_sweep` adds the checkpoint counts."""


def _dask_task(resolver: Resolver, chunk: int, batch: PointBatch) -> tuple[int, dict[str, Column], dict[str, Any]]:
    """A chunk's columns (:func:`tailright.sweep.chunk.run_chunk`) computed on a Dask worker, with where it
    ran (worker address, host, pid) for the metadata."""
    import socket

    from distributed import get_worker

    chunk, columns = chunk_task(resolver, chunk, batch)
    return chunk, columns, {"address": get_worker().address, "host": socket.gethostname(), "pid": os.getpid()}


def execute_dask(
    spec: SweepSpec,
    todo: list[tuple[int, int, int]],
    *,
    jobs: int | None,
    scheduler: str | None,
    key_prefix: str,
    worker_timeout: float,
) -> Iterator[tuple[int, dict[str, Column], dict[str, Any]]]:
    """The chunks as Dask futures, at most ``jobs`` (unset: two per thread of the cluster) at a time.

    One ``Client.submit`` per chunk of the pure task :func:`_dask_task` (key: the sweep's
    fingerprint, chunk size and chunk number), collected with ``as_completed``; more are
    submitted as they finish, so neither the client nor the scheduler holds a million-point
    sweep's points at once. Every second the loop checks the cluster (:class:`_ClusterWatch`): the
    client's connection (when it drops, distributed cancels every future with
    ``scheduler-connection-lost``) and the worker count. Raises :class:`ClusterGone` when the
    scheduler is lost, when the cluster has had no worker for ``worker_timeout`` seconds, or when a
    chunk fails on the workers (:func:`_chunk_failure`).
    """
    from distributed import as_completed

    resolver = spec.resolver
    client, cluster = dask_client(scheduler, jobs)
    watch = _ClusterWatch(client, scheduler or "of the local cluster", worker_timeout)
    waiting = iter(todo)
    running: dict[Any, int] = {}
    finished = as_completed(loop=client.loop, with_results=True, raise_errors=False)

    def submit(room: int) -> None:
        for c, start, stop in itertools.islice(waiting, max(room, 0)):
            future = client.submit(
                _dask_task, resolver, c, spec.batch(start, stop), key=f"{key_prefix}-{c:06d}", retries=TASK_RETRIES
            )
            running[future] = c
            finished.add(future)

    try:
        room = jobs or 2 * max(1, watch.start())
        submit(room)
        while running:
            batch = finished.next_batch(block=False)
            if not batch:
                time.sleep(_POLL_S)
                threads = watch.poll()
                if threads is not None:
                    room = jobs or 2 * threads
                    submit(room - len(running))
                continue
            for future, result in batch:
                chunk = running.pop(future)
                if future.status == "finished" or _is_chunk_result(result):
                    yield result  # (a result in hand stays good when its worker dies afterwards: status "lost")
                    continue
                raise _chunk_failure(chunk, future.status, result, watch.lost)
            submit(room - len(running))
    finally:
        _stop_dask(client, cluster, running)


class _ClusterWatch:
    """The health of a Dask sweep's cluster: the client's connection and the worker count, checked at
    most every :data:`_HEALTH_S` seconds; raises :class:`ClusterGone` when the scheduler is lost or
    the cluster has had no worker for ``worker_timeout`` seconds."""

    def __init__(self, client: Any, where: str, worker_timeout: float) -> None:
        self.client, self.where, self.worker_timeout = client, where, worker_timeout
        self.lost = f"lost the Dask scheduler {where}"
        self.had_workers = False
        self.workerless_since: float | None = None
        self.next_check = 0.0

    def threads(self) -> tuple[int, int]:
        """``(workers, threads)`` of the cluster now."""
        from concurrent.futures import CancelledError  # (what distributed raises; not asyncio's)

        if self.client.status != "running":
            raise ClusterGone(self.lost)
        try:
            info = self.client.scheduler_info(n_workers=0)
        except (OSError, CancelledError):  # (the builtin TimeoutError is an OSError)
            raise ClusterGone(self.lost) from None
        return int(info.get("n_workers", 0)), int(info.get("total_threads", 0))

    def start(self) -> int:
        """The first check: the cluster's threads now (a cluster without workers yet starts the clock)."""
        workers, threads = self.threads()
        self.had_workers = workers > 0
        self.next_check = time.monotonic() + _HEALTH_S
        self.workerless_since = None if self.had_workers else time.monotonic()
        return threads

    def poll(self) -> int | None:
        """When a check is due and the cluster has workers, its thread count; else ``None``."""
        now = time.monotonic()
        if now < self.next_check:
            return None
        self.next_check = now + _HEALTH_S
        workers, threads = self.threads()
        if workers:
            self.had_workers, self.workerless_since = True, None
            return threads
        if self.workerless_since is None:
            self.workerless_since = now
        elif now - self.workerless_since > self.worker_timeout:
            what = "lost its last worker" if self.had_workers else "has had no worker"
            raise ClusterGone(f"the Dask cluster {self.where} {what} (none for {self.worker_timeout:g} s)")
        return None


def _chunk_failure(chunk: int, status: str, result: Any, lost: str) -> ClusterGone:
    """What a chunk's future that did not bring its columns says (``status``: the future's): cancelled
    (the scheduler's connection, or another reason), killed its workers, or raised ``TASK_RETRIES + 1``
    times."""
    from concurrent.futures import CancelledError

    from distributed import KilledWorker

    if status == "cancelled" or isinstance(result, CancelledError):
        reason = getattr(result, "reason", "scheduler-connection-lost")
        return ClusterGone(
            lost
            if reason == "scheduler-connection-lost"
            else f"chunk {chunk} was cancelled on the Dask cluster ({reason})"
        )
    error = result[1] if isinstance(result, tuple) and len(result) == 3 else result
    if isinstance(error, KilledWorker):
        return ClusterGone(
            f"chunk {chunk} killed {error.allowed_failures + 1} Dask workers "
            "(each died while running it; see the workers' logs)"
        )
    return ClusterGone(f"chunk {chunk} failed on a Dask worker ({TASK_RETRIES + 1} tries): {error_message(error)}")


def _stop_dask(client: Any, cluster: Any, running: dict[Any, int]) -> None:
    """Cancel the futures still running, close the client, and the local cluster if the sweep started one."""
    if running and client.status == "running":
        with contextlib.suppress(Exception):
            client.cancel(list(running), force=True)
    running.clear()
    with contextlib.suppress(Exception):
        client.close(timeout=5)
    if cluster is not None:
        with contextlib.suppress(Exception):
            cluster.close(timeout=10)


def _is_chunk_result(result: Any) -> bool:
    """Whether ``result`` is what :func:`_dask_task` returns, ``(chunk, columns, where)``, rather than the
    ``(type, exception, traceback)`` of a failed task."""
    return isinstance(result, tuple) and len(result) == 3 and isinstance(result[0], int) and isinstance(result[1], dict)


class _HeldErrors(logging.Handler):
    """Holds distributed's ERROR records while a sweep runs; drops the rest."""

    def __init__(self) -> None:
        super().__init__(logging.ERROR)
        self.records: list[logging.LogRecord] = []

    def emit(self, record: logging.LogRecord) -> None:
        self.records.append(record)

    def drop(self) -> None:
        self.records.clear()


@contextlib.contextmanager
def quiet_distributed(enabled: bool = True) -> Iterator[_HeldErrors]:
    """Silence distributed's log for the duration of a Dask sweep; keep its real errors.

    distributed logs connection changes (``Connection to ... has been closed``, reconnects,
    a client closing) at INFO and WARNING, which on a lost scheduler become dozens of lines
    around the one that matters. While the sweep runs, the handlers of the ``distributed``
    loggers are replaced by one that holds ERROR records and drops the rest; at the end the
    held errors are logged as usual, unless the sweep stopped because the cluster was lost
    (:meth:`_HeldErrors.drop`: the one-line message says that).
    """
    held = _HeldErrors()
    if enabled:
        with contextlib.suppress(ImportError):  # (no dask extra: dask_client says so)
            import distributed  # noqa: F401  (configures its loggers)
    loggers = [
        logger
        for name, logger in list(logging.root.manager.loggerDict.items())
        if enabled
        and (name == "distributed" or name.startswith("distributed."))
        and isinstance(logger, logging.Logger)
        and logger.handlers
    ]
    saved = [(logger, logger.handlers[:]) for logger in loggers]
    for logger, _ in saved:
        logger.handlers = [held]
    try:
        yield held
    finally:
        for logger, handlers in saved:
            logger.handlers = handlers
        for record in held.records:
            logging.getLogger(record.name).handle(record)


def dask_client(scheduler: str | None, jobs: int | None) -> tuple[Any, Any]:
    """A client of the scheduler at ``scheduler`` (or of a new local cluster of ``jobs`` workers)."""
    try:
        from distributed import Client, LocalCluster
    except ImportError:
        raise TailrightInputError(
            "the dask backend needs the dask extra: pip install 'tailright[dask]'", source="--backend"
        ) from None
    if scheduler is None:
        cluster = LocalCluster(n_workers=jobs or os.cpu_count() or 1, threads_per_worker=1, processes=True)
        return Client(cluster), cluster
    try:
        return Client(scheduler, timeout="10s"), None
    except (OSError, TimeoutError) as exc:
        raise TailrightInputError(
            f"cannot reach the dask scheduler {scheduler!r}: {exc}", source="--scheduler"
        ) from None


__all__ = ["ClusterGone", "dask_client", "execute_dask", "quiet_distributed"]
