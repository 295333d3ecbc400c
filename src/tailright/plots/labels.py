"""Axis labels of table columns: column names carry their units (``tail_length_cm``, ``righting_time_ms``);
:func:`column_label` turns them into axis labels."""

from __future__ import annotations

# Known columns: readable name and unit. Anything else: the suffix after the last "_" names the unit.
_LABELS: dict[str, str] = {
    "tail_length_cm": "tail length $l_t$ (cm)",
    "mu_body": r"body friction $\mu_b$",
    "mu_tail": r"tail friction $\mu_t$",
    "shell_minor_radius_cm": "shell height radius $r_h$ (cm)",
    "shell_major_radius_cm": "shell width radius $r_w$ (cm)",
    "shell_offset_cm": "shell offset $h_c$ (cm)",
    "required_torque_mNm": "required tail torque (mN·m)",
    "righting_time_ms": "righting time $t_r$ (ms)",
    "end_mass_fraction": "tail end mass (fraction of robot mass)",
    "end_mass_g": "tail end mass (g)",
    "motor_stall_torque_mNm": "motor stall torque (mN·m)",
    "initial_slip_cm_s": "initial slip (cm/s)",
    "contact_end_ms": "contact lost (ms)",
    "body_normal_peak": "shell normal force peak (× weight)",
    "slope_deg": r"slope $\alpha$ (°; > 0: righting uphill)",
}
_UNITS: dict[str, str] = {
    "cm": "cm",
    "ms": "ms",
    "mNm": "mN·m",
    "deg": "°",
    "gcm2": "g·cm²",
    "g": "g",
    "J": "J",
    "W": "W",
    "N": "N",
    "s": "s",
}


def column_label(column: str) -> str:
    """An axis label with its unit for a table column: ``tail_length_cm`` -> ``tail length $l_t$ (cm)``."""
    if column in _LABELS:
        return _LABELS[column]
    if column.endswith("_cm_s"):
        return column[: -len("_cm_s")].replace("_", " ") + " (cm/s)"
    stem, _, unit = column.rpartition("_")
    if stem and unit in _UNITS:
        return f"{stem.replace('_', ' ')} ({_UNITS[unit]})"
    return column.replace("_", " ")
