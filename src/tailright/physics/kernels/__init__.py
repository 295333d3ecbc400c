"""The equations of the tailed robot in the roll plane, once, compiled (eqs. 1-20).

Every integrator (:mod:`tailright.physics.integrate`, compiled; :mod:`tailright.physics.reference`,
scipy) and the hybrid supervisor (:mod:`tailright.physics.hybrid`) call these kernels; nothing
else in :mod:`tailright.physics` writes an equation of motion, a mode's constraint rows, a mode
condition or an event function. (The impact law, :mod:`tailright.physics.impact`, assembles its
impulse systems over the contact rows these kernels give it.)

The package's rooms, each compiled module depending only on those before it:

* :mod:`~.constants` -- the layout's offsets and codes (generated) and the few hand-written constants;
* :mod:`~.borrow` -- borrowed views (no reference counting) and the workspace's views;
* :mod:`~.shell` -- the half-ellipse's support function and its regions (eqs. 1-4);
* :mod:`~.points` -- points fixed in the body, the tail and on the shell: position, Jacobian, rate (eqs. 5-8);
* :mod:`~.terrain` -- the rough ground's profile and the contact rows on it;
* :mod:`~.drive` -- the motor's torque-speed law (eq. 19), the electrical model, the PID;
* :mod:`~.contacts` -- the contact table (contacts as data), their kinematics, the initial state (eq. 6);
* :mod:`~.dynamics` -- mass matrix, forces, energy, a mode's constraint rows and its solve, the right-hand side;
* :mod:`~.consistency` -- mode conditions, consistency and the mode selection;
* :mod:`~.events` -- the event functions of a continuous phase and the force statistics.

This package re-exports every public name of its rooms (``kernels.evaluate``, ``kernels.N_STATE``).

The kernels' argument names, everywhere: ``prm`` the parameter vector (layout.PARAMETERS, offsets
``P_*``), ``opt`` the option vector (``O_*``), ``table`` the contact table (``C_*``), ``modes`` one
contact state per contact, ``z`` the state (``q`` = z[0:4], ``q_dot`` = z[Z_RATES:Z_RATES + 4], the works
from ``Z_MOTOR_WORK``), ``hs`` the hybrid supervisor's state (``H_*``), ``kin`` the contacts' kinematics
rows (``KIN_*``), ``sol`` a mode's solution (``q_ddot``, the forces from ``S_FORCE_T``/``S_FORCE_N``,
``S_TORQUE``), ``a``/``b`` a mode's augmented system and its right-hand side, ``dz`` the state's derivative.

Coordinates ``q = (x, y, theta_b, theta_t)``: body C.o.M. position in the ground frame (E1 along
the ground, E2 its upward normal), body angle, absolute tail angle. The state ``z`` is ``q``,
``q_dot``, then the motor work and the friction work of each contact (integrated powers, for
the energy ledger). The tail pivots at the body-frame offset ``(pivot_x, pivot_y)`` from the
body C.o.M. (the paper: at it); gravity in the ground frame is ``g (sin alpha, -cos alpha)``.

Contacts are data (:func:`contact_table`): a geometry kind -- the shell's support function, a
point fixed in the body, a point fixed in the tail -- and a friction coefficient. Each kind
gives its contact point's position, Jacobian rows and Jacobian rate (:func:`contact_kinematics`);
everything else (constraint rows, force directions by virtual work, gaps, slips, conditions,
friction power) is written once over those rows, so a new point (a leg tip) is a new row.

For a mode (one contact state per contact: stick, slide +/-, off) the unknowns are ``q_ddot``
and the active contact forces (eqs. 10, 12, 18 with 5-8 and 20)::

    M(q) q_ddot = Q(q, q_dot) + sum_i J_i^T lambda_i,      J_i q_ddot = -J_dot_i q_dot.

A sliding contact's tangential force is ``-mu sign(slip) N`` (eq. 20), so only ``N`` is unknown.
"""

from __future__ import annotations

from tailright.physics.kernels.borrow import *  # noqa: F403
from tailright.physics.kernels.consistency import *  # noqa: F403
from tailright.physics.kernels.constants import *  # noqa: F403
from tailright.physics.kernels.contacts import *  # noqa: F403
from tailright.physics.kernels.drive import *  # noqa: F403
from tailright.physics.kernels.dynamics import *  # noqa: F403
from tailright.physics.kernels.events import *  # noqa: F403
from tailright.physics.kernels.points import *  # noqa: F403
from tailright.physics.kernels.shell import *  # noqa: F403
from tailright.physics.kernels.terrain import *  # noqa: F403
