"""Running the command line in the CLI tests (in this process, or in a subprocess where the process is
what is tested) and the assertions they share."""

from __future__ import annotations

import contextlib
import io
import logging
import os
import signal
import subprocess
import sys
import time
import traceback
import warnings
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path


def assert_input_error(result: subprocess.CompletedProcess[str], *fragments: str) -> None:
    """Exit status 2, no traceback, exactly one ``error:`` line on stderr holding every fragment."""
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    assert "Traceback" not in result.stderr + result.stdout
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), result.stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])


CLI_ENV = {"COLUMNS": "200"}
"""What every CLI test's command sees besides the test process's environment (a wide terminal); and no
``$TAILRIGHT_PROFILES`` (:data:`tailright.profiles.files.ENV_VAR`): the shipped profiles and ``--profiles``
only."""


def cli_environment(extra: Mapping[str, str] | None = None) -> dict[str, str]:
    """The environment of a CLI test's command: ours, with :data:`CLI_ENV` and ``extra``, without
    ``$TAILRIGHT_PROFILES``."""
    env = {**os.environ, **CLI_ENV, **(extra or {})}
    env.pop("TAILRIGHT_PROFILES", None)
    return env


def run_cli(
    *args: str, cwd: Path | None = None, env: Mapping[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    """``tailright ARGS`` run in this process, as the console script runs it: through
    :func:`tailright.cli.main` (the entry point's handling of bad input: one ``error:`` line, exit
    status 2, no traceback), with :func:`cli_environment` (plus ``env``) in ``os.environ``, ``cwd``
    as the working folder, an empty stdin, and what it writes to ``sys.stdout`` and ``sys.stderr``
    read back as ``subprocess.run(..., text=True)`` reads a pipe (universal newlines; Python warnings
    printed on stderr under Python's default filters, not pytest's). An exception
    :func:`~tailright.cli.main` lets through (a bug) is its traceback on stderr and exit status 1, as
    in the real process. Everything is put back afterwards: ``os.environ``, the working folder,
    ``sys.argv``, the standard streams, ``sys.excepthook`` (typer sets its own), the signal handlers
    and the warning filters.

    Returns what :func:`spawn_cli` returns (``returncode``, ``stdout``, ``stderr``), minus the 1-4 s
    that each new interpreter spends importing numpy, pandas and numba and loading the compiled
    solver. Use :func:`spawn_cli` where the process is what is tested."""
    from tailright.cli import exit_status, main

    saved_environment = dict(os.environ)
    saved_cwd = os.getcwd()
    saved_argv = sys.argv
    saved_streams = (sys.stdin, sys.stdout, sys.stderr)
    saved_excepthook = sys.excepthook
    saved_signals = {number: signal.getsignal(number) for number in (signal.SIGINT, signal.SIGTERM)}
    out, err = _CapturedStream(), _CapturedStream()
    status: object = 0
    try:
        os.environ.clear()
        os.environ.update(cli_environment(env))
        if cwd is not None:
            os.chdir(cwd)
        sys.argv = ["tailright", *args]
        sys.stdin, sys.stdout, sys.stderr = io.StringIO(), out, err
        _redirect_logging({saved_streams[1]: out, saved_streams[2]: err, sys.__stderr__: err})
        with warnings.catch_warnings():
            _default_warning_filters(err)
            try:
                main(list(args), prog_name="tailright")
            except SystemExit as exc:
                status = exc.code
            except Exception:
                traceback.print_exc(file=err)
                status = 1
            returncode = exit_status(status)
    finally:
        _redirect_logging({out: saved_streams[1], err: saved_streams[2]})
        sys.stdin, sys.stdout, sys.stderr = saved_streams
        sys.excepthook = saved_excepthook
        sys.argv = saved_argv
        os.chdir(saved_cwd)
        os.environ.clear()
        os.environ.update(saved_environment)
        for number, handler in saved_signals.items():
            if signal.getsignal(number) is not handler and handler is not None:
                signal.signal(number, handler)
    return subprocess.CompletedProcess(["tailright", *args], returncode, out.text(), err.text())


class _CapturedStream(io.TextIOWrapper):
    """A standard stream for :func:`run_cli`: UTF-8 text over bytes (with ``.buffer``), not a terminal."""

    def __init__(self) -> None:
        super().__init__(io.BytesIO(), encoding="utf-8", errors="backslashreplace", write_through=True)

    def text(self) -> str:
        """What was written, decoded as ``subprocess.run(..., text=True)`` decodes it (universal newlines)."""
        self.flush()
        raw = self.buffer.getvalue().decode("utf-8", errors="replace")  # type: ignore[attr-defined]
        return raw.replace("\r\n", "\n").replace("\r", "\n")


def _redirect_logging(streams: Mapping[object, io.TextIOBase]) -> None:
    """Point every logging handler that writes to one of ``streams``' keys at its value instead.

    A library's logging handler keeps the stream it was made with (optuna's and distributed's are
    ``sys.stderr`` of that moment): during :func:`run_cli` they write to the captured stderr, as in
    the command's own process, and a handler made during a run goes back to the test's streams after it."""
    loggers = [logging.getLogger(), *logging.Logger.manager.loggerDict.values()]
    for logger in loggers:
        for handler in getattr(logger, "handlers", ()):
            if isinstance(handler, logging.StreamHandler) and handler.stream in streams:
                with contextlib.suppress(AttributeError):  # (logging's last resort reads sys.stderr when it writes)
                    handler.setStream(streams[handler.stream])


def _default_warning_filters(stream: io.TextIOBase) -> None:
    """Python's own warning filters of a plain ``python`` process (not pytest's), warnings printed on ``stream``."""
    warnings.resetwarnings()
    warnings.filterwarnings("ignore", category=ResourceWarning)
    warnings.filterwarnings("ignore", category=ImportWarning)
    warnings.filterwarnings("ignore", category=PendingDeprecationWarning)
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    warnings.filterwarnings("default", category=DeprecationWarning, module="__main__")

    def show(message, category, filename, lineno, file=None, line=None) -> None:
        stream.write(warnings.formatwarning(message, category, filename, lineno, line))

    warnings.showwarning = show


def spawn_cli(
    *args: str, cwd: Path | None = None, env: Mapping[str, str] | None = None, timeout: float = 600
) -> subprocess.CompletedProcess[str]:
    """``python -m tailright ARGS`` in a subprocess, with :func:`cli_environment` (plus ``env``): for the
    tests of the process itself (its exit status and stderr from the real entry point, signals, start-up);
    the others use :func:`run_cli`."""
    return subprocess.run(
        [sys.executable, "-m", "tailright", *args],
        capture_output=True,
        text=True,
        cwd=cwd,
        env=cli_environment(env),
        timeout=timeout,
    )


HOLD = ".hold-after-checkpoint"
"""The file that holds a sweep after each checkpoint while it exists (``tailright.sweep.checkpoints.HOLD_ENV``)."""


def release(folder: Path) -> None:
    """Let a sweep held by :func:`sweep_at_first_checkpoint` go on."""
    (folder / HOLD).unlink(missing_ok=True)


@contextlib.contextmanager
def sweep_at_first_checkpoint(folder: Path, args: Sequence[str]) -> Iterator[subprocess.Popen[str]]:
    """``python -m tailright ARGS`` (a sweep with ``--out T``) in its own process group, as a terminal runs it,
    yielded once its first chunk checkpoint is in ``T.parts``; the whole group is killed on the way out.

    The sweep is held after that checkpoint (the test hook ``TAILRIGHT_HOLD_AFTER_CHECKPOINT``) until
    :func:`release`: whatever the test sends it arrives while the sweep is still running, however fast or
    loaded the machine. With ``--jobs N`` (N > 1) it is also yielded only once its N loky workers ignore
    SIGINT (their initializer has run, read from ``/proc``): one worker may finish a chunk while another is
    still importing, and a Ctrl-C then is that worker's ``KeyboardInterrupt`` traceback, a race of
    start-up that the tests of a running sweep are not about."""
    from tailright.sweep.checkpoints import HOLD_ENV

    hold = folder / HOLD
    hold.touch()
    env = {**os.environ, "COLUMNS": "300", HOLD_ENV: str(hold)}
    env.pop("TAILRIGHT_PROFILES", None)
    out = list(args)[list(args).index("--out") + 1]
    jobs = int(list(args)[list(args).index("--jobs") + 1]) if "--jobs" in args else 1
    proc = subprocess.Popen(
        [sys.executable, "-m", "tailright", *args],
        cwd=folder,
        env=env,
        text=True,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )
    parts = folder / f"{out}.parts"
    try:
        deadline = time.monotonic() + 120
        while not list(parts.glob("chunk-*.parquet")) or _workers_interruptible(proc.pid, jobs):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no checkpoint (or workers not started) after 120 s"
            time.sleep(0.02)
        yield proc
    finally:
        release(folder)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)


def _workers_interruptible(pid: int, jobs: int) -> bool:
    """Whether fewer than ``jobs`` loky workers of process ``pid`` ignore SIGINT yet (never, for one job
    or without ``/proc``)."""
    proc = Path("/proc")
    if jobs <= 1 or not (proc / "self" / "status").exists():
        return False
    ready = 0
    for stat in proc.glob("[0-9]*/stat"):
        try:
            if int(stat.read_text().rsplit(")", 1)[1].split()[1]) != pid:
                continue
            if b"LokyProcess" not in (stat.parent / "cmdline").read_bytes():
                continue
            status = (stat.parent / "status").read_text()
        except (OSError, IndexError, ValueError):
            continue
        ignored = next((line.split()[1] for line in status.splitlines() if line.startswith("SigIgn:")), "0")
        ready += bool(int(ignored, 16) & (1 << (signal.SIGINT - 1)))
    return ready < jobs
