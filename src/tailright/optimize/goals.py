"""What an optimisation spec asks for: its objectives (an output and a direction) and its constraints
(a violation, feasible when <= 0), parsed from its ``objectives:`` and ``constraints:`` blocks.

Every output they name is checked by :func:`tailright.optimize.metrics.check_metric` against what the
spec can compute (its flight rule, its drive, its ``uncertain:`` block).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from tailright.errors import TailrightInputError
from tailright.optimize.metrics import MONTE_CARLO_NOTE, check_metric, metric_column


@dataclass(frozen=True)
class Objective:
    """A metric and its direction (``minimize`` or ``maximize``)."""

    metric: str
    direction: str

    @property
    def column(self) -> str:
        return metric_column(self.metric)

    @property
    def sign(self) -> float:
        """+1 to minimise, -1 to maximise: ``sign * value`` is minimised."""
        return 1.0 if self.direction == "minimize" else -1.0


@dataclass(frozen=True)
class Constraint:
    """One constraint; its value is a violation, feasible when <= 0.

    ``kind``: ``righted_all`` (surfaces not righted), ``mass_budget`` (added mass - budget, g),
    ``quasi_static_margin`` (safety factor - margin), ``bound`` (``metric`` above ``limit`` for
    ``sense="max"``, below it for ``"min"``, in the metric's unit).
    """

    name: str
    kind: str
    metric: str | None = None
    limit: float | None = None
    sense: str = "max"

    @property
    def column(self) -> str:
        """The table column of the violation: ``violation_righted_all``, ``violation_mass_budget``."""
        return f"violation_{self.name.replace('.', '_')}"


def parse_objectives(raw: Any, flight: str, drive: bool, source: str, monte_carlo: bool = False) -> list[Objective]:
    if not isinstance(raw, list) or not raw:
        raise TailrightInputError(
            "expected a list of objectives such as [{minimize: worst.settle_time_ms}]", source=source, key="objectives"
        )
    objectives: list[Objective] = []
    for i, item in enumerate(raw):
        key = f"objectives[{i}]"
        if not isinstance(item, Mapping):
            raise TailrightInputError(
                f"an objective needs a direction: {{minimize: {item}}} or {{maximize: {item}}}",
                source=source,
                key=key,
            )
        directions = [k for k in item if k in ("minimize", "maximize")]
        others = [k for k in item if k not in ("minimize", "maximize")]
        if len(directions) != 1 or others:
            raise TailrightInputError(
                f"an objective is one direction and an output: {{minimize: OUTPUT}} or {{maximize: OUTPUT}}, "
                f"got {dict(item)!r}",
                source=source,
                key=key,
            )
        direction = directions[0]
        metric = check_metric(
            item[direction],
            flight=flight,
            drive=drive,
            monte_carlo=monte_carlo,
            source=source,
            key=f"{key}.{direction}",
        )
        if any(o.metric == metric for o in objectives):
            raise TailrightInputError(f"{metric!r} is already an objective", source=source, key=key)
        objectives.append(Objective(metric, direction))
    return objectives


NAMED_CONSTRAINTS: tuple[str, ...] = ("righted_all", "mass_budget", "quasi_static_margin", "success_probability")


def parse_constraints(raw: Any, flight: str, drive: bool, source: str, monte_carlo: bool = False) -> list[Constraint]:
    if raw is None:
        return []
    if not isinstance(raw, list):
        raise TailrightInputError(
            "expected a list of constraints such as [righted_all, {mass_budget: 12 g}]",
            source=source,
            key="constraints",
        )
    constraints: list[Constraint] = []
    for i, item in enumerate(raw):
        key = f"constraints[{i}]"
        constraint = _constraint(item, flight, drive, source, key, monte_carlo)
        if any(c.name == constraint.name for c in constraints):
            raise TailrightInputError(f"{constraint.name!r} is constrained twice", source=source, key=key)
        constraints.append(constraint)
    return constraints


def _constraint(item: Any, flight: str, drive: bool, source: str, key: str, monte_carlo: bool = False) -> Constraint:
    from tailright.units import parse_quantity

    if item == "righted_all":
        return Constraint("righted_all", "righted_all")
    if item == "success_probability" or (isinstance(item, Mapping) and "success_probability" in item):
        if not monte_carlo:
            raise TailrightInputError(f"success_probability {MONTE_CARLO_NOTE}", source=source, key=key)
        value = item.get("success_probability") if isinstance(item, Mapping) else None
        if (
            not isinstance(item, Mapping)
            or len(item) != 1
            or isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not 0 < value <= 1
        ):
            raise TailrightInputError(
                f"expected {{success_probability: P}} with 0 < P <= 1 (the smallest over the surfaces), got {item!r}",
                source=source,
                key=key,
            )
        return Constraint(
            "success_probability", "bound", metric="worst.success_probability", limit=float(value), sense="min"
        )
    if isinstance(item, str):
        if item in ("mass_budget", "quasi_static_margin"):
            example = "{mass_budget: 12 g}" if item == "mass_budget" else "{quasi_static_margin: 1.5}"
            raise TailrightInputError(f"{item} needs a value: {example}", source=source, key=key)
        close = difflib.get_close_matches(item, NAMED_CONSTRAINTS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise TailrightInputError(
            f"unknown constraint {item!r}{hint}; constraints: righted_all, {{mass_budget: MASS}}, "
            "{quasi_static_margin: FACTOR}, {success_probability: P}, {OUTPUT: {max: VALUE}} or "
            "{OUTPUT: {min: VALUE}}",
            source=source,
            key=key,
        )
    if not isinstance(item, Mapping) or len(item) != 1:
        raise TailrightInputError(f"expected one constraint per entry, got {item!r}", source=source, key=key)
    ((name, value),) = item.items()
    name = str(name)
    if name == "righted_all":
        raise TailrightInputError("righted_all takes no value: write it alone", source=source, key=key)
    if name == "mass_budget":
        budget = parse_quantity(value, "mass", source=source, key=f"{key}.mass_budget")
        if not budget > 0:
            raise TailrightInputError("expected a positive mass", source=source, key=f"{key}.mass_budget")
        return Constraint("mass_budget", "mass_budget", metric="added_mass_g", limit=budget * 1e3)
    if name == "quasi_static_margin":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise TailrightInputError(
                f"expected a positive safety factor, got {value!r}", source=source, key=f"{key}.quasi_static_margin"
            )
        return Constraint(
            "quasi_static_margin", "quasi_static_margin", metric="quasi_static_margin", limit=float(value), sense="min"
        )
    metric = check_metric(name, flight=flight, drive=drive, monte_carlo=monte_carlo, source=source, key=key)
    if not isinstance(value, Mapping) or len(value) != 1 or next(iter(value)) not in ("max", "min"):
        raise TailrightInputError(
            f"expected {{max: VALUE}} or {{min: VALUE}} for {metric}, got {value!r}",
            source=source,
            key=f"{key}.{metric}",
        )
    ((sense, limit),) = value.items()
    if isinstance(limit, bool) or not isinstance(limit, (int, float)) or not math.isfinite(limit):
        raise TailrightInputError(
            f"expected a plain number in the output's unit (the name's suffix), got {limit!r}",
            source=source,
            key=f"{key}.{metric}.{sense}",
        )
    return Constraint(f"{metric}.{sense}", "bound", metric=metric, limit=float(limit), sense=str(sense))


__all__ = [
    "NAMED_CONSTRAINTS",
    "Constraint",
    "Objective",
    "parse_constraints",
    "parse_objectives",
]
