"""The front door of the terrestrial model: one maneuver, one roll, many maneuvers (section II.B, II.D).

Options: :mod:`tailright.physics.options`; decoding the compiled result: :mod:`tailright.physics.decode`.

:func:`simulate_righting` runs one maneuver. The physics is written once, compiled
(:mod:`tailright.physics.kernels`: points, mass matrix, contact rows, mode solve, conditions,
events, energy); the hybrid supervisor (:mod:`tailright.physics.hybrid`) chooses the contact
mode at every switch and decides what an event means; two interchangeable integrators drive
both:

``solver="fast"`` (default)
    the compiled Dormand-Prince 5(4) loop with dense-output event location
    (:mod:`tailright.physics.integrate`), rtol 1e-9;
``solver="reference"``
    scipy ``solve_ivp`` (``method``, DOP853 by default, rtol 1e-10) over the same compiled
    right-hand side, mode selection and event functions (:mod:`tailright.physics.reference`).
    It also records trajectories (``trajectory=True`` always takes this path).

Flight models (``SimulationOptions.flight``):

``paper`` (default)
    The reading of section II.D that the paper's numbers follow: the ground contact phase ends
    when the shell leaves the ground (its normal force reaches zero), even if the tail still
    presses; body and tail then keep their angular velocities until the body reaches 180 deg.
``ballistic``
    Each contact is followed until it is lost on its own (the tail may keep pushing, pole-vault
    fashion, after the shell lifts); once both are off the robot flies ballistically. A
    touchdown before 180 deg ends the run (``shell_touchdown``/``tail_touchdown``), and so does
    180 deg. Kept as it was (its numbers are in tests and examples); the physical maneuver is the
    same model carried on through impacts, the lock and the landing.
``physical``
    The whole maneuver: the motor (eq. 19) drives the tail until it has swung
    ``swing_angle`` relative to the body, then the tail locks (a bilateral plastic impact) and robot
    and tail move as one body; lift-off, flight, touchdowns (plastic impacts with Coulomb friction,
    :mod:`tailright.physics.impact`), landing on the legs and rocking are integrated, and the
    outcome is decided by :mod:`tailright.physics.outcome`'s rule: ``righted`` (then followed until
    at rest: ``settle_time``), ``not_righted`` (``over_rotated``, ``fell_back``, ``stalled``, ...)
    or ``timeout``. ``righting_time`` is still the first time the body reaches 180 deg.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from tailright.physics import layout
from tailright.physics.decode import decode
from tailright.physics.layout import Parameters, parameter_vector
from tailright.physics.options import SimulationOptions, check_parameters, event_log_rows, option_vector
from tailright.physics.results import ROLLS, RightingResult, RollResult, rights_first
from tailright.profiles.schema import Robot, Surface


def simulate_righting(robot: Robot, surface: Surface, options: SimulationOptions | None = None) -> RightingResult:
    """Simulate one righting maneuver of ``robot`` on ``surface`` (paper eqs. 1-20).

    Returns a :class:`RightingResult`; a failure to right is a result with a ``reason``
    (``stalled``, ``timeout``, ``inconsistent_contact``, ``ambiguous_contact``,
    ``too_many_switches``, ``shell_touchdown``, ``tail_touchdown``, ``lifted_without_rotation``,
    ``impact``, ``integration_failed``, ``too_many_steps``; under ``flight="physical"`` also ``over_rotated``,
    ``fell_back`` and ``inconsistent_impact``, with ``outcome`` set), never an exception. A tail
    that cannot reach the ground is an input error (``ValueError``).
    """
    return simulate_parameters(Parameters.from_profiles(robot, surface), options or SimulationOptions())


def mirrored(p: Parameters) -> Parameters:
    """The downhill roll as the model's own (uphill) direction: the mirror image x -> -x of robot and ground.

    The slope changes sign, the pivot's body-frame x offset too, and the rough profile is read as
    h(-x) (``terrain_mirror``: the same ground, seen from the other side). The legs are symmetric and
    the shell too, so nothing else moves. ``initial_slip`` is not mirrored: it is taken in the rolling
    robot's frame (the paper's numerical kick along its roll), so on level flat ground with a centred
    pivot the two directions are the same run.
    """
    return dataclasses.replace(p, slope=-p.slope, pivot_x=-p.pivot_x, terrain_mirror=1.0 - p.terrain_mirror)


def simulate_roll(
    robot: Robot, surface: Surface, options: SimulationOptions | None = None, roll: str = "uphill"
) -> RollResult:
    """:func:`simulate_righting` in a roll direction (:data:`~tailright.physics.results.ROLLS`)."""
    return simulate_roll_parameters(Parameters.from_profiles(robot, surface), options or SimulationOptions(), roll)


def simulate_roll_parameters(p: Parameters, options: SimulationOptions, roll: str) -> RollResult:
    """:func:`simulate_roll` on a flat parameter set: ``downhill`` runs :func:`mirrored`, ``best`` both."""
    if roll not in ROLLS:
        raise ValueError(f"roll must be one of {ROLLS}, got {roll!r}")
    if roll == "uphill":
        return RollResult(roll, "uphill", simulate_parameters(p, options))
    downhill = simulate_parameters(mirrored(p), options)
    if roll == "downhill":
        return RollResult(roll, "downhill", downhill)
    uphill = simulate_parameters(p, options)
    direction = rights_first(uphill.righted, uphill.righting_time, downhill.righted, downhill.righting_time)
    return RollResult(roll, direction, uphill if direction == "uphill" else downhill, uphill, downhill)


def simulate_parameters(p: Parameters, options: SimulationOptions) -> RightingResult:
    """:func:`simulate_righting` on a flat parameter set."""
    check_parameters(p, options)
    if options.uses_fast_path:
        return simulate_fast(p, options)
    from tailright.physics.reference import simulate_reference

    return simulate_reference(p, options)


def simulate_fast(p: Parameters, options: SimulationOptions) -> RightingResult:
    """One maneuver with the compiled integrator (:func:`tailright.physics.hybrid.simulate_core`)."""
    from tailright.physics import hybrid

    result = np.empty(len(layout.RESULTS))
    events = np.zeros((event_log_rows(options), len(layout.EVENT_LOG)))
    hybrid.simulate_core(parameter_vector(p), option_vector(options), result, events)
    return decode(options, result, events)


def simulate_many(parameters: list[Parameters], options: SimulationOptions) -> tuple[np.ndarray, np.ndarray]:
    """Many maneuvers with the compiled integrator in one call (the sweeps' batch path).

    Returns the result vectors (n, layout.RESULTS) and the event logs (n, rows, layout.EVENT_LOG);
    row k is bit-identical to :func:`simulate_fast` on ``parameters[k]``.
    """
    _require_fast_path(options)
    for p in parameters:
        check_parameters(p, options)
    return simulate_matrix(layout.parameter_matrix(parameters), options)


def simulate_profiles(pairs: list[tuple[Robot, Surface]], options: SimulationOptions) -> tuple[np.ndarray, np.ndarray]:
    """:func:`simulate_many` of ``Parameters.from_profiles(robot, surface)`` for each pair, without a
    :class:`Parameters` per pair (:func:`~tailright.physics.layout.profile_matrix`: each distinct robot and
    surface is read once); the same results. The checks (:func:`check_parameters`) read only the robot's fields:
    each distinct robot is checked once."""
    _require_fast_path(options)
    matrix, robots = layout.profile_matrix(pairs)
    for p in robots:
        check_parameters(p, options)
    return simulate_matrix(matrix, options)


def simulate_matrix(matrix: np.ndarray, options: SimulationOptions) -> tuple[np.ndarray, np.ndarray]:
    """The compiled batch over parameter vectors (rows of ``matrix``, already checked)."""
    from tailright.physics import hybrid

    _require_fast_path(options)
    count = matrix.shape[0]
    results = np.empty((count, len(layout.RESULTS)))
    events = np.zeros((count, event_log_rows(options), len(layout.EVENT_LOG)))
    hybrid.simulate_batch_with_events(matrix, option_vector(options), results, events)
    return results, events


def _require_fast_path(options: SimulationOptions) -> None:
    if not options.uses_fast_path:
        raise ValueError("simulate_many runs the compiled integrator: solver='fast' without a trajectory")


__all__ = [
    "SimulationOptions",
    "mirrored",
    "simulate_many",
    "simulate_matrix",
    "simulate_parameters",
    "simulate_profiles",
    "simulate_righting",
    "simulate_roll",
]
