"""The one place that knows about units.

A single pint registry parses quantities such as ``"583 g*cm^2"`` into SI floats.
Nothing outside :mod:`tailright.units` and :mod:`tailright.profiles` sees pint;
pint is imported lazily so that ``tailright --help`` stays fast.
"""

from __future__ import annotations

import re
from functools import lru_cache
from typing import Any

from tailright.errors import TailrightInputError

# Dimension name -> (SI unit understood by pint, human-readable dimension).
DIMENSIONS: dict[str, tuple[str, str]] = {
    "mass": ("kg", "mass"),
    "length": ("m", "length"),
    "inertia": ("kg*m^2", "mass*length^2"),
    "torque": ("N*m", "force*length (torque)"),
    "angular_velocity": ("rad/s", "angle/time (angular velocity)"),
    "velocity": ("m/s", "length/time (velocity)"),
    "voltage": ("V", "voltage"),
    "current": ("A", "current"),
    "time": ("s", "time"),
    "angle": ("rad", "angle"),
    "power": ("W", "power"),
    "resistance": ("ohm", "resistance"),
    "charge": ("C", "charge"),
    "proportional_gain": ("V/rad", "voltage/angle (a proportional gain)"),
    "integral_gain": ("V/rad/s", "voltage/(angle*time) (an integral gain)"),
    "derivative_gain": ("V*s/rad", "voltage*time/angle (a derivative gain)"),
}


EXAMPLE_UNITS: dict[str, str] = {
    "mass": "g",
    "length": "cm",
    "inertia": "g*cm^2",
    "torque": "mN*m",
    "angular_velocity": "rad/s",
    "velocity": "cm/s",
    "voltage": "V",
    "current": "A",
    "time": "ms",
    "angle": "deg",
    "power": "W",
    "resistance": "ohm",
    "charge": "mA*h",
    "proportional_gain": "V/rad",
    "integral_gain": "V/rad/s",
    "derivative_gain": "V*s/rad",
}
"""The unit suggested in error messages: the scale of a small robot, not SI (``'12 cm'``, not ``'12 m'``)."""


@lru_cache(maxsize=1)
def registry() -> Any:
    """The shared pint ``UnitRegistry`` (created on first use).

    Pint's parsed unit definitions are cached on disk (``cache_folder=":auto:"``, the
    user cache directory), which cuts the registry's construction from ~0.5 s to ~0.05 s
    on every later start; where the cache cannot be written, the registry is built without it.
    """
    import pint

    try:
        return pint.UnitRegistry(cache_folder=":auto:")
    except Exception:  # an unwritable or corrupt cache must never stop the tool
        return pint.UnitRegistry()


_NUMBER = r"[+-]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][+-]?\d+)?"
_NAME = r"(?:[^\W\d]\w*|°)"
_TERM = rf"{_NAME}(?:\s*(?:\^|\*\*)\s*[+-]?\d+)?"
_UNIT = rf"{_TERM}(?:\s*[*/]\s*{_TERM}|\s+{_TERM})*"
QUANTITY_PATTERN = re.compile(rf"\s*(?P<number>{_NUMBER})\s*(?P<unit>{_UNIT})?\s*")
"""The quantity grammar: exactly one number, then an optional unit expression.

The number is an optional sign, digits with an optional decimal point and an optional
exponent (``12``, ``-0.5``, ``.5``, ``1e-1``). The unit expression is unit names (letters,
then letters, digits or ``_``: ``cm``, ``mN``, ``kgf``, ``rpm``, ``deg``, ``°``) joined by
``*``, ``/`` or a space (``g cm^2`` is ``g*cm^2``), each name with an optional integer power
``^2``, ``**2``, ``^-1``. Nothing else: no second number (``12cm 3``, ``2 * 3 cm``), no
parentheses, no ``=``, no decimal comma (``12,5 cm``). Pint is only given the number (as a
float) and the unit expression separately, so it never evaluates arithmetic on numbers.
"""


