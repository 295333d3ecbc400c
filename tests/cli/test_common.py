"""``tailright.cli.common``'s consoles: made for the stream and the terminal width of the moment they print."""

from __future__ import annotations

import io
import os
import subprocess
import sys

import pytest
from rich.progress import Progress

from tailright.cli.common import err_console, out_console


def test_a_console_imported_at_80_columns_prints_at_the_columns_of_the_moment() -> None:
    """Imported while ``$COLUMNS`` is 80 (as in a pytest-xdist worker), used at 200: 200 wide. (A
    ``Console()`` made at import keeps the width ``$COLUMNS`` had then, for the whole process.)"""
    code = (
        "import os\n"
        "from tailright.cli.common import err_console, out_console\n"
        "os.environ['COLUMNS'] = '200'\n"
        "print(out_console.width, err_console.width)\n"
    )
    env = {**os.environ, "COLUMNS": "80"}
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert result.stdout.split() == ["200", "200"], result.stdout + result.stderr


def test_the_consoles_follow_columns_and_the_streams_from_one_command_to_the_next(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A program that runs several commands in one process (the test suite) gets each command's width:
    a console made once would keep the first one's ``$COLUMNS`` (80 under pytest-xdist) for all."""
    monkeypatch.setenv("COLUMNS", "80")
    assert (out_console.width, err_console.width) == (80, 80)
    monkeypatch.setenv("COLUMNS", "200")
    assert (out_console.width, err_console.width) == (200, 200)
    out_console.print("x" * 150)
    err_console.print("y" * 150)
    captured = capsys.readouterr()
    assert (captured.out, captured.err) == ("x" * 150 + "\n", "y" * 150 + "\n"), "not wrapped at 80 columns"
    buffer = io.StringIO()
    monkeypatch.setattr(sys, "stdout", buffer)
    out_console.print("to the new stdout")
    assert buffer.getvalue() == "to the new stdout\n"


def test_a_progress_bar_and_the_prints_beside_it_share_one_console(capsys: pytest.CaptureFixture[str]) -> None:
    with Progress(console=err_console, transient=True) as progress:
        progress.add_task("work", total=1)
        err_console.print("a note while the bar is live")
    assert "a note while the bar is live" in capsys.readouterr().err
    assert err_console._current() is err_console._current(), "nothing changed: the same console"  # type: ignore[attr-defined]
