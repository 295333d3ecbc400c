"""Hardware profiles as frozen dataclasses, every value in SI.

The symbols follow Table I of Casarez & Fearing (see ``../shared/paper``):

=====================  ==========  =====================================
field                  paper       meaning
=====================  ==========  =====================================
``Body.mass``          m_b         body mass with shell (kg)
``Body.inertia``       J_b         body roll inertia about its C.o.M. (kg m^2)
``Body.width/height``  (w, h)      overall size without shell (m)
``Shell.major_radius`` r_w         half-ellipse radius along the width (m)
``Shell.minor_radius`` r_h         half-ellipse radius along the height (m)
``Shell.offset``       h_c         ellipse centre height above the C.o.M. (m)
``Tail.mass``          m_t         tail mass (kg)
``Tail.inertia``       J_t         tail inertia about the tail C.o.M. (kg m^2)
``Tail.length``        l_t         pivot-to-tip length in the roll plane (m)
``Tail.com_distance``  l_G,t       pivot-to-tail-C.o.M. distance (m)
``Motor.stall_torque`` tau_s       output stall torque at ``voltage`` (N m)
``Motor.no_load_speed``omega_nl    output no-load speed at ``voltage`` (rad/s)
``Surface.mu_body``    mu_b        shell-ground Coulomb friction
``Surface.mu_tail``    mu_t        tail-tip-ground Coulomb friction
=====================  ==========  =====================================

Beyond Table I (issue 11's physical maneuver; each default is the paper's robot):

=========================  ==========================================================
``Body.leg_span``          distance between the two leg tips (default: ``width``, 7.5 cm)
``Body.leg_height``        leg-tip height above the body C.o.M. (default: ``height / 2``, 2.25 cm)
``Tail.pivot_x/pivot_y``   tail pivot offset from the body C.o.M., body frame (default 0, 0)
``Surface.slope``          ground slope alpha (default 0; alpha > 0: the robot rights uphill)
=========================  ==========================================================

Physics code only ever sees these classes; :mod:`tailright.profiles.load` builds
them from YAML and is the only place that knows about files and units.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any

from tailright.errors import ProfileError

GRAVITY = 9.81
"""Gravitational acceleration used by the paper (m/s^2)."""

_LATER = {"omitted_at_default": True}
"""Field metadata of the fields added after the paper's tables were made (legs, pivot, slope):
:func:`profile_data` leaves them out at their default, so a sweep point's id (a hash of its
profiles) is the same as before they existed."""


@dataclass(frozen=True)
class Body:
    """Robot body with its shell: mass, roll inertia and overall size."""

    mass: float
    inertia: float
    width: float
    height: float
    leg_span: float | None = field(default=None, metadata=_LATER)
    """Distance between the two leg tips (m); the tips are the body points (-leg_span/2, leg_height)
    and (+leg_span/2, leg_height). ``None``: the overall width ``width`` (Table I: 7.5 cm)."""
    leg_height: float | None = field(default=None, metadata=_LATER)
    """Height of the leg tips above the body C.o.M. on the side away from the shell (m).
    ``None``: half the overall height ``height`` (Table I: 4.5 cm / 2 = 2.25 cm)."""

    @property
    def leg_tip_span(self) -> float:
        """The leg span in use (``leg_span``, else ``width``)."""
        return self.width if self.leg_span is None else self.leg_span

    @property
    def leg_tip_height(self) -> float:
        """The leg height in use (``leg_height``, else ``height / 2``)."""
        return 0.5 * self.height if self.leg_height is None else self.leg_height


@dataclass(frozen=True)
class Shell:
    """Half-ellipse shell in the roll plane (paper Fig. 2a)."""

    major_radius: float
    minor_radius: float
    offset: float = 0.0
    name: str = ""
    source: str = ""


@dataclass(frozen=True)
class Tail:
    """Rigid tail pivoting at the body C.o.M."""

    mass: float
    inertia: float
    length: float
    com_distance: float
    pivot_x: float = field(default=0.0, metadata=_LATER)
    """Tail pivot: body-frame offset from the body C.o.M. along E1 at theta_b = 0 (m); 0 in the paper."""
    pivot_y: float = field(default=0.0, metadata=_LATER)
    """Tail pivot: body-frame offset from the body C.o.M. along E2 at theta_b = 0 (m); 0 in the paper."""
    name: str = ""
    source: str = ""


@dataclass(frozen=True)
class Motor:
    """DC gearmotor with a linear torque-speed law, eq. (19), at supply ``voltage``.

    ``stall_torque`` and ``no_load_speed`` are output-shaft values at ``voltage``.
    ``rated_voltage`` is the voltage the maker's figures refer to. ``stall_current``
    (A, at ``voltage``), ``mass`` (kg), ``gear_ratio`` and ``gearbox_efficiency``
    are optional (``None`` when unknown). ``published`` lists the fields that come
    straight from the maker's or the paper's figures; the rest are derived.
    """

    name: str
    stall_torque: float
    no_load_speed: float
    voltage: float
    rated_voltage: float | None = None
    gear_ratio: float | None = None
    gearbox_efficiency: float | None = None
    stall_current: float | None = None
    mass: float | None = None
    line: str = ""
    source: str = ""
    published: tuple[str, ...] = ()

    @property
    def peak_power(self) -> float:
        """Peak mechanical output power tau_s * omega_nl / 4 (W); Table III's 0.57 W."""
        return self.stall_torque * self.no_load_speed / 4.0

    def at_voltage(self, voltage: float) -> Motor:
        """The same motor driven at another supply ``voltage`` (V).

        Ideal DC motor: stall torque, stall current and no-load speed all scale
        linearly with the supply voltage (winding resistance and back-EMF constant
        unchanged). Brush drop and friction are neglected.
        """
        if not voltage > 0:
            raise ProfileError(f"expected a positive voltage, got {voltage!r} V", key="motor.voltage")
        scale = voltage / self.voltage
        return dataclasses.replace(
            self,
            stall_torque=self.stall_torque * scale,
            no_load_speed=self.no_load_speed * scale,
            stall_current=None if self.stall_current is None else self.stall_current * scale,
            voltage=voltage,
            published=_kept(self.published, "stall_torque", "no_load_speed", "stall_current", "voltage"),
        )

    def with_gear_ratio(self, gear_ratio: float, gearbox_efficiency: float | None = None) -> Motor:
        """The same motor behind another gearbox.

        Output stall torque scales with ``ratio * efficiency`` and no-load speed with
        ``1 / ratio`` relative to this motor's gearbox; stall current and the motor
        voltage are unchanged. When neither gearbox efficiency is known both are
        taken as equal.
        """
        if self.gear_ratio is None:
            raise ProfileError(
                f"motor {self.name!r} has no gear_ratio, so it cannot be re-geared", key="motor.gear_ratio"
            )
        if not gear_ratio > 0:
            raise ProfileError(f"expected a positive gear ratio, got {gear_ratio!r}", key="motor.gear_ratio")
        old_eff = self.gearbox_efficiency if self.gearbox_efficiency is not None else 1.0
        new_eff = gearbox_efficiency if gearbox_efficiency is not None else old_eff
        ratio = gear_ratio / self.gear_ratio
        return dataclasses.replace(
            self,
            name=f"{self.line or self.name}@{gear_ratio:g}:1",
            stall_torque=self.stall_torque * ratio * new_eff / old_eff,
            no_load_speed=self.no_load_speed / ratio,
            gear_ratio=gear_ratio,
            gearbox_efficiency=gearbox_efficiency if gearbox_efficiency is not None else self.gearbox_efficiency,
            # the mass is assumed unchanged, which is not a published figure for the new gearbox
            published=_kept(
                self.published, "stall_torque", "no_load_speed", "gear_ratio", "gearbox_efficiency", "mass"
            ),
        )


