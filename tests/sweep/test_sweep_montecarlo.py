"""Monte-Carlo sweeps (an ``uncertain:`` block): the spec, seeded draws, the trial and summary tables."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import pytest
import yaml

from tailright.errors import TailrightInputError
from tailright.io import read_metadata
from tailright.profiles.parameters import PARAMETER_PATHS
from tailright.sweep.blocks import TERRAIN_SEED
from tailright.sweep.checkpoints import parts_dir
from tailright.sweep.montecarlo import summary_path
from tailright.sweep.run import run_sweep
from tailright.sweep.spec import load_spec, parse_spec

ROOT = Path(__file__).resolve().parents[2]

SMALL = """
model: terrestrial
surface: fixed-rocks
axes:
  tail.length: [7 cm, 9 cm]
  surface.mu_body: [0.3, 0.5]
uncertain:
  surface.mu_tail: {dist: normal, mean: 1.2, std: 0.12}
  tail.mass: {dist: lognormal, median: 4 g, sigma: 0.1}
samples: 6
seed: 7
"""
"""4 design points x 6 trials of the paper's flight (cheap)."""


def spec(text: str):
    return parse_spec(yaml.safe_load(text), source="t.yaml", text=text)


def data(path: Path):
    return pq.read_table(path).replace_schema_metadata(None)


def test_the_issue_example_parses_as_written() -> None:
    s = load_spec(ROOT / "examples" / "montecarlo.yaml")
    assert s.count == 3 * 64 and [g.size for g in s.groups] == [3, 64]
    # the model knows surface.terrain_seed (rough ground) and the spec does not set it: a drawn seed per trial
    assert s.input_columns == ["tail_length_cm", "mu_tail", "mu_body", "terrain_seed"]
    batch = s.batch(0, s.count)
    seeds = np.array(batch.values["surface.terrain_seed"])
    assert len(set(seeds[:64].tolist())) == 64 and seeds[:64].tolist() == seeds[64:128].tolist()
    assert seeds.min() >= 0 and seeds.max() <= 2**31 - 1 and np.all(seeds == np.floor(seeds))
    mu_tail = np.array(batch.values["surface.mu_tail"])
    assert mu_tail[:64].tolist() == mu_tail[64:128].tolist(), "trial k draws the same for every design point"
    assert 0.6 < mu_tail.min() and mu_tail.max() < 1.8 and abs(mu_tail.mean() - 1.2) < 0.05
    assert batch.trial_columns["trial"].tolist() == list(range(64)) * 3
    assert batch.trial_columns["design_index"].tolist() == [0] * 64 + [1] * 64 + [2] * 64


def test_design_id_is_the_point_id_without_the_uncertain_block_and_trials_have_their_own_ids() -> None:
    s = spec(SMALL)
    design = spec(SMALL.split("uncertain:")[0])
    batch = s.batch(0, s.count)
    ids = [p.point_id for p in design.points()]
    assert batch.trial_columns["design_id"] == [i for i in ids for _ in range(6)]
    assert len(set(batch.point_ids)) == s.count


def test_seeded_draws_are_repeatable_a_new_seed_changes_them_and_a_new_design_point_does_not() -> None:
    values = spec(SMALL).batch(0, 24).values
    assert spec(SMALL).batch(0, 24).values == values
    assert spec(SMALL.replace("seed: 7", "seed: 8")).batch(0, 24).values["surface.mu_tail"] != values["surface.mu_tail"]
    wider = spec(SMALL.replace("[7 cm, 9 cm]", "[7 cm, 9 cm, 12 cm]"))
    assert wider.batch(0, 24).values == values, "adding a design point at the end changes no other point's draws"
    assert spec(SMALL).fingerprint() != spec(SMALL.replace("seed: 7", "seed: 8")).fingerprint()


