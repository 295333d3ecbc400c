"""The robot drawn in the roll plane: its outline (:class:`RobotOutline`, in cm) and the world points of its
shell, body, legs and tail.

Conventions of :mod:`tailright.physics.kernels`: world E1 right, E2 up, ground at y = 0;
the body angle runs CCW from inverted (0) to righted (pi); the body frame is
``e1 = (-cos th_b, -sin th_b)``, ``e2 = (sin th_b, -cos th_b)``, and a shell point
``(r_w cos phi, r_h sin phi)``, phi in [0, pi], sits at ``C.o.M. + x e1 + (y + h_c) e2``.
The tail pivots at the body-frame offset ``(pivot_x, pivot_y)`` from the C.o.M. (the paper: 0, 0),
i.e. at ``C.o.M. - pivot_x e1 - pivot_y e2``; its tip is ``l_t (cos th_t, sin th_t)`` from the pivot.
The two leg tips are the body points ``(-+leg_span/2, leg_height)``, at ``C.o.M. +- leg_span/2 e1 -
leg_height e2``. These are ground-frame coordinates; on a slope ``alpha`` the drawing turns them by
``-alpha`` so that gravity points down the page and the ground is inclined.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any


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


__all__ = [
    "RobotOutline",
    "body_outline",
    "leg_segments",
    "leg_tips",
    "shell_contact_point",
    "shell_outline",
    "tail_pivot",
    "tail_tip",
]
