"""The report's "Success probability beside the experiments" section: a Monte-Carlo sweep per Table II surface."""

from __future__ import annotations

from pathlib import Path

from tailright.reproduction import load_tables
from tailright.reproduction.experiments import TABLE_II_EXPERIMENT
from tailright.reproduction.montecarlo import MC_FRICTION_SPREAD, monte_carlo_rows, monte_carlo_section

ROOT = Path(__file__).resolve().parents[2]
REPORT = ROOT / "report" / "README.md"


def test_monte_carlo_beside_the_experiments_has_every_surface_with_its_interval(tmp_path: Path) -> None:
    """Each Table II surface run as a Monte-Carlo sweep (few trials here): a success probability inside its
    Wilson interval, times ordered, the same assumptions stated for every surface."""
    rows = monte_carlo_rows(load_tables(ROOT / "sweeps")["table2"], tmp_path, trials=4)
    assert [r.surface for r in rows] == [name for name, *_ in TABLE_II_EXPERIMENT]
    for r in rows:
        assert r.trials == 4 and 0 <= r.model_successes <= 4
        assert r.probability == r.model_successes / 4
        assert r.ci_low <= r.probability <= r.ci_high
        if r.model_successes:
            assert r.time_p05 <= r.time_mean <= r.time_p95
    text = monte_carlo_section(rows)
    assert f"{MC_FRICTION_SPREAD:.0%} standard deviation" in text and text.count("\n| ") == 1 + len(rows)
    committed = REPORT.read_text(encoding="utf-8")
    assert "## Success probability beside the experiments" in committed
