"""The report's "Planar and 3D" section: the paper's robot on MuJoCo beside the planar maneuver and Table II.

:func:`three_d_rows` runs the physical maneuver on wood in the planar core and in 3D with neutral geometry, then
each stated 3D assumption alone (a tail mounted behind the C.o.M., rounded shell ends, a tilted motor shaft, a
pivot raised toward the legs); :func:`three_d_section` writes the Markdown. The pitch and yaw reported are the
largest before the first 180 deg of roll: the motions the tail causes, not the landing's (which amplifies any
asymmetry, see the 3D guide).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

WOOD_MEASURED = (274.0, 7.71)
"""Table II, wood: the measured righting time's mean and standard deviation (ms)."""
VARIATIONS: tuple[tuple[str, str, float, str], ...] = (
    ("tail mounted behind the C.o.M.", "tail.mount_x", -0.05, "-5 cm"),
    ("tail mounted behind the C.o.M.", "tail.mount_x", -0.09, "-9 cm"),
    ("rounded shell ends", "shell.end_radius", 0.02, "2 cm"),
    ("rounded shell ends", "shell.end_radius", 0.04, "4 cm"),
    ("motor shaft tilted toward the legs", "tail.shaft_tilt", math.radians(10.0), "10°"),
    ("motor shaft tilted toward the legs", "tail.shaft_tilt", math.radians(20.0), "20°"),
    ("pivot raised toward the legs", "tail.pivot_y", 0.005, "0.5 cm"),
)
"""(what, path, SI value, as shown): each 3D assumption varied alone from the neutral geometry."""
THREE_D_ONLY = frozenset({"tail.mount_x", "shell.end_radius", "tail.shaft_tilt"})
"""The varied paths the planar model does not read (no planar run for them)."""


@dataclass(frozen=True)
class ThreeDRow:
    """One run on wood (times ms, angles deg; ``planar`` the planar physical maneuver's t_r, where it has one)."""

    what: str
    value: str
    outcome: str
    righting_ms: float | None
    pitch_deg: float
    yaw_deg: float
    planar_outcome: str | None
    planar_ms: float | None


def _before_180(result: Any) -> tuple[float, float]:
    import numpy as np

    trajectory = result.trajectory
    end = result.righting_time if result.righting_time is not None else float(trajectory["time"][-1])
    keep = trajectory["time"] <= end
    return float(np.degrees(np.max(np.abs(trajectory["pitch"][keep])))), float(
        np.degrees(np.max(np.abs(trajectory["yaw"][keep])))
    )


def three_d_rows(robot: Any) -> list[ThreeDRow]:
    """The neutral run and every :data:`VARIATIONS` entry on wood, 3D beside planar."""
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions
    from tailright.profiles.load import load_surface
    from tailright.profiles.variants import with_parameters
    from tailright.threed.simulate import simulate_3d

    wood = load_surface("wood")
    rows = []
    for what, path, value, shown in (("neutral geometry", "", 0.0, "—"), *VARIATIONS):
        candidate, surface = with_parameters(robot, wood, {path: value} if path else {})
        three = simulate_3d(candidate, surface)
        planar_outcome = planar_ms = None
        if path not in THREE_D_ONLY:  # the planar model ignores the 3D keys: its run would be the neutral one
            planar = simulate_righting(candidate, surface, SimulationOptions(flight="physical", until="rest"))
            planar_outcome = planar.outcome
            planar_ms = None if planar.first_180_time is None else planar.first_180_time * 1e3
        pitch, yaw = _before_180(three)
        rows.append(
            ThreeDRow(
                what,
                shown,
                three.outcome + (f" ({three.reason})" if three.reason else ""),
                None if three.righting_time is None else three.righting_time * 1e3,
                pitch,
                yaw,
                planar_outcome,
                planar_ms,
            )
        )
    return rows


def three_d_section(rows: Sequence[ThreeDRow]) -> str:
    """The section's Markdown from :func:`three_d_rows`."""
    neutral = rows[0]
    lines = [
        "## Planar and 3D",
        "",
        "The paper's robot on wood in 3D on MuJoCo (`tailright simulate --model 3d`, the guide's *The robot in 3D*): "
        "the physical maneuver with the paper's torque law, the shell 10 cm long (assumed: the paper gives its "
        "cross-section only), the pitch and yaw inertias a uniform box's. First with neutral geometry — flat shell "
        "ends, the tail in the C.o.M.'s roll plane, no tilt: the planar robot extruded — then each 3D assumption "
        "alone. t_r is the first 180° of roll; pitch and yaw are their largest values before it (what the tail "
        f"causes). Table II's wood: {WOOD_MEASURED[0]:g} ± {WOOD_MEASURED[1]:g} ms.",
        "",
        "| geometry | value | 3D outcome | 3D t_r (ms) | Δ from neutral 3D (ms) | pitch | yaw | planar t_r (ms) |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        delta = (
            "—"
            if r is neutral or r.righting_ms is None or neutral.righting_ms is None
            else f"{r.righting_ms - neutral.righting_ms:+.1f}"
        )
        lines.append(
            f"| {r.what} | {r.value} | {r.outcome} | {'—' if r.righting_ms is None else f'{r.righting_ms:.1f}'} | "
            f"{delta} | {r.pitch_deg:.1f}° | {r.yaw_deg:.1f}° | "
            f"{'—' if r.planar_ms is None else f'{r.planar_ms:.1f}'} |"
        )
    changes = [
        abs(r.righting_ms - neutral.righting_ms)
        for r in rows[1:]
        if r.righting_ms is not None and neutral.righting_ms is not None
    ]
    largest = max(changes) if changes else math.nan
    gap = WOOD_MEASURED[0] - (neutral.righting_ms or math.nan)
    lines += [
        "",
        (
            f"**What it shows.** With neutral geometry the 3D t_r is {neutral.righting_ms:.1f} ms against the planar "
            f"{neutral.planar_ms:.1f} ms (the soft contacts' compliance; ten cases in the guide agree within 3 ms). "
            f"Varied alone, these assumptions move t_r by at most {largest:.1f} ms, against the {gap:.0f} ms "
            "between this model and the measured wood time: a tail off the C.o.M.'s roll plane pitches and yaws "
            "the body by tens of degrees and still hardly changes the time to roll over, as the paper's gap would "
            "need. The geometry that matters is the one that changes the roll itself (the pivot's height, already "
            "in the planar model). None of these is measured; they are stated assumptions, varied one at a time, "
            "not fitted."
        ),
    ]
    return "\n".join(lines)


__all__ = ["VARIATIONS", "ThreeDRow", "three_d_rows", "three_d_section"]
