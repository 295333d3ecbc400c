"""The paper's evaluation conditions: Table II's surfaces and the initial slip it used on four of them."""

from __future__ import annotations

PAPER_SURFACES: tuple[str, ...] = (
    "wood",
    "polystyrene",
    "tile",
    "low-pile-carpet",
    "high-pile-carpet",
    "fixed-rocks",
    "loose-rocks",
)
"""The seven Table II surfaces (``configs/surfaces/paper.yaml``), in the table's order."""

PAPER_INITIAL_SLIP: dict[str, float] = {
    "low-pile-carpet": 0.125,
    "high-pile-carpet": 0.125,
    "fixed-rocks": 0.125,
    "loose-rocks": 0.125,
}
"""Initial horizontal body velocity (m/s) of Table II's starred simulations.

The paper started these four from 12.5 cm/s because its simulation could not resolve the
sticking tail from rest; tailright's solver rights them from rest too, so the design tools
start from rest unless asked for the paper's slip (``--paper-slip``).
"""


def paper_initial_slip(surface_name: str) -> float:
    """The paper's initial slip for ``surface_name`` (m/s): 0.125 on the starred surfaces, else 0."""
    return PAPER_INITIAL_SLIP.get(surface_name, 0.0)


__all__ = ["PAPER_INITIAL_SLIP", "PAPER_SURFACES", "paper_initial_slip"]
