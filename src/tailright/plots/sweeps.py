"""Figures of a sweep table: the paper's Fig. 4a, 4b, 6a and 6b, the torque against slope, any heatmap.

Each function takes a sweep table (a pandas DataFrame) and returns a matplotlib ``Figure``; rows whose
``status`` is not ``ok`` are left out.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from numbers import Real
from typing import Any

from tailright.errors import TailrightInputError
from tailright.plots.figure import _new_figure, _ok_rows, _require_columns
from tailright.plots.labels import column_label


def _line_plot(
    table: Any,
    *,
    x: str,
    y: str,
    group: str | Sequence[str],
    group_label: Any,
    title: str,
    size: tuple[float, float] | None,
    ok_column: str | None = None,
) -> tuple[Any, Any]:
    """One line per value of ``group``; points where ``ok_column`` is false drawn hollow (and excluded)."""
    groups = [group] if isinstance(group, str) else list(group)
    _require_columns(table, [x, y, *groups], title)
    figure, ax = _new_figure(size)
    rows = _ok_rows(table)
    hollow_drawn = False
    for value, part in rows.groupby(group if isinstance(group, str) else groups, sort=True):
        part = part.sort_values(x)
        good = part if ok_column is None else part[part[ok_column].astype(bool)]
        (line,) = ax.plot(good[x], good[y], marker="o", linewidth=2, label=group_label(value))
        if ok_column is not None:
            bad = part[~part[ok_column].astype(bool)]
            if len(bad):
                ax.plot(
                    bad[x],
                    bad[y],
                    linestyle="none",
                    marker="o",
                    markerfacecolor="white",
                    markeredgecolor=line.get_color(),
                    markersize=8,
                )
                hollow_drawn = True
    if hollow_drawn and ok_column is not None:  # one legend entry for the hollow points, after the lines
        ax.plot(
            [],
            [],
            linestyle="none",
            marker="o",
            markerfacecolor="white",
            markeredgecolor="0.3",
            markersize=8,
            label=f"not {ok_column.replace('_', ' ')} (excluded)",
        )
    ax.set_xlabel(column_label(x))
    ax.set_ylabel(column_label(y))
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    return figure, ax


def fig4a_figure(
    table: Any,
    *,
    stall_torque_mNm: float | None = None,
    motor_label: str = "motor stall torque",
    size: tuple[float, float] | None = None,
) -> Any:
    """Fig. 4a: quasi-static required torque vs tail length, one line per mu, the motor's stall torque as a line."""
    figure, ax = _line_plot(
        table,
        x="tail_length_cm",
        y="required_torque_mNm",
        group="mu_tail" if "mu_tail" in table.columns else "mu_body",
        group_label=lambda mu: rf"$\mu$ = {mu:g}",
        title="Fig. 4a: torque for quasi-static righting vs tail length",
        size=size,
        ok_column="feasible" if "feasible" in table.columns else None,
    )
    if stall_torque_mNm is not None:
        ax.axhline(
            stall_torque_mNm,
            color="black",
            linestyle="--",
            linewidth=1.5,
            label=f"{motor_label}: {stall_torque_mNm:.1f} mN·m",
        )
    ax.set_ylim(bottom=0)
    ax.legend(loc="best")
    return figure


def fig4b_figure(table: Any, *, size: tuple[float, float] | None = None) -> Any:
    """Fig. 4b: quasi-static required torque vs shell height radius r_h, one line per shell offset h_c."""
    figure, ax = _line_plot(
        table,
        x="shell_minor_radius_cm",
        y="required_torque_mNm",
        group="shell_offset_cm",
        group_label=lambda h: f"$h_c$ = {h:g} cm",
        title="Fig. 4b: torque for quasi-static righting vs shell shape",
        size=size,
        ok_column="feasible" if "feasible" in table.columns else None,
    )
    ax.set_ylim(bottom=0)
    ax.legend(loc="best")
    return figure


def fig6a_figure(table: Any, *, size: tuple[float, float] | None = None) -> Any:
    """Fig. 6a: aerial righting time vs tail length, one line per tail end mass."""
    masses = {}
    if "end_mass_g" in table.columns:
        masses = dict(zip(table["end_mass_fraction"], table["end_mass_g"], strict=False))

    def label(fraction: float) -> str:
        grams = masses.get(fraction)
        return f"end mass {fraction:.1%}" + (f" ({grams:.1f} g)" if grams is not None else "")

    figure, ax = _line_plot(
        table,
        x="tail_length_cm",
        y="righting_time_ms",
        group="end_mass_fraction",
        group_label=label,
        title="Fig. 6a: aerial righting (inertial tail) vs tail length",
        size=size,
        ok_column="righted" if "righted" in table.columns else None,
    )
    ax.set_ylim(bottom=0)
    ax.legend(loc="best")
    return figure


