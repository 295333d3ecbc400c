"""Sensitivity specs: YAML -> a validated :class:`SensitivitySpec` whose design is a sweep.

A spec (``examples/sensitivity.yaml``) is a sweep spec whose axes are ranges without ``num``::

    model: terrestrial
    robot: velociroach
    surface: wood
    options: {flight: paper}
    axes:
      tail.length: {from: 7 cm, to: 11 cm}       # a uniform range, units inside the values
      surface.mu_body: {from: 0.2, to: 0.4}
    samples: 256                                 # SALib's base sample size N: a power of two
    seed: 1                                      # the sampler's scrambling and the bootstrap (default 0)
    second_order: false                          # also S2 (N (2D + 2) points instead of N (D + 2))

``model``, ``robot``, ``surface``, ``profiles``, ``description``, ``set`` and ``options`` are the
sweep's (:mod:`tailright.sweep.spec`) and are validated by the sweep parser itself
(:func:`tailright.sweep.spec.parse_spec`), the ranges' ends as a two-value axis each: the same
paths, units, ``set:`` conflicts and messages. The design (:func:`tailright.sensitivity.indices.design`)
then becomes the sweep's one ``zip`` group of explicit values, so the points run, checkpoint and
resume as any sweep's (:func:`tailright.sweep.run.run_sweep`) and the table records its provenance.

Errors are one line naming the spec file and the key (``sens.yaml: samples: ...``).
"""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.sensitivity.indices import Problem, design, design_size, is_power_of_two
from tailright.sweep.spec import AxisPath, Group, SweepSpec, Values, check_top_keys, parse_spec

SENSITIVITY_KEYS: tuple[str, ...] = ("samples", "seed", "second_order")
"""The keys a sensitivity spec adds to a sweep spec's."""
SHARED_KEYS: tuple[str, ...] = ("model", "robot", "surface", "profiles", "description", "set", "options", "axes")
"""The sweep spec's keys a sensitivity spec takes (not ``sampling``: the design is SALib's)."""
TOP_KEYS: tuple[str, ...] = (*SHARED_KEYS, *SENSITIVITY_KEYS)
RANGE_KEYS: tuple[str, ...] = ("from", "to")
DEFAULT_SEED = 0


@dataclass
class SensitivitySpec:
    """A validated sensitivity spec (:func:`load_sensitivity_spec`, :func:`parse_sensitivity_spec`)."""

    source: str
    base: SweepSpec
    """The sweep parsed from the spec, each range as its two ends (``[from, to]``)."""
    problem: Problem
    samples: int
    seed: int
    second_order: bool
    axes: tuple[AxisPath, ...]

    @property
    def count(self) -> int:
        """Points of the design, without drawing it."""
        return design_size(len(self.axes), self.samples, self.second_order)

    @cached_property
    def design(self) -> Any:
        """The Saltelli design: ``count`` rows, one column per range (SI)."""
        return design(self.problem, self.samples, second_order=self.second_order, seed=self.seed)

    @cached_property
    def sweep(self) -> SweepSpec:
        """The sweep of the design: the base sweep with one ``zip`` group of the design's values."""
        columns = self.design.T.tolist()
        group = Group(self.axes, tuple(Values(items=tuple(column)) for column in columns))
        return dataclasses.replace(self.base, groups=[group])


def load_sensitivity_spec(path: str | Path, *, profiles_dirs: Sequence[str | Path] | None = None) -> SensitivitySpec:
    """Read and validate the spec file ``path`` (errors name the file and the key)."""
    from tailright.profiles.load import display_path, read_yaml

    spec_path = Path(path)
    data = read_yaml(spec_path)
    return parse_sensitivity_spec(
        data,
        source=display_path(spec_path),
        text=spec_path.read_text(encoding="utf-8"),
        base_dir=spec_path.parent,
        profiles_dirs=profiles_dirs,
    )


