"""Result data of the terrestrial solver."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np


@dataclass(frozen=True)
class Event:
    """A switch of the hybrid system: time, cause, mode before and after."""

    time: float
    cause: str
    before: str
    after: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form, time in ms."""
        return {"t_ms": self.time * 1e3, "cause": self.cause, "before": self.before, "after": self.after}


@dataclass(frozen=True)
class Trajectory:
    """Sampled trajectory (SI). Forces are in newtons, along each contact's tangent and normal: the ground
    frame's E1 and E2 on the mean plane; on rough ground a point contact's local profile frame."""

    time: np.ndarray
    x: np.ndarray
    y: np.ndarray
    body_angle: np.ndarray
    tail_angle: np.ndarray
    x_rate: np.ndarray
    y_rate: np.ndarray
    body_rate: np.ndarray
    tail_rate: np.ndarray
    body_force_tangential: np.ndarray
    body_force_normal: np.ndarray
    tail_force_tangential: np.ndarray
    tail_force_normal: np.ndarray
    motor_torque: np.ndarray
    mode: list[str]
    phase: list[str]  # "contact", "flight"
    voltage: np.ndarray | None = None
    """Motor voltage (V, positive clockwise relative to the body); electrical model only."""
    current: np.ndarray | None = None
    """Motor current (A)."""
    terminal_voltage: np.ndarray | None = None
    """Battery terminal voltage (V)."""
    battery_current: np.ndarray | None = None
    """Battery current (A)."""
    reference: np.ndarray | None = None
    """The controller's reference, the tail angle relative to the body (rad; NaN: none)."""
    leg_minus_force_tangential: np.ndarray | None = None
    """Contact force on the leg tip (-leg_span/2, leg_height) along E1 (N; zero off the ground and under the
    paper's and the ballistic flight, which have no legs)."""
    leg_minus_force_normal: np.ndarray | None = None
    """... along E2 (N)."""
    leg_plus_force_tangential: np.ndarray | None = None
    """Contact force on the leg tip (+leg_span/2, leg_height) along E1 (N)."""
    leg_plus_force_normal: np.ndarray | None = None
    """... along E2 (N)."""

    ELECTRICAL_COLUMNS = ("voltage_V", "current_A", "terminal_voltage_V", "battery_current_A", "reference_deg")

    def to_pandas(self) -> Any:
        """The trajectory as a DataFrame with units in the column names (the drive's columns when it has them)."""
        import pandas as pd

        extra: dict[str, Any] = {}
        if self.current is not None:
            extra = {
                "voltage_V": self.voltage,
                "current_A": self.current,
                "terminal_voltage_V": self.terminal_voltage,
                "battery_current_A": self.battery_current,
                "reference_deg": None if self.reference is None else np.degrees(self.reference),
            }
        legs: dict[str, Any] = {}
        if self.leg_minus_force_normal is not None:
            legs = {
                "leg_minus_force_E1_N": self.leg_minus_force_tangential,
                "leg_minus_force_E2_N": self.leg_minus_force_normal,
                "leg_plus_force_E1_N": self.leg_plus_force_tangential,
                "leg_plus_force_E2_N": self.leg_plus_force_normal,
            }
        return pd.DataFrame(
            {
                "t_ms": self.time * 1e3,
                "x_cm": self.x * 100,
                "y_cm": self.y * 100,
                "body_angle_deg": np.degrees(self.body_angle),
                "tail_angle_deg": np.degrees(self.tail_angle),
                "x_rate_m_s": self.x_rate,
                "y_rate_m_s": self.y_rate,
                "body_rate_rad_s": self.body_rate,
                "tail_rate_rad_s": self.tail_rate,
                "body_force_E1_N": self.body_force_tangential,
                "body_force_E2_N": self.body_force_normal,
                "tail_force_E1_N": self.tail_force_tangential,
                "tail_force_E2_N": self.tail_force_normal,
                **legs,
                "motor_torque_mNm": self.motor_torque * 1e3,
                "mode": self.mode,
                "phase": self.phase,
                **extra,
            }
        )


