"""``tailright optimize`` and ``tailright plot pareto`` through the real command, on real files."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import optuna
import pyarrow.parquet as pq
import pytest

from tailright.optimize.pareto import dominates

from .helpers import assert_input_error, cli_environment, run_cli

ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "examples" / "optimize.yaml"


def metadata(path: Path) -> dict:
    return json.loads(pq.read_schema(path).metadata[b"tailright"])


def test_the_issue_spec_runs_end_to_end_with_json_and_a_pareto_plot(tmp_path: Path):
    out = tmp_path / "results.parquet"
    result = run_cli("optimize", str(EXAMPLE), "--out", str(out), "--trials", "12", "--json")
    assert result.returncode == 0, result.stderr
    summary = json.loads(result.stdout)  # stdout is the JSON alone
    assert (summary["complete"], summary["trials"], summary["failed"]) == (12, 12, 0)
    assert summary["storage"] == f"sqlite:///{tmp_path / 'results.optuna.db'}"
    assert summary["study"] == "optimize" and (tmp_path / "results.optuna.db").is_file()
    assert "optimize" in result.stderr and "best worst_settle_time_ms" in result.stderr  # the progress bar

    table = pq.read_table(out)
    frame = table.to_pandas()
    assert len(frame) == 12 and frame["pareto"].dtype == bool and frame["feasible"].dtype == bool
    assert {
        "tail_length_cm",
        "motor",
        "worst_settle_time_ms",
        "added_mass_g",
        "violation_righted_all",
        "outcome_loose_rocks",
        "settle_time_ms_wood",
    } <= set(frame.columns)
    assert frame["tail_length_cm"].between(5, 15).all()
    meta = metadata(out)
    for key in (
        "tailright_version",
        "git_commit",
        "spec_text",
        "spec_fingerprint",
        "profiles",
        "options",
        "solver_settings",
        "libraries",
    ):
        assert key in meta  # the sweep tables' provenance
    assert meta["kind"] == "optimize" and meta["options"]["flight"] == "physical"
    assert b"pandas" in pq.read_schema(out).metadata  # pandas' own key kept
    front = frame[frame["pareto"]]
    assert len(front) >= 1 and front["feasible"].all()
    objectives = [o["column"] for o in meta["objectives"]]
    points = front[objectives].to_numpy().tolist()
    for a in points:
        assert not any(dominates(b, a, ["minimize", "minimize"]) for b in points)
    best = summary["best"]
    assert best and all(row["pareto"] for row in best)

    figure = tmp_path / "pareto.png"
    plotted = run_cli("plot", "pareto", str(out), "--out", str(figure))
    assert plotted.returncode == 0, plotted.stderr
    assert figure.stat().st_size > 10_000 and figure.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_monte_carlo_spec_runs_end_to_end(tmp_path: Path):
    text = (ROOT / "examples" / "optimize-robust.yaml").read_text().replace("samples: 16", "samples: 4")
    spec = tmp_path / "robust.yaml"
    spec.write_text(text.replace("trials: 80", "trials: 3"))
    out = tmp_path / "robust.parquet"
    result = run_cli("optimize", str(spec), "--out", str(out), "--json")
    assert result.returncode == 0, result.stderr
    assert json.loads(result.stdout)["complete"] == 3 and "best worst_success_ci_low" in result.stderr
    frame = pq.read_table(out).to_pandas()
    assert {
        "worst_success_probability",
        "mean_success_probability",
        "worst_success_ci_low",
        "violation_success_probability",
        "success_probability_fixed_rocks",
        "success_ci_low_loose_rocks",
    } <= set(frame.columns)
    assert frame["success_probability_fixed_rocks"].isin([0, 0.25, 0.5, 0.75, 1]).all()  # of 4 trials
    assert metadata(out)["study"]["uncertain"]["samples"] == 4


def test_a_rerun_needs_resume_or_force(tmp_path: Path):
    out = tmp_path / "r.parquet"
    assert run_cli("optimize", str(EXAMPLE), "--out", str(out), "--trials", "3").returncode == 0
    assert_input_error(run_cli("optimize", str(EXAMPLE), "--out", str(out), "--trials", "3"), "--resume", "--force")
    again = run_cli("optimize", str(EXAMPLE), "--out", str(out), "--trials", "5", "--resume", "--json")
    assert again.returncode == 0, again.stderr
    assert json.loads(again.stdout)["complete"] == 5 and json.loads(again.stdout)["told_this_run"] == 2
    fresh = run_cli("optimize", str(EXAMPLE), "--out", str(out), "--trials", "2", "--force", "--json")
    assert json.loads(fresh.stdout)["trials"] == 2


@pytest.mark.parametrize(
    ("body", "words"),
    [
        (
            "variables: {tail.lenght: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n",
            ("bad.yaml: variables.tail.lenght", "did you mean 'tail.length'"),
        ),
        (
            "variables: {tail.length: {from: 9 cm, to: 9 cm}}\nobjectives: [{minimize: added_mass_g}]\n",
            ("variables.tail.length", "empty range"),
        ),
        (
            "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [worst.settle_time_ms]\n",
            ("objectives[0]", "needs a direction"),
        ),
        (
            "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: added_mass_g}]\n"
            "constraints: [{worst.stall_time_ms: {max: 3}}]\n",
            ("constraints[0]", "no output"),
        ),
        (
            "variables: {motor: {choice: [pololu-hp-6v-31]}}\nobjectives: [{minimize: added_mass_g}]\n",
            ("variables.motor.choice[0]", "unknown motor profile"),
        ),
        (
            "controller: open-loop\nvariables: {controller.kd: {from: 0.1 V*s/rad, to: 0.5 V*s/rad}}\n"
            "objectives: [{minimize: worst.settle_time_ms}]\n",
            ("variables.controller.kd", "the open-loop controller does not use kd"),
        ),
        (
            "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{minimize: worst.battery_energy_J}]\n",
            ("objectives[0].minimize", "output of the electrical drive", "controller: swing"),
        ),
        (
            "controller: swing\nvariables: {controller.gain: {from: 10 V/rad, to: 100 V/rad}}\n"
            "objectives: [{minimize: worst.settle_time_ms}]\n",
            ("variables.controller.gain", "unknown axis path 'controller.gain'"),
        ),
        (
            "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{maximize: worst.success_probability}]\n",
            ("objectives[0].maximize", "add an uncertain: block with samples: and uncertain_seed:"),
        ),
        (
            "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{maximize: worst.success_probability}]\n"
            "uncertain: {surface.mu_tail: {dist: normal, mean: 1.2, std: -1}}\nsamples: 8\nuncertain_seed: 1\n",
            ("bad.yaml: uncertain.surface.mu_tail", "std"),
        ),
        (
            "variables: {tail.length: {from: 5 cm, to: 15 cm}}\nobjectives: [{maximize: worst.success_probability}]\n"
            "uncertain: {surface.mu_tail: {dist: normal, mean: 1.2, std: 0.1}}\nsamples: 8\n",
            ("bad.yaml: uncertain_seed", "missing key"),
        ),
    ],
)
def test_bad_specs_exit_2_with_one_line_before_any_evaluation(tmp_path: Path, body: str, words: tuple[str, ...]):
    spec = tmp_path / "bad.yaml"
    spec.write_text(body)
    assert_input_error(run_cli("optimize", str(spec), "--out", str(tmp_path / "r.parquet")), *words)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.yaml"]  # no storage, no table: nothing ran


def test_a_bad_storage_url_is_one_line(tmp_path: Path):
    result = run_cli("optimize", str(EXAMPLE), "--out", str(tmp_path / "r.parquet"), "--storage", "study.db")
    assert_input_error(result, "--storage", "journal:FILE")


def test_plot_pareto_refuses_a_sweep_table(tmp_path: Path):
    result = run_cli("plot", "pareto", str(ROOT / "sweeps" / "fig6b.parquet"), "--out", str(tmp_path / "p.png"))
    assert_input_error(result, "not a trial table")


def _states(storage: str) -> dict[str, int]:
    try:
        study = optuna.load_study(study_name="optimize", storage=storage)
    except Exception:  # not created yet
        return {}
    states: dict[str, int] = {}
    for trial in study.get_trials(deepcopy=False):
        states[trial.state.name] = states.get(trial.state.name, 0) + 1
    return states


def _kill_mid_trial(args: list[str], storage: str) -> bool:
    """Start the study, SIGKILL the command and its workers once some trials are done and one is running;
    whether a trial was still running when they died (the poll can miss the moment: the caller retries)."""
    process = subprocess.Popen(
        [sys.executable, "-m", "tailright", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=cli_environment(),
        start_new_session=True,
    )
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline:
        states = _states(storage)
        if states.get("COMPLETE", 0) >= 6 and states.get("RUNNING", 0) >= 1:
            break
        assert process.poll() is None, "the study finished before it could be killed"
        time.sleep(0.02)
    os.killpg(process.pid, signal.SIGKILL)  # no chance to clean up
    process.wait(timeout=30)
    time.sleep(0.5)  # (orphaned workers notice their parent is gone and end)
    return _states(storage).get("RUNNING", 0) >= 1


@pytest.mark.slow
@pytest.mark.parametrize("jobs", ["1", "2"])
def test_sigkill_then_resume_loses_and_duplicates_no_trial(tmp_path: Path, jobs: str):
    budget = 80
    for attempt in range(5):
        folder = tmp_path / f"attempt-{attempt}"
        folder.mkdir()
        out = folder / "killed.parquet"
        storage = f"sqlite:///{folder / 'killed.optuna.db'}"
        args = ["optimize", str(EXAMPLE), "--out", str(out), "--trials", str(budget), "--jobs", jobs]
        if _kill_mid_trial(args, storage):
            break
    else:
        pytest.fail("no kill caught a trial in flight in 5 attempts")
    assert not out.exists()
    study = optuna.load_study(study_name="optimize", storage=storage)
    before = {t.number: (t.params, t.values) for t in study.trials if t.state.name == "COMPLETE"}
    running = {t.number: t.params for t in study.trials if t.state.name == "RUNNING"}
    assert before and running

    resumed = run_cli(*args, "--resume", "--json")
    assert resumed.returncode == 0, resumed.stderr
    frame = pq.read_table(out).to_pandas()
    study = optuna.load_study(study_name="optimize", storage=storage)
    trials = {t.number: t for t in study.trials}
    complete = [t for t in trials.values() if t.state.name == "COMPLETE"]
    assert len(complete) == budget  # nothing lost, nothing extra
    assert sorted(frame["trial"]) == sorted(trials) and frame["trial"].is_unique
    for number, (params, values) in before.items():  # finished trials were kept, not run again
        assert trials[number].state.name == "COMPLETE" and trials[number].params == params
        assert trials[number].values == values
    for number, params in running.items():  # each interrupted trial failed and was retried exactly once
        assert trials[number].state.name == "FAIL"
        retries = [t for t in complete if t.system_attrs.get("failed_trial") == number]
        assert len(retries) == 1
        # killed inside ask, before its whole design was drawn: the retry keeps what was drawn, draws the rest
        assert params.items() <= retries[0].params.items()
    assert set(frame.loc[frame["state"] == "fail", "trial"]) == set(running)
