"""Optuna studies: storage, sampler, workers, resume, and the trial table.

Storage (:func:`open_storage`)
    ``sqlite:///FILE`` (the default: ``RESULTS.optuna.db`` next to the output), any SQLAlchemy
    database URL (``postgresql://...``, ``mysql://...``: many machines), or ``journal:FILE``
    (Optuna's journal file, for shared file systems where SQLite's locking is unreliable).

Workers (:func:`run_worker`)
    Every worker, in-process (``--jobs 1``), in a process of its own (``--jobs N``) or on another
    machine (the same command with ``--storage URL --study NAME``), runs the same loop on the one
    stored study: under a lock (a file lock, shared by the workers of one machine) it reaps the
    stale trials, counts the trials complete, running or waiting, and asks for a new trial while
    that count is below the budget; then it evaluates the design
    (:func:`tailright.optimize.objectives.evaluate_design`) and tells the result. A waiting trial (a
    retry) is asked for first. So the workers of a machine never overshoot the budget; workers of
    several machines may, by at most one trial per extra machine.

Resume (:func:`reap_stale`)
    Each worker marks its running trial with its host, pid and process start time, and refreshes a
    heartbeat every :data:`HEARTBEAT_SECONDS`. A running trial whose process is gone (same host: the
    pid is dead, a zombie, or a new process) or whose heartbeat is older than :data:`STALE_SECONDS`
    (another host) is stale: it is failed and retried (Optuna's
    :class:`~optuna.storages.RetryHeartbeatStaleTrialCallback`: a waiting trial with the same
    parameters, which records the trial it retries). So a study killed with SIGKILL and continued
    with ``--resume`` loses no trial (the one that was running is evaluated again) and duplicates
    none (finished trials are never re-run). Optuna's own heartbeat is for RDB storages only; this one
    works on the journal file too, and tells a dead local worker at once instead of after a grace period.

Sampler (:func:`make_sampler`)
    Passed explicitly every time a study is opened (Optuna does not store it). TPE (multivariate,
    constant liar) for one objective, NSGA-II for several, or random. The seed of worker ``k`` that
    joins a study of ``n`` trials is the spec's seed when ``k = n = 0`` (a fresh study on one worker:
    reproducible), else a hash of (seed, k, n): workers and resumed runs do not repeat each other's
    random draws.
"""

from __future__ import annotations

import contextlib
import hashlib
import math
import os
import socket
import tempfile
import threading
import time
import warnings
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.jsonable import jsonable
from tailright.optimize.objectives import evaluate_design, violation_columns
from tailright.optimize.spec import OptimizeSpec

HEARTBEAT_SECONDS = 5.0
"""How often a worker refreshes the heartbeat of its running trial."""
STALE_SECONDS = 60.0
"""A running trial of another host whose heartbeat is older than this is taken as lost."""
MAX_RETRY = 3
"""A design whose evaluation kills its worker this many times is not tried again."""
FINGERPRINT_ATTR = "tailright_fingerprint"
HOST = socket.gethostname()


class StudyInterrupted(Exception):
    """Ctrl-C: the trials told so far are in the storage; ``--resume`` continues."""

    def __init__(self, complete: int, budget: int):
        super().__init__(f"interrupted at {complete} of {budget} trials")
        self.complete = complete
        self.budget = budget


def _optuna() -> Any:
    import optuna

    optuna.logging.set_verbosity(optuna.logging.WARNING)
    warnings.filterwarnings("ignore", category=optuna.exceptions.ExperimentalWarning)
    return optuna


# --------------------------------------------------------------------------------------
# Storage


def default_storage(out: Path) -> str:
    """The default storage of an output ``RESULTS.parquet``: ``sqlite:///RESULTS.optuna.db`` beside it."""
    return f"sqlite:///{out.with_name(out.stem + '.optuna.db')}"


