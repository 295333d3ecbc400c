"""Experiment files: YAML -> a validated :class:`CalibrationSpec` (``tailright calibrate EXPERIMENT.yaml``).

::

    robot: velociroach
    options: {flight: physical, controller: swing}     # how the trials were run (any simulate option)
    set: {motor.stall_current: 1.2 A}                   # optional, every experiment
    experiments:
      - name: wood
        surface: wood
        set: {surface.slope: 0 deg}                     # optional, per experiment
        options: {initial_slip: 12.5 cm/s}              # optional, per experiment
        trials: data/wood_trials.csv                    # trial, righted, righting_time_ms
        telemetry: data/wood_telemetry.csv              # optional: trial, t_ms, body_angle_deg [, ...]
      - name: polystyrene
        surface: polystyrene
        righting_time_ms: {mean: 264, sd: 15.8, n: 10}  # or a published summary
        successes: 10/10
    parameters:                                         # what to fit: parameter paths, bounds in units
      battery.internal_resistance: {from: 0 ohm, to: 1.5 ohm}
      surface.mu_body: {from: 0.2, to: 0.6, per: experiment}   # one value per experiment (default: shared)
    holdout: [polystyrene]                              # predicted, not fitted
    fit: {starts: 8, loss: soft_l1, seed: 0, draws: 200, noise: auto}

Each experiment is parsed as a sweep spec (:func:`tailright.sweep.spec.parse_spec`) whose axes are the fitted
parameters' bounds, so paths, units, ``set:`` conflicts and their messages are the sweep's, and the
simulations run through the sweep's batch path. ``options.controller`` and ``options.battery`` (as on the
``simulate`` command line) become the parts ``set: {controller: ..., battery: ...}``; the other options are the
terrestrial model's sweep options. ``flight`` defaults to ``physical`` (the default for design questions);
``until`` to ``outcome`` (the righting time and the outcome are those of a run to rest, at half the cost) except
for the telemetry's runs, which follow the robot to rest.

An experiment may add ``uncertain:``, ``samples:`` and ``seed:`` (a Monte-Carlo sweep's: what varied from
trial to trial, e.g. the rough ground's seed); its model prediction is then the success probability over those
trials (common random numbers: the same draws at every parameter value) and the mean time of the successful
ones, and its success count enters the fit through a binomial likelihood.

Relative paths (trial and telemetry files, ``profiles:``) are relative to the experiment file. Errors are one
line naming the file and the key (``calib.yaml: parameters.motor.stall_torque.from: ...``).
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tailright.calibration.data import Telemetry, TimeData, read_telemetry, read_trials, trial_summary
from tailright.errors import TailrightInputError
from tailright.sweep.spec import SweepSpec, check_top_keys, parse_spec

TOP_KEYS: tuple[str, ...] = (
    "robot",
    "profiles",
    "description",
    "options",
    "set",
    "experiments",
    "parameters",
    "holdout",
    "fit",
)
EXPERIMENT_KEYS: tuple[str, ...] = (
    "name",
    "surface",
    "set",
    "options",
    "trials",
    "righting_time_ms",
    "successes",
    "telemetry",
    "time_zero_ms",
    "angle_sd",
    "uncertain",
    "samples",
    "seed",
)
PARAMETER_KEYS: tuple[str, ...] = ("from", "to", "per")
FIT_KEYS: tuple[str, ...] = ("starts", "loss", "f_scale", "seed", "draws", "noise")
NOISE: tuple[str, ...] = ("auto", "pooled", "per-experiment")
LOSSES: tuple[str, ...] = ("linear", "soft_l1", "huber", "cauchy", "arctan")
PART_OPTIONS: tuple[str, ...] = ("controller", "battery")
"""``simulate`` options that are parts of the robot (``--controller``, ``--battery``): ``set:`` entries."""
DEFAULT_OPTIONS: dict[str, Any] = {"flight": "physical"}


@dataclass(frozen=True)
class FitSettings:
    """How the fit runs (the ``fit:`` block)."""

    starts: int = 8
    """Candidate starts drawn (a scrambled Sobol' sample in the bounds, plus the profiles' values); the best
    three by cost are polished by ``least_squares``."""
    loss: str = "soft_l1"
    """``scipy.optimize.least_squares``' loss on the standardised residuals."""
    f_scale: float = 3.0
    """Where the robust loss starts to flatten, in standard deviations (3: a Gaussian residual is weighted as
    by least squares, an outlier of 10 sd much less)."""
    seed: int = 0
    draws: int = 200
    """Parameter draws propagated to the held-out predictions."""
    noise: str = "auto"
    """The trial-time noise: ``pooled``, ``per-experiment`` or ``auto``
    (see :func:`tailright.calibration.fit._time_noise`)."""


