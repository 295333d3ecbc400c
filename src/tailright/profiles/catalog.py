"""The motor catalog: every motor profile in ``configs/motors/`` (and user folders).

Each catalog motor is a :class:`~tailright.profiles.schema.Motor` at the voltage its
figures refer to (normally the maker's rated voltage). ``Motor.published`` names the
fields taken straight from the maker's or the paper's figures; every other known
field was derived (the YAML file says how), and ``None`` means unknown.

Two re-evaluations are exact for the ideal DC motor of eq. (19) and live on
:class:`Motor` itself:

* :meth:`Motor.at_voltage` -- stall torque, stall current and no-load speed scale
  linearly with the supply voltage;
* :meth:`Motor.with_gear_ratio` -- output stall torque scales with
  ``ratio x efficiency`` and no-load speed with ``1 / ratio``.

:func:`gear_ratio_family` builds a continuous family of one motor line from them
(``tailright motor-size --gear-ratios 5:300``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from tailright.profiles.load import PathLike, list_profiles, load_motor
from tailright.profiles.schema import Motor

MOTOR_FIELDS: dict[str, str | None] = {
    "stall_torque": "mN*m",
    "no_load_speed": "rad/s",
    "voltage": "V",
    "rated_voltage": "V",
    "gear_ratio": None,
    "gearbox_efficiency": None,
    "stall_current": "A",
    "mass": "g",
}
"""Numeric motor fields and the unit they are shown in (``None``: dimensionless)."""


def catalog(profiles_dirs: Sequence[PathLike] | None = None, line: str | None = None) -> list[Motor]:
    """Every catalog motor (user folders first, shadowed duplicates dropped), optionally of one ``line``.

    A motor file that cannot be read is left out (``tailright profiles list`` shows it as broken).
    """
    entries = list_profiles(profiles_dirs, "motor")
    motors = [load_motor(e.name, profiles_dirs) for e in entries if not e.shadowed and not e.broken]
    return [m for m in motors if line is None or m.line == line]


def motor_line(line: str, profiles_dirs: Sequence[PathLike] | None = None) -> list[Motor]:
    """The motors of one line (``pololu-micro-metal-hp-6v``) at their rated voltage, by gear ratio.

    Motors evaluated at a voltage other than their rating (such as the paper's
    3.7 V ``pololu-hp-30``) are left out.
    """
    motors = [
        m
        for m in catalog(profiles_dirs, line)
        if m.gear_ratio is not None and (m.rated_voltage is None or m.voltage == m.rated_voltage)
    ]
    return sorted(motors, key=lambda m: float(m.gear_ratio or 0.0))


def gear_ratio_family(
    motor: Motor, gear_ratios: Iterable[float], gearbox_efficiency: float | None = None
) -> list[Motor]:
    """``motor`` re-geared to each of ``gear_ratios`` (ideal gearbox scaling, see :meth:`Motor.with_gear_ratio`)."""
    return [motor.with_gear_ratio(float(ratio), gearbox_efficiency) for ratio in gear_ratios]


def provenance(motor: Motor) -> dict[str, str]:
    """``field -> "published" | "derived" | "unknown"`` for each numeric motor field."""
    result: dict[str, str] = {}
    for field in MOTOR_FIELDS:
        value = getattr(motor, field)
        result[field] = "unknown" if value is None else "published" if field in motor.published else "derived"
    return result


__all__ = ["MOTOR_FIELDS", "catalog", "gear_ratio_family", "motor_line", "provenance"]
