"""``until: outcome`` (stop once any outcome is proved) against ``until: rest`` (integrate to rest), and the
sweeps' parameter rows built once per robot and surface against one ``Parameters`` per point."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tailright.physics import hybrid, layout
from tailright.physics.api import simulate_many, simulate_parameters, simulate_profiles
from tailright.physics.layout import Parameters
from tailright.physics.options import SimulationOptions, event_log_rows, option_vector
from tailright.profiles.load import load_robot, load_surface
from tailright.profiles.variants import with_parameters

from .audit_helpers import audit_module

R = {name: k for k, name in enumerate(layout.RESULTS)}


def _audit_designs(count: int, seed: int) -> list[Parameters]:
    return [p for _, p in audit_module().random_designs(count, seed)]


def _grid_designs() -> list[Parameters]:
    base = Parameters.from_profiles(load_robot("velociroach"), load_surface("wood"))
    return [
        dataclasses.replace(base, tail_length=length, mu_body=mu, mu_tail=mu)
        for length in np.linspace(0.05, 0.15, 6)
        for mu in (0.1, 0.3, 0.5, 0.7, 0.9)
    ]


def _batch(designs: list[Parameters], until: str) -> np.ndarray:
    options = SimulationOptions(flight="physical", until=until)
    prms = layout.parameter_matrix(designs)
    results = np.empty((len(designs), len(layout.RESULTS)))
    events = np.zeros((len(designs), event_log_rows(options), len(layout.EVENT_LOG)))
    hybrid.simulate_batch_with_events(prms, option_vector(options), results, events)
    return results


@pytest.mark.parametrize("family", ["grid", "audit"])
def test_stopping_at_the_outcome_gives_the_outcome_and_righting_time_of_the_run_to_rest(family: str) -> None:
    designs = _grid_designs() if family == "grid" else _audit_designs(40, 2023)
    early, rest = _batch(designs, "outcome"), _batch(designs, "rest")
    np.testing.assert_array_equal(early[:, R["outcome"]], rest[:, R["outcome"]])
    np.testing.assert_array_equal(early[:, R["reason"]], rest[:, R["reason"]])
    # the same first 180 deg: the run is the same up to the decision, bit for bit
    np.testing.assert_array_equal(early[:, R["righting_time"]], rest[:, R["righting_time"]])
    np.testing.assert_array_equal(early[:, R["decided_time"]], rest[:, R["decided_time"]])
    righted = early[:, R["righted"]] == 1.0
    # decided before rest: stopped there, no settle time; decided only at rest (a deferred decision): the same run
    stopped = righted & (early[:, R["decided_time"]] < rest[:, R["settle_time"]])
    # level ground decides a righted robot early (energy below both barriers); a slope waits for rest
    assert stopped.any() == (family == "grid")
    assert np.isnan(early[stopped, R["settle_time"]]).all()
    np.testing.assert_array_equal(early[stopped, R["final_time"]], early[stopped, R["decided_time"]])
    at_rest = righted & ~stopped
    np.testing.assert_array_equal(early[at_rest], rest[at_rest])  # decided only at rest: the whole same run
    assert (early[:, R["final_time"]] <= rest[:, R["final_time"]]).all()


def test_a_righted_run_stopped_at_its_outcome_closes_its_energy_ledger_and_reports_no_settle_time() -> None:
    robot, surface = load_robot("velociroach"), load_surface("wood")
    result = simulate_parameters(
        Parameters.from_profiles(robot, surface), SimulationOptions(flight="physical", until="outcome")
    )
    full = simulate_parameters(Parameters.from_profiles(robot, surface), SimulationOptions(flight="physical"))
    assert result.outcome == full.outcome == "righted"
    assert result.righting_time == full.righting_time
    assert result.settle_time is None and full.settle_time is not None
    assert result.decided_time is not None and result.decided_time <= result.final_time < full.final_time
    assert abs(result.energy_residual) <= 1e-8


def test_parameter_rows_built_once_per_robot_and_surface_are_the_rows_of_each_point() -> None:
    robot, wood = load_robot("velociroach"), load_surface("wood")
    robots = [with_parameters(robot, wood, {"tail.length": length})[0] for length in (0.07, 0.09, 0.12)]
    surfaces = [
        wood,
        dataclasses.replace(load_surface("tile"), slope=math.radians(5.0)),
        dataclasses.replace(wood, roughness=2e-3, roughness_length=1e-2, terrain_seed=3.0),
    ]
    pairs = [(r, s) for s in surfaces for r in robots] + [(robots[0], surfaces[2])]
    matrix, checked = layout.profile_matrix(pairs)
    expected = layout.parameter_matrix([Parameters.from_profiles(r, s) for r, s in pairs])
    np.testing.assert_array_equal(matrix, expected)
    assert len(checked) == len(robots)
    options = SimulationOptions(flight="physical", until="outcome")
    a = simulate_profiles(pairs, options)
    b = simulate_many([Parameters.from_profiles(r, s) for r, s in pairs], options)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


def test_a_tail_too_short_for_the_ground_is_refused_by_the_profile_rows_too() -> None:
    robot, wood = load_robot("velociroach"), load_surface("wood")
    short = dataclasses.replace(robot, tail=dataclasses.replace(robot.tail, length=0.02))
    with pytest.raises(ValueError, match="does not reach the ground"):
        simulate_profiles([(robot, wood), (short, wood)], SimulationOptions())
