"""Telemetry in the fit: a body-angle trace made by the model with 1.5° of noise is fitted to that noise, and
the parameters it was made at are recovered within their intervals."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest

from tailright.calibration.data import read_telemetry
from tailright.calibration.fit import calibrate
from tailright.calibration.model import Runner, predict
from tailright.calibration.spec import parse_calibration_spec

TRUTH = {"surface.mu_body": 0.45, "motor.stall_torque": 0.027}
ANGLE_NOISE_DEG = 1.5


def _data() -> dict[str, Any]:
    return {
        "robot": "velociroach",
        "options": {"flight": "physical", "controller": "swing"},
        "experiments": [{"name": "wood", "surface": "wood", "trials": "trials.csv", "telemetry": "telemetry.csv"}],
        "parameters": {
            "surface.mu_body": {"from": 0.2, "to": 0.6},
            "motor.stall_torque": {"from": "20 mN*m", "to": "35 mN*m"},
        },
        "fit": {"starts": 2},
    }


@pytest.mark.slow
def test_a_telemetry_fit_recovers_the_parameters_and_the_angle_noise(tmp_path: Path) -> None:
    (tmp_path / "trials.csv").write_text("trial,righted,righting_time_ms\n1,true,250\n2,true,251\n")
    (tmp_path / "telemetry.csv").write_text("trial,t_ms,body_angle_deg\n1,0,0\n1,1,0\n")
    spec = parse_calibration_spec(_data(), source="telemetry.yaml", base_dir=tmp_path)
    truth = predict([(spec.experiments[0], TRUTH)], Runner())[0]
    assert truth.trace is not None and truth.time_ms is not None
    rng = np.random.default_rng(3)
    times = truth.time_ms + rng.normal(0.0, 5.0, 10)
    (tmp_path / "trials.csv").write_text(
        "trial,righted,righting_time_ms\n" + "".join(f"{k},true,{t:.3f}\n" for k, t in enumerate(times))
    )
    sample = np.arange(0.0, 0.4, 0.002)
    rows = []
    for trial in range(3):
        angle = np.degrees(np.interp(sample, *truth.trace)) + rng.normal(0.0, ANGLE_NOISE_DEG, len(sample))
        rows += [f"{trial},{t * 1e3:.1f},{a:.4f}\n" for t, a in zip(sample, angle, strict=True)]
    (tmp_path / "telemetry.csv").write_text("trial,t_ms,body_angle_deg\n" + "".join(rows))
    assert read_telemetry(tmp_path / "telemetry.csv", source="x").samples == 600

    result = calibrate(parse_calibration_spec(_data(), source="telemetry.yaml", base_dir=tmp_path))
    for path, value in TRUTH.items():
        estimate = result.estimate(path)
        assert estimate.identifiable and estimate.interval == "wald"
        assert estimate.ci_low <= value <= estimate.ci_high, (path, estimate)
    (fit,) = result.experiments
    assert fit.telemetry_rmse_deg == pytest.approx(ANGLE_NOISE_DEG, rel=0.1)  # the fit leaves only the noise
    assert fit.angle_sd_deg == pytest.approx(ANGLE_NOISE_DEG, rel=0.1)  # estimated, not given
    assert "wood" in result.traces
