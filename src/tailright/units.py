"""Quantities with units: text such as ``"583 g*cm^2"`` parsed into SI floats, SI floats converted for display.

The common units convert with pint's own factors (generated below), any other unit through a single pint
registry. This is the only module that imports pint (lazily, so that ``tailright --help`` stays fast); the
unit a value is shown in is its caller's choice (a parameter path's display unit:
:mod:`tailright.profiles.parameters`).

The units of the shipped profiles, specs and table columns (:data:`TABLE_UNITS`,
:data:`DISPLAY_UNITS`) convert with pint's own factors, generated into this file
(``python -m tailright.units`` rewrites the block; ``tests/test_units.py`` fails when it is
stale). pint converts a multiplicative unit as ``value * factor`` with one factor per pair of
units, so ``number * factor`` is pint's result to the bit, and a sweep or a profile written in
those units never imports pint (0.2 s of start-up, half of it the dask import pint makes) nor
builds its registry. Any other unit, and every error, goes through pint as before.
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


TABLE_UNITS: tuple[tuple[str, str], ...] = (
    ("mass", "g"),
    ("mass", "kg"),
    ("mass", "mg"),
    ("length", "m"),
    ("length", "cm"),
    ("length", "mm"),
    ("inertia", "g*cm^2"),
    ("inertia", "kg*m^2"),
    ("torque", "mN*m"),
    ("torque", "N*m"),
    ("torque", "kgf*cm"),
    ("torque", "kgf*mm"),
    ("angular_velocity", "rad/s"),
    ("angular_velocity", "rpm"),
    ("velocity", "m/s"),
    ("velocity", "cm/s"),
    ("voltage", "V"),
    ("current", "A"),
    ("current", "mA"),
    ("time", "s"),
    ("time", "ms"),
    ("angle", "deg"),
    ("angle", "rad"),
    ("power", "W"),
)
"""``(dimension, unit)``: the units :func:`parse_quantity` converts without pint, spelled exactly as
here (``g*cm^2``; ``g cm^2`` goes through pint): the units of ``configs/``, ``sweeps/`` and the README."""

DISPLAY_UNITS: tuple[str, ...] = (
    "g",
    "g*cm^2",
    "cm",
    "mN*m",
    "rad/s",
    "V",
    "deg",
    "cm/s",
    "ms",
    "s",
    "A",
    "ohm",
    "mA*h",
    "V/rad",
    "V/rad/s",
    "V*s/rad",
)
"""The units :func:`convert` and :func:`format_quantity` convert to without pint: the display units of
the parameter paths (:data:`tailright.profiles.parameters.PARAMETER_PATHS`), the model options and the
profile tables."""

# --- BEGIN GENERATED by tailright.units (python -m tailright.units); do not edit
_TO_SI: dict[str, tuple[str, float]] = {
    "g": ("mass", 0.001),
    "kg": ("mass", 1.0),
    "mg": ("mass", 1e-06),
    "m": ("length", 1.0),
    "cm": ("length", 0.01),
    "mm": ("length", 0.001),
    "g*cm^2": ("inertia", 1.0000000000000001e-07),
    "kg*m^2": ("inertia", 1.0),
    "mN*m": ("torque", 0.001),
    "N*m": ("torque", 1.0),
    "kgf*cm": ("torque", 0.0980665),
    "kgf*mm": ("torque", 0.00980665),
    "rad/s": ("angular_velocity", 1.0),
    "rpm": ("angular_velocity", 0.10471975511965977),
    "m/s": ("velocity", 1.0),
    "cm/s": ("velocity", 0.01),
    "V": ("voltage", 1.0),
    "A": ("current", 1.0),
    "mA": ("current", 0.001),
    "s": ("time", 1.0),
    "ms": ("time", 0.001),
    "deg": ("angle", 0.017453292519943295),
    "rad": ("angle", 1.0),
    "W": ("power", 1.0),
}
"""unit -> (dimension, factor): pint's ``Quantity(x, unit).to(SI unit)`` is ``x * factor``."""
_FROM_SI: dict[str, float] = {
    "g": 1000.0,
    "g*cm^2": 10000000.0,
    "cm": 100.0,
    "mN*m": 1000.0,
    "rad/s": 1.0,
    "V": 1.0,
    "deg": 57.29577951308232,
    "cm/s": 100.0,
    "ms": 1000.0,
    "s": 1.0,
    "A": 1.0,
    "ohm": 1.0,
    "mA*h": 0.2777777777777778,
    "V/rad": 1.0,
    "V/rad/s": 1.0,
    "V*s/rad": 1.0,
}
"""unit -> factor: pint's ``Quantity(x, SI base units of unit).to(unit)`` is ``x * factor``."""
# --- END GENERATED


