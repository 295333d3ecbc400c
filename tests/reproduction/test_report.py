"""The committed reproduction report (report/README.md): its figures and captions, and its currency."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
REPORT = ROOT / "report" / "README.md"


def test_report_quotes_the_captions_and_embeds_the_figures() -> None:
    text = REPORT.read_text(encoding="utf-8")
    for name in ("fig5", "fig4a", "fig4b", "fig6a", "fig6b"):
        assert f"![{name}.png]({name}.png)" in text
        assert (REPORT.parent / f"{name}.png").is_file()
    assert "> Fig. 5. Tail-assisted self-righting dynamic simulation results on flat ground" in text
    assert sum(p.stat().st_size for p in REPORT.parent.glob("*.png")) < 500_000, "keep the committed PNGs small"


def test_committed_report_is_current(committed_report) -> None:
    """Regenerating the Markdown from the committed tables (``tailright reproduce --tables sweeps``, as
    ``make tables`` does from its fresh ones) gives the committed bytes (no time stamps)."""
    _, fresh = committed_report
    assert (fresh / "README.md").read_text(encoding="utf-8") == REPORT.read_text(encoding="utf-8"), (
        "report/README.md is stale: run `make tables`"
    )