@dataclass(frozen=True)
class Parameter:
    """One fitted value: ``path`` on ``experiments`` (all of them for a shared parameter), bounds in SI."""

    path: str
    low: float
    high: float
    nominal: float
    """The profile's value (the start of the fit and the value a held-out experiment without its own fit uses)."""
    experiment: str | None = None
    """``None``: shared by every experiment; else the one experiment this value belongs to."""

    @property
    def name(self) -> str:
        """``surface.mu_body`` or ``surface.mu_body[wood]``."""
        return self.path if self.experiment is None else f"{self.path}[{self.experiment}]"


@dataclass(frozen=True)
class Experiment:
    """One experiment: its sweep (the fitted paths as axes), measurements and noise settings."""

    name: str
    sweep: SweepSpec
    times: TimeData
    telemetry: Telemetry | None
    angle_sd: float | None
    """The body angle's measurement noise (rad); ``None``: estimated from the fit's telemetry residuals."""
    paths: tuple[str, ...]
    """The fitted paths of this experiment, in the sweep's axis order."""
    bounds: Mapping[str, tuple[float, float, str | None]] = field(default_factory=dict)
    """Each fitted path's bounds (SI) and ``per`` (``None``: shared, ``"experiment"``)."""

    @property
    def monte_carlo(self) -> bool:
        return self.sweep.trials is not None


@dataclass(frozen=True)
class CalibrationSpec:
    source: str
    base_dir: Path
    experiments: tuple[Experiment, ...]
    parameters: tuple[Parameter, ...]
    holdout: tuple[str, ...]
    settings: FitSettings
    text: str = ""
    raw: Mapping[str, Any] = field(default_factory=dict)

    @property
    def fitted(self) -> tuple[Experiment, ...]:
        return tuple(e for e in self.experiments if e.name not in self.holdout)

    @property
    def held_out(self) -> tuple[Experiment, ...]:
        return tuple(e for e in self.experiments if e.name in self.holdout)

    def experiment(self, name: str) -> Experiment:
        return next(e for e in self.experiments if e.name == name)

    def free(self, fitted: Sequence[Experiment] | None = None) -> tuple[Parameter, ...]:
        """The parameters a fit on ``fitted`` (default: the spec's) determines: the shared ones and the
        per-experiment ones of those experiments."""
        names = {e.name for e in (self.fitted if fitted is None else fitted)}
        return tuple(p for p in self.parameters if p.experiment is None or p.experiment in names)

    def with_holdout(self, holdout: Sequence[str]) -> CalibrationSpec:
        from dataclasses import replace

        return replace(self, holdout=tuple(holdout))

    def only(self, names: Sequence[str]) -> CalibrationSpec:
        """The spec restricted to the experiments ``names`` (their parameters; holdouts among them kept)."""
        from dataclasses import replace

        keep = set(names)
        return replace(
            self,
            experiments=tuple(e for e in self.experiments if e.name in keep),
            parameters=tuple(p for p in self.parameters if p.experiment is None or p.experiment in keep),
            holdout=tuple(h for h in self.holdout if h in keep),
        )


def load_calibration_spec(path: str | Path, *, profiles_dirs: Sequence[str | Path] | None = None) -> CalibrationSpec:
    """Read and validate the experiment file ``path``."""
    from tailright.profiles.load import display_path, read_yaml

    spec_path = Path(path)
    data = read_yaml(spec_path)
    return parse_calibration_spec(
        data,
        source=display_path(spec_path),
        base_dir=spec_path.parent,
        text=spec_path.read_text(encoding="utf-8"),
        profiles_dirs=profiles_dirs,
    )


