"""The design variables of an optimisation spec: a parameter path (or option) over a range or a list of
values, or a choice of profiles (``motor: {choice: catalog}``), parsed from its ``variables:`` block.

Each variable becomes an axis of the evaluation space (:func:`si_axes`: numeric bounds written back in SI
units, so the sweep parser re-reads exactly the values validated here).
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.sweep.spec import AxisPath, axis_path

CHOICE_KINDS: tuple[str, ...] = ("motor", "tail", "shell", "controller", "battery")
"""Variables whose values are profiles (a choice, ``{choice: [...]}``); ``motor`` also takes ``catalog``."""


@dataclass(frozen=True)
class Variable:
    """One design variable: a parameter path (or option) with a range or a list, or a profile choice.

    Values are SI floats (``low``, ``high``, ``step``) or profile names (``choices``); the Optuna
    parameter is named by the path and holds the SI value (or the name).
    """

    path: str
    axis: AxisPath
    low: float | None = None
    high: float | None = None
    step: float | None = None
    log: bool = False
    integer: bool = False
    choices: tuple[Any, ...] = ()

    @property
    def column(self) -> str:
        """The table column (``tail_length_cm``, ``motor``, ``gear_ratio``)."""
        return self.axis.column

    @property
    def is_choice(self) -> bool:
        return bool(self.choices)

    def distribution(self) -> Any:
        """The Optuna distribution of this variable."""
        from optuna.distributions import CategoricalDistribution, FloatDistribution, IntDistribution

        if self.is_choice:
            return CategoricalDistribution(list(self.choices))
        assert self.low is not None and self.high is not None
        if self.integer:
            return IntDistribution(int(self.low), int(self.high), log=self.log, step=int(self.step or 1))
        return FloatDistribution(self.low, self.high, log=self.log, step=self.step)

    def canonical(self) -> dict[str, Any]:
        if self.is_choice:
            return {"path": self.path, "choices": list(self.choices)}
        return {
            "path": self.path,
            "low": self.low,
            "high": self.high,
            "step": self.step,
            "log": self.log,
            "integer": self.integer,
        }


def parse_variables(
    raw_variables: Any,
    model: Any,
    source: str,
    profiles_dirs: Sequence[str | Path] | None,
    base_dir: Path | None,
) -> tuple[list[Variable], dict[str, Any], dict[str, str]]:
    """The variables of a ``variables:`` block, the sweep axes they become (path -> values) and the sweep
    parser's keys of the profile choices as this spec names them (``axes.motor`` -> ``variables.motor.choice``)."""
    if not isinstance(raw_variables, Mapping) or not raw_variables:
        raise TailrightInputError(
            "expected a mapping of design variables (parameter paths, motor) to ranges", source=source, key="variables"
        )

    variables: list[Variable] = []
    sweep_axes: dict[str, Any] = {}
    choice_keys: dict[str, str] = {}
    for raw_path, raw in raw_variables.items():
        path = str(raw_path)
        key = f"variables.{path}"
        if path in ("surface", "robot"):
            raise TailrightInputError(
                f"{path!r} is not a design variable: the robot is the spec's robot:, the surfaces its surfaces:",
                source=source,
                key=key,
            )
        axis = axis_path(path, model, source=source, key=key)
        if axis.kind == "option" and path == "options.flight":
            raise TailrightInputError("the flight rule is not a design variable", source=source, key=key)
        if axis.profile:
            names = choice_names(path, raw, source, key, profiles_dirs, base_dir)
            sweep_axes[path] = names
            choice_keys[f"axes.{path}"] = f"{key}.choice"
            variables.append(Variable(path, axis, choices=tuple(names)))
        else:
            variable = numeric_variable(path, axis, raw, source, key)
            variables.append(variable)
            # the sweep parser validates the path once more and records it as an axis of the space
            sweep_axes[path] = list(variable.choices) if variable.is_choice else [variable.low, variable.high]

    return variables, sweep_axes, choice_keys


def profile_names(raw: Any, kind: str, source: str, key: str, empty: str) -> list[str]:
    """A non-empty list of distinct profile names or files (one name alone is a list of one)."""
    items = [raw] if isinstance(raw, str) else raw
    if not isinstance(items, list) or not items:
        raise TailrightInputError(empty, source=source, key=key)
    names: list[str] = []
    for i, item in enumerate(items):
        if not isinstance(item, str) or not item.strip():
            raise TailrightInputError(
                f"expected a {kind} profile name or file, got {item!r}", source=source, key=f"{key}[{i}]"
            )
        if item.strip() in names:
            raise TailrightInputError(f"{item!r} is listed twice", source=source, key=f"{key}[{i}]")
        names.append(item.strip())
    return names


def choice_names(
    path: str, raw: Any, source: str, key: str, profiles_dirs: Sequence[str | Path] | None, base_dir: Path | None
) -> list[str]:
    """The profile names of a ``motor``/``tail``/``shell`` variable: a list, ``{choice: [...]}`` or
    ``{choice: catalog}`` (motors; ``line:`` keeps one motor line)."""
    line = None
    if isinstance(raw, Mapping):
        allowed = ("choice", "line") if path == "motor" else ("choice",)
        for k in raw:
            if k not in allowed:
                raise TailrightInputError(
                    f"unknown key; a {path} variable is {{choice: [...]}}"
                    + (" or {choice: catalog, line: LINE}" if path == "motor" else ""),
                    source=source,
                    key=f"{key}.{k}",
                )
        if "choice" not in raw:
            raise TailrightInputError("missing key: the profiles to choose from", source=source, key=f"{key}.choice")
        line = raw.get("line")
        raw = raw["choice"]
    if raw == "catalog":
        if path != "motor":
            raise TailrightInputError(
                "only the motor has a catalog; list the profiles", source=source, key=f"{key}.choice"
            )
        from tailright.profiles.catalog import catalog

        dirs = [str(d) for d in (profiles_dirs or [])]
        names = [m.name for m in catalog(dirs or None, line)]
        if not names:
            raise TailrightInputError(f"the catalog has no motor of line {line!r}", source=source, key=f"{key}.line")
        return names
    if line is not None:
        raise TailrightInputError("line: goes with choice: catalog", source=source, key=f"{key}.line")
    return profile_names(
        raw, path, source, f"{key}.choice", f"expected a list of {path} profile names or files, or catalog"
    )


