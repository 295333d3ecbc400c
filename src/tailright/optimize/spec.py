"""Optimisation specs: YAML -> a validated :class:`OptimizeSpec`, every error before any evaluation.

A spec (``examples/optimize.yaml``)::

    robot: velociroach
    surfaces: [wood, polystyrene, loose-rocks]   # default: the seven Table II surfaces
    flight: physical                             # paper | ballistic | physical (default)
    variables:
      tail.length: {from: 5 cm, to: 15 cm}       # a range; optional step:, log: true, integer: true
      motor: {choice: catalog}                   # or a list of motor profile names / files
    objectives:
      - {minimize: worst.settle_time_ms}
      - {minimize: added_mass_g}
    constraints: [righted_all]
    trials: 200
    seed: 1

The tail drive: ``controller: swing`` (or ``reflex``, ``open-loop``, a file) and ``battery:
lipo-1s-300mah`` name its parts, as ``set: {controller: swing}`` does; ``controller.kp`` and the other
``controller.*`` / ``battery.*`` parameter paths are variables like any other, checked up front on
every controller a design can have (the open-loop controller has no gains); ``controller`` and
``battery`` can be choices too. The drive's outputs ``worst.`` / ``mean.`` ``battery_energy_J`` and
``peak_current_A`` need it (a battery or a PID controller on every design) and ``flight: physical``.

Monte-Carlo (``examples/optimize-robust.yaml``): ``uncertain:`` (the sweep's block, passed to the sweep
parser unchanged: its distributions, checks and errors), ``samples:`` (trials per surface) and
``uncertain_seed:`` (the draws' seed; ``seed:`` stays the sampler's) make every design ``samples`` trials
per surface, with the outputs :data:`~tailright.optimize.metrics.MONTE_CARLO_METRICS`
(``worst.success_probability``, ...) and the constraint ``{success_probability: P}``. Every design gets the
same draws (common random numbers), and the rough surfaces stay rough, a terrain seed drawn per trial.

Other keys: ``profiles`` (folders), ``set`` (parameter paths and parts held fixed, as in sweeps),
``options`` (the terrestrial model's options: ``initial_slip``, ``max_time``, ...), ``sampler``
(``tpe``, ``nsga2`` or ``random``, or ``{name: nsga2, population_size: 20}``), ``description``.

The evaluation space is a :class:`~tailright.sweep.spec.SweepSpec` of the terrestrial model with a
``surface`` axis and one axis per variable, built by the sweep parser itself
(:func:`tailright.sweep.spec.parse_spec`): the profiles, the ``set:`` block, the options, the
parameter paths and the motor names are validated exactly as a sweep validates them, and a trial's
design is evaluated as the sweep points (design, surface) would be (:mod:`tailright.optimize.objectives`).

Errors are one line naming the spec file and the key (``optimize.yaml: variables.tail.length: ...``).

The parts of a spec each have their module: :mod:`~tailright.optimize.variables` (the ``variables:``
block), :mod:`~tailright.optimize.goals` (objectives and constraints), :mod:`~tailright.optimize.metrics`
(the outputs they name) and :mod:`~tailright.optimize.checks` (the robots' checks before the first trial).
"""

from __future__ import annotations

import hashlib
import json
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tailright.design.paper import PAPER_SURFACES
from tailright.errors import TailrightInputError
from tailright.optimize.checks import (
    DRIVE_PARTS,
    check_drive,
    check_gear_ratios,
    check_motor_masses,
    drive_robots,
)
from tailright.optimize.goals import Constraint, Objective, parse_constraints, parse_objectives
from tailright.optimize.variables import Variable, parse_variables, profile_names, si_axes
from tailright.sweep.spec import SweepSpec, check_top_keys, parse_spec

TOP_KEYS: tuple[str, ...] = (
    "robot",
    "surfaces",
    "flight",
    "controller",
    "battery",
    "profiles",
    "description",
    "set",
    "options",
    "variables",
    "objectives",
    "constraints",
    "trials",
    "seed",
    "sampler",
    "uncertain",
    "samples",
    "uncertain_seed",
)
DEFAULT_FLIGHT = "physical"
DEFAULT_TRIALS = 100
SAMPLERS: tuple[str, ...] = ("tpe", "nsga2", "random")


