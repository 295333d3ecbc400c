"""What every command that runs a terrestrial maneuver shares: the flight rule's choices (``--flight``),
the check that the reflex controller gets the physical flight, and ``--initial-slip``.

``simulate``, ``compare``, ``motor-size``, ``plot trajectory`` and ``animate`` import these from here
(none of them from another command's module).
"""

from __future__ import annotations

from enum import StrEnum


class Flight(StrEnum):
    """Flight models after the shell leaves the ground."""

    paper = "paper"
    ballistic = "ballistic"
    physical = "physical"


def check_controller_flight(robot: object, flight: str) -> None:
    """The reflex swings until the robot is upright, which only ``--flight physical`` follows."""
    from tailright.errors import TailrightInputError

    controller = getattr(robot, "controller", None)
    if controller is not None and controller.kind == "reflex" and flight != "physical":
        raise TailrightInputError(
            f"the reflex controller needs --flight physical (it swings until the robot is upright), got {flight}",
            source="--controller",
        )


def parse_initial_slip(text: str) -> float:
    """``--initial-slip`` (``"12.5cm/s"``; a bare ``0`` is accepted) -> m/s."""
    from tailright.cli.common import parse_option_quantity

    if text.strip() in ("0", "0.0"):
        return 0.0
    return parse_option_quantity(text, "velocity", "--initial-slip", unit="cm/s")


__all__ = ["Flight", "check_controller_flight", "parse_initial_slip"]
