"""The quasi-static model's geometry: the tail on the ground (eq. 6 generalised to the pivot), the
system C.o.M. across gravity (eqs. 4, 16) and the tail tip's slip direction, scalar and over arrays."""

from __future__ import annotations

import math

import numpy as np

from tailright.physics.geometry import support_height, support_height_array
from tailright.profiles.schema import Robot


def tail_contact_angle(robot: Robot, body_angle: float) -> float:
    """Absolute tail angle with the tip on the ground, eq. (6): ``l_t sin theta_t = -(h + r_p.E2)``.

    On the branch ``cos theta_t >= 0`` that continues from ``theta_t0``. Where the tail
    is too short it is returned vertical (``-pi/2``); see :func:`tail_reaches`.
    """
    h = _support(robot, body_angle)[0]
    return -math.asin(min(1.0, (h + _pivot(robot, body_angle)[1]) / robot.tail.length))


def tail_reaches(robot: Robot, body_angle: float) -> bool:
    """Whether the tail tip can touch the ground at this body angle (``h + r_p.E2 <= l_t``)."""
    return _support(robot, body_angle)[0] + _pivot(robot, body_angle)[1] <= robot.tail.length


def com_offset(robot: Robot, body_angle: float, slope: float = 0.0) -> float:
    """Distance across gravity from the shell contact to the system C.o.M., ``x_G`` (m).

    ``x_G = (r_G/G,b - r_P,b/G,b) . (cos alpha, sin alpha)`` from eqs. (4) and (16); on level ground
    ``h' + (m_t / m)(r_p.E1 + l_G,t cos theta_t)``. Positive while gravity holds the robot back
    towards the inverted pose.
    """
    h, dh, _ = _support(robot, body_angle)
    tail = robot.tail
    pivot_x, pivot_y = _pivot(robot, body_angle)
    share = tail.mass / robot.total_mass
    angle = tail_contact_angle(robot, body_angle)
    along = dh + tail.mass * tail.com_distance / robot.total_mass * math.cos(angle) + share * pivot_x
    across = h + tail.mass * tail.com_distance / robot.total_mass * math.sin(angle) + share * pivot_y
    return math.cos(slope) * along + math.sin(slope) * across


def tail_slip_direction(robot: Robot, body_angle: float) -> float:
    """Sign of the tail tip's velocity along the ground ``v_P,t.E1`` as ``theta_b`` increases.

    From rolling without slip: ``d(tip)/dtheta_b = -(h + r_p.E2) L / (l_t c)``; the factor
    ``1/(l_t c)`` is non-negative on the ``c >= 0`` branch (taken as ``c -> 0+`` at the reach
    limit). Returns -1, 0 or +1.
    """
    h, dh, _ = _support(robot, body_angle)
    pivot_x, pivot_y = _pivot(robot, body_angle)
    lever = robot.tail.length * math.cos(tail_contact_angle(robot, body_angle)) + dh + pivot_x
    return float(-np.sign((h + pivot_y) * lever))


def _pivot(robot: Robot, body_angle: float | np.ndarray) -> tuple[float | np.ndarray, float | np.ndarray]:
    """The tail pivot from the body C.o.M. in the ground frame, ``R(theta_b) (pivot_x, pivot_y)``
    (:func:`tailright.physics.kernels.pivot_offset`; exactly 0 for the paper's pivot)."""
    tail = robot.tail
    if tail.pivot_x == 0.0 and tail.pivot_y == 0.0:
        return 0.0, 0.0
    cos_b, sin_b = np.cos(body_angle), np.sin(body_angle)
    return cos_b * tail.pivot_x - sin_b * tail.pivot_y, sin_b * tail.pivot_x + cos_b * tail.pivot_y


def _support_array(robot: Robot, angles: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """:func:`tailright.physics.geometry.support_height_array` for this robot's shell."""
    shell = robot.shell
    return support_height_array(angles, shell.major_radius, shell.minor_radius, shell.offset)


def _tail_angle_array(robot: Robot, h: np.ndarray, pivot_y: float | np.ndarray) -> np.ndarray:
    """:func:`tail_contact_angle` over an array, from the support heights ``h``."""
    return -np.arcsin(np.minimum(1.0, (h + pivot_y) / robot.tail.length))


def _com_offset_array(robot: Robot, angles: np.ndarray, slope: float = 0.0) -> np.ndarray:
    """:func:`com_offset` over an array of body angles."""
    h, dh, _ = _support_array(robot, angles)
    tail = robot.tail
    pivot_x, pivot_y = _pivot(robot, angles)
    share = tail.mass / robot.total_mass
    tail_angle = _tail_angle_array(robot, h, pivot_y)
    along = dh + tail.mass * tail.com_distance / robot.total_mass * np.cos(tail_angle) + share * pivot_x
    across = h + tail.mass * tail.com_distance / robot.total_mass * np.sin(tail_angle) + share * pivot_y
    return math.cos(slope) * along + math.sin(slope) * across


def _support(robot: Robot, body_angle: float) -> tuple[float, float, float]:
    shell = robot.shell
    return support_height(body_angle, shell.major_radius, shell.minor_radius, shell.offset)
