"""A sweep's points: one point (:class:`Point`), a chunk of them by column (:class:`PointBatch`), and
what a worker needs to turn their values into profiles and options (:class:`Resolver`).

:class:`~tailright.sweep.spec.SweepSpec` decodes its points into these; the names are importable from
:mod:`tailright.sweep.spec` too.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from tailright.profiles.schema import Robot, Surface
from tailright.profiles.variants import COMPONENTS, with_component, with_parameters
from tailright.sweep.axes import AxisPath
from tailright.sweep.models.model import set_option


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its index in the spec's order, its values (path -> SI or name), its id."""

    index: int
    values: dict[str, Any]
    point_id: str


@dataclass(frozen=True)
class PointBatch:
    """Points ``start`` to ``start + len(point_ids)`` of a spec, by column: ``values`` maps each swept
    path to one value per point (SI or a name), as :attr:`Point.values` holds them point by point."""

    start: int
    point_ids: list[str]
    values: dict[str, list[Any]]
    trial_columns: dict[str, Any] = field(default_factory=dict)
    """A Monte-Carlo spec's ``design_id``, ``design_index`` and ``trial`` columns (else empty)."""

    def __len__(self) -> int:
        return len(self.point_ids)

    def point_values(self, k: int) -> dict[str, Any]:
        """The values of the batch's ``k``-th point (:attr:`Point.values`)."""
        return {path: column[k] for path, column in self.values.items()}


