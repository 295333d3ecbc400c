"""``tailright calibrate``: the outputs a user reads and pastes, and the one-line errors of bad input."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from tests.cli.helpers import assert_input_error, run_cli

EXPERIMENTS = """\
robot: velociroach
options: {flight: physical, controller: swing}
experiments:
  - name: wood
    surface: wood
    trials: wood.csv
  - name: polystyrene
    surface: polystyrene
    righting_time_ms: {mean: 264, sd: 15.8, n: 10}
    successes: 10/10
parameters:
  battery.internal_resistance: {from: 0 ohm, to: 3 ohm}
holdout: [polystyrene]
fit: {starts: 2, draws: 24}
"""
WOOD = "trial,righted,righting_time_ms\n" + "".join(
    f"{k + 1},true,{t}\n" for k, t in enumerate((268, 271, 283, 275, 262, 279, 270, 285, 276, 271))
)


def _folder(tmp_path: Path, experiments: str = EXPERIMENTS, wood: str = WOOD) -> Path:
    (tmp_path / "experiments.yaml").write_text(experiments)
    (tmp_path / "wood.csv").write_text(wood)
    return tmp_path / "experiments.yaml"


def test_calibrate_writes_the_fit_the_json_and_the_plot(tmp_path: Path) -> None:
    spec = _folder(tmp_path)
    result = run_cli(
        "calibrate", str(spec), "--out", str(tmp_path / "fit.yaml"), "--json", "--plot", str(tmp_path / "fit.png")
    )
    assert result.returncode == 0, result.stderr
    document = json.loads(result.stdout)
    resistance = document["parameters"]["battery.internal_resistance"]
    assert set(resistance) >= {"value", "sd", "ci_low", "ci_high", "identifiable"}
    assert resistance["identifiable"] and resistance["ci_low"] < resistance["value"] < resistance["ci_high"]
    assert resistance["unit"] == "ohm"
    (wood,) = document["fit"]["experiments"]
    assert set(wood) >= {"name", "measured_mean_ms", "predicted_ms", "residual_ms"}
    assert wood["measured_mean_ms"] == pytest.approx(274.0)
    assert abs(wood["residual_ms"]) < 1.0  # one parameter, one mean: fitted exactly
    assert set(document["fit"]) >= {"experiments", "rmse_ms", "telemetry_rmse_deg"}
    (held,) = document["holdout"]
    assert set(held) >= {
        "name",
        "measured_mean_ms",
        "measured_sd_ms",
        "predicted_ms",
        "predicted_low_ms",
        "predicted_high_ms",
        "within",
        "measured_successes",
        "predicted_success_probability",
    }
    assert held["predicted_low_ms"] < held["predicted_ms"] < held["predicted_high_ms"]
    assert (tmp_path / "fit.png").stat().st_size > 1000

    fit = yaml.safe_load((tmp_path / "fit.yaml").read_text())
    assert fit["set"] == {"battery.internal_resistance": fit["set"]["battery.internal_resistance"]}
    assert fit["set"]["battery.internal_resistance"].endswith(" ohm")
    assert fit["uncertain"]["battery.internal_resistance"]["dist"] == "truncnormal"

    # the blocks paste into a Monte-Carlo sweep spec as they are
    from tailright.sweep.spec import parse_spec

    sweep = parse_spec(
        {
            "model": "terrestrial",
            "surface": "wood",
            "options": {"flight": "physical"},
            "set": {"controller": "swing"},
            "uncertain": fit["uncertain"],
            "samples": 4,
            "seed": 1,
        },
        source="pasted.yaml",
    )
    assert sweep.trials is not None and "battery.internal_resistance" in sweep.trials.paths
    fixed = parse_spec(
        {"model": "terrestrial", "surface": "wood", "set": {"controller": "swing", **fit["set"]}}, source="set.yaml"
    )
    assert fixed.fixed["battery.internal_resistance"] == pytest.approx(resistance["best"], rel=1e-5)


def test_calibrate_prints_tables_and_keeps_an_existing_fit_without_force(tmp_path: Path) -> None:
    spec = _folder(tmp_path)
    out = tmp_path / "fit.yaml"
    out.write_text("previous: fit\n")
    refused = run_cli("calibrate", str(spec), "--out", str(out))
    assert_input_error(refused, "--out", "exists", "--force")
    assert out.read_text() == "previous: fit\n"
    result = run_cli("calibrate", str(spec), "--out", str(out), "--force")
    assert result.returncode == 0, result.stderr
    assert "battery.internal_resistance" in result.stdout and "held-out predictions" in result.stdout
    assert yaml.safe_load(out.read_text())["fitted_on"] == ["wood"]


BAD_WOOD = {
    "missing column": ("trial,righted\n1,true\n", ("wood.csv", "missing column righting_time_ms")),
    "not a number": (
        "trial,righted,righting_time_ms\n1,true,270\n2,true,fast\n",
        ("wood.csv", "row 3: righting_time_ms", "expected a number", "'fast'"),
    ),
    "time of a failed trial": (
        "trial,righted,righting_time_ms\n1,true,270\n2,false,290\n",
        ("wood.csv", "row 3: righting_time_ms", "did not right"),
    ),
    "not a flag": (
        "trial,righted,righting_time_ms\n1,maybe,270\n",
        ("wood.csv", "row 2: righted", "expected true or false"),
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_WOOD))
def test_a_bad_trial_file_is_one_line_naming_the_file_and_the_row(tmp_path: Path, case: str) -> None:
    text, fragments = BAD_WOOD[case]
    spec = _folder(tmp_path, wood=text)
    result = run_cli("calibrate", str(spec), "--out", str(tmp_path / "fit.yaml"))
    assert_input_error(result, *fragments)
    assert not (tmp_path / "fit.yaml").exists()


BAD_SPEC = {
    "unknown path": (
        ("battery.internal_resistance: {from: 0 ohm, to: 3 ohm}", "battery.resistance: {from: 0 ohm, to: 3 ohm}"),
        ("experiments.yaml", "parameters.battery.resistance", "did you mean 'battery.internal_resistance'"),
    ),
    "bounds exclude the profile": (
        ("{from: 0 ohm, to: 3 ohm}", "{from: 1 ohm, to: 3 ohm}"),
        ("experiments.yaml", "parameters.battery.internal_resistance", "exclude the profile's value 0.3 ohm"),
    ),
    "bound without unit": (
        ("{from: 0 ohm, to: 3 ohm}", "{from: 0, to: 3 ohm}"),
        ("experiments.yaml", "parameters.battery.internal_resistance.from"),
    ),
    "unknown holdout": (
        ("holdout: [polystyrene]", "holdout: [polystyren]"),
        ("experiments.yaml", "holdout", "did you mean 'polystyrene'"),
    ),
    "bad successes": (
        ("successes: 10/10", "successes: 11/10"),
        ("experiments.yaml", "experiments[1].successes", "K/N"),
    ),
    "no measurement": (
        ("    trials: wood.csv\n", ""),
        ("experiments.yaml", "experiments[0]", "missing measurements"),
    ),
    "missing trial file": (
        ("trials: wood.csv", "trials: nope.csv"),
        ("experiments.yaml", "experiments[0].trials", "no such file"),
    ),
    "unknown loss": (
        ("fit: {starts: 2, draws: 24}", "fit: {loss: l2}"),
        ("experiments.yaml", "fit.loss", "soft_l1"),
    ),
}


@pytest.mark.parametrize("case", sorted(BAD_SPEC))
def test_a_bad_experiment_file_is_one_line_naming_the_key(tmp_path: Path, case: str) -> None:
    (old, new), fragments = BAD_SPEC[case]
    assert old in EXPERIMENTS
    spec = _folder(tmp_path, EXPERIMENTS.replace(old, new))
    result = run_cli("calibrate", str(spec), "--out", str(tmp_path / "fit.yaml"))
    assert_input_error(result, *fragments)


def test_bad_telemetry_is_one_line_naming_the_row(tmp_path: Path) -> None:
    spec = _folder(
        tmp_path, EXPERIMENTS.replace("    trials: wood.csv\n", "    trials: wood.csv\n    telemetry: t.csv\n")
    )
    (tmp_path / "t.csv").write_text("trial,t_ms,body_angle_deg\n1,0,0\n1,5,3\n1,4,6\n")
    result = run_cli("calibrate", str(spec), "--out", str(tmp_path / "fit.yaml"))
    assert_input_error(result, "t.csv", "row 4: t_ms", "time must increase")
    (tmp_path / "t.csv").write_text("trial,t_ms\n1,0\n")
    assert_input_error(run_cli("calibrate", str(spec)), "t.csv", "missing column body_angle_deg")


@pytest.mark.slow
def test_the_fit_is_the_same_on_local_workers_and_on_dask(tmp_path: Path) -> None:
    """The simulations are pure: ``--jobs 2`` (loky) and ``--backend dask`` give the fit of one process, bit
    for bit."""
    spec = _folder(tmp_path)
    documents = []
    for options in ((), ("--jobs", "2"), ("--backend", "dask", "--jobs", "2")):
        result = run_cli("calibrate", str(spec), "--out", str(tmp_path / "fit.yaml"), "--force", "--json", *options)
        assert result.returncode == 0, result.stderr
        documents.append(json.loads(result.stdout))
    for document in documents[1:]:
        assert document["parameters"] == documents[0]["parameters"]
        assert document["holdout"] == documents[0]["holdout"]
