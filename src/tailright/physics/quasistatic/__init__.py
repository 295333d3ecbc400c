"""Quasi-static tail torque required for righting, section II.C and Fig. 4, on level ground or a slope.

Rooms: :mod:`~.geometry` (the tail on the ground, the C.o.M. across gravity), :mod:`~.angles` (start,
critical and reach angles), :mod:`~.torque` (the statics and the curve), :mod:`~.slopes` (the slope limits).

The motor holds the robot in static equilibrium at every body angle: the left-hand sides of
eqs. (10), (12) and (18) vanish, the shell rolls without slip (and pivots on its edge past 90
deg), the tail tip stays on the ground and slides with Coulomb friction, eq. (20). The
unknowns are ``(tau, F_b.E1, F_b.E2, F_t.E2)`` (the paper, section II.C).

Frames: ground frame ``E1`` along the ground, ``E2`` its upward normal, angles
counterclockwise; on a slope ``alpha`` (``surface.slope``) gravity in the ground frame is
``g (sin alpha, -cos alpha)``; ``alpha > 0``: the ground rises toward ``-E1``, the side the robot
tips over while righting counterclockwise, so it rights **uphill**; ``alpha < 0`` downhill. The
paper's analysis is the level case ``alpha = 0``. The tail pivots at the body-frame offset
``p = (pivot_x, pivot_y)`` from the body C.o.M. (the paper: 0, 0), ``r_p = R(theta_b) p`` in
the ground frame.

Kinematics (see :mod:`tailright.physics.geometry`). With the support height ``h(theta_b)``,
``c = cos theta_t``, ``s = sin theta_t`` and ``m = m_b + m_t``:

* body contact point from the body C.o.M.: ``r_P,b/G,b = (-h', -h)`` (eq. 4);
* tail tip ``r_P,t/G,b = r_p + l_t (c, s)`` (eq. 15) on the ground, eq. (6) generalised to the
  pivot: ``l_t s = -(h + r_p.E2)``, on the branch ``c >= 0`` that continues from ``theta_t0``
  (tail pointing down and to the right);
* system C.o.M. from the body C.o.M.: ``r_G/G,b = (m_t / m) (r_p + l_G,t (c, s))`` (eq. 16);
* rolling, eq. (5): the body C.o.M. moves ``dx = -h dtheta_b``; differentiating the tip
  height gives ``dtheta_t = -(h' + r_p.E1) / (l_t c) dtheta_b``, so the tip moves along the
  ground by ``-(h + r_p.E2) L / (l_t c) dtheta_b``, where ``L = l_t c + h' + r_p.E1`` is the
  distance from the shell contact to the tip (both on the ground).

Statics, solved in closed form (``W = m g``):

* moment balance about the shell contact point (eq. 12 moved to P_b with eq. 10). Both
  contacts lie on the ground line, so the tail's friction force has no moment about P_b; the
  moment of gravity about P_b is ``-W x_G``::

      F_t.E2 L = W x_G,     x_G = (r_G/G,b - r_P,b/G,b) . (cos alpha, sin alpha)

  ``x_G`` is how far the system C.o.M. lies from the contact across gravity (along the true
  horizontal, positive toward the +E1 side: gravity resists righting); on level ground
  ``x_G = h' + (m_t / m)(r_p.E1 + l_G,t c)``;
* friction at the tip, eq. (20): ``F_t.E1 = -mu_t F_t.E2 sign(v_P,t.E1)``;
* force balance, eq. (10): ``F_b = -F_t - m g``, i.e. ``F_b.E1 = -F_t.E1 - W sin alpha`` and
  ``F_b.E2 = W cos alpha - F_t.E2``;
* tail moment balance about the pivot, eq. (18) with zero left-hand side::

      tau = -l_t (c F_t.E2 - s F_t.E1) + m_t g l_G,t (c cos alpha + s sin alpha).

Where the sweep of body angle runs. The robot is held between a *start angle* and
the *critical angle* ``theta_b*``, where the system C.o.M. passes over the shell contact along
gravity (``x_G`` turns negative) and gravity tips the robot onto its legs (the paper, II.C).
On level ground and uphill ``x_G(0) > 0`` and the sweep starts inverted, at 0. On a downhill
slope the C.o.M. may start on the far side (``x_G(0) < 0``): the inverted robot first rolls
by itself, the tail unloaded, to its *resting angle*, the first angle where ``x_G`` is back to
0 (the tail touches the ground there with ``F_t.E2 = 0``), and the sweep starts there. On a
downhill slope steep enough that ``x_G < 0`` all the way, the robot rolls onto its legs by
itself and needs no torque (:attr:`QuasiStaticResult.rolls_by_itself`).

What must hold along the sweep, and is checked. The contacts only push: ``F_t.E2 >= 0`` and
``F_b.E2 >= 0``; otherwise the tail would have to pull, or the shell would lift and the robot
tip back over its tail, and quasi-static righting is not feasible. On level ground with the
paper's pivot this holds by construction before ``theta_b*``: ``x_G > 0`` implies ``L > 0``,
hence ``F_t.E2 >= 0`` and ``F_b.E2 = W c (l_t - m_t l_G,t / m) / L >= 0``. This also holds in floating
point (rounding is monotone, so the computed ``L >= x_G``, and ``0 <= F_t.E2 <= W``) as long as the sample has
``x_G >= 0``. The sweep ends at the critical angle found by ``brentq`` (to 1e-14 rad, on either side of
the crossing); just past the crossing the statics move by ``O(1e-14 W)`` where the lever is well
conditioned, but an ill-conditioned lever amplifies the overshoot. So where a contact pulls at the root by
more than the ``1e-12 W`` slack with ``x_G < 0`` there, the last sample is the critical angle's limit from
below: the last angle before the root (bisected to 1e-14 rad) with ``x_G >= 0``. A genuine violation
persists there; elsewhere the samples and the reported ``critical_angle`` (the root itself) are untouched,
bit for bit. That matters where the tail stands vertical at the shell's
90 deg kink with its tip at the shell contact (``l_t = r_w``): there ``x_G`` and ``L`` cross zero together
at rounding level, and a last sample just past the crossing gave ``F_t.E2 = W x_G / L =
W (-6.0e-17) / (-5.7e-17)`` (the shell pulling with ``-0.064 W``); from below the ratio of the two small
numbers lies in ``[0, 1]``. Where
``L = 0`` and ``x_G = 0`` exactly the load split between the coincident contacts is indeterminate and the
shell carries it. On a slope or with
a pivot offset it need not (uphill the tail carries more of the weight as ``alpha`` grows). The
shell's static force should stay inside its friction cone (``|F_b.E1| <= mu_b F_b.E2``); if it
does not, the shell would slide there and the rolling assumption does not hold (the result
says where, :attr:`QuasiStaticResult.cone_exit_angle`). The tip slides toward ``-E1`` (the
shell), so the friction force on the tail points ``+E1`` and ``tau`` is negative (clockwise), as
in Fig. 5.

A tail shorter than the largest support height cannot keep its tip on the ground all the
way: it stands vertical (``c = 0``) where ``h + r_p.E2 = l_t`` and cannot hold the body further.
The sweep then stops at that *reach angle* and the result says the quasi-static righting is not
feasible (beyond the reach angle the tail is taken to hang vertically down when locating the
critical angle).

:func:`slope_limits` searches the slope at which the robot stops being able to right
quasi-statically with its motor (``max_slope``, the shell allowed to slip) and at which the
shell leaves its friction cone (``max_slope_in_cone``).
"""

from __future__ import annotations

from tailright.physics.quasistatic.angles import critical_angle, reach_angle, start_angle
from tailright.physics.quasistatic.geometry import com_offset, tail_contact_angle, tail_reaches, tail_slip_direction
from tailright.physics.quasistatic.slopes import SLOPE_FAILURES, SLOPE_XTOL, SlopeLimits, slope_limits
from tailright.physics.quasistatic.torque import (
    QuasiStaticCurve,
    QuasiStaticResult,
    QuasiStaticState,
    quasi_static_state,
    quasi_static_torque,
)

__all__ = [
    "SLOPE_FAILURES",
    "SLOPE_XTOL",
    "QuasiStaticCurve",
    "QuasiStaticResult",
    "QuasiStaticState",
    "SlopeLimits",
    "com_offset",
    "critical_angle",
    "quasi_static_state",
    "quasi_static_torque",
    "reach_angle",
    "slope_limits",
    "start_angle",
    "tail_contact_angle",
    "tail_reaches",
    "tail_slip_direction",
]