def slope_figure(
    table: Any,
    *,
    stall_torque_mNm: float | None = None,
    motor_label: str = "motor stall torque",
    size: tuple[float, float] | None = None,
) -> Any:
    """Quasi-static required torque against slope, one line per surface.

    ``table`` is a quasi-static table with ``slope_deg``, ``required_torque_mNm``, ``feasible`` and
    ``shell_in_cone`` (a sweep over ``surface.slope``, or what ``tailright plot slope`` computes), grouped
    by ``surface`` when it has that column. The line is solid where the shell rolls (its force inside
    its friction cone) and dashed where it would slip; infeasible slopes (the tail stops reaching, a
    normal force turns negative) are left out. With the columns ``max_slope_deg`` and
    ``max_slope_in_cone_deg`` (option ``slope_limits``) each surface's limits are marked on its line.
    """
    import numpy as np

    x, y = "slope_deg", "required_torque_mNm"
    _require_columns(table, [x, y, "feasible", "shell_in_cone"], "the torque-against-slope figure")
    figure, ax = _new_figure(size)
    rows = _ok_rows(table)
    groups = rows.groupby("surface", sort=False) if "surface" in rows.columns else [("", rows)]
    marks = (("max_slope_deg", "o", "max slope (shell may slip)"), ("max_slope_in_cone_deg", "D", "max slope, rolling"))
    marked: set[str] = set()
    for name, part in groups:
        part = part[part["feasible"].astype(bool)].sort_values(x)
        slopes, torques = part[x].to_numpy(float), part[y].to_numpy(float)
        rolling = part["shell_in_cone"].to_numpy(bool)
        # dashed where the shell slips, including the neighbours of a slipping sample so the pieces join
        slipping = ~rolling.copy()
        slipping[1:] |= ~rolling[:-1]
        slipping[:-1] |= ~rolling[1:]
        (line,) = ax.plot(
            slopes,
            [t if r else math.nan for t, r in zip(torques, rolling, strict=True)],
            linewidth=2,
            label=str(name) or None,
        )
        ax.plot(
            slopes,
            [t if s else math.nan for t, s in zip(torques, slipping, strict=True)],
            linewidth=2,
            linestyle="--",
            color=line.get_color(),
        )
        for column, marker, label in marks:
            if column not in part.columns or part[column].isna().all() or not slopes.size:
                continue
            limit = float(part[column].dropna().iloc[0])
            if not slopes[0] <= limit <= slopes[-1]:
                continue
            at = float(np.interp(limit, slopes, torques))
            ax.plot(
                [limit],
                [at],
                linestyle="none",
                marker=marker,
                markersize=8,
                color=line.get_color(),
                markeredgecolor="black",
            )
            marked.add(label)
            ax.annotate(
                f"{limit:+.1f}°",
                xy=(limit, at),
                xytext=(5, -12),
                textcoords="offset points",
                fontsize=8,
                color=line.get_color(),
            )
    ax.plot([], [], color="0.3", linewidth=2, label="shell rolls (inside its cone)")
    ax.plot([], [], color="0.3", linewidth=2, linestyle="--", label="shell slips")
    for _, marker, label in marks:
        if label in marked:
            ax.plot(
                [], [], linestyle="none", marker=marker, markersize=8, color="0.6", markeredgecolor="black", label=label
            )
    if stall_torque_mNm is not None:
        ax.axhline(
            stall_torque_mNm,
            color="black",
            linestyle=":",
            linewidth=1.5,
            label=f"{motor_label}: {stall_torque_mNm:.1f} mN·m",
        )
    ax.axvline(0.0, color="0.6", linewidth=0.8)
    ax.set_xlabel(column_label(x))
    ax.set_ylabel(column_label(y))
    ax.set_title("Quasi-static torque for righting against slope")
    ax.grid(True, alpha=0.3)
    ax.set_ylim(bottom=0)
    ax.legend(loc="best", fontsize=8)
    return figure


def friction_label(mu_body: float | None, mu_tail: float | None) -> str:
    """``μ = 0.5`` when body and tail friction are equal (the paper's uniform mu), else both:
    ``μ_b = 0.4, μ_t = 0.5``; one of them alone when the other is unknown."""
    if mu_body is not None and mu_tail is not None and math.isclose(mu_body, mu_tail, rel_tol=1e-12, abs_tol=1e-15):
        return rf"$\mu$ = {mu_body:g}"
    parts = [rf"$\mu_{name}$ = {mu:g}" for name, mu in (("b", mu_body), ("t", mu_tail)) if mu is not None]
    return ", ".join(parts)


