"""A malformed file in a profile folder is an error only when it is the profile asked for (issue 16).

Before, ``simulate -r r-typo`` reported ``tails/malformed.yaml: malformed YAML ...``: finding the
robot's tail by name read every file in ``tails/``, and one broken file stopped every lookup.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from tests.cli.helpers import assert_input_error, run_cli

from tailright.errors import ProfileError
from tailright.profiles.catalog import catalog
from tailright.profiles.load import find_profile, list_profiles, load_any, load_robot, load_tail

ROBOT = (
    "body: {mass: 76.7 g, inertia: 583 g*cm^2, width: 7.5 cm, height: 4.5 cm}\n"
    "shell: velociroach-shell\ntail: carbon-9cm\nmotor: pololu-hp-30\n"
)


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    """A profile folder with a robot ``r-typo`` (shipped parts), a malformed tail and a broken motor catalog."""
    for sub in ("robots", "tails", "motors"):
        (tmp_path / sub).mkdir()
    (tmp_path / "robots" / "r-typo.yaml").write_text(ROBOT)
    (tmp_path / "tails" / "malformed.yaml").write_text("mass: [0.8 g\nlength: 9 cm\n")
    (tmp_path / "motors" / "broken-line.yaml").write_text("motors:\n  - {gear_ratio: 30}\n")
    return tmp_path


def test_other_lookups_skip_the_broken_file(folder: Path) -> None:
    robot = load_robot("r-typo", [folder])  # finds carbon-9cm among tails/ holding malformed.yaml
    assert robot.tail.name == "carbon-9cm"
    assert load_tail("carbon-9cm", [folder]).length == pytest.approx(0.09)


def test_the_broken_file_is_an_error_when_it_is_the_one_asked_for(folder: Path) -> None:
    with pytest.raises(ProfileError, match=r"tails/malformed\.yaml: malformed YAML at line \d"):
        load_tail("malformed", [folder])
    with pytest.raises(ProfileError, match=r"tails/malformed\.yaml: malformed YAML"):
        load_any("malformed", [folder])
    with pytest.raises(ProfileError, match=r"broken-line\.yaml: motors: every catalog motor needs a name"):
        load_any("broken-line", [folder])


def test_suggestions_skip_the_broken_file_and_name_it_as_unreadable(folder: Path) -> None:
    with pytest.raises(ProfileError) as info:
        find_profile("tail", "malformed-x", [folder])
    message = str(info.value)
    assert "did you mean 'malformed'" not in message
    assert "known tails: carbon-9cm (unreadable, see tailright profiles list: " in message
    assert "malformed.yaml" in message


def test_list_marks_the_broken_files_and_keeps_the_others(folder: Path) -> None:
    entries = list_profiles([folder])
    broken = {e.name: e for e in entries if e.broken}
    assert set(broken) == {"malformed", "broken-line"}
    assert "malformed YAML" in broken["malformed"].error
    assert broken["broken-line"].kind == "motor"
    assert {"r-typo", "velociroach", "carbon-9cm", "wood", "pololu-hp-30"} <= {e.name for e in entries}


def test_the_motor_catalog_leaves_a_broken_file_out(folder: Path) -> None:
    names = {m.name for m in catalog([folder])}
    assert "pololu-hp-30" in names and "pololu-hp-6v-100" in names
    assert not any(name.startswith("broken") for name in names)


def test_cli_simulate_with_a_broken_tail_file_beside(folder: Path) -> None:
    result = run_cli("simulate", "-r", "r-typo", "--profiles", str(folder), "--json", cwd=folder)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["righted"] is True


def test_cli_profiles_show_of_the_broken_file_is_one_line(folder: Path) -> None:
    assert_input_error(
        run_cli("profiles", "show", "malformed", "--profiles", str(folder), cwd=folder),
        "tails/malformed.yaml",
        "malformed YAML",
    )


def test_cli_profiles_list_shows_the_broken_file(folder: Path) -> None:
    table = run_cli("profiles", "list", "--profiles", str(folder), cwd=folder)
    assert table.returncode == 0, table.stderr
    row = next(line for line in table.stdout.splitlines() if "malformed" in line)
    assert "broken" in row and "malformed YAML" in row, row
    listed = run_cli("profiles", "list", "--profiles", str(folder), "--json", cwd=folder)
    entries = {e["name"]: e for e in json.loads(listed.stdout)}
    assert entries["malformed"]["broken"] is True and "malformed YAML" in entries["malformed"]["error"]
    assert entries["carbon-9cm"]["broken"] is False and entries["carbon-9cm"]["error"] is None


def test_libyaml_and_the_python_parser_read_every_shipped_file_alike() -> None:
    """read_yaml parses with libyaml when PyYAML has it: the same data as yaml.safe_load, every file."""
    import yaml

    from tailright.profiles.files import compose_yaml

    root = Path(__file__).resolve().parents[2]
    files = sorted([*root.glob("configs/**/*.yaml"), *root.glob("sweeps/*.yaml")])
    assert len(files) > 10
    for path in files:
        text = path.read_text(encoding="utf-8")
        assert yaml.SafeLoader("").construct_document(compose_yaml(text)) == yaml.safe_load(text), path
