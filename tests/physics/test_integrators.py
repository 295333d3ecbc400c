"""The integrators themselves: the compiled Dormand-Prince step's order, its dense output's order, the
reference driver's witness for two crossings inside one scipy step, and the pure-Python path
(``NUMBA_DISABLE_JIT=1``) of the paper case and one physical case."""

from __future__ import annotations

import itertools
import os
import subprocess
import sys
from types import SimpleNamespace

import numpy as np
import pytest

from tailright.physics import hybrid, integrate, kernels, reference
from tailright.physics.layout import Parameters, parameter_vector
from tailright.physics.options import SimulationOptions, event_log_rows, option_vector
from tailright.profiles.load import load_robot, load_surface


def _push_state() -> hybrid.RunState:
    """The paper robot on wood, 5 ms into its push, inside its first mode (no event reached)."""
    prm = parameter_vector(Parameters.from_profiles(load_robot("velociroach"), load_surface("wood")))
    options = SimulationOptions(flight="paper", max_time=0.005)
    run = hybrid.RunState(prm, option_vector(options), np.zeros((event_log_rows(options), kernels.N_EVENT_LOG)))
    hybrid.supervise(run, hybrid.compiled_segment, stop=lambda run: True)  # the first mode, selected at t = 0
    status, _, t = hybrid.compiled_segment(run)
    assert status == integrate.STATUS_TIMEOUT and t == pytest.approx(0.005), "no event in the first 5 ms"
    return run


def _step(run: hybrid.RunState, z: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """One compiled DOPRI5 step of ``h`` from ``z``: (the 5th-order end state, the dense-output coefficients)."""
    scratch = integrate._scratch(np.zeros(kernels.N_WORKSPACE))
    kernels.evaluate(
        run.prm, run.table, run.modes, z, run.hs, scratch.kinematics, scratch.solution, scratch.system,
        scratch.rhs, scratch.stages[0],
    )  # fmt: skip
    n = kernels.N_STATE_MECHANICAL
    err = integrate._rk_step(run.prm, run.table, run.modes, run.hs, run.opt, z, h, n, scratch)
    assert err < 1e10, "the step's right-hand side failed"
    dense = np.zeros((kernels.N_STATE, 4))
    integrate._dense_coefficients(scratch.stages, dense, n)
    return scratch.state_new.copy(), dense


def _fine(run: hybrid.RunState, z: np.ndarray, h: float, parts: int = 64) -> np.ndarray:
    """The same interval in ``parts`` steps (a reference with ~parts^5 less error)."""
    z = z.copy()
    for _ in range(parts):
        z_next, _ = _step(run, z, h / parts)
        z[: kernels.N_STATE_MECHANICAL] = z_next[: kernels.N_STATE_MECHANICAL]
    return z


def test_the_compiled_step_is_fifth_order_and_its_dense_output_fourth() -> None:
    """Local error of one step: h^6 for the 5th-order solution (halving h divides it by 64), and h^5 for the
    4th-order dense output at mid-step (by 32). Measured on the robot's own equations in one mode."""
    run = _push_state()
    z0 = run.z.copy()
    errors, dense_errors = [], []
    for h in (4e-3, 2e-3, 1e-3):
        z_new, dense = _step(run, z0, h)
        errors.append(np.max(np.abs((z_new - _fine(run, z0, h))[:8])))
        mid = np.empty(kernels.N_STATE)
        integrate._dense(z0, h, dense, 0.5, mid, kernels.N_STATE_MECHANICAL)
        dense_errors.append(np.max(np.abs((mid - _fine(run, z0, 0.5 * h, 32))[:8])))
    for coarse, fine in itertools.pairwise(errors):
        assert 2.0**5 < coarse / fine < 2.0**7, f"step error ratio {coarse / fine:.1f} for h/2, expected ~64"
    for coarse, fine in itertools.pairwise(dense_errors):
        assert 2.0**4 < coarse / fine < 2.0**6, f"dense-output error ratio {coarse / fine:.1f}, expected ~32"


def test_the_reference_witness_finds_two_crossings_inside_one_scipy_step() -> None:
    """An event function that dips below zero and comes back within one accepted step has no sign change at
    the step's ends, so ``solve_ivp`` misses it; the witness samples find its first root."""
    slot = 3
    dip_start, dip_end = 0.41, 0.47

    def events(z: np.ndarray) -> np.ndarray:
        values = np.ones(kernels.N_EVENTS)
        t = float(z[0])
        values[slot] = (t - dip_start) * (t - dip_end)  # negative only on (0.41, 0.47)
        return values

    evaluator = SimpleNamespace(events=events)
    sol = SimpleNamespace(t=np.array([0.0, 1.0]), sol=lambda t: np.array([t]))
    found = reference._double_crossing(evaluator, np.array([0.0]), sol, 1.0)
    assert found is not None, "the dip inside the step was missed"
    t_root, fired = found
    assert fired == slot and t_root == pytest.approx(dip_start, abs=1e-9)
    # without a dip nothing is reported
    sol_flat = SimpleNamespace(t=np.array([0.0, 0.3]), sol=lambda t: np.array([t]))
    assert reference._double_crossing(evaluator, np.array([0.0]), sol_flat, 0.3) is None


SMOKE = """
from tailright.physics.options import SimulationOptions
from tailright.physics.api import simulate_righting
from tailright.profiles.load import load_robot, load_surface
robot, wood = load_robot("velociroach"), load_surface("wood")
paper = simulate_righting(robot, wood, SimulationOptions(flight="paper"))
physical = simulate_righting(robot, wood, SimulationOptions(flight="physical", max_time=0.6))
print(paper.righting_time, physical.first_180_time)
"""


@pytest.mark.slow
def test_the_pure_python_path_runs_the_paper_case_and_a_physical_case() -> None:
    """``NUMBA_DISABLE_JIT=1`` (debugging) runs the same kernels as Python: the paper's wood case and the
    physical maneuver's first 180 deg give the compiled numbers."""
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    out = subprocess.run([sys.executable, "-c", SMOKE], env=env, capture_output=True, text=True, timeout=1200)
    assert out.returncode == 0, out.stderr[-2000:]
    paper_time, first_180 = (float(v) for v in out.stdout.split())
    compiled = subprocess.run([sys.executable, "-c", SMOKE], capture_output=True, text=True, timeout=1200)
    assert compiled.returncode == 0, compiled.stderr[-2000:]
    paper_compiled, first_180_compiled = (float(v) for v in compiled.stdout.split())
    assert paper_time == pytest.approx(paper_compiled, abs=1e-9), "paper rule, wood: same righting time"
    assert first_180 == pytest.approx(first_180_compiled, abs=1e-9), "physical maneuver: same first 180 deg"