RANGE_KEYS: tuple[str, ...] = ("from", "to", "step", "log", "integer")


def numeric_variable(path: str, axis: AxisPath, raw: Any, source: str, key: str) -> Variable:
    """``{from, to}`` (+ ``step``, ``log``, ``integer``) or ``{choice: [values]}`` of a number path."""
    if not axis.numeric:
        raise TailrightInputError(f"{path!r} is not a number: give {{choice: [...]}}", source=source, key=key)
    if isinstance(raw, list) or (isinstance(raw, Mapping) and "choice" in raw):
        items = raw if isinstance(raw, list) else raw["choice"]
        if isinstance(raw, Mapping) and set(raw) != {"choice"}:
            raise TailrightInputError("a choice takes no other keys", source=source, key=key)
        if not isinstance(items, list) or not items:
            raise TailrightInputError("expected a non-empty list of values", source=source, key=f"{key}.choice")
        values = [axis.parse(v, source=source, key=f"{key}.choice[{i}]") for i, v in enumerate(items)]
        if len(set(values)) != len(values):
            raise TailrightInputError("a value is listed twice", source=source, key=f"{key}.choice")
        return Variable(path, axis, choices=tuple(values))
    if not isinstance(raw, Mapping):
        raise TailrightInputError(
            f"expected a range {{from, to}} (optional step, log, integer) or {{choice: [...]}}, got {raw!r}",
            source=source,
            key=key,
        )
    for k in raw:
        if k not in RANGE_KEYS:
            close = difflib.get_close_matches(str(k), RANGE_KEYS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise TailrightInputError(
                f"unknown range key{hint}; a range is {{from, to}} with optional step, log, integer",
                source=source,
                key=f"{key}.{k}",
            )
    for k in ("from", "to"):
        if k not in raw:
            raise TailrightInputError("missing range key; a range is {from, to}", source=source, key=f"{key}.{k}")
    low = float(axis.parse(raw["from"], source=source, key=f"{key}.from"))
    high = float(axis.parse(raw["to"], source=source, key=f"{key}.to"))
    if not high > low:
        raise TailrightInputError(
            f"empty range: from ({raw['from']}) must be below to ({raw['to']}); a fixed value goes in set:",
            source=source,
            key=key,
        )
    for flag in ("log", "integer"):
        if flag in raw and not isinstance(raw[flag], bool):
            raise TailrightInputError(f"expected true or false, got {raw[flag]!r}", source=source, key=f"{key}.{flag}")
    log, integer = bool(raw.get("log", False)), bool(raw.get("integer", False))
    if integer:
        if axis.dimension is not None:
            raise TailrightInputError(
                f"{path!r} has a unit: integer ranges are for plain numbers (use step:)",
                source=source,
                key=f"{key}.integer",
            )
        if not (low.is_integer() and high.is_integer()):
            raise TailrightInputError("an integer range needs whole-number bounds", source=source, key=key)
    if log and low <= 0:
        raise TailrightInputError("a log range needs a positive from", source=source, key=f"{key}.from")
    step = None
    if "step" in raw:
        if log:
            raise TailrightInputError("a range takes step or log, not both", source=source, key=f"{key}.step")
        step = float(axis.parse(raw["step"], source=source, key=f"{key}.step"))
        if not step > 0:
            raise TailrightInputError("expected a positive step", source=source, key=f"{key}.step")
        count = (high - low) / step
        if abs(count - round(count)) > 1e-9 * max(1.0, count) or (integer and not step.is_integer()):
            raise TailrightInputError(
                f"the step must divide the range ({raw['from']} to {raw['to']}) into whole steps",
                source=source,
                key=f"{key}.step",
            )
    elif integer:
        step = 1.0
    return Variable(path, axis, low=low, high=high, step=step, log=log, integer=integer)


def si_axes(axes: Mapping[str, Any], variables: Sequence[Variable]) -> dict[str, Any]:
    """The sweep axes with numeric variables as their SI bounds written back with SI units, so the
    sweep parser re-reads exactly the values validated here."""
    from tailright.units import DIMENSIONS

    result = dict(axes)
    for variable in variables:
        if variable.is_choice and variable.axis.profile:
            continue
        if variable.is_choice:
            values = list(variable.choices)
        else:
            assert variable.low is not None and variable.high is not None  # a range has both ends
            values = [variable.low, variable.high]
        dimension = variable.axis.dimension
        if dimension is None:
            result[variable.path] = values
        else:
            unit = DIMENSIONS[dimension][0]
            result[variable.path] = [f"{float(v)!r} {unit}" for v in values]
    return result


__all__ = [
    "CHOICE_KINDS",
    "RANGE_KEYS",
    "Variable",
    "choice_names",
    "numeric_variable",
    "parse_variables",
    "profile_names",
    "si_axes",
]
