"""Assertions shared by the CLI tests."""

from __future__ import annotations

import os
import subprocess
import sys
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
