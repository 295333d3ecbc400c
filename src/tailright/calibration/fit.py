"""The fit: maximum likelihood with ``scipy.optimize.least_squares``, intervals, held-out predictions.

**Likelihood.** The model is deterministic at given parameters; what scatters from trial to trial is treated
as measurement noise, Gaussian and independent. The residuals, each standardised by its noise, are

* per righted trial ``(t_i - t(θ)) / s_e``, ``s_e`` the experiment's sample standard deviation of its trial times
  (a published summary: one residual ``(mean - t(θ)) / (sd / sqrt(n))``, the same information), or the
  experiments' pooled sd (``fit.noise``: ``auto`` pools unless Bartlett's test rejects equal variances; see
  :func:`_time_noise`). A model that does not right has no
  time: it is taken as ``max_time`` (3 s), a residual no fit accepts;
* per telemetry sample ``(θ_b(t_k; θ) - θ_b,k) / σ_e``, the simulated body angle interpolated at the sample's
  time from the swing start. ``σ_e`` (``angle_sd:``), when not given, is estimated: a first fit with 2°, then
  the RMS of that fit's angle residuals, and the fit again from there (feasible generalised least squares);
* for a Monte-Carlo experiment (``uncertain:``), the binomial deviance residual of its success count against the
  model's success probability over its trials (smoothed: ``(k + 1/2) / (N + 1)``). A count of trials is a step
  function of the parameters: it steers the starts and the profile likelihood, not the gradient steps.

**Optimisation.** In coordinates scaled to the bounds (``u = (x - from) / (to - from)`` in ``[0, 1]``),
``least_squares(method="trf")`` with the spec's robust loss (default ``soft_l1``, ``f_scale`` 3 standard
deviations: a Gaussian residual weighs as in least squares, an outlier much less). Residuals jump where the
sequence of contact modes changes, so: multiple starts (a scrambled Sobol' sample of ``starts`` points plus the
profiles' values, evaluated in one batch; the best three are polished in turn, stopping at the first whose
deviance is statistically acceptable: within three standard deviations of its chi-square expectation), and a
Jacobian of central differences with a step of 0.1 % of each range (one-sided at a bound), computed as one
batch of simulations. Between mode
changes the righting time is smooth: relative steps from 1e-6 to 1e-2 give the same derivative to three digits
(the compiled integrator's event location is exact to its tolerance), so the step is far above the solver's
noise.

**Uncertainty.** The covariance is ``(J^T J)^-1`` at the optimum (``J`` the Jacobian of the standardised residuals;
directions whose eigenvalue is below 1e-9 of the largest have infinite variance), standard errors and Wald 95 %
intervals ``x ± q sd``, ``q`` Student's t quantile with the degrees of freedom of the estimated time noise (pooled:
``sum (n_e - 1)``, 2.05 for three experiments of ten trials; per experiment: the smallest ``n_e - 1``, 2.26 for ten
trials; 1.96 when no noise was estimated). Where a Wald interval reaches a bound, or is infinite, the interval is
the profile likelihood's instead: the values where twice the cost, minimised over the other parameters, rises 3.84
(chi-square, one degree of freedom, 95 %) above the optimum, found by bisection toward each bound. A parameter
whose profile interval reaches both bounds is **not identifiable** from the data and is reported as such, without a
value.

**Held-out prediction.** Parameter draws (``draws``): the Wald-interval parameters jointly normal with their
covariance (redrawn until inside the bounds), each profile-interval parameter uniform over its interval (a
conservative stand-in for its non-Gaussian distribution). Each held-out experiment is run at every draw (a
Monte-Carlo sweep through the batch path); a per-experiment parameter of a held-out experiment is not fitted and
keeps its profile value. The prediction is the model at the optimum, its interval the draws' 2.5-97.5 %
quantiles widened by the measured mean's own standard error (``1.96 sd / sqrt(n)``, added in quadrature), and
the measurement is *within* when its mean lies inside that interval. The predicted success probability is the
draws' (and trials') fraction that righted.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from tailright.calibration.holdout import Z_95, experiment_values, predict_held_out
from tailright.calibration.model import Prediction, Runner, predict
from tailright.calibration.records import Calibration, Estimate, ExperimentFit, HeldOut
from tailright.calibration.spec import CalibrationSpec, Experiment, Parameter
from tailright.errors import TailrightInputError

CHI2_95 = 3.841458820694124
"""The chi-square quantile of one degree of freedom at 95 %: the profile likelihood's threshold on 2 x cost."""
STEP = 1e-3
"""Finite-difference step, as a fraction of each parameter's range."""
DEFAULT_ANGLE_SD = math.radians(2.0)
"""The body angle's noise assumed in the first pass of a fit with telemetry and no ``angle_sd``."""
EIGEN_FLOOR = 1e-9
POLISHED = 3
BISECTIONS = 7

