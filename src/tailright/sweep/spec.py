"""Sweep specs: YAML -> a validated :class:`SweepSpec` that generates its points lazily.

A spec (``sweeps/fig6b.yaml``)::

    model: terrestrial            # terrestrial | quasi-static | aerial (tailright.sweep.models.MODELS)
    robot: velociroach            # base profiles: names or paths, as on the CLI
    surface: wood
    set: {tail.length: 9 cm}      # parameter paths held fixed for every point (like --set)
    options: {initial_slip: 0 m/s} # model options (tailright.sweep.models), units inside the values
    axes:
      tail.length: {from: 5 cm, to: 15 cm, num: 6}   # a range (dimensionless ranges without units)
      zip:                                            # paths that move together
        surface.mu_body: [0.1, 0.3, 0.5, 0.7, 0.9]
        surface.mu_tail: [0.1, 0.3, 0.5, 0.7, 0.9]

The points are the product of the axis groups (a plain axis is a group of one path; every
key starting with ``zip`` is a group of several paths of equal length), in the order
written, the first axis varying slowest. Axis paths are

* parameter paths (:data:`tailright.profiles.parameters.PARAMETER_PATHS`: ``tail.length``,
  ``surface.mu_body``, ...), values with units as in ``--set``;
* ``surface``: surface profile names or paths (``[wood, tile]``), applied before the
  parameter paths, so ``surface.mu_tail`` can still override the chosen surface;
* ``robot``: robot profile names or paths, replacing the spec's ``robot`` (first of all);
* ``motor``, ``tail``, ``shell``: profile names or paths swapped into the robot (``motor: catalog``:
  every catalog motor, :func:`tailright.profiles.catalog.catalog`)
  (:func:`tailright.profiles.variants.with_component`: a motor swap changes the body mass by the
  motor-mass difference), after the ``robot`` axis and before the parameter paths, so
  ``motor.voltage`` or ``motor.gear_ratio`` apply to the swapped motor;
* ``options.<name>``: a model option (``options.initial_slip``, ``options.flight``);
* sweep-only paths of a model (:attr:`tailright.sweep.models.model.Model.option_paths`):
  ``aerial.end_mass`` (a mass) and ``aerial.end_mass_fraction`` (of the robot's total mass).

For larger spaces, ``sampling: {method: sobol | lhs, n: 4096, seed: 1, bounds: {PATH: {low:
5 cm, high: 15 cm}}}`` draws ``n`` points (scipy.stats.qmc, scrambled and seeded); it is
combined with any ``axes`` as one more group (the product of the grid and the sample).

Monte-Carlo (:mod:`tailright.sweep.uncertain`): ``uncertain: {PATH: {dist: normal, mean: 1.2, std:
0.12}, ...}`` with ``samples: N`` and ``seed: S`` makes every design point (a point of the groups
above) ``N`` trials, the trials one more group, varying fastest: point ``d * N + k`` is trial ``k`` of
design point ``d``. Its paths are parameter paths (any distribution), profile axes and model
options (``choice``); each is claimed like an axis (a path is on one axis or uncertain, not both).
The draws are made in the parent when the points are decoded, from one stream per path
(:func:`tailright.sweep.uncertain.draw`), so a table is the same on any jobs or backend.

``set:`` takes the same parts as ``--set``: parameter paths, and ``motor``/``tail``/``shell``
profiles (swapped into the spec's robot, and into every robot of a ``robot`` axis).

Errors are one line naming the spec file and the key (``fig6b.yaml: axes.zip: ...``).
Nothing is materialised: the point count is the product of the group sizes, and
:meth:`SweepSpec.point` decodes any index directly, so chunks can be cut anywhere.

What an axis path means, its values and the groups live in :mod:`tailright.sweep.axes`, the points
and their resolution into profiles in :mod:`tailright.sweep.points`; their names are importable from
here too. The parsers of the spec's blocks (``model:``, the profiles, ``set:``, ``options:``, the groups)
are :mod:`tailright.sweep.blocks`'s.
"""

from __future__ import annotations

