"""``--posterior N``: an MCMC posterior of the fitted parameters (emcee's affine-invariant ensemble sampler).

For non-Gaussian cases, where the Jacobian's ellipse misleads: a ridge (two parameters that trade off), an interval
against a bound, a parameter the data barely see. The posterior is the likelihood of
:mod:`tailright.calibration.fit` (``exp(-deviance / 2)``, the same residuals and robust loss) times a flat prior on
the bounds, in the coordinates scaled to the bounds. The walkers (``max(16, 4 P)`` of them) start around the
optimum, spread as the fit's covariance says (a flat direction: uniform over its bounds); every step evaluates all
walkers as one batch of simulations (``vectorize=True``, through the sweep's batch path). The first
:data:`BURN_FRACTION` of the steps (at least :data:`MIN_BURN`) are discarded; what is left is the ``N`` samples
(rounded up to whole steps).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from tailright.calibration.spec import Parameter
from tailright.errors import TailrightInputError

MIN_BURN = 100
BURN_FRACTION = 0.5
BALL = 1e-3
"""The walkers' initial spread around the optimum, as a fraction of each range."""


@dataclass(frozen=True)
class Posterior:
    """Posterior samples (SI, one row per sample, columns in ``parameters``' order) and the sampler's health."""

    parameters: tuple[Parameter, ...]
    samples: Any
    acceptance_fraction: float
    walkers: int
    steps: int
    burn: int

    def quantiles(self, k: int) -> tuple[float, float, float]:
        """(2.5 %, 50 %, 97.5 %) of parameter ``k``."""
        import numpy as np

        low, median, high = np.quantile(self.samples[:, k], [0.025, 0.5, 0.975])
        return float(low), float(median), float(high)

    def draws(self, count: int, seed: int) -> list[dict[str, float]]:
        """``count`` samples (name -> SI) for predictions, drawn without replacement where there are enough."""
        import numpy as np

        rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0xE3CEE,)))
        rows = rng.choice(len(self.samples), size=count, replace=count > len(self.samples))
        return [{p.name: float(self.samples[r, k]) for k, p in enumerate(self.parameters)} for r in rows]


def emcee_module() -> Any:
    try:
        import emcee
    except ImportError:
        raise TailrightInputError(
            "the MCMC posterior needs emcee: pip install 'tailright[calibrate]' (make installs it)",
            source="--posterior",
        ) from None
    return emcee


def sample_posterior(objective: Any, u_best: Sequence[float], cov: Any, samples: int, seed: int) -> Posterior:
    """``samples`` posterior samples of ``objective``'s parameters, starting around ``u_best`` (scaled) with the
    fit's SI covariance ``cov``."""
    import numpy as np

    emcee = emcee_module()
    free: tuple[Parameter, ...] = tuple(objective.free)
    dimension = len(free)
    walkers = max(16, 4 * dimension)
    kept = max(1, math.ceil(samples / walkers))
    burn = max(MIN_BURN, math.ceil(kept * BURN_FRACTION / (1.0 - BURN_FRACTION)))
    best = np.asarray(u_best, dtype=float)

    def log_probability(points: Any) -> Any:
        points = np.atleast_2d(points)
        inside = np.all((points >= 0.0) & (points <= 1.0), axis=1)
        out = np.full(len(points), -np.inf)
        if inside.any():
            evaluated = objective.evaluate([p for p in points[inside]])
            out[inside] = [-0.5 * objective.cost(r) for r, _ in evaluated]
        return out

    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0xE3CE,)))
    scale = np.array([p.high - p.low for p in free])
    sd = np.sqrt(np.diag(np.asarray(cov, dtype=float))) / scale if len(free) else np.zeros(0)
    start = np.empty((walkers, dimension))
    for k in range(dimension):
        if math.isfinite(sd[k]) and sd[k] > 0:
            start[:, k] = best[k] + 0.5 * sd[k] * rng.standard_normal(walkers)
        else:
            start[:, k] = rng.uniform(0.0, 1.0, walkers)
    start = np.clip(start + BALL * rng.standard_normal((walkers, dimension)), 0.0, 1.0)
    sampler = emcee.EnsembleSampler(walkers, dimension, log_probability, vectorize=True)
    sampler.random_state = np.random.RandomState(seed).get_state()
    sampler.run_mcmc(start, burn + kept, progress=False)
    chain = sampler.get_chain(discard=burn, flat=True)[: max(samples, 1)]
    low = np.array([p.low for p in free])
    return Posterior(free, low + chain * scale, float(np.mean(sampler.acceptance_fraction)), walkers, kept, burn)


__all__ = ["Posterior", "sample_posterior"]
