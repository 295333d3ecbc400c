"""The physical maneuver's verdict is the robot's final state (issue 20): basins that repeat every turn, no early
decision that is not proved, the outcome at rest by what carries the weight, times that mean what they say."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tailright.physics import kernels
from tailright.physics.api import simulate_parameters
from tailright.physics.layout import Parameters, parameter_vector
from tailright.physics.options import SimulationOptions
from tailright.profiles.load import load_controller, load_robot, load_surface
from tailright.profiles.variants import with_component, with_parameters

from .audit_helpers import audit_module


def _audit():
    """``benchmarks/verdicts.py``: the random design family of the issue and the audit's runner."""
    return audit_module()


def _paper(surface: str = "wood", **values: float) -> Parameters:
    p = Parameters.from_profiles(load_robot("velociroach"), load_surface(surface))
    return dataclasses.replace(p, **values)


def _physical(p: Parameters, **options) -> object:
    return simulate_parameters(p, SimulationOptions(flight="physical", **options))


def test_a_robot_that_tumbles_once_more_onto_its_legs_has_righted() -> None:
    # the case: on tile, 3.66 deg downhill, it flips past its legs, rolls over its back and lands on its
    # legs again, at rest at 542.9 deg: one more turn, upright
    p = _paper(
        "tile",
        stall_torque=70.285e-3,
        tail_length=5.639e-2,
        mu_body=0.551,
        mu_tail=0.596,
        slope=math.radians(-3.66),
        pivot_x=-0.949e-2,
        pivot_y=-0.137e-2,
        leg_height=2.755e-2,
    )
    result = _physical(p)
    assert (result.outcome, result.turns) == ("righted", 1), (result.outcome, result.reason, result.turns)
    assert result.settle_time is not None and result.decided_time == result.settle_time, "decided at rest"
    assert result.righting_time == result.first_180_time < result.settle_time


def test_paper_robot_20_degrees_downhill_rolls_a_full_turn_down_and_rights() -> None:
    result = _physical(_paper(slope=math.radians(-20)))
    assert result.outcome == "righted" and result.turns == 1, (result.outcome, result.reason, result.turns)
    assert result.travel < -0.5, f"it rolled {result.travel * 1e3:.0f} mm down the slope (-E1 on a negative slope)"
    assert result.settle_time is not None


def test_level_ground_keeps_the_early_decision_and_its_numbers() -> None:
    # Table I robot on wood: decided by the energy rule long before it comes to rest on its legs
    result = _physical(_paper())
    assert result.outcome == "righted" and result.turns == 0
    assert result.decided_time < result.settle_time
    assert result.righting_time == result.first_180_time


def test_an_over_rotated_run_has_a_first_180_but_no_righting_time() -> None:
    result = _physical(_paper(stall_torque=0.0444, no_load_speed=117.8))  # the HP 6V 30:1 gearmotor
    assert (result.outcome, result.reason) == ("not_righted", "over_rotated")
    assert result.righting_time is None
    assert result.first_180_time is not None and result.first_180_time > 0.1
    data = result.to_dict()
    assert data["righting_time_ms"] is None and data["first_180_ms"] == pytest.approx(result.first_180_time * 1e3)


def test_a_stalled_run_is_decided_at_rest() -> None:
    result = _physical(_paper(stall_torque=7.4e-3, no_load_speed=654.5))  # the HP 6V 5:1: too weak
    assert result.reason == "stalled"
    assert result.decided_time is not None and result.decided_time == result.settle_time == result.final_time


def test_rest_propped_on_the_locked_tail_is_not_righted() -> None:
    # a robot that never reaches 180 deg and comes to rest on a shell edge and its locked tail (level ground);
    # the energy rule alone would have called it upright
    p = _paper(
        "tile",
        stall_torque=0.06352307962485168,
        tail_length=0.05400131025531903,
        mu_body=0.23371946654601305,
        mu_tail=0.6636338287215655,
        pivot_x=0.0069044996340245374,
        pivot_y=0.004836141929505803,
        leg_height=0.02864484956307392,
    )
    result = _physical(p)
    assert (result.outcome, result.reason) == ("not_righted", "propped")
    assert result.first_180_time is None and result.settle_time is not None