Progress = Callable[[str], None]


def _rho(z: Any, loss: str) -> Any:
    import numpy as np

    if loss == "linear":
        return z
    if loss == "soft_l1":
        return 2.0 * (np.sqrt(1.0 + z) - 1.0)
    if loss == "huber":
        return np.where(z <= 1.0, z, 2.0 * np.sqrt(z) - 1.0)
    if loss == "cauchy":
        return np.log1p(z)
    return np.arctan(z)


class Objective:
    """The standardised residuals of ``experiments`` as a function of the scaled vector ``u`` of ``free``."""

    def __init__(
        self,
        spec: CalibrationSpec,
        experiments: Sequence[Experiment],
        free: Sequence[Parameter],
        runner: Runner,
        *,
        angle_sd: Mapping[str, float] | None = None,
        progress: Progress | None = None,
    ):
        self.spec = spec
        self.experiments = tuple(experiments)
        self.free = tuple(free)
        self.runner = runner
        self.loss = spec.settings.loss
        self.f_scale = spec.settings.f_scale
        self.progress = progress
        self.angle_sd = {
            e.name: (e.angle_sd if e.angle_sd is not None else (angle_sd or {}).get(e.name, DEFAULT_ANGLE_SD))
            for e in self.experiments
            if e.telemetry is not None
        }
        self.time_sd, self.noise_dof, self.noise = _time_noise(self.experiments, spec.source, spec.settings.noise)
        self._cache: dict[tuple[float, ...], tuple[Any, tuple[Prediction, ...]]] = {}
        self.evaluations = 0

    # -- parameters
    def values(self, u: Any, experiment: Experiment) -> dict[str, float]:
        """The SI values of ``experiment``'s fitted paths at ``u``."""
        out = {}
        for path in experiment.paths:
            k = self._index(path, experiment)
            p = self.free[k]
            out[path] = p.low + float(u[k]) * (p.high - p.low)
        return out

    def _index(self, path: str, experiment: Experiment) -> int:
        for k, p in enumerate(self.free):
            if p.path == path and p.experiment in (None, experiment.name):
                return k
        raise KeyError(path)

    # -- residuals
    def evaluate(self, points: Sequence[Any]) -> list[tuple[Any, tuple[Prediction, ...]]]:
        """(residuals, predictions per experiment) at each scaled vector, new ones simulated in one batch."""
        import numpy as np

        keys = [tuple(float(x) for x in np.asarray(u, dtype=float)) for u in points]
        todo = [k for k in dict.fromkeys(keys) if k not in self._cache]
        if todo:
            requests = [(e, self.values(k, e)) for k in todo for e in self.experiments]
            predictions = predict(requests, self.runner)
            n = len(self.experiments)
            for j, key in enumerate(todo):
                own = tuple(predictions[j * n : (j + 1) * n])
                self._cache[key] = (self.residuals(own), own)
            self.evaluations += len(todo)
            if self.progress is not None:
                self.progress(f"{self.evaluations} parameter vectors, {self.runner.simulations} simulations")
        return [self._cache[k] for k in keys]

    def residuals(self, predictions: Sequence[Prediction]) -> Any:
        import numpy as np

        parts = []
        for experiment, prediction in zip(self.experiments, predictions, strict=True):
            parts.append(self._time_residuals(experiment, prediction))
            if experiment.monte_carlo:
                parts.append(np.array([_binomial_residual(experiment, prediction)]))
            if experiment.telemetry is not None:
                parts.append(self._angle_residuals(experiment, prediction) / self.angle_sd[experiment.name])
        return np.concatenate(parts) if parts else np.zeros(0)

    def _time_residuals(self, experiment: Experiment, prediction: Prediction) -> Any:
        import numpy as np

        times = experiment.times
        if times.timed == 0 or times.mean_ms is None:
            return np.zeros(0)
        model = prediction.time_ms if prediction.time_ms is not None else _max_time_ms(experiment)
        sd = self.time_sd[experiment.name]
        if times.per_trial:
            return (np.asarray(times.times_ms) - model) / sd
        return np.array([(times.mean_ms - model) / (sd / math.sqrt(times.timed))])

    def _angle_residuals(self, experiment: Experiment, prediction: Prediction) -> Any:
        """Raw (rad) model minus measured body angle at every telemetry sample (a run that failed to record its
        trajectory counts as lying still at 0)."""
        from tailright.calibration.data import body_angle_residuals

        assert experiment.telemetry is not None
        time, angle = prediction.trace if prediction.trace is not None else ([0.0], [0.0])
        return body_angle_residuals(experiment.telemetry, time, angle)

    def cost(self, residuals: Any) -> float:
        """Twice scipy's cost of ``residuals`` under the loss (chi-square for small residuals)."""
        import numpy as np

        z = (np.asarray(residuals) / self.f_scale) ** 2
        return float(self.f_scale**2 * np.sum(_rho(z, self.loss)))

    def jacobian(self, u: Any, active: Sequence[int] | None = None) -> Any:
        """Central differences of the residuals in the scaled coordinates ``active`` (default: all), one batch."""
        import numpy as np

        u = np.asarray(u, dtype=float)
        active = list(range(len(u))) if active is None else list(active)
        points = []
        steps = []
        for k in active:
            up, down = u.copy(), u.copy()
            hi = min(1.0, u[k] + STEP)
            lo = max(0.0, u[k] - STEP)
            up[k], down[k] = hi, lo
            points += [up, down]
            steps.append(hi - lo)
        values = self.evaluate(points)
        columns = [(values[2 * j][0] - values[2 * j + 1][0]) / steps[j] for j in range(len(active))]
        return np.column_stack(columns) if columns else np.zeros((len(self.evaluate([u])[0][0]), 0))


