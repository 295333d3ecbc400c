"""The contact-mode band above a trajectory plot: one coloured interval per mode, labelled where its label fits."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from tailright.plots.marks import mode_intervals

BAND_FONT = 7
"""Font size (pt) of the mode band's labels."""
CHARACTER_WIDTH = 0.62
"""A label character's mean width in ems (DejaVu Sans): what decides whether a label fits its interval."""


def band_labels(intervals: Sequence[tuple[float, float, str]], span: float, width_in: float) -> list[str | None]:
    """Each interval's label if it fits (``span``: the axis' time range, ``width_in``: its width in inches),
    else ``None``: short intervals (the first milliseconds, a slope's many switches) carry none, so no two
    labels overlap; the legend names every colour."""
    per_char = CHARACTER_WIDTH * BAND_FONT / 72.0  # inches
    shown: list[str | None] = []
    for start, end, label in intervals:
        room = (end - start) / span * width_in if span > 0 else 0.0
        shown.append(label if len(label) * per_char <= 0.9 * room else None)
    return shown


def _mode_band(band_ax: Any, figure: Any, t: Any, modes: Sequence[str]) -> None:
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    colors = plt.get_cmap("Pastel1").colors  # type: ignore[attr-defined]  # a ListedColormap: RGB triples
    palette: dict[str, Any] = {}
    intervals = mode_intervals(t, modes)
    span = float(t[-1] - t[0]) if len(t) else 0.0
    width_in = figure.get_size_inches()[0] * 0.85  # the axes' share of a constrained layout's width
    for (start, end, label), shown in zip(intervals, band_labels(intervals, span, width_in), strict=True):
        color = palette.setdefault(label, colors[len(palette) % len(colors)])
        band_ax.axvspan(start, end, color=color, ec="gray", lw=0.5)
        if shown is not None:
            band_ax.text((start + end) / 2, 0.5, shown, ha="center", va="center", fontsize=BAND_FONT, clip_on=True)
    handles = [Patch(facecolor=color, edgecolor="gray", label=label) for label, color in palette.items()]
    band_ax.legend(
        handles=handles, loc="upper center", bbox_to_anchor=(0.5, 0.0), ncols=3, fontsize=6, frameon=False,
        handlelength=1.2, columnspacing=1.0,
    )  # fmt: skip
