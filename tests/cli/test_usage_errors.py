"""The command line's own usage errors are one line, exit status 2, no traceback (like bad input)."""

from __future__ import annotations

import subprocess
import sys

import pytest


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "tailright", *args], capture_output=True, text=True, timeout=120)


@pytest.mark.parametrize(
    ("args", "expected"),
    [
        (("simulate", "--flight", "balistic"), "'balistic' is not one of 'paper', 'ballistic'"),
        (("simulate", "--surfac", "wood"), "No such option: --surfac"),
        (("sweep",), "Missing argument 'SPEC.yaml'"),
        (("bogus",), "No such command 'bogus'"),
        (("aerial", "--tail-end-mass", "2"), "such as 5% or a mass such as 4g"),
        (("simulate", "--set", "tail.length=12"), "e.g. '12 cm'"),
    ],
)
def test_usage_error_is_one_line(args: tuple[str, ...], expected: str) -> None:
    proc = run(*args)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith("error: ") and expected in lines[0]
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_help_and_version_still_exit_zero() -> None:
    assert run("--help").returncode == 0
    version = run("--version")
    assert version.returncode == 0 and version.stdout.startswith("tailright ")
    bare = run()  # a bare command prints its help
    assert "Usage" in bare.stdout and bare.stderr.strip() == ""