def _max_time_ms(experiment: Experiment) -> float:
    return float(experiment.sweep.options.get("max_time", 3.0)) * 1e3


def _time_noise(experiments: Sequence[Experiment], source: str, mode: str) -> tuple[dict[str, float], int | None, str]:
    """Each experiment's standard deviation of a trial time (ms), the degrees of freedom behind it, and the rule
    used (``pooled`` or ``per-experiment``).

    ``per-experiment``: each experiment's own sample sd (one with a single timed trial takes the pooled one);
    the intervals use the smallest experiment's ``n - 1`` degrees of freedom (conservative).
    ``pooled``: one sd for all, ``s_p^2 = sum (n_e - 1) s_e^2 / sum (n_e - 1)``, with ``sum (n_e - 1)`` degrees of
    freedom. Weights estimated from a few trials each make the fit itself noisier and its intervals too narrow
    (the experiment whose sd happens to come out small dominates); one pooled sd avoids that when the
    experiments do share one noise. ``auto`` (the default) pools unless Bartlett's test rejects equal
    variances at 5 % (Table II's 7.7 to 138 ms: per experiment; ten-trial sets of one robot on one surface:
    pooled).
    """
    measured = [e for e in experiments if e.times.sd_ms is not None and e.times.sd_ms > 0 and e.times.timed >= 2]
    dofs = {e.name: e.times.timed - 1 for e in measured}
    variances = {e.name: float(e.times.sd_ms) ** 2 for e in measured if e.times.sd_ms is not None}
    total = sum(dofs.values())
    pooled = math.sqrt(sum(dofs[n] * variances[n] for n in dofs) / total) if total else None
    if mode == "auto":
        mode = "pooled" if len(measured) < 2 or _bartlett_p(variances, dofs) >= 0.05 else "per-experiment"
    out = {}
    for e in experiments:
        if e.times.timed == 0:
            continue
        sd = pooled if mode == "pooled" else (math.sqrt(variances[e.name]) if e.name in variances else pooled)
        if sd is None and e.times.sd_ms is not None:
            sd = e.times.sd_ms  # a published sd without its n: no degrees of freedom to count
        if sd is None:
            raise TailrightInputError(
                f"experiment {e.name!r}: the spread of the trial times is unknown (one timed trial, no sd, and no "
                "other experiment to pool with): give more trials or righting_time_ms.sd",
                source=source,
                key="experiments",
            )
        out[e.name] = sd
    dof = (total if mode == "pooled" else min(dofs.values())) if dofs else None
    return out, dof, mode


