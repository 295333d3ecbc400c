"""Parameter paths: the names ``--set`` and sweep specs give a profile's values (``tail.length``,
``motor.stall_torque``), with their dimensions, display units and table columns, and reading the value
at a path."""

from __future__ import annotations

import math
from typing import Any

from tailright.errors import ProfileError
from tailright.profiles.schema import Robot, Surface
from tailright.units import convert

# Parameter paths (used by --set and by sweep specs; keep these names stable).
# path -> (dimension understood by tailright.units, display unit for tables/CLI)
# dimension None means a plain dimensionless number.
PARAMETER_PATHS: dict[str, tuple[str | None, str | None]] = {
    "body.mass": ("mass", "g"),
    "body.inertia": ("inertia", "g*cm^2"),
    "body.width": ("length", "cm"),
    "body.height": ("length", "cm"),
    "body.leg_span": ("length", "cm"),
    "body.leg_height": ("length", "cm"),
    "body.inertia_xx": ("inertia", "g*cm^2"),
    "body.inertia_yy": ("inertia", "g*cm^2"),
    "body.leg_base": ("length", "cm"),
    "shell.major_radius": ("length", "cm"),
    "shell.minor_radius": ("length", "cm"),
    "shell.offset": ("length", "cm"),
    "shell.length": ("length", "cm"),
    "shell.end_radius": ("length", "cm"),
    "tail.mass": ("mass", "g"),
    "tail.inertia": ("inertia", "g*cm^2"),
    "tail.length": ("length", "cm"),
    "tail.com_distance": ("length", "cm"),
    "tail.pivot_x": ("length", "cm"),
    "tail.pivot_y": ("length", "cm"),
    "tail.mount_x": ("length", "cm"),
    "tail.shaft_tilt": ("angle", "deg"),
    "motor.stall_torque": ("torque", "mN*m"),
    "motor.no_load_speed": ("angular_velocity", "rad/s"),
    "motor.voltage": ("voltage", "V"),
    "motor.gear_ratio": (None, None),
    "motor.gearbox_efficiency": (None, None),
    "motor.stall_current": ("current", "A"),
    "surface.mu_body": (None, None),
    "surface.mu_tail": (None, None),
    "surface.slope": ("angle", "deg"),
    "surface.roughness": ("length", "cm"),
    "surface.roughness_length": ("length", "cm"),
    "surface.terrain_seed": (None, None),
    "battery.voltage": ("voltage", "V"),
    "battery.internal_resistance": ("resistance", "ohm"),
    "battery.capacity": ("charge", "mA*h"),
    "controller.kp": ("proportional_gain", "V/rad"),
    "controller.ki": ("integral_gain", "V/rad/s"),
    "controller.kd": ("derivative_gain", "V*s/rad"),
    "controller.tolerance": ("angle", "deg"),
    "controller.period": ("time", "s"),
    "controller.amplitude": ("angle", "deg"),
    "controller.centre": ("angle", "deg"),
    "controller.current_limit": ("current", "A"),
}

# Column-name suffix for each display unit (``tail_length_cm``, ``stall_torque_mNm``).
UNIT_SUFFIX: dict[str, str] = {
    "g": "g",
    "g*cm^2": "gcm2",
    "cm": "cm",
    "mN*m": "mNm",
    "rad/s": "rad_s",
    "V": "V",
    "deg": "deg",
    "A": "A",
    "ohm": "ohm",
    "mA*h": "mAh",
    "V/rad": "V_rad",
    "V/rad/s": "V_rad_s",
    "V*s/rad": "Vs_rad",
    "ms": "ms",
    "s": "s",
}


def display_value(path: str, si_value: float) -> str:
    """An SI value at a parameter path in its display unit: ``display_value("tail.length", 0.09) -> "9 cm"``.

    Converted with pint's generated factors (:func:`tailright.units.convert`: every display unit of a path is
    one of :data:`tailright.units.DISPLAY_UNITS`), so an error message builds no unit registry."""
    _, unit = PARAMETER_PATHS.get(path, (None, None))
    if unit is None:
        return f"{si_value:g}"
    return f"{convert(si_value, unit):g} {unit}"


def column_name(path: str) -> str:
    """Table column for a parameter path: ``tail.length`` -> ``tail_length_cm``."""
    _, unit = PARAMETER_PATHS[path]
    group, leaf = path.split(".", 1)
    base = leaf if group in ("surface", "motor") else f"{group}_{leaf}"
    return base if unit is None else f"{base}_{UNIT_SUFFIX[unit]}"


def get_parameter(robot: Robot, surface: Surface, path: str) -> float:
    """Read the SI value at a parameter path (the value in use: ``body.leg_span`` defaults to the width,
    ``battery.*`` reads the battery in use, :attr:`Robot.supply`). An unknown value reads as NaN."""
    group, leaf = split_path(path)
    obj: Any = surface if group == "surface" else robot.supply if group == "battery" else getattr(robot, group)
    value = None if obj is None else getattr(obj, _IN_USE.get(path, leaf))
    return math.nan if value is None else float(value)


_IN_USE: dict[str, str] = {"body.leg_span": "leg_tip_span", "body.leg_height": "leg_tip_height"}
"""Parameter paths whose field may be ``None`` (a default), and the property that gives the value in use."""


def split_path(path: str) -> tuple[str, str]:
    """``"tail.length"`` -> ``("tail", "length")``; an unknown path is an error naming the closest known one."""
    if path not in PARAMETER_PATHS:
        import difflib

        close = difflib.get_close_matches(path, PARAMETER_PATHS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else f"; known: {', '.join(PARAMETER_PATHS)}"
        raise ProfileError(f"unknown parameter path{hint}", key=path)
    group, leaf = path.split(".", 1)
    return group, leaf


__all__ = [
    "PARAMETER_PATHS",
    "UNIT_SUFFIX",
    "column_name",
    "display_value",
    "get_parameter",
    "split_path",
]
