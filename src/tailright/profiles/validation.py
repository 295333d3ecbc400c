"""Physical sanity checks of a robot and its surface, shared by the loader, ``--set`` and sweeps; each
failure is a :class:`~tailright.errors.ProfileError` naming the parameter path."""

from __future__ import annotations

import math

from tailright.errors import ProfileError
from tailright.profiles.parameters import display_value
from tailright.profiles.schema import CONTROLLER_KINDS, Robot, Surface


def validate(robot: Robot, surface: Surface | None = None, *, source: str | None = None) -> None:
    """Physical sanity checks shared by the loader and by overrides.

    Raises :class:`ProfileError` naming the parameter path.
    """
    positive = {
        "body.mass": robot.body.mass,
        "body.inertia": robot.body.inertia,
        "body.width": robot.body.width,
        "body.height": robot.body.height,
        "shell.major_radius": robot.shell.major_radius,
        "shell.minor_radius": robot.shell.minor_radius,
        "tail.mass": robot.tail.mass,
        "tail.inertia": robot.tail.inertia,
        "tail.length": robot.tail.length,
        "motor.stall_torque": robot.motor.stall_torque,
        "motor.no_load_speed": robot.motor.no_load_speed,
        "motor.voltage": robot.motor.voltage,
    }
    for key, value in positive.items():
        if not (math.isfinite(value) and value > 0):
            raise ProfileError(f"expected a positive value, got {display_value(key, value)}", source=source, key=key)
    if not (math.isfinite(robot.shell.offset)):
        raise ProfileError("expected a finite length", source=source, key="shell.offset")
    if not (math.isfinite(robot.tail.com_distance) and robot.tail.com_distance >= 0):
        raise ProfileError(
            f"expected a non-negative length, got {robot.tail.com_distance!r} m", source=source, key="tail.com_distance"
        )
    if robot.shell.minor_radius > robot.shell.major_radius:
        raise ProfileError(
            f"minor_radius ({robot.shell.minor_radius * 100:g} cm) must not exceed "
            f"major_radius ({robot.shell.major_radius * 100:g} cm)",
            source=source,
            key="shell.minor_radius",
        )
    if robot.tail.com_distance > robot.tail.length:
        raise ProfileError(
            f"the tail C.o.M. ({robot.tail.com_distance * 100:g} cm) lies beyond its tip "
            f"(length {robot.tail.length * 100:g} cm)",
            source=source,
            key="tail.com_distance",
        )
    for key, length in (("body.leg_span", robot.body.leg_span), ("body.leg_height", robot.body.leg_height)):
        if length is not None and not (math.isfinite(length) and length > 0):
            raise ProfileError(f"expected a positive length, got {display_value(key, length)}", source=source, key=key)
    _validate_3d(robot, source)
    for key, value in (("tail.pivot_x", robot.tail.pivot_x), ("tail.pivot_y", robot.tail.pivot_y)):
        if not math.isfinite(value):
            raise ProfileError(f"expected a finite length, got {value!r} m", source=source, key=key)
    reach = robot.shell.minor_radius + robot.shell.offset
    pivot_y = robot.tail.pivot_y
    if robot.tail.length <= reach + pivot_y:
        if pivot_y == 0:
            raise ProfileError(
                f"the tail ({robot.tail.length * 100:g} cm) is too short to reach the ground from the inverted "
                f"pose: it must be longer than r_h + h_c = {reach * 100:g} cm",
                source=source,
                key="tail.length",
            )
        # name the key that put the ground out of reach: the pivot when the tail reaches from the C.o.M.
        raise ProfileError(
            f"the tail ({robot.tail.length * 100:g} cm) cannot reach the ground from the inverted pose with its "
            f"pivot at pivot_y = {pivot_y * 100:g} cm: it must be longer than r_h + h_c + pivot_y = "
            f"{(reach + pivot_y) * 100:g} cm",
            source=source,
            key="tail.pivot_y" if robot.tail.length > reach else "tail.length",
        )
    validate_drive(robot, source=source)
    if surface is not None:
        validate_surface(surface, source=source)


def validate_surface(surface: Surface, *, source: str | None = None) -> None:
    """The surface's part of :func:`validate` (which checks the robot first)."""
    for key, value in (("surface.mu_body", surface.mu_body), ("surface.mu_tail", surface.mu_tail)):
        if not (math.isfinite(value) and value >= 0):
            raise ProfileError(f"expected a non-negative friction coefficient, got {value!r}", source=source, key=key)
    if not (math.isfinite(surface.slope) and abs(surface.slope) < 0.5 * math.pi):
        raise ProfileError(
            f"expected a slope between -90 deg and 90 deg, got {display_value('surface.slope', surface.slope)}",
            source=source,
            key="surface.slope",
        )
    validate_terrain(surface.roughness, surface.roughness_length, surface.terrain_seed, source=source)


