"""The report's "Simulation vs experiment" section (issue 12): Table II's measurements beside the simulations."""

from __future__ import annotations

from pathlib import Path

import pytest

from tailright.reproduction.experiments import TABLE_II_EXPERIMENT, UNIFORM_SURFACES

REPORT = Path(__file__).resolve().parents[2] / "report" / "README.md"


@pytest.fixture(scope="module")
def section() -> str:
    text = REPORT.read_text(encoding="utf-8")
    start = text.index("## Simulation vs experiment")
    return text[start : text.index("\n## ", start + 1)]  # up to the next section


def _rows(section: str) -> dict[str, list[str]]:
    table = [line for line in section.splitlines() if line.startswith("| ") and "±" in line]
    return {cells[0]: cells for cells in ([c.strip() for c in line.strip("|").split("|")] for line in table)}


def test_every_table_ii_surface_is_beside_its_measurement(section: str) -> None:
    rows = _rows(section)
    assert len(rows) == len(TABLE_II_EXPERIMENT) == 7
    for name, mean, spread, successes in TABLE_II_EXPERIMENT:
        cells = rows[name.replace("-", " ")]
        assert cells[2] == f"{mean:g} ± {spread:g}" and cells[3] == f"{successes}/10"
        assert cells[10] == "righted", f"the swing controller rights {name}"


def test_the_actuation_explains_part_of_the_uniform_surfaces_gap(section: str) -> None:
    """The paper: the simulation under-predicts by 39-47 ms on wood, polystyrene, low-pile carpet; the drive
    (swing PID from the LiPo) adds a positive amount below that gap, the same inputs on every surface."""
    rows = _rows(section)
    for name in UNIFORM_SURFACES:
        cells = rows[name.replace("-", " ")]
        paper, swing, gap, actuation = (float(cells[k]) for k in (4, 5, 6, 7))
        assert 39 <= gap <= 47.5, "the paper's 39-47 ms"
        assert 0 < actuation < gap and swing == pytest.approx(paper + actuation, abs=0.11)
    assert "How much of the gap the actuation explains" in section
    assert "does not fit" in section  # the unsourced resistance is not tuned to the experiments


def test_the_sensitivity_table_spans_the_unsourced_inputs(section: str) -> None:
    lines = [line for line in section.splitlines() if line.startswith("| 0") and "Ω" in line]
    assert [line.split("|")[1].strip() for line in lines] == ["0 Ω", "0.3 Ω", "0.6 Ω"]
    without = [float(c) for c in lines[0].strip("|").split("|")[1::2]]
    assert len(set(without)) == 1, "no series resistance: the stall current does not matter (eq. 19 exactly)"


def test_the_table2_calibration_example_is_the_reports_experiment_file() -> None:
    """``examples/calibration/table2-wood.yaml`` (what the section tells a reader to run) is the data the report's
    "Calibrated on wood" section fits."""
    import yaml

    from tailright.reproduction.calibration import table2_experiments

    example = Path(__file__).parents[2] / "examples" / "calibration" / "table2-wood.yaml"
    assert yaml.safe_load(example.read_text()) == table2_experiments()
