"""A calibration's outputs: the JSON document (``--json``) and ``FIT.yaml`` (values, intervals, and the
``set:``/``uncertain:`` blocks to paste into sweep, Monte-Carlo and optimize specs)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from tailright.calibration.records import Calibration, Estimate, HeldOut


def _display(path: str, value: float | None) -> float | None:
    """An SI value in the path's display unit (a number; ``None`` stays ``None``)."""
    if value is None or not math.isfinite(value):
        return None
    from tailright.profiles.parameters import PARAMETER_PATHS
    from tailright.units import convert

    unit = PARAMETER_PATHS[path][1]
    return float(value) if unit is None else float(convert(value, unit))


def unit(path: str) -> str | None:
    from tailright.profiles.parameters import PARAMETER_PATHS

    return PARAMETER_PATHS[path][1]


def _with_unit(path: str, value: float | None, digits: int = 4) -> str | float | None:
    shown = _display(path, value)
    if shown is None:
        return None
    text = f"{shown:.{digits}g}"
    u = unit(path)
    return float(text) if u is None else f"{text} {u}"


def estimate_dict(e: Estimate) -> dict[str, Any]:
    """One parameter in ``--json`` (display units, named in ``unit``)."""
    path = e.parameter.path
    return {
        "value": _display(path, e.value),
        "best": _display(path, e.best),
        "sd": _display(path, e.sd),
        "ci_low": _display(path, e.ci_low),
        "ci_high": _display(path, e.ci_high),
        "identifiable": e.identifiable,
        "interval": e.interval,
        "bounded": e.bounded,
        "unit": unit(path),
        "from": _display(path, e.parameter.low),
        "to": _display(path, e.parameter.high),
        "experiment": e.parameter.experiment,
    }


def held_out_dict(h: HeldOut) -> dict[str, Any]:
    return {
        "name": h.name,
        "measured_mean_ms": h.measured_mean_ms,
        "measured_sd_ms": h.measured_sd_ms,
        "predicted_ms": h.predicted_ms,
        "predicted_low_ms": h.predicted_low_ms,
        "predicted_high_ms": h.predicted_high_ms,
        "within": h.within,
        "measured_successes": h.measured_successes,
        "trials": h.trials,
        "predicted_success_probability": h.predicted_success_probability,
        "draws": h.draws,
    }


def to_dict(c: Calibration) -> dict[str, Any]:
    """The ``--json`` document (see the calibration guide for every key)."""
    return {
        "source": c.spec.source,
        "parameters": {e.parameter.name: estimate_dict(e) for e in c.estimates},
        "fit": {
            "experiments": [
                {
                    "name": x.name,
                    "measured_mean_ms": x.measured_mean_ms,
                    "measured_sd_ms": x.measured_sd_ms,
                    "measured_successes": x.measured_successes,
                    "trials": x.trials,
                    "predicted_ms": x.predicted_ms,
                    "residual_ms": x.residual_ms,
                    "predicted_success_probability": x.predicted_success_probability,
                    "telemetry_rmse_deg": x.telemetry_rmse_deg,
                    "angle_sd_deg": x.angle_sd_deg,
                }
                for x in c.experiments
            ],
            "rmse_ms": c.rmse_ms,
            "telemetry_rmse_deg": c.telemetry_rmse_deg,
            "deviance": c.cost,
            "residuals": c.residuals,
            "loss": c.spec.settings.loss,
            "starts": c.starts,
            "simulations": c.simulations,
        },
        "holdout": [held_out_dict(h) for h in c.holdout],
        "cross_validation": [held_out_dict(h) for h in c.cross_validation],
        "posterior": posterior_dict(c),
    }


def posterior_dict(c: Calibration) -> dict[str, Any] | None:
    """The posterior's quantiles per parameter (display units) and the sampler's health; ``None`` without one."""
    post = c.posterior
    if post is None:
        return None
    parameters = {}
    for k, p in enumerate(post.parameters):
        low, median, high = post.quantiles(k)
        parameters[p.name] = {
            "median": _display(p.path, median),
            "ci_low": _display(p.path, low),
            "ci_high": _display(p.path, high),
            "unit": unit(p.path),
        }
    return {
        "parameters": parameters,
        "samples": len(post.samples),
        "walkers": post.walkers,
        "steps": post.steps,
        "burn": post.burn,
        "acceptance_fraction": post.acceptance_fraction,
    }


