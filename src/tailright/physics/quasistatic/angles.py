"""The body angles that bound the quasi-static maneuver: where it starts, where gravity takes over
(the critical angle) and where the tail stops reaching the ground."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from scipy.optimize import brentq, minimize_scalar

from tailright.physics.quasistatic.geometry import (
    _com_offset_array,
    _pivot,
    _support,
    _support_array,
    com_offset,
)
from tailright.profiles.schema import Robot

_SCAN_STEP = math.radians(0.25)
"""Grid step used to bracket the critical, resting and reach angles before root finding."""


def start_angle(robot: Robot, slope: float = 0.0) -> float | None:
    """Body angle the quasi-static sweep starts from (rad): 0, or the resting angle downhill.

    0 when gravity holds the inverted robot back (``x_G(0) >= 0``: level ground, uphill). Otherwise
    (downhill) the robot rolls by itself, the tail unloaded, to the first angle where ``x_G`` is
    back to 0; ``None`` when there is none before 180 deg (it rolls onto its legs by itself).
    """
    if com_offset(robot, 0.0, slope) >= 0.0:
        return 0.0
    angle = _first_crossing(
        lambda a: -com_offset(robot, a, slope),
        strict=False,
        vectorised=lambda a: -_com_offset_array(robot, a, slope),
    )
    return None if angle >= math.pi else angle


def critical_angle(robot: Robot, slope: float = 0.0, start: float | None = None) -> float:
    """Critical body angle ``theta_b*``: the first angle past ``start`` past which ``x_G < 0`` (rad).

    Past it the system C.o.M. is on the far side of the shell contact along gravity and gravity tips
    the robot onto its legs. It lies slightly past 90 deg for the paper's robot on level ground
    (shell edge pivot, the tail's weight to the right), and is 0 when the inverted pose is already
    unstable (e.g. a large shell offset ``h_c``, or a steep downhill slope). ``start`` defaults to
    :func:`start_angle`.
    """
    if start is None:
        start = start_angle(robot, slope)
        if start is None:
            return 0.0
    return _first_crossing(
        lambda a: com_offset(robot, a, slope),
        strict=True,
        vectorised=lambda a: _com_offset_array(robot, a, slope),
        start=start,
    )


def reach_angle(robot: Robot) -> float | None:
    """First body angle at which the pivot's height above the ground reaches the tail length, or ``None``.

    Besides the sign changes of the clearance ``l_t - (h + r_p.E2)`` on the scan grid, its local minima
    between grid angles are refined: a shell offset ``h_c > 0`` lifts ``h`` a little above ``r_w`` just
    before 90 deg, so a tail about as long as ``r_w`` can stop reaching over a window narrower than the
    grid step.
    """
    length = robot.tail.length

    def clearance(a: float) -> float:
        return length - (_support(robot, a)[0] + _pivot(robot, a)[1])

    def clearances(a: np.ndarray) -> np.ndarray:
        return length - (_support_array(robot, a)[0] + _pivot(robot, a)[1])

    angle = min(
        _first_crossing(clearance, strict=False, vectorised=clearances), _first_narrow_dip(clearance, clearances)
    )
    return None if angle >= math.pi else angle


def _first_crossing(
    func: Callable[[float], float],
    *,
    strict: bool,
    vectorised: Callable[[np.ndarray], np.ndarray] | None = None,
    start: float = 0.0,
) -> float:
    """First angle in (start, pi] where ``func`` turns negative (``strict``) or non-positive; pi if none.

    The bracketing scan evaluates ``vectorised`` (the same function over an array) on the
    whole grid at once when given; the root inside the bracket is found with ``func``.
    """
    angles = np.arange(start + _SCAN_STEP, math.pi + _SCAN_STEP / 2, _SCAN_STEP)
    previous_angle, previous_value = start, func(start)
    if vectorised is not None:
        values = vectorised(angles)
        crossed_all = values < 0.0 if strict else values <= 0.0
        if not crossed_all.any():
            return math.pi
        first = int(np.argmax(crossed_all))
        if first > 0:
            previous_angle, previous_value = float(angles[first - 1]), float(func(float(angles[first - 1])))
        angles = angles[first:]
    for angle in angles:
        value = func(float(angle))
        crossed = value < 0.0 if strict else value <= 0.0
        if crossed:
            if previous_value < 0.0 or (not strict and previous_value <= 0.0):
                return previous_angle
            if value == 0.0:
                return float(angle)
            return float(brentq(func, previous_angle, float(angle), xtol=1e-14))
        previous_angle, previous_value = float(angle), value
    return math.pi


def _critical_from_below(robot: Robot, slope: float, before: float, critical: float) -> float:
    """The critical angle from below: ``critical`` if ``x_G >= 0`` there, else the last angle before it (within
    1e-14 rad) where ``x_G >= 0`` (the root finder may put it just past the crossing, where the statics of the
    module docstring no longer guarantee pushing contacts); ``before``: the previous sample."""

    def offset(angle: float) -> float:
        return com_offset(robot, angle, slope)

    if offset(critical) >= 0.0 or offset(before) < 0.0:
        return critical
    return _before_crossing(offset, before, critical, strict=True)


def _before_crossing(func: Callable[[float], float], before: float, root: float, *, strict: bool) -> float:
    """``root`` if ``func`` has not crossed there yet, else the uncrossed end of a bisection of ``[before, root]``
    (``func(before)`` not crossed) down to 1e-14 rad or adjacent floats."""

    def crossed(angle: float) -> bool:
        value = func(angle)
        return value < 0.0 if strict else value <= 0.0

    if not crossed(root):
        return root
    lo, hi = before, root
    while hi - lo > 1e-14:
        middle = 0.5 * (lo + hi)
        if middle in (lo, hi):
            break
        if crossed(middle):
            hi = middle
        else:
            lo = middle
    return lo


def _first_narrow_dip(func: Callable[[float], float], vectorised: Callable[[np.ndarray], np.ndarray]) -> float:
    """First angle in (0, pi] where ``func`` turns negative inside a dip the scan grid does not see; pi if none.

    At each interior local minimum of ``func`` on the :func:`_first_crossing` grid that is not negative, the
    minimum is refined between its neighbours; if it is negative there, the crossing before it is located.
    """
    angles = np.arange(_SCAN_STEP, math.pi + _SCAN_STEP / 2, _SCAN_STEP)
    values = vectorised(angles)
    interior = np.flatnonzero((values[1:-1] <= values[:-2]) & (values[1:-1] <= values[2:]) & (values[1:-1] >= 0.0))
    for i in interior + 1:
        lo, hi = float(angles[i - 1]), float(angles[i + 1])
        lowest = minimize_scalar(func, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
        if lowest.fun < 0.0 and func(lo) > 0.0:
            return float(brentq(func, lo, float(lowest.x), xtol=1e-14))
    return math.pi
