"""A sweep's axes: what a path means (:class:`AxisPath`), its values (:class:`Values`), and the groups of
paths that move together (:class:`Group`: a grid axis, a zip, a qmc sample or the Monte-Carlo trials).

:mod:`tailright.sweep.blocks` parses a spec's ``axes:`` and ``sampling:`` blocks into groups with the
functions here (the spec reference: :mod:`tailright.sweep.spec`'s docstring); the names are importable
from :mod:`tailright.sweep.spec` too.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

from tailright.errors import TailrightInputError
from tailright.profiles.parameters import PARAMETER_PATHS, column_name
from tailright.profiles.variants import COMPONENTS
from tailright.sweep.models.model import Model, OptionSpec
from tailright.sweep.uncertain import Trials

SAMPLING_METHODS: tuple[str, ...] = ("sobol", "lhs")
PROFILE_AXES: tuple[str, ...] = ("robot", "surface", *COMPONENTS)
"""Axes whose values are profile names or paths; the table column is the axis name (``motor``)."""


# --------------------------------------------------------------------------------------
# What an axis path means


@dataclass(frozen=True)
class AxisPath:
    """One sweepable path: what it sets, its dimension, and its table column."""

    path: str
    kind: str
    """``parameter`` (a profile value), ``option`` (a model option), or a profile axis
    (:data:`PROFILE_AXES`: ``surface``, ``robot``, ``motor``, ``tail``, ``shell``), named by its kind."""
    column: str
    dimension: str | None = None
    factor: float = 1.0
    option: OptionSpec | None = None
    integer: bool = False
    """Whole-number values (an ``integers`` distribution of ``uncertain:``): an ``int64`` column."""

    @property
    def profile(self) -> bool:
        """Whether the values are profile names or paths (:data:`PROFILE_AXES`)."""
        return self.kind in PROFILE_AXES

    @property
    def column_type(self) -> str:
        """The table column's type (:func:`tailright.io.arrow_type` names)."""
        if self.profile:
            return "string"
        if self.integer:
            return "int64"
        if self.option is not None:
            kinds = {"quantity": "float64", "number": "float64", "integer": "int64", "bool": "bool"}
            return kinds.get(self.option.kind, "string")
        return "float64"

    @property
    def numeric(self) -> bool:
        """Whether the values are numbers (rangeable, sampleable)."""
        if self.profile:
            return False
        if self.option is not None:
            return self.option.kind in ("quantity", "number", "integer")
        return True

    def parse(self, value: Any, *, source: str | None, key: str) -> Any:
        """One spec value -> SI float (or name)."""
        if self.option is not None:
            return self.option.parse(value, source=source, key=key)
        if self.profile:
            if not isinstance(value, str) or not value.strip():
                raise TailrightInputError(
                    f"expected a {self.kind} profile name or path, got {value!r}", source=source, key=key
                )
            return value.strip()
        if self.dimension is None:
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise TailrightInputError(
                    f"expected a plain number (dimensionless), got {value!r}", source=source, key=key
                )
            number = float(value)
        else:
            from tailright.profiles.load import parse_parameter_quantity

            number = parse_parameter_quantity(self.path, value, source=source, key=key)
        if not math.isfinite(number):
            raise TailrightInputError(f"expected a finite value, got {value!r}", source=source, key=key)
        return number

    def display(self, value: Any) -> Any:
        """The table-column value (display units, rounded to 12 significant digits)."""
        if self.option is not None:
            return self.option.display(value)
        if isinstance(value, float):
            return float(f"{value * self.factor:.12g}")
        return value

    def display_column(self, values: Sequence[Any]) -> list[Any]:
        """``[self.display(v) for v in values]``, each distinct value (a chunk repeats a few) shown once."""
        shown: dict[Any, Any] = {}
        out = []
        for value in values:
            key = value if value or type(value) is not float else (value, math.copysign(1.0, value))  # (-0.0)
            if key not in shown:
                shown[key] = self.display(value)
            out.append(shown[key])
        return out


