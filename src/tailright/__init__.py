"""tailright: size and evaluate a ground-contact tail for self-righting legged robots.

Implements the models of Casarez & Fearing, "Dynamic Terrestrial Self-Righting
with a Minimal Tail" (see ``shared/paper``).
"""

from __future__ import annotations

__version__ = "0.1.0"

from tailright.profiles.schema import Body, Motor, Robot, Shell, Surface, Tail

__all__ = ["Body", "Motor", "Robot", "Shell", "Surface", "Tail", "__version__"]
