"""``tailright sweep`` and ``tailright table`` through the real command, on real files."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from .helpers import assert_input_error, cli_environment, release, run_cli, spawn_cli, sweep_at_first_checkpoint

ROOT = Path(__file__).resolve().parents[2]


def data(path: Path):
    return pq.read_table(path).replace_schema_metadata(None)


BAD_SPECS = [
    ("model: terrestrail\n", "model", "did you mean 'terrestrial'"),
    ("model: quasi-static\naxes:\n  tail.length: {from: 5 cm, to: 15, num: 3}\n", "axes.tail.length.to", "unit"),
    (
        "model: terrestrial\naxes:\n  zip:\n    surface.mu_body: [0.1, 0.3]\n    surface.mu_tail: [0.1]\n",
        "axes.zip",
        "surface.mu_body has 2, surface.mu_tail has 1",
    ),
    ("model: quasi-static\naxes:\n  tail.length: [9 cm]\n  tail.length: [8 cm]\n", "tail.length", "duplicate key"),
    (
        "model: aerial\nsampling: {method: sobol, n: 0, bounds: {tail.length: {low: 5 cm, high: 9 cm}}}\n",
        "sampling.n",
        "positive",
    ),
    ("model: terrestrial\noptions: {initial_slip: 12.5}\n", "options.initial_slip", "with a unit"),
]


@pytest.mark.parametrize(("text", "key", "fragment"), BAD_SPECS)
def test_bad_spec_is_one_line_naming_file_and_key(tmp_path: Path, text: str, key: str, fragment: str) -> None:
    (tmp_path / "bad.yaml").write_text(text)
    result = run_cli("sweep", "bad.yaml", "--out", "t.parquet", cwd=tmp_path)
    assert_input_error(result, "bad.yaml", key, fragment)
    assert not (tmp_path / "t.parquet").exists()


def test_a_bad_spec_is_one_line_from_the_real_entry_point(tmp_path: Path) -> None:
    text, key, fragment = BAD_SPECS[0]
    (tmp_path / "bad.yaml").write_text(text)
    assert_input_error(spawn_cli("sweep", "bad.yaml", "--out", "t.parquet", cwd=tmp_path), "bad.yaml", key, fragment)
    assert not (tmp_path / "t.parquet").exists()


def test_max_points_is_refused_with_the_count_before_running(tmp_path: Path) -> None:
    (tmp_path / "big.yaml").write_text(
        "model: quasi-static\naxes:\n  tail.length: {from: 5 cm, to: 15 cm, num: 100}\n"
        "  shell.offset: {from: 0 cm, to: 1 cm, num: 30}\n"
    )
    result = run_cli("sweep", "big.yaml", "--out", "t.parquet", "--max-points", "2000", cwd=tmp_path)
    assert_input_error(result, "big.yaml", "3,000 points", "--max-points 2,000")
    assert not (tmp_path / "t.parquet").exists() and not (tmp_path / "t.parquet.parts").exists()
    dry = run_cli("sweep", "big.yaml", "--dry-run", cwd=tmp_path)
    assert dry.returncode == 0 and "3,000 points of the quasi-static model (100 x 30)" in dry.stdout, dry.stdout


def test_no_silent_overwrite_through_the_cli(tmp_path: Path) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text("model: aerial\noptions: {end_mass: 2 g}\naxes:\n  tail.length: [7 cm, 9 cm]\n")
    first = run_cli("sweep", "s.yaml", "--out", "t.parquet", cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    assert "wrote t.parquet: 2 points" in first.stdout
    before = (tmp_path / "t.parquet").read_bytes()
    second = run_cli("sweep", "s.yaml", "--out", "t.parquet", cwd=tmp_path)
    assert_input_error(second, "--out", "t.parquet already exists", "--resume", "--force")
    assert (tmp_path / "t.parquet").read_bytes() == before
    forced = run_cli("sweep", "s.yaml", "--out", "t.parquet", "--force", "--json", cwd=tmp_path)
    assert forced.returncode == 0 and '"computed": 2' in forced.stdout, forced.stdout


KILL_SPEC = """
model: quasi-static
axes:
  tail.length: {from: 5 cm, to: 15 cm, num: 40}
  shell.offset: {from: 0 cm, to: 1 cm, num: 15}
