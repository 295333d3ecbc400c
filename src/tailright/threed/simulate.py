"""Run the MJCF model of a robot in MuJoCo and read the outcome off the body's roll.

On rough ground (``surface.roughness > 0``) the ground is a height field of the planar core's own profile (the
same seed, the same ground; here the shell meets it too, where the planar core keeps the shell on the mean
plane), and the robot is first let fall onto it and settle with the motor off (:func:`_settle`); the clock
starts with the swing.

The run (:func:`simulate_3d`): the tail swings under eq. (19) until it has turned ``swing_angle`` relative to
the body, then it locks (the joint equality switched on, the motor off: the physical maneuver's lock); the
model is stepped in chunks that end exactly at the step where the lock is due, and the state is read after
each chunk (every :data:`RECORD_EVERY` s at most). It runs until the robot is at rest (every speed below
:data:`REST_SPEED` for :data:`REST_TIME`, the tail locked), until a robot on its back is proved to stay there,
or ``max_time``.

**The proof for a robot on its back** (level ground): after the lock nothing does work on the robot but gravity
and the contacts, which only dissipate, so its energy E = kinetic + potential never rises. Any motion from the
shell-down basin (cos roll > 0) to the legs-down one passes a roll of ±90° about the basin, and there the
potential energy is at least that of the locked robot resting on the ground at that roll (the C.o.M.'s height
above the lowest of its shell, leg and tail-tip points; exact for a pure roll, which is the neutral geometry's
only motion). While E stays below the lower of those two barriers (by :data:`ENERGY_MARGIN`, what the soft
contacts may hold and give back) the robot cannot right: the verdict is
``not_righted`` at that time. (A rolling polygon of the convex shell loses energy only at its vertices, so
rocking on the back decays too slowly to wait for; the planar core proves the same with its own
certificate.) On a slope the potential also depends on where the robot is, and no proof is attempted: it
runs to rest or ``max_time``.

The roll angle is the body's height axis about the long axis: ``atan2(-R[0,1], R[1,1])``, unwrapped (for a
rotation about the roll axis alone it is the planar body angle θ_b). The outcome, as the planar physical
maneuver names it, from the state at rest: ``righted`` when the legs are down (cos roll < 0); else
``not_righted`` with ``over_rotated`` (it came to rest after a roll past 270 deg) or ``fell_back``; ``timeout``
when it is still moving at ``max_time``. The 3D model decides at rest only (no early proof: the planar
core's barrier arguments are planar), so ``decided_time_ms`` is the time it came to rest.
``righting_time_ms`` is the first time the roll reaches 180 deg (linear interpolation between records), the
planar model's t_r. The 3D extras: ``max_pitch_deg`` (the long axis's largest angle from the ground plane),
``max_yaw_deg`` (its largest turn about the ground's normal) and ``lateral_travel_mm`` (the C.o.M.'s largest
move along the initial long axis, out of the roll plane).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from tailright.profiles.schema import Robot, Surface
from tailright.threed.mjcf import ContactSettings, mjcf_model

RECORD_EVERY = 2e-4
"""The longest chunk of steps between two reads of the state (s)."""
REST_SPEED = 1e-3
"""At rest: every generalised speed below this (rad/s, m/s) ..."""
REST_TIME = 0.05
"""... for this long (s)."""
ENERGY_MARGIN = 1e-5
"""The proof for a robot on its back asks its energy to be this far below the barrier (J): MuJoCo's soft
contacts store elastic energy in their penetration (about the normal force times a micrometre, 1e-6 J here)
and may give it back; 1e-5 J is a thousandth of what lifting the robot by a centimetre costs."""


@dataclass(frozen=True)
class Result3D:
    """One 3D maneuver (times s; angles rad; the trajectory sampled every :data:`RECORD_EVERY`)."""

    outcome: str
    reason: str | None
    righting_time: float | None
    decided_time: float | None
    settle_time: float | None
    max_pitch: float
    max_yaw: float
    lateral_travel: float
    final_roll: float
    simulated_time: float
    steps: int
    lock_time: float | None
    trajectory: dict[str, Any] = field(default_factory=dict, repr=False)
    """``time`` (s), ``roll``, ``pitch``, ``yaw``, ``tail`` (the tail's hinge angle from its start, rad),
    ``x``, ``y``, ``z`` (the body's C.o.M., m), ``qw``, ``qx``, ``qy``, ``qz`` (the body's orientation), as arrays."""

    @property
    def righted(self) -> bool:
        return self.outcome == "righted"

    def to_pandas(self) -> Any:
        """The trajectory as a DataFrame with units in the column names (``simulate --model 3d --out``):
        ``t_ms``, the body's C.o.M. ``x_cm``, ``y_cm`` (up), ``z_cm`` (the long axis), ``body_angle_deg`` (the
        roll, the planar θ_b), ``pitch_deg``, ``yaw_deg``, ``tail_hinge_deg`` (from its start), and the body's
        orientation quaternion ``qw, qx, qy, qz`` (world frame: x along the ground, y up, z the long axis)."""
        import numpy as np
        import pandas as pd

        t = self.trajectory
        return pd.DataFrame(
            {
                "t_ms": t["time"] * 1e3,
                "x_cm": t["x"] * 100,
                "y_cm": t["y"] * 100,
                "z_cm": t["z"] * 100,
                "body_angle_deg": np.degrees(t["roll"]),
                "pitch_deg": np.degrees(t["pitch"]),
                "yaw_deg": np.degrees(t["yaw"]),
                "tail_hinge_deg": np.degrees(t["tail"]),
                "qw": t["qw"],
                "qx": t["qx"],
                "qy": t["qy"],
                "qz": t["qz"],
            }
        )

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``simulate --model 3d --json`` (and a 3D sweep's row)."""

        def ms(value: float | None) -> float | None:
            return None if value is None else value * 1e3

        return {
            "model": "3d",
            "righted": self.righted,
            "outcome": self.outcome,
            "reason": self.reason,
            "righting_time_ms": ms(self.righting_time) if self.righted else None,
            "first_180_ms": ms(self.righting_time),
            "decided_time_ms": ms(self.decided_time),
            "settle_time_ms": ms(self.settle_time) if self.righted else None,
            "lock_time_ms": ms(self.lock_time),
            "max_pitch_deg": math.degrees(self.max_pitch),
            "max_yaw_deg": math.degrees(self.max_yaw),
            "lateral_travel_mm": self.lateral_travel * 1e3,
            "final_body_angle_deg": math.degrees(self.final_roll),
            "simulated_time_ms": self.simulated_time * 1e3,
            "steps": self.steps,
        }


