"""Optimisation specs: the issue's example parses as written; bad specs are one-line errors naming the key."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from tailright.errors import TailrightInputError
from tailright.optimize.spec import PAPER_SURFACES, load_optimize_spec, parse_optimize_spec
from tailright.profiles.catalog import catalog

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "optimize.yaml"

ISSUE_SPEC = """\
robot: velociroach
surfaces: [wood, polystyrene, loose-rocks]
flight: physical
variables:
  tail.length: {from: 5 cm, to: 15 cm}
  motor: {choice: catalog}          # or a list of profile names
objectives:
  - {minimize: worst.settle_time_ms}
  - {minimize: added_mass_g}
constraints: [righted_all]
trials: 200
seed: 1
"""


def parse(text: str):
    return parse_optimize_spec(yaml.safe_load(text), source="spec.yaml", text=text)


def test_the_shipped_example_is_the_issue_spec_as_written():
    body = "\n".join(line for line in EXAMPLE.read_text().splitlines() if not line.startswith("#"))
    assert yaml.safe_load(body) == yaml.safe_load(ISSUE_SPEC)


def test_issue_spec_parses_into_an_evaluation_space_of_the_sweep_machinery():
    spec = load_optimize_spec(EXAMPLE)
    assert spec.surfaces == ("wood", "polystyrene", "loose-rocks")
    assert spec.flight == "physical" and spec.sweep.model.name == "terrestrial"
    length, motor = spec.variables
    assert (length.path, length.low, length.high, length.step, length.log) == ("tail.length", 0.05, 0.15, None, False)
    assert length.column == "tail_length_cm"
    assert list(motor.choices) == [m.name for m in catalog()] and len(motor.choices) == 23
    assert [(o.metric, o.direction) for o in spec.objectives] == [
        ("worst.settle_time_ms", "minimize"),
        ("added_mass_g", "minimize"),
    ]
    assert [c.name for c in spec.constraints] == ["righted_all"]
    assert (spec.trials, spec.seed, spec.sampler) == (200, 1, "nsga2")  # two objectives: NSGA-II
    # the sweep parser loaded every motor and surface up front
    assert set(spec.sweep.components["motor"]) == set(motor.choices)
    assert set(spec.sweep.surfaces) == set(spec.surfaces)


def test_defaults_seven_surfaces_physical_tpe_for_one_objective():
    spec = parse(
        "variables: {tail.length: {from: 6 cm, to: 12 cm, step: 1 cm}}\n"
        "objectives: [{minimize: worst.righting_time_ms}]\n"
    )
    assert spec.surfaces == PAPER_SURFACES and spec.flight == "physical" and spec.sampler == "tpe"
    (length,) = spec.variables
    assert math.isclose(length.step, 0.01) and length.distribution().step == pytest.approx(0.01)


def test_gear_ratio_log_and_integer_ranges_and_numeric_choices():
    spec = parse(
        "variables:\n  motor.gear_ratio: {from: 5, to: 300, log: true}\n  tail.length: {choice: [6 cm, 9 cm]}\n"
        "  options.max_switches: {from: 100, to: 200, integer: true}\n"
        "objectives: [{maximize: quasi_static_margin}]\n"
    )
    gear, length, switches = spec.variables
    assert gear.distribution().log and (gear.low, gear.high) == (5.0, 300.0)
    assert length.choices == (0.06, 0.09)
    assert switches.distribution().__class__.__name__ == "IntDistribution"
    assert spec.needs_quasi_static


BAD_SPECS = [
    # (spec body, key named in the error, words of the message)
    (
        "variables: {tail.lenght: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.tail.lenght",
        "did you mean 'tail.length'",
    ),
    (
        "variables: {tail.length: {from: 15 cm, to: 5 cm}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.tail.length",
        "empty range",
    ),
    (
        "variables: {tail.length: {from: 9 cm, to: 9 cm}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.tail.length",
        "empty range",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [worst.settle_time_ms]\n",
        "objectives[0]",
        "needs a direction",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{objective: worst.settle_time_ms}]\n",
        "objectives[0]",
        "one direction and an output",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "constraints: [{worst.setle_time_ms: {max: 400}}]\n",
        "constraints[0]",
        "no output 'worst.setle_time_ms'",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: worst.settle_time_ms}]\n"
        "constraints: [rightd_all]\n",
        "constraints[0]",
        "did you mean 'righted_all'",
    ),
    (
        "variables: {motor: {choice: [pololu-hp-6v-30, pololu-hp-6v-33]}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.motor.choice[1]",
        "unknown motor profile 'pololu-hp-6v-33'",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: worst.battery_energy_J}]\n",
        "objectives[0].minimize",
        "output of the electrical drive: name a battery or a PID controller",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "constraints: [{worst.peak_current_A: {max: 2}}]\n",
        "constraints[0]",
        "output of the electrical drive",
    ),
    (
        "controller: open-loop\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\n"
        "objectives: [{minimize: mean.battery_energy_J}]\n",
        "objectives[0].minimize",
        "output of the electrical drive",
    ),
    (
        "controller: swing\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\n"
        "objectives: [{minimize: peak_current_A}]\n",
        "objectives[0].minimize",
        "write worst.peak_current_A",
    ),
    (
        "controller: swing\nflight: paper\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\n"
        "objectives: [{minimize: worst.battery_energy_J}]\n",
        "objectives[0].minimize",
        "flight: physical",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{maximize: success_probability}]\n",
        "objectives[0].maximize",
        "Monte-Carlo",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "constraints: [{success_probability: 0.9}]\n",
        "constraints[0]",
        "Monte-Carlo",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "uncertain: {surface.mu_tail: {sd: 0.1}}\n",
        "samples",
        "missing key",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "uncertain: {surface.mu_tail: {dist: normal, mean: 1.2, std: 0.1}}\nsamples: 4\n",
        "uncertain_seed",
        "missing key",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "uncertain: {surface.mu_tail: {sd: 0.1}}\nsamples: 4\nuncertain_seed: 1\n",
        "uncertain.surface.mu_tail.dist",
        "missing key dist",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "uncertain: {surface.mu_tail: {dist: normal, mean: 0.1, std: 0.1}}\nsamples: 4\nuncertain_seed: 1\n",
        "uncertain.surface.mu_tail",
        "non-physical",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "uncertain: {tail.length: {dist: normal, mean: 9 cm, std: 0.1 cm}}\nsamples: 4\nuncertain_seed: 1\n",
        "uncertain.tail.length",
        "'tail.length' is already swept by variables.tail.length",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\nsamples: 4\n",
        "samples",
        "go with an uncertain: block",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{maximize: success_probability}]\n"
        "uncertain: {surface.mu_tail: {dist: normal, mean: 1.2, std: 0.1}}\nsamples: 4\nuncertain_seed: 1\n",
        "objectives[0].maximize",
        "worst.success_probability",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
        "constraints: [{success_probability: 1.5}]\n"
        "uncertain: {surface.mu_tail: {dist: normal, mean: 1.2, std: 0.1}}\nsamples: 4\nuncertain_seed: 1\n",
        "constraints[0]",
        "0 < P <= 1",
    ),
    (
        "variables: {controller.kp: {from: 10 V/rad, to: 100 V/rad}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.controller.kp",
        "no controller for controller.kp to set: name one (controller: swing)",
    ),
    (
        "controller: open-loop\nvariables: {controller.kp: {from: 10 V/rad, to: 100 V/rad}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "variables.controller.kp",
        "the open-loop controller does not use kp (a variable it does not use changes nothing)",
    ),
    (
        "controller: swing\nvariables: {controller.period: {from: 0.2 s, to: 0.6 s}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "variables.controller.period",
        "the swing controller does not use",
    ),
    (
        "variables: {controller: {choice: [swing, open-loop]}, controller.kd: {from: 0.1 V*s/rad, to: 0.5 V*s/rad}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "variables.controller.kd",
        "with controller open-loop: ",
    ),
    (
        "controller: swing\nvariables: {controller.kpp: {from: 10 V/rad, to: 100 V/rad}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "variables.controller.kpp",
        "did you mean 'controller.kp'",
    ),
    (
        "controller: swing\nvariables: {controller.kp: {from: 0 V/rad, to: 100 V/rad}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "variables.controller.kp",
        "needs a positive value",
    ),
    (
        "controller: swing\nvariables: {controller.kp: {from: 10, to: 100}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.controller.kp.from",
        "unit",
    ),
    (
        "variables: {battery.internal_resistance: {from: 0 ohm, to: 1 ohm}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.battery.internal_resistance",
        "no battery (the ideal source)",
    ),
    (
        "controller: reflex\nflight: ballistic\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "controller",
        "the reflex controller needs flight: physical",
    ),
    (
        "set: {controller: reflex}\nflight: paper\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "set.controller",
        "the reflex controller needs flight: physical",
    ),
    (
        "flight: paper\nvariables: {controller: {choice: [swing, reflex]}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.controller.choice",
        "with controller reflex: the reflex controller needs flight: physical",
    ),
    (
        "controller: pid\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n",
        "controller",
        "unknown controller profile 'pid'",
    ),
    (
        "controller: swing\nset: {controller: reflex}\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "controller",
        "named twice",
    ),
    (
        "flight: paper\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\n"
        "objectives: [{minimize: worst.settle_time_ms}]\n",
        "objectives[0].minimize",
        "flight: physical",
    ),
    (
        "variables: {tail.length: {from: 5, to: 15}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.tail.length.from",
        "unit",
    ),
    (
        "surfaces: [wood, parquet]\nvariables: {tail.length: {from: 5 cm, to: 15 cm}}\n"
        "objectives: [{minimize: added_mass_g}]\n",
        "surfaces[1]",
        "unknown surface profile 'parquet'",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm, step: 3 cm}}\nobjectives: [{minimize: added_mass_g}]\n",
        "variables.tail.length.step",
        "whole steps",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\ntrials: 0\n",
        "trials",
        "positive",
    ),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\nsampler: cmaes\n",
        "sampler",
        "tpe, nsga2, random",
    ),
    ("variables: {}\nobjectives: [{minimize: added_mass_g}]\n", "variables", "design variables"),
    ("variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: []\n", "objectives", "list of objectives"),
    (
        "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\nseeed: 1\n",
        "seeed",
        "did you mean 'seed'",
    ),
]


@pytest.mark.parametrize(("text", "key", "words"), BAD_SPECS)
def test_bad_specs_are_one_line_errors_naming_the_key(text: str, key: str, words: str):
    with pytest.raises(TailrightInputError) as caught:
        parse(text)
    error = caught.value
    assert error.source == "spec.yaml" and error.key == key, str(error)
    assert words in error.message, str(error)
    assert "\n" not in str(error)


def test_gear_ratio_needs_geared_motors(tmp_path: Path):
    motors = tmp_path / "motors"
    motors.mkdir()
    (motors / "plain.yaml").write_text(
        "name: plain\nvoltage: 6 V\nstall_torque: 40 mN*m\nno_load_speed: 100 rad/s\nmass: 10 g\n"
    )
    text = (
        "variables:\n  motor: {choice: [plain]}\n  motor.gear_ratio: {from: 10, to: 100}\n"
        "objectives: [{minimize: worst.settle_time_ms}]\n"
    )
    with pytest.raises(TailrightInputError, match="has no gear_ratio") as caught:
        parse_optimize_spec(yaml.safe_load(text), source="spec.yaml", profiles_dirs=[tmp_path])
    assert caught.value.key == "variables.motor.choice"


def test_fingerprint_follows_the_spec_but_not_the_budget():
    base = "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: worst.settle_time_ms}]\n"
    assert parse(base + "trials: 10\n").fingerprint() == parse(base + "trials: 99\n").fingerprint()
    assert parse(base).fingerprint() != parse(base + "seed: 2\n").fingerprint()
    assert parse(base).fingerprint() != parse(base.replace("15 cm", "14 cm")).fingerprint()


def test_the_drive_example_names_the_swing_controller_the_lipo_and_the_gains():
    spec = load_optimize_spec(ROOT / "examples" / "optimize-drive.yaml")
    assert spec.drive and spec.flight == "physical"
    robot = spec.sweep.robot
    assert (robot.controller.kind, robot.supply.name) == ("swing", "lipo-1s-300mah")
    assert [v.path for v in spec.variables] == ["tail.length", "motor", "controller.kp", "controller.kd"]
    kp = spec.variables[2]
    assert (kp.low, kp.high, kp.column) == (10.0, 100.0, "controller_kp_V_rad")
    assert [o.metric for o in spec.objectives] == ["worst.settle_time_ms", "worst.battery_energy_J"]
    assert [c.name for c in spec.constraints] == ["righted_all", "worst.peak_current_A.max"]


def test_the_drive_parts_go_in_set_or_at_the_top_alike():
    body = (
        "variables: {controller.kp: {from: 10 V/rad, to: 100 V/rad}}\n"
        "objectives: [{minimize: worst.battery_energy_J}]\n"
    )
    top = parse("controller: swing\nbattery: ideal\n" + body)
    inside = parse("set: {controller: swing, battery: ideal}\n" + body)
    assert top.sweep.robot == inside.sweep.robot and top.drive and inside.drive
    assert top.fingerprint() == inside.fingerprint()  # the same evaluation space
