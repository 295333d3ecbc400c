"""``tailright plot``, ``animate`` and ``reproduce`` through the real command line (in-process and subprocess)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image
from typer.testing import CliRunner

from tailright.cli import app, main

from .helpers import run_cli

SWEEPS = Path(__file__).resolve().parents[2] / "sweeps"
runner = CliRunner()


def invoke(*args: str):
    result = runner.invoke(app, list(args))
    assert result.exit_code == 0, (result.output, result.exception)
    return result


@pytest.mark.parametrize(
    ("command", "table", "extra"),
    [
        ("fig4a", "fig4a", []),
        ("fig4b", "fig4b", []),
        ("fig6a", "fig6a", []),
        ("fig6b", "fig6b", []),
        ("heatmap", "fig4b", ["--x", "shell_minor_radius_cm", "--y", "shell_offset_cm", "--z", "required_torque_mNm"]),
    ],
)
def test_plot_from_a_committed_table_writes_an_image_of_the_right_size(tmp_path: Path, command, table, extra) -> None:
    out = tmp_path / f"{command}.png"
    invoke("plot", command, str(SWEEPS / f"{table}.parquet"), "--out", str(out), "--size", "6x4", "--dpi", "50", *extra)
    assert out.stat().st_size > 5_000
    with Image.open(out) as image:
        assert image.size == (300, 200)


def test_plot_svg_by_suffix(tmp_path: Path) -> None:
    out = tmp_path / "fig4a.svg"
    invoke("plot", "fig4a", str(SWEEPS / "fig4a.parquet"), "--out", str(out), "--motor", "pololu-hp-6v-30")
    text = out.read_text()
    assert text.lstrip().startswith("<?xml") and "pololu-hp-6v-30 stall torque" in text


def test_plot_trajectory_from_a_simulation_and_from_a_file(tmp_path: Path) -> None:
    traj = tmp_path / "traj.parquet"
    proc = run_cli("simulate", "-s", "tile", "--out", str(traj), "--json")
    assert proc.returncode == 0, proc.stderr
    for args, name in (
        (["--trajectory", str(traj)], "file.png"),
        (["-s", "polystyrene", "--set", "tail.length=12cm"], "run.png"),
    ):
        out = tmp_path / name
        invoke("plot", "trajectory", *args, "--out", str(out))
        with Image.open(out) as image:
            assert image.size == (800, 800)
        assert out.stat().st_size > 20_000


def test_animate_writes_one_frame_per_sampled_time(tmp_path: Path) -> None:
    out = tmp_path / "wood.gif"
    result = invoke("animate", "--out", str(out), "--frame-step", "25ms", "--fps", "8", "--dpi", "40")
    with Image.open(out) as gif:
        frames = gif.n_frames
    # 0, 25, ..., 225 ms and the last sample at 234.8 ms
    assert frames == 11
    assert f"({frames} frames at 8 fps)" in " ".join(result.output.split())


def test_bad_suffix_and_missing_table_are_one_line_errors(tmp_path: Path) -> None:
    for args in (
        ["plot", "fig6b", str(SWEEPS / "fig6b.parquet"), "--out", str(tmp_path / "x.jpg")],
        ["plot", "fig6b", str(tmp_path / "missing.parquet"), "--out", str(tmp_path / "x.png")],
        ["animate", "--out", str(tmp_path / "x.png")],
    ):
        proc = run_cli(*args)
        assert proc.returncode == 2, proc.stderr
        assert proc.stderr.startswith("error:") and proc.stderr.count("\n") == 1, proc.stderr


def test_without_matplotlib_the_cli_prints_the_install_hint(no_matplotlib, monkeypatch, capsys, tmp_path) -> None:
    monkeypatch.setattr(
        sys, "argv", ["tailright", "plot", "fig6a", str(SWEEPS / "fig6a.parquet"), "--out", str(tmp_path / "x.png")]
    )
    with pytest.raises(SystemExit) as info:
        main()
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert err == "error: plotting needs matplotlib: pip install 'tailright[plot]'\n"
    assert not (tmp_path / "x.png").exists()


def test_reproduce_from_the_committed_tables(committed_report) -> None:
    result, out = committed_report  # (tailright reproduce --out REPORT --tables sweeps --json: tests/conftest.py)
    summary = json.loads(result.stdout)
    assert summary["rows"] == 36 and summary["unexpected_failures"] == [], summary
    assert sorted(p.name for p in out.iterdir()) == [
        "README.md",
        "fig4a.png",
        "fig4b.png",
        "fig5.png",
        "fig6a.png",
        "fig6b.png",
        "fig8.png",
    ]
    for png in out.glob("*.png"):
        with Image.open(png) as image:
            assert image.size in ((800, 500), (800, 800), (800, 900)), png.name  # fig8: the telemetry layout


def test_cli_import_stays_light() -> None:
    code = "import sys, tailright.cli; print(sorted(m for m in ('matplotlib', 'numpy', 'PIL') if m in sys.modules))"
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.stdout.strip() == "[]", proc.stdout
