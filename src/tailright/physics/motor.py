"""DC tail motor at full effort, eq. (19): the compiled kernel, for the models outside the hybrid core."""

from __future__ import annotations

from tailright.physics.kernels import motor_torque

__all__ = ["motor_torque"]
