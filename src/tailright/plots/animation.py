"""Animate a righting maneuver in the roll plane: ground, shell, body, tail, contact forces, clock, mode.

The robot is drawn by :mod:`tailright.plots.outline` (ground-frame coordinates, turned by ``-alpha`` on a
slope ``alpha`` so that gravity points down the page and the ground is inclined).

The moments of :func:`tailright.plots.marks.maneuver_marks` (impacts, the landing, the tail lock, the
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
from tailright.plots.figure import require_matplotlib
from tailright.plots.marks import ManeuverMark
from tailright.plots.outline import (
    RobotOutline,
    body_outline,
    leg_segments,
    leg_tips,
    shell_contact_point,
    shell_outline,
    tail_pivot,
    tail_tip,
)

ANIMATION_SUFFIXES: tuple[str, ...] = (".gif", ".mp4")
FORCE_SCALE_CM = 4.0
"""Length of a force arrow of one robot weight (cm)."""

_TRAJECTORY_COLUMNS: tuple[str, ...] = (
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
"""What :func:`animate` needs of a trajectory frame (the four after the angles: the shell's and the tail's forces)."""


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


MARK_SHOWN_MS = 25.0
"""How long after an impact or the landing its note stays under the clock (ms of the maneuver)."""


def mark_text(marks: Sequence[ManeuverMark], t_ms: float) -> str:
    """The notes shown at time ``t_ms``: recent impacts and the landing, then the lock and the decision once passed."""
    recent = [m.label for m in marks if m.kind in ("impact", "landing") and 0 <= t_ms - m.t_ms <= MARK_SHOWN_MS]
    lasting = [m.label for m in marks if m.kind in ("lock", "decided", "settled") and m.t_ms <= t_ms]
    return "\n".join([*recent[-2:], *lasting])


def check_movie(out: str | Path, fps: float) -> Path:
    """The movie's path, after the checks every animation makes: a .gif or .mp4 name, a positive frame rate."""
    target = Path(out)
    if target.suffix.lower() not in ANIMATION_SUFFIXES:
        raise TailrightInputError(f"expected a .gif or .mp4 file name, got {str(target)!r}", source="--out")
    if not fps > 0:
        raise TailrightInputError(f"expected a positive frame rate, got {fps}", source="--fps")
    return target


def _writer(suffix: str, fps: float) -> Any:
    """matplotlib's movie writer for ``suffix``: ffmpeg for MP4 (refused without it on PATH), else pillow (GIF)."""
    from matplotlib import animation as mpl_animation

    if suffix == ".mp4":
        if not mpl_animation.writers.is_available("ffmpeg"):
            raise TailrightInputError("MP4 needs ffmpeg on PATH; install it or write a .gif", source="--out")
        # matplotlib's stubs say ``fps: int``; both writers take any positive rate (a float here)
        writer: Any = mpl_animation.FFMpegWriter(fps=fps)  # type: ignore[arg-type]
    else:
        writer = mpl_animation.PillowWriter(fps=fps)  # type: ignore[arg-type]
    return writer


def _contact_forces(frame: Any, weight: float) -> tuple[dict[str, Any], list[str]]:
    """The contact-force columns (in weights) by column name, and the legs whose forces the frame carries."""
    forces = {c: frame[c].to_numpy(dtype=float) / weight for c in _TRAJECTORY_COLUMNS[5:9]}
    legs = [
        name
        for name in ("leg_minus", "leg_plus")
        if f"{name}_force_E1_N" in frame.columns and f"{name}_force_E2_N" in frame.columns
    ]
    for name in legs:
        for axis in ("E1", "E2"):
            forces[f"{name}_force_{axis}_N"] = frame[f"{name}_force_{axis}_N"].to_numpy(dtype=float) / weight
    return forces, legs


def _page_view(slope: float) -> Callable[[Any], Any]:
    """The map of ground-frame points (an (n, 2) array-like) to the page."""
    cos_a, sin_a = math.cos(slope), math.sin(slope)

    def view(points: Any) -> Any:
        """Ground frame -> the page: turned by -slope, so that gravity points down."""
        import numpy as np

        pts = np.asarray(points, dtype=float).reshape(-1, 2)
        return np.column_stack([cos_a * pts[:, 0] + sin_a * pts[:, 1], -sin_a * pts[:, 0] + cos_a * pts[:, 1]])

    return view


