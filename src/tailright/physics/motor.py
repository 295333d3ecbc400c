"""The tail's DC motor: eq. (19) at full effort, and the motor, gearbox and supply behind it.

:func:`motor_torque` is eq. (19) (the compiled kernel, re-exported for the models outside the
hybrid core). The rest of this module derives the electrical model's constants.

**The model.** A brushed DC motor behind its gearbox, driven through an ideal (lossless,
averaging) PWM driver from a battery of open-circuit voltage V_b and series resistance R_b.
Everything is written at the **output shaft**, where the paper's figures are given: output speed
``omega`` (positive in the driving direction, clockwise relative to the body), torque constant
``k`` (N m/A; equal to the back-EMF constant in V s/rad, k_t = k_e in SI, gear ratio included),
armature resistance ``R``, and the drivetrain's losses (gearbox and motor friction) as a viscous
torque ``b omega``::

    u = R i + k omega               the armature (inductance neglected, below)
    tau = k i - b omega             the output torque

The driver's voltage ``u`` is the controller's command clamped at the battery's terminal voltage
(``|u| <= V_t``, V_t = V_b - R_b i_b with the driver's power balance V_t i_b = u i) and, with a
driver current limit, at ``|i| <= i_max``. The compiled equations are
:func:`tailright.physics.kernels.electrical_drive`; this module derives their constants.

**From the datasheet figures** (voltage V, stall torque tau_s and no-load speed omega_nl at the
output, stall current i_s): at stall ``omega = 0`` and ``i_s = V / R``, ``tau_s = k i_s``; at no load
``tau = 0``, so ``k i = b omega_nl`` and ``V = R i + k omega_nl``::

    R = V / i_s,    k = tau_s / i_s,    b = k (V - k omega_nl) / (R omega_nl)

(b >= 0 needs ``tau_s omega_nl <= V i_s``: the motor's apparent efficiency at its figures,
``eta = tau_s omega_nl / (V i_s)`` = 4 x peak output power / stall input power, at most 1). The model
implies a no-load current ``i_0 = b omega_nl / k``. A gearbox efficiency without a stall current is
read as that apparent efficiency and fixes the stall current, ``i_s = tau_s omega_nl / (V eta)``.
At full voltage from an ideal source (R_b = 0, no current limit) the output torque is
``tau_s - (k^2 / R + b) omega = tau_s (1 - omega / omega_nl)`` for every speed: eq. (19)'s line,
exactly (tests/physics/test_drive.py). Eq. (19)'s flat branch (``tau_s`` while the tail turns
against the drive) is not a DC motor: a motor at full voltage driven backwards plugs and brakes
harder than stall; the electrical model keeps the motor's line there.

**Back-driving and losses.** The losses are ``R i^2`` (winding), ``R_b i_b^2`` (battery) and
``b omega^2`` (drivetrain), all >= 0 in every quadrant, so the motor can be back-driven by the ground
or the robot (and regenerate into the battery, i_b < 0) without the ledger ever creating energy:
battery energy = Joule losses + drivetrain losses + mechanical work, pointwise. A torque-proportional
efficiency (eta when motoring, 1/eta when back-driven, the other common convention) was tried and
dropped: it makes the torque jump at zero speed and the gear train self-lock in a band of load
torques, a sliding mode the hybrid integrator met as steps of 1e-13 s while a PID held the tail.

**Inductance.** Neglected: Pololu gives no armature inductance for its micro metal gearmotors;
motors of that size are of order 0.1-1 mH, which with the paper motor's R of about 4 ohm is an
electrical time constant L/R of 25-250 us, three orders of magnitude below the ~0.2 s maneuver and
over a hundred times below the tail's mechanical time constant J / (tau_s / omega_nl) = 36 ms
(J = J_t + m_t l_G,t^2 = 13.7 g cm^2). The current follows the voltage without lag at this scale.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from tailright.errors import ProfileError
from tailright.physics.kernels import motor_torque
from tailright.profiles.schema import CONTROLLER_KINDS, Battery, Controller, Motor, Robot


@dataclass(frozen=True)
class MotorConstants:
    """The DC motor at its output shaft (SI): what :func:`motor_constants` derives from the figures."""

    figure_voltage: float
    """The voltage the figures refer to (V)."""
    stall_current: float
    """i_s (A), given or derived."""
    armature_resistance: float
    """R = V / i_s (ohm)."""
    torque_constant: float
    """k = tau_s / i_s at the output shaft (N m/A = V s/rad)."""
    drivetrain_damping: float
    """b (N m s/rad): the gearbox and motor friction, viscous."""
    derived_stall_current: bool
    """The stall current came from a gearbox efficiency."""

    @property
    def no_load_current(self) -> float:
        """The no-load current the model implies, b omega_nl / k = V / R - k omega_nl / R (A)."""
        return (self.figure_voltage - self.torque_constant * self.no_load_speed) / self.armature_resistance

    @property
    def no_load_speed(self) -> float:
        """omega_nl = V k / (k^2 + R b) (rad/s)."""
        k, r, b = self.torque_constant, self.armature_resistance, self.drivetrain_damping
        return self.figure_voltage * k / (k * k + r * b)

    @property
    def efficiency(self) -> float:
        """The apparent efficiency at the figures, tau_s omega_nl / (V i_s)."""
        return self.torque_constant * self.no_load_speed / self.figure_voltage


def motor_constants(motor: Motor) -> MotorConstants:
    """Armature resistance, torque constant and drivetrain damping from ``motor``'s figures.

    Needs the stall current (``stall_current``, else ``assumed_stall_current``) or the gearbox efficiency
    (read as the apparent efficiency, see the module); raises :class:`~tailright.errors.ProfileError`
    naming the key when they are missing or inconsistent (an efficiency above 1).
    """
    voltage, tau_s, omega_nl = motor.voltage, motor.stall_torque, motor.no_load_speed
    stall = motor.stall_current_in_use
    derived = False
    if stall is None:
        if motor.gearbox_efficiency is None:
            raise ProfileError(
                f"unknown for motor {motor.name!r}: the electrical model (a controller or a battery) needs the "
                "motor's stall current or its gearbox efficiency; give one (--set motor.stall_current=1A)",
                key="motor.stall_current",
            )
        stall = tau_s * omega_nl / (voltage * motor.gearbox_efficiency)
        derived = True
    efficiency = tau_s * omega_nl / (voltage * stall)
    if efficiency > 1.0 + 1e-12:
        raise ProfileError(
            f"motor {motor.name!r}: a stall current of {stall:.4g} A at {voltage:g} V is too small for its "
            f"{tau_s * omega_nl / 4:.3g} W peak output (stall torque x no-load speed / 4): the apparent efficiency "
            f"tau_s omega_nl / (V i_s) would be {efficiency:.3g} > 1",
            key="motor.gearbox_efficiency" if derived else "motor.stall_current",
        )
    resistance = voltage / stall
    k = tau_s / stall
    return MotorConstants(
        figure_voltage=voltage,
        stall_current=stall,
        armature_resistance=resistance,
        torque_constant=k,
        drivetrain_damping=max(k * (voltage - k * omega_nl) / (resistance * omega_nl), 0.0),
        derived_stall_current=derived,
    )


@dataclass(frozen=True)
class Drive:
    """Everything the compiled drive needs (the ``Parameters`` fields of the electrical model and controller)."""

    electrical: float
    controller: float
    supply_voltage: float
    battery_resistance: float
    armature_resistance: float
    torque_constant: float
    drivetrain_damping: float
    current_limit: float
    kp: float
    ki: float
    kd: float
    tolerance: float
    reflex_period: float
    reflex_amplitude: float
    reflex_centre: float


IDEAL_DRIVE = Drive(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, math.inf, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
"""No electrical model: the paper's torque law, eq. (19) (the ``Parameters`` defaults)."""


