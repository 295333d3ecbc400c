"""The report's "Calibrated on wood, predicted elsewhere" section: Table II as calibration data.

:func:`table2_experiments` is the experiment file ``examples/calibration/table2-wood.yaml`` as data (a test holds
the two equal): every Table II surface with its published mean, sd and successes, the experiments' drive (the
``swing`` PID from the 1S LiPo), the physical maneuver, the table's initial slip, and on the rocks their assumed
rough profiles as a Monte-Carlo experiment over terrain seeds. One value is fitted: the battery's and driver's
series resistance, which the paper does not give (``lipo-1s-300mah.yaml`` assumes 0.3 ohm), to wood's
274 ± 7.71 ms alone; the other surfaces are predicted. The cross-validated variant fits the resistance to the three
uniform surfaces and predicts each of them from the other two. Nothing is tuned by hand: the fit is
:func:`tailright.calibration.fit.calibrate` on this data.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from tailright.reproduction.experiments import TABLE_II_EXPERIMENT, UNIFORM_SURFACES

FITTED = "battery.internal_resistance"
BOUNDS = ("0 ohm", "3 ohm")
ROUGH = ("fixed-rocks", "loose-rocks")
TERRAIN_SAMPLES = 5
SLIPPED = ("low-pile-carpet", "high-pile-carpet", "fixed-rocks", "loose-rocks")
"""Table II's starred rows: the paper's initial slip of 12.5 cm/s (``sweeps/table2.yaml``)."""
DRAWS = 60


def table2_experiments() -> dict[str, Any]:
    """The experiment file of the section (``examples/calibration/table2-wood.yaml``'s content)."""
    experiments = []
    for name, mean, sd, successes in TABLE_II_EXPERIMENT:
        experiment: dict[str, Any] = {"name": name, "surface": name}
        if name in SLIPPED:
            experiment["options"] = {"initial_slip": "12.5 cm/s"}
        experiment["righting_time_ms"] = {"mean": mean, "sd": sd, "n": successes}
        experiment["successes"] = f"{successes}/10"
        if name in ROUGH:
            experiment["uncertain"] = {"surface.terrain_seed": {"dist": "integers", "low": 0, "high": 1_000_000}}
            experiment["samples"] = TERRAIN_SAMPLES
            experiment["seed"] = 2017
        experiments.append(experiment)
    return {
        "robot": "velociroach",
        "options": {"flight": "physical", "controller": "swing"},
        "experiments": experiments,
        "parameters": {FITTED: {"from": BOUNDS[0], "to": BOUNDS[1]}},
        "holdout": [name for name, *_ in TABLE_II_EXPERIMENT if name != "wood"],
        "fit": {"draws": DRAWS},
    }


def calibration_results() -> tuple[Any, Any]:
    """(fit on wood, predicted elsewhere; fit on the uniform surfaces with each left out in turn)."""
    from tailright.calibration.fit import calibrate
    from tailright.calibration.spec import parse_calibration_spec

    spec = parse_calibration_spec(table2_experiments(), source="table2-wood.yaml")
    on_wood = calibrate(spec)
    uniform = spec.with_holdout(()).only(UNIFORM_SURFACES)
    return on_wood, calibrate(uniform, cross_validate=True)


def _ms(value: float | None) -> str:
    return "—" if value is None else f"{value:.1f}"


def _prediction_table(rows: Sequence[Any]) -> list[str]:
    lines = [
        "| surface | experiment (ms) | successes | predicted (ms) | 95 % interval (ms) | within | model success |",
        "|---|---|---|---|---|---|---|",
    ]
    for h in rows:
        interval = "—" if h.predicted_low_ms is None else f"{h.predicted_low_ms:.1f}–{h.predicted_high_ms:.1f}"
        within = {True: "yes", False: "**no**", None: "—"}[h.within]
        lines.append(
            f"| {h.name.replace('-', ' ')} | {h.measured_mean_ms:g} ± {h.measured_sd_ms:g} | "
            f"{h.measured_successes}/{h.trials} | {_ms(h.predicted_ms)} | {interval} | {within} | "
            f"{h.predicted_success_probability:.0%} |"
        )
    return lines


def _value(calibration: Any) -> str:
    estimate = calibration.estimate(FITTED)
    if not estimate.identifiable:
        return f"not identifiable (its interval spans {estimate.ci_low:g}–{estimate.ci_high:g} Ω)"
    return f"{estimate.best:.3f} Ω (95 % {estimate.ci_low:.3f}–{estimate.ci_high:.3f} Ω, {estimate.interval})"


def calibration_section(on_wood: Any, uniform: Any) -> str:
    """The section's Markdown from :func:`calibration_results`."""
    within = [h for h in on_wood.holdout if h.within]
    missed = [h for h in on_wood.holdout if h.within is False]
    faster = [h for h in missed if h.predicted_ms is not None and h.predicted_ms < h.measured_mean_ms]
    rough = [h for h in on_wood.holdout if h.name in ROUGH]
    cv_within = [h for h in uniform.cross_validation if h.within]
    wood_model = on_wood.experiments[0].predicted_ms
    smooth = [h for h in on_wood.holdout if h.name in UNIFORM_SURFACES and h.predicted_ms is not None]
    model_spread = max(abs(wood_model - h.predicted_ms) for h in smooth) if smooth and wood_model else math.nan
    measured_spread = max(abs(274.0 - h.measured_mean_ms) for h in smooth) if smooth else math.nan
    resistance = on_wood.estimate(FITTED).best
    lines = [
        "## Calibrated on wood, predicted elsewhere",
        "",
        "`tailright calibrate examples/calibration/table2-wood.yaml` (the guide's *Calibration*): the physical "
        "maneuver with the experiments' drive (the `swing` PID from the 1S LiPo), Table II's initial slip, and one "
        "unknown fitted by maximum likelihood — the series resistance of the battery, its leads and the motor driver, "
        "which the paper does not give (`lipo-1s-300mah.yaml` assumes 0.3 Ω) — to wood's 274 ± 7.71 ms alone. The "
        "motor's stall current in use (assumed, `pololu-hp-30.yaml`) and the friction coefficients (Table II's) are "
        "held: one measured mean determines one number, and the resistance and the stall torque trade off (a fit of "
        "both is not identifiable; the guide shows it). On the rocks each prediction is a Monte-Carlo experiment over "
        f"{TERRAIN_SAMPLES} assumed rough profiles per parameter draw. Intervals: {DRAWS} draws of the fitted "
        "resistance propagated through the model, widened by the measured mean's standard error.",
        "",
        f"**Fitted on wood:** R = {_value(on_wood)}; the model then rights wood in {_ms(wood_model)} ms. That is "
        f"{resistance / 0.3:.1f}× the assumed 0.3 Ω: either the supply is that lossy, or the one number stands in for "
        "every loss the model leaves out (the stall current's assumption, the tail's motion out of the roll plane).",
        "",
    ]
    lines += _prediction_table(on_wood.holdout)
    lines += [
        "",
        (
            f"**What it shows.** {len(within)} of {len(on_wood.holdout)} held-out means fall within their prediction "
            f"intervals ({', '.join(h.name.replace('-', ' ') for h in within) or 'none'})"
            + (
                f"; {len(missed)} do not ({', '.join(h.name.replace('-', ' ') for h in missed)}), "
                f"{'all' if len(faster) == len(missed) else len(faster)} of them because the model is faster than "
                "the robot"
                if missed
                else ""
            )
            + ". One resistance that makes wood right in 274 ms does not carry over: on the other uniform surfaces the "
            f"model's times differ from wood's by up to {model_spread:.0f} ms (its friction coefficients at work), the "
            f"measured means by at most {measured_spread:.0f} ms; and the measured scatter on tile and the rocks is "
            "much wider than anything the model varies. "
            + (
                "On the rocks the model rights every trial of every profile and draw "
                f"({', '.join(f'{h.predicted_success_probability:.0%}' for h in rough)}), against the measured 9/10 "
                "and 8/10: the failures are outside the model (the shell stays on the mean plane; see the section "
                "above)."
                if rough and all(h.predicted_success_probability == 1.0 for h in rough)
                else ""
            )
        ),
        "",
        f"**Cross-validated on the uniform surfaces.** Fitted to wood, polystyrene and low-pile carpet together: R = "
        f"{_value(uniform)}, an RMS error of {uniform.rmse_ms:.1f} ms over the three means"
        f" (deviance {uniform.cost:.1f} on {uniform.residuals} residuals: "
        + ("the three do not agree on one resistance" if uniform.cost > 3 * uniform.residuals else "consistent")
        + "). Each predicted from the other two:",
        "",
    ]
    lines += _prediction_table(uniform.cross_validation)
    lines += [
        "",
        f"{len(cv_within)} of {len(uniform.cross_validation)} left-out means fall within their intervals. The "
        "calibration can absorb the missing actuation losses into one number, but not the surface-to-surface "
        "differences: a second unknown per surface (its friction as the robot meets it) or telemetry would be "
        "needed to test the model there, and the paper publishes neither.",
    ]
    return "\n".join(lines)


__all__ = ["calibration_results", "calibration_section", "table2_experiments"]