def _mujoco() -> Any:
    try:
        import mujoco
    except ImportError:
        from tailright.errors import TailrightInputError

        raise TailrightInputError(
            "the 3D model needs MuJoCo: pip install 'tailright[3d]' (make installs it)", source="--model 3d"
        ) from None
    return mujoco


def simulate_3d(
    robot: Robot,
    surface: Surface,
    *,
    swing_angle: float = math.pi,
    max_time: float = 3.0,
    settings: ContactSettings | None = None,
) -> Result3D:
    """One righting maneuver of ``robot`` on ``surface`` in MuJoCo (see the module docstring)."""
    import numpy as np

    mujoco = _mujoco()
    settings = settings or ContactSettings()
    model = mujoco.MjModel.from_xml_string(mjcf_model(robot, surface, settings))
    data = mujoco.MjData(model)
    if surface.roughness > 0:
        _settle(mujoco, model, data, robot, surface)
    data.ctrl[0] = -1.0
    mujoco.mj_forward(model, data)
    body = model.body("body").id
    joint = model.joint("tail")
    q_index, v_index = int(joint.qposadr[0]), int(joint.dofadr[0])
    dt = float(model.opt.timestep)
    chunk = max(1, round(RECORD_EVERY / dt))
    start = data.xipos[body].copy()
    long_axis = data.xmat[body].reshape(3, 3)[:, 2].copy()
    locked = False
    lock_time = None
    previous = 0.0
    roll = 0.0
    records: dict[str, list[float]] = {
        k: [] for k in ("time", "roll", "pitch", "yaw", "tail", "x", "y", "z", "qw", "qx", "qy", "qz")
    }
    still = 0.0
    steps = 0
    barrier: Callable[[float], float] | None = None
    thresholds: dict[int, float] = {}  # basin (whole turns) -> the lower barrier less the margin, computed once
    decided: float | None = None
    level = surface.slope == 0.0
    limit = math.ceil(max_time / dt)
    while steps < limit:
        n = min(chunk, limit - steps)
        if not locked:
            q, w = float(data.qpos[q_index]), float(data.qvel[v_index])
            remaining = -swing_angle - q  # the hinge turns negative (clockwise relative to the body)
            if remaining >= 0.0:
                locked = True
            elif w < 0.0:
                n = max(1, min(n, int(remaining / (w * dt))))
        if locked and lock_time is None:
            lock_time = float(data.time)
            data.ctrl[0] = 0.0
            model.actuator_biasprm[0, :] = 0.0
            model.eq_data[0, 0] = float(data.qpos[q_index])
            model.eq_data[0, 1] = 0.0
            data.eq_active[0] = 1
            if level:
                barrier = _barrier(model, data, robot, body)
        mujoco.mj_step(model, data, nstep=n)
        steps += n
        rotation = data.xmat[body].reshape(3, 3)
        angle = math.atan2(-rotation[0, 1], rotation[1, 1])
        roll += (angle - previous + math.pi) % (2.0 * math.pi) - math.pi
        previous = angle
        axis = rotation[:, 2]
        records["time"].append(float(data.time))
        records["roll"].append(roll)
        records["pitch"].append(math.asin(max(-1.0, min(1.0, float(axis[1])))))
        records["yaw"].append(math.atan2(float(axis[0]), float(axis[2])))
        records["tail"].append(float(data.qpos[q_index]))
        position = data.xipos[body]
        records["x"].append(float(position[0]))
        records["y"].append(float(position[1]))
        records["z"].append(float(position[2]))
        quaternion = data.xquat[body]
        for key, component in zip(("qw", "qx", "qy", "qz"), quaternion, strict=True):
            records[key].append(float(component))
        if barrier is not None and math.cos(roll) > 0.0:
            turns = round(roll / (2.0 * math.pi))
            if turns not in thresholds:
                basin = 2.0 * math.pi * turns
                thresholds[turns] = min(barrier(basin + 0.5 * math.pi), barrier(basin - 0.5 * math.pi)) - ENERGY_MARGIN
            if float(data.energy[0] + data.energy[1]) < thresholds[turns]:
                decided = float(data.time)
                break
        if locked and float(np.abs(data.qvel).max()) < REST_SPEED:
            still += n * dt
            if still >= REST_TIME:
                break
        else:
            still = 0.0
    arrays = {k: np.asarray(v) for k, v in records.items()}
    time, rolls = arrays["time"], arrays["roll"]
    righting = None
    above = np.nonzero(rolls >= math.pi)[0]
    if len(above):
        k = int(above[0])
        t0, r0 = (0.0, 0.0) if k == 0 else (time[k - 1], rolls[k - 1])
        righting = float(t0 + (math.pi - r0) * (time[k] - t0) / (rolls[k] - r0))
    at_rest = still >= REST_TIME
    final = float(rolls[-1]) if len(rolls) else 0.0
    outcome, reason, settle = _verdict(final, at_rest, decided, float(data.time - still) if at_rest else None)
    lateral = float(np.max(np.abs((np.column_stack([arrays["x"], arrays["y"], arrays["z"]]) - start) @ long_axis)))
    return Result3D(
        outcome,
        reason,
        righting,
        decided if decided is not None else settle,
        settle,
        float(np.max(np.abs(arrays["pitch"]))) if len(time) else 0.0,
        float(np.max(np.abs(arrays["yaw"]))) if len(time) else 0.0,
        lateral,
        final,
        float(data.time),
        steps,
        lock_time,
        arrays,
    )


