"""Every command's --help reads like documentation: no markup debris, no placeholder types on flags,
and an Examples section whose examples are that command's own, each on its own line."""

from __future__ import annotations

import re

import pytest
import typer
from typer.testing import CliRunner

from tailright.cli import app


def _commands(command, path: tuple[str, ...] = ()):
    yield path, command
    for name, sub in sorted(getattr(command, "commands", {}).items()):
        yield from _commands(sub, (*path, name))


COMMANDS = [path for path, _ in _commands(typer.main.get_command(app))]


def _help(path: tuple[str, ...]) -> str:
    result = CliRunner().invoke(app, [*path, "--help"], env={"COLUMNS": "200", "TERM": "dumb"}, terminal_width=200)
    assert result.exit_code == 0, (path, result.output)
    return result.output


def test_every_command_is_walked() -> None:
    assert len(COMMANDS) > 15, COMMANDS
    assert ("plot", "fig6b") in COMMANDS and ("table",) in COMMANDS and ("profiles", "show") in COMMANDS


@pytest.mark.parametrize("path", COMMANDS, ids=lambda p: " ".join(p) or "tailright")
def test_help_has_no_debris_and_its_own_examples(path: tuple[str, ...]) -> None:
    text = _help(path)
    assert "<bool>" not in text, "a flag takes no value: no type placeholder"
    debris = [line.strip(" │") for line in text.splitlines() if re.search(r" \.(\s|$)", line)]
    assert not debris, f"a stray ' .' (rich markup eaten, e.g. an unescaped '[default: ...]'): {debris}"
    assert re.search(r"^\s*Examples?:", text, re.MULTILINE), f"{' '.join(path)} --help has no Examples section"
    examples = text[re.search(r"^\s*Examples?:", text, re.MULTILINE).start() :]
    lines = [line.strip() for line in examples.splitlines() if "tailright " in line]
    assert lines, "at least one example"
    own = " ".join(("tailright", *path))
    for line in lines:
        assert line.count("tailright ") == 1, f"two examples run together on one line: {line!r}"
        if len(path) == 2:  # a subcommand shows its own examples, not its group's
            assert line.startswith(own), f"{own} --help shows another command's example: {line!r}"