def open_storage(url: str) -> Any:
    """An Optuna storage for ``url`` (see the module docstring); a bad URL is a one-line input error."""
    optuna = _optuna()
    if url.startswith("journal:"):
        path = Path(url[len("journal:") :]).expanduser()
        if not path.name:
            raise TailrightInputError("expected journal:FILE", source="--storage")
        path.parent.mkdir(parents=True, exist_ok=True)
        from optuna.storages.journal import JournalFileBackend

        return optuna.storages.JournalStorage(JournalFileBackend(str(path)))
    if "://" not in url:
        raise TailrightInputError(
            f"expected a database URL (sqlite:///study.db, postgresql://...) or journal:FILE, got {url!r}",
            source="--storage",
        )
    engine_kwargs: dict[str, Any] = {}
    if url.startswith("sqlite:///"):
        path = Path(url[len("sqlite:///") :]).expanduser()
        path.parent.mkdir(parents=True, exist_ok=True)
        engine_kwargs = {"creator": lambda: _sqlite_connection(path)}
    try:
        return optuna.storages.RDBStorage(url, engine_kwargs=engine_kwargs)
    except Exception as exc:  # SQLAlchemy: a bad URL, a missing driver, a refused connection
        message = " ".join(str(exc).split())
        raise TailrightInputError(f"cannot open {url}: {type(exc).__name__}: {message}", source="--storage") from None


def _sqlite_connection(path: Path) -> Any:
    """A SQLite connection in write-ahead-log mode with ``synchronous=NORMAL``: a commit is not flushed to
    the disk (about 9 ms here, and a trial makes about twenty), yet a committed trial survives the
    process being killed (only a power loss can drop the last commits, and the file stays consistent).
    Workers wait up to 60 s for each other's write lock. (WAL needs a local disk: on NFS use journal:FILE.)"""
    import sqlite3

    connection = sqlite3.connect(str(path), timeout=60, check_same_thread=False)
    connection.execute("PRAGMA journal_mode=WAL")
    connection.execute("PRAGMA synchronous=NORMAL")
    return connection


def _lock_path(url: str, study_name: str) -> Path:
    """The file lock the workers of one machine share: beside a local storage file, else in the temp folder."""
    for prefix in ("sqlite:///", "journal:"):
        if url.startswith(prefix):
            path = Path(url[len(prefix) :]).expanduser()
            return path.with_name(f"{path.name}.{study_name}.lock")
    digest = hashlib.sha256(f"{url}|{study_name}".encode()).hexdigest()[:16]
    return Path(tempfile.gettempdir()) / f"tailright-study-{digest}.lock"


@contextlib.contextmanager
def _file_lock(path: Path) -> Iterator[None]:
    import fcntl

    with open(path, "a+") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


# --------------------------------------------------------------------------------------
# Sampler and study


def worker_seed(seed: int | None, worker: int, existing: int) -> int | None:
    """The sampler seed of worker ``worker`` joining a study of ``existing`` trials (module docstring)."""
    if seed is None:
        return None
    if worker == 0 and existing == 0:
        return seed
    return int(hashlib.sha256(f"{seed}:{worker}:{existing}".encode()).hexdigest()[:8], 16)


def make_sampler(spec: OptimizeSpec, seed: int | None) -> Any:
    """The spec's sampler, seeded."""
    optuna = _optuna()
    if spec.sampler == "random":
        return optuna.samplers.RandomSampler(seed=seed)
    if spec.sampler == "nsga2":
        return optuna.samplers.NSGAIISampler(seed=seed, **spec.sampler_options)
    return optuna.samplers.TPESampler(seed=seed, multivariate=True, constant_liar=True, **spec.sampler_options)


@dataclass(frozen=True)
class StudyInfo:
    """Where a study lives and what it was when this run opened it."""

    storage: str
    study_name: str
    created: bool
    trials_before: int


