"""The committed paper tables (``sweeps/*.parquet``) regenerated and compared as ``make check-tables`` does.

``tailright table check`` compares with :func:`~tailright.sweep.tables.compare_tables` (per-column
tolerances: 1e-6 by default, 1 us on ``*_ms`` columns); this test runs the same comparison inside
``make test``. Every committed spec is included: each takes 2-3 s once the solver is compiled (the
first physics test compiles it, a few minutes on a fresh checkout).
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tailright.sweep.run import run_sweep
from tailright.sweep.spec import load_spec
from tailright.sweep.tables import compare_tables

SWEEPS = Path(__file__).resolve().parents[2] / "sweeps"
GOLDEN = ("fig4a", "fig4b", "fig6a", "fig6b", "table2")
"""The specs regenerated here (all of ``sweeps/``; a costlier one would be left to ``make check-tables``)."""


def test_every_committed_table_is_regenerated_here() -> None:
    assert sorted(p.stem for p in SWEEPS.glob("*.parquet")) == sorted(GOLDEN)


@pytest.mark.slow
@pytest.mark.parametrize("name", GOLDEN)
def test_a_regenerated_table_matches_the_committed_one(name: str, tmp_path: Path) -> None:
    fresh = tmp_path / f"{name}.parquet"
    run_sweep(load_spec(SWEEPS / f"{name}.yaml"), fresh, jobs=1)
    result = compare_tables(fresh, SWEEPS / f"{name}.parquet")
    shown = [f"{d.point_id} {d.column}: fresh {d.fresh!r}, committed {d.reference!r}" for d in result.differences[:10]]
    assert result.ok, f"{name}: {result.problems + shown} (notes: {result.notes})"
    assert result.rows > 0
