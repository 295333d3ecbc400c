"""Profiles -> an MJCF model of the robot on its ground (a string; ``tailright export mjcf`` writes it).

What is in it (frames: :mod:`tailright.threed.geometry`):

* a free body with the body's mass at its C.o.M. and the inertia ``diag(inertia_xx, inertia_yy, J_b)`` (J_b the
  planar roll inertia, Table I), the shell as thin convex slices (:func:`~tailright.threed.geometry.shell_slices`:
  the half-elliptic cross-section in 128 segments at each end, and along rounded ends; why slices: there),
  friction μ_b;
* four leg-tip spheres, the planar model's two leg points (±leg_span/2, leg_height) as a front and a rear pair
  ``leg_base`` apart, friction μ_t;
* the tail on a hinge at the pivot ``(pivot_x, pivot_y, mount_x)``, its axis the roll axis tilted by
  ``shaft_tilt`` toward the legs, its mass at ``com_distance`` along it with the inertia J_t about the hinge's
  direction, a tip sphere at ``length`` with friction μ_t, started touching the ground (eq. 6 with the tilt);
* the motor as a ``general`` actuator that is eq. (19) itself: with control -1 the force is
  ``-τ_s - (τ_s/ω_nl) ω`` (gain τ_s, affine bias ``-τ_s/ω_nl`` on the hinge's rate ω), clamped at ``-τ_s`` for
  ``ω >= 0`` by its force range;
* the tail lock of the physical maneuver as a joint equality, inactive until the swing angle is reached
  (:mod:`tailright.threed.simulate` switches it on and the motor off);
* the ground: a plane through the origin with the robot's gravity tilted by the slope (the planar model's
  ground frame), friction 0 so that each robot geom's own coefficient applies (MuJoCo takes the larger); on
  rough ground a height field of the planar core's own profile (:func:`terrain_heights`), constant along the
  long axis, which the shell meets too.

Contact settings (:class:`ContactSettings`) approach rigid Coulomb contact; the guide gives their measured
effect.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from tailright.errors import TailrightInputError
from tailright.profiles.schema import Robot, Surface
from tailright.threed.geometry import Geometry3D, geometry_of, shell_slices

TERRAIN_HALF_WIDTH = 0.3
"""The rough ground's height field spans x in [-0.3, 0.3] m (the robot rights within a few cm of its start)."""
TERRAIN_SPACING = 1e-3
"""Its sampling along x (m): a tenth of the shipped rough surfaces' shortest correlation length (1 cm); MuJoCo
interpolates linearly between samples (a shell meeting the field costs a convex collision per cell under it)."""
TERRAIN_BASE = 0.01
"""Its depth below the lowest sample (m)."""
TIP_RADIUS = 2e-5
"""Radius of the leg-tip and tail-tip spheres (m): point contacts, 20 µm (the tail tip starts that deep in the
ground)."""


@dataclass(frozen=True)
class ContactSettings:
    """MuJoCo's solver and contact settings, chosen to approach the planar core's rigid contacts.

    ``timestep`` 20 µs with ``time_constant`` 0.1 ms (5 steps: MuJoCo's soft constraints need at least two) and
    critical damping: a contact's penetration settles within a tenth of a millisecond, against a maneuver of
    200 ms; ``cone="elliptic"`` (the exact Coulomb cone, not its pyramid), ``impratio`` 100 (friction that does
    not creep while the normal force holds), the ``Newton`` solver and ``noslip_iterations`` (removing the soft
    model's residual slip), ``solimp`` near 1 (full impedance at once: no penetration-dependent softness)."""

    timestep: float = 2e-5
    time_constant: float = 1e-4
    damping_ratio: float = 1.0
    impratio: float = 1.0
    noslip_iterations: int = 20
    solimp: tuple[float, float, float] = (0.99, 0.999, 1e-4)


def _quat_x_then_z(tilt: float, angle: float) -> tuple[float, float, float, float]:
    """The quaternion of ``Rx(-tilt) Rz(angle)`` (w, x, y, z)."""
    cx, sx = math.cos(-tilt / 2), math.sin(-tilt / 2)
    cz, sz = math.cos(angle / 2), math.sin(angle / 2)
    return (cx * cz, sx * cz, -sx * sz, cx * sz)


