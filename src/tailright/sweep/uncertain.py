"""Distributions of uncertain inputs: parse them from a spec, draw them reproducibly (pure, no profiles).

A sweep spec's ``uncertain:`` block maps parameter paths to distributions (``{dist: normal,
mean: 1.2, std: 0.12}``); :func:`parse_distribution` validates one, with the path's own value
parser (units: ``7 cm``) passed in, and :func:`draw` gives its values for trials ``0 .. n-1``.

Distributions (:data:`DISTRIBUTIONS`: the keys each one takes; the values are in the path's units):

``normal {mean, std}``
    ``std > 0``.
``truncnormal {mean, std, low, high}``
    the normal restricted to ``[low, high]`` (``low < high``); ``mean`` and ``std`` are those
    of the parent normal, not of the truncated one.
``uniform {low, high}``
    ``low < high``.
``lognormal {median, sigma}``
    ``ln(value)`` is normal with mean ``ln(median)`` and standard deviation ``sigma``
    (dimensionless: ``sigma: 0.1`` is a spread of about 10 %); ``median > 0``, ``sigma > 0``.
    The same ``sigma`` as numpy's ``lognormal`` and scipy's ``lognorm(s=sigma, scale=median)``.
``integers {low, high}``
    whole numbers ``low .. high``, both included, each equally likely (``low < high``).
``choice {values, weights}``
    one of ``values`` (numbers with units, or profile names such as surfaces); ``weights``
    (optional, non-negative, not all zero) are relative, equal when left out.

Seeding (the one rule): the values of one path are the inverse CDF of a stream of uniforms
``u_k`` in ``(0, 1)``, ``k`` the trial, drawn by ``numpy.random.default_rng`` from
``SeedSequence(seed, spawn_key=path_key(path))``. So trial ``k`` of a path has the same value

* in every process, on any number of jobs or on Dask (the draws are made where the spec is
  expanded, never in the workers);
* for every design point of a sweep (common random numbers: designs are compared on the same
  draws, and adding a design point changes no other point's draws);
* whatever the number of trials (trial ``k`` is the ``k``-th uniform of its stream) and whatever
  other paths are uncertain (each path has its own stream).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tailright.errors import TailrightInputError

DISTRIBUTIONS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "normal": (("mean", "std"), ()),
    "truncnormal": (("mean", "std", "low", "high"), ()),
    "uniform": (("low", "high"), ()),
    "lognormal": (("median", "sigma"), ()),
    "integers": (("low", "high"), ()),
    "choice": (("values",), ("weights",)),
}
"""Distribution name -> (required keys, optional keys), besides ``dist``."""

CONTINUOUS: tuple[str, ...] = ("normal", "truncnormal", "uniform", "lognormal")
"""The distributions of real numbers (a numeric path only)."""

TAIL_PROBABILITY = 1e-6
"""The ends of an unbounded distribution checked for physical values: its ``1e-6`` and ``1 - 1e-6``
quantiles (:meth:`Distribution.ends`)."""

_U_BITS = 52


@dataclass(frozen=True)
class Distribution:
    """One parsed distribution: ``kind`` (:data:`DISTRIBUTIONS`) and its parameters, in SI units."""

    kind: str
    params: tuple[tuple[str, float], ...] = ()
    values: tuple[Any, ...] = ()
    """``choice``: the values (SI floats or names)."""
    weights: tuple[float, ...] = ()
    """``choice``: the probabilities, normalised to sum to 1."""

    def __getitem__(self, name: str) -> float:
        return dict(self.params)[name]

    @property
    def integer(self) -> bool:
        """Whether the values are whole numbers (``integers``)."""
        return self.kind == "integers"

    def ppf(self, u: Any) -> list[Any]:
        """The values at the uniforms ``u`` (a float array in ``(0, 1)``): the inverse CDF."""
        import numpy as np
        from scipy.special import ndtri

        u = np.asarray(u, dtype=np.float64)
        if self.kind == "normal":
            return (self["mean"] + self["std"] * ndtri(u)).tolist()
        if self.kind == "truncnormal":
            from scipy.stats import truncnorm

            mean, std = self["mean"], self["std"]
            a, b = (self["low"] - mean) / std, (self["high"] - mean) / std
            values = truncnorm.ppf(u, a, b, loc=mean, scale=std)
            return np.clip(values, self["low"], self["high"]).tolist()  # (rounding at the ends only)
        if self.kind == "uniform":
            return (self["low"] + (self["high"] - self["low"]) * u).tolist()
        if self.kind == "lognormal":
            return (self["median"] * np.exp(self["sigma"] * ndtri(u))).tolist()
        if self.kind == "integers":
            low, high = int(self["low"]), int(self["high"])
            return np.minimum(low + np.floor(u * (high - low + 1)), high).astype(np.int64).tolist()
        cumulative = np.cumsum(self.weights)
        index = np.minimum(np.searchsorted(cumulative, u * cumulative[-1], side="right"), len(self.values) - 1)
        return [self.values[i] for i in index.tolist()]

    def ends(self) -> list[Any]:
        """The values a physical check looks at: the ends of the support (bounded distributions), the
        :data:`TAIL_PROBABILITY` quantiles (normal, lognormal), or every value (choice)."""
        if self.kind in ("normal", "lognormal"):
            return self.ppf([TAIL_PROBABILITY, 1.0 - TAIL_PROBABILITY])
        if self.kind == "choice":
            return list(dict.fromkeys(self.values))
        if self.kind == "integers":
            return [int(self["low"]), int(self["high"])]
        return [self["low"], self["high"]]

    def canonical(self) -> dict[str, Any]:
        """Plain data that defines the distribution (for fingerprints and metadata)."""
        data: dict[str, Any] = {"dist": self.kind, **dict(self.params)}
        if self.kind == "choice":
            data.update(values=list(self.values), weights=list(self.weights))
        return data


def path_key(path: str) -> tuple[int, ...]:
    """The ``spawn_key`` of a path's stream: its name's SHA-256 as four 32-bit words."""
    digest = hashlib.sha256(path.encode("utf-8")).digest()
    return tuple(int.from_bytes(digest[i : i + 4], "little") for i in range(0, 16, 4))


def uniforms(seed: int, path: str, n: int) -> Any:
    """The first ``n`` uniforms of ``path``'s stream, in the open interval ``(0, 1)``.

    ``(j + 0.5) / 2**52`` for whole numbers ``j`` drawn below ``2**52`` (exact in float64, never 0 or 1,
    so the inverse CDF is finite); the ``k``-th does not depend on ``n``.
    """
    import numpy as np

    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=path_key(path)))
    bits = rng.integers(0, 2**_U_BITS, size=n, dtype=np.int64)
    return (bits.astype(np.float64) + 0.5) * 2.0**-_U_BITS


def draw(distribution: Distribution, seed: int, path: str, n: int) -> list[Any]:
    """The values of trials ``0 .. n-1`` of ``path`` (see the module docstring for the seeding rule)."""
    return distribution.ppf(uniforms(seed, path, n))


@dataclass(frozen=True)
class Trials:
    """``samples`` trials of the distributions of ``paths``, seeded by ``seed`` (the spec's ``uncertain:``)."""

    paths: tuple[str, ...]
    distributions: tuple[Distribution, ...]
    samples: int
    seed: int

    def columns(self, trials: Any) -> list[list[Any]]:
        """The values of each path at ``trials`` (an int array of trial numbers)."""
        index = trials.tolist()
        return [[column[k] for k in index] for column in self._draws]

    @property
    def _draws(self) -> list[list[Any]]:
        cached = self.__dict__.get("_cached")
        if cached is None:
            cached = [draw(d, self.seed, p, self.samples) for p, d in zip(self.paths, self.distributions, strict=True)]
            object.__setattr__(self, "_cached", cached)
        return cached

    def __getstate__(self) -> dict[str, Any]:  # (the draws stay in the parent: workers get values)
        return {k: v for k, v in self.__dict__.items() if k != "_cached"}

    def canonical(self) -> dict[str, Any]:
        """Plain data that defines the trials."""
        return {
            "samples": self.samples,
            "seed": self.seed,
            "distributions": {p: d.canonical() for p, d in zip(self.paths, self.distributions, strict=True)},
        }


def parse_distribution(
    raw: Any,
    *,
    parse_value: Callable[[Any, str], Any],
    numeric: bool,
    integer_only: bool = False,
    source: str | None,
    key: str,
) -> Distribution:
    """Validate one distribution mapping.

    ``parse_value(value, key)`` turns one spec value (``7 cm``, a name) into its SI float (or name);
    ``numeric``: whether the path takes numbers (else only ``choice``); ``integer_only``: whether it
    takes whole numbers only (``integers`` or ``choice``). Errors name ``source`` and the key.
    """
    if not isinstance(raw, Mapping):
        raise TailrightInputError(
            f"expected a distribution such as {{dist: normal, mean: .., std: ..}}, got {raw!r}", source=source, key=key
        )
    kind = raw.get("dist")
    if kind is None:
        raise TailrightInputError(
            f"missing key dist (one of {', '.join(DISTRIBUTIONS)})", source=source, key=f"{key}.dist"
        )
    if kind not in DISTRIBUTIONS:
        import difflib

        close = difflib.get_close_matches(str(kind), DISTRIBUTIONS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise TailrightInputError(
            f"unknown distribution {kind!r}{hint}; known: {', '.join(DISTRIBUTIONS)}", source=source, key=f"{key}.dist"
        )
    required, optional = DISTRIBUTIONS[kind]
    shape = "{" + ", ".join(("dist", *required, *(f"[{o}]" for o in optional))) + "}"
    for name in raw:
        if name != "dist" and name not in required and name not in optional:
            raise TailrightInputError(f"unknown key for {kind}; it takes {shape}", source=source, key=f"{key}.{name}")
    for name in required:
        if name not in raw:
            raise TailrightInputError(f"missing key for {kind}; it takes {shape}", source=source, key=f"{key}.{name}")
    if kind != "choice" and not numeric:
        raise TailrightInputError(
            "this path takes names, not numbers: use {dist: choice, values: [..]}", source=source, key=f"{key}.dist"
        )
    if integer_only and kind in CONTINUOUS:
        raise TailrightInputError(
            "this path takes whole numbers: use integers or choice", source=source, key=f"{key}.dist"
        )
    if kind == "choice":
        return _choice(raw, parse_value, source, key)
    params: dict[str, float] = {}
    for name in required:
        if (kind == "lognormal" and name == "sigma") or kind == "integers":
            value = raw[name]
            whole = kind == "integers"
            if isinstance(value, bool) or not isinstance(value, int if whole else (int, float)):
                what = "a whole number" if whole else "a plain number (the standard deviation of ln(value))"
                raise TailrightInputError(f"expected {what}, got {value!r}", source=source, key=f"{key}.{name}")
            params[name] = float(value)
        else:
            params[name] = float(parse_value(raw[name], f"{key}.{name}"))
        if not math.isfinite(params[name]):
            raise TailrightInputError(f"expected a finite value, got {raw[name]!r}", source=source, key=f"{key}.{name}")
    for name in ("std", "sigma", "median"):
        if name in params and not params[name] > 0:
            raise TailrightInputError(f"{name} must be positive, got {raw[name]!r}", source=source, key=f"{key}.{name}")
    if "low" in params and not params["high"] > params["low"]:
        raise TailrightInputError(
            f"high must exceed low (got {raw['low']!r} .. {raw['high']!r})", source=source, key=f"{key}.high"
        )
    return Distribution(kind, tuple(params.items()))


def _choice(
    raw: Mapping[str, Any], parse_value: Callable[[Any, str], Any], source: str | None, key: str
) -> Distribution:
    values = raw["values"]
    if not isinstance(values, list) or not values:
        raise TailrightInputError(
            f"expected a non-empty list of values, got {values!r}", source=source, key=f"{key}.values"
        )
    parsed = tuple(parse_value(v, f"{key}.values[{i}]") for i, v in enumerate(values))
    weights = raw.get("weights")
    if weights is None:
        weights = [1.0] * len(values)
    if not isinstance(weights, list) or len(weights) != len(values):
        raise TailrightInputError(
            f"expected a list of {len(values)} weights (one per value), got {weights!r}",
            source=source,
            key=f"{key}.weights",
        )
    for i, w in enumerate(weights):
        if isinstance(w, bool) or not isinstance(w, (int, float)) or not (math.isfinite(w) and w >= 0):
            raise TailrightInputError(
                f"expected a non-negative number, got {w!r}", source=source, key=f"{key}.weights[{i}]"
            )
    total = float(sum(weights))
    if not total > 0:
        raise TailrightInputError("the weights must not all be zero", source=source, key=f"{key}.weights")
    return Distribution("choice", values=parsed, weights=tuple(float(w) / total for w in weights))


def parse_samples(value: Any, *, source: str | None, key: str = "samples") -> int:
    """``samples:``, the trials per design point: a whole number >= 1."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise TailrightInputError(f"expected a whole number of trials >= 1, got {value!r}", source=source, key=key)
    return value


def parse_seed(value: Any, *, source: str | None, key: str = "seed") -> int:
    """``seed:``: a non-negative whole number."""
    if isinstance(value, bool) or not isinstance(value, int) or value < 0:
        raise TailrightInputError(f"expected a non-negative whole number, got {value!r}", source=source, key=key)
    return value


def wilson_interval(
    successes: Sequence[int] | Any, trials: Sequence[int] | Any, z: float = 1.959963984540054
) -> tuple[Any, Any]:
    """The Wilson score interval of a binomial proportion (95 % for the default ``z``), elementwise.

    ``(p + z²/2n ± z sqrt(p(1-p)/n + z²/4n²)) / (1 + z²/n)`` with ``p = successes / trials``; NaN where
    ``trials`` is 0.
    """
    import numpy as np

    s = np.asarray(successes, dtype=np.float64)
    n = np.asarray(trials, dtype=np.float64)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = s / n
        denominator = 1.0 + z * z / n
        centre = (p + z * z / (2 * n)) / denominator
        half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denominator
        low, high = np.clip(centre - half, 0.0, 1.0), np.clip(centre + half, 0.0, 1.0)
    return low, high


__all__ = [
    "CONTINUOUS",
    "DISTRIBUTIONS",
    "TAIL_PROBABILITY",
    "Distribution",
    "Trials",
    "draw",
    "parse_distribution",
    "parse_samples",
    "parse_seed",
    "path_key",
    "uniforms",
    "wilson_interval",
]
