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

The tail drive (issue 12): ``controller: swing`` (or ``reflex``, ``open-loop``, a file) and ``battery:
lipo-1s-300mah`` name its parts, as ``set: {controller: swing}`` does; ``controller.kp`` and the other
``controller.*`` / ``battery.*`` parameter paths are variables like any other, checked up front on
every controller a design can have (the open-loop controller has no gains); ``controller`` and
``battery`` can be choices too. The drive's outputs ``worst.`` / ``mean.`` ``battery_energy_J`` and
``peak_current_A`` need it (a battery or a PID controller on every design) and ``flight: physical``.

Monte-Carlo (``examples/optimize-robust.yaml``): ``uncertain:`` (the sweep's block, passed to the sweep
parser unchanged: its distributions, checks and errors), ``samples:`` (trials per surface) and
``uncertain_seed:`` (the draws' seed; ``seed:`` stays the sampler's) make every design ``samples`` trials
per surface, with the outputs :data:`MONTE_CARLO_METRICS` (``worst.success_probability``, ...) and the
constraint ``{success_probability: P}``. Every design gets the same draws (common random numbers), and
the rough surfaces stay rough, a terrain seed drawn per trial.

Other keys: ``profiles`` (folders), ``set`` (parameter paths and parts held fixed, as in sweeps),
``options`` (the terrestrial model's options: ``initial_slip``, ``max_time``, ...), ``sampler``
(``tpe``, ``nsga2`` or ``random``, or ``{name: nsga2, population_size: 20}``), ``description``.

The evaluation space is a :class:`~tailright.sweep.spec.SweepSpec` of the terrestrial model with a
``surface`` axis and one axis per variable, built by the sweep parser itself
(:func:`tailright.sweep.spec.parse_spec`): the profiles, the ``set:`` block, the options, the
parameter paths and the motor names are validated exactly as a sweep validates them, and a trial's
design is evaluated as the sweep points (design, surface) would be (:mod:`tailright.optimize.objectives`).

Errors are one line naming the spec file and the key (``optimize.yaml: variables.tail.length: ...``).
"""

from __future__ import annotations

import difflib
import hashlib
import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tailright.design.paper import PAPER_SURFACES
from tailright.errors import TailrightInputError
from tailright.sweep.spec import AxisPath, SweepSpec, axis_path, check_top_keys, parse_spec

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
FLIGHTS: tuple[str, ...] = ("paper", "ballistic", "physical")
DEFAULT_FLIGHT = "physical"
DEFAULT_TRIALS = 100
SAMPLERS: tuple[str, ...] = ("tpe", "nsga2", "random")
CHOICE_KINDS: tuple[str, ...] = ("motor", "tail", "shell", "controller", "battery")
"""Variables whose values are profiles (a choice, ``{choice: [...]}``); ``motor`` also takes ``catalog``."""
DRIVE_PARTS: tuple[str, ...] = ("controller", "battery")
"""Top-level keys naming the tail drive's parts (as ``set: {controller: swing}`` does)."""

MONTE_CARLO_NOTE = (
    "is an output of the Monte-Carlo evaluation: add an uncertain: block with samples: and uncertain_seed: "
    "(as in examples/optimize-robust.yaml)"
)
DRIVE_NOTE = (
    "is an output of the electrical drive: name a battery or a PID controller "
    "(controller: swing, battery: lipo-1s-300mah)"
)


# --------------------------------------------------------------------------------------
# Metrics: what a trial measures (objectives and constraints name these)

PER_SURFACE: dict[str, bool] = {
    "righting_time_ms": False,
    "settle_time_ms": True,
    "decided_time_ms": True,
    "motor_work_J": False,
    "friction_work_J": False,
    "impact_loss_J": True,
    "lock_loss_J": True,
    "battery_energy_J": True,
    "peak_current_A": True,
}
"""Per-surface outputs of the terrestrial model (sweep columns) that ``worst.X`` / ``mean.X`` aggregate;
the value says whether the output needs ``flight: physical``. ``worst`` is the largest over the surfaces."""
DRIVE_OUTPUTS: tuple[str, ...] = ("battery_energy_J", "peak_current_A")
"""Per-surface outputs of the electrical drive (issue 12: null on the ideal torque law): they need a
battery or a PID controller on every design (:attr:`tailright.profiles.schema.Robot.has_drive`)."""
AGGREGATES: tuple[str, ...] = ("worst", "mean")
DESIGN_METRICS: dict[str, str] = {
    "added_mass_g": "tail mass + motor mass (g): what the righting system adds to the robot",
    "tail_mass_g": "tail mass (g)",
    "motor_mass_g": "motor mass (g)",
    "righted_surfaces": "number of surfaces on which the robot rights",
    "quasi_static_margin": "stall torque / the largest quasi-static required torque over the surfaces (section II.C)",
    "peak_power_W": "the motor's peak mechanical power tau_s omega_nl / 4 (W)",
}
MONTE_CARLO_METRICS: dict[str, str] = {
    "worst.success_probability": "the smallest success probability over the surfaces",
    "mean.success_probability": "the mean success probability over the surfaces",
    "worst.success_ci_low": "the smallest Wilson 95 % lower bound of the success probability over the surfaces",
}
"""The outputs of a Monte-Carlo evaluation (an ``uncertain:`` block): ``worst`` is the worst case, here the
smallest (of times, the largest)."""
PENDING_METRICS: dict[str, str] = {
    "success_probability": MONTE_CARLO_NOTE,
    "success_ci_low": MONTE_CARLO_NOTE,
}
"""Outputs that need a block the spec does not have: an objective or constraint on them is a one-line
error that says which block to add."""


def metric_names(physical: bool = True, drive: bool = True, monte_carlo: bool = False) -> list[str]:
    """Every metric a trial can report (``worst.settle_time_ms``, ``added_mass_g``, ...)."""
    names = [
        f"{a}.{q}"
        for q, needs_physical in PER_SURFACE.items()
        if (physical or not needs_physical) and (drive or q not in DRIVE_OUTPUTS)
        for a in AGGREGATES
    ]
    if monte_carlo:
        names += list(MONTE_CARLO_METRICS)
    return names + list(DESIGN_METRICS)


def metric_column(name: str) -> str:
    """The table column of a metric: ``worst.settle_time_ms`` -> ``worst_settle_time_ms``."""
    return name.replace(".", "_")


def check_metric(
    name: Any, *, flight: str, source: str, key: str, drive: bool = False, monte_carlo: bool = False
) -> str:
    """``name`` if it is a metric this spec can compute, else a one-line error (with a suggestion).

    ``drive``: whether every design runs the electrical drive (the drive's outputs need it);
    ``monte_carlo``: whether the spec has an ``uncertain:`` block (the success probability needs it)."""
    if not isinstance(name, str) or not name.strip():
        raise TailrightInputError(
            f"expected an output name such as worst.settle_time_ms, got {name!r}", source=source, key=key
        )
    name = name.strip()
    base = name.split(".", 1)[1] if name.startswith(tuple(f"{a}." for a in AGGREGATES)) else name
    if base in PENDING_METRICS and not monte_carlo:
        raise TailrightInputError(f"{name!r} {PENDING_METRICS[base]}", source=source, key=key)
    if base in PENDING_METRICS and name not in MONTE_CARLO_METRICS:
        raise TailrightInputError(
            f"no output {name!r}; the success outputs: {', '.join(MONTE_CARLO_METRICS)}", source=source, key=key
        )
    if name in PER_SURFACE:
        raise TailrightInputError(
            f"{name!r} is per surface: write worst.{name} (the largest over the surfaces) or mean.{name}",
            source=source,
            key=key,
        )
    physical = flight == "physical"
    if name in metric_names(physical, drive, monte_carlo):
        return name
    if name in metric_names(True, drive):
        raise TailrightInputError(
            f"{name!r} is an output of the physical maneuver: set flight: physical", source=source, key=key
        )
    if name in metric_names(True, True):
        raise TailrightInputError(f"{name!r} {DRIVE_NOTE}", source=source, key=key)
    known = metric_names(physical, drive, monte_carlo)
    close = difflib.get_close_matches(name, known, n=1)
    hint = f" (did you mean {close[0]!r}?)" if close else ""
    raise TailrightInputError(f"no output {name!r}{hint}; outputs: {', '.join(known)}", source=source, key=key)


# --------------------------------------------------------------------------------------
# The parts of a spec


@dataclass(frozen=True)
class Variable:
    """One design variable: a parameter path (or option) with a range or a list, or a profile choice.

    Values are SI floats (``low``, ``high``, ``step``) or profile names (``choices``); the Optuna
    parameter is named by the path and holds the SI value (or the name).
    """

    path: str
    axis: AxisPath
    low: float | None = None
    high: float | None = None
    step: float | None = None
    log: bool = False
    integer: bool = False
    choices: tuple[Any, ...] = ()

    @property
    def column(self) -> str:
        """The table column (``tail_length_cm``, ``motor``, ``gear_ratio``)."""
        return self.axis.column

    @property
    def is_choice(self) -> bool:
        return bool(self.choices)

    def distribution(self) -> Any:
        """The Optuna distribution of this variable."""
        from optuna.distributions import CategoricalDistribution, FloatDistribution, IntDistribution

        if self.is_choice:
            return CategoricalDistribution(list(self.choices))
        assert self.low is not None and self.high is not None
        if self.integer:
            return IntDistribution(int(self.low), int(self.high), log=self.log, step=int(self.step or 1))
        return FloatDistribution(self.low, self.high, log=self.log, step=self.step)

    def canonical(self) -> dict[str, Any]:
        if self.is_choice:
            return {"path": self.path, "choices": list(self.choices)}
        return {
            "path": self.path,
            "low": self.low,
            "high": self.high,
            "step": self.step,
            "log": self.log,
            "integer": self.integer,
        }


@dataclass(frozen=True)
class Objective:
    """A metric and its direction (``minimize`` or ``maximize``)."""

    metric: str
    direction: str

    @property
    def column(self) -> str:
        return metric_column(self.metric)

    @property
    def sign(self) -> float:
        """+1 to minimise, -1 to maximise: ``sign * value`` is minimised."""
        return 1.0 if self.direction == "minimize" else -1.0


@dataclass(frozen=True)
class Constraint:
    """One constraint; its value is a violation, feasible when <= 0.

    ``kind``: ``righted_all`` (surfaces not righted), ``mass_budget`` (added mass - budget, g),
    ``quasi_static_margin`` (safety factor - margin), ``bound`` (``metric`` above ``limit`` for
    ``sense="max"``, below it for ``"min"``, in the metric's unit).
    """

    name: str
    kind: str
    metric: str | None = None
    limit: float | None = None
    sense: str = "max"

    @property
    def column(self) -> str:
        """The table column of the violation: ``violation_righted_all``, ``violation_mass_budget``."""
        return f"violation_{self.name.replace('.', '_')}"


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
    outputs (:data:`DRIVE_OUTPUTS`) are defined."""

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
    if flight not in FLIGHTS:
        raise TailrightInputError(f"expected one of {', '.join(FLIGHTS)}, got {flight!r}", source=source, key="flight")
    options = data.get("options") or {}
    if not isinstance(options, Mapping):
        raise TailrightInputError(f"expected a mapping of model options, got {options!r}", source=source, key="options")
    if "flight" in options:
        raise TailrightInputError(
            "give the flight rule as the top-level flight: key", source=source, key="options.flight"
        )

    surfaces = _surfaces(data.get("surfaces"), source)
    raw_variables = data.get("variables")
    if not isinstance(raw_variables, Mapping) or not raw_variables:
        raise TailrightInputError(
            "expected a mapping of design variables (parameter paths, motor) to ranges", source=source, key="variables"
        )

    variables: list[Variable] = []
    sweep_axes: dict[str, Any] = {"surface": list(surfaces)}
    choice_keys: dict[str, str] = {"axes.surface": "surfaces"}
    for raw_path, raw in raw_variables.items():
        path = str(raw_path)
        key = f"variables.{path}"
        if path in ("surface", "robot"):
            raise TailrightInputError(
                f"{path!r} is not a design variable: the robot is the spec's robot:, the surfaces its surfaces:",
                source=source,
                key=key,
            )
        axis = axis_path(path, model, source=source, key=key)
        if axis.kind == "option" and path == "options.flight":
            raise TailrightInputError("the flight rule is not a design variable", source=source, key=key)
        if axis.profile:
            names = _choice_names(path, raw, source, key, profiles_dirs, base_dir)
            sweep_axes[path] = names
            choice_keys[f"axes.{path}"] = f"{key}.choice"
            variables.append(Variable(path, axis, choices=tuple(names)))
        else:
            variable = _numeric_variable(path, axis, raw, source, key)
            variables.append(variable)
            # the sweep parser validates the path once more and records it as an axis of the space
            sweep_axes[path] = list(variable.choices) if variable.is_choice else [variable.low, variable.high]

    sweep_data: dict[str, Any] = {
        "model": "terrestrial",
        "robot": data.get("robot", "velociroach"),
        "surface": surfaces[0],
        "options": {**options, "flight": flight},
        "axes": _si_axes(sweep_axes, variables),
    }
    for key in ("profiles", "set", "description"):
        if key in data:
            sweep_data[key] = data[key]
    sweep_data["set"] = _with_drive_parts(data, source)
    choice_keys.update({f"set.{part}": part for part in DRIVE_PARTS if part in data})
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
    try:
        sweep = parse_spec(sweep_data, source=source, text=text, base_dir=base_dir, profiles_dirs=profiles_dirs)
    except TailrightInputError as exc:
        raise _renamed(exc, choice_keys) from None
    _check_profiles(sweep, variables, source)
    drive_robots = _drive_robots(sweep)
    raw_set = data.get("set")
    controller_key = (
        "variables.controller.choice"
        if "controller" in sweep.components
        else "controller"
        if "controller" in data
        else "set.controller"
        if isinstance(raw_set, Mapping) and "controller" in raw_set
        else "robot"
    )  # where the spec names its controller (the robot file's own: robot)
    _check_drive(sweep, variables, drive_robots, flight, source, controller_key)
    drive = all(robot.has_drive for _, robot in drive_robots)

    objectives = _objectives(data.get("objectives"), flight, drive, source, monte_carlo)
    constraints = _constraints(data.get("constraints"), flight, drive, source, monte_carlo)
    if any(o.metric in ("added_mass_g", "motor_mass_g") for o in objectives) or any(
        c.kind == "mass_budget" or c.metric in ("added_mass_g", "motor_mass_g") for c in constraints
    ):
        _check_motor_masses(sweep, variables, source)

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
    return _names(raw, "surface", source, "surfaces", "expected a list of surface names or files")


def _names(raw: Any, kind: str, source: str, key: str, empty: str) -> list[str]:
    """A non-empty list of distinct profile names or files (one name alone is a list of one)."""
    items = [raw] if isinstance(raw, str) else raw
    if not isinstance(items, list) or not items:
        raise TailrightInputError(empty, source=source, key=key)
    names: list[str] = []
    for i, item in enumerate(items):
        if not isinstance(item, str) or not item.strip():
            raise TailrightInputError(
                f"expected a {kind} profile name or file, got {item!r}", source=source, key=f"{key}[{i}]"
            )
        if item.strip() in names:
            raise TailrightInputError(f"{item!r} is listed twice", source=source, key=f"{key}[{i}]")
        names.append(item.strip())
    return names


def _choice_names(
    path: str, raw: Any, source: str, key: str, profiles_dirs: Sequence[str | Path] | None, base_dir: Path | None
) -> list[str]:
    """The profile names of a ``motor``/``tail``/``shell`` variable: a list, ``{choice: [...]}`` or
    ``{choice: catalog}`` (motors; ``line:`` keeps one motor line)."""
    line = None
    if isinstance(raw, Mapping):
        allowed = ("choice", "line") if path == "motor" else ("choice",)
        for k in raw:
            if k not in allowed:
                raise TailrightInputError(
                    f"unknown key; a {path} variable is {{choice: [...]}}"
                    + (" or {choice: catalog, line: LINE}" if path == "motor" else ""),
                    source=source,
                    key=f"{key}.{k}",
                )
        if "choice" not in raw:
            raise TailrightInputError("missing key: the profiles to choose from", source=source, key=f"{key}.choice")
        line = raw.get("line")
        raw = raw["choice"]
    if raw == "catalog":
        if path != "motor":
            raise TailrightInputError(
                "only the motor has a catalog; list the profiles", source=source, key=f"{key}.choice"
            )
        from tailright.profiles.catalog import catalog

        dirs = [str(d) for d in (profiles_dirs or [])]
        names = [m.name for m in catalog(dirs or None, line)]
        if not names:
            raise TailrightInputError(f"the catalog has no motor of line {line!r}", source=source, key=f"{key}.line")
        return names
    if line is not None:
        raise TailrightInputError("line: goes with choice: catalog", source=source, key=f"{key}.line")
    return _names(raw, path, source, f"{key}.choice", f"expected a list of {path} profile names or files, or catalog")


RANGE_KEYS: tuple[str, ...] = ("from", "to", "step", "log", "integer")


def _numeric_variable(path: str, axis: AxisPath, raw: Any, source: str, key: str) -> Variable:
    """``{from, to}`` (+ ``step``, ``log``, ``integer``) or ``{choice: [values]}`` of a number path."""
    if not axis.numeric:
        raise TailrightInputError(f"{path!r} is not a number: give {{choice: [...]}}", source=source, key=key)
    if isinstance(raw, list) or (isinstance(raw, Mapping) and "choice" in raw):
        items = raw if isinstance(raw, list) else raw["choice"]
        if isinstance(raw, Mapping) and set(raw) != {"choice"}:
            raise TailrightInputError("a choice takes no other keys", source=source, key=key)
        if not isinstance(items, list) or not items:
            raise TailrightInputError("expected a non-empty list of values", source=source, key=f"{key}.choice")
        values = [axis.parse(v, source=source, key=f"{key}.choice[{i}]") for i, v in enumerate(items)]
        if len(set(values)) != len(values):
            raise TailrightInputError("a value is listed twice", source=source, key=f"{key}.choice")
        return Variable(path, axis, choices=tuple(values))
    if not isinstance(raw, Mapping):
        raise TailrightInputError(
            f"expected a range {{from, to}} (optional step, log, integer) or {{choice: [...]}}, got {raw!r}",
            source=source,
            key=key,
        )
    for k in raw:
        if k not in RANGE_KEYS:
            close = difflib.get_close_matches(str(k), RANGE_KEYS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            raise TailrightInputError(
                f"unknown range key{hint}; a range is {{from, to}} with optional step, log, integer",
                source=source,
                key=f"{key}.{k}",
            )
    for k in ("from", "to"):
        if k not in raw:
            raise TailrightInputError("missing range key; a range is {from, to}", source=source, key=f"{key}.{k}")
    low = float(axis.parse(raw["from"], source=source, key=f"{key}.from"))
    high = float(axis.parse(raw["to"], source=source, key=f"{key}.to"))
    if not high > low:
        raise TailrightInputError(
            f"empty range: from ({raw['from']}) must be below to ({raw['to']}); a fixed value goes in set:",
            source=source,
            key=key,
        )
    for flag in ("log", "integer"):
        if flag in raw and not isinstance(raw[flag], bool):
            raise TailrightInputError(f"expected true or false, got {raw[flag]!r}", source=source, key=f"{key}.{flag}")
    log, integer = bool(raw.get("log", False)), bool(raw.get("integer", False))
    if integer:
        if axis.dimension is not None:
            raise TailrightInputError(
                f"{path!r} has a unit: integer ranges are for plain numbers (use step:)",
                source=source,
                key=f"{key}.integer",
            )
        if not (low.is_integer() and high.is_integer()):
            raise TailrightInputError("an integer range needs whole-number bounds", source=source, key=key)
    if log and low <= 0:
        raise TailrightInputError("a log range needs a positive from", source=source, key=f"{key}.from")
    step = None
    if "step" in raw:
        if log:
            raise TailrightInputError("a range takes step or log, not both", source=source, key=f"{key}.step")
        step = float(axis.parse(raw["step"], source=source, key=f"{key}.step"))
        if not step > 0:
            raise TailrightInputError("expected a positive step", source=source, key=f"{key}.step")
        count = (high - low) / step
        if abs(count - round(count)) > 1e-9 * max(1.0, count) or (integer and not step.is_integer()):
            raise TailrightInputError(
                f"the step must divide the range ({raw['from']} to {raw['to']}) into whole steps",
                source=source,
                key=f"{key}.step",
            )
    elif integer:
        step = 1.0
    return Variable(path, axis, low=low, high=high, step=step, log=log, integer=integer)


def _si_axes(axes: Mapping[str, Any], variables: Sequence[Variable]) -> dict[str, Any]:
    """The sweep axes with numeric variables as their SI bounds written back with SI units, so the
    sweep parser re-reads exactly the values validated here."""
    from tailright.units import DIMENSIONS

    result = dict(axes)
    for variable in variables:
        if variable.is_choice and variable.axis.profile:
            continue
        values = list(variable.choices) if variable.is_choice else [variable.low, variable.high]
        dimension = variable.axis.dimension
        if dimension is None:
            result[variable.path] = values
        else:
            unit = DIMENSIONS[dimension][0]
            result[variable.path] = [f"{float(v)!r} {unit}" for v in values]
    return result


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


def _check_profiles(sweep: SweepSpec, variables: Sequence[Variable], source: str) -> None:
    """Checks a sweep makes per point but an optimiser wants before the first trial."""
    gear = next((v for v in variables if v.path == "motor.gear_ratio"), None)
    if gear is None:
        return
    motors = sweep.components.get("motor") or {"": sweep.robot.motor}
    for name, motor in motors.items():
        if motor.gear_ratio is None:
            key = "variables.motor.choice" if name else "robot"
            raise TailrightInputError(
                f"motor {motor.name!r} has no gear_ratio, so variables.motor.gear_ratio cannot re-gear it",
                source=source,
                key=key,
            )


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


def _drive_robots(sweep: SweepSpec) -> list[tuple[str, Any]]:
    """``(label, robot)`` for every controller and battery a design can have: the spec's robot (with
    its ``set:`` parts) with each choice of a ``controller`` / ``battery`` variable swapped in."""
    from tailright.profiles.variants import with_component

    robots: list[tuple[list[str], Any]] = [([], sweep.robot)]
    for part in DRIVE_PARTS:
        choices = sweep.components.get(part)
        if choices:
            robots = [
                ([*label, f"{part} {name}"], with_component(robot, part, profile))
                for label, robot in robots
                for name, profile in choices.items()
            ]
    return [(f"with {', '.join(label)}: " if label else "", robot) for label, robot in robots]


def _check_drive(
    sweep: SweepSpec,
    variables: Sequence[Variable],
    robots: Sequence[tuple[str, Any]],
    flight: str,
    source: str,
    controller_key: str,
) -> None:
    """Checks of the tail drive that every trial would otherwise fail on. The reflex needs the physical
    maneuver (:func:`tailright.physics.options.check_parameters`). A ``controller.*`` / ``battery.*``
    variable needs the part it sets on every design, and must be a value that part uses: the open-loop
    controller has no gains (a gain variable would change nothing), only the reflex has a period.
    Checked by setting the range's ends on each robot as a design would."""
    from tailright.errors import ProfileError
    from tailright.profiles.validation import validate
    from tailright.profiles.variants import with_parameters

    for label, robot in robots:
        if robot.controller is not None and robot.controller.kind == "reflex" and flight != "physical":
            raise TailrightInputError(
                f"{label}the reflex controller needs flight: physical (it swings until the robot is upright)",
                source=source,
                key=controller_key,
            )
    for variable in variables:
        part = variable.path.split(".", 1)[0]
        if part not in DRIVE_PARTS or variable.axis.kind != "parameter":
            continue
        key = f"variables.{variable.path}"
        values = variable.choices if variable.is_choice else (variable.low, variable.high)
        for label, robot in robots:
            if (robot.controller if part == "controller" else robot.supply) is None:
                example = "controller: swing" if part == "controller" else "battery: lipo-1s-300mah"
                what = "no controller" if part == "controller" else "no battery (the ideal source)"
                raise TailrightInputError(
                    f"{label}the robot has {what} for {variable.path} to set: name one ({example})",
                    source=source,
                    key=key,
                )
            for value in values:
                try:
                    validate(with_parameters(robot, sweep.surface, {variable.path: float(value)}, check=False)[0])
                except ProfileError as exc:
                    useless = " (a variable it does not use changes nothing)" if "does not use" in exc.message else ""
                    raise TailrightInputError(f"{label}{exc.message}{useless}", source=source, key=key) from None


