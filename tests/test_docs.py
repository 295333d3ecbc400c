"""The documentation does not drift from the code.

* **Tutorials run.** Every ``console`` block marked ``<!-- test -->`` in ``docs/`` and in the README
  is executed: each ``$`` line with bash, in a temporary folder holding copies of ``sweeps/`` and ``examples/``, the
  venv's ``tailright`` first on ``PATH``; it must exit 0, and the lines the page shows under it must
  appear in its output, in order (whitespace collapsed, ``…`` standing for any text). A block marked
  ``<!-- test: file -->`` is written to the file named by its ``title="..."``. The rules are on the
  Development page of the docs (``docs/development.md``, "The documentation").
* **The command reference is complete**: every command of the typer app has a section in
  ``docs/guide/cli.md`` naming each of its options, and every section is a command.
* **Outputs are documented**: every table column a model declares, every parameter path and its
  column, every model option, every failure reason and every key of every command's ``--json``.
"""

from __future__ import annotations

import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
BIN = Path(sys.executable).parent
COLUMNS = "100"

MARKER = re.compile(r"^<!--\s*test(?::\s*(?P<flags>[^>]*?))?\s*-->\s*$")
PAGE_MARKER = re.compile(r"^<!--\s*test-page:\s*(?P<flags>[^>]*?)\s*-->\s*$")
FENCE = re.compile(r"^(?P<fence>`{3,})\s*(?P<lang>[\w-]*)(?P<attrs>.*)$")
TITLE = re.compile(r'title="(?P<title>[^"]+)"')


# ------------------------------------------------------------------------------ parsing


@dataclass
class Command:
    """One ``$`` line (with its continuation lines) and the output lines shown under it."""

    text: str
    expected: list[str] = field(default_factory=list)


@dataclass
class Block:
    """A marked fenced block: commands to run, or a file to write."""

    line: int
    flags: set[str]
    commands: list[Command] = field(default_factory=list)
    path: str | None = None
    content: str = ""


@dataclass
class Page:
    """The marked blocks of one Markdown page, in order, and the page's own flags."""

    path: Path
    blocks: list[Block]
    flags: list[str]

    @property
    def slow(self) -> bool:
        return any("slow" in block.flags for block in self.blocks)


def _console_commands(lines: list[str], start: int) -> list[Command]:
    commands: list[Command] = []
    pending: str | None = None
    for number, raw in enumerate(lines, start):
        if pending is not None:
            pending += "\n" + raw
            if not raw.rstrip().endswith("\\"):
                commands.append(Command(pending))
                pending = None
            continue
        if raw.startswith("$ "):
            text = raw[2:]
            if text.rstrip().endswith("\\"):
                pending = text
            else:
                commands.append(Command(text))
        elif raw.strip():
            assert commands, f"line {number}: output shown before any '$ ' command"
            commands[-1].expected.append(raw)
    assert pending is None, f"a command ending in '\\' runs off the end of its block (line {start})"
    return commands


def parse_page(path: Path) -> Page:
    """The marked blocks of ``path``: ``<!-- test[: flags] -->`` right before a fenced block."""
    lines = path.read_text(encoding="utf-8").split("\n")
    page_flags: list[str] = []
    if lines and (match := PAGE_MARKER.match(lines[0])):
        page_flags = match.group("flags").split()
    blocks: list[Block] = []
    i = 0
    while i < len(lines):
        match = MARKER.match(lines[i].strip())
        if not match:
            i += 1
            continue
        flags = set((match.group("flags") or "").split())
        j = i + 1
        while j < len(lines) and not lines[j].strip():
            j += 1
        fence = FENCE.match(lines[j].strip()) if j < len(lines) else None
        assert fence, f"{path.name}:{i + 1}: a test marker must be followed by a fenced block"
        indent = len(lines[j]) - len(lines[j].lstrip())
        end = j + 1
        while end < len(lines) and lines[end].strip() != fence.group("fence"):
            end += 1
        assert end < len(lines), f"{path.name}:{j + 1}: unclosed fenced block"
        body = [line[indent:] for line in lines[j + 1 : end]]
        block = Block(line=j + 1, flags=flags)
        if "file" in flags:
            title = TITLE.search(fence.group("attrs"))
            assert title, f"{path.name}:{j + 1}: a 'test: file' block needs a title=\"PATH\""
            block.path = title.group("title")
            block.content = "\n".join(body) + "\n"
        else:
            assert fence.group("lang") == "console", f"{path.name}:{j + 1}: a tested block is ```console"
            block.commands = _console_commands(body, j + 2)
            assert block.commands, f"{path.name}:{j + 1}: a tested console block without a '$ ' command"
        blocks.append(block)
        i = end + 1
    return Page(path, blocks, page_flags)