def _kept(published: tuple[str, ...], *changed: str) -> tuple[str, ...]:
    """``published`` without the fields a re-evaluation changed (the others stay the maker's figures)."""
    return tuple(field for field in published if field not in changed)


@dataclass(frozen=True)
class Robot:
    """A complete robot: body, shell, tail and tail motor."""

    name: str
    body: Body
    shell: Shell
    tail: Tail
    motor: Motor
    source: str = ""

    @property
    def total_mass(self) -> float:
        """m = m_b + m_t (kg)."""
        return self.body.mass + self.tail.mass

    @property
    def weight(self) -> float:
        """m g (N): the unit in which contact forces are reported."""
        return self.total_mass * GRAVITY


@dataclass(frozen=True)
class Surface:
    """Ground with Coulomb friction at the shell (``mu_body``) and the tail tip (``mu_tail``)."""

    name: str
    mu_body: float
    mu_tail: float
    slope: float = field(default=0.0, metadata=_LATER)
    """Ground slope alpha (rad): gravity in the ground frame is g (sin alpha, -cos alpha); alpha > 0 means
    the ground rises toward -E1, the side the robot tips over while righting (it rights uphill)."""
    description: str = ""
    source: str = ""


# --------------------------------------------------------------------------------------
# Parameter paths (used by --set and by sweep specs; keep these names stable).
# path -> (dimension understood by tailright.units, display unit for tables/CLI)
# dimension None means a plain dimensionless number.
PARAMETER_PATHS: dict[str, tuple[str | None, str | None]] = {
    "body.mass": ("mass", "g"),
    "body.inertia": ("inertia", "g*cm^2"),
    "body.width": ("length", "cm"),
    "body.height": ("length", "cm"),
    "body.leg_span": ("length", "cm"),
    "body.leg_height": ("length", "cm"),
    "shell.major_radius": ("length", "cm"),
    "shell.minor_radius": ("length", "cm"),
    "shell.offset": ("length", "cm"),
    "tail.mass": ("mass", "g"),
    "tail.inertia": ("inertia", "g*cm^2"),
    "tail.length": ("length", "cm"),
    "tail.com_distance": ("length", "cm"),
    "tail.pivot_x": ("length", "cm"),
    "tail.pivot_y": ("length", "cm"),
    "motor.stall_torque": ("torque", "mN*m"),
    "motor.no_load_speed": ("angular_velocity", "rad/s"),
    "motor.voltage": ("voltage", "V"),
    "motor.gear_ratio": (None, None),
    "surface.mu_body": (None, None),
    "surface.mu_tail": (None, None),
    "surface.slope": ("angle", "deg"),
}

