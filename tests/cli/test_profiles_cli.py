"""The real CLI on real files: profiles list/show and bad input.

Bad input must give exit status 2 and one ``error:`` line on stderr naming the file and
the key, never a traceback. Every case runs through the entry point's handling of errors
(``tailright.cli.main``, in this process: ``helpers.run_cli``); one bad file goes through
``python -m tailright`` itself.
"""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from .helpers import assert_input_error, run_cli, spawn_cli

BODY = "body:\n  mass: 76.7 g\n  inertia: 583 g*cm^2\n  width: 7.5 cm\n  height: 4.5 cm\n"
PARTS = "shell: velociroach-shell\ntail: carbon-9cm\nmotor: pololu-hp-30\n"
TAIL = "mass: 0.8 g\ninertia: 135 g*cm^2\nlength: 9 cm\ncom_distance: 1.5 cm\n"


# (file, kind folder, text, fragments expected in the one-line error besides the file name)
BAD_FILES = [
    ("broken.yaml", "robots", BODY + "shell: [velociroach-shell\n" + "tail: carbon-9cm\n", ["malformed YAML", "line"]),
    ("typo.yaml", "robots", BODY.replace("mass: 76.7", "mas: 76.7") + PARTS, ["body.mas", "did you mean 'mass'"]),
    ("missing.yaml", "robots", BODY.replace("  inertia: 583 g*cm^2\n", "") + PARTS, ["body.inertia", "missing key"]),
    (
        "dimension.yaml",
        "tails",
        TAIL.replace("135 g*cm^2", "583 g"),
        ["tail.inertia", "expected mass*length^2, got '583 g'"],
    ),
    ("bare.yaml", "robots", BODY.replace("76.7 g", "76.7") + PARTS, ["body.mass", "with a unit"]),
    ("negative-mass.yaml", "tails", TAIL.replace("0.8 g", "-0.8 g"), ["tail.mass", "positive"]),
    ("zero-radius.yaml", "shells", "major_radius: 0 cm\nminor_radius: 3.5 cm\n", ["shell.major_radius", "positive"]),
    ("negative-mu.yaml", "surfaces", "mu_body: 0.4\nmu_tail: -0.2\n", ["surface.mu_tail", "at least 0"]),
    ("com-beyond.yaml", "tails", TAIL.replace("1.5 cm", "10 cm"), ["tail.com_distance", "beyond its tip"]),
    (
        "short-tail.yaml",
        "robots",
        BODY + "shell: velociroach-shell\ntail: {mass: 1 g, inertia: 10 g*cm^2, length: 3 cm, com_distance: 1 cm}\n"
        "motor: pololu-hp-30\n",
        ["tail.length", "too short", "r_h + h_c = 3.5 cm"],
    ),
    (
        "unknown-name.yaml",
        "robots",
        BODY + PARTS.replace("carbon-9cm", "carbon-99cm"),
        ["tail", "unknown tail profile 'carbon-99cm'", "carbon-9cm"],
    ),
    (
        "python-tag.yaml",
        "robots",
        BODY.replace("76.7 g", "!!python/object/apply:os.system ['echo pwned']") + PARTS,
        ["body.mass", "python/object/apply:os.system", "refused"],
    ),
    ("duplicate.yaml", "tails", TAIL + "mass: 1 g\n", ["tail.mass", "duplicate key"]),
    ("empty.yaml", "robots", "\n", ["empty"]),
    ("not-mapping.yaml", "robots", "body: 76.7 g\n" + PARTS, ["body", "expected a mapping"]),
    ("bad-unit.yaml", "shells", "major_radius: 5.5 zorks\nminor_radius: 3.5 cm\n", ["shell.major_radius"]),
    (
        "bad-published.yaml",
        "motors",
        "stall_torque: 29.5 mN*m\nno_load_speed: 77 rad/s\nvoltage: 3.7 V\npublished: [stall_torqe]\n",
        ["motor.published", "did you mean 'stall_torque'"],
    ),
    (
        "negative-inertia.yaml",
        "robots",
        BODY.replace("583 g*cm^2", "-583 g*cm^2") + PARTS,
        ["body.inertia", "positive"],
    ),
]


@pytest.mark.parametrize(("filename", "folder", "text", "fragments"), BAD_FILES, ids=[b[0] for b in BAD_FILES])
def test_bad_profile_file_is_one_line_exit_2(
    tmp_path: Path, filename: str, folder: str, text: str, fragments: list[str]
) -> None:
    path = tmp_path / folder / filename
    path.parent.mkdir(parents=True)
    path.write_text(text)
    result = run_cli("profiles", "show", str(path), cwd=tmp_path)
    assert_input_error(result, f"{folder}/{filename}", *fragments)


def test_a_bad_file_is_one_line_exit_2_from_the_real_entry_point(tmp_path: Path) -> None:
    filename, folder, text, fragments = next(b for b in BAD_FILES if b[0] == "python-tag.yaml")
    path = tmp_path / folder / filename
    path.parent.mkdir(parents=True)
    path.write_text(text)
    assert_input_error(spawn_cli("profiles", "show", str(path), cwd=tmp_path), f"{folder}/{filename}", *fragments)