def marked_pages() -> list[Page]:
    """Every page with a marked block: the README and ``docs/**/*.md`` (not ``docs/_pending/``, drafts
    waiting to be folded into the pages)."""
    docs = [path for path in sorted(DOCS.rglob("*.md")) if "_pending" not in path.relative_to(DOCS).parts]
    pages = [parse_page(path) for path in [ROOT / "README.md", *docs]]
    return [page for page in pages if page.blocks]


def _name(path: Path) -> str:
    return str(path.relative_to(ROOT))


# ------------------------------------------------------------------------------ running


def _normal(text: str) -> str:
    return " ".join(text.split())


def _pattern(shown: str) -> re.Pattern[str]:
    return re.compile(".*".join(re.escape(part) for part in _normal(shown).split("…")))


def missing_lines(expected: list[str], output: str) -> list[str]:
    """The shown lines that do not appear, in order, in ``output`` (empty: all found)."""
    actual = [_normal(line) for line in output.splitlines()]
    cursor = 0
    for k, shown in enumerate(expected):
        pattern = _pattern(shown)
        for n in range(cursor, len(actual)):
            if pattern.search(actual[n]):
                cursor = n + 1
                break
        else:
            return expected[k:]
    return []


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return int(sock.getsockname()[1])


def _environment() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if k not in ("TAILRIGHT_PROFILES", "FORCE_COLOR")}
    env.update(
        PATH=f"{BIN}{os.pathsep}{env.get('PATH', '')}", COLUMNS=COLUMNS, NO_COLOR="1", TERM="dumb", PYTHONUNBUFFERED="1"
    )
    return env


def _stop(process: subprocess.Popen[bytes]) -> None:
    if process.poll() is None:
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(timeout=20)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait(timeout=20)


def run_page(page: Page, folder: Path) -> None:
    """Run every marked block of ``page`` in ``folder``, in order, as a user would (in a clone: ``sweeps/`` and
    ``examples/`` are there)."""
    shutil.copytree(ROOT / "sweeps", folder / "sweeps")
    shutil.copytree(ROOT / "examples", folder / "examples")
    substitutions: dict[str, str] = {}
    flags = list(page.flags)
    while flags:
        flag = flags.pop(0)
        if flag == "free-port":
            substitutions[flags.pop(0)] = str(_free_port())
        else:
            raise AssertionError(f"{page.path.name}: unknown test-page flag {flag!r}")

    def substitute(text: str) -> str:
        for old, new in substitutions.items():
            text = text.replace(old, new)
        return text

    env = _environment()
    background: list[subprocess.Popen[bytes]] = []
    try:
        for block in page.blocks:
            where = f"{_name(page.path)}:{block.line}"
            if block.path is not None:
                target = folder / block.path
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_text(substitute(block.content), encoding="utf-8")
                continue
            for command in block.commands:
                text = substitute(command.text)
                expected = [substitute(line) for line in command.expected]
                if "background" in block.flags:
                    log = folder / f".background-{len(background)}.log"
                    with log.open("wb") as stream:
                        process = subprocess.Popen(
                            ["bash", "-c", text],
                            cwd=folder,
                            env=env,
                            stdout=stream,
                            stderr=subprocess.STDOUT,
                            start_new_session=True,
                        )
                    background.append(process)
                    deadline = time.monotonic() + 120
                    while missing_lines(expected, log.read_text(errors="replace")):
                        assert process.poll() is None, f"{where}: `{text}` exited:\n{log.read_text()}"
                        assert time.monotonic() < deadline, f"{where}: `{text}` never printed {expected}"
                        time.sleep(0.2)
                    continue
                result = subprocess.run(
                    ["bash", "-c", text],
                    cwd=folder,
                    env=env,
                    stdout=subprocess.PIPE,
                    stderr=subprocess.STDOUT,
                    timeout=900,
                )
                output = result.stdout.decode(errors="replace")
                assert result.returncode == 0, f"{where}: `{text}` exited {result.returncode}:\n{output}"
                missing = missing_lines(expected, output)
                assert not missing, f"{where}: `{text}`: not in its output: {missing[0]!r}\n--- output:\n{output}"
    finally:
        for process in background:
            _stop(process)


PAGES = marked_pages()


@pytest.mark.parametrize(
    "page",
    [pytest.param(page, id=_name(page.path), marks=[pytest.mark.slow] if page.slow else []) for page in PAGES],
)
def test_tutorial_commands_run_and_print_what_the_page_shows(page: Page, tmp_path: Path) -> None:
    run_page(page, tmp_path)


