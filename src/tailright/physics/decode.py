"""Decoding the compiled runs: result vectors and event logs -> columns of values and texts.

One decoder for one run and for many (:func:`decode_runs`): the reasons, the one-line details, the
slip directions and the events' texts of ``n`` runs, each distinct event and each distinct event
sequence decoded once, beside the result vectors' columns (:meth:`DecodedRuns.value`).
:func:`tailright.physics.decode.decode` makes a :class:`~tailright.physics.results.RightingResult`
of one run from it; the sweep's terrestrial model (:mod:`tailright.sweep.models.terrestrial`) makes
its table columns of a compiled batch from it, with whole-column numpy operations.
"""

from __future__ import annotations

import functools
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from tailright.physics import layout
from tailright.physics.modes import Mode, slip_directions
from tailright.physics.results import Event, RightingResult

if TYPE_CHECKING:
    from tailright.physics.options import SimulationOptions

RESULT_INDEX = {name: i for i, name in enumerate(layout.RESULTS)}
"""Result-vector column of each name of :data:`tailright.physics.layout.RESULTS`."""
EVENT_INDEX = {name: i for i, name in enumerate(layout.EVENT_LOG)}
"""Event-log column of each name of :data:`tailright.physics.layout.EVENT_LOG`."""

EventKey = tuple[int, int, int, int]
"""An event log row's codes: cause, cause state, mode before, mode after."""
SlipDirections = tuple[tuple[int, ...], tuple[int, ...]]
"""The shell's and the tail's successive sliding directions (:func:`~tailright.physics.modes.slip_directions`)."""


@functools.cache
def label(code: int) -> str:
    """Text of an event log's before/after code: a mode's label or a special label (each code's made once)."""
    if code < 0:
        return layout.LABELS[-code - 1]
    return Mode(*layout.mode_states(code)).label


@functools.cache
def cause_name(slot: int, state: int) -> str:
    """Text of an event log's cause (each cause's made once)."""
    return "start" if slot < 0 else layout.event_slot_name(slot, state)


def consistent_labels(mask: int) -> str:
    """The modes of a consistent-mode bit mask (bit = the code of the shell and tail states), as text."""
    states = [code for _, code in layout.CONTACT_STATES]
    modes = itertools.product(states, repeat=2)  # the mode selection's order (shell, tail)
    labels = [Mode(*mode).label for mode in modes if mask >> layout.mode_code(mode) & 1]
    return ", ".join(labels) or "none"


def detail_text(reason: str | None, options: SimulationOptions, consistent_mask: int, last_mode: str) -> str:
    """The one-line explanation of a failure ``reason`` (``last_mode``: the last mode entered)."""
    if reason in ("ambiguous_contact", "inconsistent_contact"):
        return "consistent modes: " + consistent_labels(consistent_mask)
    if reason == "stalled":
        return f"the motor cannot move the robot in mode '{last_mode}'"
    if reason == "timeout":
        return f"not righted within {options.max_time:g} s"
    if reason == "too_many_switches":
        return f"more than {options.max_switches} mode switches"
    if reason == "too_many_steps":
        return f"more than {options.max_steps} integration steps (the step size collapsed?)"
    if reason in ("shell_touchdown", "tail_touchdown"):
        return f"the {reason.split('_')[0]} touched down (no impact model)"
    if reason == "lifted_without_rotation":
        return "the shell left the ground without forward body rotation; try --flight ballistic"
    if reason == "integration_failed":
        return "step size underflow"
    if reason == "over_rotated":
        return "the robot rolled on past its legs over the far shell edge"
    if reason == "fell_back":
        return "the robot fell back onto its shell"
    if reason == "inconsistent_impact":
        return "no impulses satisfy the plastic impact law with Coulomb friction"
    return ""


def integrated_modes(after: Sequence[int], n_events: int, reason: str | None) -> list[tuple[int, ...]]:
    """The modes that were integrated: every mode entered and followed by another event (or by the
    time limit or an integrator failure), as contact-state tuples. ``after``: the after codes of the
    logged events (the first ``n_events``, or every row of a full log)."""
    open_end = reason in ("timeout", "integration_failed", "too_many_steps")
    return [layout.mode_states(code) for k, code in enumerate(after) if code >= 0 and (k + 1 < n_events or open_end)]