@dataclass
class OptimizeSpec:
    """A validated optimisation spec (:func:`load_optimize_spec`, :func:`parse_optimize_spec`)."""

    source: str
    text: str
    sweep: SweepSpec
    """The evaluation space: terrestrial model, base profiles, options, a ``surface`` axis and the variables."""
    surfaces: tuple[str, ...]
    variables: tuple[Variable, ...]
    objectives: tuple[Objective, ...]
    constraints: tuple[Constraint, ...]
    trials: int
    seed: int | None
    sampler: str
    sampler_options: dict[str, Any] = field(default_factory=dict)
    description: str = ""
    drive: bool = False
    """Whether every design runs the electrical drive (a battery or a PID controller): the drive's
    outputs (:data:`~tailright.optimize.metrics.DRIVE_OUTPUTS`) are defined."""

    @property
    def monte_carlo(self) -> bool:
        """Whether a design is evaluated by Monte-Carlo (an ``uncertain:`` block): ``samples`` trials per surface."""
        return self.sweep.trials is not None

    @property
    def samples(self) -> int:
        """Trials per surface of a design: the ``uncertain:`` block's ``samples``, else one."""
        return self.sweep.trials.samples if self.sweep.trials is not None else 1

    @property
    def flight(self) -> str:
        return str(self.sweep.options["flight"])

    @property
    def directions(self) -> list[str]:
        return [o.direction for o in self.objectives]

    @property
    def needs_quasi_static(self) -> bool:
        """Whether a trial must run the quasi-static model (a margin objective or constraint)."""
        return any(o.metric == "quasi_static_margin" for o in self.objectives) or any(
            c.kind == "quasi_static_margin" or c.metric == "quasi_static_margin" for c in self.constraints
        )

    def canonical(self) -> dict[str, Any]:
        """Everything that defines the study's trials (not the budget: ``--trials`` may extend a study)."""
        return {
            "evaluation": self.sweep.canonical(),
            "variables": [v.canonical() for v in self.variables],
            "objectives": [[o.metric, o.direction] for o in self.objectives],
            "constraints": [[c.name, c.kind, c.metric, c.limit, c.sense] for c in self.constraints],
            "seed": self.seed,
            "sampler": [self.sampler, self.sampler_options],
        }

    def fingerprint(self) -> str:
        """Hash of :meth:`canonical`: a stored study made by a different spec is never continued."""
        text = json.dumps(self.canonical(), sort_keys=True, separators=(",", ":"), default=str)
        return hashlib.sha256(text.encode()).hexdigest()[:16]


# --------------------------------------------------------------------------------------
# Parsing


def load_optimize_spec(path: str | Path, *, profiles_dirs: Sequence[str | Path] | None = None) -> OptimizeSpec:
    """Read and validate the spec file ``path`` (errors name the file and the key)."""
    from tailright.profiles.load import display_path, read_yaml

    spec_path = Path(path)
    data = read_yaml(spec_path)
    return parse_optimize_spec(
        data,
        source=display_path(spec_path),
        text=spec_path.read_text(encoding="utf-8"),
        base_dir=spec_path.parent,
        profiles_dirs=profiles_dirs,
    )


