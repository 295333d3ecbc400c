"""The moments and intervals of one maneuver, as its plots and animation mark them (no matplotlib here)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any


def mode_intervals(times: Sequence[float], labels: Sequence[str]) -> list[tuple[float, float, str]]:
    """Consecutive runs of equal labels as ``(start, end, label)``; each run ends where the next begins."""
    runs: list[tuple[float, float, str]] = []
    if len(times) == 0:
        return runs
    start = 0
    for k in range(1, len(labels) + 1):
        if k == len(labels) or labels[k] != labels[start]:
            end = times[k] if k < len(labels) else times[-1]
            runs.append((float(times[start]), float(end), str(labels[start])))
            start = k
    return runs


CONTACT_NAMES: dict[str, str] = {
    "body": "shell",
    "tail": "tail tip",
    "leg_minus": "leg −",
    "leg_plus": "leg +",
}
"""Readable names of the model's contacts (:data:`tailright.physics.layout.CONTACTS`)."""


@dataclass(frozen=True)
class ManeuverMark:
    """A moment of a maneuver worth marking on its plot or animation."""

    t_ms: float
    kind: str
    """``impact``, ``landing`` (the first impact of a leg), ``lock`` (the tail locks to the body),
    ``upright`` (the body first reaches 180 deg), ``decided`` (the outcome is decided), ``settled``."""
    label: str


def maneuver_marks(result: Mapping[str, Any] | None) -> list[ManeuverMark]:
    """The impacts, the tail lock, the landing, 180 deg, the decision and the rest of a maneuver, in time order.

    ``result`` is the JSON of ``tailright simulate --json`` (or the part of it a trajectory file
    records); keys it lacks (the paper's rule has no impacts, lock or decision) give no mark.
    """
    if not result:
        return []
    marks: list[ManeuverMark] = []
    landed = False
    for event in result.get("events") or ():
        # an impact is the switch into the "impact" label; its cause names the contact (leg_plus_touchdown)
        if event.get("after") != "impact":
            continue
        cause = str(event.get("cause", ""))
        contact = max((name for name in CONTACT_NAMES if cause.startswith(name + "_")), key=len, default=None)
        where = CONTACT_NAMES[contact] if contact is not None else cause.replace("_", " ")
        if contact is not None and contact.startswith("leg") and not landed:
            landed = True
            marks.append(ManeuverMark(float(event["t_ms"]), "landing", f"landing ({where})"))
        else:
            marks.append(ManeuverMark(float(event["t_ms"]), "impact", f"impact ({where})"))
    outcome = result.get("outcome")
    first = "first_180_ms" if result.get("first_180_ms") is not None else "righting_time_ms"
    for key, kind, label in (
        ("lock_time_ms", "lock", "tail locks"),
        (first, "upright", "180°"),
        ("decided_time_ms", "decided", f"decided: {str(outcome).replace('_', ' ')}" if outcome else "decided"),
        ("settle_time_ms", "settled", "at rest"),
    ):
        value = result.get(key)
        if value is not None and math.isfinite(float(value)):
            marks.append(ManeuverMark(float(value), kind, label))
    return sorted(marks, key=lambda m: m.t_ms)


_MARK_STYLE: dict[str, tuple[str, str]] = {
    "impact": ("0.45", "--"),
    "landing": ("tab:brown", "-"),
    "lock": ("tab:purple", "-."),
    "upright": ("tab:green", ":"),
    "decided": ("black", "-"),
    "settled": ("0.3", ":"),
}
