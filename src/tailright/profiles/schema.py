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
``Surface.roughness``      RMS height of the rough ground under the point contacts (default 0: flat)
``Surface.roughness_length``  correlation length of the rough ground (default 0; > 0 when rough)
``Surface.terrain_seed``   seed of the rough ground's profile (a whole number, default 0)
=========================  ==========================================================

Beyond the paper's model (issue 12, the tail's drive; each default is "not used", so a robot
without them runs the paper's ideal torque-speed line, eq. 19):

==============================  =====================================================
``Robot.controller``            the tail controller (:class:`Controller`: open-loop, swing PID, reflex)
``Robot.battery``               the supply (:class:`Battery`); ``None`` with a controller: its own battery
``Motor.assumed_stall_current`` the stall current the electrical model takes when ``stall_current`` is unknown
==============================  =====================================================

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

_TERRAIN = {"omitted_at_default": True, "terrain": True}
"""Field metadata of the rough ground's figures (issue 13): besides being left out at their default,
:func:`profile_data` leaves them out when asked (``terrain=False``: the paper's and the ballistic flight,
which keep the mean plane, so they cannot change those results), so the rocks' assumed roughness
leaves the ids of Table II's rows as they were."""

_ELECTRICAL = {"omitted_at_default": True, "electrical": True}
"""Field metadata of the motor figures only the electrical model reads (issue 12): besides being left
out at their default, :func:`profile_data` leaves them out of a robot that has no drive (no controller,
no battery), whose results they cannot change; so the paper's motor can state an assumed stall current
without changing the ids of the tables made before it did."""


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
    assumed_stall_current: float | None = field(default=None, metadata=_ELECTRICAL)
    """The stall current (A, at ``voltage``) the electrical model takes while ``stall_current`` is unknown;
    the profile says where it comes from. Never used when ``stall_current`` is known."""

    @property
    def stall_current_in_use(self) -> float | None:
        """The stall current the electrical model uses: ``stall_current``, else ``assumed_stall_current``."""
        return self.stall_current if self.stall_current is not None else self.assumed_stall_current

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
            assumed_stall_current=None if self.assumed_stall_current is None else self.assumed_stall_current * scale,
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
class Battery:
    """The tail motor's supply: open-circuit ``voltage`` (V) behind an ``internal_resistance`` (ohm).

    ``voltage`` ``None``: the motor's own ``voltage`` (the ideal source of its figures).
    ``capacity`` (C) is reported against the energy a maneuver draws; over a maneuver of a
    fraction of a second the open-circuit voltage is taken as constant (state of charge unchanged).
    ``published`` lists the fields taken from a datasheet; ``assumed`` the fields that are not
    sourced, with the value taken (the profile says why).
    """

    name: str
    voltage: float | None
    internal_resistance: float
    capacity: float | None = None
    source: str = ""
    published: tuple[str, ...] = ()
    assumed: tuple[str, ...] = ()


CONTROLLER_KINDS: tuple[str, ...] = ("open-loop", "swing", "reflex")
"""``open-loop``: full voltage, the tail locks after its swing (the paper's model); ``swing``: a PID on the
tail angle relative to the body, reference a step of the swing angle clockwise (the paper's open-loop
experiments, section III.B); ``reflex``: the autonomous reflex of Figs. 10-11 (periodic reference while
inverted, holding once upright)."""


@dataclass(frozen=True)
class Controller:
    """The tail controller and its motor driver (issue 12).

    The PID acts on the tail angle relative to the body, ``theta_t - theta_b``, and commands the motor
    voltage (positive: clockwise, the righting direction): ``u = kp e + ki I + kd de/dt`` with
    ``e`` the angle still to go clockwise, clamped at the battery's terminal voltage (and at the
    driver's ``current_limit``); anti-windup by clamping (the integral is frozen while the output is
    held at a limit the error pushes it against). ``tolerance``:
    the tail counts as at its target within it. The reflex's reference alternates between
    ``centre`` +/- ``amplitude`` every ``period / 2``; these angles are measured like Fig. 8's tail angle,
    clockwise from the tail's initial (ground contact) angle relative to the body. ``battery``: the
    supply this controller is run from when the robot names none (``None``: the ideal source).
    """

    name: str
    kind: str
    kp: float | None = None
    ki: float | None = None
    kd: float | None = None
    tolerance: float | None = None
    period: float | None = None
    amplitude: float | None = None
    centre: float | None = None
    current_limit: float | None = None
    battery: Battery | None = None
    source: str = ""

    @property
    def closed_loop(self) -> bool:
        """Whether this controller runs a PID (swing, reflex)."""
        return self.kind != "open-loop"


