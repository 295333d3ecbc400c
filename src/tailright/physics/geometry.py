"""Shell and tail contact geometry, eqs. (1)-(4) and (6).

Frame: world E1 to the right, E2 up; body angle ``theta_b`` is counterclockwise
from the inverted pose (0 = on its back, pi = on its legs). The half-ellipse
shell has radii ``r_w`` (major, along the width) and ``r_h`` (minor, along the
height) and its centre sits ``h_c`` above the body C.o.M. on the shell side.

Everything is expressed through the *support height*

    h(theta_b) = height of the body C.o.M. above flat ground when the shell touches it.

For ``|theta_b| <= 90 deg`` the shell touches at the tangency point of eq. (3) and

    h = h_c cos(theta_b) + sqrt(r_w^2 sin^2(theta_b) + r_h^2 cos^2(theta_b)),

which is eqs. (1)-(4) evaluated at the tangency point (the ellipse's support
function). Past 90 deg the body pivots on the shell edge (x^e = r_w, y^e = 0):
``h = r_w |sin theta_b| + h_c cos theta_b``. The contact point relative to the body
C.o.M. is ``r_P,b/G,b = (-h'(theta_b), -h(theta_b))`` (the envelope theorem:
``dh/dtheta`` is the derivative holding the material contact point fixed),
so rolling without slip, eq. (5), reads ``v_G,b = theta_b_dot * (-h, h')``.
"""

from __future__ import annotations

import math

import numpy as np

HALF_PI = 0.5 * math.pi


def ellipse_parameter(body_angle: float, major_radius: float, minor_radius: float) -> float:
    """Ellipse parameter phi of the shell contact point, eq. (3), for 0 <= theta_b <= 90 deg."""
    if body_angle <= 0.0:
        return HALF_PI
    return math.atan2(minor_radius, major_radius * math.tan(body_angle)) if body_angle < HALF_PI else 0.0


def contact_offset_eq4(
    body_angle: float, major_radius: float, minor_radius: float, offset: float
) -> tuple[float, float]:
    """Body contact point relative to the body C.o.M., eqs. (1)-(4), literally (0 <= theta_b <= 90 deg)."""
    phi = ellipse_parameter(body_angle, major_radius, minor_radius)
    x_e = major_radius * math.cos(phi)
    y_e = minor_radius * math.sin(phi)
    c, s = math.cos(body_angle), math.sin(body_angle)
    return (-x_e * c + (y_e + offset) * s, -((y_e + offset) * c + x_e * s))


def support_height(
    body_angle: float, major_radius: float, minor_radius: float, offset: float, *, edge: bool | None = None
) -> tuple[float, float, float]:
    """C.o.M. height above the ground with the shell in contact, and its first two derivatives.

    Returns ``(h, dh/dtheta_b, d2h/dtheta_b^2)``. Shell rolling (eq. 3) for
    ``|theta_b| <= 90 deg``, edge pivot beyond. ``edge`` forces the branch (``edge=True`` always
    means the edge the counterclockwise righting pivots on, x^e = +r_w); ``None`` picks branch and
    edge from the angle. The formula itself is the solvers' (:func:`tailright.physics.kernels.shell_support`).
    """
    from tailright.physics.kernels import support_at

    region = -1 if edge is None else (1 if edge else 0)
    h, dh, d2h = support_at(float(body_angle), major_radius, minor_radius, offset, region)
    return h, dh, d2h


def support_height_array(
    body_angle: np.ndarray, major_radius: float, minor_radius: float, offset: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`support_height` over an array of body angles (the quasi-static model's curves)."""
    from tailright.physics.kernels import support_curve

    angles = np.ascontiguousarray(body_angle, dtype=np.float64)
    h, dh, d2h = support_curve(angles.ravel(), major_radius, minor_radius, offset)
    return h.reshape(angles.shape), dh.reshape(angles.shape), d2h.reshape(angles.shape)
