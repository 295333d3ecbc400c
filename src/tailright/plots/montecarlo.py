"""Figures of a Monte-Carlo sweep: the success probability per design point, a design point's trial histogram."""

from __future__ import annotations

from collections.abc import Sequence
from numbers import Real
from typing import Any

from tailright.errors import TailrightInputError
from tailright.plots.figure import _new_figure, _require_columns
from tailright.plots.labels import column_label
from tailright.plots.sweeps import heatmap_figure


def design_columns(summary: Any) -> list[str]:
    """A Monte-Carlo summary table's design columns: those between ``design_index`` and ``trials``."""
    _require_columns(summary, ["design_index", "trials", "success_probability"], "a Monte-Carlo summary plot")
    names = list(summary.columns)
    return names[names.index("design_index") + 1 : names.index("trials")]


def success_figure(
    summary: Any,
    *,
    x: str | None = None,
    y: str | None = None,
    title: str | None = None,
    size: tuple[float, float] | None = None,
) -> Any:
    """Success probability of a Monte-Carlo summary (``T.summary.parquet``): a heatmap over two design
    columns (``x``, ``y``), or over one (``x``) a line with the Wilson 95 % interval as error bars.

    Unset, ``x`` and ``y`` are the design columns that take more than one value, in table order.
    """
    varying = [c for c in design_columns(summary) if summary[c].nunique() > 1]
    if x is None:
        if len(varying) > 2:
            raise TailrightInputError(
                f"the designs vary over {', '.join(varying)}: choose --x (and --y)", source="table"
            )
        x, y = [*varying, None, None][:2]
    if y is not None:
        assert x is not None  # a y comes with an x: given, or the first of two varying columns
        return heatmap_figure(
            summary,
            x=x,
            y=y,
            z="success_probability",
            size=size,
            title=title or f"success probability over {column_label(x)} and {column_label(y)}",
        )
    figure, ax = _new_figure(size)
    rows = summary.sort_values(x) if x is not None else summary
    where = rows[x].to_numpy() if x is not None else range(len(rows))
    p = rows["success_probability"].to_numpy(dtype=float)
    low, high = rows["success_ci_low"].to_numpy(dtype=float), rows["success_ci_high"].to_numpy(dtype=float)
    ax.errorbar(where, p, yerr=[p - low, high - p], fmt="o-", capsize=4, label="success probability (Wilson 95 %)")
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel(column_label(x) if x is not None else "design point")
    ax.set_ylabel("success probability")
    trials = sorted(set(rows["trials"].tolist()))
    ax.set_title(title or f"success probability, {'/'.join(map(str, trials))} trials per design point")
    ax.legend(loc="lower right")
    return figure


def histogram_figure(
    trials: Any,
    *,
    design: str,
    column: str = "righting_time_ms",
    bins: int = 20,
    title: str | None = None,
    size: tuple[float, float] | None = None,
    design_columns: Sequence[str] = (),
) -> Any:
    """A histogram of ``column`` over the successful trials of one design point of a Monte-Carlo trial
    table (``design``: its ``design_id``, or its ``design_index`` as a number); the title gives the
    point's ``design_columns`` (the metadata's ``montecarlo.design_columns``)."""
    _require_columns(trials, ["design_id", "design_index", "success", column], "a trial histogram")
    chosen = trials[trials["design_id"] == design]
    if chosen.empty and design.isdigit():
        chosen = trials[trials["design_index"] == int(design)]
    if chosen.empty:
        raise TailrightInputError(
            f"no design point {design!r}: give a design_id or a design_index "
            f"(0 to {int(trials['design_index'].max())})",
            source="--design",
        )
    won = chosen[chosen["success"].fillna(False).astype(bool)]
    values = won[column].dropna().to_numpy(dtype=float)
    figure, ax = _new_figure(size)
    if values.size:
        ax.hist(values, bins=bins, color="tab:blue", edgecolor="white")
    ax.set_xlabel(column_label(column))
    ax.set_ylabel("trials")
    inputs = ", ".join(
        f"{column_label(c)} {chosen[c].iloc[0]:g}"
        if isinstance(chosen[c].iloc[0], Real)
        else f"{c} {chosen[c].iloc[0]}"
        for c in design_columns
        if c in chosen.columns
    )
    where = f" ({inputs})" if inputs else ""
    ax.set_title(title or f"design {chosen['design_index'].iloc[0]}{where}: {len(won)} of {len(chosen)} trials righted")
    return figure