def test_there_are_at_least_twelve_distinct_bad_files() -> None:
    assert len({b[0] for b in BAD_FILES}) >= 12 and len({b[2] for b in BAD_FILES}) == len(BAD_FILES)


@pytest.mark.parametrize(
    ("override", "fragments"),
    [
        ("tail.lenght=12cm", ["--set", "tail.lenght", "did you mean 'tail.length'"]),
        ("tail.length=12 g", ["--set", "tail.length", "expected length"]),
        ("tail.length=12", ["--set", "tail.length", "with a unit"]),
        ("tail.length=3cm", ["--set", "tail.length", "too short"]),
        ("body.mass=-5g", ["--set", "body.mass", "positive"]),
        ("motor.stall_torque=20", ["--set", "motor.stall_torque", "with a unit"]),
        ("tail.length", ["--set", "PATH=VALUE"]),
        ("surface.mu_tail=0.8", ["--set", "surface.mu_tail", "robot"]),
    ],
)
def test_bad_set_is_one_line_exit_2(override: str, fragments: list[str]) -> None:
    assert_input_error(run_cli("profiles", "show", "velociroach", "--set", override), *fragments)


def test_unknown_profile_name_lists_known_ones() -> None:
    assert_input_error(run_cli("profiles", "show", "velociraoch"), "unknown profile", "did you mean 'velociroach'")


def test_missing_profiles_dir_is_an_input_error(tmp_path: Path) -> None:
    assert_input_error(run_cli("profiles", "list", "--profiles", str(tmp_path / "nope")), "--profiles", "nope")


def test_show_velociroach_prints_paper_and_si_units() -> None:
    result = run_cli("profiles", "show", "velociroach")
    assert result.returncode == 0, result.stderr
    for text in (
        "body.inertia",
        "583 g*cm^2",
        "5.83e-05 kg*m^2",
        "29.5 mN*m",
        "0.0295 N*m",
        "77 rad/s",
        "tail.com_distance",
        "motor.peak_power",
        "Table I",
    ):
        assert text in result.stdout, text


def test_show_json_is_only_json() -> None:
    result = run_cli("profiles", "show", "velociroach", "--json", "--set", "tail.length=12cm")
    assert result.returncode == 0, result.stderr
    data = json.loads(result.stdout)
    rows = {row["path"]: row for row in data["parameters"]}
    assert data["kind"] == "robot" and data["components"]["motor"]["name"] == "pololu-hp-30"
    assert rows["tail.length"]["si"] == pytest.approx(0.12) and rows["tail.length"]["value"] == pytest.approx(12)
    assert rows["motor.stall_torque"]["provenance"] == "published"


def test_show_labels_set_values_and_keeps_unchanged_motor_figures_published() -> None:
    sets = ["--set", "tail.length=12cm", "--set", "motor.voltage=6V"]
    result = run_cli("profiles", "show", "velociroach", "--json", *sets)
    assert result.returncode == 0, result.stderr
    origin = {row["path"]: row["provenance"] for row in json.loads(result.stdout)["parameters"]}
    assert origin["tail.length"] == origin["motor.voltage"] == "--set"
    assert origin["motor.stall_torque"] == origin["motor.no_load_speed"] == "derived", "scaled to 6 V"
    assert origin["motor.gear_ratio"] == origin["motor.mass"] == origin["motor.rated_voltage"] == "published"
    assert origin["tail.mass"] == "", "a value nobody set carries no label"


def test_list_shows_user_and_shipped_profiles(tmp_path: Path) -> None:
    (tmp_path / "surfaces").mkdir()
    (tmp_path / "surfaces" / "lab-floor.yaml").write_text("mu_body: 0.3\nmu_tail: 0.6\nsource: our lab\n")
    result = run_cli("profiles", "list", "--json", "--profiles", str(tmp_path))
    assert result.returncode == 0, result.stderr
    entries = {(e["kind"], e["name"]): e for e in json.loads(result.stdout)}
    assert entries[("surface", "lab-floor")]["origin"] == "user"
    assert entries[("robot", "velociroach")]["origin"] == "shipped"
    assert {("surface", n) for n in ("wood", "tile", "loose-rocks")} <= set(entries)
    table = run_cli("profiles", "list", "--profiles", str(tmp_path))
    assert "lab-floor" in table.stdout and "pololu-hp-6v-1000" in table.stdout


def test_user_surface_file_by_path(tmp_path: Path) -> None:
    (tmp_path / "lab-floor.yaml").write_text("mu_body: 0.3\nmu_tail: 0.6\n")
    result = run_cli("profiles", "show", "./lab-floor.yaml", "--json", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["kind"] == "surface"


def test_version_and_help_with_examples() -> None:
    from tailright import __version__

    assert run_cli("--version").stdout.strip() == f"tailright {__version__}"
    for args in ([], ["profiles"], ["profiles", "list"], ["profiles", "show"]):
        result = run_cli(*args, "--help")
        assert result.returncode == 0 and "Example" in result.stdout, (args, result.stdout)


def test_cli_import_stays_light() -> None:
    """``tailright --help`` must not import numpy, scipy, pandas or pint."""
    code = "import sys, tailright.cli; print(sorted(m for m in ('numpy','scipy','pandas','pint') if m in sys.modules))"
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert result.stdout.strip() == "[]"