def test_every_tutorial_page_is_tested() -> None:
    tutorials = sorted(p.name for p in (DOCS / "tutorials").glob("*.md") if p.name != "index.md")
    assert tutorials, "no tutorial pages"
    assert sorted(p.path.name for p in PAGES if p.path.parent.name == "tutorials") == tutorials


def test_the_runner_checks_output_in_order_with_ellipses() -> None:
    output = "a  b   c\nwrote x.parquet: 30 points in 1.7 s\nlast line\n"
    assert missing_lines(["a b c", "wrote x.parquet: 30 points in … s", "last"], output) == []
    assert missing_lines(["last line", "a b c"], output) == ["a b c"]
    assert missing_lines(["wrote y.parquet"], output) == ["wrote y.parquet"]


def test_the_parser_reads_commands_continuations_output_and_files(tmp_path: Path) -> None:
    page = tmp_path / "p.md"
    page.write_text(
        '<!-- test-page: free-port 8786 -->\n# t\n\n<!-- test: file -->\n```yaml title="a/b.yaml"\nk: 1\n```\n\n'
        "<!-- test: slow -->\n```console\n$ echo one \\\n  two\none two\n$ true\n```\n\n"
        "```console\n$ not tested\n```\n",
        encoding="utf-8",
    )
    parsed = parse_page(page)
    assert parsed.flags == ["free-port", "8786"] and parsed.slow
    assert [(b.path, b.content) for b in parsed.blocks[:1]] == [("a/b.yaml", "k: 1\n")]
    assert [(c.text, c.expected) for c in parsed.blocks[1].commands] == [
        ("echo one \\\n  two", ["one two"]),
        ("true", []),
    ]
    assert len(parsed.blocks) == 2


# ------------------------------------------------------------------------------ the command reference


def _command_tree() -> dict[str, list[str]]:
    """Command path (``plot heatmap``) -> its option names (``--x``, ``--no-figures``, ...)."""
    import typer

    from tailright.cli import app

    tree: dict[str, list[str]] = {}

    def walk(command: Any, path: list[str]) -> None:
        subcommands = getattr(command, "commands", None)
        if subcommands:
            for name, sub in subcommands.items():
                walk(sub, [*path, name])
            return
        names = [
            name
            for param in command.params
            if param.param_type_name == "option"
            for name in [*param.opts, *param.secondary_opts]
            if name.startswith("--") and name != "--help"
        ]
        tree[" ".join(path)] = names

    walk(typer.main.get_command(app), [])
    return tree


def _sections(text: str) -> dict[str, str]:
    parts = re.split(r"^## `tailright ([a-z0-9 -]+)`\s*$", text, flags=re.MULTILINE)
    return {parts[k]: parts[k + 1] for k in range(1, len(parts), 2)}


def test_every_command_and_option_is_in_the_command_reference() -> None:
    text = (DOCS / "guide" / "cli.md").read_text(encoding="utf-8")
    sections = _sections(text)
    tree = _command_tree()
    assert len(tree) >= 18, sorted(tree)
    missing_commands = sorted(set(tree) - set(sections))
    assert not missing_commands, f"commands without a section in docs/guide/cli.md: {missing_commands}"
    stale = sorted(set(sections) - set(tree))
    assert not stale, f"sections of docs/guide/cli.md for commands that do not exist: {stale}"
    missing = [
        f"tailright {path} {name}"
        for path, names in tree.items()
        for name in names
        if f"`{name}`" not in sections[path]
    ]
    assert not missing, f"options missing from their command's section of docs/guide/cli.md: {missing}"
    assert "`--version`" in text


# ------------------------------------------------------------------------------ outputs


def _mentions(page: str, names: list[str]) -> list[str]:
    text = (DOCS / "guide" / page).read_text(encoding="utf-8")
    return [name for name in names if f"`{name}`" not in text]