@dataclass(frozen=True)
class Robot:
    """A complete robot: body, shell, tail and tail motor; optionally its tail controller and battery."""

    name: str
    body: Body
    shell: Shell
    tail: Tail
    motor: Motor
    source: str = ""
    controller: Controller | None = field(default=None, metadata=_LATER)
    """The tail controller; ``None``: the paper's open-loop drive on the ideal torque-speed line (eq. 19)."""
    battery: Battery | None = field(default=None, metadata=_LATER)
    """The supply; ``None``: the controller's own battery, or the ideal source of the motor's figures."""

    @property
    def has_drive(self) -> bool:
        """Whether the electrical model runs: a battery, a PID controller, or a driver current limit. The
        open-loop controller without them is the paper's ideal torque law, eq. (19), bit for bit."""
        if self.supply is not None:
            return True
        controller = self.controller
        return controller is not None and (controller.closed_loop or controller.current_limit is not None)

    @property
    def supply(self) -> Battery | None:
        """The battery in use: ``battery``, else the controller's, else ``None`` (the ideal source)."""
        if self.battery is not None:
            return self.battery
        return None if self.controller is None else self.controller.battery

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
    roughness: float = field(default=0.0, metadata=_TERRAIN)
    """RMS height sigma of the rough ground under the point contacts (m); 0: the flat mean plane."""
    roughness_length: float = field(default=0.0, metadata=_TERRAIN)
    """Correlation length l of the rough ground (m): covariance sigma^2 exp(-r^2 / (2 l^2))."""
    terrain_seed: float = field(default=0.0, metadata=_TERRAIN)
    """Seed of the rough ground's profile (a whole number; :func:`tailright.physics.layout.terrain_coefficients`)."""
    assumed: tuple[str, ...] = field(default=(), metadata=_TERRAIN)
    """The rough ground's keys that are assumptions rather than measurements (``roughness``,
    ``roughness_length``): the catalog's way of marking a figure, as a motor's ``published``."""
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
    "motor.gearbox_efficiency": (None, None),
    "motor.stall_current": ("current", "A"),
    "surface.mu_body": (None, None),
    "surface.mu_tail": (None, None),
    "surface.slope": ("angle", "deg"),
    "surface.roughness": ("length", "cm"),
    "surface.roughness_length": ("length", "cm"),
    "surface.terrain_seed": (None, None),
    "battery.voltage": ("voltage", "V"),
    "battery.internal_resistance": ("resistance", "ohm"),
    "battery.capacity": ("charge", "mA*h"),
    "controller.kp": ("proportional_gain", "V/rad"),
    "controller.ki": ("integral_gain", "V/rad/s"),
    "controller.kd": ("derivative_gain", "V*s/rad"),
    "controller.tolerance": ("angle", "deg"),
    "controller.period": ("time", "s"),
    "controller.amplitude": ("angle", "deg"),
    "controller.centre": ("angle", "deg"),
    "controller.current_limit": ("current", "A"),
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
    "A": "A",
    "ohm": "ohm",
    "mA*h": "mAh",
    "V/rad": "V_rad",
    "V/rad/s": "V_rad_s",
    "V*s/rad": "Vs_rad",
    "ms": "ms",
    "s": "s",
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
    "A": 1.0,
    "ohm": 1.0,
    "mA*h": 1.0 / 3.6,
    "V/rad": 1.0,
    "V/rad/s": 1.0,
    "V*s/rad": 1.0,
    "ms": 1e3,
    "s": 1.0,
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
    """Read the SI value at a parameter path (the value in use: ``body.leg_span`` defaults to the width,
    ``battery.*`` reads the battery in use, :attr:`Robot.supply`). An unknown value reads as NaN."""
    group, leaf = _split(path)
    obj: Any = surface if group == "surface" else robot.supply if group == "battery" else getattr(robot, group)
    value = None if obj is None else getattr(obj, _IN_USE.get(path, leaf))
    return math.nan if value is None else float(value)


_IN_USE: dict[str, str] = {"body.leg_span": "leg_tip_span", "body.leg_height": "leg_tip_height"}
"""Parameter paths whose field may be ``None`` (a default), and the property that gives the value in use."""