def prepare_study(
    spec: OptimizeSpec, storage_url: str, study_name: str, *, resume: bool, force: bool, join: bool
) -> StudyInfo:
    """Create the study, or open the stored one of the same spec.

    An existing study is continued with ``resume`` or ``join`` (``--study NAME`` given: another
    machine's study to fill), deleted first with ``force``, and otherwise an error; a stored study
    of a different spec (fingerprint) is never continued.
    """
    optuna = _optuna()
    storage = open_storage(storage_url)
    names = {s.study_name for s in optuna.study.get_all_study_summaries(storage, include_best_trial=False)}
    if study_name in names and force:
        optuna.delete_study(study_name=study_name, storage=storage)
        names.discard(study_name)
    if study_name in names:
        study = optuna.load_study(study_name=study_name, storage=storage, sampler=make_sampler(spec, None))
        stored = study.user_attrs.get(FINGERPRINT_ATTR)
        if stored != spec.fingerprint():
            raise TailrightInputError(
                f"study {study_name!r} in {storage_url} was made by another spec (fingerprint {stored}, this spec "
                f"{spec.fingerprint()}); give another --study, or --force to start it over",
                source="--study",
            )
        if not (resume or join):
            raise TailrightInputError(
                f"study {study_name!r} already exists in {storage_url} ({len(study.trials)} trials); "
                "--resume continues it, --force starts it over",
                source="--study",
            )
        return StudyInfo(storage_url, study_name, False, len(study.trials))
    study = optuna.create_study(
        study_name=study_name,
        storage=storage,
        directions=spec.directions,
        sampler=make_sampler(spec, None),
        load_if_exists=True,  # another machine may create it at the same moment
    )
    if study.user_attrs.get(FINGERPRINT_ATTR) not in (None, spec.fingerprint()):
        raise TailrightInputError(f"study {study_name!r} was just created by another spec", source="--study")
    study.set_user_attr(FINGERPRINT_ATTR, spec.fingerprint())
    study.set_user_attr("spec_file", spec.source)
    study.set_user_attr("spec_text", spec.text)
    study.set_user_attr("objectives", [[o.metric, o.direction] for o in spec.objectives])
    return StudyInfo(storage_url, study_name, True, len(study.trials))


# --------------------------------------------------------------------------------------
# Stale trials


def _proc_stat(pid: int) -> list[str]:
    """The fields of ``/proc/PID/stat`` after the command name (state first, start time at 19)."""
    with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as handle:
        return handle.read().rsplit(")", 1)[1].split()


def _process_start(pid: int) -> str | None:
    """The kernel's start time of process ``pid``, ``None`` when unknown."""
    try:
        fields = _proc_stat(pid)
    except OSError:
        return None
    return fields[19] if len(fields) > 19 else None


def _process_alive(pid: int, start: str | None) -> bool:
    """Whether ``pid`` is still the process that started at ``start`` (a zombie is dead)."""
    try:
        fields = _proc_stat(pid)
    except FileNotFoundError:
        return False
    except OSError:  # no /proc: ask the kernel
        try:
            os.kill(pid, 0)
        except ProcessLookupError:
            return False
        except PermissionError:
            return True
        return True
    if fields and fields[0] == "Z":
        return False
    return start is None or (len(fields) > 19 and fields[19] == start)


def is_stale(trial: Any, now: float | None = None) -> bool:
    """Whether a running trial has lost its worker (module docstring)."""
    worker = trial.user_attrs.get("worker")
    if isinstance(worker, Mapping) and worker.get("host") == HOST and isinstance(worker.get("pid"), int):
        return not _process_alive(worker["pid"], worker.get("start"))
    beat = trial.user_attrs.get("heartbeat")
    if not isinstance(beat, (int, float)):
        beat = trial.datetime_start.timestamp() if trial.datetime_start is not None else None
    return beat is not None and (now or time.time()) - float(beat) > STALE_SECONDS


