"""Checks of the robots an optimisation spec's designs can be, made before the first trial: a sweep
makes them per point, an optimiser wants every error up front.

The motors a gear-ratio variable re-gears have a gear ratio, the motors of a mass objective a mass, and
the tail drive fits every design: each controller and battery a design can have (:func:`drive_robots`)
is the part its ``controller.*`` / ``battery.*`` variables set and gets the flight rule it needs.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from tailright.errors import TailrightInputError
from tailright.optimize.variables import Variable
from tailright.sweep.spec import SweepSpec

DRIVE_PARTS: tuple[str, ...] = ("controller", "battery")
"""Top-level keys naming the tail drive's parts (as ``set: {controller: swing}`` does)."""


def check_gear_ratios(sweep: SweepSpec, variables: Sequence[Variable], source: str) -> None:
    """A ``motor.gear_ratio`` variable re-gears every motor a design can have, so each needs a gear ratio:
    a check a sweep makes per point but an optimiser wants before the first trial."""
    gear = next((v for v in variables if v.path == "motor.gear_ratio"), None)
    if gear is None:
        return
    motors = sweep.components.get("motor") or {"": sweep.robot.motor}
    for name, motor in motors.items():
        if motor.gear_ratio is None:
            key = "variables.motor.choice" if name else "robot"
            raise TailrightInputError(
                f"motor {motor.name!r} has no gear_ratio, so variables.motor.gear_ratio cannot re-gear it",
                source=source,
                key=key,
            )


def drive_robots(sweep: SweepSpec) -> list[tuple[str, Any]]:
    """``(label, robot)`` for every controller and battery a design can have: the spec's robot (with
    its ``set:`` parts) with each choice of a ``controller`` / ``battery`` variable swapped in."""
    from tailright.profiles.variants import with_component

    robots: list[tuple[list[str], Any]] = [([], sweep.robot)]
    for part in DRIVE_PARTS:
        choices = sweep.components.get(part)
        if choices:
            robots = [
                ([*label, f"{part} {name}"], with_component(robot, part, profile))
                for label, robot in robots
                for name, profile in choices.items()
            ]
    return [(f"with {', '.join(label)}: " if label else "", robot) for label, robot in robots]


def check_drive(
    sweep: SweepSpec,
    variables: Sequence[Variable],
    robots: Sequence[tuple[str, Any]],
    flight: str,
    source: str,
    controller_key: str,
) -> None:
    """Checks of the tail drive that every trial would otherwise fail on. The reflex needs the physical
    maneuver (:func:`tailright.physics.options.check_parameters`). A ``controller.*`` / ``battery.*``
    variable needs the part it sets on every design, and must be a value that part uses: the open-loop
    controller has no gains (a gain variable would change nothing), only the reflex has a period.
    Checked by setting the range's ends on each robot as a design would."""
    from tailright.errors import ProfileError
    from tailright.profiles.validation import validate
    from tailright.profiles.variants import with_parameters

    for label, robot in robots:
        if robot.controller is not None and robot.controller.kind == "reflex" and flight != "physical":
            raise TailrightInputError(
                f"{label}the reflex controller needs flight: physical (it swings until the robot is upright)",
                source=source,
                key=controller_key,
            )
    for variable in variables:
        part = variable.path.split(".", 1)[0]
        if part not in DRIVE_PARTS or variable.axis.kind != "parameter":
            continue
        key = f"variables.{variable.path}"
        values = variable.choices if variable.is_choice else (variable.low, variable.high)
        for label, robot in robots:
            if (robot.controller if part == "controller" else robot.supply) is None:
                example = "controller: swing" if part == "controller" else "battery: lipo-1s-300mah"
                what = "no controller" if part == "controller" else "no battery (the ideal source)"
                raise TailrightInputError(
                    f"{label}the robot has {what} for {variable.path} to set: name one ({example})",
                    source=source,
                    key=key,
                )
            for value in values:
                try:
                    validate(with_parameters(robot, sweep.surface, {variable.path: float(value)}, check=False)[0])
                except ProfileError as exc:
                    useless = " (a variable it does not use changes nothing)" if "does not use" in exc.message else ""
                    raise TailrightInputError(f"{label}{exc.message}{useless}", source=source, key=key) from None


def check_motor_masses(sweep: SweepSpec, variables: Sequence[Variable], source: str) -> None:
    """Every motor a design can have has a mass (an objective or constraint on the added mass needs it)."""
    motors = sweep.components.get("motor") or {"": sweep.robot.motor}
    for name, motor in motors.items():
        if motor.mass is None:
            raise TailrightInputError(
                f"motor {motor.name!r} has no mass, so added_mass_g cannot be computed",
                source=source,
                key="variables.motor.choice" if name else "robot",
            )


__all__ = [
    "DRIVE_PARTS",
    "check_drive",
    "check_gear_ratios",
    "check_motor_masses",
    "drive_robots",
]