def profile_data(profile: Any, *, electrical: bool | None = None, terrain: bool = True) -> Any:
    """A profile (or a robot, with its parts) as plain data, like :func:`dataclasses.asdict`.

    The fields added after the paper's tables (:data:`_LATER`: legs, pivot, slope, controller,
    battery) are left out while they hold their default, so the data (and the sweep point ids hashed
    from it) of a profile that does not use them is what it was before they existed. The motor
    figures only the electrical model reads (:data:`_ELECTRICAL`) are also left out of a robot without
    a drive (:attr:`Robot.has_drive`), whose results they cannot change; the rough ground's figures
    (:data:`_TERRAIN`) are left out with ``terrain=False`` (a flight model that keeps the mean plane).
    """
    if not dataclasses.is_dataclass(profile):
        return profile
    if isinstance(profile, Robot):
        electrical = profile.has_drive
    data: dict[str, Any] = {}
    for f in dataclasses.fields(profile):
        value = getattr(profile, f.name)
        if f.metadata.get("omitted_at_default") and value == f.default:
            continue
        if f.metadata.get("electrical") and electrical is False:
            continue
        if f.metadata.get("terrain") and not terrain:
            continue
        # the other values are floats, text, None and tuples of text
        data[f.name] = profile_data(value, electrical=electrical, terrain=terrain)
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
        elif group in ("controller", "battery"):
            for leaf, value in fields.items():
                robot = _with_drive_value(robot, group, leaf, value)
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


def _with_drive_value(robot: Robot, group: str, leaf: str, value: float) -> Robot:
    """``robot`` with a ``controller.*`` or ``battery.*`` value set (on the battery in use, which then becomes
    the robot's own)."""
    if group == "controller":
        if robot.controller is None:
            raise ProfileError(
                "the robot has no controller to set: choose one first (--controller swing, or --set controller=NAME)",
                key=f"controller.{leaf}",
            )
        return dataclasses.replace(robot, controller=dataclasses.replace(robot.controller, **{leaf: value}))
    battery = robot.supply
    if battery is None:
        raise ProfileError(
            "the robot runs from the ideal source, which has no battery to set: choose one first "
            "(--battery lipo-1s-300mah, or --set battery=NAME)",
            key=f"battery.{leaf}",
        )
    published = tuple(p for p in battery.published if p != leaf)
    assumed = tuple(p for p in battery.assumed if p != leaf)
    changed = dataclasses.replace(battery, published=published, assumed=assumed, **{leaf: value})
    return dataclasses.replace(robot, battery=changed)


COMPONENTS: tuple[str, ...] = ("shell", "tail", "motor", "controller", "battery")
"""The parts of a robot that can be swapped for another profile (``--set motor=pololu-hp-6v-30``,
``--set controller=swing``, ``--set battery=lipo-1s-300mah``)."""


def motor_mass_change(robot: Robot, motor: Motor) -> float | None:
    """How much ``robot``'s body mass changes when ``motor`` replaces its motor (kg), ``None`` if unknown.

    A robot's ``body.mass`` (m_b) includes its own motor, whose mass is that motor profile's
    ``mass``; so a swap adds ``motor.mass - robot.motor.mass``. Unknown when either mass is.
    """
    if robot.motor.mass is None or motor.mass is None:
        return None
    return motor.mass - robot.motor.mass


