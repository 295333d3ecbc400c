"""Actuator selection (:mod:`tailright.design.motor_size`) on the paper's robot and the shipped catalog."""

from __future__ import annotations

import dataclasses
import itertools
import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tailright.design.motor_size import (
    MotorEvaluation,
    SizingOptions,
    SurfaceRun,
    family_base,
    family_trend,
    log_spaced_ratios,
    rank,
    size_motors,
)
from tailright.design.paper import PAPER_SURFACES
from tailright.profiles.catalog import catalog, gear_ratio_family, motor_line
from tailright.profiles.load import load_robot, load_surface
from tailright.profiles.schema import Motor

LOW_FRICTION = ("wood", "polystyrene", "tile", "low-pile-carpet", "high-pile-carpet")
"""Table II surfaces with mu <= 1: the range of the paper's quasi-static check (Fig. 4a)."""

PAPER = SizingOptions(flight="paper")
"""The paper's flight rule (the maneuver ends at 180 deg): the paper's ranking, which these tests pin down."""


@pytest.fixture(scope="module")
def robot():
    return load_robot("velociroach")


@pytest.fixture(scope="module")
def surfaces():
    return [load_surface(name) for name in PAPER_SURFACES]


@pytest.fixture(scope="module")
def motors():
    return {m.name: m for m in catalog()}


@pytest.fixture(scope="module")
def sizing(robot, surfaces, motors):
    """The catalog judged with the paper's rule."""
    return size_motors(robot, surfaces, list(motors.values()), PAPER)


def by_name(evaluations, name: str) -> MotorEvaluation:
    return next(e for e in evaluations if e.motor.name == name)


def test_paper_motor_is_feasible_over_the_papers_friction_range(robot, motors) -> None:
    low = [load_surface(name) for name in LOW_FRICTION]
    result = size_motors(robot, low, [motors["pololu-hp-30"]], PAPER)
    paper = result.catalog[0]
    assert paper.feasible, f"section II.C: 29.5 mN·m suffices for mu <= 1 at 9 cm; got {paper.reason}"
    assert paper.rank == 1
    assert abs(paper.margin - 29.5 / 19.02) < 0.01, f"Fig. 4a mu 1: margin 29.5/19.02 = 1.55, got {paper.margin:.3f}"
    assert abs(paper.motor.peak_power - 0.57) < 0.005, f"Table III: 0.57 W, got {paper.motor.peak_power:.3f}"


def test_paper_motor_is_feasible_but_below_the_default_safety_factor_on_rocks(sizing) -> None:
    paper = by_name(sizing.catalog, "pololu-hp-30")
    # It rights on every surface (234.8 ms worst, wood) but rocks' mu_tail 1.2 needs 20.4 mN·m quasi-statically.
    assert paper.righted_everywhere
    assert abs(paper.worst_righting_time * 1e3 - 234.8) < 1.0, "Table II wood 235 ms is the worst of the seven"
    assert paper.required_surface in ("fixed-rocks", "loose-rocks")
    assert abs(paper.margin - 1.444) < 0.005
    assert paper.feasible, f"issue 4: the paper's 30:1 motor at 3.7 V must be feasible ({paper.reason})"
    assert not paper.meets_safety_factor and paper.warning.startswith("margin 1.44 < safety factor 1.5 on ")
    # ranked after the three motors that meet the safety factor
    assert paper.rank == 1 + sum(e.feasible and e.meets_safety_factor for e in sizing.catalog)
    assert paper.rank == 4


def test_paper_motor_is_feasible_on_all_seven_at_safety_factor_1_4_and_ranks_behind_its_6v_twin(
    robot, surfaces, motors
) -> None:
    result = size_motors(robot, surfaces, list(motors.values()), SizingOptions(safety_factor=1.4, flight="paper"))
    paper = by_name(result.catalog, "pololu-hp-30")
    assert paper.feasible, paper.reason
    assert result.best.motor.name == "pololu-hp-6v-30", "the same 30:1 gearmotor at 6 V has 1.6x torque and speed"
    assert paper.rank == 2


def test_ranking_is_by_worst_time_then_mass_and_infeasible_are_unranked(sizing) -> None:
    feasible = [e for e in sizing.catalog if e.feasible]
    assert [e.rank for e in feasible] == list(range(1, len(feasible) + 1))
    keys = [(not e.meets_safety_factor, e.worst_righting_time, e.motor.mass) for e in feasible]
    assert keys == sorted(keys)
    assert all(e.rank is None and e.reason for e in sizing.catalog if not e.feasible)
    assert sizing.best is feasible[0]


