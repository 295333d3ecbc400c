"""Assertions shared by the CLI tests."""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import sys
import time
from collections.abc import Iterator, Sequence
from pathlib import Path


def assert_input_error(result: subprocess.CompletedProcess[str], *fragments: str) -> None:
    """Exit status 2, no traceback, exactly one ``error:`` line on stderr holding every fragment."""
    assert result.returncode == 2, (result.returncode, result.stdout, result.stderr)
    assert "Traceback" not in result.stderr + result.stdout
    lines = [line for line in result.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), result.stderr
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])


def run_cli(*args: str, cwd: Path | None = None, timeout: float = 600) -> subprocess.CompletedProcess[str]:
    """``python -m tailright ARGS`` in a subprocess, wide (COLUMNS=200), without ``$TAILRIGHT_PROFILES``."""
    env = {**os.environ, "COLUMNS": "200"}
    env.pop("TAILRIGHT_PROFILES", None)
    return subprocess.run(
        [sys.executable, "-m", "tailright", *args], capture_output=True, text=True, cwd=cwd, env=env, timeout=timeout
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
    loaded the machine."""
    from tailright.sweep.checkpoints import HOLD_ENV

    hold = folder / HOLD
    hold.touch()
    env = {**os.environ, "COLUMNS": "300", HOLD_ENV: str(hold)}
    env.pop("TAILRIGHT_PROFILES", None)
    out = list(args)[list(args).index("--out") + 1]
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
        while not list(parts.glob("chunk-*.parquet")):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < deadline, "no checkpoint after 120 s"
            time.sleep(0.02)
        yield proc
    finally:
        release(folder)
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)
