"""``tailright sweep --backend dask`` against a real scheduler and worker, each a subprocess started here.

* the chunks are computed by the cluster's worker, even when the cluster has one thread;
* losing the scheduler, or the only worker, mid-sweep is one stderr line, exit status 75 and
  the checkpoints kept; the printed ``--resume`` command then completes the table, equal to a
  run that was never interrupted.
"""

from __future__ import annotations

import json
import os
import shlex
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from tests.cli.helpers import run_cli

from .dask_cluster import DaskProcesses, cpu_seconds

pytest.importorskip("distributed")

EXIT_CLUSTER_LOST = 75

QUICK = """
model: quasi-static
options: {num_angles: 91}
axes:
  tail.length: {from: 6 cm, to: 13 cm, num: 8}
"""

SLOW = """
model: terrestrial
options: {solver: reference}
axes:
  tail.length: {from: 7 cm, to: 15 cm, num: 5}
  zip:
    surface.mu_body: [0.2, 0.4, 0.6, 0.8]
    surface.mu_tail: [0.2, 0.4, 0.6, 0.8]
"""
"""20 points of the reference solver, about 0.1 s each: 20 chunks of one, a few seconds on one worker."""


@pytest.fixture
def dask_processes(tmp_path: Path):
    processes = DaskProcesses(tmp_path / "cluster")
    yield processes
    processes.close()


def tailright(*args: str) -> list[str]:
    return [sys.executable, "-m", "tailright", *args]


def run(args: list[str], cwd: Path, timeout: float = 180) -> subprocess.CompletedProcess[str]:
    env = {**os.environ, "COLUMNS": "300"}
    env.pop("TAILRIGHT_PROFILES", None)
    return subprocess.run(args, capture_output=True, text=True, cwd=cwd, env=env, timeout=timeout)


def data(path: Path):
    return pq.read_table(path).replace_schema_metadata(None)


def chunk_files(parts: Path) -> list[Path]:
    return sorted(parts.glob("chunk-*.parquet"))


def start_sweep(cwd: Path, *args: str) -> subprocess.Popen:
    env = {**os.environ, "COLUMNS": "300"}
    env.pop("TAILRIGHT_PROFILES", None)
    return subprocess.Popen(
        tailright(*args), cwd=cwd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )


def wait_for_chunks(parts: Path, count: int, sweep: subprocess.Popen, timeout: float = 120) -> None:
    deadline = time.monotonic() + timeout
    while len(chunk_files(parts)) < count:
        assert sweep.poll() is None, f"the sweep ended first: {sweep.communicate()}"
        assert time.monotonic() < deadline, f"fewer than {count} checkpoints after {timeout} s"
        time.sleep(0.02)


def test_every_chunk_runs_on_the_worker_of_a_one_thread_cluster(tmp_path: Path, dask_processes) -> None:
    (tmp_path / "s.yaml").write_text(QUICK)
    _, address = dask_processes.scheduler()
    worker = dask_processes.worker(address)
    before = cpu_seconds(worker.pid)
    result = run(
        tailright(
            "sweep",
            "s.yaml",
            "--out",
            "dask.parquet",
            "--backend",
            "dask",
            "--scheduler",
            address,
            "--chunk-size",
            "2",
            "--json",
        ),
        cwd=tmp_path,
    )
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    [computed_by] = report["dask_workers"]
    assert computed_by["pid"] == worker.pid, "the chunks were computed outside the cluster's worker"
    assert computed_by["chunks"] == 4, "8 points in chunks of 2: all 4 on the worker"
    assert cpu_seconds(worker.pid) > before, "the worker spent no CPU"
    meta = json.loads(pq.read_schema(tmp_path / "dask.parquet").metadata[b"tailright"])
    assert meta["run"]["dask_workers"] == report["dask_workers"] and meta["run"]["scheduler"] == address

    local = run_cli("sweep", "s.yaml", "--out", "local.parquet", "--jobs", "1", "--chunk-size", "2", cwd=tmp_path)
    assert local.returncode == 0, local.stderr
    assert data(tmp_path / "dask.parquet").equals(data(tmp_path / "local.parquet")), "Dask and in-process differ"


