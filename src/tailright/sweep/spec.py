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

* parameter paths (:data:`tailright.profiles.schema.PARAMETER_PATHS`: ``tail.length``,
  ``surface.mu_body``, ...), values with units as in ``--set``;
* ``surface``: surface profile names or paths (``[wood, tile]``), applied before the
  parameter paths, so ``surface.mu_tail`` can still override the chosen surface;
* ``robot``: robot profile names or paths, replacing the spec's ``robot`` (first of all);
* ``motor``, ``tail``, ``shell``: profile names or paths swapped into the robot (``motor: catalog``:
  every catalog motor, :func:`tailright.profiles.catalog.catalog`)
  (:func:`tailright.profiles.schema.with_component`: a motor swap changes the body mass by the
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
here too.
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
from tailright.profiles.schema import (
    COMPONENTS,
    PARAMETER_PATHS,
    Robot,
    Surface,
    profile_data,
    with_component,
    with_parameters,
)
from tailright.sweep.axes import (
    PROFILE_AXES,
    SAMPLING_METHODS,
    AxisPath,
    Group,
    Values,
    _claim,
    _sampling_group,
    _values,
    _zip_group,
    axis_path,
    unit_sample,
)
from tailright.sweep.models import get_model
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
        table = {None: _canonical_json(profile_data(self.surface, terrain=self._terrain))}
        table.update(
            {name: _canonical_json(profile_data(s, terrain=self._terrain)) for name, s in self.surfaces.items()}
        )
        return table

    def _surface_json(self, name: str | None) -> str:
        return self._surface_jsons[name]

    def canonical(self) -> dict[str, Any]:
        """Everything that defines the points and their results (comments and layout excluded)."""
        groups = []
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
    model = _model(data, source)
    base = base_dir or Path.cwd()
    profiles = _Profiles(source, base, _profile_dirs(data, source, base, profiles_dirs))
    robot_ref = data.get("robot", DEFAULT_ROBOT)
    surface_ref = data.get("surface", DEFAULT_SURFACE)
    robot = profiles.load("robot", robot_ref, "robot")
    surface = profiles.load("surface", surface_ref, "surface")
    fixed = _set_block(data, model, profiles)
    robot = fixed.apply(robot, surface, "robot", source)
    options = _options(data, model, source)
    groups = _groups(data, model, profiles, robot, surface, fixed)
    surfaces, components = _group_profiles(groups, profiles, fixed, surface)
    _check_end_mass(model, options, groups, source)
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


def _model(data: Mapping[str, Any], source: str) -> Model:
    """The spec's ``model:`` (required)."""
    if "model" not in data:
        raise TailrightInputError(
            "missing key: which model to run (terrestrial, quasi-static or aerial)", source=source, key="model"
        )
    return get_model(str(data["model"]), source=source)


def _profile_dirs(
    data: Mapping[str, Any], source: str, base: Path, profiles_dirs: Sequence[str | Path] | None
) -> list[str]:
    """The profile folders: ``profiles_dirs``, then the spec's ``profiles:`` (relative to ``base``), each
    checked to exist."""
    dirs = [str(d) for d in (profiles_dirs or [])]
    raw_dirs = data.get("profiles") or []
    if isinstance(raw_dirs, str):
        raw_dirs = [raw_dirs]
    if not isinstance(raw_dirs, list) or not all(isinstance(d, str) for d in raw_dirs):
        raise TailrightInputError(
            f"expected a list of profile folders, got {raw_dirs!r}", source=source, key="profiles"
        )
    for d in raw_dirs:
        folder = Path(d).expanduser()
        folder = folder if folder.is_absolute() else base / folder
        if not folder.is_dir():
            raise TailrightInputError(f"profile folder {d!r} does not exist", source=source, key="profiles")
        dirs.append(str(folder))
    return dirs


@dataclass(frozen=True)
class _Profiles:
    """Loads the profiles a spec names (relative paths from ``base``, names from ``dirs`` then the
    built-in ones); a missing or bad profile is an error naming the spec's key."""

    source: str
    base: Path
    dirs: list[str]

    def ref(self, value: Any) -> str:
        """A profile name, or a path made absolute from :attr:`base`."""
        from tailright.profiles.load import is_path_reference

        text_value = str(value).strip()
        if is_path_reference(text_value) and not Path(text_value).expanduser().is_absolute():
            return str(self.base / text_value)
        return text_value

    def load(self, kind: str, value: Any, key: str) -> Any:
        """The ``kind`` profile ``value`` names (spec key ``key``)."""
        from tailright.errors import ProfileError
        from tailright.profiles.load import load_profile_of_kind

        if not isinstance(value, str) or not value.strip():
            raise TailrightInputError(
                f"expected a {kind} profile name or path, got {value!r}", source=self.source, key=key
            )
        try:
            return load_profile_of_kind(kind, self.ref(value), self.dirs or None)
        except ProfileError as exc:
            if exc.source is None or exc.source == "--profiles":
                raise TailrightInputError(exc.message, source=self.source, key=key) from None
            raise


@dataclass(frozen=True)
class _SetBlock:
    """The ``set:`` block: parameter paths held at one value (SI) and ``motor``/``tail``/``shell`` parts."""

    values: dict[str, float]
    parts: dict[str, Any]

    def apply(self, base: Robot, surface: Surface, key: str, source: str) -> Robot:
        """``base`` with the parts swapped in, checked with the parameter paths (on ``surface``); the
        parameter paths themselves are applied per point (:class:`Resolver`)."""
        from tailright.errors import ProfileError
        from tailright.profiles.schema import validate

        for kind, part in self.parts.items():
            base = with_component(base, kind, part)
        try:
            validate(with_parameters(base, surface, self.values, check=False)[0], surface)
        except ProfileError as exc:
            where = f"set.{exc.key}" if key == "robot" else f"{key}: set.{exc.key}"
            raise TailrightInputError(exc.message, source=source, key=where) from None
        return base


def _set_block(data: Mapping[str, Any], model: Model, profiles: _Profiles) -> _SetBlock:
    """The spec's ``set:``: parameter paths (parsed like an axis value) and profile parts (loaded)."""
    source = profiles.source
    raw_set = data.get("set") or {}
    if not isinstance(raw_set, Mapping):
        raise TailrightInputError(
            f"expected a mapping of parameter paths to values, got {raw_set!r}", source=source, key="set"
        )
    fixed: dict[str, float] = {}
    fixed_parts: dict[str, Any] = {}
    for path, value in raw_set.items():
        if str(path) in COMPONENTS:
            fixed_parts[str(path)] = profiles.load(str(path), value, f"set.{path}")
            continue
        if str(path) not in PARAMETER_PATHS:
            known = [*COMPONENTS, *PARAMETER_PATHS]
            close = difflib.get_close_matches(str(path), known, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else "; set takes parameter paths (options go in options:)"
            raise TailrightInputError(f"unknown parameter path{hint}", source=source, key=f"set.{path}")
        fixed[str(path)] = axis_path(str(path), model).parse(value, source=source, key=f"set.{path}")
    return _SetBlock(fixed, fixed_parts)


def _options(data: Mapping[str, Any], model: Model, source: str) -> dict[str, Any]:
    """The spec's ``options:``, parsed, with the model's defaults for the others."""
    raw_options = data.get("options") or {}
    if not isinstance(raw_options, Mapping):
        raise TailrightInputError(
            f"expected a mapping of model options, got {raw_options!r}", source=source, key="options"
        )
    given: dict[str, Any] = {}
    for name, value in raw_options.items():
        if name not in model.options:
            close = difflib.get_close_matches(str(name), model.options, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise TailrightInputError(
                f"unknown option for the {model.name} model{hint}; its options: {', '.join(model.options) or '(none)'}",
                source=source,
                key=f"options.{name}",
            )
        given[str(name)] = model.options[name].parse(value, source=source, key=f"options.{name}")
    return model.resolve_options(given)


def _groups(
    data: Mapping[str, Any], model: Model, profiles: _Profiles, robot: Robot, surface: Surface, fixed: _SetBlock
) -> list[Group]:
    """The spec's groups in order: each ``axes:`` entry (a plain axis or a zip), the ``sampling:``
    block, the ``uncertain:`` trials. A path is claimed once, by ``set:`` or one group."""
    source = profiles.source
    groups: list[Group] = []
    seen: dict[str, str] = {path: f"set.{path}" for path in [*fixed.values, *fixed.parts]}
    raw_axes = data.get("axes") or {}
    if not isinstance(raw_axes, Mapping):
        raise TailrightInputError("expected a mapping of parameter paths to values", source=source, key="axes")
    for name, value in raw_axes.items():
        name = str(name)
        if name.startswith("zip"):
            groups.append(_zip_group(name, value, model, source, seen))
        else:
            axis = axis_path(name, model, source=source, key=f"axes.{name}")
            _claim(axis.path, f"axes.{name}", seen, source)
            if axis.kind == "motor" and value == "catalog":  # every catalog motor (user folders first)
                from tailright.profiles.catalog import catalog

                value = [m.name for m in catalog(profiles.dirs or None)]
            groups.append(Group((axis,), (_values(axis, value, source, f"axes.{name}"),)))
    if "sampling" in data:
        groups.append(_sampling_group(data["sampling"], model, source, seen))
    if "uncertain" in data or "samples" in data or "seed" in data:
        groups.append(_uncertain_group(data, model, source, seen, robot, surface, fixed.values))
    return groups


def _group_profiles(
    groups: list[Group], profiles: _Profiles, fixed: _SetBlock, surface: Surface
) -> tuple[dict[str, Surface], dict[str, dict[str, Any]]]:
    """The profiles the groups' profile axes name, loaded once each: the surfaces, and the robots, motors,
    tails and shells by kind (a robot with the ``set:`` block's parts, checked on ``surface``)."""
    surfaces: dict[str, Surface] = {}
    components: dict[str, dict[str, Any]] = {}
    for group in groups:
        for i, axis in enumerate(group.paths):
            if not axis.profile:
                continue
            table: dict[str, Any] = surfaces if axis.kind == "surface" else components.setdefault(axis.kind, {})
            if group.trials is not None:
                names, where = list(group.trials.distributions[i].values), f"uncertain.{axis.kind}.values"
            else:
                names, where = [group.values[i][j] for j in range(len(group.values[i]))], f"axes.{axis.kind}"
            for j, name in enumerate(names):
                if name not in table:
                    key = f"{where}[{j}]"
                    table[name] = profiles.load(axis.kind, name, key)
                    if axis.kind == "robot":
                        table[name] = fixed.apply(table[name], surface, key, profiles.source)
    return surfaces, components


def _check_end_mass(model: Model, options: Mapping[str, Any], groups: list[Group], source: str) -> None:
    """The aerial model needs a tail end mass: an option, or a swept path that sets one."""
    if model.name == "aerial" and options.get("end_mass") is None and options.get("end_mass_fraction") is None:
        if not any(
            p.path.startswith("aerial.") or p.path in ("options.end_mass", "options.end_mass_fraction")
            for g in groups
            for p in g.paths
        ):
            raise TailrightInputError(
                "the aerial model needs a tail end mass: sweep aerial.end_mass or aerial.end_mass_fraction, "
                "or set options.end_mass / options.end_mass_fraction",
                source=source,
                key="axes",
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


TERRAIN_SEED = "surface.terrain_seed"
"""The rough ground's seed: with ``uncertain:``, each trial draws its own unless the spec sets it."""
TERRAIN_SEED_DISTRIBUTION: dict[str, Any] = {"dist": "integers", "low": 0, "high": 2**31 - 1}
"""What a trial's terrain seed is drawn from when the spec does not set it (:data:`TERRAIN_SEED`)."""


def _uncertain_group(
    data: Mapping[str, Any],
    model: Model,
    source: str,
    seen: dict[str, str],
    robot: Robot,
    surface: Surface,
    fixed: Mapping[str, float],
) -> Group:
    """The ``uncertain:`` block with ``samples:`` and ``seed:``: one group, the trials, varying fastest.

    Each path is claimed like an axis and its distribution parsed (:func:`_uncertain_axis`). Each
    distribution's ends (:meth:`~tailright.sweep.uncertain.Distribution.ends`) are checked on the
    spec's base profiles: a distribution that draws non-physical values (a friction coefficient below
    zero) with a probability above :data:`~tailright.sweep.uncertain.TAIL_PROBABILITY` is refused, never
    clipped. When the model knows :data:`TERRAIN_SEED` and the spec does not set it, every trial draws
    its own (:data:`TERRAIN_SEED_DISTRIBUTION`).
    """
    entries, samples, seed = _uncertain_settings(data, model, source)
    if TERRAIN_SEED in PARAMETER_PATHS and TERRAIN_SEED not in seen and TERRAIN_SEED not in entries:
        entries[TERRAIN_SEED] = TERRAIN_SEED_DISTRIBUTION
    axes, distributions = [], []
    for path, spec in entries.items():
        key = f"uncertain.{path}"
        axis = axis_path(str(path), model, source=source, key=key)
        _claim(axis.path, key, seen, source)
        axis, distribution = _uncertain_axis(axis, spec, source, key)
        if axis.kind == "parameter":
            _check_physical(axis.path, distribution, robot, surface, fixed, source, key)
        axes.append(axis)
        distributions.append(distribution)
    trials = Trials(tuple(a.path for a in axes), tuple(distributions), samples, seed)
    return Group(tuple(axes), trials=trials)


def _uncertain_settings(data: Mapping[str, Any], model: Model, source: str) -> tuple[dict[Any, Any], int, int]:
    """The ``uncertain:`` block's entries (unparsed), ``samples:`` and ``seed:``, checked: the three go
    together, and the model must have a righting outcome to count successes of."""
    from tailright.sweep.uncertain import parse_samples, parse_seed

    raw = data.get("uncertain")
    if raw is None:
        key = "samples" if "samples" in data else "seed"
        raise TailrightInputError(
            "samples: and seed: go with an uncertain: block (the distributions to draw)", source=source, key=key
        )
    if not isinstance(raw, Mapping) or not raw:
        raise TailrightInputError(
            "expected a mapping of parameter paths to distributions", source=source, key="uncertain"
        )
    if "righted" not in dict(model.outputs):
        raise TailrightInputError(
            f"the {model.name} model has no righting outcome to count successes of; "
            "uncertain: needs the terrestrial or aerial model",
            source=source,
            key="uncertain",
        )
    for key in ("samples", "seed"):
        if key not in data:
            what = "trials per design point" if key == "samples" else "seed of the draws (a whole number)"
            raise TailrightInputError(f"missing key: the {what}", source=source, key=key)
    samples = parse_samples(data["samples"], source=source)
    seed = parse_seed(data["seed"], source=source)
    return dict(raw), samples, seed


def _uncertain_axis(axis: AxisPath, spec: Any, source: str, key: str) -> tuple[AxisPath, Any]:
    """One ``uncertain:`` entry's distribution (:func:`~tailright.sweep.uncertain.parse_distribution`)
    for ``axis``: a model option takes only ``choice``, ``integers`` only a dimensionless path; an
    ``integers`` draw makes the axis an integer column."""
    from tailright.sweep.uncertain import parse_distribution

    kind = spec.get("dist") if isinstance(spec, Mapping) else None
    if axis.kind == "option" and kind not in (None, "choice"):
        raise TailrightInputError(
            "a model option takes {dist: choice, values: [..]} in uncertain:", source=source, key=f"{key}.dist"
        )
    if kind == "integers" and axis.dimension is not None:
        raise TailrightInputError(
            f"integers draws whole numbers without units; {axis.path} is a {axis.dimension}",
            source=source,
            key=f"{key}.dist",
        )
    distribution = parse_distribution(
        spec,
        parse_value=lambda value, k, axis=axis: axis.parse(value, source=source, key=k),
        numeric=axis.kind == "parameter",
        integer_only=axis.option is not None and axis.option.kind == "integer",
        source=source,
        key=key,
    )
    if distribution.integer:
        axis = replace(axis, integer=True)
    return axis, distribution


def _check_physical(
    path: str, distribution: Any, robot: Robot, surface: Surface, fixed: Mapping[str, float], source: str, key: str
) -> None:
    """Refuse a distribution whose ends (:meth:`~tailright.sweep.uncertain.Distribution.ends`) are not
    physical on the base profiles (:func:`~tailright.profiles.schema.validate`), saying how likely such a
    draw is (for normal and lognormal, found by bisection on the quantile)."""
    from tailright.errors import ProfileError
    from tailright.profiles.schema import validate

    def problem(value: Any) -> str | None:
        try:
            validate(*with_parameters(robot, surface, {**fixed, path: value}, check=False))
        except ProfileError as exc:
            return exc.message
        return None

    ends = distribution.ends()
    labels = ("low", "high") if distribution.kind != "choice" else ("value",) * len(ends)
    for end, value in zip(labels, ends, strict=True):
        message = problem(value)
        if message is None:
            continue
        if distribution.kind not in ("normal", "lognormal"):
            which = "a value" if distribution.kind == "choice" else end
            raise TailrightInputError(f"{which} of the distribution is not physical: {message}", source=source, key=key)
        inside, outside = 0.5, (0.0 if end == "low" else 1.0)
        if problem(distribution.ppf([inside])[0]) is not None:
            probability = 0.5
        else:  # the quantile where the draws stop being physical; its message is the check that binds
            for _ in range(60):
                middle = 0.5 * (inside + outside)
                found = problem(distribution.ppf([middle])[0])
                if found is None:
                    inside = middle
                elif found.split(", got")[0] == message.split(", got")[0]:
                    outside = middle  # (the same check as at the end: its message there reads better)
                else:
                    outside, message = middle, found
            probability = outside if end == "low" else 1.0 - outside
        raise TailrightInputError(
            f"{distribution.kind} draws non-physical values with probability {probability:.2g} ({message}); "
            "draws are never clipped: narrow it, or use truncnormal with low and high inside the physical range",
            source=source,
            key=key,
        )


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
    "TERRAIN_SEED",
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
