"""The steepest slopes the quasi-static maneuver rights on, and what fails just past them."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

from tailright.physics.quasistatic.torque import (
    quasi_static_torque,
)
from tailright.profiles.schema import Robot, Surface

SLOPE_BRACKET = math.radians(89.0)
"""The slope limits are searched over ``[-89, 89] deg`` (a slope must lie strictly within +-90 deg)."""


SLOPE_SCAN_STEP = math.radians(1.0)
"""Step of the scan from level ground that brackets a slope limit."""


SLOPE_XTOL = 1e-8
"""Bisection tolerance of a slope limit (rad, about 6e-7 deg)."""


SLOPE_FAILURES: tuple[str, ...] = ("tail_reach", "tail_normal", "body_normal", "stall_torque", "shell_cone")
"""What can end the slope range, in the order they are checked: the tail stops reaching the ground, the tail
would have to pull, the shell would lift, the motor's stall torque is exceeded, the shell leaves its cone."""


@dataclass(frozen=True)
class SlopeLimits:
    """The slopes up to which the robot rights quasi-statically with its motor (rad; ``None``: no slope in
    ``[-89, 89] deg`` does).

    * ``max_slope``: the steepest slope, going uphill from level ground, at which the required torque
      stays within the motor's stall torque with the tail reaching the ground and both normal forces
      non-negative. The shell may slip (its force may leave the friction cone), as it does on level wood
      in the paper's own dynamic simulation (Fig. 5). Negative when level ground already fails: then the
      gentlest downhill slope at which it works;
    * ``max_slope_in_cone``: the same, and the shell also stays inside its friction cone over the whole
      sweep (it rolls without slipping); never above ``max_slope``;
    * ``max_slope_limited_by``, ``max_slope_in_cone_limited_by``: what fails just past each limit (one of
      :data:`SLOPE_FAILURES`; ``None`` at the bracket's end).
    """

    max_slope: float | None
    max_slope_limited_by: str | None
    max_slope_in_cone: float | None
    max_slope_in_cone_limited_by: str | None


def slope_limits(robot: Robot, surface: Surface, *, num_angles: int = 721) -> SlopeLimits:
    """The steepest slopes at which quasi-static righting works with the robot's motor (:class:`SlopeLimits`).

    ``surface.slope`` is ignored (the slope is what is searched). At each slope the whole quasi-static
    sweep is run (:func:`quasi_static_torque` with ``num_angles``) and checked for
    :data:`SLOPE_FAILURES`. The search starts on level ground and scans uphill (or downhill, when level
    ground already fails) in steps of :data:`SLOPE_SCAN_STEP` over ``[-89, 89] deg``
    (:data:`SLOPE_BRACKET`) to the first step where the answer changes, then bisects that bracket to
    :data:`SLOPE_XTOL`. A failure window narrower than the scan step could be missed.
    """
    failures: dict[float, str | None] = {}

    def failure(slope: float) -> str | None:
        if slope not in failures:
            failures[slope] = _slope_failure(robot, dataclasses.replace(surface, slope=slope), num_angles)
        return failures[slope]

    def only_slipping_allowed(slope: float) -> str | None:
        found = failure(slope)
        return None if found == "shell_cone" else found

    max_slope, limited_by = _slope_limit(only_slipping_allowed)
    in_cone, in_cone_limited_by = _slope_limit(failure)
    return SlopeLimits(max_slope, limited_by, in_cone, in_cone_limited_by)


def _slope_failure(robot: Robot, surface: Surface, num_angles: int) -> str | None:
    """The first of :data:`SLOPE_FAILURES` that the quasi-static sweep on ``surface`` (its slope) shows."""
    result = quasi_static_torque(robot, surface, num_angles=num_angles)
    slack = 1e-12 * robot.weight
    if not result.tail_reaches:
        return "tail_reach"
    if result.tail_normal_min < -slack:
        return "tail_normal"
    if result.body_normal_min < -slack:
        return "body_normal"
    if result.required_torque > robot.motor.stall_torque:
        return "stall_torque"
    if not result.shell_in_cone:
        return "shell_cone"
    return None


def _slope_limit(failure: Callable[[float], str | None]) -> tuple[float | None, str | None]:
    """The largest slope of the working range next to level ground, and what fails just past it.

    Scan from 0 in :data:`SLOPE_SCAN_STEP` steps (uphill if level ground works, else downhill) to the
    first change, then bisect to :data:`SLOPE_XTOL`, keeping ``works`` and ``fails`` on either side.
    """
    steps = round(SLOPE_BRACKET / SLOPE_SCAN_STEP)
    if failure(0.0) is None:
        works = 0.0
        for k in range(1, steps + 1):
            slope = k * SLOPE_SCAN_STEP
            if failure(slope) is not None:
                return _bisect_limit(failure, works, slope)
            works = slope
        return works, None
    fails = 0.0
    for k in range(1, steps + 1):
        slope = -k * SLOPE_SCAN_STEP
        if failure(slope) is None:
            return _bisect_limit(failure, slope, fails)
        fails = slope
    return None, None


def _bisect_limit(failure: Callable[[float], str | None], works: float, fails: float) -> tuple[float, str | None]:
    """Bisect between a working slope ``works`` and a failing one ``fails`` (``works < fails``) to
    :data:`SLOPE_XTOL`; returns the working end and the failure at the failing end."""
    while fails - works > SLOPE_XTOL:
        middle = 0.5 * (works + fails)
        if failure(middle) is None:
            works = middle
        else:
            fails = middle
    return works, failure(fails)