def reap_stale(study: Any) -> list[int]:
    """Fail every stale running trial and queue its retry; the numbers of the trials failed."""
    optuna = _optuna()
    from optuna.trial import TrialState

    failed = []
    for trial in study.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        if not is_stale(trial):
            continue
        try:
            study.tell(trial.number, state=TrialState.FAIL)
        except (ValueError, RuntimeError, optuna.exceptions.UpdateFinishedTrialError):
            continue  # another worker reaped it first (or its worker finished it just now)
        _retry(study, trial)
        failed.append(trial.number)
    return failed


def _retry(study: Any, trial: Any) -> None:
    """Queue a failed trial's parameters again (Optuna's retry callback, which records the trial it retries),
    without its worker's marks."""
    import copy

    optuna = _optuna()
    frozen = copy.deepcopy(trial)
    frozen.user_attrs = {k: v for k, v in frozen.user_attrs.items() if k not in ("worker", "heartbeat", "row")}
    optuna.storages.RetryHeartbeatStaleTrialCallback(max_retry=MAX_RETRY)(study, frozen)


class _Heartbeat:
    """A thread that refreshes the heartbeat of the worker's running trial."""

    def __init__(self) -> None:
        self.trial: Any = None
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, name="tailright-heartbeat", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.wait(HEARTBEAT_SECONDS):
            trial = self.trial
            if trial is None:
                continue
            with contextlib.suppress(Exception):  # the trial was told meanwhile
                trial.set_user_attr("heartbeat", time.time())

    def close(self) -> None:
        self._stop.set()
        self._thread.join(timeout=1.0)


# --------------------------------------------------------------------------------------
# The worker loop


def _count(study: Any) -> tuple[int, int, int]:
    """Complete, running and waiting trials."""
    from optuna.trial import TrialState

    counts = {TrialState.COMPLETE: 0, TrialState.RUNNING: 0, TrialState.WAITING: 0}
    for trial in study.get_trials(deepcopy=False, states=tuple(counts)):
        counts[trial.state] += 1
    return counts[TrialState.COMPLETE], counts[TrialState.RUNNING], counts[TrialState.WAITING]


def run_worker(
    spec: OptimizeSpec,
    storage_url: str,
    study_name: str,
    budget: int,
    *,
    worker: int = 0,
    on_trial: Callable[[], None] | None = None,
    poll: float = 0.5,
) -> int:
    """Fill the stored study up to ``budget`` complete trials (module docstring); the trials this worker told."""
    optuna = _optuna()
    storage = open_storage(storage_url)
    existing = len(optuna.load_study(study_name=study_name, storage=storage).trials)
    study = optuna.load_study(
        study_name=study_name, storage=storage, sampler=make_sampler(spec, worker_seed(spec.seed, worker, existing))
    )
    distributions = {v.path: v.distribution() for v in spec.variables}
    identity = {"host": HOST, "pid": os.getpid(), "start": _process_start(os.getpid()), "worker": worker}
    lock = _lock_path(storage_url, study_name)
    heartbeat = _Heartbeat()
    told = 0
    try:
        while True:
            trial = None
            with _file_lock(lock):
                reap_stale(study)
                complete, running, waiting = _count(study)
                if waiting or complete + running + waiting < budget:
                    trial = study.ask(distributions)
                    trial.set_user_attr("worker", identity)  # (its first heartbeat: the trial's start time)
            if trial is None:
                if running == 0:
                    return told
                time.sleep(poll)  # other workers' trials are running: wait for them (or for them to go stale)
                continue
            heartbeat.trial = trial
            try:
                evaluation = evaluate_design(spec, trial.params, index=trial.number)
                _record(trial, evaluation)
                study.tell(trial, evaluation.objective_values(spec))
            except BaseException:
                heartbeat.trial = None
                _abandon(study, trial)
                raise
            heartbeat.trial = None
            told += 1
            if on_trial is not None:
                on_trial()
    finally:
        heartbeat.close()