def parse_optimize_spec(
    data: Mapping[str, Any],
    *,
    source: str = "<spec>",
    text: str = "",
    base_dir: Path | None = None,
    profiles_dirs: Sequence[str | Path] | None = None,
) -> OptimizeSpec:
    """Validate a spec mapping (see the module docstring)."""
    from tailright.sweep.models import get_model

    check_top_keys(data, TOP_KEYS, source)
    monte_carlo = "uncertain" in data
    if not monte_carlo and ("samples" in data or "uncertain_seed" in data):
        raise TailrightInputError(
            "samples: and uncertain_seed: go with an uncertain: block (the distributions to draw)",
            source=source,
            key="samples" if "samples" in data else "uncertain_seed",
        )
    model = get_model("terrestrial")

    flight = data.get("flight", DEFAULT_FLIGHT)
    flights = model.options["flight"].choices  # the flight rules of the evaluation model
    if flight not in flights:
        raise TailrightInputError(f"expected one of {', '.join(flights)}, got {flight!r}", source=source, key="flight")
    options = data.get("options") or {}
    if not isinstance(options, Mapping):
        raise TailrightInputError(f"expected a mapping of model options, got {options!r}", source=source, key="options")
    if "flight" in options:
        raise TailrightInputError(
            "give the flight rule as the top-level flight: key", source=source, key="options.flight"
        )

    surfaces = _surfaces(data.get("surfaces"), source)
    variables, variable_axes, variable_keys = parse_variables(
        data.get("variables"), model, source, profiles_dirs, base_dir
    )
    sweep_axes: dict[str, Any] = {"surface": list(surfaces), **variable_axes}
    choice_keys: dict[str, str] = {"axes.surface": "surfaces", **variable_keys}
    sweep_data, sweep_keys = _sweep_data(
        data, flight, options, surfaces, si_axes(sweep_axes, variables), source, monte_carlo
    )
    choice_keys.update(sweep_keys)
    try:
        sweep = parse_spec(sweep_data, source=source, text=text, base_dir=base_dir, profiles_dirs=profiles_dirs)
    except TailrightInputError as exc:
        raise _renamed(exc, choice_keys) from None
    check_gear_ratios(sweep, variables, source)
    robots = drive_robots(sweep)
    controller_key = _controller_key(sweep, data)
    check_drive(sweep, variables, robots, flight, source, controller_key)
    drive = all(robot.has_drive for _, robot in robots)

    objectives = parse_objectives(data.get("objectives"), flight, drive, source, monte_carlo)
    constraints = parse_constraints(data.get("constraints"), flight, drive, source, monte_carlo)
    if any(o.metric in ("added_mass_g", "motor_mass_g") for o in objectives) or any(
        c.kind == "mass_budget" or c.metric in ("added_mass_g", "motor_mass_g") for c in constraints
    ):
        check_motor_masses(sweep, variables, source)

    trials = data.get("trials", DEFAULT_TRIALS)
    if isinstance(trials, bool) or not isinstance(trials, int) or trials < 1:
        raise TailrightInputError(
            f"expected a positive whole number of trials, got {trials!r}", source=source, key="trials"
        )
    seed = data.get("seed")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int) or seed < 0):
        raise TailrightInputError(f"expected a non-negative whole number, got {seed!r}", source=source, key="seed")
    sampler, sampler_options = _sampler(data.get("sampler"), len(objectives), source)
    return OptimizeSpec(
        source=source,
        text=text,
        sweep=sweep,
        surfaces=tuple(surfaces),
        variables=tuple(variables),
        objectives=tuple(objectives),
        constraints=tuple(constraints),
        trials=trials,
        seed=seed,
        sampler=sampler,
        sampler_options=sampler_options,
        description=str(data.get("description") or ""),
        drive=drive,
    )


def _surfaces(raw: Any, source: str) -> list[str]:
    if raw is None:
        return list(PAPER_SURFACES)
    return profile_names(raw, "surface", source, "surfaces", "expected a list of surface names or files")


def _sweep_data(
    data: Mapping[str, Any],
    flight: str,
    options: Mapping[str, Any],
    surfaces: Sequence[str],
    axes: dict[str, Any],
    source: str,
    monte_carlo: bool,
) -> tuple[dict[str, Any], dict[str, str]]:
    """The sweep spec of the evaluation space (the terrestrial model over the surfaces and the variables'
    ``axes``), and the sweep parser's keys of it named as this spec names them (``set.controller`` ->
    ``controller``)."""
    sweep_data: dict[str, Any] = {
        "model": "terrestrial",
        "robot": data.get("robot", "velociroach"),
        "surface": surfaces[0],
        "options": {**options, "flight": flight},
        "axes": axes,
    }
    for key in ("profiles", "set", "description"):
        if key in data:
            sweep_data[key] = data[key]
    sweep_data["set"] = _with_drive_parts(data, source)
    choice_keys = {f"set.{part}": part for part in DRIVE_PARTS if part in data}
    if monte_carlo:  # the sweep's own block: the parser validates it (its seed: is our uncertain_seed:)
        sweep_data["uncertain"] = data["uncertain"]
        for key, sweep_key in (("samples", "samples"), ("uncertain_seed", "seed")):
            if key in data:
                sweep_data[sweep_key] = data[key]
        choice_keys["seed"] = "uncertain_seed"
    fixed = sweep_data.get("set")
    if (
        flight == "physical"
        and not monte_carlo
        and (fixed is None or isinstance(fixed, Mapping))
        and not any(str(path) in ("surface.roughness", "surface.terrain_seed") for path in (fixed or {}))
    ):
        # rough surfaces on their mean plane, as in motor-size: one random profile would rank the designs by
        # its luck; set surface.terrain_seed (or surface.roughness) to run them on a rough profile. A Monte-Carlo
        # evaluation runs them rough: every trial draws its terrain seed (the sweep's rule), the same for every design
        sweep_data["set"] = {**(fixed or {}), "surface.roughness": "0 m"}
    return sweep_data, choice_keys


