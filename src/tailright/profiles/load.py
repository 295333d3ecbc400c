"""YAML hardware profiles -> frozen SI dataclasses.

This module is the only place that reads profile files. Every dimensional value
in a profile carries its unit (``mass: 76.7 g``) and is parsed once, here, into
an SI float; dimensionless values (friction, gear ratio, efficiency) are plain
numbers. Bad input raises :class:`~tailright.errors.ProfileError` whose text is
one line naming the file and the key (``robots/x.yaml: tail.inertia: expected
mass*length^2, got '583 g'``).

Profiles are found by name or by path:

* a *path* is anything containing a path separator or ending in ``.yaml`` /
  ``.yml`` (``./my-robot.yaml``); relative references inside a file are
  resolved against that file's folder;
* a *name* (``velociroach``, ``wood``) is looked up, first match wins, in

  1. the ``profiles_dirs`` given by the caller (``--profiles DIR``, in order),
  2. the folders of the ``TAILRIGHT_PROFILES`` variable (``os.pathsep``-separated),
  3. the shipped ``configs/`` folder (:func:`shipped_configs_dir`).

Every profile folder has the layout of ``configs/``: ``robots/``, ``shells/``,
``tails/``, ``motors/``, ``surfaces/``, ``controllers/`` and ``batteries/`` (folder
``<kind>s/``, ``batteries/`` for batteries), each holding ``*.yaml`` files. A
shell, tail or robot file holds one profile named by its ``name:`` key (default:
the file stem). A motor file holds one motor, or a catalog (``motors:`` list with
shared ``defaults:``). A surface file holds one surface, or several under
``surfaces:`` keyed by name (``configs/surfaces/paper.yaml``).

Only ``yaml.safe_load``-level YAML is accepted: a tag that would construct a
Python object (``!!python/object``) is refused with the key it sits on.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tailright.errors import ProfileError, TailrightInputError
from tailright.profiles.schema import (
    COMPONENTS,
    CONTROLLER_KINDS,
    PARAMETER_PATHS,
    Battery,
    Body,
    Controller,
    Motor,
    Robot,
    Shell,
    Surface,
    Tail,
    validate,
    validate_terrain,
    with_component,
    with_parameters,
)

KINDS: tuple[str, ...] = ("robot", "shell", "tail", "motor", "surface", "controller", "battery")
"""Profile kinds; each lives in the ``<kind>s/`` sub-folder of a profile folder."""

ENV_VAR = "TAILRIGHT_PROFILES"
"""Environment variable with extra profile folders, separated by ``os.pathsep``."""

PathLike = str | os.PathLike[str]


# ------------------------------------------------------------------------------------
# Where profiles live


def shipped_configs_dir() -> Path:
    """The folder of shipped profiles.

    An installed wheel carries them inside the package (``tailright/configs``,
    copied there by ``setup.py``'s ``build_py``); a source checkout or an editable
    install uses the repository's top-level ``configs/``.
    """
    package_dir = Path(__file__).resolve().parent.parent
    installed = package_dir / "configs"
    if installed.is_dir():
        return installed
    return package_dir.parent.parent / "configs"


def search_dirs(profiles_dirs: Iterable[PathLike] | None = None) -> list[tuple[Path, str]]:
    """Profile folders in search order, each with its origin (``"user"`` or ``"shipped"``).

    ``profiles_dirs`` (``--profiles``) come first, then ``TAILRIGHT_PROFILES``,
    then the shipped folder. A user folder that does not exist is an error.
    """
    dirs: list[tuple[Path, str]] = []
    for raw in profiles_dirs or ():
        path = Path(raw).expanduser()
        if not path.is_dir():
            raise ProfileError(f"profile folder {str(raw)!r} does not exist", source="--profiles")
        dirs.append((path, "user"))
    for raw in os.environ.get(ENV_VAR, "").split(os.pathsep):
        if not raw.strip():
            continue
        path = Path(raw.strip()).expanduser()
        if not path.is_dir():
            raise ProfileError(f"profile folder {raw!r} does not exist", source=ENV_VAR)
        dirs.append((path, "user"))
    dirs.append((shipped_configs_dir(), "shipped"))
    return dirs


def is_path_reference(name_or_path: PathLike) -> bool:
    """True when ``name_or_path`` names a file rather than a profile."""
    text = os.fspath(name_or_path)
    return "/" in text or os.sep in text or text.endswith((".yaml", ".yml"))


# ------------------------------------------------------------------------------------
# YAML reading


def display_path(path: Path) -> str:
    """A short, readable form of ``path`` for error messages (relative to the cwd when inside it)."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def read_yaml(path: Path, key_prefix: str = "") -> dict[str, Any]:
    """Read a profile file with ``yaml.safe_load`` semantics; the top level must be a mapping.

    ``key_prefix`` (``tail``) names keys in errors as parameter paths (``tail.mass``); it is
    not applied to collection files (``motors:``, ``surfaces:``).
    """
    import yaml

    source = display_path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ProfileError("no such file", source=source) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ProfileError(f"cannot read the file: {exc}", source=source) from None
    try:
        root = compose_yaml(text)
    except yaml.MarkedYAMLError as exc:
        raise ProfileError(_yaml_error_text(exc), source=source) from None
    except yaml.YAMLError as exc:
        raise ProfileError(f"malformed YAML: {exc}", source=source) from None
    if root is None:
        raise ProfileError("the file is empty", source=source)
    if isinstance(root, yaml.MappingNode) and any(k.value in ("motors", "surfaces") for k, _ in root.value):
        key_prefix = ""
    _check_nodes(root, key_prefix, source)
    try:
        data = yaml.SafeLoader("").construct_document(root)  # what yaml.safe_load builds from the same nodes
    except yaml.YAMLError as exc:
        raise ProfileError(f"malformed YAML: {exc}", source=source) from None
    if not isinstance(data, dict):
        raise ProfileError(f"expected a mapping of keys at the top level, got {type(data).__name__}", source=source)
    return data


def compose_yaml(text: str) -> Any:
    """The YAML node tree of ``text``, as ``yaml.compose(text, Loader=yaml.SafeLoader)`` makes it.

    Parsed by libyaml when PyYAML has it (``yaml.CSafeLoader``: the same resolver, so the same nodes,
    ten times faster: a sweep reads a dozen profile files); a text libyaml refuses is parsed again by
    the pure-Python parser, whose error messages the tools report.
    """
    import yaml

    fast = getattr(yaml, "CSafeLoader", None)
    if fast is not None:
        try:
            return yaml.compose(text, Loader=fast)
        except yaml.YAMLError:
            pass
    return yaml.compose(text, Loader=yaml.SafeLoader)


def _yaml_error_text(exc: Any) -> str:
    mark = exc.problem_mark or exc.context_mark
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    problem = exc.problem or exc.context or "syntax error"
    return f"malformed YAML{where}: {problem}"


_SAFE_TAG_PREFIX = "tag:yaml.org,2002:"
_SAFE_TAGS = {
    _SAFE_TAG_PREFIX + t
    for t in (
        "str",
        "int",
        "float",
        "bool",
        "null",
        "map",
        "seq",
        "timestamp",
        "binary",
        "omap",
        "pairs",
        "set",
        "merge",
    )
}


def _check_nodes(node: Any, key: str, source: str) -> None:
    """Refuse object-constructing tags and duplicate keys, naming the key they sit on."""
    import yaml

    if node.tag not in _SAFE_TAGS:
        tag = node.tag.replace(_SAFE_TAG_PREFIX, "!!")
        raise ProfileError(
            f"YAML tag {tag!r} (line {node.start_mark.line + 1}) is refused: profiles are plain data, "
            "tags that construct objects are not allowed",
            source=source,
            key=key or None,
        )
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            name = str(key_node.value)
            child = f"{key}.{name}" if key else name
            if name in seen:
                raise ProfileError(f"duplicate key (line {key_node.start_mark.line + 1})", source=source, key=child)
            seen.add(name)
            _check_nodes(key_node, child, source)
            _check_nodes(value_node, child, source)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            _check_nodes(item, f"{key}[{index}]", source)


# ------------------------------------------------------------------------------------
# Field parsing helpers


@dataclass(frozen=True)
class _Ctx:
    """Where a mapping came from: the file (``source``) and its key prefix (``tail``, ``motors[2]``)."""

    source: str
    prefix: str
    base_dir: Path

    def key(self, leaf: str) -> str:
        return f"{self.prefix}.{leaf}" if self.prefix else leaf

    def child(self, leaf: str) -> _Ctx:
        return dataclasses.replace(self, prefix=self.key(leaf))


def _check_keys(data: Any, required: Sequence[str], optional: Sequence[str], ctx: _Ctx, what: str) -> dict[str, Any]:
    if not isinstance(data, dict):
        raise ProfileError(
            f"expected a mapping for the {what}, got {type(data).__name__} {data!r}",
            source=ctx.source,
            key=ctx.prefix or None,
        )
    allowed = [*required, *optional]
    for key in data:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; allowed keys: {', '.join(allowed)}"
            raise ProfileError(f"unknown key for a {what}{hint}", source=ctx.source, key=ctx.key(str(key)))
    for key in required:
        if key not in data:
            raise ProfileError(f"missing key for a {what}", source=ctx.source, key=ctx.key(key))
    return data


def _quantity(data: dict[str, Any], key: str, dimension: str, ctx: _Ctx, *, positive: bool = True) -> float:
    from tailright.units import parse_quantity

    value = parse_quantity(data[key], dimension, source=ctx.source, key=ctx.key(key))
    if not math.isfinite(value):
        raise ProfileError(f"expected a finite value, got {data[key]!r}", source=ctx.source, key=ctx.key(key))
    if positive and not value > 0:
        raise ProfileError(f"expected a positive {dimension}, got {data[key]!r}", source=ctx.source, key=ctx.key(key))
    return value


def _optional_quantity(data: dict[str, Any], key: str, dimension: str, ctx: _Ctx) -> float | None:
    return None if data.get(key) is None else _quantity(data, key, dimension, ctx)


def _optional_offset(data: dict[str, Any], key: str, ctx: _Ctx) -> float:
    """An optional length of any sign (a pivot offset), 0 when absent."""
    return 0.0 if data.get(key) is None else _quantity(data, key, "length", ctx, positive=False)


def _is_bare_number(value: Any) -> bool:
    from tailright.units import split_quantity

    if isinstance(value, bool):
        return False
    if isinstance(value, (int, float)):
        return True
    parts = split_quantity(value) if isinstance(value, str) else None
    return parts is not None and parts[1] == ""


def parse_parameter_quantity(path: str, value: Any, *, source: str | None = None, key: str | None = None) -> float:
    """The SI value of a dimensional parameter path (``--set``, a sweep's ``set:`` and axes, a profile key).

    The unit goes inside the value. An angle needs its unit too (``surface.slope=10deg``): a bare
    number would be radians, and nobody means 10 rad by a slope of 10.
    """
    from tailright.units import EXAMPLE_UNITS, parse_quantity

    dimension, _ = PARAMETER_PATHS[path]
    assert dimension is not None, f"{path} is dimensionless"
    if dimension == "angle" and _is_bare_number(value):
        raise ProfileError(
            f"expected an angle with a unit, e.g. '{value} {EXAMPLE_UNITS['angle']}', got the bare number {value!r}",
            source=source,
            key=key or path,
        )
    return parse_quantity(value, dimension, source=source, key=key or path)


def _number(data: dict[str, Any], key: str, ctx: _Ctx, *, minimum: float = 0.0, strict: bool = False) -> float:
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ProfileError(
            f"expected a plain number (dimensionless), got {value!r}", source=ctx.source, key=ctx.key(key)
        )
    value = float(value)
    if not math.isfinite(value) or value < minimum or (strict and value == minimum):
        bound = f"greater than {minimum:g}" if strict else f"at least {minimum:g}"
        raise ProfileError(f"expected a number {bound}, got {data[key]!r}", source=ctx.source, key=ctx.key(key))
    return value


def _text(data: dict[str, Any], key: str, ctx: _Ctx, default: str = "") -> str:
    value = data.get(key, default)
    if value is None:
        return default
    if not isinstance(value, (str, int, float)) or isinstance(value, bool):
        raise ProfileError(f"expected text, got {value!r}", source=ctx.source, key=ctx.key(key))
    return str(value).strip()


# ------------------------------------------------------------------------------------
# Builders: mapping -> dataclass

_SHELL_KEYS = (("major_radius", "minor_radius"), ("offset", "name", "source", "description"))
_TAIL_KEYS = (("mass", "inertia", "length", "com_distance"), ("pivot_x", "pivot_y", "name", "source", "description"))
_BODY_KEYS = (("mass", "inertia", "width", "height"), ("leg_span", "leg_height", "source"))
_ROBOT_KEYS = (("body", "shell", "tail", "motor"), ("name", "source", "description", "controller", "battery"))
_MOTOR_FIELDS = (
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
_MOTOR_REF_KEYS = (("profile",), ("name", "voltage", "gear_ratio", "gearbox_efficiency"))
_SURFACE_KEYS = (
    ("mu_body", "mu_tail"),
    ("slope", "roughness", "roughness_length", "terrain_seed", "assumed", "name", "description", "source",
     "measurement"),
)


def build_shell(data: Any, ctx: _Ctx, default_name: str = "") -> Shell:
    """A :class:`Shell` from a mapping (``major_radius``, ``minor_radius``, ``offset``)."""
    data = _check_keys(data, *_SHELL_KEYS, ctx, "shell")
    return Shell(
        major_radius=_quantity(data, "major_radius", "length", ctx),
        minor_radius=_quantity(data, "minor_radius", "length", ctx),
        offset=_quantity(data, "offset", "length", ctx, positive=False) if data.get("offset") is not None else 0.0,
        name=_text(data, "name", ctx, default_name),
        source=_text(data, "source", ctx),
    )


def build_tail(data: Any, ctx: _Ctx, default_name: str = "") -> Tail:
    """A :class:`Tail` from a mapping; the C.o.M. must lie on the tail."""
    data = _check_keys(data, *_TAIL_KEYS, ctx, "tail")
    tail = Tail(
        mass=_quantity(data, "mass", "mass", ctx),
        inertia=_quantity(data, "inertia", "inertia", ctx),
        length=_quantity(data, "length", "length", ctx),
        com_distance=_quantity(data, "com_distance", "length", ctx, positive=False),
        pivot_x=_optional_offset(data, "pivot_x", ctx),
        pivot_y=_optional_offset(data, "pivot_y", ctx),
        name=_text(data, "name", ctx, default_name),
        source=_text(data, "source", ctx),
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


def build_body(data: Any, ctx: _Ctx) -> Body:
    """A :class:`Body` from a mapping (``mass``, ``inertia``, ``width``, ``height``; optional
    ``leg_span``, default ``width``, and ``leg_height``, default ``height / 2``)."""
    data = _check_keys(data, *_BODY_KEYS, ctx, "body")
    return Body(
        mass=_quantity(data, "mass", "mass", ctx),
        inertia=_quantity(data, "inertia", "inertia", ctx),
        width=_quantity(data, "width", "length", ctx),
        height=_quantity(data, "height", "length", ctx),
        leg_span=_optional_quantity(data, "leg_span", "length", ctx),
        leg_height=_optional_quantity(data, "leg_height", "length", ctx),
    )


def build_motor(data: Any, ctx: _Ctx, default_name: str = "") -> Motor:
    """A :class:`Motor` from a mapping; ``published`` lists the fields taken from a datasheet or paper."""
    data = _check_keys(data, *_MOTOR_FIELDS, ctx, "motor")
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
        name=_text(data, "name", ctx, default_name),
        stall_torque=_quantity(data, "stall_torque", "torque", ctx),
        no_load_speed=_quantity(data, "no_load_speed", "angular_velocity", ctx),
        voltage=_quantity(data, "voltage", "voltage", ctx),
        rated_voltage=_optional_quantity(data, "rated_voltage", "voltage", ctx),
        gear_ratio=None if data.get("gear_ratio") is None else _number(data, "gear_ratio", ctx, strict=True),
        gearbox_efficiency=None if data.get("gearbox_efficiency") is None else _efficiency(data, ctx),
        stall_current=_optional_quantity(data, "stall_current", "current", ctx),
        mass=_optional_quantity(data, "mass", "mass", ctx),
        line=_text(data, "line", ctx),
        source=_text(data, "source", ctx),
        published=tuple(published),
        assumed_stall_current=_optional_quantity(data, "assumed_stall_current", "current", ctx),
    )


_BATTERY_KEYS = (
    ("internal_resistance",),
    ("name", "voltage", "capacity", "source", "description", "published", "assumed", "notes"),
)
_CONTROLLER_KEYS = (
    ("kind",),
    (
        "name", "kp", "ki", "kd", "tolerance", "period", "amplitude", "centre", "current_limit",
        "battery", "source", "description", "notes",
    ),
)
_CONTROLLER_QUANTITIES = {
    "kp": "proportional_gain",
    "ki": "integral_gain",
    "kd": "derivative_gain",
    "tolerance": "angle",
    "period": "time",
    "amplitude": "angle",
    "centre": "angle",
    "current_limit": "current",
}


def _field_list(data: dict[str, Any], key: str, fields: Sequence[str], ctx: _Ctx) -> tuple[str, ...]:
    """A ``published:``/``assumed:`` list of field names."""
    items = data.get(key) or []
    if not isinstance(items, list) or not all(isinstance(p, str) for p in items):
        raise ProfileError(f"expected a list of field names, got {items!r}", source=ctx.source, key=ctx.key(key))
    for item in items:
        if item not in fields:
            close = difflib.get_close_matches(item, fields, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; fields: {', '.join(fields)}"
            raise ProfileError(f"unknown field {item!r}{hint}", source=ctx.source, key=ctx.key(key))
    return tuple(items)


def build_battery(data: Any, ctx: _Ctx, default_name: str = "") -> Battery:
    """A :class:`Battery` from a mapping (``internal_resistance``; optional ``voltage``, ``capacity``)."""
    data = _check_keys(data, *_BATTERY_KEYS, ctx, "battery")
    fields = ("voltage", "internal_resistance", "capacity")
    return Battery(
        name=_text(data, "name", ctx, default_name),
        voltage=_optional_quantity(data, "voltage", "voltage", ctx),
        internal_resistance=_quantity(data, "internal_resistance", "resistance", ctx, positive=False),
        capacity=_optional_quantity(data, "capacity", "charge", ctx),
        source=_text(data, "source", ctx),
        published=_field_list(data, "published", fields, ctx),
        assumed=_field_list(data, "assumed", fields, ctx),
    )


def build_controller(
    data: Any, ctx: _Ctx, default_name: str = "", profiles_dirs: Sequence[PathLike] | None = None
) -> Controller:
    """A :class:`Controller` from a mapping (``kind``: open-loop, swing or reflex; gains with their units)."""
    data = _check_keys(data, *_CONTROLLER_KEYS, ctx, "controller")
    kind = _text(data, "kind", ctx)
    if kind not in CONTROLLER_KINDS:
        close = difflib.get_close_matches(kind, CONTROLLER_KINDS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise ProfileError(
            f"unknown controller kind {kind!r}{hint}; kinds: {', '.join(CONTROLLER_KINDS)}",
            source=ctx.source, key=ctx.key("kind"),
        )
    values: dict[str, float | None] = {}
    for key, dimension in _CONTROLLER_QUANTITIES.items():
        if data.get(key) is None:
            values[key] = None
        elif dimension == "angle":
            path = f"controller.{key}"
            values[key] = parse_parameter_quantity(path, data[key], source=ctx.source, key=ctx.key(key))
        else:
            values[key] = _quantity(data, key, dimension, ctx, positive=False)
    battery = None
    if data.get("battery") is not None:
        battery = _component("battery", data["battery"], ctx, profiles_dirs)
    controller = Controller(
        name=_text(data, "name", ctx, default_name), kind=kind, battery=battery, source=_text(data, "source", ctx),
        **values,
    )
    from tailright.profiles.schema import Body, Robot, Shell, Tail, validate_drive

    probe = Robot("probe", Body(1, 1, 1, 1), Shell(1, 1), Tail(1, 1, 1, 0), Motor("probe", 1, 1, 1),
                  controller=controller)
    try:
        validate_drive(probe)
    except ProfileError as exc:
        raise ProfileError(exc.message, source=ctx.source, key=_local_key(ctx, exc.key)) from None
    return controller


def _local_key(ctx: _Ctx, key: str | None) -> str | None:
    """A ``controller.kp``/``battery.voltage`` key as it reads in the file being loaded."""
    if key is None:
        return ctx.prefix or None
    leaf = key.split(".", 1)[1] if "." in key else key
    return ctx.key(leaf)


def _efficiency(data: dict[str, Any], ctx: _Ctx) -> float:
    value = _number(data, "gearbox_efficiency", ctx, strict=True)
    if value > 1:
        raise ProfileError(
            f"expected an efficiency in (0, 1], got {value!r}", source=ctx.source, key=ctx.key("gearbox_efficiency")
        )
    return value


_TERRAIN_KEYS = ("roughness", "roughness_length", "terrain_seed")


def build_surface(data: Any, ctx: _Ctx, default_name: str = "") -> Surface:
    """A :class:`Surface` from a mapping (``mu_body``, ``mu_tail``: non-negative numbers; optional
    ``slope``, an angle with its unit, default 0)."""
    data = _check_keys(data, *_SURFACE_KEYS, ctx, "surface")
    source = _text(data, "source", ctx)
    measurement = _text(data, "measurement", ctx)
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
        name: 0.0 if data.get(name) is None
        else parse_parameter_quantity(f"surface.{name}", data[name], source=ctx.source, key=ctx.key(name))
        for name in ("roughness", "roughness_length")
    }
    terrain["terrain_seed"] = 0.0 if data.get("terrain_seed") is None else _number(data, "terrain_seed", ctx)
    validate_terrain(**terrain, source=ctx.source, prefix=ctx.key(""))
    assumed = data.get("assumed") or []
    if not (isinstance(assumed, list) and all(isinstance(a, str) and a in _TERRAIN_KEYS for a in assumed)):
        raise ProfileError(
            f"expected a list of the rough ground's keys ({', '.join(_TERRAIN_KEYS)}), got {assumed!r}",
            source=ctx.source,
            key=ctx.key("assumed"),
        )
    return Surface(
        name=_text(data, "name", ctx, default_name),
        mu_body=_number(data, "mu_body", ctx),
        mu_tail=_number(data, "mu_tail", ctx),
        slope=slope,
        **terrain,
        assumed=tuple(assumed),
        description=_text(data, "description", ctx),
        source=source,
    )


# ------------------------------------------------------------------------------------
# Index of named profiles


@dataclass(frozen=True)
class ProfileEntry:
    """One named profile found in a profile folder."""

    kind: str
    name: str
    path: Path
    origin: str
    """``"user"`` or ``"shipped"``."""
    source: str = ""
    """The citation the profile gives (paper table, datasheet)."""
    description: str = ""
    shadowed: bool = False
    """True when a profile of the same kind and name earlier in the search path hides this one."""
    error: str = ""
    """Why the file cannot be read (one line, naming the file and key); ``""`` for a readable profile.

    A broken file is listed under its file stem, and is an error only when that profile is
    the one asked for (:func:`find_profile`); lookups of other names skip it."""

    @property
    def broken(self) -> bool:
        """True when the file could not be read or indexed (see :attr:`error`)."""
        return bool(self.error)


def _entries_in_file(kind: str, path: Path, origin: str) -> list[ProfileEntry]:
    """The profiles a file holds, or one broken entry (named by the file stem) when it cannot be read."""
    try:
        return list(_read_entries(kind, path, origin))
    except ProfileError as exc:
        return [ProfileEntry(kind, path.stem, path, origin, error=str(exc))]


def _read_entries(kind: str, path: Path, origin: str) -> Iterator[ProfileEntry]:
    data = read_yaml(path)
    source = display_path(path)
    file_source = str(data.get("source", "") or "")
    if kind == "surface" and "surfaces" in data:
        surfaces = data["surfaces"]
        if not isinstance(surfaces, dict):
            raise ProfileError("expected a mapping of surface names", source=source, key="surfaces")
        for name, item in surfaces.items():
            item = item if isinstance(item, dict) else {}
            yield ProfileEntry(
                kind,
                str(name),
                path,
                origin,
                str(item.get("source") or file_source),
                str(item.get("description") or ""),
            )
    elif kind == "motor" and "motors" in data:
        motors = data["motors"]
        if not isinstance(motors, list):
            raise ProfileError("expected a list of motors", source=source, key="motors")
        for index, item in enumerate(motors):
            if not isinstance(item, dict) or not item.get("name"):
                raise ProfileError("every catalog motor needs a name", source=source, key=f"motors[{index}].name")
            yield ProfileEntry(
                kind,
                str(item["name"]),
                path,
                origin,
                str(item.get("source") or file_source),
                str(item.get("description") or data.get("description") or ""),
            )
    else:
        yield ProfileEntry(
            kind, str(data.get("name") or path.stem), path, origin, file_source, str(data.get("description", "") or "")
        )


def list_profiles(profiles_dirs: Iterable[PathLike] | None = None, kind: str | None = None) -> list[ProfileEntry]:
    """Every profile of every kind (or of ``kind``) in search order, user folders first.

    A profile hidden by an earlier one of the same kind and name is listed with
    ``shadowed=True``. A file that cannot be read is listed once, under its file stem, with
    its :attr:`~ProfileEntry.error`; it never stops the listing.
    """
    kinds = KINDS if kind is None else (kind,)
    entries: list[ProfileEntry] = []
    seen: set[tuple[str, str]] = set()
    for directory, origin in search_dirs(profiles_dirs):
        for k in kinds:
            folder = directory / folder_of(k)
            if not folder.is_dir():
                continue
            for path in sorted([*folder.glob("*.yaml"), *folder.glob("*.yml")]):
                for entry in _entries_in_file(k, path, origin):
                    shadowed = (k, entry.name) in seen
                    seen.add((k, entry.name))
                    entries.append(dataclasses.replace(entry, shadowed=shadowed))
    return entries


def find_profile(kind: str, name: str, profiles_dirs: Iterable[PathLike] | None = None) -> ProfileEntry:
    """The first profile of ``kind`` called ``name`` in the search path; an error lists the known ones.

    A file that cannot be read is an error only when it is the one asked for (its stem is
    ``name`` and nothing earlier in the search path is called so); otherwise it is left out
    of the lookup and of the suggestions.
    """
    entries = [e for e in list_profiles(profiles_dirs, kind) if not e.shadowed]
    for entry in entries:
        if entry.name == name:
            return entry  # a broken one raises its own error when it is loaded
    raise ProfileError(
        _unknown_name_message(
            f"{kind} profile", name, [e.name for e in entries if not e.broken], entries, f"known {folder_of(kind)}"
        ),
        key=f"--{kind}" if kind in ("robot", "surface") else kind,
    )


def _unknown_name_message(
    what: str, name: str, known: Sequence[str], entries: Sequence[ProfileEntry], known_label: str
) -> str:
    """``unknown tail profile 'x'; did you mean 'y'? known tails: ...``, naming unreadable files last."""
    close = difflib.get_close_matches(name, known, n=1)
    hint = f"did you mean {close[0]!r}? " if close else ""
    broken = [display_path(e.path) for e in entries if e.broken]
    unreadable = f" (unreadable, see tailright profiles list: {', '.join(broken)})" if broken else ""
    return f"unknown {what} {name!r}; {hint}{known_label}: {', '.join(known) or '(none)'}{unreadable}"


# ------------------------------------------------------------------------------------
# Loading by kind


def _load_from_file(kind: str, path: Path, name: str | None, profiles_dirs: Sequence[PathLike] | None) -> Any:
    """Build the profile of ``kind`` named ``name`` (or the only one) in ``path``."""
    # Keys are reported as parameter paths: ``tail.inertia`` in a tail file, ``body.mass`` in a robot.
    prefix = "" if kind == "robot" else kind
    data = read_yaml(path, prefix)
    ctx = _Ctx(display_path(path), prefix, path.parent)
    if kind == "surface" and "surfaces" in data:
        return _pick_from_collection(data, "surfaces", path, name, ctx, profiles_dirs)
    if kind == "motor" and "motors" in data:
        return _pick_from_collection(data, "motors", path, name, ctx, profiles_dirs)
    default_name = path.stem
    if kind == "robot":
        return _build_robot(data, ctx, default_name, profiles_dirs)
    if kind == "controller":
        return build_controller(data, ctx, default_name, profiles_dirs)
    builder = {
        "shell": build_shell, "tail": build_tail, "motor": build_motor, "surface": build_surface,
        "battery": build_battery,
    }[kind]
    return builder(data, ctx, default_name)


def _pick_from_collection(
    data: dict[str, Any], key: str, path: Path, name: str | None, ctx: _Ctx, profiles_dirs: Sequence[PathLike] | None
) -> Any:
    top = _Ctx(ctx.source, "", ctx.base_dir)
    _check_keys(
        data,
        (key,),
        ("source", "description", "measurement", "defaults", "line", "notes"),
        top,
        f"{key[:-1]} collection",
    )
    file_source = _text(data, "source", ctx)
    if key == "surfaces":
        items = data["surfaces"]
        if not isinstance(items, dict):
            raise ProfileError("expected a mapping of surface names", source=ctx.source, key="surfaces")
        names = [str(n) for n in items]
        if name is None:
            if len(names) != 1:
                raise ProfileError(
                    f"the file holds {len(names)} surfaces ({', '.join(names)}); "
                    "name one with --surface NAME --profiles DIR",
                    source=ctx.source,
                    key="surfaces",
                )
            name = names[0]
        defaults = data.get("defaults") or {}
        if not isinstance(defaults, dict):
            raise ProfileError("expected a mapping of default surface fields", source=ctx.source, key="defaults")
        item = {**defaults, **items[name]} if isinstance(items[name], dict) else items[name]
        if isinstance(item, dict):
            item.setdefault("source", file_source)
            if data.get("measurement") and "measurement" not in item:
                item["measurement"] = data["measurement"]
        return build_surface(item, _Ctx(ctx.source, f"surfaces.{name}", ctx.base_dir), name)
    motors = data["motors"]
    if not isinstance(motors, list) or not all(isinstance(m, dict) for m in motors):
        raise ProfileError("expected a list of motor mappings", source=ctx.source, key="motors")
    if not all(m.get("name") for m in motors):
        raise ProfileError("every catalog motor needs a name", source=ctx.source, key="motors")
    defaults = data.get("defaults") or {}
    if not isinstance(defaults, dict):
        raise ProfileError("expected a mapping of default motor fields", source=ctx.source, key="defaults")
    names = [str(m.get("name")) for m in motors]
    if name is None:
        if len(names) != 1:
            raise ProfileError(
                f"the file holds {len(names)} motors; name one with --profiles DIR and its name",
                source=ctx.source,
                key="motors",
            )
        name = names[0]
    index = names.index(name)
    merged = {**defaults, **motors[index]}
    merged.setdefault("source", file_source)
    if data.get("line") and "line" not in merged:
        merged["line"] = data["line"]
    return build_motor(merged, _Ctx(ctx.source, f"motors[{index}]", ctx.base_dir), name)


def _build_robot(data: Any, ctx: _Ctx, default_name: str, profiles_dirs: Sequence[PathLike] | None) -> Robot:
    data = _check_keys(data, *_ROBOT_KEYS, ctx, "robot")
    robot = Robot(
        name=_text(data, "name", ctx, default_name),
        body=build_body(data["body"], ctx.child("body")),
        shell=_component("shell", data["shell"], ctx, profiles_dirs),
        tail=_component("tail", data["tail"], ctx, profiles_dirs),
        motor=_component("motor", data["motor"], ctx, profiles_dirs),
        source=_text(data, "source", ctx),
        controller=None if data.get("controller") is None else _component(
            "controller", data["controller"], ctx, profiles_dirs
        ),
        battery=None if data.get("battery") is None else _component("battery", data["battery"], ctx, profiles_dirs),
    )
    validate(robot, source=ctx.source)
    return robot


def _component(kind: str, ref: Any, ctx: _Ctx, profiles_dirs: Sequence[PathLike] | None) -> Any:
    """A robot's shell/tail/motor given by name, by relative path or inline."""
    sub = ctx.child(kind)
    if isinstance(ref, str):
        target = ref.strip()
        try:
            if is_path_reference(target):
                path = Path(target).expanduser()
                return _load_from_file(kind, path if path.is_absolute() else ctx.base_dir / path, None, profiles_dirs)
            return load_profile_of_kind(kind, target, profiles_dirs)
        except ProfileError as exc:
            if exc.source is None:  # an unknown name: say which file referred to it
                raise ProfileError(exc.message, source=ctx.source, key=sub.prefix) from None
            raise
    if isinstance(ref, dict) and kind == "motor" and "profile" in ref:
        return _motor_reference(ref, sub, profiles_dirs)
    if isinstance(ref, dict):
        name = f"{ctx.prefix or 'robot'}-{kind}"
        if kind == "controller":
            return build_controller(ref, sub, name, profiles_dirs)
        builder = {"shell": build_shell, "tail": build_tail, "motor": build_motor, "battery": build_battery}[kind]
        return builder(ref, sub, name)
    raise ProfileError(
        f"expected a {kind} profile name, a path or an inline mapping, got {ref!r}", source=ctx.source, key=sub.prefix
    )


def _motor_reference(ref: dict[str, Any], ctx: _Ctx, profiles_dirs: Sequence[PathLike] | None) -> Motor:
    """``motor: {profile: pololu-hp-6v-30, voltage: 3.7 V, gear_ratio: 50}``: a catalog motor, re-evaluated."""
    ref = _check_keys(ref, *_MOTOR_REF_KEYS, ctx, "motor reference")
    motor = _component(
        "motor", ref["profile"], dataclasses.replace(ctx, prefix=ctx.prefix.rsplit(".", 1)[0]), profiles_dirs
    )
    try:
        if ref.get("gear_ratio") is not None:
            efficiency = None if ref.get("gearbox_efficiency") is None else _efficiency(ref, ctx)
            motor = motor.with_gear_ratio(_number(ref, "gear_ratio", ctx, strict=True), efficiency)
        if ref.get("voltage") is not None:
            motor = motor.at_voltage(_quantity(ref, "voltage", "voltage", ctx))
    except ProfileError as exc:
        raise ProfileError(exc.message, source=ctx.source, key=ctx.prefix) from None
    if ref.get("name"):
        motor = dataclasses.replace(motor, name=_text(ref, "name", ctx))
    return motor


def load_profile_of_kind(kind: str, name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> Any:
    """Load a profile of ``kind`` (one of :data:`KINDS`) by name or path."""
    if kind not in KINDS:
        raise ValueError(f"unknown profile kind {kind!r}")
    if is_path_reference(name_or_path):
        return _load_from_file(kind, Path(name_or_path).expanduser(), None, profiles_dirs)
    entry = find_profile(kind, os.fspath(name_or_path), profiles_dirs)
    return _load_from_file(kind, entry.path, entry.name, profiles_dirs)


def load_robot(name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> Robot:
    """A robot by name (``velociroach``) or path (``./my-robot.yaml``), validated."""
    return load_profile_of_kind("robot", name_or_path, profiles_dirs)


def load_surface(name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> Surface:
    """A surface by name (``wood``, ``loose-rocks``) or path to a one-surface file."""
    return load_profile_of_kind("surface", name_or_path, profiles_dirs)


def load_motor(name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> Motor:
    """A motor by catalog name (``pololu-hp-30``, ``pololu-hp-6v-100``) or path."""
    return load_profile_of_kind("motor", name_or_path, profiles_dirs)


def load_shell(name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> Shell:
    """A shell by name (``velociroach-shell``) or path."""
    return load_profile_of_kind("shell", name_or_path, profiles_dirs)


def load_tail(name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> Tail:
    """A tail by name (``carbon-9cm``) or path."""
    return load_profile_of_kind("tail", name_or_path, profiles_dirs)


def load_controller(name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> Controller:
    """A tail controller by name (``open-loop``, ``swing``, ``reflex``) or path."""
    return load_profile_of_kind("controller", name_or_path, profiles_dirs)


def load_battery(name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> Battery:
    """A battery by name (``lipo-1s-300mah``, ``ideal``) or path."""
    return load_profile_of_kind("battery", name_or_path, profiles_dirs)


def folder_of(kind: str) -> str:
    """The sub-folder of a profile folder that holds profiles of ``kind`` (``batteries`` for batteries)."""
    return "batteries" if kind == "battery" else f"{kind}s"


_KIND_BY_FOLDER = {folder_of(k): k for k in KINDS}


def guess_kind(path: Path) -> str:
    """The kind of the profile file ``path``: from its folder (``robots/``) or from its keys."""
    folder = path.resolve().parent.name
    if folder in _KIND_BY_FOLDER:
        return _KIND_BY_FOLDER[folder]
    data = read_yaml(path)
    for kind, keys in (
        ("robot", {"body"}),
        ("surface", {"surfaces", "mu_body", "mu_tail"}),
        ("motor", {"motors", "stall_torque", "no_load_speed"}),
        ("shell", {"major_radius"}),
        ("tail", {"com_distance", "length"}),
        ("controller", {"kind"}),
        ("battery", {"internal_resistance"}),
    ):
        if keys & set(data):
            return kind
    raise ProfileError(
        "cannot tell what kind of profile this is (robot, shell, tail, motor, surface, controller or battery)",
        source=display_path(path),
    )


def load_any(name_or_path: PathLike, profiles_dirs: Sequence[PathLike] | None = None) -> tuple[str, Any, Path]:
    """``(kind, profile, file)`` for any profile name or path.

    Names are tried as a robot, surface, motor, shell, then tail.
    """
    if is_path_reference(name_or_path):
        path = Path(name_or_path).expanduser()
        kind = guess_kind(path)
        return kind, _load_from_file(kind, path, None, profiles_dirs), path
    name = os.fspath(name_or_path)
    entries = [e for e in list_profiles(profiles_dirs) if not e.shadowed]
    for kind in ("robot", "surface", "motor", "shell", "tail", "controller", "battery"):
        for entry in entries:
            if entry.kind == kind and entry.name == name:  # a broken one raises its own error here
                return kind, _load_from_file(kind, entry.path, entry.name, profiles_dirs), entry.path
    known = sorted({e.name for e in entries if not e.broken})
    raise ProfileError(_unknown_name_message("profile", name, known, entries, "known profiles"), key="NAME")


# ------------------------------------------------------------------------------------
# --set overrides


def parse_override(text: str) -> tuple[str, float | str]:
    """``"tail.length=12cm"`` -> ``("tail.length", 0.12)``: a parameter path and its SI value.

    The unit goes inside the value (spaces optional); ``surface.mu_*`` take plain numbers.
    A robot component (``motor``, ``tail``, ``shell``: :data:`~tailright.profiles.schema.COMPONENTS`)
    takes a profile name or path, returned as text: ``"motor=pololu-hp-6v-30"`` ->
    ``("motor", "pololu-hp-6v-30")`` (loaded by :func:`apply_overrides`). An angle needs its unit
    (``surface.slope=10deg``, :func:`parse_parameter_quantity`).
    """
    if "=" not in text:
        raise TailrightInputError(f"expected PATH=VALUE (e.g. tail.length=12cm), got {text!r}", source="--set")
    path, value = (part.strip() for part in text.split("=", 1))
    if path not in PARAMETER_PATHS and path not in COMPONENTS:
        known = [*COMPONENTS, *PARAMETER_PATHS]
        close = difflib.get_close_matches(path, known, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else f"; known paths: {', '.join(known)}"
        raise TailrightInputError(f"unknown parameter path{hint}", source="--set", key=path or repr(path))
    if not value:
        raise TailrightInputError("missing value after '='", source="--set", key=path)
    if path in COMPONENTS:
        return path, value
    dimension, _ = PARAMETER_PATHS[path]
    if dimension is None:
        try:
            number = float(value)
        except ValueError:
            raise TailrightInputError(
                f"expected a plain number (dimensionless), got {value!r}", source="--set", key=path
            ) from None
        if not math.isfinite(number):
            raise TailrightInputError(f"expected a finite number, got {value!r}", source="--set", key=path)
        return path, number
    return path, parse_parameter_quantity(path, value, source="--set", key=path)


def load_component(
    kind: str, ref: str, profiles_dirs: Sequence[PathLike] | None = None, *, source: str = "--set"
) -> Any:
    """A shell, tail or motor given as a name or a path (``--set motor=...``, a sweep's ``motor`` axis).

    An unknown name is an error naming ``source`` and the component; a file's own errors name the file.
    """
    try:
        return load_profile_of_kind(kind, ref, profiles_dirs)
    except ProfileError as exc:
        if exc.source is None or exc.source == "--profiles":
            raise ProfileError(exc.message, source=source, key=kind) from None
        raise


def apply_overrides(
    robot: Robot,
    surface: Surface,
    overrides: Iterable[str] | None,
    profiles_dirs: Sequence[PathLike] | None = None,
) -> tuple[Robot, Surface]:
    """Apply ``--set PATH=VALUE`` overrides in order and re-validate the result.

    ``motor=NAME|PATH`` (and ``tail=``, ``shell=``) swaps that part of the robot for another
    profile, found in ``profiles_dirs`` like any name (:func:`~tailright.profiles.schema.with_component`:
    a motor swap changes the body mass by the difference of the motor masses). Later
    overrides apply to the new part: ``--set motor=pololu-hp-6v-30 --set motor.voltage=3.7V``.
    """
    values: dict[str, float | str] = {}
    for text in overrides or ():
        path, value = parse_override(text)
        values.pop(path, None)  # a repeated path takes the position of its last occurrence
        values[path] = value
    if not values:
        return robot, surface
    try:
        pending: dict[str, float] = {}
        for path, value in values.items():
            if isinstance(value, str):
                robot, surface = with_parameters(robot, surface, pending, check=False)
                pending = {}
                robot = with_component(robot, path, load_component(path, value, profiles_dirs))
            else:
                pending[path] = value
        return with_parameters(robot, surface, pending)  # validates the whole result once
    except ProfileError as exc:
        if exc.source is None:
            raise ProfileError(exc.message, source="--set", key=exc.key) from None
        raise


__all__ = [
    "ENV_VAR",
    "KINDS",
    "ProfileEntry",
    "apply_overrides",
    "find_profile",
    "folder_of",
    "guess_kind",
    "is_path_reference",
    "list_profiles",
    "load_any",
    "load_battery",
    "load_component",
    "load_controller",
    "load_motor",
    "load_profile_of_kind",
    "load_robot",
    "load_shell",
    "load_surface",
    "load_tail",
    "parse_override",
    "parse_parameter_quantity",
    "read_yaml",
    "search_dirs",
    "shipped_configs_dir",
]
