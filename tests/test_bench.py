"""The benchmark script itself runs and records every measurement (its numbers are not asserted here)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


@pytest.mark.slow
def test_bench_quick_writes_every_measurement(tmp_path: Path) -> None:
    out = tmp_path / "results.json"
    proc = subprocess.run(
        [sys.executable, str(ROOT / "benchmarks" / "bench.py"), "--quick", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=600,
        cwd=ROOT,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    record = json.loads(out.read_text())
    results = record["results"]
    for key in record["targets"]:
        assert key in results, key
        assert results[key] == results[key], f"{key} is NaN"
    # a quick run leaves out only the steps that take minutes (a cold compile, the test suite), and says so
    assert record["skipped"] == ["cold_first_run_over_python_loop", "make_test_s"]
    assert set(results) >= {"grid_speedup_2_jobs", "physical_outcome_to_paper_points", "sweep_physical_points_per_s"}
    assert results["verdict_mismatches"] == 0
    assert results["max_righting_time_diff_ms"] <= 0.1
    assert "target" in proc.stdout and "written to" in proc.stdout