# Column-name suffix for each display unit (``tail_length_cm``, ``stall_torque_mNm``).
UNIT_SUFFIX: dict[str, str] = {
    "g": "g",
    "g*cm^2": "gcm2",
    "cm": "cm",
    "mN*m": "mNm",
    "rad/s": "rad_s",
    "V": "V",
    "deg": "deg",
}


# SI -> display-unit factors, so error messages need no unit registry.
_DISPLAY_FACTOR: dict[str, float] = {
    "g": 1e3,
    "g*cm^2": 1e7,
    "cm": 1e2,
    "mN*m": 1e3,
    "rad/s": 1.0,
    "V": 1.0,
    "deg": 180.0 / math.pi,
}


def display_value(path: str, si_value: float) -> str:
    """An SI value at a parameter path in its display unit: ``display_value("tail.length", 0.09) -> "9 cm"``."""
    _, unit = PARAMETER_PATHS.get(path, (None, None))
    if unit is None:
        return f"{si_value:g}"
    return f"{si_value * _DISPLAY_FACTOR[unit]:g} {unit}"


def column_name(path: str) -> str:
    """Table column for a parameter path: ``tail.length`` -> ``tail_length_cm``."""
    _, unit = PARAMETER_PATHS[path]
    group, leaf = path.split(".", 1)
    base = leaf if group in ("surface", "motor") else f"{group}_{leaf}"
    return base if unit is None else f"{base}_{UNIT_SUFFIX[unit]}"


def get_parameter(robot: Robot, surface: Surface, path: str) -> float:
    """Read the SI value at a parameter path (the value in use: ``body.leg_span`` defaults to the width)."""
    group, leaf = _split(path)
    obj: Any = surface if group == "surface" else getattr(robot, group)
    return float(getattr(obj, _IN_USE.get(path, leaf)))


_IN_USE: dict[str, str] = {"body.leg_span": "leg_tip_span", "body.leg_height": "leg_tip_height"}
"""Parameter paths whose field may be ``None`` (a default), and the property that gives the value in use."""


def profile_data(profile: Any) -> Any:
    """A profile (or a robot, with its parts) as plain data, like :func:`dataclasses.asdict`.

    The fields added after the paper's tables (:data:`_LATER`: legs, pivot, slope) are left out
    while they hold their default, so the data (and the sweep point ids hashed from it) of a
    profile that does not use them is what it was before they existed.
    """
    if not dataclasses.is_dataclass(profile):
        return profile
    data: dict[str, Any] = {}
    for f in dataclasses.fields(profile):
        value = getattr(profile, f.name)
        if f.metadata.get("omitted_at_default") and value == f.default:
            continue
        data[f.name] = profile_data(value)  # the other values are floats, text, None and tuples of text
    return data


