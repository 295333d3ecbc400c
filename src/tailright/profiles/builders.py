"""Profile mappings -> frozen SI dataclasses: one builder per kind (shell, tail, body, motor, battery,
controller, surface), each checking its keys and values (:mod:`tailright.profiles.fields`)."""

from __future__ import annotations

import dataclasses
import difflib
import math
from collections.abc import Callable
from typing import Any

from tailright.errors import ProfileError
from tailright.profiles.fields import (
    FieldContext,
    check_keys,
    efficiency_field,
    field_list,
    number_field,
    offset_field,
    optional_quantity_field,
    parse_parameter_quantity,
    quantity_field,
    text_field,
)
from tailright.profiles.schema import CONTROLLER_KINDS, Battery, Body, Controller, Motor, Robot, Shell, Surface, Tail
from tailright.profiles.validation import validate_drive, validate_terrain

# ------------------------------------------------------------------------------------
# Builders: mapping -> dataclass

SHELL_KEYS = (
    ("major_radius", "minor_radius"),
    ("offset", "length", "end_radius", "name", "source", "description"),
)
TAIL_KEYS = (
    ("mass", "inertia", "length", "com_distance"),
    ("pivot_x", "pivot_y", "mount_x", "shaft_tilt", "name", "source", "description"),
)
BODY_KEYS = (
    ("mass", "inertia", "width", "height"),
    ("leg_span", "leg_height", "inertia_xx", "inertia_yy", "leg_base", "source"),
)
ROBOT_KEYS = (("body", "shell", "tail", "motor"), ("name", "source", "description", "controller", "battery"))
MOTOR_FIELDS = (
    ("stall_torque", "no_load_speed", "voltage"),
    (
        "name",
        "line",
        "source",
        "description",
        "notes",
        "rated_voltage",
        "gear_ratio",
        "gearbox_efficiency",
        "stall_current",
        "mass",
        "published",
        "assumed_stall_current",
    ),
)
MOTOR_REF_KEYS = (("profile",), ("name", "voltage", "gear_ratio", "gearbox_efficiency"))
SURFACE_KEYS = (
    ("mu_body", "mu_tail"),
    (
        "slope",
        "roughness",
        "roughness_length",
        "terrain_seed",
        "assumed",
        "name",
        "description",
        "source",
        "measurement",
    ),
)
TERRAIN_KEYS = ("roughness", "roughness_length", "terrain_seed")


def _angle_field(data: Any, key: str, ctx: FieldContext) -> float:
    """An optional angle with its unit (default 0)."""
    if data.get(key) is None:
        return 0.0
    from tailright.profiles.fields import parse_parameter_quantity

    return parse_parameter_quantity(f"tail.{key}", data[key], source=ctx.source, key=ctx.key(key))


def build_shell(data: Any, ctx: FieldContext, default_name: str = "") -> Shell:
    """A :class:`Shell` from a mapping (``major_radius``, ``minor_radius``, ``offset``)."""
    data = check_keys(data, *SHELL_KEYS, ctx, "shell")
    return Shell(
        major_radius=quantity_field(data, "major_radius", "length", ctx),
        minor_radius=quantity_field(data, "minor_radius", "length", ctx),
        offset=quantity_field(data, "offset", "length", ctx, positive=False) if data.get("offset") is not None else 0.0,
        name=text_field(data, "name", ctx, default_name),
        source=text_field(data, "source", ctx),
        length=optional_quantity_field(data, "length", "length", ctx),
        end_radius=offset_field(data, "end_radius", ctx),
    )


def build_tail(data: Any, ctx: FieldContext, default_name: str = "") -> Tail:
    """A :class:`Tail` from a mapping; the C.o.M. must lie on the tail."""
    data = check_keys(data, *TAIL_KEYS, ctx, "tail")
    tail = Tail(
        mass=quantity_field(data, "mass", "mass", ctx),
        inertia=quantity_field(data, "inertia", "inertia", ctx),
        length=quantity_field(data, "length", "length", ctx),
        com_distance=quantity_field(data, "com_distance", "length", ctx, positive=False),
        pivot_x=offset_field(data, "pivot_x", ctx),
        pivot_y=offset_field(data, "pivot_y", ctx),
        mount_x=offset_field(data, "mount_x", ctx),
        shaft_tilt=_angle_field(data, "shaft_tilt", ctx),
        name=text_field(data, "name", ctx, default_name),
        source=text_field(data, "source", ctx),
    )
    if tail.com_distance < 0:
        raise ProfileError(
            f"expected a non-negative length, got {data['com_distance']!r}",
            source=ctx.source,
            key=ctx.key("com_distance"),
        )
    if tail.com_distance > tail.length:
        raise ProfileError(
            f"the tail C.o.M. ({data['com_distance']}) lies beyond its tip (length {data['length']})",
            source=ctx.source,
            key=ctx.key("com_distance"),
        )
    return tail


