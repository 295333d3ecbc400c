"""The hybrid supervisor's loop in Python, over any segment integrator (the reference driver, the tests).

The compiled driver (:func:`tailright.physics.hybrid.simulate_core`) runs the same loop compiled, with the
compiled integrator; this is that loop for a Python segment function -- scipy's ``solve_ivp``
(:mod:`tailright.physics.reference`) or the compiled integrator stepped from Python (the tests' step-wise
driver)::

    start -> while select == CONTINUE: segment; after_segment -> finish

Every decision is the supervisor's compiled functions (:func:`start`, :func:`select`, :func:`after_segment`,
:func:`finish`): the loop only moves the state between them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from tailright.physics import kernels
from tailright.physics.hybrid.result import finish
from tailright.physics.hybrid.state import CONTINUE, END, start
from tailright.physics.hybrid.supervisor import after_segment, select
from tailright.physics.integrate import integrate_segment


@dataclass
class RunState:
    """The state arrays of one maneuver (layout: the contact table, ``z``, the supervisor's ``hs``, the force
    statistics, the contact modes, the event log) and, once finished, its result vector."""

    prm: np.ndarray
    opt: np.ndarray
    events: np.ndarray
    table: np.ndarray = field(default_factory=lambda: np.empty((kernels.N_CONTACTS, kernels.N_CONTACT_ROW)))
    z: np.ndarray = field(default_factory=lambda: np.empty(kernels.N_STATE))
    hs: np.ndarray = field(default_factory=lambda: np.empty(kernels.N_HYBRID))
    stats: np.ndarray = field(default_factory=lambda: np.empty(kernels.N_STATS))
    modes: np.ndarray = field(default_factory=lambda: np.zeros(kernels.N_CONTACTS, dtype=np.int64))
    result: np.ndarray = field(default_factory=lambda: np.empty(kernels.N_RESULTS))


Segment = Callable[[RunState], tuple[int, int, float]]
"""Integrates the current mode from ``hs[H_TIME]`` to its first event, updating ``z`` (and the step
bookkeeping ``hs[H_STEP]``, ``hs[H_STEPS]``) in place; returns ``(status, fired slot or -1, t)``."""


def compiled_segment(run: RunState) -> tuple[int, int, float]:
    """One segment with the compiled integrator, as :func:`~tailright.physics.hybrid.simulate_core` takes it."""
    hs = run.hs
    status, fired, t, h, steps = integrate_segment(
        run.prm, run.table, run.modes, hs, run.opt, hs[kernels.H_TIME], run.z, hs[kernels.H_STEP], run.stats
    )
    hs[kernels.H_STEP] = h
    hs[kernels.H_STEPS] += steps
    return status, fired, t


def supervise(run: RunState, segment: Segment, stop: Callable[[RunState], bool] | None = None) -> bool:
    """Run the maneuver ``run`` to its end with ``segment``; the result vector is then in ``run.result``.

    ``stop`` (the tests' hook) is asked before every segment; when it says so the loop returns at once,
    unfinished, with the state as it is. Returns whether the run finished."""
    start(run.prm, run.opt, run.table, run.z, run.hs, run.stats)
    while select(run.prm, run.opt, run.table, run.z, run.hs, run.modes, run.events) == CONTINUE:
        if stop is not None and stop(run):
            return False
        status, fired, t = segment(run)
        if after_segment(run.prm, run.opt, run.table, run.z, run.hs, run.modes, run.events, status, fired, t) == END:
            break
    finish(run.prm, run.opt, run.z, run.hs, run.modes, run.events, run.stats, run.result)
    return True
