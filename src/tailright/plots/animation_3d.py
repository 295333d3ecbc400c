"""``tailright animate --model 3d``: a 3D maneuver (:class:`tailright.threed.simulate.Result3D`) as a GIF or MP4,
drawn with matplotlib's 3D axes (no GL context needed): the ground, the shell's sections and outline, the leg
tips, the tail, a clock and the roll."""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

from tailright.plots.animation import _writer, check_movie, frame_indices
from tailright.plots.figure import require_matplotlib


def _rotation(qw: float, qx: float, qy: float, qz: float) -> Any:
    import numpy as np

    return np.array(
        [
            [1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy - qz * qw), 2 * (qx * qz + qy * qw)],
            [2 * (qx * qy + qz * qw), 1 - 2 * (qx * qx + qz * qz), 2 * (qy * qz - qx * qw)],
            [2 * (qx * qz - qy * qw), 2 * (qy * qz + qx * qw), 1 - 2 * (qx * qx + qy * qy)],
        ]
    )


def _tail_points(robot: Any, geometry: Any, hinge: float) -> Any:
    """The tail's pivot and tip in the body frame at hinge angle ``hinge`` (from its start)."""
    import numpy as np

    from tailright.threed.mjcf import initial_tail_angle

    angle = initial_tail_angle(robot, geometry) + hinge
    tilt = geometry.shaft_tilt
    direction = np.array([math.cos(angle), math.sin(angle) * math.cos(tilt), -math.sin(angle) * math.sin(tilt)])
    pivot = np.array([robot.tail.pivot_x, robot.tail.pivot_y, geometry.mount_x])
    return np.vstack([pivot, pivot + robot.tail.length * direction])


def animate_3d(
    result: Any,
    robot: Any,
    out: str | Path,
    *,
    fps: float = 20.0,
    frame_step_ms: float = 5.0,
    dpi: int = 80,
    title: str | None = None,
    on_frame: Callable[[int, int], None] | None = None,
) -> int:
    """Write the animation of ``result`` (a 3D maneuver of ``robot``) to ``out``; returns the number of frames."""
    target = check_movie(out, fps)
    suffix = target.suffix.lower()
    require_matplotlib()
    import matplotlib.pyplot as plt
    import numpy as np

    from tailright.threed.geometry import geometry_of, shell_slices

    geometry = geometry_of(robot)
    sections = [points[: len(points) // 2] for points in shell_slices(robot, geometry)]  # one layer of each slice
    body = robot.body
    legs = np.array(
        [
            [sx * body.leg_tip_span / 2, body.leg_tip_height, sz * geometry.leg_base / 2]
            for sx in (-1.0, 1.0)
            for sz in (-1.0, 1.0)
        ]
    )
    t = result.trajectory
    times_ms = np.asarray(t["time"]) * 1e3
    rows = frame_indices(times_ms, frame_step_ms)
    writer = _writer(suffix, fps)
    span = max(geometry.shell_length, 2 * robot.tail.length) * 0.9
    centre_x = float(np.mean(t["x"]))
    figure = plt.figure(figsize=(6.4, 4.8))
    axes = figure.add_subplot(projection="3d")
    target.parent.mkdir(parents=True, exist_ok=True)

    def world(points: Any, k: int) -> Any:
        rotation = _rotation(t["qw"][k], t["qx"][k], t["qy"][k], t["qz"][k])
        moved = points @ rotation.T + np.array([t["x"][k], t["y"][k], t["z"][k]])
        return moved[:, 0], moved[:, 2], moved[:, 1]  # plot axes: x, the long axis, up

    try:
        with writer.saving(figure, str(target), dpi):
            for n, k in enumerate(rows):
                axes.cla()
                ground = np.linspace(-span, span, 2)
                gx, gz = np.meshgrid(ground + centre_x, ground)
                axes.plot_surface(gx, gz, np.zeros_like(gx), color="0.85", alpha=0.4)
                for section in sections:
                    axes.plot(*world(np.vstack([section, section[:1]]), k), color="tab:blue", linewidth=1.2)
                for end in (0, -1):  # the outline along the shell: the sections' ends and lowest points
                    axes.plot(*world(np.array([s[end] for s in sections]), k), color="tab:blue", linewidth=0.8)
                axes.scatter(*world(legs, k), color="black", s=8)
                axes.plot(*world(_tail_points(robot, geometry, t["tail"][k]), k), color="tab:red", linewidth=2.0)
                axes.set_xlim(centre_x - span, centre_x + span)
                axes.set_ylim(-span, span)
                axes.set_zlim(0.0, span)
                axes.set_box_aspect((2, 2, 1))
                axes.set_xlabel("x (m)")
                axes.set_ylabel("long axis (m)")
                axes.set_zlabel("up (m)")
                axes.set_title(
                    (title or "3D maneuver (MuJoCo)")
                    + f"\nt = {times_ms[k]:.0f} ms, roll {math.degrees(t['roll'][k]):.0f}°, "
                    f"pitch {math.degrees(t['pitch'][k]):.0f}°, yaw {math.degrees(t['yaw'][k]):.0f}°",
                    fontsize=9,
                )
                writer.grab_frame()
                if on_frame is not None:
                    on_frame(n + 1, len(rows))
    finally:
        plt.close(figure)
    return len(rows)


__all__ = ["animate_3d"]