def initial_tail_angle(robot: Robot, geometry: Geometry3D) -> float:
    """The tail's initial angle about its hinge with its tip on the ground (eq. 6 with the pivot and the tilt):
    ``sin θ_t0 = -(r_h + h_c + pivot_y) / (l_t cos tilt)``."""
    reach = robot.shell.minor_radius + robot.shell.offset + robot.tail.pivot_y
    ratio = -reach / (robot.tail.length * math.cos(geometry.shaft_tilt))
    if not -1.0 <= ratio <= 1.0:
        raise TailrightInputError(
            f"the tail ({robot.tail.length * 100:g} cm) cannot reach the ground from the inverted pose with its shaft "
            f"tilted {math.degrees(geometry.shaft_tilt):g} deg",
            source="tail.shaft_tilt",
        )
    return math.asin(ratio)


def check_supported(robot: Robot, surface: Surface) -> None:
    """What the 3D model does not have yet: a one-line input error."""
    if robot.controller is not None or robot.battery is not None:
        raise TailrightInputError(
            "the 3D model drives the tail with the paper's torque-speed law (eq. 19) only: drop --controller and "
            "--battery, or use the planar model",
            source="--model 3d",
        )


def terrain_heights(robot: Robot, surface: Surface) -> Any:
    """The rough ground's profile ``h(x)`` (m) at :data:`TERRAIN_SPACING` over ±:data:`TERRAIN_HALF_WIDTH`: the
    planar core's own profile (:func:`tailright.physics.kernels.terrain.terrain_profile`, the same seed, the same
    ground), constant along the long axis."""
    import numpy as np

    from tailright.physics.kernels.terrain import terrain_profile
    from tailright.physics.layout import Parameters, parameter_vector

    prm = parameter_vector(Parameters.from_profiles(robot, surface))
    count = round(2 * TERRAIN_HALF_WIDTH / TERRAIN_SPACING) + 1
    return np.array(
        [terrain_profile(prm, float(x))[0] for x in np.linspace(-TERRAIN_HALF_WIDTH, TERRAIN_HALF_WIDTH, count)]
    )


def _ground(robot: Robot, surface: Surface) -> tuple[str, str]:
    """(asset, geom) of the ground: a plane, or on rough ground a height field of :func:`terrain_heights`."""
    colour = 'rgba="0.8 0.75 0.65 1"'
    rotation = f'euler="{_f(-math.pi / 2)} 0 0"'
    if surface.roughness <= 0:
        plane = (
            f'<geom name="ground" type="plane" size="1 1 0.05" {rotation} friction="0 0 0" contype="0" '
            f'conaffinity="1" {colour}/>'
        )
        return "", plane
    heights = terrain_heights(robot, surface)
    low, high = float(heights.min()), float(heights.max())
    span = max(high - low, 1e-9)
    row = " ".join(_f((h - low) / span) for h in heights)
    # the field's local x is the world's x; two identical rows: the profile is constant along the long axis
    asset = (
        f'    <hfield name="terrain" nrow="2" ncol="{len(heights)}" '
        f'size="{_f(TERRAIN_HALF_WIDTH)} 1 {_f(span)} {_f(TERRAIN_BASE)}" elevation="{row} {row}"/>'
    )
    geom = (
        f'<geom name="ground" type="hfield" hfield="terrain" pos="0 {_f(low)} 0" {rotation} friction="0 0 0" '
        f'contype="0" conaffinity="1" {colour}/>'
    )
    return asset, geom


def _f(value: float) -> str:
    return f"{value:.17g}"