def fit_document(c: Calibration) -> dict[str, Any]:
    """``FIT.yaml``'s content: the fitted values with intervals, a ``set:`` block of the identifiable shared
    values and an ``uncertain:`` block of their fitted distribution (truncated normal for a Wald interval,
    uniform over a profile interval), per-experiment values under ``experiments:``, and the covariance."""
    from tailright import __version__

    fitted: dict[str, Any] = {}
    sets: dict[str, Any] = {}
    uncertain: dict[str, Any] = {}
    per_experiment: dict[str, dict[str, Any]] = {}
    for e in c.estimates:
        path = e.parameter.path
        entry = {
            "value": _with_unit(path, e.value),
            "sd": _with_unit(path, e.sd, 3),
            "ci": [_with_unit(path, e.ci_low), _with_unit(path, e.ci_high)],
            "interval": e.interval,
            "identifiable": e.identifiable,
            "bounds": [_with_unit(path, e.parameter.low), _with_unit(path, e.parameter.high)],
        }
        fitted[e.parameter.name] = entry
        if not e.identifiable:
            continue
        if e.parameter.experiment is not None:
            per_experiment.setdefault(e.parameter.experiment, {})[path] = _with_unit(path, e.best, 6)
            continue
        sets[path] = _with_unit(path, e.best, 6)
        if e.interval == "wald" and e.sd is not None:
            uncertain[path] = {
                "dist": "truncnormal",
                "mean": _with_unit(path, e.best, 6),
                "std": _with_unit(path, e.sd, 4),
                "low": _with_unit(path, e.parameter.low, 6),
                "high": _with_unit(path, e.parameter.high, 6),
            }
        else:
            uncertain[path] = {
                "dist": "uniform",
                "low": _with_unit(path, e.ci_low, 6),
                "high": _with_unit(path, e.ci_high, 6),
            }
    cov = [[None if not math.isfinite(v) else float(f"{v:.6g}") for v in row] for row in c.covariance.tolist()]
    return {
        "tailright": __version__,
        "source": c.spec.source,
        "fitted_on": [x.name for x in c.experiments],
        "held_out": [h.name for h in c.holdout],
        "parameters": fitted,
        "set": sets,
        "uncertain": uncertain,
        **(
            {"experiments": {name: {"set": values} for name, values in per_experiment.items()}}
            if per_experiment
            else {}
        ),
        "covariance": {"parameters": [e.parameter.name for e in c.estimates], "si": cov},
        "fit": {
            "rmse_ms": c.rmse_ms,
            "telemetry_rmse_deg": c.telemetry_rmse_deg,
            "deviance": c.cost,
            "residuals": c.residuals,
        },
    }


HEADER = """\
# tailright calibrate: the fitted parameters of {source}, with their 95 % intervals.
# Paste `set:` into a sweep, Monte-Carlo or optimize spec to use the fitted values, or `uncertain:` (with
# samples: and seed:) to carry their uncertainty (the parameters drawn independently: the covariance below is
# not kept by an uncertain: block). A parameter the data do not determine (identifiable: false) is in neither.
"""


def write_fit(c: Calibration, path: Path) -> None:
    """Write ``FIT.yaml`` atomically (a half-written file never replaces a previous one)."""
    import yaml

    from tailright.io import write_text_atomically
    from tailright.jsonable import jsonable

    text = HEADER.format(source=c.spec.source) + yaml.safe_dump(
        jsonable(fit_document(c)), sort_keys=False, allow_unicode=True, width=100
    )
    write_text_atomically(text, path)


def summary_lines(document: Mapping[str, Any]) -> list[str]:
    """Plain-text lines of a ``to_dict`` document (for logs and the report)."""
    lines = []
    for name, p in document["parameters"].items():
        u = f" {p['unit']}" if p["unit"] else ""
        if p["identifiable"]:
            lines.append(f"{name} = {p['best']:.4g}{u} (95 % {p['ci_low']:.4g} .. {p['ci_high']:.4g}, {p['interval']})")
        else:
            lines.append(f"{name}: not identifiable (its interval spans the bounds {p['from']:g} .. {p['to']:g}{u})")
    return lines


__all__ = ["estimate_dict", "fit_document", "held_out_dict", "summary_lines", "to_dict", "write_fit"]