def with_component(robot: Robot, kind: str, profile: Shell | Tail | Motor | Controller | Battery) -> Robot:
    """``robot`` with its shell, tail or motor (``kind``, one of :data:`COMPONENTS`) replaced by ``profile``.

    * **motor**: the body mass changes by the difference of the motor masses
      (:func:`motor_mass_change`; unchanged when a mass is unknown). The motor sits at the
      tail pivot, which the model places at the body C.o.M., so the body's roll inertia about
      its C.o.M. is unchanged (the motors' own roll inertias, ~2 g cm^2 for a micro gearmotor
      against J_b 583 g cm^2, are neglected). The stock motor gives a change of exactly zero.
    * **tail**: the tail carries its own mass and inertia (m_t, J_t), which replace the old ones.
    * **shell**: the shell's mass is part of ``body.mass`` and is not in the shell profile, so
      the body is unchanged.
    * **controller**, **battery**: the drive (their masses are part of ``body.mass``, like the paper's
      LiPo and board).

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
    validate_drive(robot, source=source)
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
    validate_terrain(surface.roughness, surface.roughness_length, surface.terrain_seed, source=source)


def validate_terrain(
    roughness: float,
    roughness_length: float,
    terrain_seed: float,
    *,
    source: str | None = None,
    prefix: str = "surface.",
) -> None:
    """The rough ground's figures: a non-negative roughness, a positive correlation length when rough, a
    whole non-negative seed (keys ``prefix`` + the field: parameter paths, or a profile file's keys)."""
    if not (math.isfinite(roughness) and roughness >= 0):
        raise ProfileError(
            f"expected a non-negative roughness, got {display_value('surface.roughness', roughness)}",
            source=source,
            key=prefix + "roughness",
        )
    if roughness > 0 and not (math.isfinite(roughness_length) and roughness_length > 0):
        raise ProfileError(
            "expected a positive roughness_length on rough ground (roughness > 0), got "
            f"{display_value('surface.roughness_length', roughness_length)}",
            source=source,
            key=prefix + "roughness_length",
        )
    if not (math.isfinite(roughness_length) and roughness_length >= 0):
        shown = display_value("surface.roughness_length", roughness_length)
        raise ProfileError(
            f"expected a non-negative roughness_length, got {shown}",
            source=source,
            key=prefix + "roughness_length",
        )
    if not (
        math.isfinite(terrain_seed)
        and terrain_seed >= 0
        and terrain_seed == int(terrain_seed)
        and terrain_seed < 2.0**63
    ):
        raise ProfileError(
            f"expected a whole non-negative terrain seed, got {terrain_seed!r}",
            source=source,
            key=prefix + "terrain_seed",
        )


_PID_FIELDS = ("kp", "ki", "kd", "tolerance")
_REFLEX_FIELDS = ("period", "amplitude", "centre")


def validate_drive(robot: Robot, *, source: str | None = None) -> None:
    """Checks of the motor's electrical figures, the controller and the battery (issue 12); keys as parameter paths."""
    motor = robot.motor
    for key, value in (
        ("motor.stall_current", motor.stall_current),
        ("motor.assumed_stall_current", motor.assumed_stall_current),
    ):
        if value is not None and not (math.isfinite(value) and value > 0):
            raise ProfileError(f"expected a positive current, got {value!r} A", source=source, key=key)
    if motor.gearbox_efficiency is not None and not 0 < motor.gearbox_efficiency <= 1:
        raise ProfileError(
            f"expected an efficiency in (0, 1], got {motor.gearbox_efficiency!r}",
            source=source,
            key="motor.gearbox_efficiency",
        )
    controller = robot.controller
    if controller is not None:
        if controller.kind not in CONTROLLER_KINDS:
            raise ProfileError(
                f"unknown controller kind {controller.kind!r}; kinds: {', '.join(CONTROLLER_KINDS)}",
                source=source,
                key="controller.kind",
            )
        needed = _PID_FIELDS + (_REFLEX_FIELDS if controller.kind == "reflex" else ())
        unused = [f for f in (*_PID_FIELDS, *_REFLEX_FIELDS) if f not in needed or not controller.closed_loop]
        for name in unused:
            if getattr(controller, name) is not None:
                raise ProfileError(
                    f"the {controller.kind} controller does not use {name}", source=source, key=f"controller.{name}"
                )
        if controller.closed_loop:
            for name in needed:
                value = getattr(controller, name)
                strict = name in ("kp", "tolerance", "period", "amplitude")
                if name == "centre":
                    ok = value is not None and math.isfinite(value)
                else:
                    ok = value is not None and math.isfinite(value) and (value > 0 if strict else value >= 0)
                if not ok:
                    what = "a finite angle" if name == "centre" else "a positive value" if strict else "a value >= 0"
                    raise ProfileError(
                        f"the {controller.kind} controller needs {what}, got {value!r}",
                        source=source,
                        key=f"controller.{name}",
                    )
        limit = controller.current_limit
        if limit is not None and not (math.isfinite(limit) and limit > 0):
            raise ProfileError(
                f"expected a positive current, got {limit!r} A", source=source, key="controller.current_limit"
            )
    battery = robot.supply
    if battery is not None:
        if battery.voltage is not None and not (math.isfinite(battery.voltage) and battery.voltage > 0):
            raise ProfileError(
                f"expected a positive voltage, got {battery.voltage!r} V", source=source, key="battery.voltage"
            )
        if not (math.isfinite(battery.internal_resistance) and battery.internal_resistance >= 0):
            raise ProfileError(
                f"expected a non-negative resistance, got {battery.internal_resistance!r} ohm",
                source=source,
                key="battery.internal_resistance",
            )
        if battery.capacity is not None and not (math.isfinite(battery.capacity) and battery.capacity > 0):
            raise ProfileError(
                f"expected a positive charge, got {battery.capacity!r} C", source=source, key="battery.capacity"
            )


__all__ = [
    "COMPONENTS",
    "CONTROLLER_KINDS",
    "GRAVITY",
    "PARAMETER_PATHS",
    "Battery",
    "Body",
    "Controller",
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
    "validate_drive",
    "validate_surface",
    "with_component",
    "with_parameters",
]
