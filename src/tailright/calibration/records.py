"""The records of a calibration: fitted parameters, fitted and held-out experiments, the whole fit."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from tailright.calibration.spec import CalibrationSpec, Parameter


@dataclass(frozen=True)
class Estimate:
    """One fitted parameter (SI): the value (``None`` when not identifiable), its standard error and 95 % interval."""

    parameter: Parameter
    best: float
    """The optimum (also for a non-identifiable parameter: the point the fit stopped at)."""
    sd: float | None
    """Standard error from the Jacobian; ``None``: infinite (a flat direction)."""
    ci_low: float
    ci_high: float
    interval: str
    """``wald`` or ``profile``."""
    identifiable: bool

    @property
    def value(self) -> float | None:
        return self.best if self.identifiable else None

    @property
    def bounded(self) -> str | None:
        """Which bound the interval reaches (``from``, ``to``, ``both``), if any."""
        low = math.isclose(
            self.ci_low, self.parameter.low, rel_tol=0, abs_tol=1e-12 * (self.parameter.high - self.parameter.low)
        )
        high = math.isclose(
            self.ci_high, self.parameter.high, rel_tol=0, abs_tol=1e-12 * (self.parameter.high - self.parameter.low)
        )
        return "both" if low and high else "from" if low else "to" if high else None


@dataclass(frozen=True)
class ExperimentFit:
    """A fitted experiment: measured against the model at the optimum (ms)."""

    name: str
    measured_mean_ms: float | None
    measured_sd_ms: float | None
    measured_successes: int
    trials: int
    predicted_ms: float | None
    predicted_success_probability: float
    telemetry_rmse_deg: float | None
    angle_sd_deg: float | None

    @property
    def residual_ms(self) -> float | None:
        if self.measured_mean_ms is None or self.predicted_ms is None:
            return None
        return self.measured_mean_ms - self.predicted_ms


@dataclass(frozen=True)
class HeldOut:
    """A predicted (not fitted) experiment beside its measurement (ms)."""

    name: str
    measured_mean_ms: float | None
    measured_sd_ms: float | None
    measured_timed: int
    measured_successes: int
    trials: int
    predicted_ms: float | None
    predicted_low_ms: float | None
    predicted_high_ms: float | None
    predicted_success_probability: float
    draws: int

    @property
    def within(self) -> bool | None:
        if self.measured_mean_ms is None or self.predicted_low_ms is None or self.predicted_high_ms is None:
            return None
        return self.predicted_low_ms <= self.measured_mean_ms <= self.predicted_high_ms


@dataclass(frozen=True)
class Calibration:
    """The fit of a :class:`CalibrationSpec`."""

    spec: CalibrationSpec
    estimates: tuple[Estimate, ...]
    covariance: Any
    """SI covariance of the parameters, in :attr:`estimates`' order (``inf`` on flat directions)."""
    experiments: tuple[ExperimentFit, ...]
    holdout: tuple[HeldOut, ...]
    cross_validation: tuple[HeldOut, ...]
    cost: float
    """Twice the final cost (the robust deviance; chi-square for Gaussian residuals)."""
    residuals: int
    simulations: int
    starts: int
    traces: Mapping[str, tuple[Any, Any]] = field(default_factory=dict)
    """The model's body angle (time s, angle rad) at the optimum, per fitted or held-out experiment with telemetry."""
    posterior: Any = None
    """The MCMC posterior (:class:`tailright.calibration.posterior.Posterior`) with ``--posterior``, else ``None``."""

    @property
    def rmse_ms(self) -> float | None:
        values = [e.residual_ms for e in self.experiments if e.residual_ms is not None]
        return math.sqrt(sum(v * v for v in values) / len(values)) if values else None

    @property
    def telemetry_rmse_deg(self) -> float | None:
        pairs: list[tuple[float, int]] = []
        for e in self.experiments:
            telemetry = self.spec.experiment(e.name).telemetry
            if e.telemetry_rmse_deg is not None and telemetry is not None:
                pairs.append((e.telemetry_rmse_deg, telemetry.samples))
        if not pairs:
            return None
        total = sum(n for _, n in pairs)
        return math.sqrt(sum(r * r * n for r, n in pairs) / total)

    def estimate(self, name: str) -> Estimate:
        return next(e for e in self.estimates if e.parameter.name == name)


__all__ = ["Calibration", "Estimate", "ExperimentFit", "HeldOut"]
