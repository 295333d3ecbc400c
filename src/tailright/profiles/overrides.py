"""``--set PATH=VALUE`` overrides: a parameter path and its SI value, or a component swapped for a profile."""

from __future__ import annotations

import difflib
import math
from collections.abc import Iterable, Sequence
from typing import Any

from tailright.errors import ProfileError, TailrightInputError
from tailright.profiles.fields import parse_parameter_quantity
from tailright.profiles.files import PathLike
from tailright.profiles.load import load_profile_of_kind
from tailright.profiles.parameters import PARAMETER_PATHS
from tailright.profiles.schema import Robot, Surface
from tailright.profiles.variants import COMPONENTS, with_component, with_parameters

# ------------------------------------------------------------------------------------
# --set overrides


def parse_override(text: str) -> tuple[str, float | str]:
    """``"tail.length=12cm"`` -> ``("tail.length", 0.12)``: a parameter path and its SI value.

    The unit goes inside the value (spaces optional); ``surface.mu_*`` take plain numbers.
    A robot component (``motor``, ``tail``, ``shell``: :data:`~tailright.profiles.variants.COMPONENTS`)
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
    profile, found in ``profiles_dirs`` like any name (:func:`~tailright.profiles.variants.with_component`:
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
