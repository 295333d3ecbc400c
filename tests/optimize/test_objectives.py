"""A design is evaluated as the sweep's points (design, surface): the same rows as ``tailright sweep``."""

from __future__ import annotations

import pytest
import yaml

from tailright.optimize.objectives import UNDEFINED_OBJECTIVES, evaluate_design
from tailright.optimize.spec import parse_optimize_spec
from tailright.sweep.chunk import chunk_rows
from tailright.sweep.spec import parse_spec

SURFACES = ["wood", "loose-rocks"]


def spec(extra: str = ""):
    text = (
        "surfaces: [wood, loose-rocks]\n"
        "variables:\n  tail.length: {from: 5 cm, to: 15 cm}\n  motor: {choice: [pololu-hp-30, pololu-hp-6v-150]}\n"
        "objectives: [{minimize: worst.settle_time_ms}, {minimize: added_mass_g}]\n"
        "constraints: [righted_all, {mass_budget: 12 g}, {quasi_static_margin: 1.5}]\n" + extra
    )
    return parse_optimize_spec(yaml.safe_load(text), source="spec.yaml")


@pytest.fixture(scope="module")
def opt():
    return spec()


def sweep_rows(tail_cm: float, motor: str):
    """What ``tailright sweep`` computes for the same points (a sweep spec written by hand; optimize runs the
    rough surfaces on their mean plane unless its spec sets a terrain seed: ``surface.roughness: 0 m``)."""
    sweep = parse_spec(
        {
            "model": "terrestrial",
            "options": {"flight": "physical"},
            "set": {"surface.roughness": "0 m"},
            "axes": {"surface": SURFACES, "motor": [motor], "tail.length": [f"{tail_cm} cm"]},
        }
    )
    return chunk_rows(sweep.resolver, sweep.batch(0, sweep.count))


def test_rows_are_the_sweep_rows_of_the_same_points(opt):
    evaluation = evaluate_design(opt, {"tail.length": 0.09, "motor": "pololu-hp-30"})
    reference = sweep_rows(9.0, "pololu-hp-30")
    keys = ("outcome", "righting_time_ms", "settle_time_ms", "motor_work_J", "events")
    for ours, theirs in zip(evaluation.rows, reference, strict=True):
        assert ours["surface"] == theirs["surface"]
        assert {k: ours[k] for k in keys} == {k: theirs[k] for k in keys}


def test_metrics_aggregate_the_surfaces(opt):
    evaluation = evaluate_design(opt, {"tail.length": 0.09, "motor": "pololu-hp-30"})
    settle = [row["settle_time_ms"] for row in evaluation.rows]
    assert all(row["outcome"] == "righted" for row in evaluation.rows)
    m = evaluation.metrics
    assert m["worst.settle_time_ms"] == max(settle)
    assert m["mean.settle_time_ms"] == pytest.approx(sum(settle) / 2)
    assert m["added_mass_g"] == pytest.approx(0.8 + 10.0)  # carbon-9cm tail 0.8 g + the 10 g motor
    assert m["righted_surfaces"] == 2
    # the paper's motor: 29.5 mN*m over the rocks' quasi-static 20.4 mN*m (README motor sizing): margin 1.44
    assert m["quasi_static_margin"] == pytest.approx(1.44, abs=0.01)
    v = evaluation.violations
    assert v["righted_all"] == 0 and v["mass_budget"] == pytest.approx(10.8 - 12.0)
    assert v["quasi_static_margin"] == pytest.approx(1.5 - m["quasi_static_margin"])
    assert v[UNDEFINED_OBJECTIVES] == 0
    assert not evaluation.feasible  # margin below 1.5
    assert evaluation.objective_values(opt) == [max(settle), pytest.approx(10.8)]


def test_a_design_that_does_not_right_everywhere_has_no_worst_time_and_is_infeasible(opt):
    evaluation = evaluate_design(opt, {"tail.length": 0.05, "motor": "pololu-hp-30"})
    outcomes = [row["outcome"] for row in evaluation.rows]
    assert outcomes.count("righted") < 2, outcomes  # the 5 cm tail falls back on wood (README, issue 11)
    assert evaluation.metrics["worst.settle_time_ms"] is None
    assert evaluation.violations["righted_all"] >= 1 and evaluation.violations[UNDEFINED_OBJECTIVES] == 1
    assert evaluation.objective_values(opt)[0] == float("inf")
    row = evaluation.row
    assert row["feasible"] is False and row["outcome_wood"] in ("fell_back", "over_rotated", "stalled")


