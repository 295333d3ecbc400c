"""``robot``, ``motor``, ``tail`` and ``shell`` sweep axes and ``set: {motor: ...}`` (issue 16).

Tail length x motor x gear ratio is one spec; the table records the motor (or robot) as a
string column, and a motor swap changes the body mass by the motor-mass difference.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow.parquet as pq
import pytest
import yaml

from tailright.errors import TailrightInputError
from tailright.physics.api import simulate_righting
from tailright.physics.options import SimulationOptions
from tailright.profiles.load import load_motor, load_robot, load_surface
from tailright.profiles.overrides import apply_overrides
from tailright.sweep.run import column_types, run_sweep
from tailright.sweep.spec import load_spec, parse_spec
from tests.cli.helpers import run_cli

ROOT = Path(__file__).resolve().parents[2]
HEAVY_MOTOR = (
    "name: heavy-30\nstall_torque: 40 mN*m\nno_load_speed: 80 rad/s\nvoltage: 3.7 V\ngear_ratio: 30\nmass: 25 g\n"
)


def spec(text: str, **kw: Any):
    return parse_spec(yaml.safe_load(text), source="t.yaml", text=text, **kw)


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    (tmp_path / "motors").mkdir()
    (tmp_path / "motors" / "heavy-30.yaml").write_text(HEAVY_MOTOR)
    (tmp_path / "robots").mkdir()
    roach = (ROOT / "configs" / "robots" / "velociroach.yaml").read_text()
    (tmp_path / "robots" / "heavy-roach.yaml").write_text(
        roach.replace("mass: 76.7 g", "mass: 90 g").replace("name: velociroach", "name: heavy-roach")
    )
    return tmp_path


def test_motor_axis_points_resolve_to_the_swapped_motor_with_its_mass(folder: Path) -> None:
    s = spec(
        "model: quasi-static\naxes:\n  motor: [pololu-hp-30, heavy-30, motors/heavy-30.yaml]\n"
        "  tail.length: [9 cm, 12 cm]\n",
        profiles_dirs=[folder],
        base_dir=folder,
    )
    assert s.count == 6 and s.input_columns == ["motor", "tail_length_cm"]
    assert dict(column_types(s))["motor"] == "string"
    stock = load_robot("velociroach")
    robot0, _, _ = s.resolve(s.point(0).values)
    assert robot0.motor == stock.motor and robot0.body == stock.body, "the stock motor: the paper's robot, exactly"
    robot2, _, _ = s.resolve(s.point(2).values)
    assert s.point(2).values == {"motor": "heavy-30", "tail.length": 0.09}
    assert robot2.motor == load_motor("heavy-30", [folder])
    assert robot2.body.mass == pytest.approx(0.0767 + 0.015, rel=1e-12), "m_b + (25 g - 10 g)"
    ids = [p.point_id for p in s.points()]
    assert len(set(ids)) == 6 - 2, "the name and the path of the same file are the same point"


def test_motor_axis_with_set_voltage_and_a_gear_ratio_axis() -> None:
    s = spec(
        "model: quasi-static\nset: {motor.voltage: 3.7 V}\naxes:\n"
        "  motor: [pololu-hp-6v-30, pololu-lp-6v-30]\n  motor.gear_ratio: [29.86, 51.45]\n"
    )
    robot, _, _ = s.resolve(s.point(1).values)
    expected = load_motor("pololu-hp-6v-30").at_voltage(3.7).with_gear_ratio(51.45)  # set: first, then axes
    assert robot.motor == expected
    assert s.input_columns == ["motor", "gear_ratio"]


def test_robot_axis_takes_the_set_motor(folder: Path) -> None:
    s = spec(
        "model: quasi-static\nset: {motor: pololu-hp-6v-30}\naxes:\n  robot: [velociroach, heavy-roach]\n",
        profiles_dirs=[folder],
    )
    robots = [s.resolve(p.values)[0] for p in s.points()]
    assert [r.name for r in robots] == ["velociroach", "heavy-roach"]
    assert all(r.motor.name == "pololu-hp-6v-30" for r in robots)
    assert [r.body.mass for r in robots] == [0.0767, 0.090], "10 g motors both: masses unchanged"
    assert s.robot.motor.name == "pololu-hp-6v-30", "set: swaps the spec's own robot's motor as well"


def test_specs_without_profile_axes_keep_their_point_ids() -> None:
    """The shipped paper tables were made before these axes existed: their ids and fingerprints must hold."""
    for name in ("fig6b", "table2"):
        s = load_spec(ROOT / "sweeps" / f"{name}.yaml")
        table = pd.read_parquet(ROOT / "sweeps" / f"{name}.parquet")
        assert [p.point_id for p in s.points()] == list(table["point_id"]), name
        meta = json.loads(pq.read_schema(ROOT / "sweeps" / f"{name}.parquet").metadata[b"tailright"])
        assert s.fingerprint() == meta["spec_fingerprint"], name


@pytest.mark.parametrize(
    ("text", "key", "fragment"),
    [
        ("axes:\n  motor: [pololu-hp-30, pololu-hp-6v-3]\n", "axes.motor[1]", "did you mean 'pololu-hp-6v-30'"),
        ("axes:\n  robot: [velociraoch]\n", "axes.robot[0]", "did you mean 'velociroach'"),
        ("axes:\n  motor: {from: 1, to: 2, num: 2}\n", "axes.motor", "takes a list of values"),
        ("set: {motr: pololu-hp-30}\n", "set.motr", "did you mean 'motor'"),
        ("set: {motor: pololu-hp-30}\naxes:\n  motor: [pololu-hp-30]\n", "axes.motor", "already swept by set.motor"),
        ("axes:\n  motor: [3]\n", "axes.motor[0]", "expected a motor profile name or path"),
        (
            "sampling: {method: sobol, n: 4, bounds: {motor: {low: 1, high: 2}}}\n",
            "sampling.bounds.motor",
            "cannot be sampled",
        ),
        ("set: {tail: carbon-99cm}\n", "set.tail", "unknown tail profile"),
    ],
)
def test_bad_profile_axes_are_one_line_errors(text: str, key: str, fragment: str) -> None:
    with pytest.raises(TailrightInputError) as info:
        spec("model: quasi-static\n" + text)
    message = str(info.value)
    assert message.startswith(f"t.yaml: {key}: "), message
    assert fragment in message, message


def test_a_tail_that_does_not_fit_is_an_error_row(tmp_path: Path) -> None:
    (tmp_path / "tails").mkdir()
    (tmp_path / "tails" / "stub.yaml").write_text("mass: 0.5 g\ninertia: 20 g*cm^2\nlength: 3 cm\ncom_distance: 1 cm\n")
    s = spec("model: quasi-static\naxes:\n  tail: [carbon-9cm, stub]\n", profiles_dirs=[tmp_path])
    run_sweep(s, tmp_path / "t.parquet", jobs=1)
    table = pd.read_parquet(tmp_path / "t.parquet")
    assert list(table["tail"]) == ["carbon-9cm", "stub"]
    assert list(table["status"]) == ["ok", "error"]
    assert "too short" in table["error"][1]


def test_cli_sweep_of_two_motors_by_two_tail_lengths_end_to_end(folder: Path) -> None:
    spec_path = folder / "motors.yaml"
    spec_path.write_text(
        "model: terrestrial\nprofiles: [.]\naxes:\n  motor: [pololu-hp-30, heavy-30]\n  tail.length: [9 cm, 12 cm]\n"
    )
    out = folder / "motors.parquet"
    result = run_cli("sweep", str(spec_path), "--out", str(out), "--jobs", "1")
    assert result.returncode == 0, result.stderr
    table = pd.read_parquet(out)
    assert list(table["motor"]) == ["pololu-hp-30", "pololu-hp-30", "heavy-30", "heavy-30"]
    assert list(table["tail_length_cm"]) == [9.0, 12.0, 9.0, 12.0]
    assert table["status"].eq("ok").all() and table["righted"].all()
    assert str(pq.read_schema(out).field("motor").type) == "string"
    # each row is the simulation of that robot: the stock motor is the paper's robot, the other is swapped by --set
    wood = load_surface("wood")
    for row in table.itertuples():
        robot, _ = apply_overrides(
            load_robot("velociroach"), wood, [f"motor={row.motor}", f"tail.length={row.tail_length_cm} cm"], [folder]
        )
        expected = simulate_righting(robot, wood, SimulationOptions()).righting_time
        assert row.righting_time_ms == pytest.approx(expected * 1e3, rel=1e-9), row
    assert table["righting_time_ms"][0] == pytest.approx(234.8, abs=1.0), "Table II wood, paper's robot"
    meta = json.loads(pq.read_schema(out).metadata[b"tailright"])
    assert meta["profiles"]["components"]["motor"]["heavy-30"]["mass"] == pytest.approx(0.025)


def test_a_motor_axis_of_catalog_is_every_catalog_motor():
    from tailright.profiles.catalog import catalog
    from tailright.sweep.spec import parse_spec

    spec = parse_spec({"model": "terrestrial", "axes": {"motor": "catalog", "tail.length": ["6 cm", "9 cm"]}})
    names = [m.name for m in catalog()]
    assert spec.count == 2 * len(names) == 46
    assert [spec.point(2 * k).values["motor"] for k in range(len(names))] == names
    assert set(spec.components["motor"]) == set(names)
