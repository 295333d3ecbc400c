"""Planar and 3D agree where they must: with neutral 3D geometry (flat-ended shell, the tail in the C.o.M.'s
roll plane, no tilt) MuJoCo's 3D robot has the planar physical maneuver's outcome, and its t_r (the first 180
deg of roll) within 3 ms, on the paper's uniform surfaces, a strong motor, ±20 deg slopes and two pivots.

The planar runs are the core's own (``flight: physical``, ``until: rest``); the 3D ones MuJoCo's, with soft
contacts (:class:`tailright.threed.mjcf.ContactSettings`). Measured (this machine): |Δt_r| at most 2.0 ms over
these ten cases. The outcomes agree on nine; polystyrene is left out of the outcome test, not of the t_r one:
it is borderline in both models (the planar robot reaches 248.1 deg, a few degrees short of rolling over, and
falls back onto its legs; the 3D one rolls over or not as the contact settings change, docs/guide/3d.md).
"""

from __future__ import annotations

from typing import Any

import pytest

from tailright.physics.api import simulate_righting
from tailright.physics.options import SimulationOptions
from tailright.profiles.load import load_robot, load_surface
from tailright.profiles.variants import with_parameters
from tailright.threed.simulate import simulate_3d

CASES = {
    "wood": ("wood", {}),
    "polystyrene": ("polystyrene", {}),
    "tile": ("tile", {}),
    "low-pile-carpet": ("low-pile-carpet", {}),
    "high-pile-carpet": ("high-pile-carpet", {}),
    "uphill-20deg": ("wood", {"surface.slope": 0.349}),
    "downhill-20deg": ("wood", {"surface.slope": -0.349}),
    "strong-motor": ("wood", {"motor.stall_torque": 0.059}),
    "pivot-up-1cm": ("wood", {"tail.pivot_y": 0.01}),
    "pivot-side-1cm": ("wood", {"tail.pivot_x": 0.01}),
}
BORDERLINE = {"polystyrene"}
"""Cases whose outcome is decided by a few degrees in both models (see the module docstring)."""
TOLERANCE_MS = 3.0


def _both(case: str) -> tuple[Any, Any]:
    surface, values = CASES[case]
    robot, ground = with_parameters(load_robot("velociroach"), load_surface(surface), values)
    planar = simulate_righting(robot, ground, SimulationOptions(flight="physical", until="rest"))
    return planar, simulate_3d(robot, ground)


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(CASES))
def test_planar_and_3d_first_180_deg_within_3_ms(case: str) -> None:
    planar, three = _both(case)
    assert planar.first_180_time is not None and three.righting_time is not None
    assert abs(three.righting_time - planar.first_180_time) * 1e3 <= TOLERANCE_MS


@pytest.mark.slow
@pytest.mark.parametrize("case", sorted(set(CASES) - BORDERLINE))
def test_planar_and_3d_have_the_same_outcome(case: str) -> None:
    planar, three = _both(case)
    assert three.outcome == planar.outcome
    if planar.outcome == "not_righted":
        assert three.reason == planar.reason