def last_mode_label(after: Sequence[int]) -> str:
    """The label of the last of the logged events' after codes ``after`` that is not ``righted``."""
    righted = -(layout.LABELS.index("righted") + 1)
    for code in reversed(after):
        if code != righted:
            return label(code)
    return "?"


@dataclass(frozen=True)
class DecodedRuns:
    """``n`` compiled runs decoded by column (:func:`decode_runs`): the result vectors, and what their
    codes and event logs say, one entry per run (Python values)."""

    results: np.ndarray
    """The result vectors (n, :data:`~tailright.physics.layout.RESULTS`)."""
    righted: list[bool]
    """Whether each run righted."""
    righting_time: list[float]
    """The righting time (s); NaN when the run did not right, except under the physical maneuver (its
    first time at 180 deg, if any)."""
    reasons: list[str | None]
    """Why each run failed (``None``: it righted; ``unknown`` without a reason)."""
    details: list[str]
    """The one-line explanation of each failure (:func:`detail_text`; empty: none)."""
    slips: list[SlipDirections]
    """The shell's and the tail's successive sliding directions over the integrated modes."""
    event_times: list[float]
    """The logged events' times (s), flat: those of run 0, then those of run 1, ..."""
    event_keys: list[EventKey]
    """The logged events' codes, flat as :attr:`event_times`."""
    event_bounds: list[int]
    """Run ``k``'s events are ``event_bounds[k]:event_bounds[k + 1]`` of the flat lists."""
    event_names: dict[EventKey, tuple[str, str, str]]
    """Each distinct event's cause, mode before and mode after, as text."""

    def __len__(self) -> int:
        return len(self.results)

    def value(self, name: str) -> np.ndarray:
        """The column ``name`` of the result vectors (:data:`~tailright.physics.layout.RESULTS`)."""
        return self.results[:, RESULT_INDEX[name]]

    def events(self, k: int) -> list[Event]:
        """Run ``k``'s event log as :class:`~tailright.physics.results.Event` objects."""
        start, stop = self.event_bounds[k], self.event_bounds[k + 1]
        return [
            Event(time, *self.event_names[key])
            for time, key in zip(self.event_times[start:stop], self.event_keys[start:stop], strict=True)
        ]


def decode_runs(options: SimulationOptions, results: np.ndarray, logs: np.ndarray) -> DecodedRuns:
    """Decode the result vectors ``results`` (n, RESULTS) and event logs ``logs`` (n, rows, EVENT_LOG) of
    ``n`` runs made with ``options`` (either integrator's), by column.

    Each distinct event is named once, and each distinct sequence of events (with its count and reason)
    gives its slip directions and last mode once: a batch's runs share few of either. The work is on
    Python values (one ``tolist`` per array), as cheap for one run as per run for many."""
    physical = options.flight == "physical"
    vectors = results.tolist()
    summary = [
        [vector[RESULT_INDEX[name]] for vector in vectors]
        for name in ("righted", "righting_time", "reason", "consistent_mask", "n_events")
    ]
    righted = [value != 0 for value in summary[0]]
    righting_time = (
        summary[1] if physical else [t if ok else math.nan for t, ok in zip(summary[1], righted, strict=True)]
    )
    reason_codes, masks, n_list = ([int(value) for value in values] for values in summary[2:])

    # the event logs, flattened: the logged events of run 0, then those of run 1, ...
    logged = [min(n, logs.shape[1]) for n in n_list]
    rows = [row for k, m in enumerate(logged) for row in logs[k, :m].tolist()]
    bounds = list(itertools.accumulate(logged, initial=0))
    time, cause, state, before, after = (
        EVENT_INDEX[name] for name in ("time", "cause", "cause_state", "before", "after")
    )
    keys: list[EventKey] = [(int(r[cause]), int(r[state]), int(r[before]), int(r[after])) for r in rows]
    names = {key: (cause_name(key[0], key[1]), label(key[2]), label(key[3])) for key in dict.fromkeys(keys)}

    # the slip directions and the last mode follow from a run's event codes alone: once per sequence
    sequences = [
        (tuple(keys[a:b]), n, code) for a, b, n, code in zip(bounds[:-1], bounds[1:], n_list, reason_codes, strict=True)
    ]
    decoded: dict[tuple[object, ...], tuple[SlipDirections, str]] = {}
    for sequence in sequences:
        if sequence not in decoded:
            events, n, code = sequence
            codes_after = [key[3] for key in events]
            modes = integrated_modes(codes_after, n, layout.REASONS[code])
            decoded[sequence] = (slip_directions(Mode(*m) for m in modes), last_mode_label(codes_after))
    per_run = [decoded[sequence] for sequence in sequences]
    detail_keys = list(zip(reason_codes, masks, (d[1] for d in per_run), strict=True))
    details = {key: detail_text(layout.REASONS[key[0]], options, key[1], key[2]) for key in dict.fromkeys(detail_keys)}
    return DecodedRuns(
        results=results,
        righted=righted,
        righting_time=righting_time,
        reasons=[
            None if ok else (layout.REASONS[code] or "unknown") for ok, code in zip(righted, reason_codes, strict=True)
        ],
        details=[details[key] for key in detail_keys],
        slips=[d[0] for d in per_run],
        event_times=[r[time] for r in rows],
        event_keys=keys,
        event_bounds=bounds,
        event_names=names,
    )