def parse_calibration_spec(
    data: Mapping[str, Any],
    *,
    source: str = "<experiments>",
    base_dir: Path | None = None,
    text: str = "",
    profiles_dirs: Sequence[str | Path] | None = None,
) -> CalibrationSpec:
    """Validate an experiment mapping (see the module docstring)."""
    check_top_keys(data, TOP_KEYS, source)
    base = base_dir or Path.cwd()
    raw_parameters = _parameters_block(data, source)
    raw_experiments = data.get("experiments")
    if not isinstance(raw_experiments, list) or not raw_experiments:
        raise TailrightInputError("expected a list of experiments (each with a name)", source=source, key="experiments")
    names = []
    for k, item in enumerate(raw_experiments):
        key = f"experiments[{k}]"
        if not isinstance(item, Mapping):
            raise TailrightInputError(f"expected a mapping, got {item!r}", source=source, key=key)
        name = item.get("name")
        if not isinstance(name, str) or not name.strip():
            raise TailrightInputError("expected a name (text)", source=source, key=f"{key}.name")
        if name in names:
            raise TailrightInputError(f"experiment {name!r} appears twice", source=source, key=f"{key}.name")
        names.append(name)
    holdout = _holdout(data.get("holdout"), names, source)
    if len(holdout) == len(names):
        raise TailrightInputError("every experiment is held out: nothing is left to fit", source=source, key="holdout")
    settings = _settings(data.get("fit"), source)

    top_options = _mapping(data.get("options"), source, "options")
    top_set = _mapping(data.get("set"), source, "set")
    experiments = []
    parameters: list[Parameter] = []
    for k, item in enumerate(raw_experiments):
        experiment, nominal = _experiment(
            item, f"experiments[{k}]", data, top_options, top_set, raw_parameters, source, base, profiles_dirs
        )
        experiments.append(experiment)
        for path, (low, high, per) in experiment.bounds.items():
            value = nominal[path]
            if not low <= value <= high:
                raise TailrightInputError(
                    f"the bounds exclude the profile's value {_shown(path, value)} (experiment {experiment.name!r}): "
                    "widen them, or set the starting value with set: first",
                    source=source,
                    key=f"parameters.{path}",
                )
            if per == "experiment":
                parameters.append(Parameter(path, low, high, value, experiment.name))
            elif not any(p.path == path for p in parameters):
                parameters.append(Parameter(path, low, high, value))
    return CalibrationSpec(source, base, tuple(experiments), tuple(parameters), holdout, settings, text, dict(data))


def _shown(path: str, value: float) -> str:
    from tailright.profiles.parameters import display_value

    return display_value(path, value)


def _mapping(value: Any, source: str, key: str) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise TailrightInputError(f"expected a mapping, got {value!r}", source=source, key=key)
    return dict(value)