def fig6b_figure(
    table: Any,
    *,
    mu_body: float | None = None,
    mu_tail: float | None = None,
    size: tuple[float, float] | None = None,
) -> Any:
    """Fig. 6b: terrestrial righting time vs tail length, one line per friction; maneuvers that fail are marked.

    One line per ``(mu_body, mu_tail)`` pair of the table; a coefficient that is not a column
    (not swept) is the fixed ``mu_body``/``mu_tail`` given here (a sweep table's surface), so the
    legend says ``μ_b = 0.4, μ_t = 0.5`` when they differ and ``μ = 0.5`` when they are equal.
    """
    x, y = "tail_length_cm", "righting_time_ms"
    groups = [c for c in ("mu_body", "mu_tail") if c in table.columns]
    if not groups:
        _require_columns(table, [x, y, "mu_body"], "Fig. 6b")
    _require_columns(table, [x, y, *groups], "Fig. 6b")
    fixed = {"mu_body": mu_body, "mu_tail": mu_tail}

    def label(value: Any) -> str:
        swept = dict(zip(groups, value if isinstance(value, tuple) else (value,), strict=True))
        return friction_label(swept.get("mu_body", fixed["mu_body"]), swept.get("mu_tail", fixed["mu_tail"]))

    figure, ax = _line_plot(
        table,
        x=x,
        y=y,
        group=groups,
        group_label=label,
        title="Fig. 6b: terrestrial righting vs tail length",
        size=size,
    )
    rows = _ok_rows(table)
    failed = rows[rows[y].isna()] if "righted" not in rows.columns else rows[~rows["righted"].astype(bool)]
    ax.set_ylim(bottom=0)
    if len(failed):
        # a failure has no righting time: mark its tail length with a vertical band and a count,
        # never with a marker at some height that would read as a time
        reasons = sorted({str(r) for r in failed.get("reason", [])} - {"None", "nan"})
        failure_label = "not righted" + (f" ({', '.join(reasons)})" if reasons else "")
        counts = rows.groupby(x).size()
        for length, group_rows in failed.groupby(x):
            ax.axvline(length, color="crimson", linestyle=":", linewidth=1.5, label=failure_label)
            failure_label = "_nolegend_"
            ax.annotate(
                f"{len(group_rows)} of {counts[length]} $\\mu$\nnot righted",
                xy=(length, 0.5),
                xycoords=("data", "axes fraction"),
                xytext=(4, 0),
                textcoords="offset points",
                color="crimson",
                fontsize=8,
                va="center",
            )
    ax.legend(loc="best")
    return figure


def tick_labels(values: Sequence[Any], digits: int = 3) -> list[str]:
    """Labels of a heatmap's axis values: numbers to ``digits`` significant digits (``7.11`` for
    7.111111), more only where fewer would make two labels equal; other values as text."""
    values = list(values)
    numbers = [v for v in values if isinstance(v, Real) and not isinstance(v, bool)]
    if len(numbers) != len(values):
        return [str(v) for v in values]
    for precision in range(digits, 16):
        labels = [f"{float(v):.{precision}g}" for v in values]
        if len(set(labels)) == len(set(float(v) for v in values)):
            return labels
    return [repr(v) for v in values]


def heatmap_figure(
    table: Any,
    *,
    x: str,
    y: str,
    z: str,
    title: str | None = None,
    size: tuple[float, float] | None = None,
    annotate: bool | None = None,
) -> Any:
    """A heatmap of ``z`` over the two swept axes ``x`` and ``y`` (one cell per point; blank where missing)."""
    _require_columns(table, [x, y, z], "heatmap")
    rows = _ok_rows(table)
    try:
        grid = rows.pivot_table(index=y, columns=x, values=z, aggfunc="mean", dropna=False)
    except (TypeError, ValueError) as exc:
        raise TailrightInputError(f"cannot grid {z!r} over {x!r} and {y!r}: {exc}", source="table") from None
    if grid.empty:
        raise TailrightInputError(f"no numeric values of {z!r} to plot", source="table")
    import numpy as np

    figure, ax = _new_figure(size)
    values = grid.to_numpy(dtype=float)
    image = ax.imshow(np.ma.masked_invalid(values), origin="lower", aspect="auto", cmap="viridis")
    ax.set_xticks(range(len(grid.columns)), tick_labels(grid.columns))
    ax.set_yticks(range(len(grid.index)), tick_labels(grid.index))
    ax.set_xlabel(column_label(x))
    ax.set_ylabel(column_label(y))
    ax.set_title(title or f"{column_label(z)} over {column_label(x)} and {column_label(y)}")
    figure.colorbar(image, ax=ax, label=column_label(z))
    if annotate is None:
        annotate = values.size <= 150
    if annotate:
        finite = values[np.isfinite(values)]
        middle = float(finite.min() + finite.max()) / 2 if finite.size else 0.0
        for (i, j), value in np.ndenumerate(values):
            text = "—" if not math.isfinite(value) else f"{value:.3g}"
            color = "black" if math.isfinite(value) and value > middle else "white"
            ax.text(j, i, text, ha="center", va="center", fontsize=8, color=color if math.isfinite(value) else "gray")
    return figure