def build_body(data: Any, ctx: FieldContext) -> Body:
    """A :class:`Body` from a mapping (``mass``, ``inertia``, ``width``, ``height``; optional
    ``leg_span``, default ``width``, and ``leg_height``, default ``height / 2``)."""
    data = check_keys(data, *BODY_KEYS, ctx, "body")
    return Body(
        mass=quantity_field(data, "mass", "mass", ctx),
        inertia=quantity_field(data, "inertia", "inertia", ctx),
        width=quantity_field(data, "width", "length", ctx),
        height=quantity_field(data, "height", "length", ctx),
        leg_span=optional_quantity_field(data, "leg_span", "length", ctx),
        leg_height=optional_quantity_field(data, "leg_height", "length", ctx),
        inertia_xx=optional_quantity_field(data, "inertia_xx", "inertia", ctx),
        inertia_yy=optional_quantity_field(data, "inertia_yy", "inertia", ctx),
        leg_base=optional_quantity_field(data, "leg_base", "length", ctx),
    )


def build_motor(data: Any, ctx: FieldContext, default_name: str = "") -> Motor:
    """A :class:`Motor` from a mapping; ``published`` lists the fields taken from a datasheet or paper."""
    data = check_keys(data, *MOTOR_FIELDS, ctx, "motor")
    published = data.get("published") or []
    field_names = {f.name for f in dataclasses.fields(Motor)}
    if not isinstance(published, list) or not all(isinstance(p, str) for p in published):
        raise ProfileError(
            f"expected a list of field names, got {published!r}", source=ctx.source, key=ctx.key("published")
        )
    for item in published:
        if item not in field_names:
            close = difflib.get_close_matches(item, sorted(field_names), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise ProfileError(f"unknown motor field {item!r}{hint}", source=ctx.source, key=ctx.key("published"))
    return Motor(
        name=text_field(data, "name", ctx, default_name),
        stall_torque=quantity_field(data, "stall_torque", "torque", ctx),
        no_load_speed=quantity_field(data, "no_load_speed", "angular_velocity", ctx),
        voltage=quantity_field(data, "voltage", "voltage", ctx),
        rated_voltage=optional_quantity_field(data, "rated_voltage", "voltage", ctx),
        gear_ratio=None if data.get("gear_ratio") is None else number_field(data, "gear_ratio", ctx, strict=True),
        gearbox_efficiency=None if data.get("gearbox_efficiency") is None else efficiency_field(data, ctx),
        stall_current=optional_quantity_field(data, "stall_current", "current", ctx),
        mass=optional_quantity_field(data, "mass", "mass", ctx),
        line=text_field(data, "line", ctx),
        source=text_field(data, "source", ctx),
        published=tuple(published),
        assumed_stall_current=optional_quantity_field(data, "assumed_stall_current", "current", ctx),
    )


BATTERY_KEYS = (
    ("internal_resistance",),
    ("name", "voltage", "capacity", "source", "description", "published", "assumed", "notes"),
)
CONTROLLER_KEYS = (
    ("kind",),
    (
        "name",
        "kp",
        "ki",
        "kd",
        "tolerance",
        "period",
        "amplitude",
        "centre",
        "current_limit",
        "battery",
        "source",
        "description",
        "notes",
    ),
)
CONTROLLER_QUANTITIES = {
    "kp": "proportional_gain",
    "ki": "integral_gain",
    "kd": "derivative_gain",
    "tolerance": "angle",
    "period": "time",
    "amplitude": "angle",
    "centre": "angle",
    "current_limit": "current",
}


def build_battery(data: Any, ctx: FieldContext, default_name: str = "") -> Battery:
    """A :class:`Battery` from a mapping (``internal_resistance``; optional ``voltage``, ``capacity``)."""
    data = check_keys(data, *BATTERY_KEYS, ctx, "battery")
    fields = ("voltage", "internal_resistance", "capacity")
    return Battery(
        name=text_field(data, "name", ctx, default_name),
        voltage=optional_quantity_field(data, "voltage", "voltage", ctx),
        internal_resistance=quantity_field(data, "internal_resistance", "resistance", ctx, positive=False),
        capacity=optional_quantity_field(data, "capacity", "charge", ctx),
        source=text_field(data, "source", ctx),
        published=field_list(data, "published", fields, ctx),
        assumed=field_list(data, "assumed", fields, ctx),
    )


BatteryResolver = Callable[[Any, FieldContext], Battery]
"""How :func:`build_controller` turns its ``battery`` reference (a profile name, a path or an inline mapping,
read in the controller's context) into a :class:`Battery`: the loader passes its
:func:`~tailright.profiles.load.resolve_component` on its search path, so the builders never import the loader."""


def build_controller(
    data: Any, ctx: FieldContext, default_name: str = "", *, resolve_battery: BatteryResolver
) -> Controller:
    """A :class:`Controller` from a mapping (``kind``: open-loop, swing or reflex; gains with their units)."""
    data = check_keys(data, *CONTROLLER_KEYS, ctx, "controller")
    kind = text_field(data, "kind", ctx)
    if kind not in CONTROLLER_KINDS:
        close = difflib.get_close_matches(kind, CONTROLLER_KINDS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ProfileError(
            f"unknown controller kind {kind!r}{hint}; kinds: {', '.join(CONTROLLER_KINDS)}",
            source=ctx.source,
            key=ctx.key("kind"),
        )
    values: dict[str, float | None] = {}
    for key, dimension in CONTROLLER_QUANTITIES.items():
        if data.get(key) is None:
            values[key] = None
        elif dimension == "angle":
            path = f"controller.{key}"
            values[key] = parse_parameter_quantity(path, data[key], source=ctx.source, key=ctx.key(key))
        else:
            values[key] = quantity_field(data, key, dimension, ctx, positive=False)
    battery = None
    if data.get("battery") is not None:
        battery = resolve_battery(data["battery"], ctx)
    controller = Controller(
        name=text_field(data, "name", ctx, default_name),
        kind=kind,
        battery=battery,
        source=text_field(data, "source", ctx),
        **values,
    )
    probe = Robot(
        "probe", Body(1, 1, 1, 1), Shell(1, 1), Tail(1, 1, 1, 0), Motor("probe", 1, 1, 1), controller=controller
    )
    try:
        validate_drive(probe)
    except ProfileError as exc:
        raise ProfileError(exc.message, source=ctx.source, key=_local_key(ctx, exc.key)) from None
    return controller


def _local_key(ctx: FieldContext, key: str | None) -> str | None:
    """A ``controller.kp``/``battery.voltage`` key as it reads in the file being loaded."""
    if key is None:
        return ctx.prefix or None
    leaf = key.split(".", 1)[1] if "." in key else key
    return ctx.key(leaf)


def build_surface(data: Any, ctx: FieldContext, default_name: str = "") -> Surface:
    """A :class:`Surface` from a mapping (``mu_body``, ``mu_tail``: non-negative numbers; optional
    ``slope``, an angle with its unit, default 0)."""
    data = check_keys(data, *SURFACE_KEYS, ctx, "surface")
    source = text_field(data, "source", ctx)
    measurement = text_field(data, "measurement", ctx)
    if measurement:
        source = f"{source}; {measurement}" if source else measurement
    slope = 0.0
    if data.get("slope") is not None:
        slope = parse_parameter_quantity("surface.slope", data["slope"], source=ctx.source, key=ctx.key("slope"))
        if not (math.isfinite(slope) and abs(slope) < 0.5 * math.pi):
            raise ProfileError(
                f"expected a slope between -90 deg and 90 deg, got {data['slope']!r}",
                source=ctx.source,
                key=ctx.key("slope"),
            )
    terrain = {
        name: 0.0
        if data.get(name) is None
        else parse_parameter_quantity(f"surface.{name}", data[name], source=ctx.source, key=ctx.key(name))
        for name in ("roughness", "roughness_length")
    }
    terrain["terrain_seed"] = 0.0 if data.get("terrain_seed") is None else number_field(data, "terrain_seed", ctx)
    validate_terrain(**terrain, source=ctx.source, prefix=ctx.key(""))
    assumed = data.get("assumed") or []
    if not (isinstance(assumed, list) and all(isinstance(a, str) and a in TERRAIN_KEYS for a in assumed)):
        raise ProfileError(
            f"expected a list of the rough ground's keys ({', '.join(TERRAIN_KEYS)}), got {assumed!r}",
            source=ctx.source,
            key=ctx.key("assumed"),
        )
    return Surface(
        name=text_field(data, "name", ctx, default_name),
        mu_body=number_field(data, "mu_body", ctx),
        mu_tail=number_field(data, "mu_tail", ctx),
        slope=slope,
        **terrain,
        assumed=tuple(assumed),
        description=text_field(data, "description", ctx),
        source=source,
    )
