"""The blocks of a sweep spec, parsed and checked one by one (:func:`tailright.sweep.spec.parse_spec` runs them in
order): the ``model:``, the profile folders and the profiles the spec names (:class:`Profiles`), the ``set:``
block (:class:`SetBlock`), the ``options:``, and the groups of ``axes:``, ``sampling:`` and ``uncertain:``
(with ``samples:`` and ``seed:``), whose distributions are checked to draw physical values.

The spec's reference is :mod:`tailright.sweep.spec`'s docstring; what an axis path means and its values are
:mod:`tailright.sweep.axes`'s. Errors are one line naming the spec file and the key.
"""

from __future__ import annotations

import difflib
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.profiles.parameters import PARAMETER_PATHS
from tailright.profiles.schema import Robot, Surface
from tailright.profiles.variants import COMPONENTS, with_component, with_parameters
from tailright.sweep.axes import AxisPath, Group, _claim, _sampling_group, _values, _zip_group, axis_path
from tailright.sweep.models import get_model
from tailright.sweep.models.model import Model
from tailright.sweep.uncertain import Trials


def spec_model(data: Mapping[str, Any], source: str) -> Model:
    """The spec's ``model:`` (required)."""
    if "model" not in data:
        raise TailrightInputError(
            "missing key: which model to run (terrestrial, quasi-static or aerial)", source=source, key="model"
        )
    return get_model(str(data["model"]), source=source)


def profile_dirs(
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
class Profiles:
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
class SetBlock:
    """The ``set:`` block: parameter paths held at one value (SI) and ``motor``/``tail``/``shell`` parts."""

    values: dict[str, float]
    parts: dict[str, Any]

    def apply(self, base: Robot, surface: Surface, key: str, source: str) -> Robot:
        """``base`` with the parts swapped in, checked with the parameter paths (on ``surface``); the
        parameter paths themselves are applied per point (:class:`~tailright.sweep.points.Resolver`)."""
        from tailright.errors import ProfileError
        from tailright.profiles.validation import validate

        for kind, part in self.parts.items():
            base = with_component(base, kind, part)
        try:
            validate(with_parameters(base, surface, self.values, check=False)[0], surface)
        except ProfileError as exc:
            where = f"set.{exc.key}" if key == "robot" else f"{key}: set.{exc.key}"
            raise TailrightInputError(exc.message, source=source, key=where) from None
        return base


def set_block(data: Mapping[str, Any], model: Model, profiles: Profiles) -> SetBlock:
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
    return SetBlock(fixed, fixed_parts)


def options_block(data: Mapping[str, Any], model: Model, source: str) -> dict[str, Any]:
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


def groups_block(
    data: Mapping[str, Any], model: Model, profiles: Profiles, robot: Robot, surface: Surface, fixed: SetBlock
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


def group_profiles(
    groups: list[Group], profiles: Profiles, fixed: SetBlock, surface: Surface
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


def check_end_mass(model: Model, options: Mapping[str, Any], groups: list[Group], source: str) -> None:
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

    def parse_value(value: Any, k: str, axis: AxisPath = axis) -> Any:
        return axis.parse(value, source=source, key=k)

    distribution = parse_distribution(
        spec,
        parse_value=parse_value,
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
    from tailright.profiles.validation import validate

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


__all__ = [
    "TERRAIN_SEED",
    "TERRAIN_SEED_DISTRIBUTION",
    "Profiles",
    "SetBlock",
    "check_end_mass",
    "group_profiles",
    "groups_block",
    "options_block",
    "profile_dirs",
    "set_block",
    "spec_model",
]
