"""Python side of the compiled solver: pack parameters, run, decode into :class:`RightingResult`."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from tailright.physics import fast
from tailright.physics.dynamics import Parameters
from tailright.physics.modes import OFF, SLIDE_NEG, SLIDE_POS, STICK, Mode, slip_directions
from tailright.physics.results import Event, RightingResult

if TYPE_CHECKING:
    from tailright.physics.terrestrial import SimulationOptions

_STATES = (STICK, SLIDE_POS, SLIDE_NEG, OFF)


def parameter_vector(p: Parameters) -> np.ndarray:
    """The flat parameter vector of :mod:`tailright.physics.fast` (order of its ``MB..GRAV`` indices)."""
    return np.array(
        [
            p.body_mass,
            p.body_inertia,
            p.tail_mass,
            p.tail_inertia,
            p.tail_length,
            p.tail_com_distance,
            p.major_radius,
            p.minor_radius,
            p.shell_offset,
            p.stall_torque,
            p.no_load_speed,
            p.mu_body,
            p.mu_tail,
            p.gravity,
        ],
        dtype=np.float64,
    )


def option_vector(options: SimulationOptions) -> np.ndarray:
    """The flat option vector of :mod:`tailright.physics.fast`."""
    tol = options.tolerances
    return np.array(
        [
            0.0 if options.flight == "paper" else 1.0,
            options.initial_slip,
            options.effective_rtol,
            options.effective_atol,
            options.max_step,
            options.max_time,
            float(options.max_switches),
            tol.force,
            tol.velocity,
            tol.gap,
            tol.acceleration,
            tol.lookahead,
        ],
        dtype=np.float64,
    )


def _mode_label(code: int) -> str:
    special = {
        fast.AFTER_RIGHTED: "righted",
        fast.AFTER_IMPACT: "impact",
        fast.AFTER_INCONSISTENT: "inconsistent_contact",
        fast.AFTER_AMBIGUOUS: "ambiguous_contact",
        fast.AFTER_SHELL_TD: "shell_touchdown",
        fast.AFTER_TAIL_TD: "tail_touchdown",
        fast.BEFORE_REST: "rest",
        fast.BEFORE_FLIGHT: "flight (constant rates)",
    }
    if code in special:
        return special[code]
    return Mode(code // 4 - 1, code % 4 - 1).label


def _cause_name(code: int) -> str:
    if code == fast.CAUSE_START:
        return "start"
    slot, state = (code - 100) // 10, (code - 100) % 10 - 1
    if slot == 6:
        return "body_90"
    if slot == 7:
        return "righted"
    if slot == 8:
        return "motor_kink"
    contact = "body" if slot < 3 else "tail"
    local = slot % 3
    if local == 0:
        return f"{contact}_touchdown" if state == OFF else f"{contact}_normal"
    if local == 1:
        return f"{contact}_cone_pos" if state == STICK else f"{contact}_slip_stop"
    return f"{contact}_cone_neg"


def _consistent_labels(mask: int) -> str:
    labels = [Mode(_STATES[i], _STATES[j]).label for i in range(4) for j in range(4) if mask >> (4 * i + j) & 1]
    return ", ".join(labels) or "none"


def simulate_fast(p: Parameters, options: SimulationOptions) -> RightingResult:
    """Run :func:`tailright.physics.fast.simulate_core` and decode its arrays."""
    result = np.empty(fast.N_RESULTS)
    events = np.zeros((options.max_switches + 4, 4))
    fast.simulate_core(parameter_vector(p), option_vector(options), result, events)
    return decode(p, options, result, events)


def _nan_to_none(value: float) -> float | None:
    return None if math.isnan(value) else float(value)


def decode(p: Parameters, options: SimulationOptions, result: np.ndarray, events: np.ndarray) -> RightingResult:
    """Build a :class:`RightingResult` from the compiled solver's output arrays."""
    n_events = int(result[fast.R_NEVENTS])
    reason = fast.REASONS[int(result[fast.R_REASON])]
    event_list = [
        Event(
            float(events[k, 0]),
            _cause_name(int(events[k, 1])),
            _mode_label(int(events[k, 2])),
            _mode_label(int(events[k, 3])),
        )
        for k in range(n_events)
    ]
    # modes that were integrated: every selected mode followed by another event (or by the time limit)
    integrated = [
        Mode(int(events[k, 3]) // 4 - 1, int(events[k, 3]) % 4 - 1)
        for k in range(n_events)
        if int(events[k, 3]) < 100 and (k + 1 < n_events or reason in ("timeout", "integration_failed"))
    ]
    body_dirs, tail_dirs = slip_directions(integrated)
    detail = ""
    if reason in ("ambiguous_contact", "inconsistent_contact"):
        detail = "consistent modes: " + _consistent_labels(int(result[fast.R_CONSISTENT_MASK]))
    elif reason == "stalled":
        last = next((e.after for e in reversed(event_list) if e.after not in ("righted",)), "?")
        detail = f"the motor cannot move the robot in mode '{last}'"
    elif reason == "timeout":
        detail = f"not righted within {options.max_time:g} s"
    elif reason == "too_many_switches":
        detail = f"more than {options.max_switches} mode switches"
    elif reason in ("shell_touchdown", "tail_touchdown"):
        which = reason.split("_")[0]
        detail = f"the {which} touched down (no impact model)"
    elif reason == "lifted_without_rotation":
        detail = "the shell left the ground without forward body rotation; try --flight ballistic"
    elif reason == "integration_failed":
        detail = "step size underflow"
    righted = bool(result[fast.R_RIGHTED])
    tn_min, tn_max = float(result[fast.R_TN_MIN]), float(result[fast.R_TN_MAX])
    return RightingResult(
        righted=righted,
        righting_time=float(result[fast.R_TIME]) if righted else None,
        reason=None if righted else (reason or "unknown"),
        flight_model=options.flight,
        events=event_list,
        contact_end_time=_nan_to_none(result[fast.R_CONTACT_END]),
        shell_liftoff_time=_nan_to_none(result[fast.R_LIFTOFF]),
        body_angle_at_contact_end=_nan_to_none(result[fast.R_ANGLE_END]),
        body_normal_peak=float(result[fast.R_BN_PEAK]),
        body_normal_peak_time=float(result[fast.R_BN_PEAK_T]),
        body_tangential_range=(float(result[fast.R_BT_MIN]), float(result[fast.R_BT_MAX])),
        tail_normal_min=tn_min,
        tail_normal_max=tn_max,
        tail_tangential_range=(float(result[fast.R_TT_MIN]), float(result[fast.R_TT_MAX])),
        motor_work=float(result[fast.R_WORK]),
        friction_work=float(result[fast.R_FRICTION]),
        energy_change=float(result[fast.R_DENERGY]),
        body_slip_directions=body_dirs,
        tail_slip_directions=tail_dirs,
        switches=int(result[fast.R_SWITCHES]),
        final_time=float(result[fast.R_FINAL_T]),
        detail=detail,
        trajectory=None,
    )
