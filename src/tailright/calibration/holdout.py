"""Held-out predictions: parameter draws from the fit, propagated through the held-out experiments
(see :mod:`tailright.calibration.fit` for the rule)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from tailright.calibration.model import Runner, predict
from tailright.calibration.records import Estimate, HeldOut
from tailright.calibration.spec import CalibrationSpec, Experiment

Z_95 = 1.959963984540054
"""The standard normal's 97.5 % quantile (the measured mean's interval; the fit's Wald intervals without an
estimated noise)."""


def draws(
    spec: CalibrationSpec, estimates: Sequence[Estimate], cov: Any, count: int, seed: int
) -> list[dict[str, float]]:
    """``count`` parameter draws (name -> SI), see the module docstring."""
    import numpy as np

    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(0xCA11,)))
    wald = [k for k, e in enumerate(estimates) if e.interval == "wald" and e.sd is not None and math.isfinite(e.sd)]
    out = []
    mean = np.array([estimates[k].best for k in wald])
    sub = cov[np.ix_(wald, wald)] if wald else np.zeros((0, 0))
    for _ in range(count):
        draw: dict[str, float] = {}
        if wald:
            for _attempt in range(100):
                x = rng.multivariate_normal(mean, sub, method="eigh")
                if all(estimates[k].parameter.low <= x[j] <= estimates[k].parameter.high for j, k in enumerate(wald)):
                    break
            for j, k in enumerate(wald):
                p = estimates[k].parameter
                draw[p.name] = float(min(max(x[j], p.low), p.high))
        for k, e in enumerate(estimates):
            if k not in wald:
                draw[e.parameter.name] = float(rng.uniform(e.ci_low, e.ci_high))
        out.append(draw)
    return out


def experiment_values(spec: CalibrationSpec, experiment: Experiment, values: Mapping[str, float]) -> dict[str, float]:
    """``experiment``'s fitted paths from parameter values by name; a parameter not in ``values`` (a held-out
    experiment's own) at its profile value."""
    out = {}
    for path in experiment.paths:
        own = next((p for p in spec.parameters if p.path == path and p.experiment == experiment.name), None)
        shared = next((p for p in spec.parameters if p.path == path and p.experiment is None), None)
        parameter = own or shared
        assert parameter is not None
        out[path] = values.get(parameter.name, parameter.nominal)
    return out


def predict_held_out(
    spec: CalibrationSpec,
    experiments: Sequence[Experiment],
    estimates: Sequence[Estimate],
    cov: Any,
    runner: Runner,
    seed: int,
    drawn: Sequence[Mapping[str, float]] | None = None,
) -> list[HeldOut]:
    import numpy as np

    if not experiments:
        return []
    best = {e.parameter.name: e.best for e in estimates}
    drawn_values = list(drawn) if drawn is not None else draws(spec, estimates, cov, spec.settings.draws, seed)
    requests = [(e, experiment_values(spec, e, best)) for e in experiments]
    requests += [(e, experiment_values(spec, e, d)) for d in drawn_values for e in experiments]
    predictions = predict(requests, runner, traces=False)
    n = len(experiments)
    out = []
    for j, e in enumerate(experiments):
        at_best = predictions[j]
        runs = [predictions[n + i * n + j] for i in range(len(drawn_values))]
        times = np.array([p.time_ms for p in runs if p.time_ms is not None])
        success = float(np.mean([p.success_probability for p in runs])) if runs else at_best.success_probability
        low = high = None
        centre = at_best.time_ms if at_best.time_ms is not None else (float(np.median(times)) if len(times) else None)
        if centre is not None and len(times):
            q_low, q_high = np.quantile(times, [0.025, 0.975])
            se = 0.0
            if e.times.sd_ms is not None and e.times.timed:
                se = Z_95 * e.times.sd_ms / math.sqrt(e.times.timed)
            low = centre - math.hypot(max(0.0, centre - float(q_low)), se)
            high = centre + math.hypot(max(0.0, float(q_high) - centre), se)
        out.append(
            HeldOut(
                e.name,
                e.times.mean_ms,
                e.times.sd_ms,
                e.times.timed,
                e.times.successes,
                e.times.trials,
                centre,
                low,
                high,
                success,
                len(drawn_values),
            )
        )
    return out


__all__ = ["draws", "experiment_values", "predict_held_out"]