def _evaluation(name: str, worst: float | None, mass: float | None, feasible: bool) -> MotorEvaluation:
    motor = Motor(name=name, stall_torque=0.03, no_load_speed=80.0, voltage=3.7, mass=mass)
    run = SurfaceRun("wood", worst is not None, worst, None if worst is not None else "stalled", 0.0)
    return MotorEvaluation(motor, "catalog", 0.015, "wood", 1.5, (run,), feasible, "" if feasible else "x")


@given(
    st.lists(
        st.tuples(
            st.floats(0.1, 1.0),
            st.one_of(st.none(), st.sampled_from([0.005, 0.01, 0.02])),
            st.booleans(),
        ),
        max_size=12,
    )
)
def test_rank_property_sorted_feasible_first(cases) -> None:
    evaluations = [_evaluation(f"m{i}", worst, mass, ok) for i, (worst, mass, ok) in enumerate(cases)]
    ranked = rank(evaluations)
    n = sum(ok for _, _, ok in cases)
    assert [e.rank for e in ranked[:n]] == list(range(1, n + 1))
    assert all(e.feasible for e in ranked[:n]) and not any(e.feasible or e.rank for e in ranked[n:])
    keys = [(e.worst_righting_time, math.inf if e.motor.mass is None else e.motor.mass) for e in ranked[:n]]
    assert keys == sorted(keys)


def test_too_weak_motor_is_infeasible_with_its_reasons(sizing) -> None:
    weak = by_name(sizing.catalog, "pololu-hp-6v-5")  # 7.4 mN·m
    assert not weak.feasible and weak.rank is None
    assert "stall torque 7.4 mN·m below the quasi-static requirement 20.4 mN·m" in weak.reason
    assert "stalled (too little torque) on wood" in weak.reason
    assert weak.worst_righting_time is None and weak.outcome == "stalled"


def test_too_strong_motor_lifts_the_shell_off(sizing) -> None:
    strong = by_name(sizing.catalog, "pololu-hp-6v-100")  # 127 mN·m
    assert strong.margin > 6 and not strong.feasible
    assert strong.outcome == "lifted_without_rotation" and "lifted off" in strong.reason


def test_limits_are_respected(robot, motors) -> None:
    wood = [load_surface("wood")]
    chosen = [motors[n] for n in ("pololu-hp-30", "pololu-hp-6v-30", "pololu-lp-6v-50")]
    current = size_motors(robot, wood, chosen, SizingOptions(max_stall_current=1.0, flight="paper"))
    assert "stall current unknown (limit 1 A)" in by_name(current.catalog, "pololu-hp-30").reason
    assert "stall current 1.5 A > 1 A" in by_name(current.catalog, "pololu-hp-6v-30").reason
    assert by_name(current.catalog, "pololu-lp-6v-50").feasible  # 0.36 A
    assert [e.motor.name for e in current.catalog if e.feasible] == ["pololu-lp-6v-50"]
    heavy = size_motors(robot, wood, chosen, SizingOptions(max_mass=0.005, flight="paper"))
    assert not any(e.feasible for e in heavy.catalog)
    assert all("mass 10 g > 5 g" in e.reason for e in heavy.catalog)


def test_log_spaced_ratios() -> None:
    ratios = log_spaced_ratios(5, 300, 40)
    assert len(ratios) == 40 and ratios[0] == 5 and ratios[-1] == 300
    steps = [b / a for a, b in itertools.pairwise(ratios)]
    assert max(steps) / min(steps) < 1.001 and abs(steps[0] - 1.111) < 0.001  # 11 % per step
    with pytest.raises(ValueError):
        log_spaced_ratios(300, 5)


def _family(robot, surfaces, voltage: float, points: int = 30):
    line = motor_line(robot.motor.line)
    base = family_base(line, robot.motor.gear_ratio)
    assert base.name == "pololu-hp-6v-30"
    family = gear_ratio_family(base.at_voltage(voltage), log_spaced_ratios(5, 300, points))
    return size_motors(
        robot, surfaces, [], PAPER, family=family, family_line=robot.motor.line, family_base_name=base.name
    )


