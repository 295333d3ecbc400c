"""How a physical maneuver ends: basins, balance angles, energy barriers and the decision rule.

After the tail has swung and locked, robot and tail move as one rigid body and the motor does
no more work, so the mechanical energy ``E`` (kinetic + potential) can only fall (friction and
plastic impacts). The robot can then only leave the basin it is in by climbing over a
*barrier*: the potential energy of a *balance configuration*, in which the combined C.o.M.
lies directly above (along gravity) a shell edge on the ground.

Frames: ground frame ``E1`` along the ground, ``E2`` its upward normal,
angles counterclockwise; gravity in the ground frame ``g (sin a, -cos a)`` for the slope ``a``.
The body frame equals the ground frame at ``theta_b = 0`` (inverted); the shell's edges are the
body points ``(-r_w, -h_c)`` (the one the robot pivots over near 90 deg) and ``(+r_w, -h_c)``
(near 270 deg, over-rotation).

* :func:`balance_angle`: the body angle at which the combined C.o.M. is above an edge.
* :func:`barrier_energy`: the potential energy there, given the edge's height along ``-g``.
* :func:`decide`: the outcome once ``E`` is below both barriers (basins repeat every turn,
  :func:`upright_turn`), and :func:`basins_certain`: whether that early verdict is the one the robot
  will rest in.
* :func:`rest_verdict`: the outcome of a robot at rest, by what carries its weight -- the final word.

Everything is a pure function of floats (compiled, so the hybrid supervisor calls it in its loop).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

UNDECIDED, RIGHTED, FELL_BACK, OVER_ROTATED, PROPPED = 0, 1, 2, 3, 4
"""Decision codes of :func:`decide` and :func:`rest_verdict` (``FELL_BACK``, ``OVER_ROTATED`` and
``PROPPED`` are ``not_righted`` reasons)."""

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
def upright_turn(body_angle: float, near_angle: float, far_angle: float) -> tuple[bool, int]:
    """The basin of a body angle, the balance angles repeating every turn.

    Upright basin ``k`` is ``(near + 2 pi k, far + 2 pi k)``; the inverted one after it runs on to
    ``near + 2 pi (k + 1)``. Returns (upright, k): ``k = 0`` is the upright basin of the first half
    turn, ``k = -1`` with ``upright`` false the inverted basin the robot started in.
    """
    offset = body_angle - near_angle
    k = math.floor(offset / TWO_PI)
    return offset - TWO_PI * k < far_angle - near_angle, int(k)


@njit(cache=True)
def inverted_verdict(body_angle: float, far_angle: float) -> int:
    """An inverted robot's reason: ``OVER_ROTATED`` beyond the far balance angle (it rolled on past its legs,
    once or more), ``FELL_BACK`` before it (it fell back into a basin it had not left forward)."""
    return OVER_ROTATED if body_angle > far_angle else FELL_BACK


@njit(cache=True)
def decide(
    energy: float,
    near_barrier: float,
    far_barrier: float,
    body_angle: float,
    near_angle: float,
    far_angle: float,
) -> int:
    """The physical maneuver's outcome rule, with basins repeating every turn.

    Undecided while ``energy`` reaches either barrier. Below both, the robot cannot leave its basin
    (:func:`upright_turn`): ``RIGHTED`` in an upright one, whichever turn; in an inverted one
    :func:`inverted_verdict`.

    Why it holds (level ground, tail locked, no work done on the robot): to leave its basin the body
    angle must pass a balance angle, where the combined C.o.M. lies straight above a shell edge; the
    shell rests on the (mean) plane, so the edge is at height >= 0 and the potential energy there is
    at least ``m g |G - edge|``, the barrier. The mechanical energy only falls (friction, plastic
    impacts), so once below the barrier it never gets there. On a slope the edge's height depends on
    where along the ground it stands, which the energy does not bound (the robot can roll downhill
    indefinitely): the supervisor decides there only at rest (``deferred``).
    """
    if energy >= near_barrier or energy >= far_barrier:
        return UNDECIDED
    upright, _ = upright_turn(body_angle, near_angle, far_angle)
    if upright:
        return RIGHTED
    return inverted_verdict(body_angle, far_angle)


@njit(cache=True)
def rest_verdict(shell_loaded: bool, shell_on_arc: bool, legs_loaded: bool, body_angle: float, far_angle: float) -> int:
    """The outcome of a robot at rest, by what carries its weight.

    ``RIGHTED`` when at least one leg carries load and the shell does not; on the shell's arc it is
    inverted (:func:`inverted_verdict`); on a shell edge (with the tail tip or a leg), or on neither
    legs nor shell, it is ``PROPPED``: neither on its legs nor on its back.
    """
    if legs_loaded and not shell_loaded:
        return RIGHTED
    if shell_loaded and shell_on_arc:
        return inverted_verdict(body_angle, far_angle)
    return PROPPED


@njit(cache=True)
def turns_of(verdict: int, body_angle: float) -> int:
    """Whole turns of a final orientation beyond its basin's first: upright ``(theta_b - 180 deg) / 360 deg``
    rounded (0 for an ordinary righting, 1 for a robot that tumbled once more onto its legs), inverted
    ``theta_b / 360 deg`` rounded (0: fell back where it started; 1: over-rotated onto its back once round);
    otherwise (propped, undecided) as upright."""
    if verdict == FELL_BACK or verdict == OVER_ROTATED:
        return math.floor(body_angle / TWO_PI + 0.5)
    return math.floor((body_angle - math.pi) / TWO_PI + 0.5)


@njit(cache=True)
def _arc_support(nx: float, ny: float, major_radius: float, minor_radius: float, offset: float) -> float:
    """Support function of the half-ellipse shell (centre ``(0, -h_c)``, semi-axes r_w, r_h, the half below its
    edges) in the body-frame direction ``n``: ``max n . p`` over the shell."""
    if ny <= 0.0:
        return -offset * ny + math.sqrt((major_radius * nx) ** 2 + (minor_radius * ny) ** 2)
    return major_radius * abs(nx) - offset * ny


FACE_TOL = 1e-12
"""Relative tolerance (of the robot's size) of the hull and stability tests of :func:`basins_certain`."""


@njit(cache=True)
def basins_certain(
    points: np.ndarray,
    edges: int,
    com_x: float,
    com_y: float,
    major_radius: float,
    minor_radius: float,
    offset: float,
    near_angle: float,
    far_angle: float,
) -> tuple[bool, bool]:
    """Whether a robot held in an upright / inverted basin can only come to rest there as righted / inverted.

    ``points`` (body frame, rows) are the locked robot's contact points: its first ``edges`` rows the
    shell's edges, then the leg tips and the tail tip; ``com`` the combined C.o.M. On level ground a
    rigid body at rest stands on a face of its convex hull (shell arc, edges, leg tips, tail tip) with
    the C.o.M. straight above it. A face from a shell edge to a leg tip or the tail tip on which the
    C.o.M. stands (its foot strictly between the two) is a resting place that is neither upright nor
    inverted (``propped``); its orientation (the face's outward normal turned to point down) lies in
    one basin, which is then not certain: a robot held there may come to rest on that face instead.
    Without such a face every rest in an upright basin has a leg down and the shell up (no other hull
    face has a rest orientation there), and every rest in an inverted one is on the arc.
    """
    upright_ok = True
    inverted_ok = True
    size = major_radius + minor_radius + offset
    tol = FACE_TOL * size
    n_points = points.shape[0]
    for i in range(edges):
        px, py = points[i, 0], points[i, 1]
        for j in range(edges, n_points):
            dx, dy = points[j, 0] - px, points[j, 1] - py
            length = math.hypot(dx, dy)
            if length <= tol:
                continue
            nx, ny = dy / length, -dx / length
            if nx * (com_x - px) + ny * (com_y - py) > 0.0:
                nx, ny = -nx, -ny
            level = nx * px + ny * py
            if level - (nx * com_x + ny * com_y) <= tol:
                continue  # the C.o.M. is not inside: no resting face
            hull = _arc_support(nx, ny, major_radius, minor_radius, offset) <= level + tol
            for k in range(n_points):
                if k != i and k != j and nx * points[k, 0] + ny * points[k, 1] > level + tol:
                    hull = False
            foot = ((com_x - px) * dx + (com_y - py) * dy) / (length * length)
            if not (hull and 0.0 < foot < 1.0):
                continue
            rest_angle = -0.5 * math.pi - math.atan2(ny, nx)
            upright, _ = upright_turn(rest_angle, near_angle, far_angle)
            if upright:
                upright_ok = False
            else:
                inverted_ok = False
    return upright_ok, inverted_ok