def mjcf_model(robot: Robot, surface: Surface, settings: ContactSettings | None = None) -> str:
    """The MJCF document of ``robot`` inverted on ``surface`` (see the module docstring)."""
    check_supported(robot, surface)
    settings = settings or ContactSettings()
    geometry = geometry_of(robot)
    body, shell, tail, motor = robot.body, robot.shell, robot.tail, robot.motor
    terrain_asset, ground = _ground(robot, surface)
    slices = shell_slices(robot, geometry)
    meshes = "\n".join(
        f'    <mesh name="shell_{k}" vertex="{" ".join(" ".join(_f(c) for c in point) for point in points)}"/>'
        for k, points in enumerate(slices)
    )
    shell_geoms = "\n".join(
        f'      <geom name="shell_{k}" type="mesh" mesh="shell_{k}" friction="{_f(surface.mu_body)} 0 0" '
        'rgba="0.6 0.7 0.9 0.6"/>'
        for k in range(len(slices))
    )
    g = 9.81
    gravity = (g * math.sin(surface.slope), -g * math.cos(surface.slope), 0.0)
    theta0 = initial_tail_angle(robot, geometry)
    quat = " ".join(_f(c) for c in _quat_x_then_z(geometry.shaft_tilt, theta0))
    solref = f"{_f(settings.time_constant)} {_f(settings.damping_ratio)}"
    solimp = " ".join(_f(c) for c in settings.solimp)
    span, height = body.leg_tip_span, body.leg_tip_height
    legs = "\n".join(
        f'      <geom name="leg_{side}_{end}" type="sphere" size="{TIP_RADIUS}" '
        f'pos="{_f(sx * span / 2)} {_f(height)} {_f(sz * geometry.leg_base / 2)}" '
        f'friction="{_f(surface.mu_tail)} 0 0"/>'
        for side, sx in (("minus", -1.0), ("plus", 1.0))
        for end, sz in (("rear", -1.0), ("front", 1.0))
    )
    k = motor.stall_torque / motor.no_load_speed
    tail_inertia = tail.inertia
    return f"""<mujoco model="{robot.name or "robot"} on {surface.name or "ground"}">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{_f(settings.timestep)}" gravity="{" ".join(_f(c) for c in gravity)}" cone="elliptic"
          impratio="{_f(settings.impratio)}" solver="Newton" noslip_iterations="{settings.noslip_iterations}"
          integrator="implicitfast">
    <flag energy="enable"/>
  </option>
  <default>
    <geom condim="3" solref="{solref}" solimp="{solimp}" contype="1" conaffinity="0" mass="0"/>
  </default>
  <asset>
{meshes}
{terrain_asset}
  </asset>
  <worldbody>
    <light pos="0 1 0.5" dir="0 -1 -0.5"/>
    {ground}
    <body name="body" pos="0 {_f(shell.minor_radius + shell.offset)} 0">
      <freejoint name="root"/>
      <inertial pos="0 0 0" mass="{_f(body.mass)}"
                diaginertia="{_f(geometry.inertia_xx)} {_f(geometry.inertia_yy)} {_f(body.inertia)}"/>
{shell_geoms}
{legs}
      <body name="tail" pos="{_f(tail.pivot_x)} {_f(tail.pivot_y)} {_f(geometry.mount_x)}" quat="{quat}">
        <joint name="tail" type="hinge" axis="0 0 1"/>
        <inertial pos="{_f(tail.com_distance)} 0 0" mass="{_f(tail.mass)}"
                  diaginertia="1e-12 {_f(tail_inertia)} {_f(tail_inertia)}"/>
        <geom name="tail_rod" type="capsule" fromto="0 0 0 {_f(tail.length)} 0 0" size="0.001" contype="0"
              rgba="0.2 0.2 0.2 1"/>
        <geom name="tail_tip" type="sphere" size="{TIP_RADIUS}" pos="{_f(tail.length)} 0 0"
              friction="{_f(surface.mu_tail)} 0 0"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <general name="motor" joint="tail" gainprm="{_f(motor.stall_torque)}" biastype="affine" biasprm="0 0 {_f(-k)}"
             ctrlrange="-1 0" forcerange="{_f(-motor.stall_torque)} 1e6"/>
  </actuator>
  <equality>
    <joint name="lock" joint1="tail" polycoef="0 1 0 0 0" active="false" solref="{solref}" solimp="{solimp}"/>
  </equality>
</mujoco>
"""


__all__ = ["TIP_RADIUS", "ContactSettings", "check_supported", "initial_tail_angle", "mjcf_model"]
