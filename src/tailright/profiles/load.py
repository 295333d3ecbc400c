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

The package, one module per concept: :mod:`~tailright.profiles.files` (the search path, safe YAML),
:mod:`~tailright.profiles.fields` (reading one key: units, numbers, text),
:mod:`~tailright.profiles.builders` (a mapping -> a dataclass, per kind),
:mod:`~tailright.profiles.index` (the named profiles of the search path), this module (loading by
kind and name, robots and their component references) and :mod:`~tailright.profiles.overrides`
(``--set``, on top of this module). The dataclasses are :mod:`~tailright.profiles.schema`'s, checked by
:mod:`~tailright.profiles.validation`.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from tailright.errors import ProfileError
from tailright.profiles.builders import (
    MOTOR_REF_KEYS,
    ROBOT_KEYS,
    BatteryResolver,
    build_battery,
    build_body,
    build_controller,
    build_motor,
    build_shell,
    build_surface,
    build_tail,
)
from tailright.profiles.fields import (
    FieldContext,
    check_keys,
    efficiency_field,
    number_field,
    parse_parameter_quantity,
    quantity_field,
    text_field,
)
from tailright.profiles.files import (
    ENV_VAR,
    KIND_BY_FOLDER,
    KINDS,
    PathLike,
    display_path,
    folder_of,
    is_path_reference,
    read_yaml,
    search_dirs,
    shipped_configs_dir,
)
from tailright.profiles.index import ProfileEntry, find_profile, list_profiles, unknown_name_message
from tailright.profiles.schema import Battery, Controller, Motor, Robot, Shell, Surface, Tail
from tailright.profiles.validation import validate

# ------------------------------------------------------------------------------------
# Loading by kind


def _load_from_file(kind: str, path: Path, name: str | None, profiles_dirs: Sequence[PathLike] | None) -> Any:
    """Build the profile of ``kind`` named ``name`` (or the only one) in ``path``."""
    # Keys are reported as parameter paths: ``tail.inertia`` in a tail file, ``body.mass`` in a robot.
    prefix = "" if kind == "robot" else kind
    data = read_yaml(path, prefix)
    ctx = FieldContext(display_path(path), prefix, path.parent)
    if kind == "surface" and "surfaces" in data:
        return _pick_from_collection(data, "surfaces", path, name, ctx, profiles_dirs)
    if kind == "motor" and "motors" in data:
        return _pick_from_collection(data, "motors", path, name, ctx, profiles_dirs)
    default_name = path.stem
    if kind == "robot":
        return _build_robot(data, ctx, default_name, profiles_dirs)
    if kind == "controller":
        return build_controller(data, ctx, default_name, resolve_battery=_battery_resolver(profiles_dirs))
    builder = {
        "shell": build_shell,
        "tail": build_tail,
        "motor": build_motor,
        "surface": build_surface,
        "battery": build_battery,
    }[kind]
    return builder(data, ctx, default_name)


def _pick_from_collection(
    data: dict[str, Any],
    key: str,
    path: Path,
    name: str | None,
    ctx: FieldContext,
    profiles_dirs: Sequence[PathLike] | None,
) -> Any:
    top = FieldContext(ctx.source, "", ctx.base_dir)
    check_keys(
        data,
        (key,),
        ("source", "description", "measurement", "defaults", "line", "notes"),
        top,
        f"{key[:-1]} collection",
    )
    file_source = text_field(data, "source", ctx)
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
        return build_surface(item, FieldContext(ctx.source, f"surfaces.{name}", ctx.base_dir), name)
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
    return build_motor(merged, FieldContext(ctx.source, f"motors[{index}]", ctx.base_dir), name)


def _build_robot(data: Any, ctx: FieldContext, default_name: str, profiles_dirs: Sequence[PathLike] | None) -> Robot:
    data = check_keys(data, *ROBOT_KEYS, ctx, "robot")
    robot = Robot(
        name=text_field(data, "name", ctx, default_name),
        body=build_body(data["body"], ctx.child("body")),
        shell=resolve_component("shell", data["shell"], ctx, profiles_dirs),
        tail=resolve_component("tail", data["tail"], ctx, profiles_dirs),
        motor=resolve_component("motor", data["motor"], ctx, profiles_dirs),
        source=text_field(data, "source", ctx),
        controller=None
        if data.get("controller") is None
        else resolve_component("controller", data["controller"], ctx, profiles_dirs),
        battery=None
        if data.get("battery") is None
        else resolve_component("battery", data["battery"], ctx, profiles_dirs),
    )
    validate(robot, source=ctx.source)
    return robot


def resolve_component(kind: str, ref: Any, ctx: FieldContext, profiles_dirs: Sequence[PathLike] | None) -> Any:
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
            return build_controller(ref, sub, name, resolve_battery=_battery_resolver(profiles_dirs))
        builder = {"shell": build_shell, "tail": build_tail, "motor": build_motor, "battery": build_battery}[kind]
        return builder(ref, sub, name)
    raise ProfileError(
        f"expected a {kind} profile name, a path or an inline mapping, got {ref!r}", source=ctx.source, key=sub.prefix
    )


def _battery_resolver(profiles_dirs: Sequence[PathLike] | None) -> BatteryResolver:
    """A controller's ``battery`` reference resolved like a robot's parts, on the same search path."""
    return lambda ref, ctx: resolve_component("battery", ref, ctx, profiles_dirs)


def _motor_reference(ref: dict[str, Any], ctx: FieldContext, profiles_dirs: Sequence[PathLike] | None) -> Motor:
    """``motor: {profile: pololu-hp-6v-30, voltage: 3.7 V, gear_ratio: 50}``: a catalog motor, re-evaluated."""
    ref = check_keys(ref, *MOTOR_REF_KEYS, ctx, "motor reference")
    motor = resolve_component(
        "motor", ref["profile"], dataclasses.replace(ctx, prefix=ctx.prefix.rsplit(".", 1)[0]), profiles_dirs
    )
    try:
        if ref.get("gear_ratio") is not None:
            efficiency = None if ref.get("gearbox_efficiency") is None else efficiency_field(ref, ctx)
            motor = motor.with_gear_ratio(number_field(ref, "gear_ratio", ctx, strict=True), efficiency)
        if ref.get("voltage") is not None:
            motor = motor.at_voltage(quantity_field(ref, "voltage", "voltage", ctx))
    except ProfileError as exc:
        raise ProfileError(exc.message, source=ctx.source, key=ctx.prefix) from None
    if ref.get("name"):
        motor = dataclasses.replace(motor, name=text_field(ref, "name", ctx))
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


def guess_kind(path: Path) -> str:
    """The kind of the profile file ``path``: from its folder (``robots/``) or from its keys."""
    folder = path.resolve().parent.name
    if folder in KIND_BY_FOLDER:
        return KIND_BY_FOLDER[folder]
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
    raise ProfileError(unknown_name_message("profile", name, known, entries, "known profiles"), key="NAME")


__all__ = [
    "ENV_VAR",
    "KINDS",
    "PathLike",
    "ProfileEntry",
    "display_path",
    "find_profile",
    "folder_of",
    "guess_kind",
    "is_path_reference",
    "list_profiles",
    "load_any",
    "load_battery",
    "load_controller",
    "load_motor",
    "load_profile_of_kind",
    "load_robot",
    "load_shell",
    "load_surface",
    "load_tail",
    "parse_parameter_quantity",
    "read_yaml",
    "search_dirs",
    "shipped_configs_dir",
]