BAD = [
    (
        "uncertain:\n  surface.mu_tail: {dist: gauss, mean: 1, std: 1}\nsamples: 4\nseed: 1\n",
        "uncertain.surface.mu_tail.dist",
        "unknown distribution",
    ),
    (
        "uncertain:\n  surface.mu_tail: {dist: normal, mean: 1}\nsamples: 4\nseed: 1\n",
        "uncertain.surface.mu_tail.std",
        "missing key",
    ),
    (
        "uncertain:\n  surface.mu_tail: {dist: normal, mean: 1, std: 0}\nsamples: 4\nseed: 1\n",
        "uncertain.surface.mu_tail.std",
        "std must be positive",
    ),
    (
        "uncertain:\n  tail.length: {dist: uniform, low: 9 cm, high: 7 cm}\nsamples: 4\nseed: 1\n",
        "uncertain.tail.length.high",
        "high must exceed low",
    ),
    (
        "axes:\n  surface.mu_tail: [0.5, 1]\nuncertain:\n  surface.mu_tail: {dist: uniform, low: 1, high: 2}\n"
        "samples: 4\nseed: 1\n",
        "uncertain.surface.mu_tail",
        "already swept by axes.surface.mu_tail",
    ),
    ("uncertain:\n  surface.mu_tail: {dist: uniform, low: 1, high: 2}\nsamples: 0\nseed: 1\n", "samples", ">= 1"),
    (
        "uncertain:\n  surface.mu_tail: {dist: uniform, low: 1, high: 2}\nsamples: 4\nseed: 1.5\n",
        "seed",
        "whole number",
    ),
    ("uncertain:\n  surface.mu_tail: {dist: uniform, low: 1, high: 2}\nsamples: 4\n", "seed", "missing key"),
    ("samples: 4\nseed: 1\n", "samples", "go with an uncertain: block"),
    (
        "uncertain:\n  surface.mu_tail: {dist: normal, mean: 0.3, std: 0.2}\nsamples: 4\nseed: 1\n",
        "uncertain.surface.mu_tail",
        "non-physical values with probability 0.067",
    ),
    (
        "uncertain:\n  tail.length: {dist: normal, mean: 9 cm, std: 4 cm}\nsamples: 4\nseed: 1\n",
        "uncertain.tail.length",
        r"probability 0.085 \(the tail \(3.5 cm\) is too short",
    ),
    (
        "uncertain:\n  tail.length: {dist: uniform, low: 0 cm, high: 9 cm}\nsamples: 4\nseed: 1\n",
        "uncertain.tail.length",
        "low of the distribution is not physical",
    ),
    (
        "uncertain:\n  tail.length: {dist: integers, low: 1, high: 9}\nsamples: 4\nseed: 1\n",
        "uncertain.tail.length.dist",
        "without units",
    ),
    (
        "uncertain:\n  surface: {dist: choice, values: [wood, nowhere]}\nsamples: 4\nseed: 1\n",
        "uncertain.surface.values[1]",
        "nowhere",
    ),
]


@pytest.mark.parametrize(("body", "key", "message"), BAD, ids=[k + ":" + m for _, k, m in BAD])
def test_bad_uncertain_blocks_are_one_line_errors_naming_file_and_key(body: str, key: str, message: str) -> None:
    with pytest.raises(TailrightInputError, match=message) as info:
        spec("model: terrestrial\n" + body)
    assert info.value.key == key and info.value.source == "t.yaml", (info.value.source, info.value.key)
    assert "\n" not in str(info.value)


def test_a_model_without_a_righting_outcome_is_refused() -> None:
    with pytest.raises(TailrightInputError, match="no righting outcome"):
        spec(
            "model: quasi-static\nuncertain:\n  surface.mu_tail: {dist: uniform, low: 1, high: 2}\n"
            "samples: 4\nseed: 1\n"
        )


def test_surface_choice_loads_its_profiles(tmp_path: Path) -> None:
    s = spec(
        "model: terrestrial\nuncertain:\n  surface: {dist: choice, values: [wood, tile], weights: [1, 3]}\n"
        "samples: 40\nseed: 3\n"
    )
    names = s.batch(0, 40).values["surface"]
    assert set(names) == {"wood", "tile"} and set(s.surfaces) == {"wood", "tile"}
    _, surface, _ = s.resolve(s.point(0).values)
    assert surface.name.lower().startswith(names[0])


def test_an_option_choice_gives_the_columns_of_every_option_it_can_draw() -> None:
    from tailright.sweep.run import column_types

    s = spec(
        "model: terrestrial\nuncertain:\n  options.flight: {dist: choice, values: [paper, physical]}\n"
        "samples: 4\nseed: 2\n"
    )
    names = [name for name, _ in column_types(s)]
    assert "flight" in names and "outcome" in names and "settle_time_ms" in names
    assert set(s.batch(0, 4).values["options.flight"]) <= {"paper", "physical"}


