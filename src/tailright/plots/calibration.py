"""``tailright calibrate --plot``: measured against predicted righting times, and the telemetry overlay."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from tailright.plots.figure import require_matplotlib


def calibration_figure(calibration: Any, *, title: str | None = None) -> Any:
    """Left: every experiment's measured mean ± sd (black) beside the model at the fit (fitted: blue dot;
    held out: orange, with its 95 % prediction interval; cross-validated: green). Right (when an experiment has
    telemetry): the measured body angle of each trial (grey) and the model's at the fit, per experiment."""
    require_matplotlib()
    import numpy as np
    from matplotlib.figure import Figure

    traces: Mapping[str, tuple[Any, Any]] = calibration.traces
    with_telemetry = [e for e in calibration.spec.experiments if e.telemetry is not None]
    columns = 2 if with_telemetry else 1
    figure = Figure(figsize=(6.4 * columns, 4.2))
    axes = figure.subplots(1, columns, squeeze=False)
    ax = axes[0][0]
    names = [e.name for e in calibration.spec.experiments]
    positions = {name: k for k, name in enumerate(names)}
    for e in calibration.spec.experiments:
        x = positions[e.name]
        if e.times.mean_ms is not None:
            ax.errorbar(
                x - 0.12,
                e.times.mean_ms,
                yerr=e.times.sd_ms or 0.0,
                fmt="s",
                color="black",
                capsize=3,
                label="measured (mean ± sd)" if x == 0 else None,
            )
    for fit in calibration.experiments:
        if fit.predicted_ms is not None:
            ax.plot(
                positions[fit.name] + 0.12,
                fit.predicted_ms,
                "o",
                color="tab:blue",
                label="fitted" if fit.name == calibration.experiments[0].name else None,
            )
    for group, color, label, shift in (
        (calibration.holdout, "tab:orange", "held out: predicted (95 %)", 0.12),
        (calibration.cross_validation, "tab:green", "cross-validated (95 %)", 0.24),
    ):
        for k, h in enumerate(group):
            if h.predicted_ms is None:
                continue
            low = h.predicted_ms - (h.predicted_low_ms if h.predicted_low_ms is not None else h.predicted_ms)
            high = (h.predicted_high_ms if h.predicted_high_ms is not None else h.predicted_ms) - h.predicted_ms
            ax.errorbar(
                positions[h.name] + shift,
                h.predicted_ms,
                yerr=[[low], [high]],
                fmt="o",
                color=color,
                capsize=3,
                label=label if k == 0 else None,
            )
    ax.set_xticks(range(len(names)), [n.replace("-", "\n") for n in names], fontsize=8)
    ax.set_ylabel("righting time (ms)")
    ax.set_title(title or "measured vs model")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="best")
    if with_telemetry:
        ax = axes[0][1]
        for k, e in enumerate(with_telemetry):
            color = f"C{k}"
            assert e.telemetry is not None
            for j, trace in enumerate(e.telemetry.traces):
                ax.plot(
                    trace.time * 1e3,
                    np.degrees(trace.body_angle),
                    ".",
                    ms=1.5,
                    color="0.6",
                    alpha=0.6,
                    label="measured" if k == 0 and j == 0 else None,
                )
            if e.name in traces:
                time, angle = traces[e.name]
                ax.plot(np.asarray(time) * 1e3, np.degrees(angle), "-", color=color, lw=1.4, label=f"model: {e.name}")
        ax.set_xlabel("time from the swing start (ms)")
        ax.set_ylabel("body angle (deg)")
        ax.set_title("telemetry")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best")
    figure.tight_layout()
    return figure


__all__ = ["calibration_figure"]
