"""DC tail motor at full effort, eq. (19)."""

from __future__ import annotations


def motor_torque(relative_speed: float, stall_torque: float, no_load_speed: float) -> float:
    """Torque on the tail (N m) at relative speed ``theta_t_dot - theta_b_dot`` (rad/s), eq. (19).

    The motor turns the tail clockwise relative to the body with maximum effort:
    ``tau = -tau_s (1 + w/omega_nl)`` for ``w < 0`` (a linear torque-speed line that
    reaches zero at ``w = -omega_nl`` and, as for any DC motor driven past its
    no-load speed, brakes beyond it) and ``tau = -tau_s`` for ``w >= 0``.
    The body receives the reaction ``-tau``.
    """
    if relative_speed < 0.0:
        return -stall_torque * (1.0 + relative_speed / no_load_speed)
    return -stall_torque