def _bartlett_p(variances: Mapping[str, float], dofs: Mapping[str, int]) -> float:
    """Bartlett's test of equal variances from sample variances and their degrees of freedom: its p-value."""
    from scipy.stats import chi2

    k = len(variances)
    total = sum(dofs.values())
    pooled = sum(dofs[n] * variances[n] for n in dofs) / total
    statistic = total * math.log(pooled) - sum(dofs[n] * math.log(variances[n]) for n in dofs)
    correction = 1.0 + (sum(1.0 / dofs[n] for n in dofs) - 1.0 / total) / (3.0 * (k - 1))
    return float(chi2.sf(statistic / correction, k - 1))


def _binomial_residual(experiment: Experiment, prediction: Prediction) -> float:
    k, n = experiment.times.successes, experiment.times.trials
    p = (prediction.success_probability * prediction.trials + 0.5) / (prediction.trials + 1.0)
    deviance = 0.0
    if k > 0:
        deviance += k * math.log(k / (n * p))
    if k < n:
        deviance += (n - k) * math.log((n - k) / (n * (1.0 - p)))
    return math.copysign(math.sqrt(max(0.0, 2.0 * deviance)), k / n - p)


def _polish(objective: Objective, u0: Any, active: Sequence[int], fixed: Any) -> tuple[Any, float, Any]:
    """``least_squares`` over the coordinates ``active`` (the others held at ``fixed``'s): (u, 2 cost, jac)."""
    import numpy as np
    from scipy.optimize import least_squares

    active = list(active)
    base = np.asarray(fixed, dtype=float).copy()

    def full(v: Any) -> Any:
        u = base.copy()
        u[active] = v
        return u

    if not active:
        r = objective.evaluate([base])[0][0]
        return base, objective.cost(r), np.zeros((len(r), 0))
    result = least_squares(
        lambda v: objective.evaluate([full(v)])[0][0],
        np.clip(np.asarray(u0, dtype=float)[active], 0.0, 1.0),
        jac=lambda v: objective.jacobian(full(v), active),
        bounds=(0.0, 1.0),
        method="trf",
        loss=objective.loss,
        f_scale=objective.f_scale,
        max_nfev=60,
        xtol=1e-6,
        ftol=1e-8,
        gtol=1e-8,
    )
    u = full(result.x)
    return u, objective.cost(objective.evaluate([u])[0][0]), result.jac


def _acceptable(deviance: float, dof: int) -> bool:
    """A fit whose deviance is within three standard deviations of its chi-square expectation (``dof``): the
    other starts are not polished."""
    return deviance <= max(dof, 1) + 3.0 * math.sqrt(2.0 * max(dof, 1))


def _starts(objective: Objective, count: int, seed: int) -> list[Any]:
    import numpy as np
    from scipy.stats import qmc

    dimension = len(objective.free)
    nominal = np.array([(p.nominal - p.low) / (p.high - p.low) for p in objective.free])
    sample = qmc.Sobol(dimension, scramble=True, seed=seed).random(max(1, count)) if count else np.zeros((0, dimension))
    return [nominal, *sample]


