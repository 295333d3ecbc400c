"""Hardware profiles as frozen dataclasses, every value in SI.

The symbols follow Table I of Casarez & Fearing (IROS 2017; the README's "Citing"):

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

Beyond Table I (the physical maneuver; each default is the paper's robot):

=========================  ==========================================================
``Body.leg_span``          distance between the two leg tips (default: ``width``, 7.5 cm)
``Body.leg_height``        leg-tip height above the body C.o.M. (default: ``height / 2``, 2.25 cm)
``Tail.pivot_x/pivot_y``   tail pivot offset from the body C.o.M., body frame (default 0, 0)
``Surface.slope``          ground slope alpha (default 0; alpha > 0: the robot rights uphill)
``Surface.roughness``      RMS height of the rough ground under the point contacts (default 0: flat)
``Surface.roughness_length``  correlation length of the rough ground (default 0; > 0 when rough)
``Surface.terrain_seed``   seed of the rough ground's profile (a whole number, default 0)
=========================  ==========================================================

Beyond the paper's model (the tail's drive; each default is "not used", so a robot
without them runs the paper's ideal torque-speed line, eq. 19):

==============================  =====================================================
``Robot.controller``            the tail controller (:class:`Controller`: open-loop, swing PID, reflex)
``Robot.battery``               the supply (:class:`Battery`); ``None`` with a controller: its own battery
``Motor.assumed_stall_current`` the stall current the electrical model takes when ``stall_current`` is unknown
==============================  =====================================================

Physics code sees profiles only as these classes (and :data:`GRAVITY`, :data:`CONTROLLER_KINDS`).
The rest of :mod:`tailright.profiles` makes and changes them: :mod:`~tailright.profiles.load` loads them by
kind and name (files through :mod:`~tailright.profiles.files`, units through :mod:`~tailright.profiles.fields`,
a mapping per kind through :mod:`~tailright.profiles.builders`); :mod:`~tailright.profiles.parameters` names
their values (the ``--set`` paths and their display units), :mod:`~tailright.profiles.validation` checks
them and :mod:`~tailright.profiles.variants` derives new ones (another part, other values).
"""

from __future__ import annotations

import dataclasses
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
"""Field metadata of the rough ground's figures: besides being left out at their default,
:func:`profile_data` leaves them out when asked (``terrain=False``: the paper's and the ballistic flight,
which keep the mean plane, so they cannot change those results), so the rocks' assumed roughness
leaves the ids of Table II's rows as they were."""

_ELECTRICAL = {"omitted_at_default": True, "electrical": True}
"""Field metadata of the motor figures only the electrical model reads: besides being left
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
    inertia_xx: float | None = field(default=None, metadata=_LATER)
    """3D model only: the body's moment of inertia about its width axis (pitch, kg m^2). ``None``: a uniform
    box of the body's mass, width, height and shell length (:mod:`tailright.threed.geometry`)."""
    inertia_yy: float | None = field(default=None, metadata=_LATER)
    """3D model only: about its height axis (yaw, kg m^2); ``None``: the same box's."""
    leg_base: float | None = field(default=None, metadata=_LATER)
    """3D model only: the distance between the front and the rear pair of leg tips along the long axis (m);
    ``None``: 0.8 x the shell length."""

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
    length: float | None = field(default=None, metadata=_LATER)
    """3D model only: the shell's length along the roll axis (m); ``None``: the 3D model's stated default."""
    end_radius: float = field(default=0.0, metadata=_LATER)
    """3D model only: the length of each rounded end (m): the cross-section shrinks to a point over it as a
    half-ellipsoid's does; 0: flat ends (an extrusion of the planar cross-section)."""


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
    mount_x: float = field(default=0.0, metadata=_LATER)
    """3D model only: the tail's mount along the body's long axis from the C.o.M. (m; + forward); 0: in the
    C.o.M.'s roll plane, as the planar model has it."""
    shaft_tilt: float = field(default=0.0, metadata=_LATER)
    """3D model only: the motor shaft's tilt from the roll axis toward the legs (rad); 0: parallel to it."""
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
    """The tail controller and its motor driver.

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


__all__ = [
    "CONTROLLER_KINDS",
    "GRAVITY",
    "Battery",
    "Body",
    "Controller",
    "Motor",
    "Robot",
    "Shell",
    "Surface",
    "Tail",
    "profile_data",
]
