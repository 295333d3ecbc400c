"""The notice that the fast solver is being compiled: shown when numba's disk cache is cold or stale,
whatever the time loading takes (tailright.jit_cache reads the cache numba would read)."""

from __future__ import annotations

import io
import os
import pickle
import subprocess
import sys
import time
from pathlib import Path

import pytest
from rich.console import Console

from tailright.cli.common import compile_notice
from tailright.jit_cache import cache_folders, cached_functions, fast_solver_cache_is_warm, index_name

KERNEL = """import numba


@numba.njit(cache=True)
def twice(x):
    return 2.0 * x


@numba.njit(cache=True)
def never_called(x):
    return x


def plain(x):
    return x
"""


def _console() -> tuple[Console, io.StringIO]:
    buffer = io.StringIO()
    return Console(file=buffer, width=200), buffer


@pytest.fixture
def kernel(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A one-function numba module in a tmp folder, with its own NUMBA_CACHE_DIR."""
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "numba-cache"))
    monkeypatch.delenv("NUMBA_DISABLE_JIT", raising=False)
    module = tmp_path / "kernels" / "tiny_kernel.py"
    module.parent.mkdir()
    module.write_text(KERNEL)
    return module


def _compile(module: Path) -> None:
    code = f"import sys; sys.path.insert(0, {str(module.parent)!r}); import {module.stem} as k; print(k.twice(2.0))"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env=os.environ)
    assert proc.returncode == 0 and proc.stdout.strip() == "4.0", proc.stderr


def test_the_cache_is_cold_until_numba_has_written_it_and_stale_once_the_source_changes(kernel: Path) -> None:
    assert cached_functions(kernel.read_text()) == {"twice": 4, "never_called": 9}
    assert not fast_solver_cache_is_warm(kernel, ["twice"]), "no cache yet"
    _compile(kernel)
    index = cache_folders(kernel)[0] / index_name(kernel, "twice", 4)
    assert index.is_file(), sorted(p.name for p in index.parent.iterdir())
    assert fast_solver_cache_is_warm(kernel, ["twice"])
    assert not fast_solver_cache_is_warm(kernel, None), "never_called has no compiled signature"
    assert not fast_solver_cache_is_warm(kernel, ["no_such_function"])
    kernel.write_text(KERNEL + "\n# an edit: numba's source stamp changes, its index no longer applies\n")
    assert not fast_solver_cache_is_warm(kernel, ["twice"]), "stale: the source changed"
    _compile(kernel)
    assert fast_solver_cache_is_warm(kernel, ["twice"]), "recompiled for the new source"


def test_an_index_of_another_numba_version_or_without_its_data_file_is_cold(kernel: Path) -> None:
    _compile(kernel)
    index = cache_folders(kernel)[0] / index_name(kernel, "twice", 4)
    original = index.read_bytes()
    with io.BytesIO(original) as raw:
        pickle.load(raw)
        rest = raw.read()
    index.write_bytes(pickle.dumps("0.1.0") + rest)
    assert not fast_solver_cache_is_warm(kernel, ["twice"]), "numba ignores another version's index"
    index.write_bytes(original)
    assert fast_solver_cache_is_warm(kernel, ["twice"])
    for data in index.parent.glob("tiny_kernel.twice-*.nbc"):
        data.unlink()
    assert not fast_solver_cache_is_warm(kernel, ["twice"]), "the index points at a data file that is gone"


def test_the_notice_follows_the_cache_not_the_clock(kernel: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    console, buffer = _console()
    with compile_notice(console, module=kernel, functions=["twice"]):
        pass  # quick, but the cache is cold: numba would compile
    assert buffer.getvalue().count("compiling the fast terrestrial solver") == 1
    _compile(kernel)
    console, buffer = _console()
    with compile_notice(console, module=kernel, functions=["twice"]) as done:
        time.sleep(0.5)  # a busy machine loading a warm cache slowly
        done()
    assert buffer.getvalue() == "", "warm cache: no notice however long loading takes"
    monkeypatch.setenv("NUMBA_DISABLE_JIT", "1")
    kernel.write_text(KERNEL + "\n# stale\n")
    with compile_notice(console, module=kernel, functions=["twice"]):
        pass
    assert buffer.getvalue() == "", "NUMBA_DISABLE_JIT=1 compiles nothing"


def test_the_shipped_solver_module_declares_its_entry_point() -> None:
    from tailright.jit_cache import FAST_SOLVER_ENTRY_POINTS, FAST_SOLVER_MODULE, SWEEP_ENTRY_POINTS

    declared = cached_functions(FAST_SOLVER_MODULE.read_text())
    for entry_points in (FAST_SOLVER_ENTRY_POINTS, SWEEP_ENTRY_POINTS):
        assert set(entry_points) <= set(declared), (entry_points, sorted(declared))


def test_warm_up_loads_the_solver_in_a_fresh_process() -> None:
    code = (
        "from tailright.cli.common import warm_fast_solver\n"
        "from tailright.physics import hybrid\n"
        "from tailright.jit_cache import fast_solver_cache_is_warm\n"
        "from tailright.profiles.load import load_robot, load_surface\n"
        "before = len(hybrid.simulate_core.signatures)\n"
        "warm_fast_solver(load_robot('velociroach'), load_surface('wood'))\n"
        "print(before, len(hybrid.simulate_core.signatures), fast_solver_cache_is_warm())\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["0", "1", "True"], "not loaded before; loaded (or compiled) and cached after"
