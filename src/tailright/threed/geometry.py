"""The 3D geometry of a robot: its profile's 3D keys, or stated defaults; and the shell as a convex point set.

Frames (the planar model's, extended): world x along the ground (the planar E1), y up (E2, the ground's normal),
z along the robot's long axis, its roll axis (E3: a counter-clockwise roll about z is the planar model's
counter-clockwise body angle). Body frame: x across the width, y from the shell toward the legs (up when the
robot lies inverted), z forward along the long axis; origin at the body's C.o.M.

Defaults (assumptions, stated): the shell is :data:`DEFAULT_SHELL_LENGTH` long (the paper gives the
cross-section only; about the VelociRoACH's length); its ends are flat (an extrusion of the planar half
ellipse: with the tail in the C.o.M.'s roll plane and no tilt the 3D robot is the planar one); the pitch and
yaw inertias are a uniform box's of the body's mass, width, height and shell length; the front and rear leg
pairs are :data:`LEG_BASE_FRACTION` of the shell length apart.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from tailright.profiles.schema import Robot

DEFAULT_SHELL_LENGTH = 0.10
"""The shell's length along the roll axis when the profile has none (m): an assumption."""
LEG_BASE_FRACTION = 0.8
"""Front-to-rear distance of the leg-tip pairs as a fraction of the shell length, when the profile has none."""
ARC_SEGMENTS = 128
"""Segments of the half ellipse in the shell's convex mesh (1.4 deg each)."""
END_RINGS = 12
"""Cross-sections of each rounded end."""


@dataclass(frozen=True)
class Geometry3D:
    """What the 3D model adds to the planar robot (SI)."""

    shell_length: float
    end_radius: float
    leg_base: float
    inertia_xx: float
    inertia_yy: float
    mount_x: float
    shaft_tilt: float

    @property
    def neutral(self) -> bool:
        """Flat ends, the tail in the C.o.M.'s roll plane, no tilt: the planar robot, extruded."""
        return self.end_radius == 0.0 and self.mount_x == 0.0 and self.shaft_tilt == 0.0


def geometry_of(robot: Robot) -> Geometry3D:
    """The robot's 3D geometry: its profile's keys where given, else the module's stated defaults."""
    body, shell, tail = robot.body, robot.shell, robot.tail
    length = DEFAULT_SHELL_LENGTH if shell.length is None else shell.length
    box_xx = body.mass * (body.height**2 + length**2) / 12.0
    box_yy = body.mass * (body.width**2 + length**2) / 12.0
    return Geometry3D(
        shell_length=length,
        end_radius=shell.end_radius,
        leg_base=LEG_BASE_FRACTION * length if body.leg_base is None else body.leg_base,
        inertia_xx=box_xx if body.inertia_xx is None else body.inertia_xx,
        inertia_yy=box_yy if body.inertia_yy is None else body.inertia_yy,
        mount_x=tail.mount_x,
        shaft_tilt=tail.shaft_tilt,
    )


SLICE_THICKNESS = 1e-4
"""Thickness of each slice of the shell's collision shape along the roll axis (m)."""


def shell_sections(geometry: Geometry3D) -> list[tuple[float, float]]:
    """The shell's cross-sections as ``(z, scale)``: flat ends are its two end sections; a rounded end adds
    :data:`END_RINGS` sections over its length, each the half ellipse shrunk as a half ellipsoid's (scale
    ``cos ψ`` at ``z = ±(length/2 - e + e sin ψ)``, its last one a point)."""
    half = 0.5 * geometry.shell_length
    e = geometry.end_radius
    if e == 0.0:
        return [(-half, 1.0), (half, 1.0)]
    sections = []
    for sign in (-1.0, 1.0):
        for k in range(END_RINGS + 1):
            angle = 0.5 * math.pi * k / END_RINGS
            sections.append((sign * (half - e + e * math.sin(angle)), max(math.cos(angle), 0.0)))
    return sections


def shell_slices(robot: Robot, geometry: Geometry3D) -> list[Any]:
    """The shell's collision shape as thin convex slices, one per cross-section of :func:`shell_sections`
    (``(n, 3)`` points each, body frame, m): the planar half ellipse (radii r_w, r_h, its centre h_c below the
    C.o.M.: eqs. 1-4's shell), scaled about its centre, :data:`SLICE_THICKNESS` thick.

    Why slices, not one hull: MuJoCo collides a convex mesh with a plane at its deepest vertex only, so an
    extruded shell rolling on the ground would touch it at one end (a yaw torque the planar robot does not
    have); every slice is a contact of its own, and the lowest point of the shell over any orientation is a
    slice's (exactly for flat ends, whose support on a plane is at the end sections; to the ring spacing for
    rounded ones)."""
    import numpy as np

    a, b, hc = robot.shell.major_radius, robot.shell.minor_radius, robot.shell.offset
    phi = np.linspace(0.0, math.pi, ARC_SEGMENTS + 1)
    half_thickness = 0.5 * SLICE_THICKNESS
    slices = []
    for z, scale in shell_sections(geometry):
        inward = -math.copysign(half_thickness, z) if z else half_thickness
        scale = max(scale, 1e-3)
        x = a * scale * np.cos(phi)
        y = -hc - b * scale * np.sin(phi)
        layers = [np.column_stack([x, y, np.full_like(x, z + dz)]) for dz in (0.0, inward)]
        slices.append(np.vstack(layers))
    return slices


def shell_vertices(robot: Robot, geometry: Geometry3D) -> Any:
    """Every point of :func:`shell_slices` (``(n, 3)``)."""
    import numpy as np

    return np.vstack(shell_slices(robot, geometry))


__all__ = [
    "DEFAULT_SHELL_LENGTH",
    "LEG_BASE_FRACTION",
    "Geometry3D",
    "geometry_of",
    "shell_sections",
    "shell_slices",
    "shell_vertices",
]