SETTLE_TIME = 0.5
"""On rough ground, the longest the robot is let settle (motor off) before the swing starts (s)."""


def _settle(mujoco: Any, model: Any, data: Any, robot: Robot, surface: Surface) -> None:
    """On rough ground: lift the inverted robot clear of the profile under it, let it fall and come to rest
    with the motor off (the tail free), then restart the clock: the swing starts from rest on the rocks, as
    the planar core's start does on its profile."""
    import numpy as np

    from tailright.threed.mjcf import TERRAIN_HALF_WIDTH, terrain_heights

    heights = terrain_heights(robot, surface)
    x = np.linspace(-TERRAIN_HALF_WIDTH, TERRAIN_HALF_WIDTH, len(heights))
    reach = robot.shell.major_radius + robot.tail.length
    data.qpos[1] += float(np.max(heights[np.abs(x) <= reach])) + 1e-3
    data.ctrl[0] = 0.0
    still = 0.0
    dt = float(model.opt.timestep)
    while data.time < SETTLE_TIME:
        mujoco.mj_step(model, data, nstep=10)
        still = still + 10 * dt if float(np.abs(data.qvel).max()) < REST_SPEED else 0.0
        if still >= 0.02:
            break
    data.time = 0.0
    data.qvel[:] = 0.0


def _verdict(
    final: float, at_rest: bool, decided: float | None, rest_from: float | None
) -> tuple[str, str | None, float | None]:
    """(outcome, reason, settle time) from the final roll (see the module docstring)."""
    if decided is not None:
        return "not_righted", ("over_rotated" if final > math.pi else "fell_back"), None
    if not at_rest:
        return "timeout", "timeout", None
    if math.cos(final) < 0.0:
        return "righted", None, rest_from
    return "not_righted", ("over_rotated" if final > 1.5 * math.pi else "fell_back"), rest_from


def _barrier(model: Any, data: Any, robot: Robot, body: int) -> Any:
    """The locked robot's potential energy resting on level ground at a roll (a function of the roll, J)."""
    import numpy as np

    from tailright.threed.geometry import geometry_of, shell_vertices
    from tailright.threed.mjcf import TIP_RADIUS

    origin = data.xpos[body].copy()
    rotation = data.xmat[body].reshape(3, 3).copy()
    points = [shell_vertices(robot, geometry_of(robot))]
    spheres = []
    for name in ("leg_minus_rear", "leg_minus_front", "leg_plus_rear", "leg_plus_front", "tail_tip"):
        spheres.append(rotation.T @ (data.geom_xpos[model.geom(name).id] - origin))
    mass = float(model.body_subtreemass[body])
    centre = rotation.T @ (data.subtree_com[body] - origin)
    points_all = np.vstack(points)
    spheres_all = np.asarray(spheres)
    gravity = float(-model.opt.gravity[1])

    def potential(roll: float) -> float:
        c, s = math.cos(roll), math.sin(roll)
        turn = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        lowest = min(float((points_all @ turn.T)[:, 1].min()), float((spheres_all @ turn.T)[:, 1].min()) - TIP_RADIUS)
        return mass * gravity * (float((turn @ centre)[1]) - lowest)

    return potential


__all__ = ["REST_SPEED", "REST_TIME", "Result3D", "simulate_3d"]
