"""Actuator selection with the physical maneuver (issue 11), the default: outcome, then time, then decision."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace

import pytest

from tailright.design.motor_size import (
    DEFAULT_FLIGHT,
    MotorEvaluation,
    SizingOptions,
    SurfaceRun,
    rank,
    size_motors,
)
from tailright.design.paper import PAPER_SURFACES
from tailright.profiles.catalog import catalog
from tailright.profiles.load import load_robot, load_surface
from tailright.profiles.schema import Motor


@pytest.fixture(scope="module")
def physical():
    """The catalog on the paper's seven surfaces as ``tailright motor-size`` compares them by default: the rough
    rocks on their mean plane (one random profile would rank the motors by its luck; on a profile a robot can
    also come to rest upright on its legs without passing exactly 180 deg, so without a righting time)."""
    robot = load_robot("velociroach")
    surfaces = [dataclasses.replace(load_surface(name), roughness=0.0) for name in PAPER_SURFACES]
    return size_motors(robot, surfaces, catalog())


def test_the_physical_maneuver_is_the_default() -> None:
    assert DEFAULT_FLIGHT == "physical" and SizingOptions().flight == "physical"


def test_lifting_off_is_no_longer_a_verdict(physical) -> None:
    reasons = {run.reason for e in physical.catalog for run in e.runs}
    assert "lifted_without_rotation" not in reasons, "the physical maneuver follows the lift-off to its outcome"
    assert physical.options.flight == "physical"


def test_over_rotation_is_a_verdict(physical) -> None:
    over = [e for e in physical.catalog if any(run.reason == "over_rotated" for run in e.runs)]
    assert over, "a strong motor flips the paper's robot past its legs (issue 11)"
    for e in over:
        assert not e.feasible and e.rank is None
        assert "over-rotated" in e.reason, e.reason
        assert e.motor.stall_torque > load_robot("velociroach").motor.stall_torque, "it is the stronger motors"


def test_a_ranked_motor_rights_on_every_surface_and_every_outcome_is_decided(physical) -> None:
    ranked = [e for e in physical.catalog if e.rank is not None]
    assert ranked, "some catalog motor rights the paper's robot everywhere"
    for e in ranked:
        assert all(run.outcome == "righted" and run.righting_time is not None for run in e.runs), e.motor.name
        assert all(run.decided_time is not None and run.decided_time > 0 for run in e.runs), e.motor.name
        assert e.worst_decided_time == max(run.decided_time for run in e.runs)
    keys = [(not e.meets_safety_factor, e.worst_righting_time, e.worst_decided_time) for e in ranked]
    assert keys == sorted(keys)
    assert [e.rank for e in ranked] == list(range(1, len(ranked) + 1))


def test_the_papers_motor_rights_on_all_seven_surfaces(physical) -> None:
    paper = next(e for e in physical.catalog if e.motor.name == "pololu-hp-30")
    assert paper.righted_everywhere and paper.feasible, paper.reason
    assert paper.worst_settle_time is not None, "a righted robot comes to rest on its legs and tail"
    row = paper.to_row()
    assert row["outcome_wood"] == "righted" and row["decided_time_ms_wood"] > 0
    assert row["worst_decided_time_ms"] == pytest.approx(paper.worst_decided_time * 1e3)


def _evaluation(name: str, time: float, decided: float) -> MotorEvaluation:
    motor = Motor(name=name, stall_torque=0.05, no_load_speed=80.0, voltage=3.7, mass=0.01)
    run = SurfaceRun("wood", True, time, None, 0.0, outcome="righted", decided_time=decided)
    return MotorEvaluation(motor, "catalog", 0.015, "wood", 1.5, (run,), True, "")


def test_equal_righting_times_rank_by_the_decision_time() -> None:
    late, early = _evaluation("a-late", 0.2, 0.30), _evaluation("b-early", 0.2, 0.25)
    assert [e.motor.name for e in rank([late, early])] == ["b-early", "a-late"], "decided sooner ranks first"
    slower = _evaluation("c-slower", 0.21, 0.22)
    assert rank([slower, late])[0].motor.name == "a-late", "the righting time comes before the decision time"


def test_surface_run_from_either_flight_rule() -> None:
    paper = SimpleNamespace(
        righted=False, righting_time=None, reason="timeout", outcome=None, decided_time=None, settle_time=None
    )
    run = SurfaceRun.from_result("wood", paper, 0.0)
    assert (run.outcome, run.righted, run.reason, run.decided_time) == ("timeout", False, "timeout", None)
    over = SimpleNamespace(
        righted=False, righting_time=0.2, reason="over_rotated", outcome="not_righted", decided_time=0.3,
        settle_time=None,
    )  # fmt: skip
    run = SurfaceRun.from_result("wood", over, 0.0)
    assert (run.outcome, run.righted, run.reason) == ("not_righted", False, "over_rotated")
    assert run.righting_time is None, "passing 180 deg on the way to over-rotating is not a righting time"
    assert math.isclose(run.decided_time, 0.3)
