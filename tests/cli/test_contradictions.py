"""Options that contradict each other are refused (one line, exit 2) or noted, never silently ignored (issue 21).

In-process (``tailright.cli.main`` with ``sys.argv``): what is tested is the parsing and the refusal, not a
subprocess; nothing here simulates more than one maneuver."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from tailright.cli import main

SPEC = "model: quasi-static\naxes:\n  tail.length: [7 cm, 9 cm]\n"


def run(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    monkeypatch.setattr(sys, "argv", ["tailright", *args])
    monkeypatch.setenv("COLUMNS", "300")
    with pytest.raises(SystemExit) as info:
        main()
    captured = capsys.readouterr()
    return int(info.value.code or 0), captured.out, captured.err


@pytest.mark.parametrize(
    ("args", "key", "fragment"),
    [
        (["simulate", "--flight", "paper", "--swing-angle", "120deg"], "--swing-angle", "only under --flight physical"),
        (["simulate", "--until", "rest"], "--until", "only under --flight physical"),
        (["motor-size", "--rank-by", "battery_energy"], "--rank-by battery_energy", "add --battery"),
    ],
)
def test_simulate_and_motor_size_refuse_options_that_would_be_ignored(monkeypatch, capsys, args, key, fragment):
    code, _, err = run(monkeypatch, capsys, *args)
    assert code == 2 and err.count("\n") == 1, err
    assert err.startswith(f"error: {key}: ") and fragment in err, err


@pytest.mark.parametrize(
    ("extra", "key", "fragment"),
    [
        (["--resume", "--force"], "--force", "give --resume or --force, not both"),
        (["--chunk-size", "0"], "--chunk-size", "expected a positive chunk size, got 0"),
        (["--worker-timeout", "5"], "--worker-timeout", "needs --backend dask"),
    ],
)
def test_sweep_refuses_contradictory_options(monkeypatch, capsys, tmp_path: Path, extra, key, fragment):
    spec = tmp_path / "s.yaml"
    spec.write_text(SPEC)
    out = tmp_path / "t.parquet"
    code, _, err = run(monkeypatch, capsys, "sweep", str(spec), "--out", str(out), *extra)
    assert code == 2 and err.count("\n") == 1, err
    assert err.startswith(f"error: {key}: ") and fragment in err, err
    assert not out.exists() and not (tmp_path / "t.parquet.parts").exists(), "nothing written"


def test_a_terrain_seed_on_flat_ground_is_noted(monkeypatch, capsys):
    monkeypatch.setattr(sys, "argv", ["tailright", "simulate", "--terrain-seed", "3", "--json"])
    main()
    err = capsys.readouterr().err
    assert "note: --terrain-seed 3 has no effect: surface 'wood' is flat" in " ".join(err.split()), err


def test_the_swing_pids_step_is_taken_under_every_flight_rule(monkeypatch, capsys):
    # with the swing controller --swing-angle is the PID's reference step, which acts under the paper's rule too
    monkeypatch.setattr(sys, "argv", ["tailright", "simulate", "--controller", "swing", "--swing-angle", "170deg"])
    main()
    assert "error" not in capsys.readouterr().err
