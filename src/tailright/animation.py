"""Animate a righting maneuver in the roll plane: ground, shell, body, tail, contact forces, clock, mode.

Conventions of :mod:`tailright.physics.kernels`: world E1 right, E2 up, ground at y = 0;
the body angle runs CCW from inverted (0) to righted (pi); the body frame is
``e1 = (-cos th_b, -sin th_b)``, ``e2 = (sin th_b, -cos th_b)``, and a shell point
``(r_w cos phi, r_h sin phi)``, phi in [0, pi], sits at ``C.o.M. + x e1 + (y + h_c) e2``.
The tail pivots at the body C.o.M.; its tip is at ``(x + l_t cos th_t, y + l_t sin th_t)``.

GIF through matplotlib's ``PillowWriter`` (pillow ships with matplotlib); MP4 through
``FFMpegWriter`` when ffmpeg is on PATH. One frame per sampled time (:func:`frame_indices`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.plots import require_matplotlib

ANIMATION_SUFFIXES: tuple[str, ...] = (".gif", ".mp4")
FORCE_SCALE_CM = 4.0
"""Length of a force arrow of one robot weight (cm)."""


@dataclass(frozen=True)
class RobotOutline:
    """What the drawing needs of a robot, in cm (and its weight in N)."""

    major_radius: float
    minor_radius: float
    offset: float
    body_width: float
    body_height: float
    tail_length: float
    weight: float

    @classmethod
    def from_robot(cls, robot: Any) -> RobotOutline:
        """From a :class:`tailright.profiles.schema.Robot` (SI) to cm."""
        return cls(
            major_radius=robot.shell.major_radius * 100,
            minor_radius=robot.shell.minor_radius * 100,
            offset=robot.shell.offset * 100,
            body_width=robot.body.width * 100,
            body_height=robot.body.height * 100,
            tail_length=robot.tail.length * 100,
            weight=robot.weight,
        )


def frame_indices(times_ms: Any, step_ms: float) -> list[int]:
    """Rows of the trajectory to draw: the first row at or after 0, step, 2 step, ... and the last row.

    One frame per sampled time; never the same row twice.
    """
    import numpy as np

    t = np.asarray(times_ms, dtype=float)
    if t.size == 0:
        raise TailrightInputError("the trajectory has no samples", source="trajectory")
    if not step_ms > 0:
        raise TailrightInputError(f"expected a positive frame step, got {step_ms} ms", source="--frame-step")
    targets = np.arange(t[0], t[-1], step_ms)
    rows = np.searchsorted(t, targets - 1e-9 * max(step_ms, 1.0), side="left")
    picked: list[int] = []
    for row in [*rows.tolist(), t.size - 1]:
        row = min(int(row), t.size - 1)
        if not picked or row != picked[-1]:
            picked.append(row)
    return picked


def _body_frame(theta: float) -> tuple[tuple[float, float], tuple[float, float]]:
    return (-math.cos(theta), -math.sin(theta)), (math.sin(theta), -math.cos(theta))


def shell_outline(outline: RobotOutline, x: float, y: float, theta: float, n: int = 121) -> Any:
    """World coordinates (cm) of the half-ellipse shell, shape (n, 2)."""
    import numpy as np

    e1, e2 = _body_frame(theta)
    phi = np.linspace(0.0, math.pi, n)
    u = outline.major_radius * np.cos(phi)
    v = outline.minor_radius * np.sin(phi) + outline.offset
    return np.column_stack([x + u * e1[0] + v * e2[0], y + u * e1[1] + v * e2[1]])


def body_outline(outline: RobotOutline, x: float, y: float, theta: float) -> Any:
    """World coordinates (cm) of the body box (w x h about the C.o.M.), closed polygon."""
    import numpy as np

    e1, e2 = _body_frame(theta)
    hw, hh = outline.body_width / 2, outline.body_height / 2
    corners = [(-hw, -hh), (hw, -hh), (hw, hh), (-hw, hh), (-hw, -hh)]
    return np.array([[x + a * e1[0] + b * e2[0], y + a * e1[1] + b * e2[1]] for a, b in corners])


def leg_segments(outline: RobotOutline, x: float, y: float, theta: float) -> list[list[tuple[float, float]]]:
    """Three short legs on the side away from the shell (the -e2 side), world cm."""
    e1, e2 = _body_frame(theta)
    hw, hh = outline.body_width / 2, outline.body_height / 2
    legs = []
    for a in (-0.7 * hw, 0.0, 0.7 * hw):
        start = (x + a * e1[0] - hh * e2[0], y + a * e1[1] - hh * e2[1])
        end = (x + a * e1[0] - 1.6 * hh * e2[0], y + a * e1[1] - 1.6 * hh * e2[1])
        legs.append([start, end])
    return legs


def shell_contact_point(outline: RobotOutline, x: float, y: float, theta: float) -> tuple[float, float]:
    """The lowest point of the shell (the contact point when it touches the ground), world cm."""
    points = shell_outline(outline, x, y, theta, n=721)
    k = int(points[:, 1].argmin())
    return float(points[k, 0]), float(points[k, 1])


def tail_tip(outline: RobotOutline, x: float, y: float, tail_angle: float) -> tuple[float, float]:
    """The tail tip in world cm: ``(x + l_t cos th_t, y + l_t sin th_t)`` (``tail_angle`` in rad)."""
    return x + outline.tail_length * math.cos(tail_angle), y + outline.tail_length * math.sin(tail_angle)


def animate(
    frame: Any,
    outline: RobotOutline,
    out: str | Path,
    *,
    fps: float = 20.0,
    frame_step_ms: float = 5.0,
    title: str | None = None,
    dpi: int = 80,
) -> int:
    """Write the animation of a trajectory frame to ``out`` (.gif or .mp4); returns the number of frames."""
    target = Path(out)
    suffix = target.suffix.lower()
    if suffix not in ANIMATION_SUFFIXES:
        raise TailrightInputError(f"expected a .gif or .mp4 file name, got {str(target)!r}", source="--out")
    if not fps > 0:
        raise TailrightInputError(f"expected a positive frame rate, got {fps}", source="--fps")
    needed = (
        "t_ms",
        "x_cm",
        "y_cm",
        "body_angle_deg",
        "tail_angle_deg",
        "body_force_E1_N",
        "body_force_E2_N",
        "tail_force_E1_N",
        "tail_force_E2_N",
        "mode",
        "phase",
    )
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise TailrightInputError(f"not a trajectory: missing column(s) {', '.join(missing)}", source="trajectory")
    rows = frame_indices(frame["t_ms"].to_numpy(), frame_step_ms)
    target.parent.mkdir(parents=True, exist_ok=True)

    matplotlib = require_matplotlib()
    import matplotlib.pyplot as plt
    from matplotlib import animation as mpl_animation

    if suffix == ".mp4":
        if not mpl_animation.writers.is_available("ffmpeg"):
            raise TailrightInputError("MP4 needs ffmpeg on PATH; install it or write a .gif", source="--out")
        writer: Any = mpl_animation.FFMpegWriter(fps=fps)
    else:
        writer = mpl_animation.PillowWriter(fps=fps)

    x = frame["x_cm"].to_numpy(dtype=float)
    y = frame["y_cm"].to_numpy(dtype=float)
    tb = frame["body_angle_deg"].to_numpy(dtype=float) * math.pi / 180
    tt = frame["tail_angle_deg"].to_numpy(dtype=float) * math.pi / 180
    forces = {c: frame[c].to_numpy(dtype=float) / outline.weight for c in needed[5:9]}
    t = frame["t_ms"].to_numpy(dtype=float)
    modes = [str(m) for m in frame["mode"]]
    phases = [str(p) for p in frame["phase"]]

    reach = max(outline.major_radius, outline.tail_length) + 2
    figure, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    ax.set_aspect("equal")
    ax.set_xlim(float(x.min()) - reach, float(x.max()) + reach)
    ax.set_ylim(-2.0, float(y.max()) + reach * 0.8)
    ax.set_xlabel("E1 (cm)")
    ax.set_ylabel("E2 (cm)")
    ax.set_title(title or "Righting maneuver, roll plane")
    ax.axhspan(-10, 0, color="0.8", zorder=0)
    ax.axhline(0, color="0.3", linewidth=1.5)
    (shell_line,) = ax.plot([], [], color="tab:blue", linewidth=2.5, label="shell")
    (shell_fill,) = ax.fill([0, 0], [0, 0], color="tab:blue", alpha=0.15, linewidth=0)
    (body_line,) = ax.plot([], [], color="0.2", linewidth=1.5)
    leg_lines = [ax.plot([], [], color="0.2", linewidth=2)[0] for _ in range(3)]
    (tail_line,) = ax.plot([], [], color="tab:orange", linewidth=3, solid_capstyle="round", label="tail")
    (com_dot,) = ax.plot([], [], marker="o", color="black", markersize=4)
    (contacts,) = ax.plot([], [], linestyle="none", marker="o", color="crimson", markersize=6, label="contact")
    arrows: list[Any] = []
    clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, ha="left", va="top", fontsize=11, family="monospace")
    mode_text = ax.text(0.02, 0.88, "", transform=ax.transAxes, ha="left", va="top", fontsize=9)
    ax.text(
        0.98,
        0.96,
        f"arrow: 1 weight = {FORCE_SCALE_CM:g} cm",
        transform=ax.transAxes,
        ha="right",
        va="top",
        fontsize=8,
        color="crimson",
    )
    ax.legend(loc="upper right", bbox_to_anchor=(1.0, 0.9), fontsize=8)

    def draw(k: int) -> None:
        for arrow in arrows:
            arrow.remove()
        arrows.clear()
        shell = shell_outline(outline, x[k], y[k], tb[k])
        shell_line.set_data(shell[:, 0], shell[:, 1])
        shell_fill.set_xy(shell)
        body = body_outline(outline, x[k], y[k], tb[k])
        body_line.set_data(body[:, 0], body[:, 1])
        for line, seg in zip(leg_lines, leg_segments(outline, x[k], y[k], tb[k]), strict=True):
            line.set_data([seg[0][0], seg[1][0]], [seg[0][1], seg[1][1]])
        tip = tail_tip(outline, x[k], y[k], tt[k])
        tail_line.set_data([x[k], tip[0]], [y[k], tip[1]])
        com_dot.set_data([x[k]], [y[k]])
        points = []
        for point, fx, fy in (
            (
                shell_contact_point(outline, x[k], y[k], tb[k]),
                forces["body_force_E1_N"][k],
                forces["body_force_E2_N"][k],
            ),
            (tip, forces["tail_force_E1_N"][k], forces["tail_force_E2_N"][k]),
        ):
            if math.hypot(fx, fy) > 1e-9:
                points.append(point)
                arrows.append(
                    ax.annotate(
                        "",
                        xy=(point[0] + FORCE_SCALE_CM * fx, point[1] + FORCE_SCALE_CM * fy),
                        xytext=point,
                        arrowprops={"arrowstyle": "-|>", "color": "crimson", "linewidth": 2},
                    )
                )
        contacts.set_data([p[0] for p in points], [p[1] for p in points])
        clock.set_text(f"t = {t[k]:6.1f} ms   body {math.degrees(tb[k]):5.1f}°")
        mode_text.set_text(modes[k] if modes[k].startswith(phases[k]) else f"{phases[k]}: {modes[k]}")

    with matplotlib.rc_context({"animation.embed_limit": 50}):
        with writer.saving(figure, str(target), dpi=dpi):
            for k in rows:
                draw(k)
                writer.grab_frame()
    plt.close(figure)
    return len(rows)


__all__ = [
    "ANIMATION_SUFFIXES",
    "FORCE_SCALE_CM",
    "RobotOutline",
    "animate",
    "body_outline",
    "frame_indices",
    "shell_contact_point",
    "shell_outline",
    "tail_tip",
]