def with_parameters(
    robot: Robot, surface: Surface, values: dict[str, float], *, check: bool = True
) -> tuple[Robot, Surface]:
    """Return copies of ``robot`` and ``surface`` with SI ``values`` at parameter paths.

    Applied in the given order. ``motor.voltage`` re-evaluates the motor at that
    supply voltage (:meth:`Motor.at_voltage`), so it scales stall torque and
    no-load speed; setting ``motor.stall_torque`` after it overrides the scaled value.
    ``motor.gear_ratio`` puts the motor behind another gearbox of its line
    (:meth:`Motor.with_gear_ratio`: torque x ratio, speed / ratio). The result is
    validated (:func:`validate`) unless ``check`` is false (a caller that applies more
    changes validates once at the end).
    """
    for group, fields in _runs(values):
        if group == "surface":
            surface = dataclasses.replace(surface, **fields)
        elif group == "motor.voltage":
            robot = dataclasses.replace(robot, motor=robot.motor.at_voltage(fields["voltage"]))
        elif group == "motor.gear_ratio":
            robot = dataclasses.replace(robot, motor=robot.motor.with_gear_ratio(fields["gear_ratio"]))
        else:
            part = dataclasses.replace(getattr(robot, group), **fields)
            if group == "motor":
                part = dataclasses.replace(part, published=tuple(p for p in part.published if p not in fields))
            robot = dataclasses.replace(robot, **{group: part})
    if check:
        validate(robot, surface)
    return robot, surface


def _runs(values: dict[str, float]) -> list[tuple[str, dict[str, float]]]:
    """``values`` in order, consecutive paths of one part merged: ``(part, {field: value})``, one
    ``dataclasses.replace`` each; ``motor.voltage`` and ``motor.gear_ratio`` (which re-evaluate the
    motor) are parts of their own."""
    runs: list[tuple[str, dict[str, float]]] = []
    for path, value in values.items():
        group, leaf = _split(path)
        if path in ("motor.voltage", "motor.gear_ratio"):
            group = path
        if runs and runs[-1][0] == group and group not in ("motor.voltage", "motor.gear_ratio"):
            runs[-1][1][leaf] = float(value)
        else:
            runs.append((group, {leaf: float(value)}))
    return runs


COMPONENTS: tuple[str, ...] = ("shell", "tail", "motor")
"""The parts of a robot that can be swapped for another profile (``--set motor=pololu-hp-6v-30``)."""


def motor_mass_change(robot: Robot, motor: Motor) -> float | None:
    """How much ``robot``'s body mass changes when ``motor`` replaces its motor (kg), ``None`` if unknown.

    A robot's ``body.mass`` (m_b) includes its own motor, whose mass is that motor profile's
    ``mass``; so a swap adds ``motor.mass - robot.motor.mass``. Unknown when either mass is.
    """
    if robot.motor.mass is None or motor.mass is None:
        return None
    return motor.mass - robot.motor.mass


def with_component(robot: Robot, kind: str, profile: Shell | Tail | Motor) -> Robot:
    """``robot`` with its shell, tail or motor (``kind``, one of :data:`COMPONENTS`) replaced by ``profile``.

    * **motor**: the body mass changes by the difference of the motor masses
      (:func:`motor_mass_change`; unchanged when a mass is unknown). The motor sits at the
      tail pivot, which the model places at the body C.o.M., so the body's roll inertia about
      its C.o.M. is unchanged (the motors' own roll inertias, ~2 g cm^2 for a micro gearmotor
      against J_b 583 g cm^2, are neglected). The stock motor gives a change of exactly zero.
    * **tail**: the tail carries its own mass and inertia (m_t, J_t), which replace the old ones.
    * **shell**: the shell's mass is part of ``body.mass`` and is not in the shell profile, so
      the body is unchanged.

    Not validated: call :func:`validate` on the result (a short tail may not reach the ground
    around another shell).
    """
    if kind not in COMPONENTS:
        raise ValueError(f"unknown robot component {kind!r}; components: {', '.join(COMPONENTS)}")
    if kind != "motor":
        return dataclasses.replace(robot, **{kind: profile})
    assert isinstance(profile, Motor)
    change = motor_mass_change(robot, profile)
    body = robot.body if not change else dataclasses.replace(robot.body, mass=robot.body.mass + change)
    return dataclasses.replace(robot, body=body, motor=profile)


