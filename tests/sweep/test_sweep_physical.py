"""Sweep tables carry the physical maneuver's outputs as columns, named as in ``simulate --json``."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from tests.cli.helpers import run_cli

PHYSICAL_COLUMNS = ["outcome", "decided_time_ms", "settle_time_ms", "lock_time_ms", "impacts", "impact_loss_J"]


def _sweep(tmp_path: Path, body: str) -> pd.DataFrame:
    spec = tmp_path / "spec.yaml"
    spec.write_text("model: terrestrial\nrobot: velociroach\nsurface: wood\n" + body)
    out = tmp_path / "out.parquet"
    proc = run_cli("sweep", str(spec), "--out", str(out), "--jobs", "1")
    assert proc.returncode == 0, proc.stderr
    return pd.read_parquet(out)


@pytest.mark.slow
def test_options_flight_physical_writes_the_outcome_columns(tmp_path: Path) -> None:
    table = _sweep(tmp_path, "options: {flight: physical}\naxes:\n  tail.length: [5 cm, 9 cm]\n")
    for column in PHYSICAL_COLUMNS:
        assert column in table.columns, column
    by_length = table.set_index("tail_length_cm")
    # the paper robot rights on wood and settles; the 5 cm tail falls back (issue 11)
    assert by_length.loc[9.0, "outcome"] == "righted"
    assert by_length.loc[9.0, "settle_time_ms"] > by_length.loc[9.0, "righting_time_ms"]
    assert by_length.loc[5.0, "outcome"] == "not_righted"
    assert by_length.loc[5.0, "reason"] == "fell_back"
    assert (table["energy_residual_J"].abs() <= 1e-9).all()


@pytest.mark.slow
def test_a_flight_axis_adds_the_columns_and_leaves_paper_rows_empty(tmp_path: Path) -> None:
    table = _sweep(tmp_path, "axes:\n  options.flight: [paper, physical]\n  tail.length: [9 cm]\n")
    rows = table.set_index("flight")
    assert rows.loc["physical", "outcome"] == "righted"
    assert rows.loc["paper", "outcome"] is None
    assert rows.loc["paper", "righting_time_ms"] == pytest.approx(234.79, abs=0.01), "Table II wood: 235 ms"


@pytest.mark.slow
def test_paper_specs_keep_their_columns(tmp_path: Path) -> None:
    table = _sweep(tmp_path, "axes:\n  tail.length: [9 cm]\n")
    assert not set(PHYSICAL_COLUMNS) & set(table.columns)


@pytest.mark.slow
def test_swing_angle_is_a_sweep_option(tmp_path: Path) -> None:
    table = _sweep(tmp_path, "options: {flight: physical}\naxes:\n  options.swing_angle: [180 deg, 240 deg]\n")
    rows = table.set_index("swing_angle_deg")
    assert rows.loc[180.0, "outcome"] == "righted"
    # a longer swing keeps driving the tail well past the lock angle of the experiments
    assert rows.loc[240.0, "lock_time_ms"] > rows.loc[180.0, "lock_time_ms"]
    # it flips past its legs and comes to rest on the far shell edge and the tail tip swung 60 deg further
    assert rows.loc[240.0, "outcome"] == "not_righted" and rows.loc[240.0, "reason"] == "propped"
    assert rows.loc[240.0, "righting_time_ms"] != rows.loc[240.0, "righting_time_ms"]  # null: it did not right
    assert rows.loc[240.0, "first_180_ms"] > 0


def test_swing_angle_at_its_default_leaves_point_ids_unchanged() -> None:
    from tailright.sweep.models import MODELS

    model = MODELS["terrestrial"]
    options = model.resolve_options({})
    assert "swing_angle" not in model.canonical_options(options)
    assert model.canonical_options({**options, "swing_angle": 2.0})["swing_angle"] == 2.0