def split_quantity(text: str) -> tuple[float, str] | None:
    """``"583 g*cm^2"`` -> ``(583.0, "g*cm^2")``; ``None`` when ``text`` is not one number and a unit.

    The unit is ``""`` for a bare number. See :data:`QUANTITY_PATTERN` for the grammar.
    """
    match = QUANTITY_PATTERN.fullmatch(text)
    if match is None:
        return None
    return float(match["number"]), match["unit"] or ""


def parse_quantity(value: Any, dimension: str, *, source: str | None = None, key: str | None = None) -> float:
    """Parse ``value`` (``"76.7 g"``, ``"735 rpm"``, ``"20mN*m"``) into an SI float.

    ``dimension`` is a key of :data:`DIMENSIONS`. A bare number is refused for
    every dimension except ``angle`` (radians are dimensionless): physical values
    must say their unit. The text must follow :data:`QUANTITY_PATTERN` (one number,
    then a unit expression); anything else, such as ``12,5 cm`` or ``12cm 3``, is an error.
    """
    si_unit, human = DIMENSIONS[dimension]
    example = EXAMPLE_UNITS.get(dimension, si_unit)
    if isinstance(value, bool) or value is None:
        raise TailrightInputError(
            f"expected a {human} with a unit, e.g. '1 {example}', got {value!r}", source=source, key=key
        )
    if isinstance(value, (int, float)):
        raise TailrightInputError(
            f"expected a {human} with a unit, e.g. '{value} {example}', got the bare number {value!r}",
            source=source,
            key=key,
        )
    if not isinstance(value, str):
        raise TailrightInputError(
            f"expected a {human} with a unit, got {type(value).__name__} {value!r}", source=source, key=key
        )
    text = value.strip()
    parts = split_quantity(text)
    if parts is None:
        hint = " (the decimal separator is a point)" if "," in text else ""
        raise TailrightInputError(
            f"expected a number and a unit such as '12.5 {example}'; got {text!r}{hint}", source=source, key=key
        )
    number, unit = parts
    if not unit:
        if dimension == "angle":
            return number
        raise TailrightInputError(
            f"expected a {human} with a unit, e.g. '{text} {example}', got {text!r}", source=source, key=key
        )
    ureg = registry()
    import pint

    try:
        quantity = ureg.Quantity(number, unit)
        pure_numbers = [name for name in re.findall(_NAME, unit) if ureg.get_root_units(name)[1] == ureg.dimensionless]
    except Exception as exc:  # pint raises UndefinedUnitError and a variety of tokenizer errors
        raise TailrightInputError(f"cannot parse {text!r} as a {human}: {exc}", source=source, key=key) from None
    if pure_numbers:  # pint's constants (pi, percent, ppm) are numbers under a name: arithmetic again
        raise TailrightInputError(
            f"expected a number and a unit such as '12.5 {example}'; got {text!r} "
            f"({pure_numbers[0]!r} is a number, not a unit)",
            source=source,
            key=key,
        )
    if quantity.dimensionless and dimension != "angle":
        raise TailrightInputError(
            f"expected a {human} with a unit, e.g. '{number:g} {example}', got {text!r}", source=source, key=key
        )
    try:
        return float(quantity.to(si_unit).magnitude)
    except pint.errors.DimensionalityError:
        raise TailrightInputError(f"expected {human}, got {text!r}", source=source, key=key) from None


def format_quantity(si_value: float, unit: str, digits: int = 4) -> str:
    """Format an SI value in ``unit`` for display, e.g. ``format_quantity(0.0767, 'g') -> '76.7 g'``."""
    magnitude = registry().Quantity(si_value, _si_of(unit)).to(unit).magnitude
    return f"{magnitude:.{digits}g} {unit}"


def convert(si_value: float, unit: str) -> float:
    """Convert an SI value into ``unit`` (``convert(0.0295, 'mN*m') -> 29.5``)."""
    return float(registry().Quantity(si_value, _si_of(unit)).to(unit).magnitude)


def _si_of(unit: str) -> Any:
    ureg = registry()
    return ureg.Quantity(1.0, unit).to_base_units().units