def _check_motor_masses(sweep: SweepSpec, variables: Sequence[Variable], source: str) -> None:
    motors = sweep.components.get("motor") or {"": sweep.robot.motor}
    for name, motor in motors.items():
        if motor.mass is None:
            raise TailrightInputError(
                f"motor {motor.name!r} has no mass, so added_mass_g cannot be computed",
                source=source,
                key="variables.motor.choice" if name else "robot",
            )


def _objectives(raw: Any, flight: str, drive: bool, source: str, monte_carlo: bool = False) -> list[Objective]:
    if not isinstance(raw, list) or not raw:
        raise TailrightInputError(
            "expected a list of objectives such as [{minimize: worst.settle_time_ms}]", source=source, key="objectives"
        )
    objectives: list[Objective] = []
    for i, item in enumerate(raw):
        key = f"objectives[{i}]"
        if not isinstance(item, Mapping):
            raise TailrightInputError(
                f"an objective needs a direction: {{minimize: {item}}} or {{maximize: {item}}}",
                source=source,
                key=key,
            )
        directions = [k for k in item if k in ("minimize", "maximize")]
        others = [k for k in item if k not in ("minimize", "maximize")]
        if len(directions) != 1 or others:
            raise TailrightInputError(
                f"an objective is one direction and an output: {{minimize: OUTPUT}} or {{maximize: OUTPUT}}, "
                f"got {dict(item)!r}",
                source=source,
                key=key,
            )
        direction = directions[0]
        metric = check_metric(
            item[direction],
            flight=flight,
            drive=drive,
            monte_carlo=monte_carlo,
            source=source,
            key=f"{key}.{direction}",
        )
        if any(o.metric == metric for o in objectives):
            raise TailrightInputError(f"{metric!r} is already an objective", source=source, key=key)
        objectives.append(Objective(metric, direction))
    return objectives


