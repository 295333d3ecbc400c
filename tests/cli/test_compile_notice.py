"""The notice that the fast solver is being compiled: shown only when loading it takes long."""

from __future__ import annotations

import io
import subprocess
import sys
import time

from rich.console import Console

from tailright.cli.common import compile_notice


def _console() -> tuple[Console, io.StringIO]:
    buffer = io.StringIO()
    return Console(file=buffer, width=200), buffer


def test_a_slow_block_gets_the_notice_once() -> None:
    console, buffer = _console()
    with compile_notice(after_s=0.05, console=console):
        time.sleep(0.3)
    time.sleep(0.05)
    assert buffer.getvalue().count("compiling the fast terrestrial solver") == 1


def test_a_quick_block_or_an_early_done_gets_none() -> None:
    console, buffer = _console()
    with compile_notice(after_s=0.2, console=console):
        pass
    with compile_notice(after_s=0.2, console=console) as done:
        done()
        time.sleep(0.4)
    time.sleep(0.05)
    assert buffer.getvalue() == ""


def test_warm_up_loads_the_solver_in_a_fresh_process() -> None:
    code = (
        "from tailright.cli.common import warm_fast_solver\n"
        "from tailright.physics import hybrid\n"
        "from tailright.profiles.load import load_robot, load_surface\n"
        "before = len(hybrid.simulate_core.signatures)\n"
        "warm_fast_solver(load_robot('velociroach'), load_surface('wood'))\n"
        "print(before, len(hybrid.simulate_core.signatures))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["0", "1"], "not loaded before, loaded (or compiled) after"
