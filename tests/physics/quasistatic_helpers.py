"""Shared by the quasi-static tests: random robots and surfaces (hypothesis), a 2-D cross product."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from tailright.profiles.schema import Body, Motor, Robot, Shell, Surface, Tail
from tailright.profiles.validation import validate


@st.composite
def robots_and_surfaces(draw, *, pivots: bool = False, max_slope_deg: float = 0.0) -> tuple[Robot, Surface, float]:
    """A random valid robot and surface, and a number in [0, 1] (where along the sweep to look).

    Level ground with the paper's pivot by default; ``pivots`` draws pivot offsets of up to 1 cm (or
    none), ``max_slope_deg`` slopes in ``[-max, max]`` deg.
    """
    major = draw(st.floats(0.03, 0.08))
    minor = major * draw(st.floats(0.3, 1.0))
    offset = draw(st.floats(0.0, 0.02))
    pivot_x = draw(st.sampled_from([0.0, draw(st.floats(-0.01, 0.01))])) if pivots else 0.0
    pivot_y = draw(st.sampled_from([0.0, draw(st.floats(-0.01, 0.01))])) if pivots else 0.0
    length = draw(st.floats(minor + offset + max(pivot_y, 0.0) + 0.005, 0.2))
    robot = Robot(
        name="random",
        body=Body(mass=draw(st.floats(0.02, 0.3)), inertia=draw(st.floats(1e-5, 1e-3)), width=0.07, height=0.04),
        shell=Shell(major_radius=major, minor_radius=minor, offset=offset),
        tail=Tail(
            mass=draw(st.floats(1e-4, 0.02)),
            inertia=draw(st.floats(1e-7, 1e-4)),
            length=length,
            com_distance=length * draw(st.floats(0.0, 1.0)),
            pivot_x=pivot_x,
            pivot_y=pivot_y,
        ),
        motor=Motor(name="m", stall_torque=0.03, no_load_speed=77.0, voltage=3.7),
    )
    slope = math.radians(draw(st.floats(-max_slope_deg, max_slope_deg))) if max_slope_deg else 0.0
    surface = Surface(name="s", mu_body=draw(st.floats(0.0, 1.5)), mu_tail=draw(st.floats(0.0, 1.5)), slope=slope)
    validate(robot, surface)
    return robot, surface, draw(st.floats(0.0, 1.0))


def cross(a: np.ndarray, b: np.ndarray) -> float:
    """The E3 component of the 2-D cross product ``a x b``."""
    return float(a[0] * b[1] - a[1] * b[0])