def _split(path: str) -> tuple[str, str]:
    if path not in PARAMETER_PATHS:
        import difflib

        close = difflib.get_close_matches(path, PARAMETER_PATHS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else f"; known: {', '.join(PARAMETER_PATHS)}"
        raise ProfileError(f"unknown parameter path{hint}", key=path)
    group, leaf = path.split(".", 1)
    return group, leaf


def validate(robot: Robot, surface: Surface | None = None, *, source: str | None = None) -> None:
    """Physical sanity checks shared by the loader and by overrides.

    Raises :class:`ProfileError` naming the parameter path.
    """
    positive = {
        "body.mass": robot.body.mass,
        "body.inertia": robot.body.inertia,
        "body.width": robot.body.width,
        "body.height": robot.body.height,
        "shell.major_radius": robot.shell.major_radius,
        "shell.minor_radius": robot.shell.minor_radius,
        "tail.mass": robot.tail.mass,
        "tail.inertia": robot.tail.inertia,
        "tail.length": robot.tail.length,
        "motor.stall_torque": robot.motor.stall_torque,
        "motor.no_load_speed": robot.motor.no_load_speed,
        "motor.voltage": robot.motor.voltage,
    }
    for key, value in positive.items():
        if not (math.isfinite(value) and value > 0):
            raise ProfileError(f"expected a positive value, got {display_value(key, value)}", source=source, key=key)
    if not (math.isfinite(robot.shell.offset)):
        raise ProfileError("expected a finite length", source=source, key="shell.offset")
    if not (math.isfinite(robot.tail.com_distance) and robot.tail.com_distance >= 0):
        raise ProfileError(
            f"expected a non-negative length, got {robot.tail.com_distance!r} m", source=source, key="tail.com_distance"
        )
    if robot.shell.minor_radius > robot.shell.major_radius:
        raise ProfileError(
            f"minor_radius ({robot.shell.minor_radius * 100:g} cm) must not exceed "
            f"major_radius ({robot.shell.major_radius * 100:g} cm)",
            source=source,
            key="shell.minor_radius",
        )
    if robot.tail.com_distance > robot.tail.length:
        raise ProfileError(
            f"the tail C.o.M. ({robot.tail.com_distance * 100:g} cm) lies beyond its tip "
            f"(length {robot.tail.length * 100:g} cm)",
            source=source,
            key="tail.com_distance",
        )
    for key, value in (("body.leg_span", robot.body.leg_span), ("body.leg_height", robot.body.leg_height)):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ProfileError(f"expected a positive length, got {display_value(key, value)}", source=source, key=key)
    for key, value in (("tail.pivot_x", robot.tail.pivot_x), ("tail.pivot_y", robot.tail.pivot_y)):
        if not math.isfinite(value):
            raise ProfileError(f"expected a finite length, got {value!r} m", source=source, key=key)
    reach = robot.shell.minor_radius + robot.shell.offset
    pivot_y = robot.tail.pivot_y
    if robot.tail.length <= reach + pivot_y:
        if pivot_y == 0:
            raise ProfileError(
                f"the tail ({robot.tail.length * 100:g} cm) is too short to reach the ground from the inverted "
                f"pose: it must be longer than r_h + h_c = {reach * 100:g} cm",
                source=source,
                key="tail.length",
            )
        # name the key that put the ground out of reach: the pivot when the tail reaches from the C.o.M.
        raise ProfileError(
            f"the tail ({robot.tail.length * 100:g} cm) cannot reach the ground from the inverted pose with its "
            f"pivot at pivot_y = {pivot_y * 100:g} cm: it must be longer than r_h + h_c + pivot_y = "
            f"{(reach + pivot_y) * 100:g} cm",
            source=source,
            key="tail.pivot_y" if robot.tail.length > reach else "tail.length",
        )
    if surface is not None:
        validate_surface(surface, source=source)


def validate_surface(surface: Surface, *, source: str | None = None) -> None:
    """The surface's part of :func:`validate` (which checks the robot first)."""
    for key, value in (("surface.mu_body", surface.mu_body), ("surface.mu_tail", surface.mu_tail)):
        if not (math.isfinite(value) and value >= 0):
            raise ProfileError(f"expected a non-negative friction coefficient, got {value!r}", source=source, key=key)
    if not (math.isfinite(surface.slope) and abs(surface.slope) < 0.5 * math.pi):
        raise ProfileError(
            f"expected a slope between -90 deg and 90 deg, got {display_value('surface.slope', surface.slope)}",
            source=source,
            key="surface.slope",
        )


__all__ = [
    "COMPONENTS",
    "GRAVITY",
    "PARAMETER_PATHS",
    "Body",
    "Motor",
    "Robot",
    "Shell",
    "Surface",
    "Tail",
    "column_name",
    "display_value",
    "get_parameter",
    "motor_mass_change",
    "profile_data",
    "validate",
    "validate_surface",
    "with_component",
    "with_parameters",
]
