"""Measured traces drawn over a simulated maneuver's figure (``--measured``): one thin line per trial.

``measured`` is a telemetry frame (:func:`tailright.calibration.data.telemetry_frame`): ``trial``, ``t_ms``,
``body_angle_deg`` and optionally ``tail_angle_deg``, ``current_A``, ``voltage_V``, in the conventions of
:meth:`tailright.physics.results.Trajectory.to_pandas` (time from the swing start; the body angle 0 deg
inverted, 180 deg on its legs; the tail angle absolute, like the body's). Every trial is drawn in the same
thin black (or grey) line with a dot at each sample, labelled once in the legend: ``measured (3 trials)``.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from tailright.plots.figure import _require_columns

MEASURED_COLUMNS: tuple[str, ...] = ("trial", "t_ms", "body_angle_deg")
"""The columns a measured frame always has (the optional ones: ``tail_angle_deg``, ``current_A``, ``voltage_V``)."""


def check_measured(measured: Any) -> None:
    """Raise the one-line error of a frame that lacks :data:`MEASURED_COLUMNS`."""
    _require_columns(measured, MEASURED_COLUMNS, "the measured traces")


def measured_label(measured: Any, what: str = "measured") -> str:
    """``measured (3 trials)``: the legend entry of every trial's trace."""
    trials = len(measured["trial"].unique())
    return f"{what} ({trials} trial{'' if trials == 1 else 's'})"


def draw_measured(
    ax: Any,
    measured: Any,
    values: str | Callable[[Any], Any],
    *,
    label: str,
    color: str = "black",
) -> None:
    """Each trial of ``measured`` on ``ax``: the column ``values`` (or ``values(trial_frame)``) against ``t_ms``,
    a thin line with a dot per sample, above the simulated lines, the legend's ``label`` on the first only."""
    for k, (_, part) in enumerate(measured.groupby("trial", sort=False)):
        y = part[values] if isinstance(values, str) else values(part)
        ax.plot(
            part["t_ms"].to_numpy(dtype=float),
            y,
            color=color,
            linewidth=0.8,
            marker=".",
            markersize=2.5,
            alpha=0.75,
            zorder=3,
            label=label if k == 0 else None,
        )


def time_span(measured: Any) -> tuple[float, float]:
    """The first and last measured time (ms)."""
    t = measured["t_ms"].to_numpy(dtype=float)
    return float(t.min()), float(t.max())