def test_each_trial_draws_its_terrain_seed_when_the_model_knows_the_path(monkeypatch: pytest.MonkeyPatch) -> None:
    # the rough-ground branch's path, as it will be: a dimensionless parameter the surface profile takes
    import tailright.sweep.blocks as blocks_module

    monkeypatch.setitem(PARAMETER_PATHS, TERRAIN_SEED, (None, None))
    real = blocks_module.with_parameters
    monkeypatch.setattr(
        blocks_module,
        "with_parameters",
        lambda robot, surface, values, **kw: real(
            robot, surface, {k: v for k, v in values.items() if k != TERRAIN_SEED}, **kw
        ),
    )
    s = spec(SMALL)
    assert TERRAIN_SEED in s.trials.paths
    seeds = s.batch(0, 6).values[TERRAIN_SEED]
    assert all(type(v) is int and 0 <= v < 2**31 for v in seeds) and len(set(seeds)) == 6
    assert s.batch(6, 12).values[TERRAIN_SEED] == seeds, "common draws across design points"
    fixed = spec(SMALL.replace("axes:", "set: {surface.terrain_seed: 3}\naxes:"))
    assert TERRAIN_SEED not in fixed.trials.paths, "a spec that sets the terrain seed keeps it"
    drawn = spec(SMALL.replace("samples:", "  surface.terrain_seed: {dist: integers, low: 1, high: 4}\nsamples:"))
    assert set(drawn.batch(0, 6).values[TERRAIN_SEED]) <= {1, 2, 3, 4}


def test_without_the_terrain_seed_path_nothing_is_added(monkeypatch: pytest.MonkeyPatch) -> None:
    known = spec(SMALL)
    assert TERRAIN_SEED in known.trials.paths, "the model knows the path: each trial draws a seed"
    monkeypatch.delitem(PARAMETER_PATHS, TERRAIN_SEED)  # a model (or a version) without rough ground
    s = spec(SMALL)
    assert list(s.trials.paths) == ["surface.mu_tail", "tail.mass"], s.trials.paths
    assert "terrain_seed" not in s.input_columns and TERRAIN_SEED not in s.batch(0, 6).values


def test_jobs_1_and_2_give_bit_identical_trial_and_summary_tables(tmp_path: Path) -> None:
    s = spec(SMALL)
    run_sweep(s, tmp_path / "one.parquet", jobs=1, chunk_size=5)
    run_sweep(s, tmp_path / "two.parquet", jobs=2, chunk_size=5)
    assert data(tmp_path / "one.parquet").equals(data(tmp_path / "two.parquet"))
    one, two = tmp_path / "one.summary.parquet", tmp_path / "two.summary.parquet"
    assert data(one).equals(data(two))
    trials = pq.read_table(tmp_path / "one.parquet").to_pandas()
    assert trials.columns[:5].tolist() == ["point_id", "point_index", "design_id", "design_index", "trial"]
    assert {"tail_length_cm", "mu_body", "mu_tail", "tail_mass_g", "success"} <= set(trials.columns)
    assert (trials["success"] == trials["righted"]).all(), "paper flight: success is the righted flag"
    summary = pq.read_table(one).to_pandas()
    assert len(summary) == 4 and (summary["trials"] == 6).all()
    assert summary["design_id"].tolist() == trials["design_id"].iloc[::6].tolist()
    first = trials[trials["design_index"] == 0]
    times = first.loc[first["success"], "righting_time_ms"]
    row = summary.iloc[0]
    assert row["success_probability"] == first["success"].mean()
    assert row["righting_time_ms_mean"] == pytest.approx(times.mean())
    assert row["righting_time_ms_std"] == pytest.approx(times.std(ddof=1))
    assert row["righting_time_ms_p50"] == pytest.approx(times.median())
    assert row["success_ci_low"] <= row["success_probability"] <= row["success_ci_high"]
    assert summary["settle_time_ms_mean"].isna().all(), "no settle time under the paper's flight"
    meta = read_metadata(one)
    assert meta["kind"] == "montecarlo-summary" and meta["trial_table"] == "one.parquet"
    assert meta["spec_fingerprint"] == s.fingerprint() and meta["montecarlo"]["samples"] == 6
    assert read_metadata(tmp_path / "one.parquet")["montecarlo"]["seed"] == 7


