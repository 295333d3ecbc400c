"""Running sweeps: determinism across jobs and backends, error rows, checkpoints, metadata."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest
import yaml

from tailright.errors import TailrightInputError
from tailright.sweep.checkpoints import parts_dir
from tailright.sweep.run import auto_jobs, run_sweep
from tailright.sweep.spec import parse_spec

QUASI_STATIC = """
model: quasi-static
options: {num_angles: 181}
axes:
  tail.length: {from: 5 cm, to: 15 cm, num: 8}
  zip:
    surface.mu_body: [0, 0.5, 1]
    surface.mu_tail: [0, 0.5, 1]
"""

TERRESTRIAL = """
model: terrestrial
axes:
  tail.length: [7 cm, 9 cm, 12 cm]
  zip:
    surface.mu_body: [0.3, 0.5]
    surface.mu_tail: [0.3, 0.5]
"""


def spec(text: str):
    return parse_spec(yaml.safe_load(text), source="t.yaml", text=text)


def data(path: Path):
    """The table without its schema metadata (which records when and how it ran)."""
    return pq.read_table(path).replace_schema_metadata(None)


@pytest.mark.parametrize("text", [QUASI_STATIC, TERRESTRIAL], ids=["quasi-static", "terrestrial"])
def test_jobs_1_and_2_give_bit_identical_tables(tmp_path: Path, text: str) -> None:
    s = spec(text)
    one = run_sweep(s, tmp_path / "one.parquet", jobs=1, chunk_size=2)
    two = run_sweep(s, tmp_path / "two.parquet", jobs=2, chunk_size=2)
    assert one.points == two.points == s.count
    a, b = data(tmp_path / "one.parquet"), data(tmp_path / "two.parquet")
    assert a.equals(b), "tables differ between --jobs 1 and --jobs 2"
    assert a.column("point_index").to_pylist() == list(range(s.count))
    assert set(a.column("status").to_pylist()) == {"ok"}


def test_unset_jobs_start_workers_only_when_the_work_pays_for_them(tmp_path: Path) -> None:
    grid = "model: terrestrial\n{options}axes:\n  tail.length: {{from: 5 cm, to: 15 cm, num: {n}}}\n"
    assert auto_jobs(spec(grid.format(options="", n=500)), 500, cores=8) == 1, "0.25 s of work: in-process"
    assert auto_jobs(spec(grid.format(options="", n=10_000)), 10_000, cores=2) == 2, "5 s: both cores"
    assert auto_jobs(spec(grid.format(options="", n=10_000)), 10_000, cores=8) == 2, "5 s: 2 workers of 2 s"
    reference = grid.format(options="options: {solver: reference}\n", n=100)
    assert auto_jobs(spec(reference), 100, cores=8) == 5, "the reference solver: ~0.1 s per point"
    assert auto_jobs(spec("model: aerial\noptions: {end_mass: 2 g}\n"), 1_000_000, cores=8) == 8
    small = spec(TERRESTRIAL)
    report = run_sweep(small, tmp_path / "t.parquet")  # jobs unset: 6 points run in-process
    assert report.workers == 1
    run = json.loads(pq.read_schema(tmp_path / "t.parquet").metadata[b"tailright"])["run"]
    assert (run["jobs"], run["workers"]) == (None, 1)
    assert run_sweep(small, tmp_path / "two.parquet", jobs=2, chunk_size=2).workers == 2, "asked for: honoured"


def test_failing_points_are_error_rows_and_the_sweep_goes_on(tmp_path: Path) -> None:
    # a 3 cm tail cannot reach the ground past r_h = 3.5 cm: the profile check raises for that point
    s = spec("model: quasi-static\naxes:\n  tail.length: [3 cm, 9 cm]\n")
    report = run_sweep(s, tmp_path / "t.parquet", jobs=1)
    frame = pd.read_parquet(tmp_path / "t.parquet")
    assert report.errors == 1
    assert frame["status"].tolist() == ["error", "ok"]
    assert "too short" in frame["error"][0] and pd.isna(frame["required_torque_mNm"][0])
    assert frame["required_torque_mNm"][1] > 0 and pd.isna(frame["error"][1])


def test_point_that_fails_to_right_is_an_ok_row_with_its_reason(tmp_path: Path) -> None:
    s = spec("model: terrestrial\naxes:\n  tail.length: [5 cm, 9 cm]\n")
    run_sweep(s, tmp_path / "t.parquet", jobs=1)
    frame = pd.read_parquet(tmp_path / "t.parquet")
    assert frame["status"].tolist() == ["ok", "ok"]
    assert frame["righted"].tolist() == [False, True]
    assert frame["reason"][0] and pd.isna(frame["righting_time_ms"][0])
    assert frame["righting_time_ms"][1] == pytest.approx(235, abs=1.0), "Table II wood: 235 ms"


def test_existing_output_is_not_overwritten_without_resume_or_force(tmp_path: Path) -> None:
    s = spec(QUASI_STATIC)
    out = tmp_path / "t.parquet"
    run_sweep(s, out, jobs=1)
    before, before_data = out.read_bytes(), data(out)
    with pytest.raises(TailrightInputError, match="already exists; pass --resume"):
        run_sweep(s, out, jobs=1)
    assert out.read_bytes() == before
    again = run_sweep(s, out, jobs=1, resume=True)
    assert again.already_complete and again.computed == 0 and out.read_bytes() == before
    forced = run_sweep(s, out, jobs=1, force=True)
    assert forced.computed == s.count and data(out).equals(before_data)


def test_resume_reuses_checkpoints_and_refuses_another_spec(tmp_path: Path) -> None:
    s = spec(QUASI_STATIC)
    full = tmp_path / "full.parquet"
    run_sweep(s, full, jobs=1, chunk_size=4)
    out = tmp_path / "t.parquet"
    run_sweep(s, out, jobs=1, chunk_size=4)
    # fake an interruption: the table not yet assembled, two chunks missing
    parts = parts_dir(out)
    parts.mkdir()
    table = pq.read_table(out)
    for chunk in range(0, 6):  # 24 points, chunks of 4: keep 0-3 and 5, drop 4
        if chunk != 4:
            part = table.slice(chunk * 4, 4).replace_schema_metadata(None)
            pq.write_table(part, parts / f"chunk-{chunk:06d}.parquet")
    (parts / "manifest.json").write_text(
        json.dumps({"spec_fingerprint": s.fingerprint(), "chunk_size": 4, "point_count": s.count, "started_at": "then"})
    )
    out.unlink()
    other = spec(QUASI_STATIC.replace("num: 8", "num: 9"))
    with pytest.raises(TailrightInputError, match="different sweep"):
        run_sweep(other, out, jobs=1, chunk_size=4, resume=True)
    with pytest.raises(TailrightInputError, match="already exists"):
        run_sweep(s, out, jobs=1, chunk_size=4)
    report = run_sweep(s, out, jobs=1, chunk_size=4, resume=True)
    assert (report.computed, report.reused) == (4, 20)
    assert data(out).equals(data(full))
    assert not parts.exists()


def test_error_rows_in_reused_checkpoints_are_counted(tmp_path: Path) -> None:
    s = spec("model: quasi-static\naxes:\n  tail.length: [3 cm, 9 cm, 12 cm]\n")  # 3 cm: an error row
    out = tmp_path / "t.parquet"
    first = run_sweep(s, out, jobs=1, chunk_size=1)
    assert first.errors == 1 and 0 < first.compute_seconds <= first.seconds
    parts = parts_dir(out)
    parts.mkdir()
    pq.write_table(pq.read_table(out).slice(0, 1).replace_schema_metadata(None), parts / "chunk-000000.parquet")
    (parts / "manifest.json").write_text(
        json.dumps({"spec_fingerprint": s.fingerprint(), "chunk_size": 1, "point_count": s.count, "started_at": "then"})
    )
    out.unlink()
    again = run_sweep(s, out, jobs=1, chunk_size=1, resume=True)
    assert (again.computed, again.reused, again.errors) == (2, 1, 1)
    assert json.loads(pq.read_schema(out).metadata[b"tailright"])["error_count"] == 1


def test_metadata_is_readable_by_plain_pyarrow_and_keeps_pandas_key(tmp_path: Path) -> None:
    s = spec(QUASI_STATIC)
    out = tmp_path / "t.parquet"
    run_sweep(s, out, jobs=1)
    metadata = pq.read_schema(out).metadata
    assert b"pandas" in metadata, "pandas' own key must be kept"
    meta = json.loads(metadata[b"tailright"])
    for key in (
        "tailright_version",
        "git_commit",
        "spec_text",
        "profiles",
        "solver_settings",
        "libraries",
        "started_at",
        "finished_at",
        "model_version",
        "point_count",
    ):
        assert key in meta, key
    assert meta["spec_text"] == QUASI_STATIC
    assert meta["profiles"]["robot"]["tail"]["length"] == pytest.approx(0.09)
    import pyarrow

    assert meta["libraries"]["pyarrow"] == pyarrow.__version__
    frame = pd.read_parquet(out)
    assert list(frame.columns[:5]) == ["point_id", "point_index", "tail_length_cm", "mu_body", "mu_tail"]
    assert frame["tail_length_cm"].iloc[-1] == 15.0 and len(frame) == s.count
    assert not list(tmp_path.glob(".*tmp")), "no temporary files left behind"


def test_max_points_refuses_with_the_count(tmp_path: Path) -> None:
    s = spec(
        "model: aerial\noptions: {end_mass: 2 g}\naxes:\n  tail.length: {from: 5 cm, to: 15 cm, num: 2000}\n"
        "  motor.stall_torque: {from: 10 mN*m, to: 40 mN*m, num: 1000}\n"
    )
    with pytest.raises(TailrightInputError, match="2,000,000 points, more than --max-points 1,000,000"):
        run_sweep(s, tmp_path / "t.parquet")
    assert not (tmp_path / "t.parquet").exists() and not parts_dir(tmp_path / "t.parquet").exists()


@pytest.mark.slow
def test_dask_local_cluster_equals_loky(tmp_path: Path) -> None:
    from distributed import LocalCluster

    s = spec(TERRESTRIAL)
    run_sweep(s, tmp_path / "loky.parquet", jobs=2, chunk_size=2)
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, host="127.0.0.1"
    ) as cluster:
        report = run_sweep(
            s, tmp_path / "dask.parquet", backend="dask", scheduler=cluster.scheduler_address, chunk_size=2
        )
    assert report.points == s.count
    assert data(tmp_path / "dask.parquet").equals(data(tmp_path / "loky.parquet")), "dask and loky tables differ"
    meta = json.loads(pq.read_schema(tmp_path / "dask.parquet").metadata[b"tailright"])
    assert meta["run"]["backend"] == "dask" and meta["run"]["scheduler"].startswith("tcp://127.0.0.1:")


def test_an_in_process_sweep_leaves_the_garbage_collector_as_it_found_it(tmp_path: Path) -> None:
    """The first chunk runs with the collector paused and the solver's objects are frozen while the
    chunks run (local._in_process); afterwards the caller's collector is as it was."""
    import gc

    s = spec(TERRESTRIAL)
    assert gc.isenabled() and gc.get_freeze_count() == 0
    run_sweep(s, tmp_path / "a.parquet", jobs=1, chunk_size=2)
    assert gc.isenabled() and gc.get_freeze_count() == 0
    gc.disable()
    try:
        run_sweep(s, tmp_path / "b.parquet", jobs=1, chunk_size=2)
        assert not gc.isenabled() and gc.get_freeze_count() == 0
    finally:
        gc.enable()
    assert data(tmp_path / "a.parquet").equals(data(tmp_path / "b.parquet"))
