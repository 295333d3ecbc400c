"""The two integrators over the same compiled physics: same verdicts, same events, same times."""

from __future__ import annotations

import dataclasses
import os

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tailright.physics import hybrid, kernels
from tailright.physics.api import simulate_righting
from tailright.physics.layout import REASONS, Parameters, parameter_vector
from tailright.physics.options import SimulationOptions, option_vector
from tailright.profiles.schema import Robot, Surface

from .test_terrestrial import robots_and_surfaces

REFERENCE = SimulationOptions(solver="reference")  # DOP853, rtol 1e-10
AGREEMENT_MS = 0.1  # issue 7: every righting time within 0.1 ms of the reference


def _grid_cases(paper_robot: Robot) -> list[tuple[Robot, Surface, float]]:
    cases = []
    for length in (0.05, 0.07, 0.09, 0.11, 0.13, 0.15):
        robot = dataclasses.replace(paper_robot, tail=dataclasses.replace(paper_robot.tail, length=length))
        for mu in (0.1, 0.3, 0.5, 0.7, 0.9):
            cases.append((robot, Surface(f"mu{mu}", mu, mu), 0.0))
    for mu_b, mu_t, slip in (
        (0.4, 0.5, 0),
        (0.3, 0.3, 0),
        (0.35, 0.45, 0),
        (0.25, 1.0, 0.125),
        (0.35, 1.0, 0.125),
        (0.35, 1.2, 0.125),
        (0.25, 1.0, 0.0),
        (0.35, 1.2, 0.0),
    ):
        cases.append((paper_robot, Surface("table-ii", mu_b, mu_t), slip))
    return cases


@pytest.mark.parametrize("flight", ["paper", "ballistic"])
def test_fast_agrees_with_reference_on_fig6b_grid_and_table_ii(paper_robot: Robot, flight: str) -> None:
    worst = 0.0
    for robot, ground, slip in _grid_cases(paper_robot):
        a = simulate_righting(robot, ground, SimulationOptions(flight=flight, initial_slip=slip))
        b = simulate_righting(robot, ground, dataclasses.replace(REFERENCE, flight=flight, initial_slip=slip))
        label = f"l_t {robot.tail.length * 100:.0f} cm, {ground.mu_body}/{ground.mu_tail}, slip {slip}"
        assert a.righted == b.righted and a.reason == b.reason, f"{label}: verdicts differ {a.reason} vs {b.reason}"
        assert [e.cause for e in a.events] == [e.cause for e in b.events], label
        assert [e.after for e in a.events] == [e.after for e in b.events], label
        if a.righted:
            diff = abs(a.righting_time - b.righting_time) * 1e3
            worst = max(worst, diff)
            assert diff <= AGREEMENT_MS, f"{label}: fast vs reference differ by {diff:.3g} ms (limit {AGREEMENT_MS})"
        assert a.body_slip_directions == b.body_slip_directions and a.tail_slip_directions == b.tail_slip_directions
        assert abs(a.energy_residual) < 1e-8
        assert abs(a.body_normal_peak - b.body_normal_peak) < 0.01, label
    assert worst < AGREEMENT_MS


def test_batch_equals_single_runs(paper_robot: Robot) -> None:
    cases = _grid_cases(paper_robot)[:10]
    options = SimulationOptions()
    prms = np.array([parameter_vector(Parameters.from_profiles(r, s)) for r, s, _ in cases])
    batch = hybrid.simulate_batch(prms, option_vector(options))
    for k, (robot, ground, _) in enumerate(cases):
        single = simulate_righting(robot, ground, options)
        if single.righted:
            assert batch[k, kernels.R_RIGHTING_TIME] == single.righting_time  # bit-identical
        assert REASONS[int(batch[k, kernels.R_REASON])] == single.reason


@settings(
    max_examples=int(os.environ.get("TAILRIGHT_FUZZ_EXAMPLES", "40")),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)
@given(case=robots_and_surfaces(), flight=st.sampled_from(["paper", "ballistic"]))
def test_fast_path_invariants_and_verdicts_on_random_robots(case, flight) -> None:
    robot, ground = case
    a = simulate_righting(robot, ground, SimulationOptions(flight=flight, max_time=1.0))
    scale = max(a.motor_work, 1e-4)
    assert abs(a.energy_residual) <= 1e-6 * scale, "motor work - friction work = change in T + V"
    assert a.friction_work >= -1e-12
    assert a.body_normal_peak >= -1e-9 and a.tail_normal_min >= -1e-6, "normal forces are never negative"
    b = simulate_righting(robot, ground, dataclasses.replace(REFERENCE, flight=flight, max_time=1.0))
    assert a.reason == b.reason
    if a.righted:
        assert abs(a.righting_time - b.righting_time) * 1e3 <= AGREEMENT_MS


def test_marginal_slip_reversal_does_not_chatter() -> None:
    """Regression (found by hypothesis): a slide entered at zero slip must not re-fire its own event at t0."""
    from tailright.profiles.schema import Body, Motor, Shell, Tail

    robot = Robot(
        name="random",
        body=Body(mass=0.09375, inertia=3.905580333693373e-05, width=0.07, height=0.04),
        shell=Shell(major_radius=0.04296875, minor_radius=0.015106201171875, offset=0.00377655029296875),
        tail=Tail(
            mass=0.001953125,
            inertia=1.70881209837519e-05,
            length=0.02463608980178833,
            com_distance=0.012318044900894165,
        ),
        motor=Motor(name="m", stall_torque=0.0078125, no_load_speed=30.0, voltage=3.7),
    )
    ground = Surface("x", 0.05078125, 1.0)
    a = simulate_righting(robot, ground, SimulationOptions(max_time=1.0))
    b = simulate_righting(robot, ground, dataclasses.replace(REFERENCE, max_time=1.0))
    assert a.reason == b.reason == "tail_touchdown"
    assert [e.cause for e in a.events] == [e.cause for e in b.events]


def test_sweep_batch_rows_equal_single_runs(paper_robot: Robot) -> None:
    """The sweeps' compiled batch path builds the same rows as one simulate_righting per point."""
    import json

    from tailright.io import columns_to_rows
    from tailright.sweep.models import MODELS
    from tailright.sweep.models.terrestrial import _terrestrial_row
    from tailright.sweep.tables import rows_to_columns

    model = MODELS["terrestrial"]
    for flight in ("paper", "ballistic"):
        options = model.resolve_options({"flight": flight})
        cases = _grid_cases(paper_robot)
        points = [(robot, ground, options) for robot, ground, _ in cases]
        batch = columns_to_rows(model.evaluate_batch(points))
        singles = [
            _terrestrial_row(simulate_righting(robot, ground, SimulationOptions(flight=flight)))
            for robot, ground, _ in cases
        ]
        for row, single in zip(batch, columns_to_rows(rows_to_columns(singles)), strict=True):
            assert json.loads(row.pop("events")) == json.loads(single.pop("events"))
            assert row == single
