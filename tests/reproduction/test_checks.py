"""The committed report's table of checks (report/README.md): every published number, its status."""

from __future__ import annotations

import itertools
import re
from pathlib import Path

import pytest

from tailright.reproduction.checks import EXPECTED_FAILURES

REPORT = Path(__file__).resolve().parents[2] / "report" / "README.md"

# (source, substring of the quantity, the paper's value as printed in the table)
PUBLISHED = [
    ("Fig. 5", "wood: righting time", "235.0 ms"),
    ("Fig. 5", "lose contact", "134.0 ms"),
    ("Fig. 5", "tail normal force, lowest", "31.0 % of weight"),
    ("Fig. 5", "tail normal force, highest", "39.0 % of weight"),
    ("Fig. 5", "shell normal force peak", "112.0 % of weight"),
    ("Fig. 5", "time of the shell normal force peak", "35.0 ms"),
    ("Fig. 5", "slip directions", "+E1 / −E1"),
    ("Table II", "wood", "235 ms"),
    ("Table II", "polystyrene", "217 ms"),
    ("Table II", "tile", "226 ms"),
    ("Table II", "low pile carpet*", "214* ms"),
    ("Table II", "high pile carpet*", "229* ms"),
    ("Table II", "fixed rocks*", "231* ms"),
    ("Table II", "loose rocks*", "231* ms"),
    ("Fig. 6b", "μ 0.3 → 0.7", "+90 ms"),
    ("Fig. 6b", "l_t 7 → 15 cm", "+37 ms"),
    ("Fig. 6b", "l_t 5 cm", "righted (plotted)"),
    ("Fig. 6a", "end mass 2.6 %", "223.0 ms"),
    ("Fig. 6a", "end mass 10.3 %", "146.0 ms"),
    ("Table III", "peak motor power", "0.57 W"),
    ("Fig. 4a", "increases with μ", "increases with μ"),
    ("Fig. 4a", "μ = 0:", "increases"),
    ("Fig. 4a", "μ = 1:", "decreases"),
    ("Fig. 4a", "μ = 0.5:", "minor effect"),
    ("Fig. 4a", "29.5 mN·m motor suffices at l_t 9 cm", "29.5 mN·m is enough"),
    ("Fig. 4b", "as r_h increases", "decreases"),
    ("Fig. 4b", "as h_c increases", "decreases"),
    ("Fig. 4b", "circle", "→ 0"),
]
COLUMNS = ["#", "source", "quantity", "paper", "tailright", "deviation", "tolerance", "status", "note"]


def parse_table(text: str) -> list[dict[str, str]]:
    """The checks table: the first run of table lines (the report's later sections have tables of their own)."""
    all_lines = text.splitlines()
    first = next(i for i, ln in enumerate(all_lines) if ln.startswith("| "))
    lines = [ln for ln in itertools.takewhile(lambda ln: ln.startswith("|"), all_lines[first:]) if ln.startswith("| ")]
    header = [c.strip() for c in lines[0].strip("|").split(" | ")]
    assert header == COLUMNS
    rows = []
    for line in lines[1:]:
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip()[1:-1])]
        rows.append(dict(zip(header, cells, strict=True)))
    return rows


@pytest.fixture(scope="module")
def rows() -> list[dict[str, str]]:
    return parse_table(REPORT.read_text(encoding="utf-8"))


@pytest.mark.parametrize(("source", "quantity", "paper"), PUBLISHED)
def test_report_has_a_row_for_every_published_number(rows, source: str, quantity: str, paper: str) -> None:
    matches = [r for r in rows if r["source"] == source and quantity in r["quantity"]]
    matches = [r for r in matches if r["quantity"] == quantity] or matches  # "peak" vs "time of the peak"
    assert len(matches) == 1, f"{source} / {quantity}: {len(matches)} rows"
    row = matches[0]
    assert row["paper"] == paper
    assert row["tailright"] and row["tolerance"], row
    assert row["status"].strip("*") in ("pass", "fail")


def test_only_the_known_failures_fail(rows) -> None:
    failed = [r for r in rows if r["status"].strip("*") == "fail"]
    assert len(failed) == len(EXPECTED_FAILURES) == 3
    assert all(r["note"].startswith("known") for r in failed)
    text = REPORT.read_text(encoding="utf-8")
    assert f"**{len(rows)} published numbers and trends: {len(rows) - 3} pass, 3 fail**" in text
    assert "shell lifts at t = 0" in text, "the 5 cm tail is reported honestly"


def test_numeric_rows_state_value_deviation_and_tolerance(rows) -> None:
    wood = next(r for r in rows if r["source"] == "Fig. 5" and "righting time" in r["quantity"])
    value = float(wood["tailright"].split()[0])
    assert wood["tolerance"] == "± 5 ms"
    assert float(wood["deviation"].split()[0]) == pytest.approx(value - 235, abs=0.051)