def parse_sensitivity_spec(
    data: Mapping[str, Any],
    *,
    source: str = "<spec>",
    text: str = "",
    base_dir: Path | None = None,
    profiles_dirs: Sequence[str | Path] | None = None,
) -> SensitivitySpec:
    """Validate a spec mapping (see the module docstring)."""
    if isinstance(data, Mapping) and "sampling" in data:
        raise TailrightInputError(
            "a sensitivity spec draws its own design (SALib's Saltelli sample): give ranges under axes: "
            "and the base sample size as samples:",
            source=source,
            key="sampling",
        )
    check_top_keys(data, TOP_KEYS, source)
    samples = data.get("samples")
    if samples is None:
        raise TailrightInputError(
            "missing key: the base sample size N (a power of two, e.g. 256)", source=source, key="samples"
        )
    if isinstance(samples, bool) or not isinstance(samples, int) or not is_power_of_two(samples):
        raise TailrightInputError(
            f"expected a power of two (SALib's Sobol' design: 64, 128, 256, ...), got {samples!r}",
            source=source,
            key="samples",
        )
    seed = data.get("seed", DEFAULT_SEED)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise TailrightInputError(f"expected a non-negative whole number, got {seed!r}", source=source, key="seed")
    second_order = data.get("second_order", False)
    if not isinstance(second_order, bool):
        raise TailrightInputError(f"expected true or false, got {second_order!r}", source=source, key="second_order")

    raw_axes = data.get("axes")
    if not isinstance(raw_axes, Mapping) or not raw_axes:
        raise TailrightInputError(
            "expected a mapping of parameter paths to ranges {from, to}", source=source, key="axes"
        )
    ends: dict[str, list[Any]] = {}
    for name, value in raw_axes.items():
        key = f"axes.{name}"
        if str(name).startswith("zip"):
            raise TailrightInputError(
                "a sensitivity spec takes ranges {from, to}, not zip groups", source=source, key=key
            )
        if not isinstance(value, Mapping):
            raise TailrightInputError(f"expected a range {{from, to}}, got {value!r}", source=source, key=key)
        for k in value:
            if k not in RANGE_KEYS:
                close = difflib.get_close_matches(str(k), RANGE_KEYS, n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise TailrightInputError(
                    f"unknown range key{hint}; a range is {{from, to}}", source=source, key=f"{key}.{k}"
                )
        for k in RANGE_KEYS:
            if k not in value:
                raise TailrightInputError("missing range key; a range is {from, to}", source=source, key=f"{key}.{k}")
        ends[str(name)] = [value["from"], value["to"]]

    sweep_data = {k: v for k, v in data.items() if k in SHARED_KEYS}
    sweep_data["axes"] = ends
    try:
        base = parse_spec(sweep_data, source=source, text=text, base_dir=base_dir, profiles_dirs=profiles_dirs)
    except TailrightInputError as exc:
        raise _range_keys(exc) from None

    axes, lows, highs = [], [], []
    for group in base.groups:
        (axis,), (values,) = group.paths, group.values
        key = f"axes.{axis.path}"
        if not axis.numeric:
            raise TailrightInputError(f"{axis.path!r} is not a number, so it has no range", source=source, key=key)
        low, high = (float(v) for v in values.items or ())
        if not high > low:
            raise TailrightInputError(
                f"empty range: from must be below to; a fixed value goes in set: (got {raw_axes[axis.path]!r})",
                source=source,
                key=key,
            )
        axes.append(axis)
        lows.append(low)
        highs.append(high)
    problem = Problem(tuple(a.path for a in axes), tuple(lows), tuple(highs))
    return SensitivitySpec(source, base, problem, samples, seed, second_order, tuple(axes))


def _range_keys(exc: TailrightInputError) -> TailrightInputError:
    """A sweep-parser error on a range's end (``axes.tail.length[0]``) named as the spec names it (``.from``)."""
    key = exc.key or ""
    for index, name in (("[0]", ".from"), ("[1]", ".to")):
        if key.startswith("axes.") and key.endswith(index):
            key = key[: -len(index)] + name
    return type(exc)(exc.message, source=exc.source, key=key or None)


__all__ = [
    "DEFAULT_SEED",
    "SENSITIVITY_KEYS",
    "TOP_KEYS",
    "SensitivitySpec",
    "load_sensitivity_spec",
    "parse_sensitivity_spec",
]