def test_resume_after_an_interruption_gives_the_same_tables(tmp_path: Path) -> None:
    s = spec(SMALL)
    full = tmp_path / "full.parquet"
    run_sweep(s, full, jobs=1, chunk_size=5)
    out = tmp_path / "t.parquet"
    parts = parts_dir(out)
    parts.mkdir()
    table = pq.read_table(full)
    for chunk in (0, 2, 4):  # 24 trials in chunks of 5: 1 and 3 to compute on resume
        pq.write_table(table.slice(chunk * 5, 5).replace_schema_metadata(None), parts / f"chunk-{chunk:06d}.parquet")
    (parts / "manifest.json").write_text(
        json.dumps({"spec_fingerprint": s.fingerprint(), "chunk_size": 5, "point_count": s.count, "started_at": "then"})
    )
    report = run_sweep(s, out, jobs=1, chunk_size=5, resume=True)
    assert (report.computed, report.reused) == (10, 14)
    assert data(out).equals(data(full))
    assert data(summary_path(out)).equals(data(summary_path(full)))
    summary_path(out).unlink()
    again = run_sweep(s, out, jobs=1, resume=True)
    assert again.already_complete and summary_path(out).exists(), "a complete table gets its summary back"


def test_an_error_trial_is_counted_apart() -> None:
    import pyarrow as pa

    from tailright.sweep.montecarlo import summarize

    trials = pa.table(
        {
            "design_id": ["a"] * 4,
            "design_index": [0] * 4,
            "status": ["ok", "ok", "ok", "error"],
            "success": [True, False, True, None],
            "righting_time_ms": [100.0, None, 120.0, None],
        }
    )
    out = summarize(trials, [])
    assert (out["trials"], out["successes"], out["error_trials"]) == ([3], [2], [1])
    assert out["success_probability"] == [2 / 3] and out["righting_time_ms_mean"] == [110.0]
    assert math.isnan(out["settle_time_ms_mean"][0])


TWENTY_BY_200 = """
model: terrestrial
surface: fixed-rocks
axes:
  tail.length: {from: 6 cm, to: 15 cm, num: 10}
  surface.mu_body: [0.3, 0.5]
uncertain:
  surface.mu_tail: {dist: truncnormal, mean: 0.9, std: 0.3, low: 0.2, high: 1.6}
  tail.mass: {dist: normal, mean: 4 g, std: 0.4 g}
samples: 200
seed: 13
"""


@pytest.mark.slow
def test_twenty_design_points_by_200_trials_on_two_jobs_equal_one_job(tmp_path: Path) -> None:
    s = spec(TWENTY_BY_200)
    assert s.count == 4000
    run_sweep(s, tmp_path / "one.parquet", jobs=1)
    run_sweep(s, tmp_path / "two.parquet", jobs=2)
    assert data(tmp_path / "one.parquet").equals(data(tmp_path / "two.parquet"))
    summary = data(tmp_path / "two.summary.parquet").to_pandas()
    assert len(summary) == 20 and (summary["trials"] == 200).all()
    assert (summary["success_ci_low"] <= summary["success_probability"]).all()
    assert (summary["success_probability"] <= summary["success_ci_high"]).all()
    assert data(tmp_path / "one.summary.parquet").equals(data(tmp_path / "two.summary.parquet"))


@pytest.mark.slow
def test_dask_local_cluster_equals_one_job(tmp_path: Path) -> None:
    pytest.importorskip("distributed")
    from distributed import LocalCluster

    s = spec(SMALL)
    run_sweep(s, tmp_path / "one.parquet", jobs=1, chunk_size=5)
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
    ) as cluster:
        run_sweep(s, tmp_path / "dask.parquet", backend="dask", scheduler=cluster.scheduler_address, chunk_size=5)
    assert data(tmp_path / "dask.parquet").equals(data(tmp_path / "one.parquet"))
    assert data(tmp_path / "dask.summary.parquet").equals(data(tmp_path / "one.summary.parquet"))
