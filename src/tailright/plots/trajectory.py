"""Fig. 5 layout of one maneuver: contact modes, body and tail angle, contact forces / weight, motor torque."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from tailright.errors import TailrightInputError
from tailright.plots.figure import _require_columns, require_matplotlib
from tailright.plots.marks import _MARK_STYLE, CONTACT_NAMES, ManeuverMark, mode_intervals
from tailright.plots.measured import check_measured, draw_measured, measured_label, time_span
from tailright.plots.mode_band import _mode_band

_FORCE_SERIES: tuple[tuple[str, str, str, str], ...] = (
    ("body_force_E1_N", r"shell $F_b\cdot E_1$", "tab:blue", "--"),
    ("body_force_E2_N", r"shell $F_b\cdot E_2$", "tab:blue", "-"),
    ("tail_force_E1_N", r"tail $F_t\cdot E_1$", "tab:orange", "--"),
    ("tail_force_E2_N", r"tail $F_t\cdot E_2$", "tab:orange", "-"),
)


def trajectory_figure(
    frame: Any,
    *,
    weight: float,
    title: str | None = None,
    size: tuple[float, float] | None = None,
    marks: Sequence[ManeuverMark] = (),
    measured: Any | None = None,
) -> Any:
    """Fig. 5 layout: contact modes, body and tail angle, contact forces / weight and motor torque vs time.

    ``frame`` is :meth:`Trajectory.to_pandas` output (``t_ms``, ``body_angle_deg``, ...,
    ``mode``, ``phase``); ``weight`` is the robot's m g in newtons. The interval without
    ground contact (``phase == "flight"``) is shaded in every panel. ``marks``
    (:func:`~tailright.plots.marks.maneuver_marks`: impacts, the tail lock, the landing, the decision) are vertical
    lines through every panel, labelled in the angle panel. Any further contact-force columns
    the trajectory carries (``leg_minus_force_E2_N``: the legs of the physical maneuver) are
    drawn beside the shell's and the tail's.

    ``measured`` (a telemetry frame, :mod:`tailright.plots.measured`) draws every measured trial's body angle
    in the angle panel, and its tail angle when the frame has ``tail_angle_deg`` (absolute, like the
    simulated one); the time axis then covers the measurement too, the simulated body angle held (dotted) at
    its last value after the run's end, as the RMS deviation of ``--measured`` compares it.
    """
    needed = ["t_ms", "body_angle_deg", "tail_angle_deg", "motor_torque_mNm", "mode", "phase"]
    _require_columns(frame, needed + [c for c, *_ in _FORCE_SERIES], "the Fig. 5 plot")
    if measured is not None:
        check_measured(measured)
    if not weight > 0:
        raise TailrightInputError(f"expected a positive robot weight, got {weight}", source="weight")
    require_matplotlib()
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(
        4,
        1,
        figsize=size or (8.0, 8.0),
        sharex=True,
        layout="constrained",
        gridspec_kw={"height_ratios": [0.55, 2, 2, 1.5]},
    )
    band_ax, angle_ax, force_ax, torque_ax = axes
    t = frame["t_ms"].to_numpy(dtype=float)
    modes = [str(m) for m in frame["mode"]]
    phases = [str(p) for p in frame["phase"]]

    # contact modes as bands: a label where it fits its interval, every colour in the legend below
    _mode_band(band_ax, figure, t, modes)
    band_ax.set_yticks([])
    band_ax.set_ylim(0, 1)
    band_ax.set_ylabel("mode", rotation=0, ha="right", va="center")
    band_ax.set_title(title or "Righting maneuver (Fig. 5 layout)")

    flights = [(s, e) for s, e, p in mode_intervals(t, phases) if p == "flight"]
    for ax in (angle_ax, force_ax, torque_ax):
        for start, end in flights:
            ax.axvspan(start, end, color="0.85", zorder=0)
        ax.grid(True, alpha=0.3)

    span = _angle_panel(angle_ax, frame, t, measured)

    for column, label, color, style in [*_FORCE_SERIES, *_extra_force_series(frame)]:
        force_ax.plot(
            t, frame[column].to_numpy(dtype=float) / weight, label=label, color=color, linestyle=style, linewidth=1.8
        )
    force_ax.axhline(0, color="black", linewidth=0.8)
    force_ax.set_ylabel("contact force (× weight)")
    force_ax.legend(loc="upper right", fontsize=9, ncols=2)

    torque_ax.plot(t, frame["motor_torque_mNm"], color="tab:red", linewidth=2, label=r"motor torque $\tau$")
    torque_ax.set_ylabel("motor torque (mN·m)")
    torque_ax.set_xlabel("time (ms)")
    if flights:
        start, end = flights[0]
        torque_ax.text(
            (start + end) / 2,
            0.5,
            "no ground contact",
            transform=torque_ax.get_xaxis_transform(),
            ha="center",
            va="center",
            fontsize=9,
            color="0.35",
        )
    # the marks' labels, rotated, need about their font's height of room: a mark closer than that to the
    # one labelled before it keeps its line but not its label (the lines' styles tell the kinds apart)
    room = 1.4 * 7 / 72.0 / (figure.get_size_inches()[0] * 0.85) * (span[1] - span[0])
    labelled = -math.inf
    for mark in marks:
        color, style = _MARK_STYLE.get(mark.kind, ("0.45", "--"))
        for ax in (angle_ax, force_ax, torque_ax):
            ax.axvline(mark.t_ms, color=color, linestyle=style, linewidth=1.0, zorder=1)
        if mark.t_ms - labelled < room:
            continue
        labelled = mark.t_ms
        angle_ax.text(
            mark.t_ms,
            0.98,
            f" {mark.label}",
            transform=angle_ax.get_xaxis_transform(),
            rotation=90,
            ha="right",
            va="top",
            fontsize=7,
            color=color,
        )
    torque_ax.set_xlim(*span)
    return figure


def _angle_panel(angle_ax: Any, frame: Any, t: Any, measured: Any | None) -> tuple[float, float]:
    """The body and tail angles, simulated and (``measured``) measured, 45 deg ticks covering them all;
    returns the time span the figure shows (the simulation's, widened to the measurement's)."""
    import numpy as np

    body = frame["body_angle_deg"].to_numpy(dtype=float)
    angle_ax.plot(t, body, label=r"body $\theta_b$", color="tab:green", linewidth=2)
    angle_ax.plot(t, frame["tail_angle_deg"], label=r"tail $\theta_t$", color="tab:purple", linewidth=2)
    angle_ax.set_ylabel("angle (°)")
    angles = [frame[["body_angle_deg", "tail_angle_deg"]].to_numpy(dtype=float).ravel()]
    span = (float(t[0]), float(t[-1]))
    if measured is not None and len(measured):
        tail = "tail_angle_deg" in measured.columns
        what = "measured body" if tail else "measured"
        draw_measured(angle_ax, measured, "body_angle_deg", label=measured_label(measured, what))
        angles.append(measured["body_angle_deg"].to_numpy(dtype=float))
        if tail:
            draw_measured(
                angle_ax, measured, "tail_angle_deg", label=measured_label(measured, "measured tail"), color="0.5"
            )
            angles.append(measured["tail_angle_deg"].to_numpy(dtype=float))
        first, last = time_span(measured)
        if last > span[1]:  # what the RMS deviation compares the later samples with: the final angle, held
            angle_ax.plot([span[1], last], [body[-1], body[-1]], color="tab:green", linestyle=":", linewidth=1.5)
        span = (min(span[0], first), max(span[1], last))
    values = np.concatenate(angles)
    low = min(-90, 45 * math.floor(float(values.min()) / 45))
    high = max(180, 45 * math.ceil(float(values.max()) / 45))
    angle_ax.set_yticks(range(low, high + 1, 45 if high - low <= 360 else 90))
    angle_ax.legend(loc="upper left", fontsize=9)
    return span


def _extra_force_series(frame: Any) -> list[tuple[str, str, str, str]]:
    """Force columns beyond the shell's and the tail's (the legs), as ``_FORCE_SERIES`` entries."""
    known = {column for column, *_ in _FORCE_SERIES}
    colors = ("tab:brown", "tab:pink", "tab:olive", "tab:cyan")
    series = []
    names = [c[: -len("_force_E2_N")] for c in frame.columns if c.endswith("_force_E2_N") and c not in known]
    for k, name in enumerate(names):
        label = CONTACT_NAMES.get(name, name.replace("_", " "))
        color = colors[k % len(colors)]
        if f"{name}_force_E1_N" in frame.columns:
            series.append((f"{name}_force_E1_N", f"{label} $E_1$", color, "--"))
        series.append((f"{name}_force_E2_N", f"{label} $E_2$", color, "-"))
    return series