def test_rocking_to_rest_on_both_legs_is_resolved_not_ambiguous() -> None:
    # locked, rocking from leg to leg in ever smaller impacts: at the end either slip direction of the unloaded
    # leg gives the same (zero) motion, which is one motion, not an ambiguous contact
    p = _paper(
        "tile",
        stall_torque=0.03821928133066926,
        tail_length=0.056088670290918796,
        mu_body=0.6351924585216668,
        mu_tail=0.8727252796768117,
        pivot_x=-3.462884574899697e-05,
        pivot_y=-0.008426604827300848,
        leg_height=0.030274494683997392,
    )
    result = _physical(p)
    assert result.outcome == "righted", (result.reason, result.detail)
    assert result.impacts > 10 and result.settle_time is not None


def test_the_product_verdict_is_the_final_state_on_random_designs() -> None:
    """The audit of ``benchmarks/verdicts.py`` on a seeded subset: the outcome as reported (decided early where
    it can be proved, 3 s limit) equals the outcome of the same run integrated on to rest (10 s limit), and a
    robot is never reported righted unless it rests upright. The one known difference of this subset (#20) is a
    robot rocking on its back down a 17 deg slope that is still moving at 3 s (tumbling) and proved over-rotated
    at 3.4 s."""
    audit = _audit()
    designs = audit.random_designs(40, 2026)
    product = audit.run(designs)
    rest = audit.run(designs, until="rest", max_time=10.0)
    differ = [
        k
        for k, (a, b) in enumerate(zip(product, rest, strict=True))
        if (a["outcome"], a["reason"]) != (b["outcome"], b["reason"])
    ]
    assert len(differ) <= 1, [(k, product[k]["reason"], rest[k]["reason"]) for k in differ]
    for a, b in zip(product, rest, strict=True):
        if a["outcome"] == "righted":
            assert b["outcome"] == "righted", (a, b)


def test_trajectory_ends_after_the_last_impact_and_closes_the_ledger() -> None:
    p = _paper()
    result = _physical(p, trajectory=True)
    traj = result.trajectory
    prm = parameter_vector(p)

    def energy(k: int) -> float:
        z = np.zeros(kernels.N_STATE)
        columns = (traj.x, traj.y, traj.body_angle, traj.tail_angle)
        rates = (traj.x_rate, traj.y_rate, traj.body_rate, traj.tail_rate)
        z[:8] = [c[k] for c in (*columns, *rates)]
        return float(kernels.mechanical_energy(prm, z))

    assert traj.time[-1] == pytest.approx(result.settle_time, abs=1e-12)
    assert energy(len(traj.time) - 1) - energy(0) == pytest.approx(result.energy_change, abs=1e-9)
    # at rest on its legs: the leg forces carry (with the tail tip) the weight; the shell carries nothing
    legs = traj.leg_minus_force_normal[-1] + traj.leg_plus_force_normal[-1]
    assert legs > 0.3 * p.weight and traj.body_force_normal[-1] == 0.0
    frame = traj.to_pandas()
    assert {"leg_minus_force_E2_N", "leg_plus_force_E1_N"} <= set(frame.columns)


def test_reference_solver_finishes_a_reflex_run_whose_last_step_lands_on_the_time_limit() -> None:
    # the reflex steps its reference every 0.2 s; at 3 s a step is due exactly at the time limit
    robot = with_component(load_robot("velociroach"), "controller", load_controller("reflex"))
    robot, surface = with_parameters(robot, load_surface("wood"), {"motor.stall_torque": 12e-3})  # as --set does
    p = Parameters.from_profiles(robot, surface)
    fast = _physical(p)
    reference = _physical(p, solver="reference")
    assert (fast.outcome, fast.reason, fast.attempts) == (reference.outcome, reference.reason, reference.attempts)
    assert fast.reason == "out_of_attempts"


CONTROLLERS = ("open-loop", "swing", "reflex")