import difflib
import hashlib
import itertools
import json
import math
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import cached_property
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.profiles.schema import Robot, Surface, profile_data
from tailright.sweep.axes import PROFILE_AXES, SAMPLING_METHODS, AxisPath, Group, Values, axis_path, unit_sample
from tailright.sweep.blocks import (
    Profiles,
    check_end_mass,
    group_profiles,
    groups_block,
    options_block,
    profile_dirs,
    set_block,
    spec_model,
)
from tailright.sweep.models.model import Model, set_option
from tailright.sweep.points import Point, PointBatch, Resolver
from tailright.sweep.uncertain import Trials

TOP_KEYS: tuple[str, ...] = (
    "model",
    "robot",
    "surface",
    "profiles",
    "description",
    "set",
    "options",
    "axes",
    "sampling",
    "uncertain",
    "samples",
    "seed",
)
DEFAULT_ROBOT = "velociroach"
DEFAULT_SURFACE = "wood"


# --------------------------------------------------------------------------------------
# The spec


@dataclass
class SweepSpec:
    """A validated sweep spec. Build it with :func:`load_spec` or :func:`parse_spec`."""

    source: str
    text: str
    model: Model
    robot_ref: str
    surface_ref: str
    robot: Robot
    surface: Surface
    options: dict[str, Any]
    groups: list[Group]
    profiles_dirs: list[str] = field(default_factory=list)
    description: str = ""
    surfaces: dict[str, Surface] = field(default_factory=dict)
    """Surfaces named by a ``surface`` axis, loaded and validated up front."""
    fixed: dict[str, float] = field(default_factory=dict)
    """The ``set:`` block: parameter paths held at one value (SI), applied to every point."""
    components: dict[str, dict[str, Any]] = field(default_factory=dict)
    """Profiles named by ``robot``, ``motor``, ``tail`` and ``shell`` axes (kind -> value -> profile),
    loaded and validated up front; the robots already carry the ``set:`` block's parts."""

    @property
    def count(self) -> int:
        """Number of points (the product of the group sizes), without generating any."""
        return math.prod(g.size for g in self.groups)

    @property
    def trials(self) -> Trials | None:
        """The ``uncertain:`` block's trials (a Monte-Carlo spec: the last group), else ``None``."""
        return self.groups[-1].trials if self.groups else None

    @cached_property
    def design_spec(self) -> SweepSpec:
        """The spec without its ``uncertain:`` block: its points are the design points, and a trial's
        ``design_id`` is its design point's id there."""
        return replace(self, groups=[g for g in self.groups if g.trials is None])

    @property
    def axis_paths(self) -> list[AxisPath]:
        """Every swept path, in application order."""
        return [p for g in self.groups for p in g.paths]

    @property
    def input_columns(self) -> list[str]:
        """Table columns of the swept inputs."""
        return [p.column for p in self.axis_paths]

    def point(self, index: int) -> Point:
        """The point at ``index`` (``0 <= index < count``), decoded directly (mixed radix)."""
        if not 0 <= index < self.count:
            raise IndexError(index)
        batch = self.batch(index, index + 1)
        return Point(index, batch.point_values(0), batch.point_ids[0])

    def points(self, start: int = 0, stop: int | None = None) -> Iterator[Point]:
        """Points ``start`` to ``stop`` (default: all), lazily (decoded a thousand at a time)."""
        stop = self.count if stop is None else min(stop, self.count)
        for first in range(start, stop, 1000):
            batch = self.batch(first, min(first + 1000, stop))
            for k, point_id in enumerate(batch.point_ids):
                yield Point(first + k, batch.point_values(k), point_id)

    def batch(self, start: int, stop: int) -> PointBatch:
        """Points ``start`` to ``stop`` by column, with their ids: every index decoded directly (mixed
        radix, the first group varying slowest), all of them at once with numpy."""
        import numpy as np

        stop = min(stop, self.count)
        remainder = np.arange(start, max(start, stop), dtype=np.int64)
        positions = []
        for group in reversed(self.groups):
            remainder, position = np.divmod(remainder, group.size)
            positions.append(position)
        values: dict[str, list[Any]] = {}
        for group, position in zip(self.groups, reversed(positions), strict=True):
            for path, column in zip(group.paths, group.columns(position), strict=True):
                values[path.path] = column
        count = len(remainder)
        if self.trials is None:
            return PointBatch(start, self.point_ids(values, count), values)
        trial = positions[0]  # (the last group's)
        design = self.design_spec
        trial_columns = {
            "design_id": design.point_ids({p.path: values[p.path] for p in design.axis_paths}, count),
            "design_index": np.arange(start, start + count, dtype=np.int64) // self.trials.samples,
            "trial": trial.astype(np.int64),
        }
        return PointBatch(start, self.point_ids(values, count, trials=trial.tolist()), values, trial_columns)

    @cached_property
    def resolver(self) -> Resolver:
        """What a worker needs to turn a point's values into profiles and options (small, picklable)."""
        return Resolver(
            self.model.name,
            self.robot,
            self.surface,
            self.surfaces,
            self.options,
            tuple(self.axis_paths),
            dict(self.fixed),
            self.components,
        )

    def resolve(self, values: Mapping[str, Any]) -> tuple[Robot, Surface, dict[str, Any]]:
        """The profiles and options of a point (see :meth:`Resolver.resolve`)."""
        return self.resolver.resolve(values)

    def point_id(self, values: Mapping[str, Any]) -> str:
        """Stable id: a hash of the canonical inputs (base profiles, point values, options) and model version."""
        return self.point_ids({path: [value] for path, value in values.items()}, 1)[0]

    def point_ids(
        self, values: Mapping[str, Sequence[Any]], count: int, trials: Sequence[int] | None = None
    ) -> list[str]:
        """:meth:`point_id` of ``count`` points given by column (path -> one value per point).

        The hashed text is ``prefix|surface|sets|options`` (``|components`` with robot, motor, tail or
        shell axes; ``|trial=K`` with ``trials``, a Monte-Carlo spec's trial numbers, so two trials that
        drew the same values keep apart); the hash of its first two parts, the same for every point
        on a surface, is computed once and copied.
        """
        tails = [
            f"{sets}|{options}"
            for sets, options in zip(self._sets_jsons(values, count), self._options_jsons(values, count), strict=True)
        ]
        kinds = [kind for kind in self.components if kind in values]
        if kinds:  # only specs with robot/motor/tail/shell axes: the ids of every other spec are unchanged
            tails = [
                tail + "|" + _canonical_json([[kind, self._component_json(kind, values[kind][k])] for kind in kinds])
                for k, tail in enumerate(tails)
            ]
        if trials is not None:
            tails = [f"{tail}|trial={k}" for tail, k in zip(tails, trials, strict=True)]
        heads = {
            name: hashlib.sha256(f"{self._prefix}|{self._surface_json(name)}|".encode())
            for name in dict.fromkeys(values.get("surface", [None]))
        }
        names = values.get("surface") or [None] * count
        ids = []
        for name, tail in zip(names, tails, strict=True):
            digest = heads[name].copy()
            digest.update(tail.encode())
            ids.append(digest.hexdigest()[:16])
        return ids

    def _sets_jsons(self, values: Mapping[str, Sequence[Any]], count: int) -> list[str]:
        """The ``sets`` part of each point's hashed text: the ``set:`` block's and the swept parameter
        paths' ``[path, value]`` pairs, as one JSON list."""
        fixed = [_canonical_json([path, value]) for path, value in self.fixed.items()]
        swept = [_pairs_json(p.path, values[p.path]) for p in self.axis_paths if p.kind == "parameter"]
        if not swept:
            return [f"[{','.join(fixed)}]"] * count
        return [f"[{','.join((*fixed, *pairs))}]" for pairs in zip(*swept, strict=True)]

    def _options_jsons(self, values: Mapping[str, Sequence[Any]], count: int) -> list[str]:
        """The ``options`` part of each point's hashed text: its canonical options (the same for every
        point without an option axis: :attr:`_fixed_options_json`)."""
        if self._fixed_options_json is not None:
            return [self._fixed_options_json] * count
        option_paths = [p for p in self.axis_paths if p.kind == "option"]
        jsons = []
        for k in range(count):
            options = dict(self.options)
            for p in option_paths:
                assert p.option is not None
                options = set_option(self.model, options, p.option.name, values[p.path][k])
            jsons.append(_canonical_json(self.model.canonical_options(options)))
        return jsons

    @cached_property
    def _fixed_options_json(self) -> str | None:
        """The hashed options' JSON of every point when no axis sets an option (else ``None``)."""
        if any(p.kind == "option" for p in self.axis_paths):
            return None
        return _canonical_json(self.model.canonical_options(dict(self.options)))

    @cached_property
    def _component_jsons(self) -> dict[tuple[str, str], Any]:
        return {(kind, name): profile_data(p) for kind, table in self.components.items() for name, p in table.items()}

    def _component_json(self, kind: str, name: str) -> Any:
        return self._component_jsons[(kind, name)]

    @cached_property
    def _prefix(self) -> str:
        return _canonical_json(
            {"model": self.model.name, "version": self.model.version, "robot": profile_data(self.robot)}
        )

    def option_sets(self) -> list[dict[str, Any]]:
        """The option sets the points can take: the spec's options, and each listed value of an option
        axis on top of them (what decides a model's conditional columns, e.g. ``flight: physical``)."""
        sets = [dict(self.options)]
        for group in self.groups:
            listed = (
                [d.values for d in group.trials.distributions]
                if group.trials is not None
                else [values.items for values in group.values]
            )  # (a choice of uncertain: lists its values too)
            for path, items in zip(group.paths, listed, strict=False):
                if path.kind == "option" and path.option is not None and items is not None:
                    sets += [set_option(self.model, self.options, path.option.name, item) for item in items]
        return sets

    @cached_property
    def _terrain(self) -> bool:
        """Whether a point's results can depend on the rough ground's figures (:attr:`Model.uses_terrain`
        for some option set; always with a ranged option axis): else :func:`profile_data` leaves them
        out of ids and fingerprint."""
        if self.model.uses_terrain is None:
            return False
        ranged = any(
            path.kind == "option" and values.items is None
            for group in self.groups
            for path, values in zip(group.paths, group.values, strict=False)
        )
        return ranged or any(self.model.uses_terrain(o) for o in self.option_sets())

    @cached_property
    def _surface_jsons(self) -> dict[str | None, str]:
        table: dict[str | None, str] = {None: _canonical_json(profile_data(self.surface, terrain=self._terrain))}
        table.update(
            {name: _canonical_json(profile_data(s, terrain=self._terrain)) for name, s in self.surfaces.items()}
        )
        return table

    def _surface_json(self, name: str | None) -> str:
        return self._surface_jsons[name]

    def canonical(self) -> dict[str, Any]:
        """Everything that defines the points and their results (comments and layout excluded)."""
        groups: list[dict[str, Any]] = []
        for g in self.groups:
            if g.trials is not None:
                groups.append({"paths": [p.path for p in g.paths], "uncertain": g.trials.canonical()})
            elif g.method:
                groups.append(
                    {
                        "paths": [p.path for p in g.paths],
                        "method": g.method,
                        "n": g.n,
                        "seed": g.seed,
                        "low": list(g.lows),
                        "high": list(g.highs),
                    }
                )
            else:
                groups.append(
                    {
                        "paths": [p.path for p in g.paths],
                        "values": [
                            list(v.items) if v.items is not None else {"from": v.start, "to": v.stop, "num": v.num}
                            for v in g.values
                        ],
                    }
                )
        return {
            "model": self.model.name,
            "model_version": self.model.version,
            "robot": profile_data(self.robot),
            "surface": profile_data(self.surface, terrain=self._terrain),
            "surfaces": {name: profile_data(s, terrain=self._terrain) for name, s in self.surfaces.items()},
            **({"components": self.components_dict()} if self.components else {}),
            "set": self.fixed,
            "options": self.model.canonical_options(self.options),
            "groups": groups,
            "count": self.count,
        }

    def components_dict(self) -> dict[str, dict[str, Any]]:
        """The profiles of the robot/motor/tail/shell axes as plain data (kind -> value -> fields)."""
        return {kind: {name: profile_data(p) for name, p in table.items()} for kind, table in self.components.items()}

    def fingerprint(self) -> str:
        """Hash of :meth:`canonical`: checkpoints of a different sweep are never resumed."""
        return hashlib.sha256(_canonical_json(self.canonical()).encode()).hexdigest()[:16]