__all__ = ["DecodedRuns", "decode_runs", "detail_text", "label"]


# ------------------------------------------------------------------------------ one run

_R = RESULT_INDEX


def _nan_to_none(value: float) -> float | None:
    return None if math.isnan(value) else float(value)


def decode(options: SimulationOptions, result: np.ndarray, events: np.ndarray) -> RightingResult:
    """A :class:`RightingResult` from a result vector and an event log (either integrator's), through the
    decoder of many runs (:func:`tailright.physics.decode.decode_runs`)."""
    runs = decode_runs(options, result[np.newaxis], events[np.newaxis])
    body_dirs, tail_dirs = runs.slips[0]
    return RightingResult(
        righted=bool(runs.righted[0]),
        righting_time=_nan_to_none(runs.righting_time[0]),
        reason=runs.reasons[0],
        flight_model=options.flight,
        events=runs.events(0),
        contact_end_time=_nan_to_none(result[_R["contact_end_time"]]),
        shell_liftoff_time=_nan_to_none(result[_R["shell_liftoff_time"]]),
        body_angle_at_contact_end=_nan_to_none(result[_R["body_angle_at_contact_end"]]),
        body_normal_peak=float(result[_R["body_normal_peak"]]),
        body_normal_peak_time=float(result[_R["body_normal_peak_time"]]),
        body_tangential_range=(float(result[_R["body_tangential_min"]]), float(result[_R["body_tangential_max"]])),
        tail_normal_min=float(result[_R["tail_normal_min"]]),
        tail_normal_max=float(result[_R["tail_normal_max"]]),
        tail_tangential_range=(float(result[_R["tail_tangential_min"]]), float(result[_R["tail_tangential_max"]])),
        motor_work=float(result[_R["motor_work"]]),
        friction_work=float(result[_R["friction_work"]]),
        energy_change=float(result[_R["energy_change"]]),
        body_slip_directions=body_dirs,
        tail_slip_directions=tail_dirs,
        switches=int(result[_R["switches"]]),
        final_time=float(result[_R["final_time"]]),
        detail=runs.details[0],
        trajectory=None,
        outcome=layout.OUTCOMES[int(result[_R["outcome"]])],
        first_180_time=_nan_to_none(result[_R["first_180_time"]]),
        turns=int(result[_R["turns"]]),
        travel=float(result[_R["travel"]]),
        decided_time=_nan_to_none(result[_R["decided_time"]]),
        settle_time=_nan_to_none(result[_R["settle_time"]]),
        lock_time=_nan_to_none(result[_R["lock_time"]]),
        impacts=int(result[_R["impacts"]]),
        impact_loss=float(result[_R["impact_loss"]]),
        lock_loss=float(result[_R["lock_loss"]]),
        attempts=int(result[_R["attempts"]]),
        battery_energy=_nan_to_none(result[_R["battery_energy"]]),
        joule_loss=_nan_to_none(result[_R["joule_loss"]]),
        drivetrain_loss=_nan_to_none(result[_R["drivetrain_loss"]]),
        peak_current=_nan_to_none(result[_R["peak_current"]]),
        min_terminal_voltage=_nan_to_none(result[_R["min_terminal_voltage"]]),
        hold_time=_nan_to_none(result[_R["hold_time"]]),
        hold_work=_nan_to_none(result[_R["hold_work"]]),
    )
