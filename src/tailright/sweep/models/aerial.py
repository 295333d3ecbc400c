"""The aerial model of a sweep: righting in flight with an inertial tail end mass (Fig. 6a), a closed form."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from tailright.errors import TailrightInputError
from tailright.profiles.schema import Robot, Surface
from tailright.sweep.models.model import Model, OptionSpec, Row, finite_or_none

_AERIAL_OUTPUTS: tuple[tuple[str, str], ...] = (
    ("righted", "bool"),
    ("righting_time_ms", "float64"),
    ("reason", "string"),
    ("tail_revolutions", "float64"),
    ("needs_multiple_revolutions", "bool"),
    ("end_mass_g", "float64"),
    ("end_mass_fraction", "float64"),
    ("tail_inertia_gcm2", "float64"),
    ("time_constant_ms", "float64"),
)


def _aerial_point_seconds(options: Mapping[str, Any]) -> float:
    """A closed form: ~60,000 points per second in a sweep."""
    return 2e-5


def aerial(robot: Robot, surface: Surface, options: Mapping[str, Any]) -> Row:
    """Aerial righting with an inertial end mass (:func:`tailright.physics.aerial.aerial_righting`).

    The end mass is ``options["end_mass"]`` (kg) or ``options["end_mass_fraction"]`` of the
    robot's total mass (:func:`tailright.physics.aerial.robot_mass`); ``surface`` is unused.
    """
    from tailright.physics.aerial import aerial_righting, end_mass_fraction, end_mass_from_fraction

    if options.get("end_mass") is not None:
        end_mass = float(options["end_mass"])
    elif options.get("end_mass_fraction") is not None:
        end_mass = end_mass_from_fraction(robot, float(options["end_mass_fraction"]))
    else:
        raise TailrightInputError(
            "the aerial model needs a tail end mass: set options.end_mass or options.end_mass_fraction, "
            "or sweep aerial.end_mass / aerial.end_mass_fraction",
            key="options",
        )
    result = aerial_righting(robot, end_mass, include_tail_rod=bool(options["include_tail_rod"]))
    return {
        "righted": result.righted,
        "righting_time_ms": finite_or_none(result.righting_time * 1e3),
        "reason": result.reason or None,
        "tail_revolutions": finite_or_none(result.tail_revolutions),
        "needs_multiple_revolutions": result.needs_multiple_revolutions,
        "end_mass_g": end_mass * 1e3,
        "end_mass_fraction": end_mass_fraction(robot, end_mass),
        "tail_inertia_gcm2": result.tail_inertia * 1e7,
        "time_constant_ms": result.time_constant * 1e3,
    }


MODEL = Model(
    name="aerial",
    version="aerial-1",
    evaluate=aerial,
    outputs=_AERIAL_OUTPUTS,
    options={
        "end_mass": OptionSpec(
            "end_mass",
            "quantity",
            None,
            "tail end mass",
            dimension="mass",
            unit="g",
            factor=1e3,
            excludes=("end_mass_fraction",),
        ),
        "end_mass_fraction": OptionSpec(
            "end_mass_fraction",
            "number",
            None,
            "tail end mass as a fraction of the robot's total mass",
            excludes=("end_mass",),
        ),
        "include_tail_rod": OptionSpec(
            "include_tail_rod", "bool", False, "lump the Table I tail rod with the end mass"
        ),
    },
    chunk_size=256,
    point_seconds=_aerial_point_seconds,
    description="aerial righting with an inertial tail end mass (Fig. 6a)",
    option_paths={"aerial.end_mass": "end_mass", "aerial.end_mass_fraction": "end_mass_fraction"},
)
"""The aerial model's registry entry."""


__all__ = ["MODEL", "aerial"]