NAMED_CONSTRAINTS: tuple[str, ...] = ("righted_all", "mass_budget", "quasi_static_margin", "success_probability")


def _constraints(raw: Any, flight: str, drive: bool, source: str, monte_carlo: bool = False) -> list[Constraint]:
    if raw is None:
        return []
    if not isinstance(raw, list):
        raise TailrightInputError(
            "expected a list of constraints such as [righted_all, {mass_budget: 12 g}]",
            source=source,
            key="constraints",
        )
    constraints: list[Constraint] = []
    for i, item in enumerate(raw):
        key = f"constraints[{i}]"
        constraint = _constraint(item, flight, drive, source, key, monte_carlo)
        if any(c.name == constraint.name for c in constraints):
            raise TailrightInputError(f"{constraint.name!r} is constrained twice", source=source, key=key)
        constraints.append(constraint)
    return constraints


def _constraint(item: Any, flight: str, drive: bool, source: str, key: str, monte_carlo: bool = False) -> Constraint:
    from tailright.units import parse_quantity

    if item == "righted_all":
        return Constraint("righted_all", "righted_all")
    if item == "success_probability" or (isinstance(item, Mapping) and "success_probability" in item):
        if not monte_carlo:
            raise TailrightInputError(f"success_probability {MONTE_CARLO_NOTE}", source=source, key=key)
        value = item.get("success_probability") if isinstance(item, Mapping) else None
        if (
            not isinstance(item, Mapping)
            or len(item) != 1
            or isinstance(value, bool)
            or not isinstance(value, (int, float))
            or not 0 < value <= 1
        ):
            raise TailrightInputError(
                f"expected {{success_probability: P}} with 0 < P <= 1 (the smallest over the surfaces), got {item!r}",
                source=source,
                key=key,
            )
        return Constraint(
            "success_probability", "bound", metric="worst.success_probability", limit=float(value), sense="min"
        )
    if isinstance(item, str):
        if item in ("mass_budget", "quasi_static_margin"):
            example = "{mass_budget: 12 g}" if item == "mass_budget" else "{quasi_static_margin: 1.5}"
            raise TailrightInputError(f"{item} needs a value: {example}", source=source, key=key)
        close = difflib.get_close_matches(item, NAMED_CONSTRAINTS, n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise TailrightInputError(
            f"unknown constraint {item!r}{hint}; constraints: righted_all, {{mass_budget: MASS}}, "
            "{quasi_static_margin: FACTOR}, {success_probability: P}, {OUTPUT: {max: VALUE}} or "
            "{OUTPUT: {min: VALUE}}",
            source=source,
            key=key,
        )
    if not isinstance(item, Mapping) or len(item) != 1:
        raise TailrightInputError(f"expected one constraint per entry, got {item!r}", source=source, key=key)
    ((name, value),) = item.items()
    name = str(name)
    if name == "righted_all":
        raise TailrightInputError("righted_all takes no value: write it alone", source=source, key=key)
    if name == "mass_budget":
        budget = parse_quantity(value, "mass", source=source, key=f"{key}.mass_budget")
        if not budget > 0:
            raise TailrightInputError("expected a positive mass", source=source, key=f"{key}.mass_budget")
        return Constraint("mass_budget", "mass_budget", metric="added_mass_g", limit=budget * 1e3)
    if name == "quasi_static_margin":
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
            raise TailrightInputError(
                f"expected a positive safety factor, got {value!r}", source=source, key=f"{key}.quasi_static_margin"
            )
        return Constraint(
            "quasi_static_margin", "quasi_static_margin", metric="quasi_static_margin", limit=float(value), sense="min"
        )
    metric = check_metric(name, flight=flight, drive=drive, monte_carlo=monte_carlo, source=source, key=key)
    if not isinstance(value, Mapping) or len(value) != 1 or next(iter(value)) not in ("max", "min"):
        raise TailrightInputError(
            f"expected {{max: VALUE}} or {{min: VALUE}} for {metric}, got {value!r}",
            source=source,
            key=f"{key}.{metric}",
        )
    ((sense, limit),) = value.items()
    if isinstance(limit, bool) or not isinstance(limit, (int, float)) or not math.isfinite(limit):
        raise TailrightInputError(
            f"expected a plain number in the output's unit (the name's suffix), got {limit!r}",
            source=source,
            key=f"{key}.{metric}.{sense}",
        )
    return Constraint(f"{metric}.{sense}", "bound", metric=metric, limit=float(limit), sense=str(sense))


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
    "Constraint",
    "Objective",
    "OptimizeSpec",
    "Variable",
    "check_metric",
    "load_optimize_spec",
    "metric_column",
    "metric_names",
    "parse_optimize_spec",
]