def drive_of(robot: Robot) -> Drive:
    """The drive of ``robot``: :data:`IDEAL_DRIVE` without controller and battery, else the electrical model."""
    if not robot.has_drive:
        return IDEAL_DRIVE
    controller = robot.controller or Controller("open-loop", "open-loop")
    constants = motor_constants(robot.motor)
    battery: Battery | None = robot.supply
    supply = constants.figure_voltage if battery is None or battery.voltage is None else battery.voltage
    closed = controller.closed_loop
    return Drive(
        electrical=1.0,
        controller=float(CONTROLLER_KINDS.index(controller.kind)),
        supply_voltage=supply,
        battery_resistance=0.0 if battery is None else battery.internal_resistance,
        armature_resistance=constants.armature_resistance,
        torque_constant=constants.torque_constant,
        drivetrain_damping=constants.drivetrain_damping,
        current_limit=math.inf if controller.current_limit is None else controller.current_limit,
        kp=(controller.kp or 0.0) if closed else 0.0,
        ki=(controller.ki or 0.0) if closed else 0.0,
        kd=(controller.kd or 0.0) if closed else 0.0,
        tolerance=(controller.tolerance or 0.0) if closed else 0.0,
        reflex_period=controller.period or 0.0,
        reflex_amplitude=controller.amplitude or 0.0,
        reflex_centre=controller.centre or 0.0,
    )


def driven_figures(drive: Drive) -> tuple[float, float, float]:
    """(supply voltage, stall torque, no-load speed) of the motor as an electrical ``drive`` runs it (SI).

    At stall the current is ``V_b / (R + R_b)``, capped by the driver's limit, and the torque ``k`` times it;
    at no load the motor's torque balances the drivetrain's friction, ``k i = b omega`` with
    ``V_b = (R + R_b) i + k omega``: ``omega = k V_b / (k^2 + b (R + R_b))``. From an ideal source at the
    figures' voltage these are the catalog's figures.
    """
    resistance = drive.armature_resistance + drive.battery_resistance
    current = min(drive.supply_voltage / resistance, drive.current_limit)
    k, b = drive.torque_constant, drive.drivetrain_damping
    return drive.supply_voltage, k * current, k * drive.supply_voltage / (k * k + b * resistance)


__all__ = [
    "IDEAL_DRIVE",
    "Drive",
    "MotorConstants",
    "drive_of",
    "driven_figures",
    "motor_constants",
    "motor_torque",
]
