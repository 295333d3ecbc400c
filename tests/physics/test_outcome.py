"""Basins, balance angles and barriers, checked against the rotated geometry found numerically."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import brentq

from tailright.physics.outcome import (
    FELL_BACK,
    OVER_ROTATED,
    RIGHTED,
    UNDECIDED,
    balance_angle,
    barrier_energy,
    decide,
    locked_com_offset,
)

# Table I
BODY_MASS, TAIL_MASS, TAIL_COM, MAJOR, OFFSET = 0.0767, 0.0008, 0.015, 0.055, 0.0


def _rotate(angle: float, point: tuple[float, float]) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([c * point[0] - s * point[1], s * point[0] + c * point[1]])


def _numeric_balance(com, edge, slope, lo, hi) -> float:
    """The angle where the edge-to-C.o.M. vector is parallel to -g: its component across -g vanishes."""
    up = np.array([-math.sin(slope), math.cos(slope)])
    across = np.array([up[1], -up[0]])

    def crossing(angle: float) -> float:
        d = _rotate(angle, com) - _rotate(angle, edge)
        return float(d @ across)

    return brentq(crossing, lo, hi, xtol=1e-14)


def test_paper_robot_balances_near_90_and_270_degrees_on_level_ground():
    # the tail starts at -asin((r_h + h_c) / l_t) relative to the body and locks 180 deg clockwise of that
    lock_angle = -math.asin(0.035 / 0.09) - math.pi
    com = locked_com_offset(BODY_MASS, TAIL_MASS, 0.0, 0.0, TAIL_COM, lock_angle)
    near = balance_angle(com[0], com[1], -MAJOR, -OFFSET, 0.0, math.pi / 2)
    far = balance_angle(com[0], com[1], MAJOR, -OFFSET, 0.0, 1.5 * math.pi)
    assert near == pytest.approx(_numeric_balance(com, (-MAJOR, -OFFSET), 0.0, math.pi / 4, 3 * math.pi / 4), abs=1e-12)
    assert far == pytest.approx(
        _numeric_balance(com, (MAJOR, -OFFSET), 0.0, 5 * math.pi / 4, 7 * math.pi / 4), abs=1e-12
    )
    # the 0.8 g tail, 1.5 cm out, moves the balance by well under a degree
    assert abs(math.degrees(near) - 90.0) < 1.0
    assert abs(math.degrees(far) - 270.0) < 1.0
    assert near != pytest.approx(math.pi / 2, abs=1e-6), "the locked tail's mass must shift the balance"


@settings(max_examples=200, deadline=None)
@given(
    slope=st.floats(-0.4, 0.4),
    lock=st.floats(-math.pi, math.pi),
    pivot_x=st.floats(-0.02, 0.02),
    pivot_y=st.floats(-0.02, 0.02),
    tail_mass=st.floats(0.0, 0.03),
)
def test_balance_angle_matches_the_rotated_geometry(slope, lock, pivot_x, pivot_y, tail_mass):
    com = locked_com_offset(BODY_MASS, tail_mass, pivot_x, pivot_y, TAIL_COM, lock)
    for edge, reference in (((-MAJOR, -OFFSET), math.pi / 2), ((MAJOR, -OFFSET), 1.5 * math.pi)):
        angle = balance_angle(com[0], com[1], edge[0], edge[1], slope, reference)
        up = np.array([-math.sin(slope), math.cos(slope)])
        d = _rotate(angle, com) - _rotate(angle, edge)
        # directly above: parallel to -g and pointing up it
        assert d @ up == pytest.approx(float(np.hypot(*d)), rel=1e-12)
        assert reference - math.pi < angle <= reference + math.pi


def test_uphill_slope_moves_the_near_balance_later():
    com = (0.0, 0.0)
    level = balance_angle(*com, -MAJOR, -OFFSET, 0.0, math.pi / 2)
    uphill = balance_angle(*com, -MAJOR, -OFFSET, math.radians(10), math.pi / 2)
    assert math.degrees(uphill - level) == pytest.approx(10.0)


def test_level_barrier_is_the_rotated_com_height_with_the_edge_on_the_ground():
    com = locked_com_offset(BODY_MASS, TAIL_MASS, 0.01, -0.005, TAIL_COM, 0.7)
    edge = (-MAJOR, -OFFSET)
    angle = balance_angle(com[0], com[1], edge[0], edge[1], 0.0, math.pi / 2)
    # put the edge on the ground at x = 0.3 and read the C.o.M. height off the rotated body
    height = (_rotate(angle, com) - _rotate(angle, edge))[1]
    mass = BODY_MASS + TAIL_MASS
    expected = mass * 9.81 * height
    assert barrier_energy(mass, 9.81, com[0], com[1], edge[0], edge[1], 0.0) == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize(
    ("energy", "angle", "max_angle", "expected"),
    [
        (2.0, math.pi, math.pi, UNDECIDED),  # above a barrier: anything can still happen
        (0.5, math.pi, math.pi, RIGHTED),
        (0.5, 0.3, 1.2, FELL_BACK),  # never got past the near balance
        (0.5, 5.0, 5.0, OVER_ROTATED),  # went past the far balance (~270 deg)
        (0.5, 0.3 + 2 * math.pi, 7.0, OVER_ROTATED),
    ],
)
def test_decision_rule(energy, angle, max_angle, expected):
    near, far = math.pi / 2, 1.5 * math.pi
    assert decide(energy, 1.0, 1.5, angle, near, far, max_angle) == expected
