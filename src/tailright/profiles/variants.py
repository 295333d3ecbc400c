"""Variants of a robot and its surface: SI values set at parameter paths (:func:`with_parameters`, as
``--set`` and sweep axes do) and a part swapped for another profile (:func:`with_component`)."""

from __future__ import annotations

import dataclasses
from typing import Any

from tailright.errors import ProfileError
from tailright.profiles.parameters import split_path
from tailright.profiles.schema import Battery, Controller, Motor, Robot, Shell, Surface, Tail
from tailright.profiles.validation import validate


def with_parameters(
    robot: Robot, surface: Surface, values: dict[str, float], *, check: bool = True
) -> tuple[Robot, Surface]:
    """Return copies of ``robot`` and ``surface`` with SI ``values`` at parameter paths.

    Applied in the given order. ``motor.voltage`` re-evaluates the motor at that
    supply voltage (:meth:`Motor.at_voltage`), so it scales stall torque and
    no-load speed; setting ``motor.stall_torque`` after it overrides the scaled value.
    ``motor.gear_ratio`` puts the motor behind another gearbox of its line
    (:meth:`Motor.with_gear_ratio`: torque x ratio, speed / ratio). The result is validated
    (:func:`~tailright.profiles.validation.validate`) unless ``check`` is false (a caller that applies
    more changes validates once at the end).
    """
    for group, fields in _runs(values):
        if group == "surface":
            surface = dataclasses.replace(surface, **fields)
        elif group in ("controller", "battery"):
            for leaf, value in fields.items():
                robot = _with_drive_value(robot, group, leaf, value)
        elif group == "motor.voltage":
            robot = dataclasses.replace(robot, motor=robot.motor.at_voltage(fields["voltage"]))
        elif group == "motor.gear_ratio":
            robot = dataclasses.replace(robot, motor=robot.motor.with_gear_ratio(fields["gear_ratio"]))
        else:
            part = dataclasses.replace(getattr(robot, group), **fields)
            if group == "motor":
                part = dataclasses.replace(part, published=tuple(p for p in part.published if p not in fields))
            robot = dataclasses.replace(robot, **{group: part})
    if check:
        validate(robot, surface)
    return robot, surface


def _runs(values: dict[str, float]) -> list[tuple[str, dict[str, Any]]]:
    """``values`` in order, consecutive paths of one part merged: ``(part, {field: value})``, one
    ``dataclasses.replace`` each; ``motor.voltage`` and ``motor.gear_ratio`` (which re-evaluate the
    motor) are parts of their own.

    The values are floats; ``Any`` because a field named at run time goes to ``dataclasses.replace``,
    whose fields of other types (names, tuples) the checker would match them against."""
    runs: list[tuple[str, dict[str, Any]]] = []
    for path, value in values.items():
        group, leaf = split_path(path)
        if path in ("motor.voltage", "motor.gear_ratio"):
            group = path
        if runs and runs[-1][0] == group and group not in ("motor.voltage", "motor.gear_ratio"):
            runs[-1][1][leaf] = float(value)
        else:
            runs.append((group, {leaf: float(value)}))
    return runs


def _with_drive_value(robot: Robot, group: str, leaf: str, value: float) -> Robot:
    """``robot`` with a ``controller.*`` or ``battery.*`` value set (on the battery in use, which then becomes
    the robot's own)."""
    if group == "controller":
        if robot.controller is None:
            raise ProfileError(
                "the robot has no controller to set: choose one first (--controller swing, or --set controller=NAME)",
                key=f"controller.{leaf}",
            )
        change: dict[str, Any] = {leaf: value}  # a field named at run time
        return dataclasses.replace(robot, controller=dataclasses.replace(robot.controller, **change))
    battery = robot.supply
    if battery is None:
        raise ProfileError(
            "the robot runs from the ideal source, which has no battery to set: choose one first "
            "(--battery lipo-1s-300mah, or --set battery=NAME)",
            key=f"battery.{leaf}",
        )
    published = tuple(p for p in battery.published if p != leaf)
    assumed = tuple(p for p in battery.assumed if p != leaf)
    field: dict[str, Any] = {leaf: value}  # a field named at run time
    changed = dataclasses.replace(battery, published=published, assumed=assumed, **field)
    return dataclasses.replace(robot, battery=changed)


COMPONENTS: tuple[str, ...] = ("shell", "tail", "motor", "controller", "battery")
"""The parts of a robot that can be swapped for another profile (``--set motor=pololu-hp-6v-30``,
``--set controller=swing``, ``--set battery=lipo-1s-300mah``)."""


def motor_mass_change(robot: Robot, motor: Motor) -> float | None:
    """How much ``robot``'s body mass changes when ``motor`` replaces its motor (kg), ``None`` if unknown.

    A robot's ``body.mass`` (m_b) includes its own motor, whose mass is that motor profile's
    ``mass``; so a swap adds ``motor.mass - robot.motor.mass``. Unknown when either mass is.
    """
    if robot.motor.mass is None or motor.mass is None:
        return None
    return motor.mass - robot.motor.mass


def with_component(robot: Robot, kind: str, profile: Shell | Tail | Motor | Controller | Battery) -> Robot:
    """``robot`` with its shell, tail or motor (``kind``, one of :data:`COMPONENTS`) replaced by ``profile``.

    * **motor**: the body mass changes by the difference of the motor masses
      (:func:`motor_mass_change`; unchanged when a mass is unknown). The motor sits at the
      tail pivot, which the model places at the body C.o.M., so the body's roll inertia about
      its C.o.M. is unchanged (the motors' own roll inertias, ~2 g cm^2 for a micro gearmotor
      against J_b 583 g cm^2, are neglected). The stock motor gives a change of exactly zero.
    * **tail**: the tail carries its own mass and inertia (m_t, J_t), which replace the old ones.
    * **shell**: the shell's mass is part of ``body.mass`` and is not in the shell profile, so
      the body is unchanged.
    * **controller**, **battery**: the drive (their masses are part of ``body.mass``, like the paper's
      LiPo and board).

    Not validated: call :func:`~tailright.profiles.validation.validate` on the result (a short tail may
    not reach the ground around another shell).
    """
    if kind not in COMPONENTS:
        raise ValueError(f"unknown robot component {kind!r}; components: {', '.join(COMPONENTS)}")
    if kind != "motor":
        part: dict[str, Any] = {kind: profile}  # a part named at run time
        return dataclasses.replace(robot, **part)
    assert isinstance(profile, Motor)
    change = motor_mass_change(robot, profile)
    body = robot.body if not change else dataclasses.replace(robot.body, mass=robot.body.mass + change)
    return dataclasses.replace(robot, body=body, motor=profile)


__all__ = ["COMPONENTS", "motor_mass_change", "with_component", "with_parameters"]
