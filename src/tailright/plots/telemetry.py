"""Fig. 8/11 layout of one maneuver: the tail drive's telemetry (angles, voltages, currents) against time."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from tailright.errors import TailrightInputError
from tailright.plots.figure import require_matplotlib
from tailright.plots.marks import _MARK_STYLE, ManeuverMark, mode_intervals
from tailright.plots.measured import check_measured, draw_measured, measured_label


def telemetry_figure(
    frame: Any,
    *,
    slope: float = 0.0,
    targets_deg: Sequence[float] = (),
    experiment_ms: float | None = None,
    title: str | None = None,
    size: tuple[float, float] | None = None,
    marks: Sequence[ManeuverMark] = (),
    measured: Any | None = None,
) -> Any:
    """Fig. 8/11 layout: the tail angle relative to the body with its reference and target lines, the body angle,
    the motor and battery voltages, the motor and battery currents, against time.

    ``frame`` is :meth:`Trajectory.to_pandas` output of a run with the electrical model (``voltage_V``,
    ``current_A``, ``terminal_voltage_V``, ``battery_current_A``, ``reference_deg``). The tail angle is drawn as
    the paper does (Fig. 8): relative to the body, clockwise from its initial angle, so the open-loop swing's
    target is +180 deg; ``targets_deg`` (the controller's targets in that convention: 180 for ``swing``,
    -30 and 210 for ``reflex``) are dashed lines. The intervals in which the robot is inverted (its leg side
    up, cos(theta_b - slope) > 0; the reflex swings only then) are shaded, as in Fig. 11. ``experiment_ms`` marks
    a measured righting time in the body-angle panel (Fig. 8: wood, 274 ms).

    ``measured`` (a telemetry frame, :mod:`tailright.plots.measured`) draws every measured trial over the
    simulated lines: its body angle; its tail angle (``tail_angle_deg``, absolute as in the file) turned
    into this panel's convention with the simulation's own initial relative angle, so that the same absolute
    angle lands on the same line; its ``voltage_V`` and ``current_A`` (the motor's, as ``to_pandas`` names
    them) in the voltage and current panels, each when the frame has it.
    """
    needed = [
        "t_ms",
        "body_angle_deg",
        "tail_angle_deg",
        "voltage_V",
        "current_A",
        "terminal_voltage_V",
        "battery_current_A",
        "reference_deg",
    ]
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise TailrightInputError(
            "the telemetry plot needs a run with the tail drive's electrical model (--controller swing|reflex or "
            f"--battery NAME); this trajectory has no {', '.join(missing)}",
            source="telemetry",
        )
    if measured is not None:
        check_measured(measured)
    require_matplotlib()
    import matplotlib.pyplot as plt
    import numpy as np

    figure, axes = plt.subplots(
        4,
        1,
        figsize=size or (8.0, 9.0),
        sharex=True,
        layout="constrained",
        gridspec_kw={"height_ratios": [2, 2, 1.3, 1.3]},
    )
    tail_ax, body_ax, volt_ax, amp_ax = axes
    t = frame["t_ms"].to_numpy(dtype=float)
    body = frame["body_angle_deg"].to_numpy(dtype=float)
    relative = frame["tail_angle_deg"].to_numpy(dtype=float) - body
    zero = float(relative[0]) if len(relative) else 0.0
    inverted = np.cos(np.radians(body) - slope) > 0.0
    shaded = False
    for start, end, state in mode_intervals(t, ["inverted" if flag else "upright" for flag in inverted]):
        if state == "inverted":
            for ax in axes:
                ax.axvspan(start, end, color="0.88", zorder=0, label=None if shaded else "robot inverted")
            shaded = True
    for ax in axes:
        ax.grid(True, alpha=0.3)
    for mark in marks:
        if mark.kind in ("upright", "decided", "settled"):
            color, style = _MARK_STYLE.get(mark.kind, ("0.5", ":"))
            for ax in axes:  # labelled once, in the body-angle panel's legend
                label = f"{mark.label} ({mark.t_ms:.0f} ms)" if ax is axes[1] else None
                ax.axvline(mark.t_ms, color=color, linestyle=style, linewidth=1, label=label)
    tail_ax.plot(t, zero - relative, color="tab:purple", linewidth=2, label="tail (relative to the body)")
    reference = frame["reference_deg"].to_numpy(dtype=float)
    if np.isfinite(reference).any():
        tail_ax.plot(t, zero - reference, color="black", linewidth=1, drawstyle="steps-post", label="reference")
    for target in targets_deg:
        tail_ax.axhline(target, color="black", linestyle="--", linewidth=0.8)
    tail_ax.set_ylabel("tail angle (°)\nclockwise from start")
    tail_ax.set_title(title or "Tail telemetry (Fig. 8 / Fig. 11 layout)")
    body_ax.plot(t, body, color="tab:green", linewidth=2, label=r"body $\theta_b$")
    body_ax.axhline(180, color="tab:green", linestyle="--", linewidth=0.8)
    if experiment_ms is not None:
        body_ax.axvline(
            experiment_ms,
            color="tab:red",
            linestyle="-.",
            linewidth=1.2,
            label=f"experiment: 180° at {experiment_ms:g} ms",
        )
    if measured is not None and len(measured):
        _draw_measured_telemetry(axes, measured, zero)
    body_ax.set_ylabel("body angle (°)")
    tail_ax.legend(loc="lower right", fontsize=8)
    body_ax.legend(loc="lower right", fontsize=8)
    volt_ax.plot(t, frame["voltage_V"], color="tab:blue", label="motor voltage")
    volt_ax.plot(t, frame["terminal_voltage_V"], color="tab:orange", label="battery terminal voltage")
    volt_ax.set_ylabel("voltage (V)")
    volt_ax.legend(loc="lower right", fontsize=8)
    amp_ax.plot(t, frame["current_A"], color="tab:blue", label="motor current")
    amp_ax.plot(t, frame["battery_current_A"], color="tab:orange", label="battery current")
    amp_ax.set_ylabel("current (A)")
    amp_ax.set_xlabel("time (ms)")
    amp_ax.legend(loc="lower right", fontsize=8)
    return figure


def _draw_measured_telemetry(axes: Any, measured: Any, zero: float) -> None:
    """The measured traces in the panels of :func:`telemetry_figure` (``zero``: the simulation's initial tail
    angle relative to the body, deg)."""
    tail_ax, body_ax, volt_ax, amp_ax = axes
    label = measured_label(measured)
    draw_measured(body_ax, measured, "body_angle_deg", label=label)
    if "tail_angle_deg" in measured.columns:
        draw_measured(
            tail_ax,
            measured,
            lambda part: (
                zero - (part["tail_angle_deg"].to_numpy(dtype=float) - part["body_angle_deg"].to_numpy(dtype=float))
            ),
            label=label,
        )
    for ax, column, what in (
        (volt_ax, "voltage_V", "measured motor voltage"),
        (amp_ax, "current_A", "measured motor current"),
    ):
        if column in measured.columns:
            draw_measured(ax, measured, column, label=measured_label(measured, what))
