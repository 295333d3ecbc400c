"""Sobol' indices: the Saltelli design and the estimators, through SALib (pure: arrays in, dataclasses out).

* :func:`design` draws the Saltelli/Sobol' sample of a :class:`Problem` (SALib's ``sobol`` sampler,
  scrambled and seeded): ``N * (D + 2)`` rows, or ``N * (2 D + 2)`` with second-order indices.
* :func:`indices` estimates the first-order (``S1``) and total (``ST``) indices of one output over
  that design, with bootstrap confidence intervals (SALib's ``sobol`` analyser: Saltelli 2010 and
  Jansen estimators), and ``S2`` with ``second_order``.

SALib's estimators need the complete design: every row, in the sampler's order. A value that is not
finite is refused here (:class:`IncompleteDesign`) rather than dropped; the caller says which points
they are. No file, table or terminal here: :mod:`tailright.sensitivity.run` evaluates the design.

SALib is the ``sensitivity`` extra, imported only when a function runs; without it the functions
raise a one-line :class:`~tailright.errors.TailrightInputError` with the install hint.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

from tailright.errors import TailrightInputError

INSTALL_HINT = "global sensitivity needs SALib: pip install 'tailright[sensitivity]'"
CONF_LEVEL = 0.95
"""Confidence level of the bootstrap intervals (``S1_conf`` is the half-width)."""
DEFAULT_RESAMPLES = 1000
"""Bootstrap resamples of the intervals (SALib's default is 100; 1000 costs milliseconds here)."""


class IncompleteDesign(ValueError):
    """An output has no finite value at ``rows`` (positions in the design)."""

    def __init__(self, rows: Sequence[int]):
        self.rows = list(rows)
        super().__init__(f"{len(self.rows)} rows of the design have no finite value")


@dataclass(frozen=True)
class Problem:
    """The input space: one uniform range per parameter path (SI bounds)."""

    paths: tuple[str, ...]
    lows: tuple[float, ...]
    highs: tuple[float, ...]

    def salib(self) -> dict[str, Any]:
        """SALib's problem dictionary."""
        return {
            "num_vars": len(self.paths),
            "names": list(self.paths),
            "bounds": [[lo, hi] for lo, hi in zip(self.lows, self.highs, strict=True)],
        }


def is_power_of_two(n: int) -> bool:
    return n >= 1 and n & (n - 1) == 0


def design_size(dimensions: int, samples: int, second_order: bool) -> int:
    """Rows of the Saltelli design: ``N (D + 2)``, or ``N (2 D + 2)`` with second-order indices."""
    return samples * (2 * dimensions + 2 if second_order else dimensions + 2)


def design(problem: Problem, samples: int, *, second_order: bool = False, seed: int = 0) -> Any:
    """The Saltelli design (an array of ``design_size`` rows, one column per path, SI values)."""
    if not is_power_of_two(samples):
        raise ValueError(f"the base sample size must be a power of two, got {samples}")
    sample = _salib("sample")
    return sample.sample(problem.salib(), samples, calc_second_order=second_order, scramble=True, seed=seed)


@dataclass(frozen=True)
class PathIndices:
    """The indices of one parameter path for one output (``None``: undefined, a constant output)."""

    S1: float | None
    S1_conf: float | None
    ST: float | None
    ST_conf: float | None

    def as_dict(self) -> dict[str, float | None]:
        return {"S1": self.S1, "S1_conf": self.S1_conf, "ST": self.ST, "ST_conf": self.ST_conf}


@dataclass(frozen=True)
class OutputIndices:
    """The indices of one output: per path, and the output's spread over the design."""

    output: str
    paths: dict[str, PathIndices]
    mean: float
    std: float
    second_order: dict[tuple[str, str], tuple[float | None, float | None]] = field(default_factory=dict)
    """``(path_a, path_b) -> (S2, S2_conf)`` when the design has the second-order rows."""

    @property
    def constant(self) -> bool:
        """Whether the output takes one value over the whole design (no variance to apportion)."""
        return self.std == 0.0

    def ranked(self) -> list[tuple[str, PathIndices]]:
        """Paths by total index, largest first (then by first-order index, then by name)."""

        def key(item: tuple[str, PathIndices]) -> tuple[float, float, str]:
            _, values = item
            return (
                -(values.ST if values.ST is not None else -math.inf),
                -(values.S1 if values.S1 is not None else -math.inf),
                item[0],
            )

        return sorted(self.paths.items(), key=key)

    def s1_sum(self) -> tuple[float, float] | None:
        """The sum of the first-order indices and its half-width (the conf values added in quadrature)."""
        if self.constant:
            return None
        pairs = [(v.S1, v.S1_conf) for v in self.paths.values() if v.S1 is not None and v.S1_conf is not None]
        return sum(s1 for s1, _ in pairs), math.sqrt(sum(conf**2 for _, conf in pairs))


def indices(
    problem: Problem,
    output: str,
    values: Any,
    *,
    second_order: bool = False,
    resamples: int = DEFAULT_RESAMPLES,
    seed: int = 0,
) -> OutputIndices:
    """Sobol' indices of ``output`` (``values``: one per design row, in the design's order).

    Raises :class:`IncompleteDesign` when a value is not finite (SALib would return NaN for every
    index). A constant output has no variance: its indices are undefined (``None``), not zero.
    """
    import numpy as np

    y = np.asarray(values, dtype=float)
    bad = np.flatnonzero(~np.isfinite(y))
    if bad.size:
        raise IncompleteDesign(bad.tolist())
    mean, std = float(y.mean()), float(y.std())
    if std == 0.0:
        empty = PathIndices(None, None, None, None)
        return OutputIndices(output, dict.fromkeys(problem.paths, empty), mean, 0.0)
    analyze = _salib("analyze")
    found = analyze.analyze(
        problem.salib(),
        y,
        calc_second_order=second_order,
        num_resamples=resamples,
        conf_level=CONF_LEVEL,
        print_to_console=False,
        seed=seed,
    )
    paths = {
        path: PathIndices(*(_number(found[key][j]) for key in ("S1", "S1_conf", "ST", "ST_conf")))
        for j, path in enumerate(problem.paths)
    }
    pairs: dict[tuple[str, str], tuple[float | None, float | None]] = {}
    if second_order:
        for i, a in enumerate(problem.paths):
            for j in range(i + 1, len(problem.paths)):
                pairs[(a, problem.paths[j])] = (_number(found["S2"][i, j]), _number(found["S2_conf"][i, j]))
    return OutputIndices(output, paths, mean, std, pairs)


def _number(value: Any) -> float | None:
    number = float(value)
    return number if math.isfinite(number) else None


def _salib(part: str) -> Any:
    """``SALib.sample.sobol`` or ``SALib.analyze.sobol``, or the install hint."""
    try:
        if part == "sample":
            from SALib.sample import sobol
        else:
            from SALib.analyze import sobol
    except ImportError:
        raise TailrightInputError(INSTALL_HINT) from None
    return sobol


__all__ = [
    "CONF_LEVEL",
    "DEFAULT_RESAMPLES",
    "INSTALL_HINT",
    "IncompleteDesign",
    "OutputIndices",
    "PathIndices",
    "Problem",
    "design",
    "design_size",
    "indices",
    "is_power_of_two",
]