def _controller_key(sweep: SweepSpec, data: Mapping[str, Any]) -> str:
    """Where the spec names its controller (the robot file's own: ``robot``): the key its errors name."""
    raw_set = data.get("set")
    return (
        "variables.controller.choice"
        if "controller" in sweep.components
        else "controller"
        if "controller" in data
        else "set.controller"
        if isinstance(raw_set, Mapping) and "controller" in raw_set
        else "robot"
    )


def _renamed(exc: TailrightInputError, keys: Mapping[str, str]) -> TailrightInputError:
    """A sweep-parser error with the sweep's keys (``axes.motor[3]``) named as this spec names them."""
    key = exc.key or ""
    for old, new in keys.items():
        if key == old or key.startswith((old + "[", old + ".")):
            key = new + key[len(old) :]
            break
    # the sweep's axes are this spec's surfaces and variables ("'tail.length' is already swept by axes.tail.length")
    message = re.sub(r"\baxes\.surface\b", "surfaces", exc.message)
    message = re.sub(r"\baxes\.", "variables.", message)
    return type(exc)(message, source=exc.source, key=key or None)


def _with_drive_parts(data: Mapping[str, Any], source: str) -> dict[str, Any]:
    """The ``set:`` block with the top-level ``controller:`` / ``battery:`` parts added (named once)."""
    raw_set = data.get("set") or {}
    if not isinstance(raw_set, Mapping):
        return raw_set  # the sweep parser says what is wrong with it
    fixed = dict(raw_set)
    for part in DRIVE_PARTS:
        if part not in data:
            continue
        if part in fixed:
            raise TailrightInputError(f"the {part} is named twice: here and in set:", source=source, key=part)
        if part in (data.get("variables") or {}):
            raise TailrightInputError(f"the {part} is named twice: here and in variables:", source=source, key=part)
        fixed[part] = data[part]
    return fixed


def _sampler(raw: Any, n_objectives: int, source: str) -> tuple[str, dict[str, Any]]:
    """``tpe`` for one objective, ``nsga2`` for several, unless the spec names one."""
    if raw is None:
        return ("tpe" if n_objectives == 1 else "nsga2"), {}
    options: dict[str, Any] = {}
    if isinstance(raw, Mapping):
        if "name" not in raw:
            raise TailrightInputError("missing key: the sampler's name", source=source, key="sampler.name")
        options = {str(k): v for k, v in raw.items() if k != "name"}
        raw = raw["name"]
    if raw not in SAMPLERS:
        raise TailrightInputError(f"expected one of {', '.join(SAMPLERS)}, got {raw!r}", source=source, key="sampler")
    allowed = {"tpe": ("n_startup_trials",), "nsga2": ("population_size",), "random": ()}[str(raw)]
    for k, v in options.items():
        if k not in allowed:
            raise TailrightInputError(
                f"unknown {raw} sampler option; options: {', '.join(allowed) or '(none)'}",
                source=source,
                key=f"sampler.{k}",
            )
        minimum = 2 if k == "population_size" else 1
        if isinstance(v, bool) or not isinstance(v, int) or v < minimum:
            raise TailrightInputError(
                f"expected a whole number >= {minimum}, got {v!r}", source=source, key=f"sampler.{k}"
            )
    return str(raw), options


__all__ = [
    "PAPER_SURFACES",
    "OptimizeSpec",
    "load_optimize_spec",
    "parse_optimize_spec",
]