_CANONICAL = json.JSONEncoder(sort_keys=True, separators=(",", ":"), default=str)
"""``json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)``'s encoder, made once."""


def _canonical_json(data: Any) -> str:
    return _CANONICAL.encode(data)


def _pairs_json(path: str, values: Sequence[Any]) -> list[str]:
    """:func:`_canonical_json` of ``[path, value]`` for each value."""
    opening = f"[{_canonical_json(path)},"
    return [f"{opening}{text}]" for text in _numbers_json(values)]


def _numbers_json(values: Sequence[Any]) -> list[str]:
    """:func:`_canonical_json` of each value; a finite float is its ``repr``, as json writes it."""
    if set(map(type, values)) <= {float} and all(map(math.isfinite, values)):
        return list(map(repr, values))
    return [_CANONICAL.encode(v) for v in values]


# --------------------------------------------------------------------------------------
# Parsing


def load_spec(path: str | Path, *, profiles_dirs: Sequence[str | Path] | None = None) -> SweepSpec:
    """Read and validate the spec file ``path`` (errors name the file and the key)."""
    from tailright.profiles.load import display_path, read_yaml

    spec_path = Path(path)
    data = read_yaml(spec_path)  # safe YAML, duplicate keys refused, one-line errors
    text = spec_path.read_text(encoding="utf-8")
    return parse_spec(
        data, source=display_path(spec_path), text=text, base_dir=spec_path.parent, profiles_dirs=profiles_dirs
    )


