"""A real Dask scheduler and workers, each a subprocess (``python -m dask scheduler|worker``), for tests.

Ports are chosen by the operating system (``--port 0``; the address is read back from the
scheduler file), readiness is waited for with timeouts, and :meth:`DaskProcesses.close` kills
whatever is still running (call it from a fixture's finaliser).
"""

from __future__ import annotations

import json
import os
import signal
import socket
import subprocess
import sys
import time
from pathlib import Path


class DaskProcesses:
    """Schedulers and single-threaded workers started in ``directory``, killed by :meth:`close`."""

    def __init__(self, directory: Path):
        self.directory = directory
        directory.mkdir(parents=True, exist_ok=True)
        self.processes: list[subprocess.Popen] = []
        self._count = 0

    def _start(self, name: str, *args: str) -> tuple[subprocess.Popen, Path]:
        self._count += 1
        log = self.directory / f"{self._count:02d}-{name}.log"
        with log.open("wb") as stream:
            process = subprocess.Popen(
                [sys.executable, "-m", "dask", *args],
                cwd=self.directory,
                stdout=stream,
                stderr=subprocess.STDOUT,
                env={**os.environ, "PYTHONUNBUFFERED": "1"},
                start_new_session=True,
            )
        self.processes.append(process)
        return process, log

    def scheduler(self, timeout: float = 60) -> tuple[subprocess.Popen, str]:
        """Start a scheduler on a free port of 127.0.0.1; return it and its address once it accepts connections."""
        info = self.directory / f"scheduler-{self._count + 1:02d}.json"
        process, log = self._start(
            "scheduler",
            "scheduler",
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--no-dashboard",
            "--scheduler-file",
            str(info),
        )
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if process.poll() is not None:
                raise RuntimeError(f"the scheduler exited with {process.returncode}:\n{log.read_text()}")
            try:
                address = json.loads(info.read_text())["address"]
            except (OSError, ValueError, KeyError):
                time.sleep(0.1)
                continue
            host, port = address.removeprefix("tcp://").rsplit(":", 1)
            with socket.create_connection((host, int(port)), timeout=5):
                return process, address
        raise TimeoutError(f"no scheduler after {timeout} s:\n{log.read_text()}")

    def worker(self, address: str, timeout: float = 90) -> subprocess.Popen:
        """Start one worker process of one thread, no nanny (its pid computes); return it once registered."""
        process, log = self._start(
            "worker",
            "worker",
            address,
            "--nthreads",
            "1",
            "--nworkers",
            "1",
            "--no-nanny",
            "--no-dashboard",
            "--host",
            "127.0.0.1",
        )
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if process.poll() is not None:
                raise RuntimeError(f"the worker exited with {process.returncode}:\n{log.read_text()}")
            if "Registered to:" in log.read_text(errors="replace"):
                return process
            time.sleep(0.1)
        raise TimeoutError(f"the worker did not register after {timeout} s:\n{log.read_text()}")

    def kill(self, process: subprocess.Popen) -> None:
        """SIGKILL ``process`` (no goodbye to its peers: a crash or a lost machine) and reap it."""
        if process.poll() is None:
            os.killpg(process.pid, signal.SIGKILL)
        process.wait(timeout=30)

    def close(self) -> None:
        for process in self.processes:
            try:
                self.kill(process)
            except (ProcessLookupError, subprocess.TimeoutExpired):
                pass


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of a live process (Linux ``/proc``)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")
