"""The quasi-static model of a sweep: the tail torque required for righting (section II.C, Fig. 4), and on
request the slope limits."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from tailright.profiles.schema import Robot, Surface
from tailright.sweep.models.model import Model, OptionSpec, Row, finite_or_none

_QUASI_STATIC_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("feasible", "bool"),
    ("reason", "string"),
    ("required_torque_mNm", "float64"),
    ("peak_angle_deg", "float64"),
    ("critical_angle_deg", "float64"),
    ("shell_in_cone", "bool"),
    ("cone_exit_angle_deg", "float64"),
    ("tail_reaches", "bool"),
    ("reach_angle_deg", "float64"),
)

_QUASI_STATIC_SLOPE_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("start_angle_deg", "float64"),
    ("rolls_by_itself", "bool"),
    ("body_normal_min", "float64"),
    ("tail_normal_min", "float64"),
    ("max_slope_deg", "float64"),
    ("max_slope_limited_by", "string"),
    ("max_slope_in_cone_deg", "float64"),
    ("max_slope_in_cone_limited_by", "string"),
)
"""The slope outputs (option ``slope_limits: true``): where the sweep starts (the resting angle downhill), the
smallest normal forces (x weight), and the slope limits of :func:`tailright.physics.quasistatic.slope_limits`;
tables without the option (the paper's Fig. 4) keep their exact columns."""


def _has_slope_limits(options: Mapping[str, Any]) -> bool:
    return bool(options.get("slope_limits"))


def _deg(value: float | None) -> float | None:
    return None if value is None else math.degrees(value)


def _quasi_static_point_seconds(options: Mapping[str, Any]) -> float:
    """~2,000 evaluations per second at the default 721 angles, proportional to the angle count; the slope
    limits search ~50 slopes more."""
    return 5e-4 * (options.get("num_angles") or 721) / 721 * (50 if _has_slope_limits(options) else 1)


def quasi_static(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """Quasi-static torque requirement (:func:`tailright.physics.quasistatic.quasi_static_torque`) on the
    surface's slope; with ``options["slope_limits"]`` also the slope outputs (:data:`_QUASI_STATIC_SLOPE_OUTPUTS`)."""
    from tailright.physics.quasistatic import quasi_static_torque, slope_limits

    result = quasi_static_torque(robot, surface, num_angles=options["num_angles"])
    row: Row = {
        "feasible": result.feasible,
        "reason": result.reason or None,
        "required_torque_mNm": result.required_torque * 1e3,
        "peak_angle_deg": math.degrees(result.peak_angle),
        "critical_angle_deg": math.degrees(result.critical_angle),
        "shell_in_cone": result.shell_in_cone,
        "cone_exit_angle_deg": _deg(result.cone_exit_angle),
        "tail_reaches": result.tail_reaches,
        "reach_angle_deg": _deg(result.reach_angle),
    }
    if _has_slope_limits(options):
        limits = slope_limits(robot, surface, num_angles=options["num_angles"])
        row.update(
            start_angle_deg=None if result.rolls_by_itself else math.degrees(result.start_angle),
            rolls_by_itself=result.rolls_by_itself,
            body_normal_min=finite_or_none(result.body_normal_min / robot.weight),
            tail_normal_min=finite_or_none(result.tail_normal_min / robot.weight),
            max_slope_deg=_deg(limits.max_slope),
            max_slope_limited_by=limits.max_slope_limited_by,
            max_slope_in_cone_deg=_deg(limits.max_slope_in_cone),
            max_slope_in_cone_limited_by=limits.max_slope_in_cone_limited_by,
        )
    return row


MODEL = Model(
    name="quasi-static",
    version="quasi-static-1",
    evaluate=quasi_static,
    outputs=_QUASI_STATIC_OUTPUTS,
    options={
        "num_angles": OptionSpec("num_angles", "integer", 721, "body angles sampled before refining", minimum=3),
        "slope_limits": OptionSpec(
            "slope_limits",
            "bool",
            False,
            "add the slope columns: start angle, smallest normal forces, max_slope_deg (the shell may slip) and "
            "max_slope_in_cone_deg (it rolls without slipping); a search over slope, ~50x the work per point",
            hashed_at_default=False,
        ),
    },
    chunk_size=32,
    point_seconds=_quasi_static_point_seconds,
    description="quasi-static tail torque required for righting (section II.C, Fig. 4)",
    conditional=((_has_slope_limits, _QUASI_STATIC_SLOPE_OUTPUTS),),
)
"""The quasi-static model's registry entry."""


__all__ = ["MODEL", "quasi_static"]
