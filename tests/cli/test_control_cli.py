"""The tail drive (issue 12) through the real command: --controller, --battery, controller.* / battery.* paths,
and bad controller and battery files (one line naming the file and the key, exit 2)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.cli.helpers import assert_input_error
from tests.cli.helpers import run_cli as run

DRIVE_KEYS = (
    "attempts",
    "battery_energy_J",
    "joule_loss_J",
    "gearbox_loss_J",
    "peak_current_A",
    "min_terminal_voltage_V",
    "electrical_residual_J",
    "hold_time_ms",
    "hold_work_J",
)


def _json(*args: str) -> dict:
    proc = run("simulate", "--solver", "fast", *args, "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_swing_on_wood_gives_the_drive_keys_rights_and_closes_both_ledgers() -> None:
    data = _json("-s", "wood", "--flight", "physical", "--controller", "swing")
    for key in DRIVE_KEYS:
        assert key in data, key
    assert data["outcome"] == "righted" and data["attempts"] == 1
    assert (data["controller"], data["battery"]) == ("swing", "lipo-1s-300mah")
    assert abs(data["energy_residual_J"]) <= 1e-9 and abs(data["electrical_residual_J"]) <= 1e-9
    assert data["battery_energy_J"] == pytest.approx(
        data["joule_loss_J"] + data["gearbox_loss_J"] + data["motor_work_J"], abs=1e-9
    )
    assert 0 < data["min_terminal_voltage_V"] < 3.7 and data["peak_current_A"] > 0.5
    assert data["lock_time_ms"] is None and data["hold_time_ms"] is not None


def test_open_loop_equals_the_physical_maneuver_of_the_core_issue() -> None:
    plain = _json("-s", "wood", "--flight", "physical")
    open_loop = _json("-s", "wood", "--flight", "physical", "--controller", "open-loop")
    assert open_loop["controller"] == "open-loop" and open_loop["battery"] is None
    for key, value in plain.items():
        if key not in ("controller",):
            assert open_loop[key] == value, key  # bit for bit: no battery, the ideal torque law
    assert plain["attempts"] == 1 and plain["battery_energy_J"] is None


def test_reflex_on_a_weak_motor_swings_again() -> None:
    data = _json("-s", "wood", "--flight", "physical", "--controller", "reflex", "--set", "motor.stall_torque=22mN*m")
    assert data["outcome"] == "righted" and data["attempts"] >= 2
    assert [e["after"] for e in data["events"]].count("reference") == data["attempts"] - 1


def test_gains_and_battery_values_are_parameter_paths() -> None:
    data = _json(
        "-s",
        "wood",
        "--flight",
        "physical",
        "--controller",
        "swing",
        "--set",
        "controller.kp=20V/rad",
        "--set",
        "battery.internal_resistance=0ohm",
    )
    assert data["outcome"] == "righted" and data["min_terminal_voltage_V"] == pytest.approx(3.7)
    ideal = _json("-s", "wood", "--flight", "physical", "--controller", "swing", "--battery", "ideal")
    assert ideal["battery"] == "ideal" and ideal["min_terminal_voltage_V"] == pytest.approx(3.7)


def test_reflex_outside_the_physical_maneuver_is_an_input_error() -> None:
    assert_input_error(run("simulate", "--controller", "reflex"), "--controller", "--flight physical")


def test_a_controller_path_without_a_controller_is_an_input_error() -> None:
    assert_input_error(run("simulate", "--set", "controller.kp=10V/rad"), "controller.kp", "no controller")
    assert_input_error(run("simulate", "--set", "battery.voltage=4V"), "battery.voltage", "ideal source")


def test_unknown_controller_name_names_the_option() -> None:
    assert_input_error(run("simulate", "--controller", "pdi"), "--controller", "unknown controller profile 'pdi'")


@pytest.mark.parametrize(
    ("kind", "text", "key", "fragment"),
    [
        ("controllers", "kind: swing\nkp: 40\nki: 0 V/rad/s\nkd: 0 V*s/rad\ntolerance: 5 deg\n", "kp", "bare number"),
        ("controllers", "kind: swing\nkpp: 40 V/rad\n", "kpp", "did you mean 'kp'"),
        ("controllers", "kind: pid\n", "kind", "unknown controller kind"),
        ("controllers", "kind: swing\nkp: 40 V/rad\nki: 0 V/rad/s\nkd: 0 V*s/rad\n", "tolerance", "needs"),
        ("controllers", "kind: open-loop\nkp: 40 V/rad\n", "kp", "does not use"),
        ("batteries", "internal_resistance: 0.2\n", "internal_resistance", "resistance"),
        ("batteries", "voltage: 3.7 V\n", "internal_resistance", "missing key"),
        ("batteries", "internal_resistance: 0.2 ohm\ncapacity: 300 V\n", "capacity", "charge"),
    ],
)
def test_bad_controller_and_battery_files_name_the_file_and_key(tmp_path: Path, kind, text, key, fragment) -> None:
    path = tmp_path / kind / "bad.yaml"
    path.parent.mkdir()
    path.write_text(text)
    option = "--controller" if kind == "controllers" else "--battery"
    proc = run("simulate", "--flight", "physical", option, str(path))
    assert_input_error(proc, "bad.yaml", key, fragment)


def test_profiles_list_shows_controllers_and_batteries() -> None:
    proc = run("profiles", "list", "--json")
    assert proc.returncode == 0, proc.stderr
    names = {(e["kind"], e["name"]) for e in json.loads(proc.stdout)}
    for entry in (
        ("controller", "open-loop"),
        ("controller", "swing"),
        ("controller", "reflex"),
        ("battery", "lipo-1s-300mah"),
        ("battery", "ideal"),
    ):
        assert entry in names
    shown = run("profiles", "show", "lipo-1s-300mah", "--json")
    assert shown.returncode == 0, shown.stderr
    rows = {r["path"]: r for r in json.loads(shown.stdout)["parameters"]}
    assert rows["battery.internal_resistance"]["provenance"] == "assumed"
    assert rows["battery.capacity"]["provenance"] == "published"


def test_plot_telemetry_from_a_run_and_from_a_trajectory_file(tmp_path: Path) -> None:
    from PIL import Image

    out = tmp_path / "swing.png"
    proc = run("plot", "telemetry", "--out", str(out), "--size", "6x7", "--dpi", "50")
    assert proc.returncode == 0, proc.stderr
    with Image.open(out) as image:
        assert image.size == (300, 350)
    traj = tmp_path / "reflex.parquet"
    sim = run(
        "simulate",
        "-s",
        "wood",
        "--flight",
        "physical",
        "--controller",
        "reflex",
        "--max-time",
        "0.5s",
        "--out",
        str(traj),
        "--json",
    )
    assert sim.returncode == 0, sim.stderr
    import pandas as pd

    frame = pd.read_parquet(traj)
    for column in ("voltage_V", "current_A", "terminal_voltage_V", "battery_current_A", "reference_deg"):
        assert column in frame.columns, column
    assert frame["terminal_voltage_V"].min() < 3.7 <= frame["terminal_voltage_V"].max() + 1e-9
    from_file = tmp_path / "file.png"
    proc = run("plot", "telemetry", "--trajectory", str(traj), "--out", str(from_file))
    assert proc.returncode == 0, proc.stderr
    assert from_file.stat().st_size > 20_000


def test_plot_telemetry_needs_the_electrical_model(tmp_path: Path) -> None:
    traj = tmp_path / "ideal.parquet"
    assert run("simulate", "-s", "wood", "--out", str(traj)).returncode == 0
    assert_input_error(
        run("plot", "telemetry", "--trajectory", str(traj), "--out", str(tmp_path / "x.png")), "electrical model"
    )


def test_motor_size_with_the_swing_controller_ranks_by_battery_energy() -> None:
    proc = run("motor-size", "-s", "wood", "--controller", "swing", "--rank-by", "battery_energy", "--json")
    assert proc.returncode == 0, proc.stderr
    ranked = sorted((m for m in json.loads(proc.stdout)["motors"] if m["rank"]), key=lambda m: m["rank"])
    energies = [m["worst_battery_energy_J"] for m in ranked]
    assert len(ranked) >= 5 and all(e is not None and e > 0 for e in energies)
    met = [m["worst_battery_energy_J"] for m in ranked if m["meets_safety_factor"]]
    below = [m["worst_battery_energy_J"] for m in ranked if not m["meets_safety_factor"]]
    assert met == sorted(met) and below == sorted(below), "safety factor first, then by battery energy"
    plain = run("motor-size", "-s", "wood", "--json")
    assert all(m["worst_battery_energy_J"] is None for m in json.loads(plain.stdout)["motors"])