"""


@pytest.mark.slow
def test_sigkill_mid_run_then_resume_equals_an_uninterrupted_run(tmp_path: Path) -> None:
    (tmp_path / "s.yaml").write_text(KILL_SPEC)  # 600 points, 60 chunks of 10
    full = run_cli("sweep", "s.yaml", "--out", "full.parquet", "--jobs", "1", "--chunk-size", "10", cwd=tmp_path)
    assert full.returncode == 0, full.stderr

    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "tailright",
            "sweep",
            "s.yaml",
            "--out",
            "t.parquet",
            "--jobs",
            "2",
            "--chunk-size",
            "10",
        ],
        cwd=tmp_path,
        env=cli_environment(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    parts = tmp_path / "t.parquet.parts"
    try:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and len(list(parts.glob("chunk-*.parquet"))) < 3:
            time.sleep(0.02)
        os.kill(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # the loky workers of the killed run
        except ProcessLookupError:
            pass
    saved = len(list(parts.glob("chunk-*.parquet")))
    assert proc.returncode == -signal.SIGKILL
    assert not (tmp_path / "t.parquet").exists(), "killed before the table was assembled"
    assert 3 <= saved < 60, saved

    plain = run_cli("sweep", "s.yaml", "--out", "t.parquet", "--jobs", "2", "--chunk-size", "10", cwd=tmp_path)
    assert_input_error(plain, "an interrupted run", "--resume")
    resumed = run_cli(
        "sweep", "s.yaml", "--out", "t.parquet", "--jobs", "2", "--chunk-size", "10", "--resume", cwd=tmp_path
    )
    assert resumed.returncode == 0, resumed.stderr
    assert "from checkpoints" in resumed.stdout, resumed.stdout
    table = data(tmp_path / "t.parquet")
    assert table.num_rows == 600 and len(set(table.column("point_id").to_pylist())) == 600
    assert table.equals(data(tmp_path / "full.parquet")), "resumed table differs from the uninterrupted run"
    assert not parts.exists()


def test_counts_of_one_are_singular(tmp_path: Path) -> None:
    (tmp_path / "one.yaml").write_text("model: quasi-static\naxes:\n  tail.length: [3 cm]\n")  # 3 cm: an error row
    dry = run_cli("sweep", "one.yaml", "--dry-run", cwd=tmp_path)
    assert dry.returncode == 0 and "1 point of the quasi-static model" in dry.stdout, dry.stdout
    ran = run_cli("sweep", "one.yaml", "--out", "t.parquet", cwd=tmp_path)
    assert ran.returncode == 0, ran.stderr
    assert "wrote t.parquet: 1 point, 1 error row in" in ran.stdout, ran.stdout
    again = run_cli("sweep", "one.yaml", "--out", "t.parquet", "--resume", cwd=tmp_path)
    assert "is already complete (1 point)" in again.stdout, again.stdout
    info = run_cli("table", "info", "t.parquet", cwd=tmp_path)
    assert "1 (1 error row)" in info.stdout, info.stdout
    same = run_cli("table", "check", "t.parquet", "t.parquet", cwd=tmp_path)
    assert "(1 row) matches" in same.stdout, same.stdout


def test_progress_bar_rate_is_the_json_points_per_second(tmp_path: Path) -> None:
    (tmp_path / "s.yaml").write_text(KILL_SPEC)  # 600 quasi-static points, in-process
    result = run_cli(
        "sweep", "s.yaml", "--out", "t.parquet", "--jobs", "1", "--chunk-size", "50", "--json", cwd=tmp_path
    )
    assert result.returncode == 0, result.stderr
    report = json.loads(result.stdout)
    [bar_rate] = re.findall(r"([\d,]+\.\d) pts/s", result.stderr.splitlines()[-1])
    bar = float(bar_rate.replace(",", ""))
    assert report["points_per_second"] == pytest.approx(report["computed"] / report["compute_seconds"], rel=2e-3)
    assert bar == pytest.approx(report["points_per_second"], rel=0.01, abs=0.1), (
        f"bar {bar} pts/s, --json {report['points_per_second']}: one definition, one number"
    )


SIGINT_SPEC = """
model: terrestrial
options: {solver: reference}
axes:
  tail.length: {from: 7 cm, to: 15 cm, num: 10}
  zip:
    surface.mu_body: [0.2, 0.4, 0.6, 0.8]
    surface.mu_tail: [0.2, 0.4, 0.6, 0.8]
