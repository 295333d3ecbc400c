"""What a trial measures: the outputs an optimisation spec's objectives and constraints name.

Per-surface outputs of the terrestrial model aggregated over the surfaces (``worst.settle_time_ms``,
``mean.righting_time_ms``), the design's own figures (``added_mass_g``, ``quasi_static_margin``), and the
Monte-Carlo outputs of an ``uncertain:`` block (``worst.success_probability``). :func:`check_metric` says
in one line why a name is not an output of a given spec (the flight rule, the drive, the block it needs).
"""

from __future__ import annotations

import difflib
from typing import Any

from tailright.errors import TailrightInputError

MONTE_CARLO_NOTE = (
    "is an output of the Monte-Carlo evaluation: add an uncertain: block with samples: and uncertain_seed: "
    "(as in examples/optimize-robust.yaml)"
)
DRIVE_NOTE = (
    "is an output of the electrical drive: name a battery or a PID controller "
    "(controller: swing, battery: lipo-1s-300mah)"
)


PER_SURFACE: dict[str, bool] = {
    "righting_time_ms": False,
    "settle_time_ms": True,
    "decided_time_ms": True,
    "motor_work_J": False,
    "friction_work_J": False,
    "impact_loss_J": True,
    "lock_loss_J": True,
    "battery_energy_J": True,
    "peak_current_A": True,
}
"""Per-surface outputs of the terrestrial model (sweep columns) that ``worst.X`` / ``mean.X`` aggregate;
the value says whether the output needs ``flight: physical``. ``worst`` is the largest over the surfaces."""
DRIVE_OUTPUTS: tuple[str, ...] = ("battery_energy_J", "peak_current_A")
"""Per-surface outputs of the electrical drive (null on the ideal torque law): they need a
battery or a PID controller on every design (:attr:`tailright.profiles.schema.Robot.has_drive`)."""
AGGREGATES: tuple[str, ...] = ("worst", "mean")
DESIGN_METRICS: dict[str, str] = {
    "added_mass_g": "tail mass + motor mass (g): what the righting system adds to the robot",
    "tail_mass_g": "tail mass (g)",
    "motor_mass_g": "motor mass (g)",
    "righted_surfaces": "number of surfaces on which the robot rights",
    "quasi_static_margin": "stall torque / the largest quasi-static required torque over the surfaces (section II.C)",
    "peak_power_W": "the motor's peak mechanical power tau_s omega_nl / 4 (W)",
}
MONTE_CARLO_METRICS: dict[str, str] = {
    "worst.success_probability": "the smallest success probability over the surfaces",
    "mean.success_probability": "the mean success probability over the surfaces",
    "worst.success_ci_low": "the smallest Wilson 95 % lower bound of the success probability over the surfaces",
}
"""The outputs of a Monte-Carlo evaluation (an ``uncertain:`` block): ``worst`` is the worst case, here the
smallest (of times, the largest)."""
PENDING_METRICS: dict[str, str] = {
    "success_probability": MONTE_CARLO_NOTE,
    "success_ci_low": MONTE_CARLO_NOTE,
}
"""Outputs that need a block the spec does not have: an objective or constraint on them is a one-line
error that says which block to add."""


def metric_names(physical: bool = True, drive: bool = True, monte_carlo: bool = False) -> list[str]:
    """Every metric a trial can report (``worst.settle_time_ms``, ``added_mass_g``, ...)."""
    names = [
        f"{a}.{q}"
        for q, needs_physical in PER_SURFACE.items()
        if (physical or not needs_physical) and (drive or q not in DRIVE_OUTPUTS)
        for a in AGGREGATES
    ]
    if monte_carlo:
        names += list(MONTE_CARLO_METRICS)
    return names + list(DESIGN_METRICS)


def metric_column(name: str) -> str:
    """The table column of a metric: ``worst.settle_time_ms`` -> ``worst_settle_time_ms``."""
    return name.replace(".", "_")


def check_metric(
    name: Any, *, flight: str, source: str, key: str, drive: bool = False, monte_carlo: bool = False
) -> str:
    """``name`` if it is a metric this spec can compute, else a one-line error (with a suggestion).

    ``drive``: whether every design runs the electrical drive (the drive's outputs need it);
    ``monte_carlo``: whether the spec has an ``uncertain:`` block (the success probability needs it)."""
    if not isinstance(name, str) or not name.strip():
        raise TailrightInputError(
            f"expected an output name such as worst.settle_time_ms, got {name!r}", source=source, key=key
        )
    name = name.strip()
    base = name.split(".", 1)[1] if name.startswith(tuple(f"{a}." for a in AGGREGATES)) else name
    if base in PENDING_METRICS and not monte_carlo:
        raise TailrightInputError(f"{name!r} {PENDING_METRICS[base]}", source=source, key=key)
    if base in PENDING_METRICS and name not in MONTE_CARLO_METRICS:
        raise TailrightInputError(
            f"no output {name!r}; the success outputs: {', '.join(MONTE_CARLO_METRICS)}", source=source, key=key
        )
    if name in PER_SURFACE:
        raise TailrightInputError(
            f"{name!r} is per surface: write worst.{name} (the largest over the surfaces) or mean.{name}",
            source=source,
            key=key,
        )
    physical = flight == "physical"
    if name in metric_names(physical, drive, monte_carlo):
        return name
    if name in metric_names(True, drive):
        raise TailrightInputError(
            f"{name!r} is an output of the physical maneuver: set flight: physical", source=source, key=key
        )
    if name in metric_names(True, True):
        raise TailrightInputError(f"{name!r} {DRIVE_NOTE}", source=source, key=key)
    known = metric_names(physical, drive, monte_carlo)
    close = difflib.get_close_matches(name, known, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise TailrightInputError(f"no output {name!r}{hint}; outputs: {', '.join(known)}", source=source, key=key)


__all__ = [
    "AGGREGATES",
    "DESIGN_METRICS",
    "DRIVE_NOTE",
    "DRIVE_OUTPUTS",
    "MONTE_CARLO_METRICS",
    "MONTE_CARLO_NOTE",
    "PENDING_METRICS",
    "PER_SURFACE",
    "check_metric",
    "metric_column",
    "metric_names",
]
