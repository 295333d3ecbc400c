"""The hybrid supervisor: one small state machine over continuous phases (section II.D).

::

    start ──► select ──(mode chosen)──► continuous phase (an integrator) ──► after_segment ──┐
                 ▲  └─(inconsistent | ambiguous | stalled | at rest | decided inverted | ...)─► finish
                 └──(event: a condition reached zero, shell region, 180 deg, swing end/lock, decision)┘

* :func:`select` -- at a switch. In the physical maneuver first :func:`_physical_switch`: the
  outcome decision (energy below both barriers, :mod:`~tailright.physics.outcome`), a plastic
  impact when a contact on the ground approaches it (:mod:`~tailright.physics.impact`, jointly on
  every contact closing or closed), the rest test. Then the mode selection
  (:func:`~tailright.physics.kernels.select_mode`), the projection of the velocities onto the
  chosen mode's constraints (physical maneuver), and the decisions taken before integrating: the
  paper's flight rule (the contact phase ends when the shell leaves the ground), stalled (every
  contact locked, or at rest), too many switches.
* :func:`after_segment` -- what a phase's end means: 180 deg (the paper's and the ballistic flight
  end; the physical maneuver records the righting time and goes on), the shell region changed,
  a touchdown (the run ends without the impact law under ``paper``/``ballistic``; the physical
  maneuver takes the impact at the next :func:`select`), the swing's end (the tail lock,
  :func:`lock_tail`), the decision, the far balance angle passed, the time limit, an integrator
  failure, else a mode switch.
* :func:`finish` -- the paper's constant-rate flight to 180 deg, the physical maneuver's outcome,
  and the result vector.

The state lives in flat arrays (layout.HYBRID ``hs``, the int mode array, the event log,
layout.STATS); both drivers run the same loop over these functions: :func:`simulate_core`
with the compiled integrator, :func:`~.loop.supervise` (the loop in Python) with scipy's
(:mod:`tailright.physics.reference`) or the compiled one stepped from Python (the tests).

Rooms: :mod:`~.state` (start, the event log, the shell region), :mod:`~.decision` (basins, barriers,
the proofs of an early verdict, the verdict at rest), :mod:`~.jumps` (impacts, the tail lock, the
projection, the rest test), :mod:`~.control` (hold, reflex, anti-windup), :mod:`~.result` (the paper's
flight, the outcome, the result vector), :mod:`~.supervisor` (:func:`select`, :func:`after_segment`,
the compiled loop), :mod:`~.loop` (the loop in Python).
"""

from __future__ import annotations

from tailright.physics.hybrid.control import *  # noqa: F403
from tailright.physics.hybrid.control import windup_switch  # noqa: F401  (the tests drive the windup)
from tailright.physics.hybrid.decision import *  # noqa: F403
from tailright.physics.hybrid.jumps import *  # noqa: F403
from tailright.physics.hybrid.jumps import jump  # noqa: F401  (the tests drive one impact)
from tailright.physics.hybrid.loop import RunState, Segment, compiled_segment, supervise  # noqa: F401
from tailright.physics.hybrid.result import *  # noqa: F403
from tailright.physics.hybrid.state import *  # noqa: F403
from tailright.physics.hybrid.supervisor import *  # noqa: F403