def test_gear_ratio_family_too_little_torque_stalls_too_little_speed_is_slow(robot) -> None:
    surfaces = [load_surface(n) for n in ("wood", "fixed-rocks")]
    result = _family(robot, surfaces, 2.0)  # a low supply voltage: the speed limit bites inside the window
    trend = family_trend(result.family)
    assert trend["stalls_up_to"] is not None and trend["window"] is not None
    assert trend["stalls_up_to"] < trend["fastest_gear_ratio"] < trend["window"][1]
    assert trend["slower_above_fastest"], "past the best ratio the no-load speed limits the righting"
    assert trend["slowest_above_fastest_ms"] > trend["fastest_worst_righting_time_ms"] + 10
    assert trend["lifts_from"] is not None and trend["lifts_from"] > trend["window"][1]
    best = result.family_best
    assert best is not None and best.feasible
    times = [e.worst_righting_time for e in result.family if e.worst_righting_time is not None]
    fastest = times.index(min(times))
    assert times[:fastest] == sorted(times[:fastest], reverse=True), "more torque is faster below the best ratio"
    assert times[fastest:] == sorted(times[fastest:]), "less speed is slower above it"


def test_gear_ratio_family_at_rated_voltage_stalls_low_and_lifts_off_high(robot, surfaces) -> None:
    result = _family(robot, surfaces, 6.0, points=20)
    trend = family_trend(result.family)
    low, high = result.family[0], result.family[-1]
    assert low.motor.gear_ratio == 5 and low.outcome == "stalled"
    assert high.motor.gear_ratio == 300 and high.outcome == "lifted_without_rotation"
    assert trend["window"][0] > trend["stalls_up_to"]
    best = result.family_best
    assert best is not None and best.rank == 1
    assert all(e.worst_righting_time >= best.worst_righting_time for e in result.family if e.feasible)


def test_sizing_options_reject_a_bad_safety_factor() -> None:
    with pytest.raises(ValueError):
        SizingOptions(safety_factor=0)


def test_rows_carry_the_documented_columns(sizing) -> None:
    row = by_name(sizing.catalog, "pololu-hp-30").to_row()
    for column in (
        "motor", "voltage_V", "gear_ratio", "stall_torque_mNm", "no_load_speed_rad_s", "required_torque_mNm",
        "margin", "feasible", "reason", "worst_righting_time_ms", "mean_righting_time_ms", "peak_power_W",
        "mass_g", "rank", "righting_time_ms_low_pile_carpet",
    ):  # fmt: skip
        assert column in row, column
    assert row["voltage_V"] == 3.7 and row["mass_g"] == 10.0
    assert dataclasses.asdict(sizing.options)["safety_factor"] == 1.5


def test_with_a_battery_the_table_shows_the_drive_the_motor_runs_on(robot) -> None:
    """Every motor then runs from the 3.7 V LiPo: the voltage, stall torque and margin shown are those of that
    drive -- k V_b / (R + R_b) at stall, an independent reading of the motor constants -- not the catalog's."""
    from tailright.physics.motor import motor_constants
    from tailright.profiles.load import load_battery, load_controller
    from tailright.profiles.variants import with_component

    battery = load_battery("lipo-1s-300mah")
    driven = with_component(with_component(robot, "controller", load_controller("swing")), "battery", battery)
    motor = next(m for m in catalog() if m.name == "pololu-hp-6v-100")
    sizing = size_motors(driven, [load_surface("wood")], [motor], SizingOptions(flight="paper"))
    (e,) = sizing.evaluations
    constants = motor_constants(motor)
    expected = (
        constants.torque_constant * battery.voltage / (constants.armature_resistance + battery.internal_resistance)
    )
    assert e.shown.voltage == pytest.approx(battery.voltage) and e.motor.voltage == pytest.approx(6.0)
    assert e.shown.stall_torque == pytest.approx(expected, rel=1e-12)
    assert e.margin == pytest.approx(expected / e.required_torque, rel=1e-12)
    row = e.to_row()
    assert row["voltage_V"] == pytest.approx(battery.voltage) and row["stall_torque_mNm"] == pytest.approx(
        expected * 1e3
    )
    # without a drive the catalog's figures are the motor's
    (ideal,) = size_motors(robot, [load_surface("wood")], [motor], SizingOptions(flight="paper")).evaluations
    assert ideal.driven is None and ideal.shown.stall_torque == motor.stall_torque
