"""Animate a righting maneuver in the roll plane: ground, shell, body, tail, contact forces, clock, mode.

Conventions of :mod:`tailright.physics.kernels`: world E1 right, E2 up, ground at y = 0;
the body angle runs CCW from inverted (0) to righted (pi); the body frame is
``e1 = (-cos th_b, -sin th_b)``, ``e2 = (sin th_b, -cos th_b)``, and a shell point
``(r_w cos phi, r_h sin phi)``, phi in [0, pi], sits at ``C.o.M. + x e1 + (y + h_c) e2``.
The tail pivots at the body-frame offset ``(pivot_x, pivot_y)`` from the C.o.M. (the paper: 0, 0),
i.e. at ``C.o.M. - pivot_x e1 - pivot_y e2``; its tip is ``l_t (cos th_t, sin th_t)`` from the pivot.
The two leg tips are the body points ``(-+leg_span/2, leg_height)``, at ``C.o.M. +- leg_span/2 e1 -
leg_height e2``. These are ground-frame coordinates; on a slope ``alpha`` the drawing turns them by
``-alpha`` so that gravity points down the page and the ground is inclined.

The moments of :func:`tailright.plots.maneuver_marks` (impacts, the landing, the tail lock, the
decision) are written under the clock for a while after they happen, and the tail lock and the
outcome stay on screen once they have happened.

GIF through matplotlib's ``PillowWriter`` (pillow ships with matplotlib); MP4 through
``FFMpegWriter`` when ffmpeg is on PATH. One frame per sampled time (:func:`frame_indices`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.plots import ManeuverMark, require_matplotlib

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
    pivot_x: float = 0.0
    pivot_y: float = 0.0
    leg_span: float | None = None
    """Distance between the leg tips (cm); ``None``: the body width."""
    leg_height: float | None = None
    """Leg-tip height above the C.o.M. (cm); ``None``: half the body height."""
    slope: float = 0.0
    """Ground slope (rad): the drawing is turned by ``-slope`` so that gravity points down."""

    @classmethod
    def from_robot(cls, robot: Any, surface: Any = None) -> RobotOutline:
        """From a :class:`tailright.profiles.schema.Robot` (SI) to cm; ``surface`` gives the slope."""
        return cls(
            major_radius=robot.shell.major_radius * 100,
            minor_radius=robot.shell.minor_radius * 100,
            offset=robot.shell.offset * 100,
            body_width=robot.body.width * 100,
            body_height=robot.body.height * 100,
            tail_length=robot.tail.length * 100,
            weight=robot.weight,
            pivot_x=robot.tail.pivot_x * 100,
            pivot_y=robot.tail.pivot_y * 100,
            leg_span=robot.body.leg_tip_span * 100,
            leg_height=robot.body.leg_tip_height * 100,
            slope=0.0 if surface is None else float(getattr(surface, "slope", 0.0)),
        )

    @property
    def leg_tip_span(self) -> float:
        """The leg span in use (cm)."""
        return self.body_width if self.leg_span is None else self.leg_span

    @property
    def leg_tip_height(self) -> float:
        """The leg height in use (cm)."""
        return self.body_height / 2 if self.leg_height is None else self.leg_height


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


def _body_point(x: float, y: float, theta: float, px: float, py: float) -> tuple[float, float]:
    """A point fixed in the body at body-frame ``(px, py)`` (the frame equal to the ground's at theta 0)."""
    e1, e2 = _body_frame(theta)
    return x - px * e1[0] - py * e2[0], y - px * e1[1] - py * e2[1]


def leg_tips(outline: RobotOutline, x: float, y: float, theta: float) -> list[tuple[float, float]]:
    """The two leg tips, body points (-leg_span/2, leg_height) and (+leg_span/2, leg_height), world cm."""
    half, height = outline.leg_tip_span / 2, outline.leg_tip_height
    return [_body_point(x, y, theta, -half, height), _body_point(x, y, theta, half, height)]


def leg_segments(outline: RobotOutline, x: float, y: float, theta: float) -> list[list[tuple[float, float]]]:
    """The two legs, each from the body box's edge on the side away from the shell to its tip, world cm."""
    half, hh = outline.leg_tip_span / 2, outline.body_height / 2
    root = min(hh, outline.leg_tip_height)
    return [
        [_body_point(x, y, theta, 0.6 * side * half, root), tip]
        for side, tip in zip((-1, 1), leg_tips(outline, x, y, theta), strict=True)
    ]


def tail_pivot(outline: RobotOutline, x: float, y: float, theta: float) -> tuple[float, float]:
    """The tail pivot, body point ``(pivot_x, pivot_y)``, world cm."""
    return _body_point(x, y, theta, outline.pivot_x, outline.pivot_y)


def shell_contact_point(outline: RobotOutline, x: float, y: float, theta: float) -> tuple[float, float]:
    """The lowest point of the shell (the contact point when it touches the ground), world cm."""
    points = shell_outline(outline, x, y, theta, n=721)
    k = int(points[:, 1].argmin())
    return float(points[k, 0]), float(points[k, 1])


def tail_tip(
    outline: RobotOutline, x: float, y: float, tail_angle: float, body_angle: float = 0.0
) -> tuple[float, float]:
    """The tail tip in world cm: the pivot plus ``l_t (cos th_t, sin th_t)`` (angles in rad; the body angle
    places an offset pivot, and does not matter for the paper's pivot at the C.o.M.)."""
    px, py = tail_pivot(outline, x, y, body_angle)
    return px + outline.tail_length * math.cos(tail_angle), py + outline.tail_length * math.sin(tail_angle)


MARK_SHOWN_MS = 25.0
"""How long after an impact or the landing its note stays under the clock (ms of the maneuver)."""


def mark_text(marks: Sequence[ManeuverMark], t_ms: float) -> str:
    """The notes shown at time ``t_ms``: recent impacts and the landing, then the lock and the decision once passed."""
    recent = [m.label for m in marks if m.kind in ("impact", "landing") and 0 <= t_ms - m.t_ms <= MARK_SHOWN_MS]
    lasting = [m.label for m in marks if m.kind in ("lock", "decided", "settled") and m.t_ms <= t_ms]
    return "\n".join([*recent[-2:], *lasting])


def animate(
    frame: Any,
    outline: RobotOutline,
    out: str | Path,
    *,
    fps: float = 20.0,
    frame_step_ms: float = 5.0,
    title: str | None = None,
    dpi: int = 80,
    marks: Sequence[ManeuverMark] = (),
    on_frame: Callable[[int, int], None] | None = None,
) -> int:
    """Write the animation of a trajectory frame to ``out`` (.gif or .mp4); returns the number of frames.
    ``on_frame(done, total)`` is called after each frame is written (a progress bar).

    ``marks`` (:func:`tailright.plots.maneuver_marks`) are noted under the clock; any contact-force
    columns beyond the shell's and the tail's (``leg_minus_force_E1_N``, ...) are drawn at the leg tips.
    """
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
    legs = [
        name
        for name in ("leg_minus", "leg_plus")
        if f"{name}_force_E1_N" in frame.columns and f"{name}_force_E2_N" in frame.columns
    ]
    for name in legs:
        for axis in ("E1", "E2"):
            forces[f"{name}_force_{axis}_N"] = frame[f"{name}_force_{axis}_N"].to_numpy(dtype=float) / outline.weight
    t = frame["t_ms"].to_numpy(dtype=float)
    cos_a, sin_a = math.cos(outline.slope), math.sin(outline.slope)

    def view(points: Any) -> Any:
        """Ground frame -> the page: turned by -slope, so that gravity points down."""
        import numpy as np

        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.column_stack([cos_a * pts[:, 0] + sin_a * pts[:, 1], -sin_a * pts[:, 0] + cos_a * pts[:, 1]])

    modes = [str(m) for m in frame["mode"]]
    phases = [str(p) for p in frame["phase"]]

    reach = max(outline.major_radius, outline.tail_length) + 2
    figure, ax = plt.subplots(figsize=(6.4, 4.8), layout="constrained")
    ax.set_aspect("equal")
    corners = view(
        [
            [x.min() - reach, -2.0],
            [x.max() + reach, -2.0],
            [x.min() - reach, y.max() + reach * 0.8],
            [x.max() + reach, y.max() + reach * 0.8],
        ]
    )
    centre = view([[float(x.mean()), 0.0]])[0]
    ax.set_xlim(float(corners[:, 0].min()), float(corners[:, 0].max()))
    ax.set_ylim(float(min(corners[:, 1].min(), centre[1] - 2.0)), float(corners[:, 1].max()))
    ax.set_xlabel("E1 (cm)" if not outline.slope else "horizontal (cm)")
    ax.set_ylabel("E2 (cm)" if not outline.slope else "vertical (cm)")
    ax.set_title(title or "Righting maneuver, roll plane")
    span = float(x.max() - x.min()) + 4 * reach
    ground = view([[x.min() - 2 * reach - span, 0.0], [x.max() + 2 * reach + span, 0.0]])
    below = view([[x.min() - 2 * reach - span, -40.0], [x.max() + 2 * reach + span, -40.0]])
    ax.fill([*ground[:, 0], *below[::-1, 0]], [*ground[:, 1], *below[::-1, 1]], color="0.8", zorder=0)
    ax.plot(ground[:, 0], ground[:, 1], color="0.3", linewidth=1.5)
    if outline.slope:
        ax.text(0.02, 0.04, f"slope {math.degrees(outline.slope):+g}°", transform=ax.transAxes, fontsize=8)
    (shell_line,) = ax.plot([], [], color="tab:blue", linewidth=2.5, label="shell")
    (shell_fill,) = ax.fill([0, 0], [0, 0], color="tab:blue", alpha=0.15, linewidth=0)
    (body_line,) = ax.plot([], [], color="0.2", linewidth=1.5)
    leg_lines = [ax.plot([], [], color="0.2", linewidth=2)[0] for _ in range(2)]
    (tail_line,) = ax.plot([], [], color="tab:orange", linewidth=3, solid_capstyle="round", label="tail")
    (com_dot,) = ax.plot([], [], marker="o", color="black", markersize=4)
    (contacts,) = ax.plot([], [], linestyle="none", marker="o", color="crimson", markersize=6, label="contact")
    arrows: list[Any] = []
    clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, ha="left", va="top", fontsize=11, family="monospace")
    mode_text = ax.text(0.02, 0.88, "", transform=ax.transAxes, ha="left", va="top", fontsize=9)
    mark_note = ax.text(0.02, 0.81, "", transform=ax.transAxes, ha="left", va="top", fontsize=9, color="tab:purple")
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
        shell = view(shell_outline(outline, x[k], y[k], tb[k]))
        shell_line.set_data(shell[:, 0], shell[:, 1])
        shell_fill.set_xy(shell)
        body = view(body_outline(outline, x[k], y[k], tb[k]))
        body_line.set_data(body[:, 0], body[:, 1])
        for line, seg in zip(leg_lines, leg_segments(outline, x[k], y[k], tb[k]), strict=True):
            drawn = view(seg)
            line.set_data(drawn[:, 0], drawn[:, 1])
        tip = tail_tip(outline, x[k], y[k], tt[k], tb[k])
        tail = view([tail_pivot(outline, x[k], y[k], tb[k]), tip])
        tail_line.set_data(tail[:, 0], tail[:, 1])
        com = view([[x[k], y[k]]])[0]
        com_dot.set_data([com[0]], [com[1]])
        applied = [
            (
                shell_contact_point(outline, x[k], y[k], tb[k]),
                forces["body_force_E1_N"][k],
                forces["body_force_E2_N"][k],
            ),
            (tip, forces["tail_force_E1_N"][k], forces["tail_force_E2_N"][k]),
        ]
        leg_points = dict(zip(("leg_minus", "leg_plus"), leg_tips(outline, x[k], y[k], tb[k]), strict=True))
        applied += [(leg_points[n], forces[f"{n}_force_E1_N"][k], forces[f"{n}_force_E2_N"][k]) for n in legs]
        points = []
        for point, fx, fy in applied:
            if math.hypot(fx, fy) > 1e-9:
                start, end = view([point, (point[0] + FORCE_SCALE_CM * fx, point[1] + FORCE_SCALE_CM * fy)])
                points.append(start)
                arrows.append(
                    ax.annotate(
                        "",
                        xy=(float(end[0]), float(end[1])),
                        xytext=(float(start[0]), float(start[1])),
                        arrowprops={"arrowstyle": "-|>", "color": "crimson", "linewidth": 2},
                    )
                )
        contacts.set_data([p[0] for p in points], [p[1] for p in points])
        clock.set_text(f"t = {t[k]:6.1f} ms   body {math.degrees(tb[k]):5.1f}°")
        mode_text.set_text(modes[k] if modes[k].startswith(phases[k]) else f"{phases[k]}: {modes[k]}")
        mark_note.set_text(mark_text(marks, t[k]))

    with matplotlib.rc_context({"animation.embed_limit": 50}):
        with writer.saving(figure, str(target), dpi=dpi):
            for done, k in enumerate(rows, start=1):
                draw(k)
                writer.grab_frame()
                if on_frame is not None:
                    on_frame(done, len(rows))
    plt.close(figure)
    return len(rows)


__all__ = [
    "ANIMATION_SUFFIXES",
    "FORCE_SCALE_CM",
    "MARK_SHOWN_MS",
    "RobotOutline",
    "animate",
    "body_outline",
    "frame_indices",
    "leg_segments",
    "leg_tips",
    "mark_text",
    "shell_contact_point",
    "shell_outline",
    "tail_pivot",
    "tail_tip",
]
