"""Results people can take away (issue 21): ``table show``, ``table export`` to CSV/JSON, evenly sampled trajectories.

In-process (``tailright.cli.main``): the committed tables are the inputs; one simulation at most per test."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pyarrow.parquet as pq
import pytest

from tailright.cli import main

SWEEPS = Path(__file__).resolve().parents[2] / "sweeps"


def run(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    monkeypatch.setattr(sys, "argv", ["tailright", *args])
    monkeypatch.setenv("COLUMNS", "200")
    code = 0
    try:
        main()
    except SystemExit as exc:
        code = int(exc.code or 0)
    captured = capsys.readouterr()
    return code, captured.out, captured.err


def test_table_show_prints_the_inputs_and_outputs_of_the_selected_rows(monkeypatch, capsys) -> None:
    code, out, _ = run(
        monkeypatch, capsys, "table", "show", str(SWEEPS / "fig6b.parquet"), "--where", "mu_body > 0.5 and righted"
    )
    assert code == 0
    assert "tail_length_cm" in out and "righting_time_ms" in out and "287.612" in out  # 7 cm, mu 0.7
    assert "10 of 30 rows, 10 where mu_body > 0.5 and righted" in " ".join(out.split())


def test_table_show_json_has_the_values(monkeypatch, capsys) -> None:
    args = ["table", "show", str(SWEEPS / "table2.parquet"), "--columns", "surface,righting_time_ms", "--json"]
    code, out, _ = run(monkeypatch, capsys, *args)
    assert code == 0
    data = json.loads(out)
    assert data["rows"] == data["matching"] == 7 and data["columns"] == ["surface", "righting_time_ms"]
    wood = data["data"][0]
    assert wood["surface"] == "wood" and wood["righting_time_ms"] == pytest.approx(234.8, abs=0.05)


@pytest.mark.parametrize(
    ("extra", "key", "fragment"),
    [
        (["--columns", "tail_length_cm,no_such"], "--columns", "no column 'no_such'"),
        (["--where", "mu_body +"], "--where", "cannot evaluate"),
        (["--where", "mu_body"], "--where", "is not a condition"),
    ],
)
def test_table_show_refuses_bad_selections(monkeypatch, capsys, extra, key, fragment) -> None:
    code, _, err = run(monkeypatch, capsys, "table", "show", str(SWEEPS / "fig6b.parquet"), *extra)
    assert code == 2 and err.count("\n") == 1 and err.startswith(f"error: {key}: ") and fragment in err, err


def test_export_to_csv_reads_back_to_the_bit_with_its_provenance_beside_it(monkeypatch, capsys, tmp_path) -> None:
    out = tmp_path / "table2.csv"
    code, _, err = run(monkeypatch, capsys, "table", "export", str(SWEEPS / "table2.parquet"), str(out))
    assert code == 0 and "wrote" in err
    reference = pq.read_table(SWEEPS / "table2.parquet").to_pandas()
    csv = pd.read_csv(out, float_precision="round_trip")
    assert list(csv.columns) == list(reference.columns)
    for name in reference.columns:
        if reference[name].dtype.kind == "f":
            assert np.array_equal(csv[name].to_numpy(), reference[name].to_numpy(), equal_nan=True), name
    provenance = json.loads((tmp_path / "table2.csv.json").read_text())
    assert provenance["model"] == "terrestrial" and provenance["exported_from"].endswith("table2.parquet")
    # an existing file is kept unless --force
    code, _, err = run(monkeypatch, capsys, "table", "export", str(SWEEPS / "table2.parquet"), str(out))
    assert code == 2 and "already exists" in err


def test_export_to_json_with_a_selection(monkeypatch, capsys, tmp_path) -> None:
    out = tmp_path / "fast.json"
    args = ["table", "export", str(SWEEPS / "fig6b.parquet"), str(out), "--columns", "tail_length_cm,mu_body"]
    code, _, _ = run(monkeypatch, capsys, *args, "--where", "righted")
    assert code == 0
    document = json.loads(out.read_text())
    assert document["columns"] == ["tail_length_cm", "mu_body"] and len(document["rows"]) == 25  # 5 lift off
    assert document["metadata"]["where"] == "righted"


def test_simulate_samples_a_trajectory_exactly_every_millisecond_into_csv(monkeypatch, capsys, tmp_path) -> None:
    out = tmp_path / "t.csv"
    args = ["simulate", "--flight", "physical", "--out", str(out), "--sample-every", "1ms"]
    code, _, err = run(monkeypatch, capsys, *args)
    assert code == 0, err
    frame = pd.read_csv(out, float_precision="round_trip")
    t = frame["t_ms"].to_numpy()
    assert t[0] == 0.0 and np.allclose(np.diff(t), 1.0, atol=1e-9), "evenly spaced, strictly increasing"
    assert t[-1] == pytest.approx(537.0) and {"leg_plus_force_E2_N", "mode"} <= set(frame.columns)
    assert json.loads((tmp_path / "t.csv.json").read_text())["kind"] == "trajectory"
    # the default spacing keeps each event's rows (its time twice): what --sample-every leaves out
    parquet = tmp_path / "t.parquet"
    code, _, _ = run(monkeypatch, capsys, "simulate", "--flight", "physical", "--out", str(parquet))
    assert code == 0
    default = pd.read_parquet(parquet)["t_ms"].to_numpy()
    assert (np.diff(default) == 0.0).any()
    with_events = tmp_path / "e.csv"
    code, _, _ = run(monkeypatch, capsys, *args[:-3], str(with_events), "--sample-every", "1ms", "--event-rows")
    assert code == 0
    assert len(pd.read_csv(with_events)) > len(frame)


@pytest.mark.parametrize(
    ("args", "key"),
    [
        (["simulate", "--sample-every", "1ms"], "--sample-every"),
        (["simulate", "--out", "x.csv", "--event-rows"], "--event-rows"),
        (["simulate", "--out", "x.txt"], "--out"),
    ],
)
def test_sampling_options_need_their_file(monkeypatch, capsys, tmp_path, args, key) -> None:
    monkeypatch.chdir(tmp_path)
    code, _, err = run(monkeypatch, capsys, *args)
    assert code == 2 and err.startswith(f"error: {key}: "), err


def test_motor_size_writes_its_table_as_csv(monkeypatch, capsys, tmp_path) -> None:
    out = tmp_path / "motors.csv"
    code, _, err = run(monkeypatch, capsys, "motor-size", "-s", "wood", "--flight", "paper", "--out", str(out))
    assert code == 0, err
    frame = pd.read_csv(out)
    assert {"motor", "rank", "feasible"} <= set(frame.columns) and len(frame) >= 20
    assert json.loads((tmp_path / "motors.csv.json").read_text())["command"] == "motor-size"


def test_motor_size_at_80_columns_keeps_the_rank_and_the_verdict(monkeypatch, capsys) -> None:
    monkeypatch.setattr(sys, "argv", ["tailright", "motor-size"])
    monkeypatch.setenv("COLUMNS", "80")
    main()
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert max(len(line) for line in lines) <= 80
    header = next(line for line in lines if line.lstrip().startswith("#"))
    assert "verdict" in header and "…" not in header
    ranked = [line.split() for line in lines if line[:4].strip().isdigit()]
    assert [int(words[0]) for words in ranked] == list(range(1, len(ranked) + 1)), "ranks in full, 10 and up too"
    assert all("feasible" in " ".join(words) for words in ranked)


MC_SPEC = """model: terrestrial
surface: wood
axes:
  tail.length: [7 cm, 9 cm]