@pytest.mark.slow
def test_losing_the_scheduler_is_one_line_and_resume_on_a_new_one_completes_the_table(
    tmp_path: Path, dask_processes
) -> None:
    (tmp_path / "s.yaml").write_text(SLOW)
    clean = run_cli("sweep", "s.yaml", "--out", "clean.parquet", "--jobs", "1", "--chunk-size", "1", cwd=tmp_path)
    assert clean.returncode == 0, clean.stderr
    scheduler, address = dask_processes.scheduler()
    dask_processes.worker(address)
    parts = tmp_path / "t.parquet.parts"
    sweep = start_sweep(
        tmp_path,
        "sweep",
        "s.yaml",
        "--out",
        "t.parquet",
        "--backend",
        "dask",
        "--scheduler",
        address,
        "--chunk-size",
        "1",
    )
    try:
        wait_for_chunks(parts, 2, sweep)
        dask_processes.kill(scheduler)
        stdout, stderr = sweep.communicate(timeout=60)
    finally:
        if sweep.poll() is None:
            sweep.kill()
    saved = len(chunk_files(parts))
    lines = stderr.strip().splitlines()
    assert sweep.returncode == EXIT_CLUSTER_LOST, stderr
    assert len(lines) == 1, f"expected one stderr line, got {len(lines)}:\n{stderr}"
    [line] = lines
    assert line.startswith(f"error: lost the Dask scheduler {address}; "), line
    assert f"{saved} of 20 chunks saved in t.parquet.parts" in line, line
    assert stdout == "" and not (tmp_path / "t.parquet").exists()
    assert 2 <= saved < 20, saved

    command = line.split("to continue: ", 1)[1]
    words = shlex.split(command)
    assert words[:2] == ["tailright", "sweep"] and words[-1] == "--resume", command
    assert words[words.index("--scheduler") + 1] == address
    _, new_address = dask_processes.scheduler()
    dask_processes.worker(new_address)
    words[words.index("--scheduler") + 1] = new_address  # the old scheduler is gone: the same command, a new one
    resumed = run(tailright(*words[1:]), cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert f"{saved} from checkpoints" in resumed.stdout and "1 Dask worker)" in resumed.stdout, resumed.stdout
    assert data(tmp_path / "t.parquet").equals(data(tmp_path / "clean.parquet")), "resumed table differs"
    assert not parts.exists()


@pytest.mark.slow
def test_losing_the_only_worker_is_one_line_after_the_worker_timeout(tmp_path: Path, dask_processes) -> None:
    (tmp_path / "s.yaml").write_text(SLOW)
    _, address = dask_processes.scheduler()
    worker = dask_processes.worker(address)
    parts = tmp_path / "t.parquet.parts"
    sweep = start_sweep(
        tmp_path,
        "sweep",
        "s.yaml",
        "--out",
        "t.parquet",
        "--backend",
        "dask",
        "--scheduler",
        address,
        "--chunk-size",
        "1",
        "--worker-timeout",
        "2",
    )
    try:
        wait_for_chunks(parts, 1, sweep)
        dask_processes.kill(worker)
        killed = time.monotonic()
        _, stderr = sweep.communicate(timeout=60)
        waited = time.monotonic() - killed
    finally:
        if sweep.poll() is None:
            sweep.kill()
    saved = len(chunk_files(parts))
    lines = stderr.strip().splitlines()
    assert sweep.returncode == EXIT_CLUSTER_LOST, stderr
    assert len(lines) == 1, f"expected one stderr line, got {len(lines)}:\n{stderr}"
    assert f"the Dask cluster {address} lost its last worker (none for 2 s); {saved} of 20 chunks saved" in lines[0]
    assert " --worker-timeout 2 " in lines[0] and lines[0].endswith(" --resume"), lines[0]
    assert 2 <= waited < 20, f"gave up {waited:.1f} s after the worker died (timeout 2 s)"
    assert 1 <= saved < 20 and not (tmp_path / "t.parquet").exists()


def test_distributed_log_is_quiet_during_a_sweep_and_its_errors_are_kept() -> None:
    import logging

    from tailright.sweep.cluster import quiet_distributed

    seen: list[logging.LogRecord] = []
    collect = logging.Handler()
    collect.emit = seen.append  # type: ignore[method-assign]
    parent = logging.getLogger("distributed")
    with quiet_distributed():  # (imports distributed, which configures its loggers)
        pass
    parent.addHandler(collect)
    try:
        with quiet_distributed():
            logging.getLogger("distributed.core").info("Connection to tcp://127.0.0.1:1 has been closed.")
            logging.getLogger("distributed.comm").warning("Reconnecting...")
            logging.getLogger("distributed.comm").error("a real error")
            assert seen == [], "nothing is printed while the sweep runs"
        assert [r.getMessage() for r in seen] == ["a real error"], "errors are logged at the end, the noise never"
        seen.clear()
        with quiet_distributed() as held:
            logging.getLogger("distributed.comm").error("the scheduler is gone")
            held.drop()  # the sweep stopped because the cluster was lost: its one line says so
        assert seen == []
        assert parent.handlers[-1] is collect, "the handlers are restored"
    finally:
        parent.removeHandler(collect)


@pytest.mark.slow
def test_an_unreachable_scheduler_is_an_input_error_that_leaves_nothing_behind(tmp_path: Path) -> None:
    import socket

    import yaml

    from tailright.errors import TailrightInputError
    from tailright.sweep.run import run_sweep
    from tailright.sweep.spec import parse_spec

    with socket.socket() as probe:  # a port nobody listens on
        probe.bind(("127.0.0.1", 0))
        address = f"tcp://127.0.0.1:{probe.getsockname()[1]}"
    spec = parse_spec(yaml.safe_load(QUICK), source="s.yaml", text=QUICK)
    out = tmp_path / "t.parquet"
    with pytest.raises(TailrightInputError, match="cannot reach the dask scheduler"):
        run_sweep(spec, out, backend="dask", scheduler=address)
    assert not out.exists() and not (tmp_path / "t.parquet.parts").exists(), "a later run would need --resume"


def test_a_fetched_chunk_result_is_kept_whatever_its_future_says_later() -> None:
    """A chunk's result already in hand is good even once its worker has died (future status "lost");
    only a failed task's (type, exception, traceback) is an error."""
    from tailright.sweep.cluster import _is_chunk_result

    assert _is_chunk_result((3, {"status": ["ok"]}, {"address": "tcp://w:1"}))
    try:
        raise MemoryError("worker out of memory")
    except MemoryError as exc:
        assert not _is_chunk_result((type(exc), exc, exc.__traceback__))
