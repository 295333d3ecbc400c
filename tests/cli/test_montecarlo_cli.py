"""A Monte-Carlo sweep through the real command: the two tables, table info/check, the two plots, bad specs."""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from PIL import Image

from .helpers import assert_input_error, run_cli, sweep_at_first_checkpoint

SPEC = """
model: terrestrial
surface: fixed-rocks
axes:
  tail.length: [7 cm, 12 cm]
  surface.mu_body: [0.3, 0.5]
uncertain:
  surface.mu_tail: {dist: truncnormal, mean: 0.4, std: 0.3, low: 0.05, high: 1.2}
samples: 8
seed: 7
"""


def test_sweep_writes_both_tables_and_they_plot_and_check(tmp_path: Path) -> None:
    (tmp_path / "mc.yaml").write_text(SPEC)
    result = run_cli("sweep", "mc.yaml", "--out", "mc.parquet", "--jobs", "1", "--json", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    assert report["points"] == 32 and report["summary_table"] == "mc.summary.parquet"
    summary = pq.read_table(tmp_path / "mc.summary.parquet").to_pandas()
    assert len(summary) == 4 and (summary["trials"] == 8).all()
    info = run_cli("table", "info", "mc.summary.parquet", cwd=tmp_path)
    assert info.returncode == 0 and "Monte-Carlo summary of mc.parquet" in info.stdout, info.stdout
    check = run_cli("table", "check", "mc.summary.parquet", "mc.summary.parquet", cwd=tmp_path)
    assert check.returncode == 0 and "same" in check.stdout, check.stdout + check.stderr
    dry = json.loads(run_cli("sweep", "mc.yaml", "--dry-run", "--json", cwd=tmp_path).stdout)
    assert (dry["design_points"], dry["samples"]) == (4, 8)
    design = summary["design_id"].iloc[1]
    for args in (
        ["success", "mc.summary.parquet"],
        ["success", "mc.summary.parquet", "--x", "tail_length_cm"],
        ["histogram", "mc.parquet", "--design", "2"],
        ["histogram", "mc.parquet", "--design", design, "--column", "righting_time_ms", "--bins", "5"],
    ):
        plotted = run_cli("plot", *args, "--out", "p.png", "--size", "6x4", "--dpi", "50", cwd=tmp_path)
        assert plotted.returncode == 0, (args, plotted.stderr)
        with Image.open(tmp_path / "p.png") as image:
            assert image.size == (300, 200)
    assert_input_error(
        run_cli("plot", "histogram", "mc.parquet", "--design", "99", "--out", "p.png", cwd=tmp_path),
        "--design",
        "0 to 3",
    )


def test_bad_uncertain_block_is_exit_2_one_line_before_any_evaluation(tmp_path: Path) -> None:
    (tmp_path / "bad.yaml").write_text(SPEC.replace("std: 0.3", "std: -1"))
    result = run_cli("sweep", "bad.yaml", "--out", "bad.parquet", cwd=tmp_path)
    assert_input_error(result, "bad.yaml", "uncertain.surface.mu_tail.std", "std must be positive")
    assert not (tmp_path / "bad.parquet").exists() and not (tmp_path / "bad.parquet.parts").exists()


SIGINT_SPEC = """
model: terrestrial
options: {solver: reference}
axes:
  tail.length: [7 cm, 9 cm, 12 cm, 15 cm]
uncertain:
  surface.mu_tail: {dist: uniform, low: 0.2, high: 0.8}
  surface.mu_body: {dist: lognormal, median: 0.4, sigma: 0.2}
samples: 6
seed: 11
"""
"""24 trials of the reference solver (about 0.1 s each): chunks of one, seconds of work."""


@pytest.mark.slow
def test_ctrl_c_then_resume_gives_the_tables_of_an_uninterrupted_run(tmp_path: Path) -> None:
    (tmp_path / "s.yaml").write_text(SIGINT_SPEC)
    args = ["sweep", "s.yaml", "--out", "t.parquet", "--jobs", "2", "--chunk-size", "1"]
    with sweep_at_first_checkpoint(tmp_path, args) as proc:
        os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C
        proc.communicate(timeout=60)
    assert proc.returncode == 130 and not (tmp_path / "t.summary.parquet").exists()
    resumed = run_cli(*args, "--resume", cwd=tmp_path)
    assert resumed.returncode == 0 and "from checkpoints" in resumed.stdout, resumed.stderr
    full = run_cli("sweep", "s.yaml", "--out", "full.parquet", "--jobs", "1", cwd=tmp_path)
    assert full.returncode == 0, full.stderr
    for a, b in (("t.parquet", "full.parquet"), ("t.summary.parquet", "full.summary.parquet")):
        assert data(tmp_path / a).equals(data(tmp_path / b)), f"{a} differs from the uninterrupted run"


def data(path: Path):
    return pq.read_table(path).replace_schema_metadata(None)