def test_every_model_column_option_and_reason_is_documented() -> None:
    import numpy as np

    from tailright.physics.layout import REASONS
    from tailright.physics.results import Trajectory
    from tailright.profiles.parameters import PARAMETER_PATHS, column_name
    from tailright.sweep.models import MODELS

    columns = [
        name
        for model in MODELS.values()
        for name, _ in (*model.outputs, *(c for _, group in model.conditional for c in group))
    ]
    columns += ["point_id", "point_index", "status", "error"]
    assert not _mentions("outputs.md", sorted(set(columns))), "sweep table columns missing from outputs.md"
    empty = np.zeros(0)
    trajectory = Trajectory(*([empty] * 14), mode=[], phase=[]).to_pandas()
    assert not _mentions("outputs.md", list(trajectory.columns)), "trajectory columns missing from outputs.md"
    paths = [*PARAMETER_PATHS, *(column_name(p) for p in PARAMETER_PATHS)]
    assert not _mentions("parameters.md", paths), "parameter paths or columns missing from parameters.md"
    options = sorted({name for model in MODELS.values() for name in model.options})
    option_columns = sorted({spec.column for model in MODELS.values() for spec in model.options.values()})
    assert not _mentions("sweep-spec.md", [*options, *option_columns, *MODELS]), "options missing from sweep-spec.md"
    reasons = [reason for reason in REASONS if reason]
    assert not _mentions("flight-rules.md", reasons), "failure reasons missing from flight-rules.md"


def test_every_spec_key_distribution_and_monte_carlo_column_is_documented() -> None:
    from tailright.sweep.montecarlo import SUCCESS_COLUMN, TRIAL_COLUMNS, summary_columns
    from tailright.sweep.spec import TOP_KEYS
    from tailright.sweep.uncertain import DISTRIBUTIONS

    keys = [
        *TOP_KEYS,
        *DISTRIBUTIONS,
        *(k for required, optional in DISTRIBUTIONS.values() for k in (*required, *optional)),
    ]
    assert not _mentions("sweep-spec.md", keys), "spec keys or distributions missing from sweep-spec.md"
    columns = [name for name, _ in (*TRIAL_COLUMNS, SUCCESS_COLUMN, *summary_columns([]))]
    assert not _mentions("outputs.md", columns), "Monte-Carlo columns missing from outputs.md"


def _keys(data: Any) -> set[str]:
    """The keys of a command's JSON: top-level, and one level into objects and lists of objects.

    ``righting_time_ms_<surface>``-style per-surface keys are folded into their pattern; the free-form
    maps of ``table info`` (``columns``, the ``metadata`` document below its first level) are not walked.
    """
    keys: set[str] = set()
    items = data if isinstance(data, list) else [data]
    for item in items:
        if not isinstance(item, dict):
            continue
        for key, value in item.items():
            keys.add(key)
            if key == "columns":
                continue
            inner = value if isinstance(value, list) else [value]
            for element in inner:
                if isinstance(element, dict):
                    keys.update(element)
    surfaces = "wood|polystyrene|tile|low_pile_carpet|high_pile_carpet|fixed_rocks|loose_rocks"
    return {re.sub(rf"_({surfaces})$", "_<surface>", key) for key in keys}


def _json(*args: str, folder: Path) -> Any:
    from tests.cli.helpers import run_cli  # (in this process: what is tested is the JSON, not the process)

    result = run_cli(*args, "--json", cwd=folder)
    assert result.returncode == 0, (args, result.stderr)
    return json.loads(result.stdout)


@pytest.mark.slow
def test_every_json_key_of_every_command_is_documented(tmp_path: Path, committed_report) -> None:
    shutil.copytree(ROOT / "sweeps", tmp_path / "sweeps")
    runs = [
        ("simulate",),
        ("simulate", "--flight", "physical"),
        ("quasi-static",),
        ("aerial",),
        ("compare",),
        ("motor-size", "-s", "wood", "--gear-ratios", "20:40", "--ratio-points", "2"),
        ("sweep", "sweeps/table2.yaml", "--out", "t.parquet"),
        ("sweep", "sweeps/table2.yaml", "--dry-run"),
        ("table", "info", "t.parquet"),
        ("table", "check", "t.parquet", "sweeps/table2.parquet"),
        ("profiles", "list"),
        ("profiles", "show", "velociroach"),
        ("sensitivity", "sens.yaml", "--dry-run"),
        ("sensitivity", "sens.yaml", "--output", "righting_time_ms", "--output", "success"),
    ]
    (tmp_path / "sens.yaml").write_text(
        "model: terrestrial\naxes:\n  tail.length: {from: 8 cm, to: 10 cm}\n  surface.mu_body: {from: 0.3, to: 0.5}\n"
        "samples: 8\n",
        encoding="utf-8",
    )
    keys = _keys(json.loads(committed_report[0].stdout))  # tailright reproduce --tables sweeps --json
    for args in runs:
        keys |= _keys(_json(*args, folder=tmp_path))
    metadata = _json("table", "info", "t.parquet", folder=tmp_path)["metadata"]
    keys |= set(metadata)
    missing = sorted(key for key in keys if key not in ("<surface>",) and _mentions("outputs.md", [key]))
    assert not missing, f"JSON keys missing from docs/guide/outputs.md: {missing}"