# --------------------------------------------------------------------------------------
# The tail drive (issue 12): battery energy and peak current, controller gains as variables

DRIVE_SPEC = (
    "surfaces: [wood, loose-rocks]\ncontroller: swing\n"
    "variables:\n  tail.length: {from: 5 cm, to: 15 cm}\n"
    "  controller.kp: {from: 10 V/rad, to: 100 V/rad}\n  controller.kd: {from: 0.1 V*s/rad, to: 0.5 V*s/rad}\n"
    "objectives: [{minimize: worst.settle_time_ms}, {minimize: worst.battery_energy_J}]\n"
    "constraints: [righted_all, {mean.peak_current_A: {max: 2}}]\n"
)


@pytest.fixture(scope="module")
def drive():
    return parse_optimize_spec(yaml.safe_load(DRIVE_SPEC), source="spec.yaml")


def drive_sweep_rows(kp: str, kd: str):
    """What ``tailright sweep`` computes for the same points: the swing controller from its LiPo (on the mean
    plane, as optimize runs rough surfaces unless told a terrain seed)."""
    sweep = parse_spec(
        {
            "model": "terrestrial",
            "options": {"flight": "physical"},
            "set": {"controller": "swing", "surface.roughness": "0 m"},
            "axes": {"surface": SURFACES, "tail.length": ["9 cm"], "controller.kp": [kp], "controller.kd": [kd]},
        }
    )
    return chunk_rows(sweep.resolver, sweep.batch(0, sweep.count))


def test_drive_outputs_are_the_sweep_columns_of_the_same_points(drive):
    assert drive.drive and drive.sweep.robot.controller.kind == "swing"
    evaluation = evaluate_design(drive, {"tail.length": 0.09, "controller.kp": 60.0, "controller.kd": 0.2})
    reference = drive_sweep_rows("60 V/rad", "0.2 V*s/rad")
    assert [r["point_id"] for r in evaluation.rows] == [r["point_id"] for r in reference]
    m = evaluation.metrics
    for column in ("battery_energy_J", "peak_current_A"):
        per_surface = [row[column] for row in reference]
        assert all(v > 0 for v in per_surface), (column, per_surface)
        assert m[f"worst.{column}"] == max(per_surface)
        assert m[f"mean.{column}"] == pytest.approx(sum(per_surface) / 2, rel=1e-15)
    assert evaluation.violations["mean.peak_current_A.max"] == m["mean.peak_current_A"] - 2
    assert evaluation.objective_values(drive)[1] == m["worst.battery_energy_J"]
    row = evaluation.row
    assert row["controller_kp_V_rad"] == 60.0 and row["controller_kd_Vs_rad"] == 0.2
    assert row["worst_peak_current_A"] == m["worst.peak_current_A"]


def test_the_gain_variables_change_the_maneuver(drive):
    soft, stiff = (
        evaluate_design(drive, {"tail.length": 0.09, "controller.kp": kp, "controller.kd": 0.3}) for kp in (10.0, 100.0)
    )
    assert soft.rows[0]["point_id"] != stiff.rows[0]["point_id"]
    # kp 10 V/rad leaves full voltage ten times further from the target (3.7 V / kp = 21 deg, not 2 deg):
    # measured 0.69 J and 0.98 A against 1.23 J and 1.07 A, and another righting time
    for metric in ("worst.battery_energy_J", "worst.peak_current_A"):
        assert soft.metrics[metric] < stiff.metrics[metric], (metric, soft.metrics[metric], stiff.metrics[metric])
    assert soft.metrics["worst.righting_time_ms"] != stiff.metrics["worst.righting_time_ms"]
    assert soft.rows[0]["battery_energy_J"] == drive_sweep_rows("10 V/rad", "0.3 V*s/rad")[0]["battery_energy_J"]


def test_without_the_drive_its_outputs_are_not_columns(opt):
    evaluation = evaluate_design(opt, {"tail.length": 0.09, "motor": "pololu-hp-30"})
    assert not opt.drive and "worst_battery_energy_J" not in evaluation.row
    assert all(
        row["battery_energy_J"] is None or row["battery_energy_J"] != row["battery_energy_J"] for row in evaluation.rows
    )  # the ideal torque law: no battery (null or NaN)