def _parameters_block(data: Mapping[str, Any], source: str) -> dict[str, dict[str, Any]]:
    from tailright.profiles.parameters import PARAMETER_PATHS

    raw = data.get("parameters")
    if not isinstance(raw, Mapping) or not raw:
        raise TailrightInputError(
            "expected a mapping of parameter paths to bounds {from, to} (what to fit)", source=source, key="parameters"
        )
    out = {}
    for path, value in raw.items():
        key = f"parameters.{path}"
        if path not in PARAMETER_PATHS:
            close = difflib.get_close_matches(str(path), PARAMETER_PATHS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else "; see docs/guide/parameters.md"
            raise TailrightInputError(f"unknown parameter path{hint}", source=source, key=key)
        if not isinstance(value, Mapping):
            raise TailrightInputError(f"expected bounds {{from, to}}, got {value!r}", source=source, key=key)
        for k in value:
            if k not in PARAMETER_KEYS:
                close = difflib.get_close_matches(str(k), PARAMETER_KEYS, n=1)
                hint = f" (did you mean {close[0]!r}?)" if close else ""
                raise TailrightInputError(
                    f"unknown key{hint}; a parameter is {{from, to, per}}", source=source, key=f"{key}.{k}"
                )
        for k in ("from", "to"):
            if k not in value:
                raise TailrightInputError("missing bound; a parameter is {from, to}", source=source, key=f"{key}.{k}")
        per = value.get("per", "shared")
        if per not in ("shared", "experiment"):
            raise TailrightInputError(f"expected shared or experiment, got {per!r}", source=source, key=f"{key}.per")
        out[str(path)] = {"from": value["from"], "to": value["to"], "per": None if per == "shared" else per}
    return out


def _holdout(value: Any, names: Sequence[str], source: str) -> tuple[str, ...]:
    if value is None:
        return ()
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list):
        raise TailrightInputError(f"expected a list of experiment names, got {value!r}", source=source, key="holdout")
    for name in value:
        if name not in names:
            close = difflib.get_close_matches(str(name), names, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; experiments: {', '.join(names)}"
            raise TailrightInputError(f"no experiment {name!r}{hint}", source=source, key="holdout")
    return tuple(value)


def _settings(value: Any, source: str) -> FitSettings:
    raw = _mapping(value, source, "fit")
    for k in raw:
        if k not in FIT_KEYS:
            close = difflib.get_close_matches(str(k), FIT_KEYS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; allowed: {', '.join(FIT_KEYS)}"
            raise TailrightInputError(f"unknown key{hint}", source=source, key=f"fit.{k}")
    settings = FitSettings()
    out: dict[str, Any] = {}
    for k in ("starts", "seed", "draws"):
        if k in raw:
            v = raw[k]
            least = 0 if k == "seed" else 1
            if isinstance(v, bool) or not isinstance(v, int) or v < least:
                raise TailrightInputError(
                    f"expected a whole number >= {least}, got {v!r}", source=source, key=f"fit.{k}"
                )
            out[k] = v
    if "loss" in raw:
        if raw["loss"] not in LOSSES:
            raise TailrightInputError(
                f"expected one of {', '.join(LOSSES)}, got {raw['loss']!r}", source=source, key="fit.loss"
            )
        out["loss"] = raw["loss"]
    if "noise" in raw:
        if raw["noise"] not in NOISE:
            raise TailrightInputError(
                f"expected one of {', '.join(NOISE)}, got {raw['noise']!r}", source=source, key="fit.noise"
            )
        out["noise"] = raw["noise"]
    if "f_scale" in raw:
        v = raw["f_scale"]
        if isinstance(v, bool) or not isinstance(v, int | float) or not math.isfinite(v) or v <= 0:
            raise TailrightInputError(f"expected a positive number, got {v!r}", source=source, key="fit.f_scale")
        out["f_scale"] = float(v)
    from dataclasses import replace

    return replace(settings, **out)


def _experiment(  # noqa: PLR0913
    item: Mapping[str, Any],
    key: str,
    data: Mapping[str, Any],
    top_options: Mapping[str, Any],
    top_set: Mapping[str, Any],
    parameters: Mapping[str, Mapping[str, Any]],
    source: str,
    base: Path,
    profiles_dirs: Sequence[str | Path] | None,
) -> tuple[Experiment, dict[str, float]]:
    from tailright.profiles.parameters import get_parameter

    for k in item:
        if k not in EXPERIMENT_KEYS:
            close = difflib.get_close_matches(str(k), EXPERIMENT_KEYS, n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else f"; allowed: {', '.join(EXPERIMENT_KEYS)}"
            raise TailrightInputError(f"unknown experiment key{hint}", source=source, key=f"{key}.{k}")
    name = str(item["name"])
    if "surface" not in item:
        raise TailrightInputError(
            "missing key: the surface the trials ran on (a name or a file)", source=source, key=f"{key}.surface"
        )
    options = {**DEFAULT_OPTIONS, **top_options, **_mapping(item.get("options"), source, f"{key}.options")}
    sets = {**top_set, **_mapping(item.get("set"), source, f"{key}.set")}
    for part in PART_OPTIONS:
        if part in options:
            sets[part] = options.pop(part)
    telemetry_file = item.get("telemetry")
    options.setdefault("until", "outcome")
    sweep_data: dict[str, Any] = {
        "model": "terrestrial",
        "robot": data.get("robot", "velociroach"),
        "surface": item["surface"],
        "set": sets,
        "options": options,
        "axes": {path: [p["from"], p["to"]] for path, p in parameters.items()},
    }
    if "profiles" in data:
        sweep_data["profiles"] = data["profiles"]
    for k in ("uncertain", "samples", "seed"):
        if k in item:
            sweep_data[k] = item[k]
    try:
        sweep = parse_spec(sweep_data, source=source, base_dir=base, profiles_dirs=profiles_dirs)
    except TailrightInputError as exc:
        raise _renamed(exc, key, parameters) from None
    if sweep.options.get("roll", "uphill") != "uphill" and telemetry_file is not None:
        raise TailrightInputError(
            "telemetry is compared with the uphill roll only: drop options.roll",
            source=source,
            key=f"{key}.options.roll",
        )

    times = _times(item, key, source, base)
    telemetry = None
    if telemetry_file is not None:
        zero = item.get("time_zero_ms", 0.0)
        if isinstance(zero, bool) or not isinstance(zero, int | float) or not math.isfinite(zero):
            raise TailrightInputError(f"expected a number (ms), got {zero!r}", source=source, key=f"{key}.time_zero_ms")
        telemetry = read_telemetry(
            _file(telemetry_file, base, source, f"{key}.telemetry"), source=source, time_zero_ms=zero
        )
    elif "time_zero_ms" in item:
        raise TailrightInputError(
            "time_zero_ms aligns telemetry: give telemetry: too", source=source, key=f"{key}.time_zero_ms"
        )
    angle_sd = None
    if "angle_sd" in item:
        from tailright.units import parse_quantity

        angle_sd = parse_quantity(item["angle_sd"], "angle", source=source, key=f"{key}.angle_sd")
        if not angle_sd > 0:
            raise TailrightInputError("expected a positive angle", source=source, key=f"{key}.angle_sd")

    paths = tuple(p.path for p in sweep.axis_paths if p.path in parameters)
    bounds = {}
    for group in sweep.groups:
        if group.trials is not None:
            continue
        (axis,), (values,) = group.paths, group.values
        low, high = (float(v) for v in values.items or ())
        if not high > low:
            raise TailrightInputError(
                "empty range: from must be below to", source=source, key=f"parameters.{axis.path}"
            )
        bounds[axis.path] = (low, high, parameters[axis.path]["per"])
    nominal = {path: get_parameter(sweep.robot, sweep.surface, path) for path in paths}
    for path, value in nominal.items():
        if not math.isfinite(value):
            raise TailrightInputError(
                f"the robot has no value at {path} in experiment {name!r} (a battery or controller path needs "
                "options.controller or options.battery)",
                source=source,
                key=f"parameters.{path}",
            )
    return Experiment(name, sweep, times, telemetry, angle_sd, paths, bounds), nominal


def _times(item: Mapping[str, Any], key: str, source: str, base: Path) -> TimeData:
    has_trials = "trials" in item
    has_summary = "righting_time_ms" in item or "successes" in item
    if has_trials and has_summary:
        raise TailrightInputError(
            "give the trials as a file (trials:) or as a summary (righting_time_ms:, successes:), not both",
            source=source,
            key=f"{key}.trials",
        )
    if has_trials:
        return read_trials(_file(item["trials"], base, source, f"{key}.trials"), source=source)
    if has_summary:
        return trial_summary(item.get("righting_time_ms"), item.get("successes"), source=source, key=key)
    raise TailrightInputError(
        "missing measurements: trials: FILE.csv, or righting_time_ms: {mean, sd, n} and successes: K/N",
        source=source,
        key=key,
    )


def _file(value: Any, base: Path, source: str, key: str) -> Path:
    if not isinstance(value, str) or not value.strip():
        raise TailrightInputError(f"expected a file path, got {value!r}", source=source, key=key)
    path = Path(value)
    path = path if path.is_absolute() else base / path
    if not path.is_file():
        raise TailrightInputError(f"no such file: {path}", source=source, key=key)
    return path


def _renamed(exc: TailrightInputError, key: str, parameters: Mapping[str, Any]) -> TailrightInputError:
    """A sweep-parser error in an experiment's terms: an axis end is a parameter's bound, the rest the
    experiment's key."""
    name = exc.key or ""
    for index, bound in (("[0]", ".from"), ("[1]", ".to")):
        if name.startswith("axes.") and name.endswith(index):
            return type(exc)(exc.message, source=exc.source, key="parameters." + name[5 : -len(index)] + bound)
    if name.startswith("axes."):
        return type(exc)(exc.message, source=exc.source, key="parameters." + name[5:])
    if name.split(".")[0] in ("set", "options", "surface", "uncertain", "samples", "seed"):
        return type(exc)(exc.message, source=exc.source, key=f"{key}.{name}")
    return exc


__all__ = [
    "CalibrationSpec",
    "Experiment",
    "FitSettings",
    "Parameter",
    "load_calibration_spec",
    "parse_calibration_spec",
]
