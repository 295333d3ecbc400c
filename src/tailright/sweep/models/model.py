"""What a sweepable model is: its registry entry (:class:`Model`) and its options (:class:`OptionSpec`).

A model's ``evaluate(robot, surface, options)`` takes the profiles of one point (SI dataclasses) and the
model's resolved options (SI values, see :attr:`Model.options`) and returns one row: a flat dict of
JSON-compatible values named as in the model's JSON output (``righting_time_ms``, ``required_torque_mNm``).
The registry of the models is :data:`tailright.sweep.models.MODELS`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from tailright.errors import TailrightInputError
from tailright.profiles.schema import Robot, Surface

Row = dict[str, Any]
Columns = dict[str, Any]
"""Output name -> one value per point (a list, ``None`` for null, or a numpy array)."""
Evaluate = Callable[[Robot, Surface, Mapping[str, Any]], Row]
Batch = Callable[[Sequence[tuple[Robot, Surface, Mapping[str, Any]]]], Columns]


# --------------------------------------------------------------------------------------
# Options


@dataclass(frozen=True)
class OptionSpec:
    """One model option, settable in a spec's ``options:`` block and sweepable as ``options.<name>``.

    ``kind`` is ``quantity`` (a value with a unit of ``dimension``; ``unit`` is the
    display unit of its table column), ``number`` (a plain positive or non-negative number),
    ``integer``, ``bool`` or ``choice`` (one of ``choices``). ``excludes`` names options
    that setting this one clears (``end_mass`` and ``end_mass_fraction``).
    """

    name: str
    kind: str
    default: Any
    help: str
    dimension: str | None = None
    unit: str | None = None
    factor: float = 1.0
    choices: tuple[str, ...] = ()
    minimum: float = 0.0
    strict: bool = False
    excludes: tuple[str, ...] = ()
    hashed_at_default: bool = True
    """False for options added after the committed tables were made (``swing_angle``): a sweep's
    point ids and fingerprint leave them out while they hold their default, so those tables keep
    their ids (:meth:`Model.canonical_options`)."""

    @property
    def column(self) -> str:
        """The table column of this option when it is swept (``initial_slip_cm_s``)."""
        if self.unit is None:
            return self.name
        suffix = self.unit.replace("/", "_").replace("*", "").replace("^", "")
        return f"{self.name}_{suffix}"

    def display(self, value: Any) -> Any:
        """The value as shown in a table column (SI -> ``unit``)."""
        if self.kind == "quantity" and value is not None:
            return float(f"{value * self.factor:.12g}")
        return value

    def parse(self, value: Any, *, source: str | None, key: str) -> Any:
        """Validate and convert one spec value (units -> SI)."""
        if self.kind == "quantity":
            from tailright.units import parse_quantity

            if isinstance(value, (int, float)) and not isinstance(value, bool) and value == 0:
                return 0.0
            si = parse_quantity(value, self.dimension or "", source=source, key=key)
            return _check_range(si, self, source, key, value)
        if self.kind in ("number", "integer"):
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                raise TailrightInputError(f"expected a plain number, got {value!r}", source=source, key=key)
            if self.kind == "integer" and not float(value).is_integer():
                raise TailrightInputError(f"expected a whole number, got {value!r}", source=source, key=key)
            number = int(value) if self.kind == "integer" else float(value)
            return _check_range(number, self, source, key, value)
        if self.kind == "bool":
            if not isinstance(value, bool):
                raise TailrightInputError(f"expected true or false, got {value!r}", source=source, key=key)
            return value
        if self.kind == "choice":
            if value not in self.choices:
                raise TailrightInputError(
                    f"expected one of {', '.join(self.choices)}, got {value!r}", source=source, key=key
                )
            return str(value)
        raise AssertionError(self.kind)  # pragma: no cover


def _check_range(number: Any, spec: OptionSpec, source: str | None, key: str, raw: Any) -> Any:
    if not math.isfinite(number) or number < spec.minimum or (spec.strict and number == spec.minimum):
        bound = f"greater than {spec.minimum:g}" if spec.strict else f"at least {spec.minimum:g}"
        raise TailrightInputError(f"expected a value {bound}, got {raw!r}", source=source, key=key)
    return number


# --------------------------------------------------------------------------------------
# The registry entry


@dataclass(frozen=True)
class Model:
    """A sweepable model: its function, version, output columns and options."""

    name: str
    version: str
    evaluate: Evaluate
    outputs: tuple[tuple[str, str], ...]
    """``(column, type)`` in table order; types are ``bool``, ``float64``, ``int64``, ``string``."""
    options: Mapping[str, OptionSpec]
    chunk_size: int
    """Points per task: big enough to amortise dispatch, small enough to checkpoint often."""
    description: str
    option_paths: Mapping[str, str] = field(default_factory=dict)
    """Extra sweep-only axis paths that set an option (``aerial.end_mass`` -> ``end_mass``)."""
    batch: Batch | None = None
    conditional: tuple[tuple[Callable[[Mapping[str, Any]], bool], tuple[tuple[str, str], ...]], ...] = ()
    """``(when, columns)``: columns added after :attr:`outputs`, in this order, when some point's options
    select them (``when``): the physical maneuver's outputs, the roll's, so tables of the paper's flight
    keep their exact columns."""
    settings: Callable[[Mapping[str, Any]], dict[str, Any]] | None = None
    """Full solver settings for the table metadata (defaults included)."""
    uses_terrain: Callable[[Mapping[str, Any]], bool] | None = None
    """Whether points with these options meet the rough ground (``surface.roughness`` and its kin):
    ``None`` or false leaves those figures out of point ids (:func:`~tailright.profiles.schema.profile_data`),
    as results they cannot change."""
    point_seconds: Callable[[Mapping[str, Any]], float] | None = None
    """Rough cost of one point on one core (s) with these options: only for choosing how many
    workers a sweep is worth (``--jobs`` unset), never for results."""

    def resolve_options(self, given: Mapping[str, Any]) -> dict[str, Any]:
        """Defaults overlaid with ``given`` (already parsed)."""
        options = {name: spec.default for name, spec in self.options.items()}
        for name, value in given.items():
            options = set_option(self, options, name, value)
        return options

    def canonical_options(self, options: Mapping[str, Any]) -> dict[str, Any]:
        """``options`` as point ids and fingerprints hash them: without the options that are not
        hashed at their default (:attr:`OptionSpec.hashed_at_default`) while they hold it."""
        return {
            name: value
            for name, value in options.items()
            if name not in self.options or self.options[name].hashed_at_default or value != self.options[name].default
        }

    def table_outputs(self, option_sets: Iterable[Mapping[str, Any]]) -> tuple[tuple[str, str], ...]:
        """The output columns of a table whose points take these (resolved) option sets: :attr:`outputs`,
        then each group of :attr:`conditional` that some set selects."""
        sets = list(option_sets)
        columns = self.outputs
        for when, extra in self.conditional:
            if any(when(o) for o in sets):
                columns += extra
        return columns

    def evaluate_batch(self, points: Sequence[tuple[Robot, Surface, Mapping[str, Any]]]) -> Columns:
        """The outputs of many points by column (the model's own batch path when it has one)."""
        from tailright.sweep.tables import rows_to_columns

        if self.batch is not None:
            return self.batch(points)
        return rows_to_columns([self.evaluate(robot, surface, options) for robot, surface, options in points])

    def work_seconds(self, options: Mapping[str, Any], points: int) -> float:
        """Rough single-core time for ``points`` points (:attr:`point_seconds`; 1 ms each if unset)."""
        return points * (self.point_seconds(options) if self.point_seconds is not None else 1e-3)

    def solver_settings(self, options: Mapping[str, Any]) -> dict[str, Any]:
        """What the table metadata records as solver settings."""
        return self.settings(options) if self.settings is not None else dict(options)


def set_option(model: Model, options: Mapping[str, Any], name: str, value: Any) -> dict[str, Any]:
    """``options`` with ``name`` set to ``value``, clearing the options it excludes."""
    result = dict(options)
    for other in model.options[name].excludes:
        result[other] = None
    result[name] = value
    return result


def finite_or_none(value: float) -> float | None:
    """``value``, or ``None`` (a null cell) when it is not finite."""
    return value if math.isfinite(value) else None


__all__ = ["Batch", "Columns", "Evaluate", "Model", "OptionSpec", "Row", "finite_or_none", "set_option"]