"""
"""40 points of the reference solver (about 0.1 s each): chunks of one, seconds of work on two workers."""


@pytest.mark.slow
def test_ctrl_c_is_one_line_with_the_resume_command_and_no_joblib_warning(tmp_path: Path) -> None:
    (tmp_path / "s.yaml").write_text(SIGINT_SPEC)
    args = ["sweep", "s.yaml", "--out", "t.parquet", "--jobs", "2", "--chunk-size", "1"]
    parts = tmp_path / "t.parquet.parts"
    with sweep_at_first_checkpoint(tmp_path, args) as proc:
        os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole process group, workers too
        _, stderr = proc.communicate(timeout=60)
    saved = len(list(parts.glob("chunk-*.parquet")))
    assert proc.returncode == 130, stderr
    assert "Warning" not in stderr and "Traceback" not in stderr, stderr
    assert stderr.count("\n") == 1, f"expected one stderr line:\n{stderr}"
    assert stderr.startswith(f"interrupted: {saved} of 40 chunks saved in t.parquet.parts; to finish: "), stderr
    assert stderr.rstrip().endswith("tailright sweep s.yaml --out t.parquet --jobs 2 --chunk-size 1 --resume"), stderr
    assert 1 <= saved < 40 and not (tmp_path / "t.parquet").exists()
    resumed = run_cli(*args, "--resume", cwd=tmp_path)
    assert resumed.returncode == 0 and f"{saved} from checkpoints" in resumed.stdout, resumed.stderr


def _children(pid: int) -> list[int]:
    """The processes whose parent is ``pid`` (from /proc)."""
    kids = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if int(fields[1]) == pid:
            kids.append(int(stat.parent.name))
    return kids


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc to find the worker processes")
def test_the_workers_leave_ctrl_c_to_the_parent(tmp_path: Path) -> None:
    """SIGINT sent to the loky workers alone (as a Ctrl-C reaches them between tasks) stops nothing:
    the workers ignore it, the parent alone handles Ctrl-C, and the sweep ends as if untouched."""
    (tmp_path / "s.yaml").write_text(SIGINT_SPEC)
    args = ["sweep", "s.yaml", "--out", "t.parquet", "--jobs", "2", "--chunk-size", "1"]
    with sweep_at_first_checkpoint(tmp_path, args) as proc:
        workers = _children(proc.pid)
        assert workers, "no worker processes found"
        for _ in range(3):
            for pid in workers:
                try:
                    os.kill(pid, signal.SIGINT)
                except ProcessLookupError:
                    pass
            time.sleep(0.1)
        release(tmp_path)  # the sweep was held after its first checkpoint: the workers were alive throughout
        _, stderr = proc.communicate(timeout=120)
    assert proc.returncode == 0, stderr
    assert "Traceback" not in stderr and "KeyboardInterrupt" not in stderr, stderr
    table = pq.read_table(tmp_path / "t.parquet")
    assert table.num_rows == 40 and set(table.column("status").to_pylist()) == {"ok"}


def test_table_info_and_check(tmp_path: Path) -> None:
    spec = tmp_path / "s.yaml"
    spec.write_text("model: quasi-static\naxes:\n  tail.length: [7 cm, 9 cm, 11 cm]\n")
    for name in ("a", "b"):
        assert run_cli("sweep", "s.yaml", "--out", f"{name}.parquet", "--jobs", "1", cwd=tmp_path).returncode == 0
    info = run_cli("table", "info", "a.parquet", cwd=tmp_path)
    assert info.returncode == 0, info.stderr
    for fragment in ("quasi-static (quasi-static-1)", "s.yaml", "required_torque_mNm", "tail.length: [7 cm"):
        assert fragment in info.stdout, fragment
    assert "(0 error rows)" in info.stdout and "in-process (--jobs 1)" in info.stdout, info.stdout
    same = run_cli("table", "check", "a.parquet", "b.parquet", cwd=tmp_path)
    assert same.returncode == 0 and "same" in same.stdout and "(3 rows)" in same.stdout, same.stdout

    table = pq.read_table(tmp_path / "b.parquet")
    torque = table.column("required_torque_mNm").to_pylist()
    torque[1] += 0.01
    changed = table.set_column(table.schema.get_field_index("required_torque_mNm"), "required_torque_mNm", [torque])
    pq.write_table(changed.replace_schema_metadata(table.schema.metadata), tmp_path / "b.parquet")
    differs = run_cli("table", "check", "a.parquet", "b.parquet", cwd=tmp_path)
    assert differs.returncode == 1, differs.stdout
    assert "1 of 1 table differs" in differs.stderr, differs.stderr
    assert "1 differing cell" in differs.stdout and "differing cells" not in differs.stdout, differs.stdout
    assert "tail_length_cm=9.0" in differs.stdout, differs.stdout
    loose = run_cli("table", "check", "a.parquet", "b.parquet", "--tol", "required_torque_mNm=0.1", cwd=tmp_path)
    assert loose.returncode == 0, loose.stdout
    # another spec: the rows that have no counterpart are counted, and the note says why
    spec.write_text("model: quasi-static\naxes:\n  tail.length: [7 cm, 10 cm, 11 cm]\n")
    assert run_cli("sweep", "s.yaml", "--out", "c.parquet", "--jobs", "1", cwd=tmp_path).returncode == 0
    other = run_cli("table", "check", "c.parquet", "a.parquet", "--json", cwd=tmp_path)
    assert other.returncode == 1, other.stdout
    [result] = json.loads(other.stdout)
    assert (result["missing_rows"], result["extra_rows"]) == (1, 1), "9 cm only in a, 10 cm only in c"
    assert any("different specs" in note for note in result["notes"]), result["notes"]
    text = run_cli("table", "check", "c.parquet", "a.parquet", cwd=tmp_path).stdout
    for fragment in ("1 row only in the reference", "1 row only in the fresh table", "no such point", "note"):
        assert fragment in text, text
    not_a_table = run_cli("table", "info", "s.yaml", cwd=tmp_path)
    assert_input_error(not_a_table, "s.yaml", "not a Parquet file")


def test_committed_paper_tables_match_their_specs() -> None:
    """Every sweeps/*.yaml has its committed table, made from the same spec."""
    import json

    specs = sorted((ROOT / "sweeps").glob("*.yaml"))
    assert {p.stem for p in specs} >= {"fig4a", "fig4b", "fig6a", "fig6b", "table2"}
    from tailright.sweep.spec import load_spec

    for path in specs:
        table = path.with_suffix(".parquet")
        meta = json.loads(pq.read_schema(table).metadata[b"tailright"])
        assert meta["spec_fingerprint"] == load_spec(path).fingerprint(), f"{table.name} is stale: run make tables"