def _covariance(jac: Any) -> Any:
    """``(J^T J)^-1`` with infinite variance along directions the data do not constrain."""
    import numpy as np

    if jac.size == 0:
        return np.zeros((0, 0))
    values, vectors = np.linalg.eigh(jac.T @ jac)
    floor = EIGEN_FLOOR * max(float(values.max()), 1e-300)
    cov = np.zeros((len(values), len(values)))
    flat = np.zeros(len(values), dtype=bool)
    for value, vector in zip(values, vectors.T, strict=True):
        if value > floor:
            cov += np.outer(vector, vector) / value
        else:
            flat |= np.abs(vector) > 1e-6
    cov[flat, :] = np.inf
    cov[:, flat] = np.inf
    return cov


def _profile_end(objective: Objective, u: Any, cost: float, k: int, bound: float) -> float:
    """Where the profile likelihood of coordinate ``k`` crosses the 95 % threshold between ``u[k]`` and ``bound``
    (``bound`` itself if it does not)."""
    others = [j for j in range(len(u)) if j != k]

    def excess(value: float, start: Any) -> tuple[float, Any]:
        fixed = start.copy()
        fixed[k] = value
        best, c, _ = _polish(objective, fixed, others, fixed)
        return c - cost - CHI2_95, best

    at_bound, _ = excess(bound, u.copy())
    if at_bound <= 0:
        return bound
    inside, outside, start = float(u[k]), bound, u.copy()
    for _ in range(BISECTIONS):
        middle = 0.5 * (inside + outside)
        value, found = excess(middle, start)
        if value <= 0:
            inside, start = middle, found
        else:
            outside = middle
    return 0.5 * (inside + outside)


def wald_quantile(dof: int | None) -> float:
    """The 97.5 % quantile of the Wald intervals: Student's t with the time noise's degrees of freedom (the noise
    is estimated from a few trials, which a normal quantile ignores), the normal one when none was estimated."""
    if dof is None:
        return Z_95
    from scipy.stats import t

    return float(t.ppf(0.975, dof))


def _estimates(objective: Objective, u: Any, cost: float, jac: Any, intervals: bool) -> tuple[list[Estimate], Any]:
    import numpy as np

    quantile = wald_quantile(objective.noise_dof)
    cov_u = _covariance(jac)
    scale = np.array([p.high - p.low for p in objective.free])
    out = []
    for k, p in enumerate(objective.free):
        best = p.low + float(u[k]) * scale[k]
        var = cov_u[k, k] if cov_u.size else np.inf
        sd_u = math.sqrt(var) if math.isfinite(var) else math.inf
        low_u, high_u = u[k] - quantile * sd_u, u[k] + quantile * sd_u
        if low_u > 0.0 and high_u < 1.0:
            out.append(
                Estimate(p, best, sd_u * scale[k], p.low + low_u * scale[k], p.low + high_u * scale[k], "wald", True)
            )
            continue
        if intervals:
            low_u = _profile_end(objective, u, cost, k, 0.0)
            high_u = _profile_end(objective, u, cost, k, 1.0)
        else:
            low_u, high_u = max(0.0, low_u), min(1.0, high_u)
        identifiable = not (low_u <= 0.0 and high_u >= 1.0)
        out.append(
            Estimate(
                p,
                best,
                None if not math.isfinite(sd_u) else sd_u * scale[k],
                p.low + low_u * scale[k],
                p.low + high_u * scale[k],
                "profile" if intervals else "wald",
                identifiable,
            )
        )
    cov = cov_u * np.outer(scale, scale) if cov_u.size else cov_u
    return out, cov


