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
    PROPPED,
    RIGHTED,
    UNDECIDED,
    balance_angle,
    barrier_energy,
    basins_certain,
    decide,
    locked_com_offset,
    rest_verdict,
    turns_of,
    upright_turn,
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
    ("energy", "angle", "expected"),
    [
        (2.0, math.pi, UNDECIDED),  # above a barrier: anything can still happen
        (0.5, math.pi, RIGHTED),
        (0.5, 0.3, FELL_BACK),  # never got past the near balance
        (0.5, -2 * math.pi + 0.3, FELL_BACK),  # fell back a whole turn: still behind the far balance
        (0.5, 5.0, OVER_ROTATED),  # past the far balance (~270 deg)
        (0.5, 0.3 + 2 * math.pi, OVER_ROTATED),
        (0.5, 3 * math.pi, RIGHTED),  # one more turn, onto its legs again: upright basins repeat
        (0.5, -math.pi, RIGHTED),  # a full turn backwards onto its legs
    ],
)
def test_decision_rule_with_basins_repeating_every_turn(energy, angle, expected):
    near, far = math.pi / 2, 1.5 * math.pi
    assert decide(energy, 1.0, 1.5, angle, near, far) == expected


@pytest.mark.parametrize(
    ("angle", "upright", "turn"),
    [(math.pi, True, 0), (3 * math.pi, True, 1), (-math.pi, True, -1), (0.0, False, -1), (2 * math.pi, False, 0)],
)
def test_upright_turn_counts_the_basin(angle, upright, turn):
    assert upright_turn(angle, math.pi / 2 - 0.01, 1.5 * math.pi + 0.01) == (upright, turn)


@pytest.mark.parametrize(
    ("shell", "on_arc", "legs", "angle", "expected"),
    [
        (False, False, True, math.pi, RIGHTED),  # on its legs
        (False, False, True, 3 * math.pi, RIGHTED),  # on its legs after another turn
        (True, True, False, 0.1, FELL_BACK),  # on its back where it started
        (True, True, True, 2 * math.pi, OVER_ROTATED),  # on its back (a leg touching too) after a turn
        (True, False, False, 2.0, PROPPED),  # a shell edge and the tail tip
        (True, False, True, 1.6, PROPPED),  # on its side: an edge and a leg
        (False, False, False, 2.0, PROPPED),  # on the tail tip alone with nothing else: not upright
    ],
)
def test_rest_verdict_is_what_carries_the_weight(shell, on_arc, legs, angle, expected):
    assert rest_verdict(shell, on_arc, legs, angle, 1.5 * math.pi) == expected


@pytest.mark.parametrize(
    ("verdict", "angle", "turns"),
    [
        (RIGHTED, math.pi, 0),
        (RIGHTED, math.radians(542.9), 1),
        (RIGHTED, -math.pi, -1),
        (OVER_ROTATED, 2 * math.pi + 0.2, 1),
        (FELL_BACK, 0.1, 0),
        (PROPPED, math.radians(118.9), 0),
    ],
)
def test_turns_of_a_final_orientation(verdict, angle, turns):
    assert turns_of(verdict, angle) == turns


def _certainty(leg_height: float, tail_tip: tuple[float, float], com=(0.0, 0.0)) -> tuple[bool, bool]:
    points = np.array([[-MAJOR, -OFFSET], [MAJOR, -OFFSET], [-0.0375, leg_height], [0.0375, leg_height], tail_tip])
    near = balance_angle(com[0], com[1], -MAJOR, -OFFSET, 0.0, math.pi / 2)
    far = balance_angle(com[0], com[1], MAJOR, -OFFSET, 0.0, 1.5 * math.pi)
    return basins_certain(points, 2, com[0], com[1], MAJOR, 0.035, OFFSET, near, far)


def test_paper_robot_can_only_rest_upright_on_its_legs_or_inverted_on_its_shell():
    # Table I: legs at (+-3.75, 2.25) cm, edges at (+-5.5, 0) cm; the locked 9 cm tail points along -x,
    # inside the hull of legs and shell (its tip at the legs' height would be; here it lies on the shell)
    assert _certainty(0.0225, (-0.09 * math.cos(0.4), 0.09 * math.sin(0.4) - 0.035)) == (True, True)


def test_tall_legs_make_the_side_a_resting_face():
    # from the edge (-5.5, 0) to a leg tip 4 cm up, the C.o.M.'s foot falls between them: a robot in the
    # upright basin may come to rest on its side, so an early 'righted' is not certain
    foot = (5.5 * 1.75) / (1.75**2 + 4.0**2)
    assert 0.0 < foot < 1.0
    upright, inverted = _certainty(0.04, (-0.02, 0.0))
    assert not upright
    assert inverted


def test_a_heavy_tail_far_out_props_the_inverted_robot():
    # a heavy locked tail pulls the C.o.M. to (-3, -3) cm and its tip lies at (-12, -12) cm: the near edge and
    # the tail tip form a resting face (the C.o.M.'s foot between them) whose rest orientation lies in the
    # inverted basin, so an early 'fell_back' is not certain there -- the robot may rest propped instead
    upright, inverted = _certainty(0.0225, (-0.12, -0.12), com=(-0.03, -0.03))
    assert upright
    assert not inverted
