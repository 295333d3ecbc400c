"""How a physical maneuver ends: basins, balance angles, energy barriers and the decision rule.

After the tail has swung and locked, robot and tail move as one rigid body and the motor does
no more work, so the mechanical energy ``E`` (kinetic + potential) can only fall (friction and
plastic impacts). The robot can then only leave the basin it is in by climbing over a
*barrier*: the potential energy of a *balance configuration*, in which the combined C.o.M.
lies directly above (along gravity) a shell edge on the ground.

Frames (issue 11, section 2): ground frame ``E1`` along the ground, ``E2`` its upward normal,
angles counterclockwise; gravity in the ground frame ``g (sin a, -cos a)`` for the slope ``a``.
The body frame equals the ground frame at ``theta_b = 0`` (inverted); the shell's edges are the
body points ``(-r_w, -h_c)`` (the one the robot pivots over near 90 deg) and ``(+r_w, -h_c)``
(near 270 deg, over-rotation).

* :func:`balance_angle`: the body angle at which the combined C.o.M. is above an edge.
* :func:`barrier_energy`: the potential energy there, given the edge's height along ``-g``.
* :func:`decide`: the outcome once ``E`` is below both barriers.

Everything is a pure function of floats (compiled, so the hybrid supervisor calls it in its loop).
"""

from __future__ import annotations

import math

from numba import njit

UNDECIDED, RIGHTED, FELL_BACK, OVER_ROTATED = 0, 1, 2, 3
"""Decision codes of :func:`decide` (``FELL_BACK`` and ``OVER_ROTATED`` are ``not_righted`` reasons)."""

TWO_PI = 2.0 * math.pi


@njit(cache=True)
def locked_com_offset(
    body_mass: float,
    tail_mass: float,
    pivot_x: float,
    pivot_y: float,
    tail_com_distance: float,
    lock_angle: float,
) -> tuple[float, float]:
    """Body-frame offset of the combined C.o.M. from the body C.o.M. with the tail locked.

    ``lock_angle`` is the tail angle relative to the body, ``theta_t - theta_b``; the tail
    C.o.M. sits at ``pivot + l_G,t (cos, sin)(lock_angle)`` in the body frame.
    """
    share = tail_mass / (body_mass + tail_mass)
    return (
        share * (pivot_x + tail_com_distance * math.cos(lock_angle)),
        share * (pivot_y + tail_com_distance * math.sin(lock_angle)),
    )


@njit(cache=True)
def balance_angle(com_x: float, com_y: float, edge_x: float, edge_y: float, slope: float, reference: float) -> float:
    """Body angle at which the C.o.M. (body-frame ``com``) is directly above the body-frame ``edge``.

    The edge-to-C.o.M. vector ``d = com - edge`` rotated by ``theta`` must point along ``-g``,
    whose ground-frame angle is ``pi/2 + slope``: ``theta = pi/2 + slope - atan2(d_y, d_x)``,
    returned in the turn ``(reference - pi, reference + pi]`` (e.g. ``pi/2`` for the near edge).
    """
    angle = 0.5 * math.pi + slope - math.atan2(com_y - edge_y, com_x - edge_x)
    while angle <= reference - math.pi:
        angle += TWO_PI
    while angle > reference + math.pi:
        angle -= TWO_PI
    return angle


@njit(cache=True)
def barrier_energy(
    total_mass: float,
    gravity: float,
    com_x: float,
    com_y: float,
    edge_x: float,
    edge_y: float,
    edge_height: float,
) -> float:
    """Potential energy of the balance configuration over an edge.

    ``edge_height`` is the edge's height along ``-g`` (``-sin(a) x_edge`` on a plane through the
    origin, where ``x_edge`` is the ground coordinate where the edge lands); at balance the C.o.M.
    is a further ``|com - edge|`` above it. On level ground ``edge_height = 0`` and the barrier is
    simply ``m g |G - edge|``, independent of position.
    """
    return total_mass * gravity * (edge_height + math.hypot(com_x - edge_x, com_y - edge_y))


@njit(cache=True)
def decide(
    energy: float,
    near_barrier: float,
    far_barrier: float,
    body_angle: float,
    near_angle: float,
    far_angle: float,
    max_body_angle: float,
) -> int:
    """The outcome rule of issue 11, section 4.

    Undecided while ``energy`` reaches either barrier. Below both, the basin decides: between
    the balance angles (``near_angle < theta_b < far_angle``) the robot is upright
    (``RIGHTED``); outside it is inverted, ``OVER_ROTATED`` if the body angle ever passed the
    far balance angle (``max_body_angle``), else ``FELL_BACK``.
    """
    if energy >= near_barrier or energy >= far_barrier:
        return UNDECIDED
    if near_angle < body_angle < far_angle:
        return RIGHTED
    if max_body_angle >= far_angle:
        return OVER_ROTATED
    return FELL_BACK