def _fit_core(
    spec: CalibrationSpec,
    fitted: Sequence[Experiment],
    runner: Runner,
    progress: Progress | None,
    intervals: bool,
) -> tuple[Objective, Any, float, list[Estimate], Any, int]:
    import numpy as np

    free = spec.free(fitted)
    objective = Objective(spec, fitted, free, runner, progress=progress)
    candidates = _starts(objective, spec.settings.starts, spec.settings.seed)
    evaluated = objective.evaluate(candidates)
    order = np.argsort([objective.cost(r) for r, _ in evaluated], kind="stable")
    best: tuple[Any, float, Any] | None = None
    everything = list(range(len(free)))
    for j in order[:POLISHED]:
        found = _polish(objective, candidates[j], everything, candidates[j])
        if best is None or found[1] < best[1]:
            best = found
        if _acceptable(best[1], len(evaluated[0][0]) - len(free)):
            break
    assert best is not None
    u, cost, jac = best
    telemetry = [e for e in fitted if e.telemetry is not None and e.angle_sd is None]
    if telemetry:  # the angle noise from the first pass, then the fit again from there
        predictions = objective.evaluate([u])[0][1]
        estimated = {}
        for e, prediction in zip(objective.experiments, predictions, strict=True):
            if e in telemetry:
                raw = objective._angle_residuals(e, prediction)
                estimated[e.name] = max(float(np.sqrt(np.mean(raw**2))), math.radians(0.01))
        objective = Objective(spec, fitted, free, runner, angle_sd=estimated, progress=progress)
        u, cost, jac = _polish(objective, u, everything, u)
    estimates, cov = _estimates(objective, u, cost, jac, intervals)
    return objective, u, cost, estimates, cov, len(candidates)


def calibrate(
    spec: CalibrationSpec,
    *,
    runner: Runner | None = None,
    cross_validate: bool = False,
    posterior: int = 0,
    progress: Progress | None = None,
) -> Calibration:
    """Fit ``spec``'s parameters to its fitted experiments, with intervals; predict its held-out experiments
        (and with ``cross_validate`` each fitted experiment from a fit to the others); ``posterior``: also draw that
    many MCMC samples (:mod:`tailright.calibration.posterior`) and predict from them. See the module docstring."""
    import numpy as np

    runner = runner or Runner()
    objective, u, cost, estimates, cov, starts = _fit_core(spec, spec.fitted, runner, progress, True)
    residuals, predictions = objective.evaluate([u])[0]
    experiments = []
    traces: dict[str, tuple[Any, Any]] = {}
    for e, prediction in zip(objective.experiments, predictions, strict=True):
        rms = None
        angle_sd = None
        if e.telemetry is not None:
            raw = objective._angle_residuals(e, prediction)
            rms = math.degrees(float(np.sqrt(np.mean(raw**2))))
            angle_sd = math.degrees(objective.angle_sd[e.name])
            if prediction.trace is not None:
                traces[e.name] = prediction.trace
        experiments.append(
            ExperimentFit(
                e.name,
                e.times.mean_ms,
                e.times.sd_ms,
                e.times.successes,
                e.times.trials,
                prediction.time_ms,
                prediction.success_probability,
                rms,
                angle_sd,
            )
        )
    sampled = None
    if posterior > 0:
        from tailright.calibration.posterior import sample_posterior

        if progress is not None:
            progress(f"sampling the posterior ({posterior} samples)")
        sampled = sample_posterior(objective, u, cov, posterior, spec.settings.seed)
    drawn = None if sampled is None else sampled.draws(spec.settings.draws, spec.settings.seed)
    holdout = predict_held_out(spec, spec.held_out, estimates, cov, runner, spec.settings.seed, drawn)
    for e in spec.held_out:
        if e.telemetry is not None:
            best = {x.parameter.name: x.best for x in estimates}
            prediction = predict([(e, experiment_values(spec, e, best))], runner)[0]
            if prediction.trace is not None:
                traces[e.name] = prediction.trace
    cross: list[HeldOut] = []
    if cross_validate:
        for e in spec.fitted:
            others = [x for x in spec.fitted if x.name != e.name]
            if not others:
                continue
            if progress is not None:
                progress(f"cross-validation: {e.name} predicted from the others")
            _, _, _, est, cv, _ = _fit_core(spec, others, runner, progress, False)
            cross += predict_held_out(spec, [e], est, cv, runner, spec.settings.seed)
    return Calibration(
        spec,
        tuple(estimates),
        cov,
        tuple(experiments),
        tuple(holdout),
        tuple(cross),
        cost,
        len(residuals),
        runner.simulations,
        starts,
        traces,
        sampled,
    )


__all__ = ["CHI2_95", "Calibration", "Estimate", "ExperimentFit", "HeldOut", "Objective", "calibrate"]
