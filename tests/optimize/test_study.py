"""Studies: reproducible with one worker and a seed, several workers fill one study exactly, stale trials
are failed and retried (never lost, never run twice)."""

from __future__ import annotations

import datetime
from pathlib import Path

import optuna
import pytest
import yaml

from tailright.optimize import study as st
from tailright.optimize.spec import parse_optimize_spec

TIMING = ("worker", "started_at", "duration_s")


def small_spec(extra: str = "", trials: int = 12):
    text = (
        "surfaces: [wood, tile]\n"
        "variables:\n  tail.length: {from: 6 cm, to: 14 cm}\n"
        "  motor: {choice: [pololu-hp-30, pololu-hp-6v-100, pololu-lp-6v-50]}\n"
        "objectives: [{minimize: worst.settle_time_ms}]\n"
        f"constraints: [righted_all]\ntrials: {trials}\nseed: 7\n" + extra
    )
    return parse_optimize_spec(yaml.safe_load(text), source="spec.yaml", text=text)


def run(spec, storage: str, name: str = "s", jobs: int = 1, budget: int | None = None, **kwargs):
    info = st.prepare_study(spec, storage, name, resume=kwargs.pop("resume", False), force=False, join=False)
    st.run_study(spec, info, budget or spec.trials, jobs=jobs, poll=0.1)
    return st.trial_rows(spec, st.load_study(spec, info))


def design_table(rows):
    return [{k: v for k, v in row.items() if k not in TIMING} for row in rows]


def test_one_worker_and_a_seed_reproduce_the_trial_table(tmp_path: Path):
    spec = small_spec()
    first = run(spec, f"sqlite:///{tmp_path / 'a.db'}")
    second = run(spec, f"journal:{tmp_path / 'b.journal'}")  # another storage, same trials
    assert len(first) == spec.trials and all(r["state"] == "complete" for r in first)
    assert design_table(first) == design_table(second)
    assert len({(r["tail_length_cm"], r["motor"]) for r in first}) > 1  # it did explore


def test_a_drive_study_with_gain_variables_is_reproducible_with_one_worker_and_a_seed(tmp_path: Path):
    text = (
        "surfaces: [wood, tile]\ncontroller: swing\n"
        "variables:\n  tail.length: {from: 6 cm, to: 14 cm}\n  controller.kp: {from: 10 V/rad, to: 100 V/rad}\n"
        "objectives: [{minimize: worst.battery_energy_J}, {minimize: worst.peak_current_A}]\n"
        "constraints: [righted_all]\ntrials: 8\nseed: 3\n"
    )
    spec = parse_optimize_spec(yaml.safe_load(text), source="spec.yaml", text=text)
    first = run(spec, f"sqlite:///{tmp_path / 'a.db'}")
    second = run(spec, f"sqlite:///{tmp_path / 'b.db'}")
    assert all(r["state"] == "complete" for r in first) and design_table(first) == design_table(second)
    assert len({r["controller_kp_V_rad"] for r in first}) == 8  # the gain is a variable the sampler draws
    energies = [r["worst_battery_energy_J"] for r in first]
    assert all(e > 0 for e in energies) and len(set(energies)) == 8
    assert any(r["pareto"] for r in first)


def test_two_workers_fill_one_study_to_the_exact_budget(tmp_path: Path):
    spec = small_spec(trials=16)
    rows = run(spec, f"sqlite:///{tmp_path / 'two.db'}", jobs=2)
    assert [r["trial"] for r in rows] == list(range(16))
    assert all(r["state"] == "complete" for r in rows)
    workers = {r["worker"] for r in rows}
    assert len(workers) == 2, workers  # both processes told trials


def test_resume_extends_the_budget_and_keeps_every_trial(tmp_path: Path):
    spec = small_spec(trials=6)
    storage = f"sqlite:///{tmp_path / 'r.db'}"
    before = run(spec, storage)
    after = run(spec, storage, budget=10, resume=True)
    unmarked = [{k: v for k, v in r.items() if k != "pareto"} for r in design_table(after[:6])]
    assert unmarked == [{k: v for k, v in r.items() if k != "pareto"} for r in design_table(before)]
    assert len(after) == 10 and all(r["state"] == "complete" for r in after)
    with pytest.raises(Exception, match="already exists"):
        st.prepare_study(spec, storage, "s", resume=False, force=False, join=False)
    other = small_spec(extra="sampler: random\n")
    with pytest.raises(Exception, match="another spec"):
        st.prepare_study(other, storage, "s", resume=True, force=False, join=False)


def test_a_trial_of_a_dead_worker_is_failed_and_retried_once(tmp_path: Path):
    spec = small_spec(trials=3)
    storage = f"sqlite:///{tmp_path / 'stale.db'}"
    info = st.prepare_study(spec, storage, "s", resume=False, force=False, join=False)
    study = st.load_study(spec, info)
    dead = study.ask({v.path: v.distribution() for v in spec.variables})
    dead.set_user_attr("worker", {"host": st.HOST, "pid": 2**22 + 12345, "start": "1", "worker": 0})
    alive = study.ask({v.path: v.distribution() for v in spec.variables})
    alive.set_user_attr(
        "worker",
        {
            "host": st.HOST,
            "pid": __import__("os").getpid(),
            "start": st._process_start(__import__("os").getpid()),
            "worker": 1,
        },
    )
    assert st.reap_stale(study) == [dead.number]
    assert st.reap_stale(study) == []  # reaped once
    states = {t.number: t.state for t in study.trials}
    assert states[dead.number] == optuna.trial.TrialState.FAIL
    assert states[alive.number] == optuna.trial.TrialState.RUNNING
    (waiting,) = [t for t in study.trials if t.state == optuna.trial.TrialState.WAITING]
    assert waiting.params == dead.params and waiting.system_attrs["failed_trial"] == dead.number
    assert "worker" not in waiting.user_attrs
    study.tell(alive, state=optuna.trial.TrialState.FAIL)  # (a live worker would tell it)


def test_another_hosts_trial_is_stale_after_its_heartbeat_stops():
    class Trial:
        def __init__(self, beat: float):
            self.user_attrs = {"worker": {"host": "elsewhere", "pid": 1}, "heartbeat": beat}
            self.datetime_start = datetime.datetime.now()

    now = 1_000_000.0
    assert not st.is_stale(Trial(now - st.STALE_SECONDS / 2), now)
    assert st.is_stale(Trial(now - 2 * st.STALE_SECONDS), now)


def test_worker_seeds_differ_except_for_a_fresh_single_worker():
    assert st.worker_seed(7, 0, 0) == 7
    seeds = {st.worker_seed(7, k, n) for k in range(3) for n in (0, 5)}
    assert len(seeds) == 6 and st.worker_seed(None, 1, 3) is None