def generated_factors() -> str:
    """The generated block's body: pint's conversion factors for :data:`TABLE_UNITS` and :data:`DISPLAY_UNITS`."""
    ureg = registry()
    to_si = {
        unit: (dimension, float(ureg.Quantity(1.0, unit).to(DIMENSIONS[dimension][0]).magnitude))
        for dimension, unit in TABLE_UNITS
    }
    from_si = {unit: float(ureg.Quantity(1.0, _si_of(unit)).to(unit).magnitude) for unit in DISPLAY_UNITS}
    lines = ["_TO_SI: dict[str, tuple[str, float]] = {"]
    lines += [f'    "{unit}": ("{dimension}", {factor!r}),' for unit, (dimension, factor) in to_si.items()]
    lines += ["}", '"""unit -> (dimension, factor): pint\'s ``Quantity(x, unit).to(SI unit)`` is ``x * factor``."""']
    lines += ["_FROM_SI: dict[str, float] = {"]
    lines += [f'    "{unit}": {factor!r},' for unit, factor in from_si.items()]
    lines += ["}", '"""unit -> factor: pint\'s ``Quantity(x, SI base units of unit).to(unit)`` is ``x * factor``."""']
    return "\n".join(lines) + "\n"


_BEGIN = "# --- BEGIN GENERATED by tailright.units (python -m tailright.units); do not edit\n"
_END = "# --- END GENERATED\n"


def _block(text: str) -> tuple[int, int]:
    start = text.index(_BEGIN) + len(_BEGIN)
    return start, text.index(_END, start)


def current_factors() -> str:
    """The generated block's body as it stands in this file."""
    from pathlib import Path

    text = Path(__file__).read_text(encoding="utf-8")
    start, end = _block(text)
    return text[start:end]


def write_factors() -> bool:
    """Rewrite the generated block from pint; whether it changed."""
    from pathlib import Path

    path = Path(__file__)
    text = path.read_text(encoding="utf-8")
    start, end = _block(text)
    new = text[:start] + generated_factors() + text[end:]
    if new != text:
        path.write_text(new, encoding="utf-8")
    return new != text


MULTIPLICATION_SIGNS: tuple[str, ...] = ("\u00b7", "\u22c5")
"""The middle dot ``·`` (how tailright prints ``mN·m``) and the dot operator ``⋅``: read as ``*``."""

TORQUE_ALIASES: dict[str, str] = {
    "mNm": "mN*m",
    "mN-m": "mN*m",
    "Nm": "N*m",
    "N-m": "N*m",
    "oz*in": "ozf*in",
    "oz-in": "ozf*in",
    "ozf-in": "ozf*in",
    "kg*cm": "kgf*cm",
    "kg-cm": "kgf*cm",
    "kgf-cm": "kgf*cm",
    "kg*mm": "kgf*mm",
    "kgf-mm": "kgf*mm",
}
"""Gearmotor datasheets' torque units, for a torque only: ``oz*in`` and ``kg*cm`` mean ounce-force inch and
kilogram-force centimetre there (a mass times a length is no torque), ``mNm`` is mN*m. Each spelling is
exact (after :data:`MULTIPLICATION_SIGNS`); any other unit follows :data:`QUANTITY_PATTERN`."""

_ALIAS_TEXT = re.compile(rf"\s*(?P<number>{_NUMBER})\s*(?P<unit>\S+)\s*")


def _normalized(text: str, dimension: str) -> str:
    """``text`` with ``·``/``⋅`` as ``*`` and, for a torque, a datasheet unit (:data:`TORQUE_ALIASES`) spelled as
    pint knows it; the grammar stays strict: only the unit's spelling changes."""
    for sign in MULTIPLICATION_SIGNS:
        text = text.replace(sign, "*")
    if dimension == "torque":
        match = _ALIAS_TEXT.fullmatch(text)
        if match is not None and match["unit"] in TORQUE_ALIASES:
            return f"{match['number']} {TORQUE_ALIASES[match['unit']]}"
    return text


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
    then a unit expression); anything else, such as ``12,5 cm`` or ``12cm 3``, is an error. ``·`` and ``⋅``
    multiply like ``*`` (``67.5 mN·m``, as tailright prints torques), and a torque may be written in a
    datasheet's units (:data:`TORQUE_ALIASES`: ``mNm``, ``oz-in``, ``kg*cm``, ...).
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
    parts = split_quantity(_normalized(text, dimension))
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
    known = _TO_SI.get(unit)
    if known is not None and known[0] == dimension:
        return number * known[1]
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
    return f"{convert(si_value, unit):.{digits}g} {unit}"


def convert(si_value: float, unit: str) -> float:
    """Convert an SI value into ``unit`` (``convert(0.0295, 'mN*m') -> 29.5``)."""
    factor = _FROM_SI.get(unit)
    if factor is not None:
        return float(si_value) * factor
    return float(registry().Quantity(si_value, _si_of(unit)).to(unit).magnitude)


def _si_of(unit: str) -> Any:
    ureg = registry()
    return ureg.Quantity(1.0, unit).to_base_units().units


if __name__ == "__main__":  # pragma: no cover
    print("rewrote the conversion factors" if write_factors() else "the conversion factors are current")