def parse_spec(
    data: Mapping[str, Any],
    *,
    source: str = "<spec>",
    text: str = "",
    base_dir: Path | None = None,
    profiles_dirs: Sequence[str | Path] | None = None,
) -> SweepSpec:
    """Validate a spec mapping (see the module docstring), step by step: the top-level keys and the
    model, the profile folders and base profiles, the ``set:`` block, the options, the axis groups
    (``axes:``, ``sampling:``, ``uncertain:``), the profiles the groups name, then the
    :class:`SweepSpec`. ``base_dir`` (default: the working directory) anchors the spec's relative
    profile folders and paths; ``profiles_dirs`` are searched before the spec's ``profiles:``."""
    check_top_keys(data, TOP_KEYS, source)
    model = spec_model(data, source)
    base = base_dir or Path.cwd()
    profiles = Profiles(source, base, profile_dirs(data, source, base, profiles_dirs))
    robot_ref = data.get("robot", DEFAULT_ROBOT)
    surface_ref = data.get("surface", DEFAULT_SURFACE)
    robot = profiles.load("robot", robot_ref, "robot")
    surface = profiles.load("surface", surface_ref, "surface")
    fixed = set_block(data, model, profiles)
    robot = fixed.apply(robot, surface, "robot", source)
    options = options_block(data, model, source)
    groups = groups_block(data, model, profiles, robot, surface, fixed)
    surfaces, components = group_profiles(groups, profiles, fixed, surface)
    check_end_mass(model, options, groups, source)
    return SweepSpec(
        source=source,
        text=text,
        model=model,
        robot_ref=str(robot_ref),
        surface_ref=str(surface_ref),
        robot=robot,
        surface=surface,
        options=options,
        groups=groups,
        profiles_dirs=profiles.dirs,
        description=str(data.get("description") or ""),
        surfaces=surfaces,
        fixed=fixed.values,
        components=components,
    )


def check_top_keys(data: Any, allowed: Sequence[str], source: str) -> None:
    """A spec is a mapping of ``allowed`` keys; an unknown key is an error with a suggestion."""
    if not isinstance(data, Mapping):
        raise TailrightInputError("expected a mapping of keys at the top level", source=source)
    for key in data:
        if key not in allowed:
            close = difflib.get_close_matches(str(key), allowed, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; allowed keys: {', '.join(allowed)}"
            raise TailrightInputError(f"unknown spec key{hint}", source=source, key=str(key))


def chunks(count: int, chunk_size: int) -> Iterator[tuple[int, int, int]]:
    """``(chunk_index, start, stop)`` covering ``range(count)`` in chunks of ``chunk_size``."""
    for index in itertools.count():
        start = index * chunk_size
        if start >= count:
            return
        yield index, start, min(start + chunk_size, count)


__all__ = [
    "PROFILE_AXES",
    "SAMPLING_METHODS",
    "AxisPath",
    "Group",
    "Point",
    "PointBatch",
    "Resolver",
    "SweepSpec",
    "Values",
    "axis_path",
    "check_top_keys",
    "chunks",
    "load_spec",
    "parse_spec",
    "unit_sample",
]