@dataclass(frozen=True)
class Resolver:
    """Base profiles, named surfaces, options and swept paths: enough to resolve any point."""

    model_name: str
    robot: Robot
    surface: Surface
    surfaces: Mapping[str, Surface]
    options: Mapping[str, Any]
    axis_paths: tuple[AxisPath, ...]
    fixed: Mapping[str, float] = field(default_factory=dict)
    """The spec's ``set:`` values (SI), applied before the swept parameters."""
    components: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    """The profiles of the ``robot``, ``motor``, ``tail`` and ``shell`` axes: kind -> value -> profile."""

    def resolve(self, values: Mapping[str, Any]) -> tuple[Robot, Surface, dict[str, Any]]:
        """The profiles and options of a point: the robot, its motor/tail/shell, then its parameter
        paths (the ``set:`` block's, then the swept ones); the surface, then its ``surface.`` paths
        (likewise); then the options.

        Raises :class:`~tailright.errors.ProfileError` when the point's parameters are not
        physical (a too-short tail); the sweep records that point as an error row.
        """
        resolved = self.resolve_batch({path: [value] for path, value in values.items()}, 1)[0]
        if isinstance(resolved, Exception):
            raise resolved
        return resolved

    def resolve_batch(
        self, values: Mapping[str, Sequence[Any]], count: int
    ) -> list[tuple[Robot, Surface, dict[str, Any]] | Exception]:
        """:meth:`resolve` of ``count`` points given by column (path -> one value per point); a point
        that does not resolve is its exception.

        A point's robot depends only on its robot-side values (the ``robot``, ``motor``, ``tail`` and
        ``shell`` axes and the parameter paths outside ``surface.``), its surface only on the surface-side
        ones (:meth:`_sides`), and :func:`~tailright.profiles.validation.validate` checks the robot, then the
        surface; so each distinct robot, surface and option set is built and checked once, as one point
        would be (a 100 x 100 grid builds 100 robots and 100 surfaces instead of 10,000 of each).
        """
        robot_side, surface_side, option_side = self._sides()

        def keys(paths: list[AxisPath]) -> list[tuple[Any, ...]]:
            return list(zip(*(_as_keys(values[p.path]) for p in paths), strict=True)) if paths else [()] * count

        robots: dict[tuple[Any, ...], Robot | Exception] = {}
        surfaces: dict[tuple[Any, ...], Surface | Exception] = {}
        option_sets: dict[tuple[Any, ...], dict[str, Any]] = {}
        out: list[tuple[Robot, Surface, dict[str, Any]] | Exception] = []
        for k, (robot_key, surface_key, option_key) in enumerate(
            zip(keys(robot_side), keys(surface_side), keys(option_side), strict=True)
        ):
            robot = robots.get(robot_key)
            if robot is None:
                robot = robots[robot_key] = self._build_robot(robot_side, values, k)
            surface = surfaces.get(surface_key)
            if surface is None:
                surface = surfaces[surface_key] = self._build_surface(surface_side, values, k)
            options = option_sets.get(option_key)
            if options is None:
                options = option_sets[option_key] = self._build_options(option_side, values, k)
            if isinstance(robot, Exception):
                out.append(robot)
            elif isinstance(surface, Exception):
                out.append(surface)
            else:
                out.append((robot, surface, options))
        return out

    def _sides(self) -> tuple[list[AxisPath], list[AxisPath], list[AxisPath]]:
        """The swept paths that decide a point's robot, its surface, and its options."""
        robot_side = [
            p
            for p in self.axis_paths
            if p.kind in ("robot", *COMPONENTS) or (p.kind == "parameter" and not p.path.startswith("surface."))
        ]
        surface_side = [
            p
            for p in self.axis_paths
            if p.kind == "surface" or (p.kind == "parameter" and p.path.startswith("surface."))
        ]
        option_side = [p for p in self.axis_paths if p.kind == "option"]
        return robot_side, surface_side, option_side

    @property
    def _validates(self) -> bool:
        """Whether a point's profiles are validated: with a ``set:`` block, a swapped part or a swept
        parameter (else they are the spec's, validated when it was read)."""
        swapped = any(p.kind in COMPONENTS for p in self.axis_paths)
        return bool(self.fixed) or swapped or any(p.kind == "parameter" for p in self.axis_paths)

    def _build_robot(self, paths: list[AxisPath], values: Mapping[str, Sequence[Any]], k: int) -> Robot | Exception:
        """The robot of point ``k`` from its robot-side ``paths``: its ``robot``, then its parts, then the
        ``set:`` and swept parameter paths; validated (:attr:`_validates`). Not physical: the exception."""
        from tailright.profiles.validation import validate

        point = {p.path: values[p.path][k] for p in paths}
        robot = self.components["robot"][point["robot"]] if "robot" in point else self.robot
        for kind in COMPONENTS:
            if kind in point:
                robot = with_component(robot, kind, self.components[kind][point[kind]])
        fixed_robot = {path: v for path, v in self.fixed.items() if not path.startswith("surface.")}
        parameters = {**fixed_robot, **{p.path: point[p.path] for p in paths if p.kind == "parameter"}}
        try:
            if parameters:
                robot = with_parameters(robot, self.surface, parameters, check=False)[0]
            if self._validates:  # a swapped tail or shell may not fit: validated like a parameter
                validate(robot)
        except Exception as exc:
            return exc
        return robot

    def _build_surface(self, paths: list[AxisPath], values: Mapping[str, Sequence[Any]], k: int) -> Surface | Exception:
        """The surface of point ``k`` from its surface-side ``paths``: its ``surface``, then the ``set:`` and
        swept ``surface.`` paths; validated (:attr:`_validates`). Not physical: the exception."""
        from tailright.profiles.validation import validate_surface

        point = {p.path: values[p.path][k] for p in paths}
        surface = self.surfaces[point["surface"]] if "surface" in point else self.surface
        fixed_surface = {path: v for path, v in self.fixed.items() if path.startswith("surface.")}
        parameters = {**fixed_surface, **{p.path: point[p.path] for p in paths if p.kind == "parameter"}}
        try:
            if parameters:
                surface = with_parameters(self.robot, surface, parameters, check=False)[1]
            if self._validates:
                validate_surface(surface)
        except Exception as exc:
            return exc
        return surface

    def _build_options(self, paths: list[AxisPath], values: Mapping[str, Sequence[Any]], k: int) -> dict[str, Any]:
        """The spec's options with point ``k``'s values of the option axes ``paths`` set."""
        from tailright.sweep.models import MODELS

        model = MODELS[self.model_name]
        options = dict(self.options)
        for path in paths:
            assert path.option is not None
            options = set_option(model, options, path.option.name, values[path.path][k])
        return options


def _as_keys(column: Sequence[Any]) -> Sequence[Any]:
    """``column`` as dictionary keys: 0.0 and -0.0 are equal keys but not the same input, so a column
    holding a -0.0 keeps its zeros apart."""
    if any(type(v) is float and v == 0.0 and math.copysign(1.0, v) < 0 for v in column):
        return [(v, math.copysign(1.0, v)) if type(v) is float and v == 0.0 else v for v in column]
    return column


__all__ = ["Point", "PointBatch", "Resolver"]