def axis_path(path: str, model: Model, *, source: str | None = None, key: str | None = None) -> AxisPath:
    """What ``path`` means for ``model``; an unknown path is an input error with a suggestion."""
    if path in PROFILE_AXES:
        return AxisPath(path, path, path)
    if path in PARAMETER_PATHS:
        dimension, unit = PARAMETER_PATHS[path]
        factor = 1.0
        if unit is not None:
            from tailright.units import convert

            factor = convert(1.0, unit)
        return AxisPath(path, "parameter", column_name(path), dimension, factor)
    option_name = model.option_paths.get(path)
    if option_name is None and path.startswith("options."):
        option_name = path.split(".", 1)[1]
        if option_name not in model.options:
            close = difflib.get_close_matches(option_name, model.options, n=1)
            hint = f" (did you mean 'options.{close[0]}'?)" if close else ""
            raise TailrightInputError(
                f"the {model.name} model has no option {option_name!r}{hint}; "
                f"its options: {', '.join(model.options) or '(none)'}",
                source=source,
                key=key or path,
            )
    if option_name is not None:
        option = model.options[option_name]
        return AxisPath(path, "option", option.column, option.dimension, option.factor, option)
    known = [*PROFILE_AXES, *PARAMETER_PATHS, *model.option_paths, *(f"options.{o}" for o in model.options)]
    close = difflib.get_close_matches(path, known, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    others = [m for m in _models_with_path(path) if m != model.name]
    where = f"; it belongs to the {others[0]} model" if others else ""
    raise TailrightInputError(f"unknown axis path {path!r}{hint}{where}", source=source, key=key or path)


def _models_with_path(path: str) -> list[str]:
    from tailright.sweep.models import MODELS

    return [name for name, m in MODELS.items() if path in m.option_paths]


# --------------------------------------------------------------------------------------
# Value sequences and groups


@dataclass(frozen=True)
class Values:
    """The values of one path in a grid group: a list, or an evenly spaced range (never materialised)."""

    items: tuple[Any, ...] | None = None
    start: float = 0.0
    stop: float = 0.0
    num: int = 0

    def __len__(self) -> int:
        return len(self.items) if self.items is not None else self.num

    def __getitem__(self, index: int) -> Any:
        if self.items is not None:
            return self.items[index]
        if index == self.num - 1:
            return self.stop
        return self.start + (self.stop - self.start) * index / (self.num - 1) if self.num > 1 else self.start

    def take(self, positions: Any) -> list[Any]:
        """``[self[i] for i in positions]`` (an int array), the range's arithmetic done by numpy in the
        same order, so to the bit the same floats."""
        if self.items is not None:
            return [self.items[i] for i in positions.tolist()]
        import numpy as np

        values = np.full(len(positions), self.start)
        if self.num > 1:
            values = self.start + (self.stop - self.start) * positions / (self.num - 1)
        values[positions == self.num - 1] = self.stop
        return values.tolist()


@dataclass(frozen=True)
class Group:
    """Paths that move together: a grid axis or zip (``values``), or a qmc sample (``sampling``)."""

    paths: tuple[AxisPath, ...]
    values: tuple[Values, ...] = ()
    method: str = ""
    n: int = 0
    seed: int | None = None
    lows: tuple[float, ...] = ()
    highs: tuple[float, ...] = ()
    trials: Trials | None = None
    """The ``uncertain:`` block's trials (:mod:`tailright.sweep.uncertain`): position = trial number."""

    @property
    def size(self) -> int:
        if self.trials is not None:
            return self.trials.samples
        return self.n if self.method else len(self.values[0])

    def row(self, index: int) -> tuple[Any, ...]:
        """The values of this group's paths at position ``index``."""
        if self.trials is not None:
            import numpy as np

            return tuple(column[0] for column in self.trials.columns(np.array([index])))
        if not self.method:
            return tuple(v[index] for v in self.values)
        unit = self._unit_sample[index]
        return tuple(float(lo + (hi - lo) * u) for lo, hi, u in zip(self.lows, self.highs, unit.tolist(), strict=True))

    def columns(self, positions: Any) -> list[list[Any]]:
        """The values of each of this group's paths at ``positions`` (an int array): :meth:`row`, by column."""
        if self.trials is not None:
            return self.trials.columns(positions)
        if not self.method:
            return [v.take(positions) for v in self.values]
        unit = self._unit_sample[positions]
        return [
            (lo + (hi - lo) * unit[:, j]).tolist() for j, (lo, hi) in enumerate(zip(self.lows, self.highs, strict=True))
        ]

    @cached_property
    def _unit_sample(self) -> Any:
        return unit_sample(self.method, len(self.paths), self.n, self.seed)


def unit_sample(method: str, dimensions: int, n: int, seed: int | None) -> Any:
    """``n`` points in the unit cube ``[0, 1)^d``, scrambled Sobol' or Latin hypercube, seeded."""
    import warnings

    from scipy.stats import qmc

    engine_cls = qmc.Sobol if method == "sobol" else qmc.LatinHypercube
    try:
        engine = engine_cls(dimensions, rng=seed)  # scipy >= 1.15
    except TypeError:  # pragma: no cover - older scipy
        engine = engine_cls(dimensions, seed=seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # Sobol' balance warning for n not a power of 2
        return engine.random(n)


# --------------------------------------------------------------------------------------
# Parsing the axes and the sampling block


def _claim(path: str, key: str, seen: dict[str, str], source: str) -> None:
    if path in seen:
        raise TailrightInputError(f"{path!r} is already swept by {seen[path]}", source=source, key=key)
    seen[path] = key


def _values(axis: AxisPath, value: Any, source: str, key: str) -> Values:
    """A list of values, a ``{from, to, num}`` range, or a single value."""
    if isinstance(value, Mapping):
        allowed = ("from", "to", "num")
        for k in value:
            if k not in allowed:
                close = difflib.get_close_matches(str(k), allowed, n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise TailrightInputError(
                    f"unknown range key{hint}; a range is {{from, to, num}}", source=source, key=f"{key}.{k}"
                )
        for k in allowed:
            if k not in value:
                raise TailrightInputError(
                    "missing range key; a range is {from, to, num}", source=source, key=f"{key}.{k}"
                )
        if not axis.numeric:
            raise TailrightInputError(f"{axis.path!r} takes a list of values, not a range", source=source, key=key)
        num = value["num"]
        if isinstance(num, bool) or not isinstance(num, int) or num < 1:
            raise TailrightInputError(f"expected a positive whole number, got {num!r}", source=source, key=f"{key}.num")
        start = axis.parse(value["from"], source=source, key=f"{key}.from")
        stop = axis.parse(value["to"], source=source, key=f"{key}.to")
        if num == 1 and start != stop:
            raise TailrightInputError("a range of 1 value needs from == to", source=source, key=f"{key}.num")
        return Values(start=float(start), stop=float(stop), num=num)
    items = value if isinstance(value, list) else [value]
    if not items:
        raise TailrightInputError("expected at least one value", source=source, key=key)
    return Values(items=tuple(axis.parse(v, source=source, key=f"{key}[{i}]") for i, v in enumerate(items)))


def _zip_group(name: str, value: Any, model: Model, source: str, seen: dict[str, str]) -> Group:
    key = f"axes.{name}"
    if not isinstance(value, Mapping) or not value:
        raise TailrightInputError(
            "expected a mapping of parameter paths to lists of equal length", source=source, key=key
        )
    paths, values = [], []
    for path, raw in value.items():
        axis = axis_path(str(path), model, source=source, key=f"{key}.{path}")
        _claim(axis.path, f"{key}.{path}", seen, source)
        paths.append(axis)
        values.append(_values(axis, raw, source, f"{key}.{path}"))
    lengths = {p.path: len(v) for p, v in zip(paths, values, strict=True)}
    if len(set(lengths.values())) > 1:
        listing = ", ".join(f"{p} has {n}" for p, n in lengths.items())
        raise TailrightInputError(f"zipped paths need the same number of values: {listing}", source=source, key=key)
    return Group(tuple(paths), tuple(values))


def _sampling_group(value: Any, model: Model, source: str, seen: dict[str, str]) -> Group:
    """The ``sampling:`` block: its settings (:func:`_sampling_settings`), then each bounded path,
    claimed like an axis, with its ``{low, high}`` (:func:`_bounds`)."""
    key = "sampling"
    method, n, seed, bounds = _sampling_settings(value, source)
    paths, lows, highs = [], [], []
    for path, bound in bounds.items():
        bkey = f"{key}.bounds.{path}"
        axis = axis_path(str(path), model, source=source, key=bkey)
        if not axis.numeric:
            raise TailrightInputError(f"{axis.path!r} cannot be sampled (not a number)", source=source, key=bkey)
        _claim(axis.path, bkey, seen, source)
        low, high = _bounds(axis, bound, source, bkey)
        paths.append(axis)
        lows.append(low)
        highs.append(high)
    return Group(tuple(paths), method=method, n=n, seed=seed, lows=tuple(lows), highs=tuple(highs))


def _sampling_settings(value: Any, source: str) -> tuple[str, int, int | None, Mapping[str, Any]]:
    """The ``sampling:`` block's ``method``, ``n``, ``seed`` (optional) and ``bounds`` (unparsed), checked."""
    key = "sampling"
    allowed = ("method", "n", "seed", "bounds")
    if not isinstance(value, Mapping):
        raise TailrightInputError("expected {method, n, seed, bounds}", source=source, key=key)
    for k in value:
        if k not in allowed:
            close = difflib.get_close_matches(str(k), allowed, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; allowed keys: {', '.join(allowed)}"
            raise TailrightInputError(f"unknown sampling key{hint}", source=source, key=f"{key}.{k}")
    for k in ("method", "n", "bounds"):
        if k not in value:
            raise TailrightInputError("missing sampling key", source=source, key=f"{key}.{k}")
    method = value["method"]
    if method not in SAMPLING_METHODS:
        raise TailrightInputError(
            f"expected one of {', '.join(SAMPLING_METHODS)}, got {method!r}", source=source, key=f"{key}.method"
        )
    n = value["n"]
    if isinstance(n, bool) or not isinstance(n, int) or n < 1:
        raise TailrightInputError(f"expected a positive whole number, got {n!r}", source=source, key=f"{key}.n")
    seed = value.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise TailrightInputError(
            f"expected a non-negative whole number, got {seed!r}", source=source, key=f"{key}.seed"
        )
    bounds = value["bounds"]
    if not isinstance(bounds, Mapping) or not bounds:
        raise TailrightInputError(
            "expected a mapping of parameter paths to {low, high}", source=source, key=f"{key}.bounds"
        )
    return method, n, seed, bounds


def _bounds(axis: AxisPath, bound: Any, source: str, key: str) -> tuple[float, float]:
    """One path's ``{low, high}`` of the ``sampling:`` block, parsed (SI), ``high > low``."""
    if not isinstance(bound, Mapping) or set(bound) != {"low", "high"}:
        raise TailrightInputError(f"expected {{low, high}}, got {bound!r}", source=source, key=key)
    low = axis.parse(bound["low"], source=source, key=f"{key}.low")
    high = axis.parse(bound["high"], source=source, key=f"{key}.high")
    if not high > low:
        raise TailrightInputError(
            f"high must exceed low (got {bound['low']!r} .. {bound['high']!r})", source=source, key=key
        )
    return float(low), float(high)


__all__ = [
    "PROFILE_AXES",
    "SAMPLING_METHODS",
    "AxisPath",
    "Group",
    "Values",
    "axis_path",
    "unit_sample",
]