def _record(trial: Any, evaluation: Any) -> None:
    trial.set_user_attr("row", jsonable(evaluation.row))
    for name, value in evaluation.violations.items():
        trial.set_constraint(name, value)


def _abandon(study: Any, trial: Any) -> None:
    """An evaluation stopped by Ctrl-C (or a bug): fail the trial and queue its retry, as if it had gone stale."""
    from optuna.trial import TrialState

    with contextlib.suppress(Exception):
        study.tell(trial, state=TrialState.FAIL)
        _retry(study, next(t for t in study.get_trials(deepcopy=False) if t.number == trial.number))


def _worker_process(
    spec: OptimizeSpec, storage_url: str, study_name: str, budget: int, worker: int, parent: int
) -> None:
    """A ``--jobs N`` worker process: :func:`run_worker`, ending itself if the parent dies (SIGKILL)."""
    import signal
    import sys

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(0.2)
        os._exit(1)  # the running trial stays RUNNING with a dead pid: the next run reaps and retries it

    threading.Thread(target=watch, name="tailright-parent-watch", daemon=True).start()
    signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        run_worker(spec, storage_url, study_name, budget, worker=worker)
    except KeyboardInterrupt:
        sys.exit(130)


# --------------------------------------------------------------------------------------
# A run: one or several workers, with progress


@dataclass
class Progress:
    """The study as of now: trial counts and the best feasible value of each objective."""

    complete: int = 0
    running: int = 0
    failed: int = 0
    feasible: int = 0
    best: list[float | None] = field(default_factory=list)
    front: int = 0


def snapshot(study: Any, spec: OptimizeSpec) -> Progress:
    """:class:`Progress` from the stored trials."""
    from tailright.optimize.pareto import pareto_mask

    progress = Progress(best=[None] * len(spec.objectives))
    values = []
    for trial in study.get_trials(deepcopy=False):
        state = trial.state.name
        if state == "RUNNING":
            progress.running += 1
        elif state == "FAIL":
            progress.failed += 1
        if state != "COMPLETE":
            continue
        progress.complete += 1
        if not all(v <= 0 for v in trial.constraints.values()):
            continue
        progress.feasible += 1
        values.append(list(trial.values))
        for k, (value, objective) in enumerate(zip(trial.values, spec.objectives, strict=True)):
            best = progress.best[k]
            if math.isfinite(value) and (best is None or objective.sign * value < objective.sign * best):
                progress.best[k] = value
    progress.front = sum(pareto_mask(values, spec.directions))
    return progress


@dataclass(frozen=True)
class RunReport:
    seconds: float
    told: int
    workers: int


def run_study(
    spec: OptimizeSpec,
    info: StudyInfo,
    budget: int,
    *,
    jobs: int = 1,
    on_progress: Callable[[Progress], None] | None = None,
    poll: float = 0.5,
) -> RunReport:
    """Fill the study with ``jobs`` workers (in-process for one); Ctrl-C raises :class:`StudyInterrupted`."""
    import multiprocessing

    optuna = _optuna()
    study = optuna.load_study(
        study_name=info.study_name, storage=open_storage(info.storage), sampler=make_sampler(spec, None)
    )

    def report() -> None:
        if on_progress is not None:
            on_progress(snapshot(study, spec))

    started = time.perf_counter()
    before = snapshot(study, spec).complete
    report()
    try:
        if jobs == 1:
            run_worker(spec, info.storage, info.study_name, budget, worker=0, on_trial=report)
        else:
            context = multiprocessing.get_context("spawn")
            processes = [
                context.Process(
                    target=_worker_process,
                    args=(spec, info.storage, info.study_name, budget, k, os.getpid()),
                    name=f"tailright-optimize-{k}",
                )
                for k in range(jobs)
            ]
            for process in processes:
                process.start()
            try:
                while any(p.is_alive() for p in processes):
                    time.sleep(poll)
                    report()
            finally:
                for process in processes:
                    process.join(timeout=10)
            bad = [p.exitcode for p in processes if p.exitcode not in (0, None)]
            if 130 in bad or -2 in bad:
                raise KeyboardInterrupt
            if bad:
                raise RuntimeError(f"an optimisation worker exited with status {bad[0]} (see its error above)")
    except KeyboardInterrupt:
        raise StudyInterrupted(snapshot(study, spec).complete, budget) from None
    report()
    after = snapshot(study, spec).complete
    return RunReport(time.perf_counter() - started, after - before, jobs)


