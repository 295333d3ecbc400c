"""Reading one key of a profile mapping: units, signs, plain numbers, text, lists of field names.

Every reader names the file and the key (``robots/x.yaml: tail.inertia: expected mass*length^2, got
'583 g'``) through a :class:`FieldContext`; dimensional values are parsed once, here, into SI floats.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tailright.errors import ProfileError
from tailright.profiles.parameters import PARAMETER_PATHS

# ------------------------------------------------------------------------------------
# Field parsing helpers


@dataclass(frozen=True)
class FieldContext:
    """Where a mapping came from: the file (``source``) and its key prefix (``tail``, ``motors[2]``)."""

    source: str
    prefix: str
    base_dir: Path

    def key(self, leaf: str) -> str:
        return f"{self.prefix}.{leaf}" if self.prefix else leaf

    def child(self, leaf: str) -> FieldContext:
        return dataclasses.replace(self, prefix=self.key(leaf))


def check_keys(
    data: Any, required: Sequence[str], optional: Sequence[str], ctx: FieldContext, what: str
) -> dict[str, Any]:
    """``data`` as a mapping with every ``required`` key and no key outside ``required`` and ``optional``."""
    if not isinstance(data, dict):
        raise ProfileError(
            f"expected a mapping for the {what}, got {type(data).__name__} {data!r}",
            source=ctx.source,
            key=ctx.prefix or None,
        )
    allowed = [*required, *optional]
    for key in data:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; allowed keys: {', '.join(allowed)}"
            raise ProfileError(f"unknown key for a {what}{hint}", source=ctx.source, key=ctx.key(str(key)))
    for key in required:
        if key not in data:
            raise ProfileError(f"missing key for a {what}", source=ctx.source, key=ctx.key(key))
    return data


def quantity_field(
    data: dict[str, Any], key: str, dimension: str, ctx: FieldContext, *, positive: bool = True
) -> float:
    """``data[key]`` with its unit, as a finite SI float of ``dimension`` (positive unless told otherwise)."""
    from tailright.units import parse_quantity

    value = parse_quantity(data[key], dimension, source=ctx.source, key=ctx.key(key))
    if not math.isfinite(value):
        raise ProfileError(f"expected a finite value, got {data[key]!r}", source=ctx.source, key=ctx.key(key))
    if positive and not value > 0:
        raise ProfileError(f"expected a positive {dimension}, got {data[key]!r}", source=ctx.source, key=ctx.key(key))
    return value


def optional_quantity_field(data: dict[str, Any], key: str, dimension: str, ctx: FieldContext) -> float | None:
    return None if data.get(key) is None else quantity_field(data, key, dimension, ctx)


def offset_field(data: dict[str, Any], key: str, ctx: FieldContext) -> float:
    """An optional length of any sign (a pivot offset), 0 when absent."""
    return 0.0 if data.get(key) is None else quantity_field(data, key, "length", ctx, positive=False)


def _is_bare_number(value: Any) -> bool:
    from tailright.units import split_quantity

    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float)):
        return True
    parts = split_quantity(value) if isinstance(value, str) else None
    return parts is not None and parts[1] == ""


def parse_parameter_quantity(path: str, value: Any, *, source: str | None = None, key: str | None = None) -> float:
    """The SI value of a dimensional parameter path (``--set``, a sweep's ``set:`` and axes, a profile key).

    The unit goes inside the value. An angle needs its unit too (``surface.slope=10deg``): a bare
    number would be radians, and nobody means 10 rad by a slope of 10.
    """
    from tailright.units import EXAMPLE_UNITS, parse_quantity

    dimension, _ = PARAMETER_PATHS[path]
    assert dimension is not None, f"{path} is dimensionless"
    if dimension == "angle" and _is_bare_number(value):
        raise ProfileError(
            f"expected an angle with a unit, e.g. '{value} {EXAMPLE_UNITS['angle']}', got the bare number {value!r}",
            source=source,
            key=key or path,
        )
    return parse_quantity(value, dimension, source=source, key=key or path)


def number_field(
    data: dict[str, Any], key: str, ctx: FieldContext, *, minimum: float = 0.0, strict: bool = False
) -> float:
    """``data[key]`` as a plain (dimensionless) finite number of at least (``strict``: above) ``minimum``."""
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ProfileError(
            f"expected a plain number (dimensionless), got {value!r}", source=ctx.source, key=ctx.key(key)
        )
    value = float(value)
    if not math.isfinite(value) or value < minimum or (strict and value == minimum):
        bound = f"greater than {minimum:g}" if strict else f"at least {minimum:g}"
        raise ProfileError(f"expected a number {bound}, got {data[key]!r}", source=ctx.source, key=ctx.key(key))
    return value


def text_field(data: dict[str, Any], key: str, ctx: FieldContext, default: str = "") -> str:
    value = data.get(key, default)
    if value is None:
        return default
    if not isinstance(value, (str, int, float)) or isinstance(value, bool):
        raise ProfileError(f"expected text, got {value!r}", source=ctx.source, key=ctx.key(key))
    return str(value).strip()


def efficiency_field(data: dict[str, Any], ctx: FieldContext) -> float:
    value = number_field(data, "gearbox_efficiency", ctx, strict=True)
    if value > 1:
        raise ProfileError(
            f"expected an efficiency in (0, 1], got {value!r}", source=ctx.source, key=ctx.key("gearbox_efficiency")
        )
    return value


def field_list(data: dict[str, Any], key: str, fields: Sequence[str], ctx: FieldContext) -> tuple[str, ...]:
    """A ``published:``/``assumed:`` list of field names."""
    items = data.get(key) or []
    if not isinstance(items, list) or not all(isinstance(p, str) for p in items):
        raise ProfileError(f"expected a list of field names, got {items!r}", source=ctx.source, key=ctx.key(key))
    for item in items:
        if item not in fields:
            close = difflib.get_close_matches(item, fields, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; fields: {', '.join(fields)}"
            raise ProfileError(f"unknown field {item!r}{hint}", source=ctx.source, key=ctx.key(key))
    return tuple(items)
