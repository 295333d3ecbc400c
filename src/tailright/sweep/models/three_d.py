"""The 3D model of a sweep (``model: terrestrial-3d``): one maneuver on MuJoCo per point
(:func:`tailright.threed.simulate.simulate_3d`), with the planar model's outcome names and t_r."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from tailright.profiles.schema import Robot, Surface
from tailright.sweep.models.model import Model, OptionSpec, Row

_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("righted", "bool"),
    ("outcome", "string"),
    ("reason", "string"),
    ("righting_time_ms", "float64"),
    ("first_180_ms", "float64"),
    ("decided_time_ms", "float64"),
    ("settle_time_ms", "float64"),
    ("lock_time_ms", "float64"),
    ("max_pitch_deg", "float64"),
    ("max_yaw_deg", "float64"),
    ("lateral_travel_mm", "float64"),
    ("final_body_angle_deg", "float64"),
    ("simulated_time_ms", "float64"),
    ("steps", "int64"),
)


def terrestrial_3d(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """One 3D maneuver: its :meth:`~tailright.threed.simulate.Result3D.to_dict` (without ``model``); what the 3D
    model does not have is an input error of the MJCF builder (:func:`tailright.threed.mjcf.check_supported`)."""
    from tailright.threed.simulate import simulate_3d

    result = simulate_3d(robot, surface, swing_angle=float(options["swing_angle"]), max_time=float(options["max_time"]))
    row = result.to_dict()
    row.pop("model")
    return row


def _point_seconds(options: Mapping[str, Any]) -> float:
    """About 0.3-0.5 s of one core per maneuver (20 µs steps)."""
    return 0.4


MODEL = Model(
    name="terrestrial-3d",
    version="terrestrial-3d-1",
    evaluate=terrestrial_3d,
    outputs=_OUTPUTS,
    options={
        "swing_angle": OptionSpec(
            "swing_angle",
            "quantity",
            math.pi,
            "tail swing relative to the body before it locks",
            dimension="angle",
            unit="deg",
            factor=180.0 / math.pi,
        ),
        "max_time": OptionSpec(
            "max_time", "quantity", 3.0, "give up after this long", dimension="time", unit="s", strict=True
        ),
    },
    chunk_size=4,
    point_seconds=_point_seconds,
    description="the robot in 3D on MuJoCo: the physical maneuver with pitch and yaw (the 3d extra)",
)
"""The 3D model's registry entry."""


__all__ = ["MODEL", "terrestrial_3d"]
