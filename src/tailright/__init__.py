"""tailright: size and evaluate a ground-contact tail for self-righting legged robots.

Implements the models of Casarez & Fearing, "Dynamic Terrestrial Self-Righting
with a Minimal Tail", IROS 2017 (the README's "Citing" gives the reference).

The public API is importable from here; the heavier parts (numpy, scipy, numba,
pint) load on first use, so ``import tailright`` stays light::

    from tailright import load_robot, load_surface, simulate_righting
    result = simulate_righting(load_robot("velociroach"), load_surface("wood"))
"""

from __future__ import annotations

import importlib
from typing import Any

__version__ = "0.1.0"

from tailright.profiles.schema import Body, Motor, Robot, Shell, Surface, Tail

_LAZY = {
    "simulate_righting": "tailright.physics.api",
    "SimulationOptions": "tailright.physics.options",
    "RightingResult": "tailright.physics.results",
    "quasi_static_torque": "tailright.physics.quasistatic",
    "aerial_righting": "tailright.physics.aerial",
    "load_robot": "tailright.profiles.load",
    "load_surface": "tailright.profiles.load",
    "load_motor": "tailright.profiles.load",
    "apply_overrides": "tailright.profiles.overrides",
    "size_motors": "tailright.design.motor_size",
    "TailrightInputError": "tailright.errors",
}


def __getattr__(name: str) -> Any:
    """Load the public functions lazily (PEP 562)."""
    if name in _LAZY:
        return getattr(importlib.import_module(_LAZY[name]), name)
    raise AttributeError(f"module 'tailright' has no attribute {name!r}")


__all__ = ["Body", "Motor", "Robot", "Shell", "Surface", "Tail", "__version__", *_LAZY]