def _validate_3d(robot: Robot, source: str | None) -> None:
    """The 3D model's geometry keys (the planar model ignores them)."""
    for key, value in (
        ("shell.length", robot.shell.length),
        ("body.leg_base", robot.body.leg_base),
        ("body.inertia_xx", robot.body.inertia_xx),
        ("body.inertia_yy", robot.body.inertia_yy),
    ):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ProfileError(f"expected a positive value, got {display_value(key, value)}", source=source, key=key)
    if not (math.isfinite(robot.shell.end_radius) and robot.shell.end_radius >= 0):
        raise ProfileError(
            f"expected a non-negative length, got {display_value('shell.end_radius', robot.shell.end_radius)}",
            source=source,
            key="shell.end_radius",
        )
    if robot.shell.length is not None and 2 * robot.shell.end_radius >= robot.shell.length:
        raise ProfileError(
            f"two rounded ends of {display_value('shell.end_radius', robot.shell.end_radius)} do not fit in a shell "
            f"{display_value('shell.length', robot.shell.length)} long",
            source=source,
            key="shell.end_radius",
        )
    if not (math.isfinite(robot.tail.shaft_tilt) and abs(robot.tail.shaft_tilt) < math.pi / 2):
        raise ProfileError(
            f"expected a tilt below 90 deg, got {display_value('tail.shaft_tilt', robot.tail.shaft_tilt)}",
            source=source,
            key="tail.shaft_tilt",
        )


def validate_terrain(
    roughness: float,
    roughness_length: float,
    terrain_seed: float,
    *,
    source: str | None = None,
    prefix: str = "surface.",
) -> None:
    """The rough ground's figures: a non-negative roughness, a positive correlation length when rough, a
    whole non-negative seed (keys ``prefix`` + the field: parameter paths, or a profile file's keys)."""
    if not (math.isfinite(roughness) and roughness >= 0):
        raise ProfileError(
            f"expected a non-negative roughness, got {display_value('surface.roughness', roughness)}",
            source=source,
            key=prefix + "roughness",
        )
    if roughness > 0 and not (math.isfinite(roughness_length) and roughness_length > 0):
        raise ProfileError(
            "expected a positive roughness_length on rough ground (roughness > 0), got "
            f"{display_value('surface.roughness_length', roughness_length)}",
            source=source,
            key=prefix + "roughness_length",
        )
    if not (math.isfinite(roughness_length) and roughness_length >= 0):
        shown = display_value("surface.roughness_length", roughness_length)
        raise ProfileError(
            f"expected a non-negative roughness_length, got {shown}",
            source=source,
            key=prefix + "roughness_length",
        )
    if not (
        math.isfinite(terrain_seed)
        and terrain_seed >= 0
        and terrain_seed == int(terrain_seed)
        and terrain_seed < 2.0**63
    ):
        raise ProfileError(
            f"expected a whole non-negative terrain seed, got {terrain_seed!r}",
            source=source,
            key=prefix + "terrain_seed",
        )


_PID_FIELDS = ("kp", "ki", "kd", "tolerance")
_REFLEX_FIELDS = ("period", "amplitude", "centre")


def validate_drive(robot: Robot, *, source: str | None = None) -> None:
    """Checks of the motor's electrical figures, the controller and the battery; keys as parameter paths."""
    motor = robot.motor
    for key, value in (
        ("motor.stall_current", motor.stall_current),
        ("motor.assumed_stall_current", motor.assumed_stall_current),
    ):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ProfileError(f"expected a positive current, got {value!r} A", source=source, key=key)
    if motor.gearbox_efficiency is not None and not 0 < motor.gearbox_efficiency <= 1:
        raise ProfileError(
            f"expected an efficiency in (0, 1], got {motor.gearbox_efficiency!r}",
            source=source,
            key="motor.gearbox_efficiency",
        )
    controller = robot.controller
    if controller is not None:
        if controller.kind not in CONTROLLER_KINDS:
            raise ProfileError(
                f"unknown controller kind {controller.kind!r}; kinds: {', '.join(CONTROLLER_KINDS)}",
                source=source,
                key="controller.kind",
            )
        needed = _PID_FIELDS + (_REFLEX_FIELDS if controller.kind == "reflex" else ())
        unused = [f for f in (*_PID_FIELDS, *_REFLEX_FIELDS) if f not in needed or not controller.closed_loop]
        for name in unused:
            if getattr(controller, name) is not None:
                raise ProfileError(
                    f"the {controller.kind} controller does not use {name}", source=source, key=f"controller.{name}"
                )
        if controller.closed_loop:
            for name in needed:
                value = getattr(controller, name)
                strict = name in ("kp", "tolerance", "period", "amplitude")
                if name == "centre":
                    ok = value is not None and math.isfinite(value)
                else:
                    ok = value is not None and math.isfinite(value) and (value > 0 if strict else value >= 0)
                if not ok:
                    what = "a finite angle" if name == "centre" else "a positive value" if strict else "a value >= 0"
                    raise ProfileError(
                        f"the {controller.kind} controller needs {what}, got {value!r}",
                        source=source,
                        key=f"controller.{name}",
                    )
        limit = controller.current_limit
        if limit is not None and not (math.isfinite(limit) and limit > 0):
            raise ProfileError(
                f"expected a positive current, got {limit!r} A", source=source, key="controller.current_limit"
            )
    battery = robot.supply
    if battery is not None:
        if battery.voltage is not None and not (math.isfinite(battery.voltage) and battery.voltage > 0):
            raise ProfileError(
                f"expected a positive voltage, got {battery.voltage!r} V", source=source, key="battery.voltage"
            )
        if not (math.isfinite(battery.internal_resistance) and battery.internal_resistance >= 0):
            raise ProfileError(
                f"expected a non-negative resistance, got {battery.internal_resistance!r} ohm",
                source=source,
                key="battery.internal_resistance",
            )
        if battery.capacity is not None and not (math.isfinite(battery.capacity) and battery.capacity > 0):
            raise ProfileError(
                f"expected a positive charge, got {battery.capacity!r} C", source=source, key="battery.capacity"
            )


__all__ = ["validate", "validate_drive", "validate_surface", "validate_terrain"]
