"""The fit recovers parameters it was never shown, from synthetic data with the paper's noise.

Data are made by tailright itself at parameter values chosen here (``TRUTH``), never given to the fit (it
starts from the profiles' values and a Sobol' sample in the bounds): the swing PID on wood with three tails
(7, 9, 12 cm: a designer's three prototypes), ten trials each, righting times with 5 ms of Gaussian noise (the
paper's 3-8 ms). The fit determines ``surface.mu_body`` and ``motor.stall_torque`` (the tail length changes their
effects differently) and cannot determine ``battery.capacity`` (the maneuver draws well under 1 J of the
cell's 4,000 J: the state of charge, hence the capacity, changes nothing): it must say so.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tailright.calibration.fit import calibrate
from tailright.calibration.model import Runner, predict
from tailright.calibration.spec import parse_calibration_spec

TRUTH = {"surface.mu_body": 0.45, "motor.stall_torque": 0.027}
"""The values the data are made at (the profiles': 0.4 and 29.5 mN m)."""
TAILS_CM = (7, 9, 12)
NOISE_MS = 5.0
TRIALS = 10
REPEATS = 20


def _spec_data(folder: Path) -> dict[str, Any]:
    return {
        "robot": "velociroach",
        "options": {"flight": "physical", "controller": "swing"},
        "experiments": [
            {"name": f"tail-{cm}cm", "surface": "wood", "set": {"tail.length": f"{cm} cm"}, "trials": f"tail-{cm}.csv"}
            for cm in TAILS_CM
        ],
        "parameters": {
            "surface.mu_body": {"from": 0.2, "to": 0.6},
            "motor.stall_torque": {"from": "20 mN*m", "to": "35 mN*m"},
            "battery.capacity": {"from": "100 mA*h", "to": "1000 mA*h"},
        },
        "fit": {"starts": 4},
    }


def _write_trials(path: Path, times: Any) -> None:
    rows = "".join(f"{k + 1},true,{t:.3f}\n" for k, t in enumerate(times))
    path.write_text("trial,righted,righting_time_ms\n" + rows)


def _true_times(folder: Path) -> list[float]:
    for cm in TAILS_CM:
        _write_trials(folder / f"tail-{cm}.csv", [250.0, 260.0])  # placeholders: the spec needs files to parse
    spec = parse_calibration_spec(_spec_data(folder), source="synthetic.yaml", base_dir=folder)
    predictions = predict([(e, {p: TRUTH.get(p, 1080.0) for p in e.paths}) for e in spec.experiments], Runner())
    assert all(p.success_probability == 1.0 and p.time_ms is not None for p in predictions)
    return [float(p.time_ms) for p in predictions if p.time_ms is not None]


@pytest.mark.slow
def test_the_fit_recovers_each_identifiable_parameter_within_its_interval_and_flags_the_other(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    true_times = _true_times(tmp_path)
    covered = {path: 0 for path in TRUTH}
    flagged = 0
    lines = []
    for seed in range(REPEATS):
        rng = np.random.default_rng(seed)
        for cm, time in zip(TAILS_CM, true_times, strict=True):
            _write_trials(tmp_path / f"tail-{cm}.csv", time + rng.normal(0.0, NOISE_MS, TRIALS))
        spec = parse_calibration_spec(_spec_data(tmp_path), source="synthetic.yaml", base_dir=tmp_path)
        result = calibrate(spec)
        for path, truth in TRUTH.items():
            estimate = result.estimate(path)
            assert estimate.identifiable and estimate.sd is not None and math.isfinite(estimate.sd)
            covered[path] += estimate.ci_low <= truth <= estimate.ci_high
        capacity = result.estimate("battery.capacity")
        flagged += (not capacity.identifiable) and capacity.value is None
        lines.append(
            f"seed {seed}: "
            + ", ".join(
                f"{p} {result.estimate(p).best:.4g} [{result.estimate(p).ci_low:.4g}, {result.estimate(p).ci_high:.4g}]"
                for p in TRUTH
            )
        )
    with capsys.disabled():
        print(
            f"\ncalibration coverage over {REPEATS} seeded repeats (95 % intervals): "
            + ", ".join(f"{path} {count}/{REPEATS}" for path, count in covered.items())
            + f"; battery.capacity flagged not identifiable {flagged}/{REPEATS}"
        )
    for path, count in covered.items():
        assert count >= 0.9 * REPEATS, (path, count, lines)
    assert flagged == REPEATS


def test_a_noise_free_fit_lands_on_the_truth_and_the_capacity_interval_spans_its_bounds(tmp_path: Path) -> None:
    """Data exactly at the truth (a summary with a given sd): the optimum is the truth to 1e-6 of the ranges, the
    deviance zero, and the capacity's profile interval is its whole range."""
    true_times = _true_times(tmp_path)
    data = _spec_data(tmp_path)
    for experiment, time in zip(data["experiments"], true_times, strict=True):
        del experiment["trials"]
        experiment["righting_time_ms"] = {"mean": time, "sd": NOISE_MS, "n": TRIALS}
        experiment["successes"] = f"{TRIALS}/{TRIALS}"
    result = calibrate(parse_calibration_spec(data, source="exact.yaml", base_dir=tmp_path))
    assert result.estimate("surface.mu_body").best == pytest.approx(0.45, abs=0.4e-6)
    assert result.estimate("motor.stall_torque").best == pytest.approx(0.027, abs=0.015e-6)
    assert result.cost < 1e-8
    capacity = result.estimate("battery.capacity")
    assert not capacity.identifiable and capacity.interval == "profile"
    assert (capacity.ci_low, capacity.ci_high) == (capacity.parameter.low, capacity.parameter.high)
    assert capacity.bounded == "both"
