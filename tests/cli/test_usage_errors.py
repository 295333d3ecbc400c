"""The command line's own usage errors are one line, exit status 2, no traceback (like bad input)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SWEEPS = Path(__file__).resolve().parents[2] / "sweeps"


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


@pytest.mark.parametrize(
    ("args", "fragments"),
    [
        (("simulate", "--max-time", "3"), ("--max-time", "e.g. '3 s'")),  # the option's unit (default 3 s)
        (("simulate", "--sample-step", "0.5"), ("--sample-step", "e.g. '0.5 ms'")),
        (("simulate", "--initial-slip", "12.5"), ("--initial-slip", "e.g. '12.5 cm/s'")),
        (("animate", "--frame-step", "2", "--out", "a.gif"), ("--frame-step", "e.g. '2 ms'")),
        (("simulate", "--robot", "nope.yaml"), ("--robot nope.yaml: no such file",)),
        (("simulate", "--surface", "nope.yaml"), ("--surface nope.yaml: no such file",)),
        (("animate", "--trajectory", "nope.parquet", "--out", "a.gif"), ("--trajectory nope.parquet: no such file",)),
        (("plot", "fig6b", "nope.parquet", "--out", "a.png"), ("TABLE.parquet nope.parquet: no such file",)),
        (
            ("plot", "fig4a", str(SWEEPS / "fig4a.parquet"), "--motor", "nope.yaml", "--out", "a.png"),
            ("--motor nope.yaml: no such file",),
        ),
        (("table", "info", "nope.parquet"), ("TABLE.parquet nope.parquet: no such file",)),
        (("sweep", "nope.yaml"), ("SPEC.yaml nope.yaml: no such file",)),
        (("table", "check", "nope.parquet", "nope2.parquet"), ("FRESH nope.parquet: no such file",)),
    ],
)
def test_bad_input_names_the_option_it_came_from(args, fragments, tmp_path, monkeypatch, capsys) -> None:
    from tailright.cli import main

    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", ["tailright", *args])
    with pytest.raises(SystemExit) as exit_info:
        main()
    assert exit_info.value.code == 2
    err = capsys.readouterr().err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), err
    for fragment in fragments:
        assert fragment in lines[0], (fragment, lines[0])
