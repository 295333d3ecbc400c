"""The README's quick start is what the Makefile provides, and a non-editable install finds its profiles."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def make_targets() -> set[str]:
    text = (ROOT / "Makefile").read_text()
    return set(re.findall(r"^([A-Za-z][\w-]*):", text, flags=re.MULTILINE))


def test_readme_quick_start_commands_are_makefile_targets() -> None:
    readme = (ROOT / "README.md").read_text()
    quick = readme.split("## Quick start", 1)[1].split("\n## ", 1)[0]
    commands = re.findall(r"^\s*make (\w+)\s*$", quick, flags=re.MULTILINE)
    assert commands[:2] == ["demo", "test"], commands
    assert {"demo", "test", "lint", "tables", "bench", "clean"} <= make_targets()


def test_ci_runs_the_readme_test_command() -> None:
    script = (ROOT / ".ci" / "run").read_text()
    assert "set -euo pipefail" in script and "make test" in script and "make tables" in script
    assert os.access(ROOT / ".ci" / "run", os.X_OK)


@pytest.mark.slow
def test_make_dry_run_of_demo_and_test() -> None:
    for target in ("demo", "test"):
        result = subprocess.run(["make", "-n", target], cwd=ROOT, capture_output=True, text=True)
        assert result.returncode == 0, result.stderr


@pytest.mark.slow
def test_non_editable_install_ships_the_profiles(tmp_path: Path) -> None:
    """``pip install .`` copies configs/ into the package; it loads with the source tree out of reach."""
    target = tmp_path / "site"
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--target", str(target), str(ROOT)],
        check=True,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert (target / "tailright" / "configs" / "surfaces" / "paper.yaml").is_file()
    code = (
        "import tailright; from tailright.profiles.load import shipped_configs_dir, load_robot;"
        "print(tailright.__file__); print(shipped_configs_dir()); print(load_robot('velociroach').tail.length)"
    )
    env = {**os.environ, "PYTHONPATH": str(target)}
    out = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True, check=True
    ).stdout.split()
    assert out[0].startswith(str(target)) and out[1].startswith(str(target)), out
    assert float(out[2]) == pytest.approx(0.09)