@dataclass(frozen=True)
class RightingResult:
    """Outcome of one terrestrial righting maneuver.

    Forces are in units of the robot's weight m g. Energies are over the
    simulated dynamics (contact phase, and in ``ballistic`` flight the flight
    too); with the ``paper`` flight model the flight is a kinematic
    extrapolation and carries no energy terms.
    """

    righted: bool
    righting_time: float | None
    reason: str | None
    flight_model: str
    events: list[Event]
    contact_end_time: float | None
    shell_liftoff_time: float | None
    body_angle_at_contact_end: float | None
    body_normal_peak: float
    body_normal_peak_time: float
    body_tangential_range: tuple[float, float]
    tail_normal_min: float
    tail_normal_max: float
    tail_tangential_range: tuple[float, float]
    motor_work: float
    friction_work: float
    energy_change: float
    body_slip_directions: tuple[int, ...]
    tail_slip_directions: tuple[int, ...]
    switches: int
    final_time: float
    detail: str = ""
    outcome: str | None = None
    """``--flight physical`` only: ``righted``, ``not_righted`` or ``timeout`` (the physical maneuver's outcome rule);
    ``None`` under the paper's and the ballistic flight rules, which end at 180 deg or earlier."""
    decided_time: float | None = None
    """When the outcome was decided (s): energy below both barriers of a basin whose verdict is certain, or
    at rest (stalled runs included)."""
    settle_time: float | None = None
    """When the robot came to rest (s); ``None`` if not at rest when the run ended."""
    first_180_time: float | None = None
    """The first time the body reached 180 deg (s), whatever the outcome (``righting_time`` is this time
    only in a run that rights)."""
    turns: int = 0
    """``--flight physical``: whole turns of the final orientation beyond its basin's first (0 for an
    ordinary righting; 1 for a robot that tumbled once more onto its legs, or over-rotated onto its back)."""
    travel: float = 0.0
    """The body C.o.M.'s displacement along the ground from start to end of the run (m, signed, along the
    model's E1: positive uphill on a positive slope; for a downhill roll, in its mirrored frame)."""
    lock_time: float | None = None
    """When the tail finished its swing and locked to the body (s)."""
    impacts: int = 0
    """Number of impacts (contacts closing with an approaching velocity); the lock is not counted."""
    impact_loss: float = 0.0
    """Kinetic energy lost in impacts (J)."""
    lock_loss: float = 0.0
    """Kinetic energy lost when the tail locked to the body (J)."""
    attempts: int = 1
    """Tail swings started (the reflex swings again after a failed one; otherwise 1)."""
    battery_energy: float | None = None
    """Energy drawn from the battery (J; electrical model only, ``None`` on the ideal torque law)."""
    joule_loss: float | None = None
    """Joule losses in the winding and the battery (J)."""
    drivetrain_loss: float | None = None
    """Gearbox and motor-friction losses (J)."""
    peak_current: float | None = None
    """Largest motor current magnitude (A, sampled like the force statistics)."""
    min_terminal_voltage: float | None = None
    """Lowest battery terminal voltage (V)."""
    hold_time: float | None = None
    """When a PID first held the tail at its target, within tolerance (s)."""
    hold_work: float | None = None
    """The motor's work from then on (J; in ``motor_work``, so in the ledger): what the hold still does."""
    trajectory: Trajectory | None = field(default=None, repr=False, compare=False)

    @property
    def energy_residual(self) -> float:
        """motor work - friction work - impact and lock losses - change in mechanical energy (J); ~0."""
        return self.motor_work - self.friction_work - self.impact_loss - self.lock_loss - self.energy_change

    @property
    def electrical_residual(self) -> float | None:
        """battery energy - Joule losses - drivetrain losses - motor work (J); ~0 (``None``: no electrical model)."""
        if self.battery_energy is None or self.joule_loss is None or self.drivetrain_loss is None:
            return None
        return self.battery_energy - self.joule_loss - self.drivetrain_loss - self.motor_work

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``tailright simulate --json``."""

        def ms(value: float | None) -> float | None:
            return None if value is None or not math.isfinite(value) else value * 1e3

        physical = self.outcome is not None
        data: dict[str, Any] = {
            "righted": self.righted,
            "righting_time_ms": ms(self.righting_time) if (self.righted or physical) else None,
            "reason": None if self.righted else self.reason,
            "detail": self.detail or None,
            "flight_model": self.flight_model,
            "contact_end_ms": ms(self.contact_end_time),
            "shell_liftoff_ms": ms(self.shell_liftoff_time),
            "body_angle_at_contact_end_deg": None
            if self.body_angle_at_contact_end is None
            else math.degrees(self.body_angle_at_contact_end),
            "body_normal_peak": self.body_normal_peak,
            "body_normal_peak_ms": self.body_normal_peak_time * 1e3,
            "body_tangential_min": self.body_tangential_range[0],
            "body_tangential_max": self.body_tangential_range[1],
            "tail_normal_min": self.tail_normal_min,
            "tail_normal_max": self.tail_normal_max,
            "tail_tangential_min": self.tail_tangential_range[0],
            "tail_tangential_max": self.tail_tangential_range[1],
            "motor_work_J": self.motor_work,
            "friction_work_J": self.friction_work,
            "energy_change_J": self.energy_change,
            "energy_residual_J": self.energy_residual,
            "body_slip_directions": list(self.body_slip_directions),
            "tail_slip_directions": list(self.tail_slip_directions),
            "switches": self.switches,
            "final_time_ms": self.final_time * 1e3,
            "events": [e.to_dict() for e in self.events],
        }
        if physical:  # the physical maneuver's outputs; the paper's and ballistic JSON keep their keys
            data.update(
                outcome=self.outcome,
                first_180_ms=ms(self.first_180_time),
                turns=self.turns,
                travel_mm=self.travel * 1e3,
                decided_time_ms=ms(self.decided_time),
                settle_time_ms=ms(self.settle_time),
                lock_time_ms=ms(self.lock_time),
                impacts=self.impacts,
                impact_loss_J=self.impact_loss,
                lock_loss_J=self.lock_loss,
            )
        if physical or self.battery_energy is not None:  # the drive's outputs
            data.update(
                attempts=self.attempts,
                hold_time_ms=ms(self.hold_time),
                hold_work_J=self.hold_work,
                battery_energy_J=self.battery_energy,
                joule_loss_J=self.joule_loss,
                gearbox_loss_J=self.drivetrain_loss,
                electrical_residual_J=self.electrical_residual,
                peak_current_A=self.peak_current,
                min_terminal_voltage_V=self.min_terminal_voltage,
            )
        return data


ROLLS: tuple[str, ...] = ("uphill", "downhill", "best")
"""Roll directions: ``uphill`` (the model's own direction; the ground rises on the side the robot tips
over when ``slope > 0``), ``downhill`` (its mirror image), ``best`` (both, the one that rights first)."""


def rights_first(
    uphill_righted: bool, uphill_time: float | None, downhill_righted: bool, downhill_time: float | None
) -> str:
    """``best``'s choice: the direction that rights, the sooner one when both do (uphill on a tie or
    when neither rights; an unknown time counts as never)."""

    def time(value: float | None) -> float:
        return math.inf if value is None or math.isnan(value) else value

    if downhill_righted and (not uphill_righted or time(downhill_time) < time(uphill_time)):
        return "downhill"
    return "uphill"


@dataclass(frozen=True)
class RollResult:
    """A maneuver in a chosen roll direction: ``result`` is ``direction``'s; with ``roll="best"``
    both directions' results are kept."""

    roll: str
    direction: str
    result: RightingResult
    uphill: RightingResult | None = None
    downhill: RightingResult | None = None

    def to_dict(self) -> dict[str, Any]:
        """``result``'s JSON with ``roll_direction``, and with ``best`` both directions under ``rolls``."""
        data = self.result.to_dict()
        data["roll_direction"] = self.direction
        if self.roll == "best":
            assert self.uphill is not None and self.downhill is not None
            data["rolls"] = {"uphill": self.uphill.to_dict(), "downhill": self.downhill.to_dict()}
        return data