@settings(max_examples=8, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow])
@given(
    controller=st.sampled_from(CONTROLLERS),
    stall_torque=st.floats(18e-3, 70e-3),
    slope=st.floats(-0.2, 0.2),
    pivot_x=st.floats(-0.008, 0.008),
    pivot_y=st.floats(-0.008, 0.008),
)
def test_both_solvers_agree_and_never_crash(controller, stall_torque, slope, pivot_x, pivot_y) -> None:
    robot = load_robot("velociroach")
    if controller != "open-loop":
        robot = with_component(robot, "controller", load_controller(controller))
    p = dataclasses.replace(
        Parameters.from_profiles(robot, load_surface("wood")),
        stall_torque=stall_torque,
        slope=slope,
        pivot_x=pivot_x,
        pivot_y=pivot_y,
    )
    fast = _physical(p, max_time=1.5)
    reference = _physical(p, max_time=1.5, solver="reference")
    assert fast.outcome == reference.outcome
    if (fast.reason, reference.reason) != KNOWN_ZENO_LOOP:  # the open bug pinned by the test below
        assert fast.reason == reference.reason
    for r in (fast, reference):
        assert abs(r.energy_residual) <= 1e-8, r.energy_residual
        if r.electrical_residual is not None:
            assert abs(r.electrical_residual) <= 1e-8


KNOWN_ZENO_LOOP = ("too_many_switches", "out_of_attempts")
"""(fast, reference) reasons of the one known disagreement: the reflex robot of the test below."""


@pytest.mark.xfail(
    strict=True,
    reason="open bug: the compiled integrator fires leg+ slip_stop again at the start of every segment at "
    "t = 1056.786 ms (leg+ sliding, the same mode selected each time) until max_switches; the reference "
    "driver goes on (out_of_attempts, 43 switches). Same outcome (not_righted), different reason.",
)
def test_the_compiled_integrator_does_not_loop_on_a_leg_slip_stop() -> None:
    # found by the fuzz above once its examples were made deterministic (conftest: no local constants)
    robot = with_component(load_robot("velociroach"), "controller", load_controller("reflex"))
    p = dataclasses.replace(
        Parameters.from_profiles(robot, load_surface("wood")),
        stall_torque=0.0625,
        slope=-0.109375,
        pivot_x=0.0028999261387577004,
        pivot_y=0.0,
    )
    fast = _physical(p, max_time=1.5)
    reference = _physical(p, max_time=1.5, solver="reference")
    assert (fast.outcome, reference.outcome) == ("not_righted", "not_righted")
    assert fast.reason == reference.reason


def test_the_reference_driver_does_not_loop_on_a_slip_stop_at_a_segment_start() -> None:
    """Found by the fuzz above (randomised): after a leg impact that leaves leg- slipping with its slip velocity
    held at zero by the other contacts, the reference driver fired ``leg_minus_slip_stop`` at the segment start
    again and again (``too_many_switches`` at 1.18 s). A function that stays on its boundary a whole first step
    later has no crossing: it is muted for the segment, as the compiled integrator never fires it."""
    robot = with_component(load_robot("velociroach"), "controller", load_controller("reflex"))
    p = dataclasses.replace(
        Parameters.from_profiles(robot, load_surface("wood")),
        stall_torque=0.0625,
        slope=0.001953125,
        pivot_x=0.0078125,
        pivot_y=0.0078125,
    )
    fast = _physical(p, max_time=1.5)
    reference = _physical(p, max_time=1.5, solver="reference")
    assert (fast.outcome, fast.reason) == (reference.outcome, reference.reason) == ("not_righted", "out_of_attempts")
    assert reference.switches < 100, reference.switches


def test_a_robot_rocking_on_its_back_with_a_slip_every_swing_is_proved_over_rotated() -> None:
    """-10 deg on wood the paper robot flips past its legs and rocks on its back with a short slip each swing
    (no rolling resistance: it never comes to rest). While every sliding state has mu N above the weight's slope
    component, the energy measured from the rolling path cannot grow, so it cannot climb over an edge: decided
    over-rotated while it still rocks, and the run integrated on to 10 s agrees."""
    p = _paper(slope=math.radians(-10))
    result = _physical(p)
    assert (result.outcome, result.reason, result.turns) == ("not_righted", "over_rotated", 1)
    assert result.settle_time is None and result.decided_time is not None and result.decided_time < 1.0
    later = _physical(p, until="rest", max_time=10.0)
    assert (later.outcome, later.reason) == ("not_righted", "over_rotated") and later.final_time == 10.0
