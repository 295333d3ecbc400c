"""The shipped optimisation examples do what their comments and the guide say."""

from __future__ import annotations

import sys
from pathlib import Path

import pandas as pd
import pytest

from tailright.cli import main

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_the_motor_work_example_has_a_front_that_trades(monkeypatch, capsys, tmp_path: Path) -> None:
    """``examples/optimize-work.yaml`` (the guide's shipped example): its Pareto front holds several designs,
    and along it the worst settle time rises as the mean motor work falls -- two objectives that trade, unlike
    issue 14's added mass, which is the same for every catalog motor."""
    out = tmp_path / "work.parquet"
    monkeypatch.setattr(
        sys, "argv", ["tailright", "optimize", str(ROOT / "examples" / "optimize-work.yaml"), "--out", str(out)]
    )
    main()
    table = pd.read_parquet(out)
    front = table[table["pareto"].fillna(False).astype(bool)].drop_duplicates(["tail_length_cm", "motor"])
    front = front.sort_values("worst_settle_time_ms")
    assert len(front) >= 3, front
    settle, work = front["worst_settle_time_ms"].to_numpy(), front["mean_motor_work_J"].to_numpy()
    assert (settle[1:] >= settle[:-1]).all() and (work[1:] <= work[:-1]).all(), front
    assert work[0] > 1.5 * work[-1] and settle[-1] > 2 * settle[0], "the ends of the front are far apart"
    assert table["feasible"].sum() > 100
    assert "Pareto front:" in capsys.readouterr().out