# --------------------------------------------------------------------------------------
# The trial table


def trial_rows(spec: OptimizeSpec, study: Any) -> list[dict[str, Any]]:
    """One row per trial (every state), with ``pareto`` marking the non-dominated feasible trials."""
    from tailright.optimize.pareto import pareto_mask

    trials = sorted(study.get_trials(deepcopy=False), key=lambda t: t.number)
    rows = []
    values: list[list[float] | None] = []
    feasible: list[bool] = []
    for trial in trials:
        row: dict[str, Any] = {"trial": trial.number, "state": trial.state.name.lower()}
        stored = trial.user_attrs.get("row") if trial.state.name == "COMPLETE" else None
        if stored is not None:
            row.update(stored)
        else:
            for variable in spec.variables:
                if variable.path in trial.params:
                    row[variable.column] = variable.axis.display(trial.params[variable.path])
        row["feasible"] = bool(stored is not None and stored.get("feasible"))
        row["retry_of"] = trial.system_attrs.get("failed_trial")
        worker = trial.user_attrs.get("worker")
        row["worker"] = f"{worker['host']}:{worker['pid']}" if isinstance(worker, Mapping) else None
        start, end = trial.datetime_start, trial.datetime_complete
        row["started_at"] = start.isoformat() if start is not None else None
        row["duration_s"] = (end - start).total_seconds() if start is not None and end is not None else None
        rows.append(row)
        values.append(list(trial.values) if stored is not None else None)
        feasible.append(row["feasible"])
    for row, on_front in zip(rows, pareto_mask(values, spec.directions, feasible), strict=True):
        row["pareto"] = on_front
    return rows


def trial_columns(spec: OptimizeSpec) -> list[tuple[str, str]]:
    """The trial table's ``(column, type)`` list."""
    from tailright.optimize.metrics import metric_column
    from tailright.optimize.objectives import metric_columns, surface_columns

    columns: list[tuple[str, str]] = [("trial", "int64"), ("state", "string")]
    columns += [(v.column, v.axis.column_type) for v in spec.variables]
    columns += [(metric_column(m), "float64") for m in metric_columns(spec)]
    columns += [(column, "float64") for _, column in violation_columns(spec)]
    columns += [("feasible", "bool"), ("pareto", "bool")]
    columns += [(c, "string" if c.startswith("outcome_") else "float64") for c in surface_columns(spec)]
    columns += [
        ("error", "string"),
        ("retry_of", "int64"),
        ("worker", "string"),
        ("started_at", "string"),
        ("duration_s", "float64"),
    ]
    return columns


def load_study(spec: OptimizeSpec, info: StudyInfo) -> Any:
    optuna = _optuna()
    return optuna.load_study(
        study_name=info.study_name, storage=open_storage(info.storage), sampler=make_sampler(spec, None)
    )


__all__ = [
    "HEARTBEAT_SECONDS",
    "STALE_SECONDS",
    "Progress",
    "RunReport",
    "StudyInfo",
    "StudyInterrupted",
    "default_storage",
    "is_stale",
    "load_study",
    "make_sampler",
    "open_storage",
    "prepare_study",
    "reap_stale",
    "run_study",
    "run_worker",
    "snapshot",
    "trial_columns",
    "trial_rows",
    "worker_seed",
]
