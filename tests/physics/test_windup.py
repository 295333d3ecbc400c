"""The PID integral's anti-windup surface as a sliding mode, and the step budget (``max_steps``).

The case: the swing PID (kp 33.7 V/rad, kd 0.148 V s/rad) on the LP 6V 50:1 motor with an 8.19 cm tail on
loose rocks. Righted, the PID pushes the tail, which slides, with its output at the battery's terminal
voltage; at 0.712 s the command reaches the limit from above while the integral's two rates (frozen above
it, integrating the 6.1 deg error below it) both push it back onto the limit: before the sliding mode the
compiled integrator chattered across the surface in 1.5e-9 s steps (the integral's error dominating the
norm) and the run took minutes.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from tailright.physics import hybrid, kernels
from tailright.physics.api import simulate_righting
from tailright.physics.integrate import STATUS_EVENT, integrate_segment
from tailright.physics.layout import Parameters, parameter_vector
from tailright.physics.options import SimulationOptions, event_log_rows, option_vector
from tailright.profiles.load import load_controller, load_motor, load_robot, load_surface
from tailright.profiles.variants import with_component, with_parameters

CASE = {
    "tail.length": 0.08186753563003273,
    "controller.kp": 33.68251215314868,
    "controller.kd": 0.1482531181429586,
}


def _case():
    """The optimiser's trial 275 (loose rocks on their mean plane: it ran before rough ground, and optimize
    still compares rough surfaces on their mean plane unless told a terrain seed)."""
    surface = dataclasses.replace(load_surface("loose-rocks"), roughness=0.0)
    robot = with_component(load_robot("velociroach"), "controller", load_controller("swing"))
    robot = with_component(robot, "motor", load_motor("pololu-lp-6v-50"))
    robot, _ = with_parameters(robot, surface, CASE)
    return robot, surface


def _raw(options: SimulationOptions) -> np.ndarray:
    robot, surface = _case()
    result = np.empty(kernels.N_RESULTS)
    events = np.zeros((event_log_rows(options), kernels.N_EVENT_LOG))
    hybrid.simulate_core(
        parameter_vector(Parameters.from_profiles(robot, surface)), option_vector(options), result, events
    )
    return result


def test_a_pid_pushing_a_sliding_tail_at_the_voltage_limit_takes_few_steps() -> None:
    result = _raw(SimulationOptions(flight="physical", max_time=0.8))
    assert result[kernels.R_STEPS] < 2_000, f"{result[kernels.R_STEPS]:.0f} steps (513 with the sliding mode)"
    assert result[kernels.R_FINAL_TIME] == 0.8 and result[kernels.R_REASON] == kernels.REASON_TIMEOUT
    robot, surface = _case()
    for solver in ("fast", "reference"):
        r = simulate_righting(robot, surface, SimulationOptions(flight="physical", max_time=0.8, solver=solver))
        assert r.outcome == "timeout" and r.reason == "timeout", (solver, r.outcome, r.reason)
        assert r.first_180_time == pytest.approx(0.48945, abs=1e-5), "the body reached 180 deg at 489.45 ms"
        assert r.righting_time is None, "undecided at the time limit: no righting time"
        assert abs(r.energy_residual) <= 1e-9 and abs(r.electrical_residual) <= 1e-9, "the ledgers close"


def test_the_case_is_decided_righted_within_the_default_budget() -> None:
    result = _raw(SimulationOptions(flight="physical"))
    assert result[kernels.R_OUTCOME] == kernels.OUTCOME_RIGHTED
    assert result[kernels.R_STEPS] < 5_000


@pytest.mark.parametrize("solver", ["fast", "reference"])
def test_a_tiny_step_budget_ends_the_run_with_its_reason(solver: str) -> None:
    robot, surface = _case()
    r = simulate_righting(robot, surface, SimulationOptions(flight="physical", solver=solver, max_steps=20))
    assert r.reason == "too_many_steps" and r.outcome == "timeout", (r.outcome, r.reason)
    assert r.final_time < 0.1


def _until_pinned():
    """The compiled supervisor's loop up to the first segment the integral slides on the surface."""
    robot, surface = _case()
    prm = parameter_vector(Parameters.from_profiles(robot, surface))
    options = SimulationOptions(flight="physical", max_time=0.8)
    run = hybrid.RunState(prm, option_vector(options), np.zeros((event_log_rows(options), kernels.N_EVENT_LOG)))

    def segment(run: hybrid.RunState) -> tuple[int, int, float]:
        status, fired, t = hybrid.compiled_segment(run)
        assert status == STATUS_EVENT
        return status, fired, t

    if not hybrid.supervise(run, segment, stop=lambda run: run.hs[kernels.H_WINDUP] != 0.0):
        return run.prm, run.opt, run.table, run.z, run.hs, run.modes, run.stats
    raise AssertionError("the integral never slid on the anti-windup surface")