uncertain:
  surface.mu_body: {dist: uniform, low: 0.3, high: 0.5}
samples: 4
seed: 3
"""


def test_a_monte_carlo_sweep_writes_csv_tables_equal_to_its_parquet_ones(monkeypatch, capsys, tmp_path) -> None:
    spec = tmp_path / "mc.yaml"
    spec.write_text(MC_SPEC)
    for name in ("mc.csv", "mc.parquet"):
        code, out, err = run(monkeypatch, capsys, "sweep", str(spec), "--out", str(tmp_path / name), "--jobs", "1")
        assert code == 0, err
    assert "P(success) [95 % CI]" in out and "/4" in out, out  # the summary's values are printed
    for table in ("mc", "mc.summary"):
        csv = pd.read_csv(tmp_path / f"{table}.csv", float_precision="round_trip")
        parquet = pd.read_parquet(tmp_path / f"{table}.parquet")
        assert list(csv.columns) == list(parquet.columns), table
        for name in parquet.columns:
            if parquet[name].dtype.kind == "f":
                assert np.array_equal(csv[name].to_numpy(), parquet[name].to_numpy(), equal_nan=True), (table, name)
        assert (tmp_path / f"{table}.csv.json").is_file()
    assert not list(tmp_path.glob(".*.parquet")) and not (tmp_path / "mc.csv.parts").exists(), "no leftovers"
    code, out, _ = run(monkeypatch, capsys, "sweep", str(spec), "--out", str(tmp_path / "mc.csv"), "--resume")
    assert code == 0 and "already complete" in out
    code, out, _ = run(monkeypatch, capsys, "table", "show", str(tmp_path / "mc.summary.csv"), "--json")
    assert code == 0 and json.loads(out)["rows"] == 2
