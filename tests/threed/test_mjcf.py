"""The MJCF model built from the profiles: it loads in MuJoCo, holds the profiles' numbers, and its motor is
eq. (19)."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from tailright.errors import TailrightInputError
from tailright.profiles.load import load_controller, load_robot, load_surface
from tailright.profiles.variants import with_component, with_parameters
from tailright.threed.geometry import DEFAULT_SHELL_LENGTH, geometry_of, shell_slices
from tailright.threed.mjcf import initial_tail_angle, mjcf_model


def _model(**values: float) -> tuple[object, object, object]:
    robot, surface = with_parameters(load_robot("velociroach"), load_surface("wood"), dict(values))
    return robot, surface, mujoco.MjModel.from_xml_string(mjcf_model(robot, surface))


def test_the_model_carries_the_profiles_masses_and_roll_inertia() -> None:
    robot, _, model = _model()
    body, tail = model.body("body"), model.body("tail")
    assert body.mass[0] == pytest.approx(robot.body.mass)
    assert tail.mass[0] == pytest.approx(robot.tail.mass)
    assert body.inertia[2] == pytest.approx(robot.body.inertia)  # roll, about the long axis z
    assert tail.inertia[2] == pytest.approx(robot.tail.inertia)


def test_the_shell_slices_lie_on_the_planar_half_ellipse() -> None:
    robot = load_robot("velociroach")
    a, b, hc = robot.shell.major_radius, robot.shell.minor_radius, robot.shell.offset
    slices = shell_slices(robot, geometry_of(robot))
    assert len(slices) == 2  # flat ends: the two end sections
    for points in slices:
        x, y = points[:, 0], points[:, 1]
        assert np.allclose((x / a) ** 2 + ((y + hc) / b) ** 2, 1.0, atol=1e-9)
        assert y.max() <= -hc + 1e-12
    zs = sorted(float(points[:, 2].mean()) for points in slices)
    assert zs[0] == pytest.approx(-DEFAULT_SHELL_LENGTH / 2, abs=1e-4) and zs[1] == pytest.approx(-zs[0])


def test_rounded_ends_shrink_the_section_to_the_end_radius() -> None:
    robot, _ = with_parameters(load_robot("velociroach"), load_surface("wood"), {"shell.end_radius": 0.02})
    slices = shell_slices(robot, geometry_of(robot))
    widths = {round(float(p[:, 2].mean()), 4): float(np.ptp(p[:, 0])) for p in slices}
    assert max(widths) == pytest.approx(0.05, abs=2e-4) and widths[max(widths)] < 1e-3  # a point at the very end
    assert widths[0.03] == pytest.approx(2 * robot.shell.major_radius)  # full section where the cap starts


def test_the_tail_tip_starts_on_the_ground_and_the_shell_under_the_centre() -> None:
    robot, _, model = _model(**{"tail.pivot_y": 0.005})
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    tip = data.geom_xpos[model.geom("tail_tip").id]
    assert tip[1] == pytest.approx(0.0, abs=1e-9)  # eq. (6): the tip at ground level
    assert initial_tail_angle(robot, geometry_of(robot)) == pytest.approx(
        -math.asin((robot.shell.minor_radius + robot.shell.offset + 0.005) / robot.tail.length)
    )


@pytest.mark.parametrize("rate", [-60.0, -30.0, -5.0, 0.0, 4.0])
def test_the_actuator_is_the_torque_speed_law(rate: float) -> None:
    """MuJoCo's actuator force at a hinge rate ω equals eq. (19), -τ_s (1 + ω/ω_nl) for ω < 0, -τ_s for ω >= 0."""
    robot, _, model = _model()
    data = mujoco.MjData(model)
    data.ctrl[0] = -1.0
    data.qvel[model.joint("tail").dofadr[0]] = rate
    mujoco.mj_forward(model, data)
    stall, free = robot.motor.stall_torque, robot.motor.no_load_speed
    expected = -stall * (1.0 + rate / free) if rate < 0 else -stall
    assert data.actuator_force[0] == pytest.approx(expected, rel=1e-9)


def test_what_the_3d_model_does_not_have_is_an_input_error() -> None:
    swing = with_component(load_robot("velociroach"), "controller", load_controller("swing"))
    with pytest.raises(TailrightInputError, match="torque-speed law"):
        mjcf_model(swing, load_surface("wood"))


def test_the_height_field_is_the_planar_profile() -> None:
    """On rough ground MuJoCo's height field is the planar core's profile h(x) (a ray cast down onto it),
    to MuJoCo's linear interpolation between samples 1 mm apart."""
    from tailright.threed.mjcf import TERRAIN_HALF_WIDTH, terrain_heights

    robot, rocks = load_robot("velociroach"), load_surface("fixed-rocks")
    model = mujoco.MjModel.from_xml_string(mjcf_model(robot, rocks))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    heights = terrain_heights(robot, rocks)
    grid = np.linspace(-TERRAIN_HALF_WIDTH, TERRAIN_HALF_WIDTH, len(heights))
    ground = model.geom("ground").id
    for x in (-0.2, -0.05, 0.0137, 0.05, 0.2):
        hit = np.array([-1], dtype=np.int32)
        distance = mujoco.mj_ray(model, data, np.array([x, 0.5, 0.3]), np.array([0.0, -1.0, 0.0]), None, 1, -1, hit)
        assert hit[0] == ground
        assert 0.5 - distance == pytest.approx(float(np.interp(x, grid, heights)), abs=1e-7)
    assert heights.std() == pytest.approx(rocks.roughness, rel=0.5)  # an RMS of the assumed 0.4 cm