@dataclass
class _Scene:
    """The animation's figure and the artists each frame updates."""

    figure: Any
    ax: Any
    shell_line: Any
    shell_fill: Any
    body_line: Any
    leg_lines: list[Any]
    tail_line: Any
    com_dot: Any
    contacts: Any
    clock: Any
    mode_text: Any
    mark_note: Any


def _scene(outline: RobotOutline, x: Any, y: Any, view: Callable[[Any], Any], title: str | None) -> _Scene:
    """The figure: axes fitted to the maneuver, the ground, the empty artists of the robot and the texts."""
    import matplotlib.pyplot as plt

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
    return _Scene(
        figure, ax, shell_line, shell_fill, body_line, leg_lines, tail_line, com_dot, contacts, clock, mode_text,
        mark_note,
    )  # fmt: skip


def animate(  # noqa: PLR0913  (public API: keyword options of the movie)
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

    ``marks`` (:func:`tailright.plots.marks.maneuver_marks`) are noted under the clock; any contact-force
    columns beyond the shell's and the tail's (``leg_minus_force_E1_N``, ...) are drawn at the leg tips.
    """
    target = check_movie(out, fps)
    suffix = target.suffix.lower()
    missing = [c for c in _TRAJECTORY_COLUMNS if c not in frame.columns]
    if missing:
        raise TailrightInputError(f"not a trajectory: missing column(s) {', '.join(missing)}", source="trajectory")
    rows = frame_indices(frame["t_ms"].to_numpy(), frame_step_ms)
    target.parent.mkdir(parents=True, exist_ok=True)

    matplotlib = require_matplotlib()
    import matplotlib.pyplot as plt

    writer = _writer(suffix, fps)
    x = frame["x_cm"].to_numpy(dtype=float)
    y = frame["y_cm"].to_numpy(dtype=float)
    tb = frame["body_angle_deg"].to_numpy(dtype=float) * math.pi / 180
    tt = frame["tail_angle_deg"].to_numpy(dtype=float) * math.pi / 180
    forces, legs = _contact_forces(frame, outline.weight)
    t = frame["t_ms"].to_numpy(dtype=float)
    view = _page_view(outline.slope)
    modes = [str(m) for m in frame["mode"]]
    phases = [str(p) for p in frame["phase"]]
    scene = _scene(outline, x, y, view, title)
    arrows: list[Any] = []

    def draw(k: int) -> None:
        for arrow in arrows:
            arrow.remove()
        arrows.clear()
        shell = view(shell_outline(outline, x[k], y[k], tb[k]))
        scene.shell_line.set_data(shell[:, 0], shell[:, 1])
        scene.shell_fill.set_xy(shell)
        body = view(body_outline(outline, x[k], y[k], tb[k]))
        scene.body_line.set_data(body[:, 0], body[:, 1])
        for line, seg in zip(scene.leg_lines, leg_segments(outline, x[k], y[k], tb[k]), strict=True):
            drawn = view(seg)
            line.set_data(drawn[:, 0], drawn[:, 1])
        tip = tail_tip(outline, x[k], y[k], tt[k], tb[k])
        tail = view([tail_pivot(outline, x[k], y[k], tb[k]), tip])
        scene.tail_line.set_data(tail[:, 0], tail[:, 1])
        com = view([[x[k], y[k]]])[0]
        scene.com_dot.set_data([com[0]], [com[1]])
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
                    scene.ax.annotate(
                        "",
                        xy=(float(end[0]), float(end[1])),
                        xytext=(float(start[0]), float(start[1])),
                        arrowprops={"arrowstyle": "-|>", "color": "crimson", "linewidth": 2},
                    )
                )
        scene.contacts.set_data([p[0] for p in points], [p[1] for p in points])
        scene.clock.set_text(f"t = {t[k]:6.1f} ms   body {math.degrees(tb[k]):5.1f}°")
        scene.mode_text.set_text(modes[k] if modes[k].startswith(phases[k]) else f"{phases[k]}: {modes[k]}")
        scene.mark_note.set_text(mark_text(marks, t[k]))

    with matplotlib.rc_context({"animation.embed_limit": 50}):
        with writer.saving(scene.figure, str(target), dpi=dpi):
            for done, k in enumerate(rows, start=1):
                draw(k)
                writer.grab_frame()
                if on_frame is not None:
                    on_frame(done, len(rows))
    plt.close(scene.figure)
    return len(rows)


__all__ = [
    "ANIMATION_SUFFIXES",
    "FORCE_SCALE_CM",
    "MARK_SHOWN_MS",
    "animate",
    "check_movie",
    "frame_indices",
    "mark_text",
]