def _rhs(prm, table, modes, z, hs):
    kin = np.empty((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    sol = np.empty(kernels.N_SOLUTION)
    a = np.empty((kernels.N_UNKNOWNS, kernels.N_UNKNOWNS))
    b = np.empty(kernels.N_UNKNOWNS)
    dz = np.empty(kernels.N_STATE)
    kernels.evaluate(prm, table, modes, z, hs, kin, sol, a, b, dz)
    return dz, sol


def test_on_the_anti_windup_surface_the_equivalent_rate_keeps_the_command_at_the_limit() -> None:
    prm, opt, table, z, hs, modes, stats = _until_pinned()
    assert hs[kernels.H_TIME] == pytest.approx(0.712127, abs=1e-6), "the chattering began at 712.127 ms"
    side = hs[kernels.H_WINDUP]
    assert side == 1.0, "at the upper limit (the terminal voltage)"
    dz, sol = _rhs(prm, table, modes, z, hs)
    margin, _ = kernels.windup_margin(prm, z, hs)
    assert abs(margin) <= 1e-9, "the command is at the limit"
    _, hi = kernels.drive_limits(prm, prm[kernels.P_TORQUE_CONSTANT] * (z[6] - z[7]))
    assert sol[kernels.S_VOLTAGE] == hi, "the motor sees the terminal voltage at full duty"
    error = (z[3] - z[2]) - hs[kernels.H_REFERENCE]
    rate = dz[kernels.Z_PID_INTEGRAL]
    assert 0.0 < rate < error, "Filippov: the equivalent rate lies between the frozen (0) and integrating (e) ones"
    # the margin's rate along the flow is zero (finite differences, against its rates on either side)
    dt = 1e-7
    ahead, _ = kernels.windup_margin(prm, z + dt * dz, hs)
    either_side = prm[kernels.P_KI] * min(rate, error - rate) / prm[kernels.P_SUPPLY_VOLTAGE]
    assert abs(ahead - margin) / dt <= 1e-4 * either_side, (abs(ahead - margin) / dt, either_side)
    # integrated on: the command stays on the limit, and the integral's rate is the equivalent one
    _, _, t, _, steps = integrate_segment(prm, table, modes, hs, opt, hs[kernels.H_TIME], z, hs[kernels.H_STEP], stats)
    assert t == 0.8 and steps < 200, (t, steps)
    margin, _ = kernels.windup_margin(prm, z, hs)
    assert abs(margin) <= 1e-8, "the command slid on the limit to the end"


def test_a_reflex_whose_command_grazes_its_lower_limit_finishes() -> None:
    """Inside the range the segment keeps the unclamped branch up to the windup event: before, the
    command grazing its lower limit while the shell slid put the clamp's switch inside the steps (1e-9 s)."""
    surface = load_surface("wood")
    robot = with_component(load_robot("velociroach"), "controller", load_controller("reflex"))
    robot = with_component(robot, "motor", load_motor("pololu-lp-6v-50"))
    values = {"tail.length": 0.100261, "controller.kp": 11.943, "controller.kd": 0.4862, "controller.ki": 300.0}
    robot, _ = with_parameters(robot, surface, values)
    options = SimulationOptions(flight="physical")
    result = np.empty(kernels.N_RESULTS)
    events = np.zeros((event_log_rows(options), kernels.N_EVENT_LOG))
    prm = parameter_vector(Parameters.from_profiles(robot, surface))
    hybrid.simulate_core(prm, option_vector(options), result, events)
    assert result[kernels.R_STEPS] < 20_000, result[kernels.R_STEPS]
    assert result[kernels.R_REASON] == kernels.REASON_OUT_OF_ATTEMPTS and result[kernels.R_FINAL_TIME] == 3.0
