"""Figures: the paper's Fig. 4, 5 and 6 layouts and a heatmap, from tables and trajectories.

Every function takes data (a pandas DataFrame: a sweep table or a trajectory frame from
:meth:`tailright.physics.results.Trajectory.to_pandas`) and returns a matplotlib
``Figure``; :func:`save_figure` writes it as PNG or SVG by the file's suffix. matplotlib is
an optional dependency (the ``plot`` extra), imported only here and only when a function
runs, always with the non-interactive Agg backend. Without it every function raises a
:class:`~tailright.errors.TailrightInputError` that says how to install it.

Physics stays out: the functions only read columns. Column names carry their units
(``tail_length_cm``, ``righting_time_ms``); :func:`column_label` turns them into axis labels.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from numbers import Real
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError

INSTALL_HINT = "plotting needs matplotlib: pip install 'tailright[plot]'"
FIGURE_SUFFIXES: tuple[str, ...] = (".png", ".svg")
DEFAULT_SIZE: tuple[float, float] = (8.0, 5.0)
"""Default figure size in inches; at :data:`DEFAULT_DPI` a PNG is 800 x 500 pixels."""
DEFAULT_DPI = 100

# Known columns: readable name and unit. Anything else: the suffix after the last "_" names the unit.
_LABELS: dict[str, str] = {
    "tail_length_cm": "tail length $l_t$ (cm)",
    "mu_body": r"body friction $\mu_b$",
    "mu_tail": r"tail friction $\mu_t$",
    "shell_minor_radius_cm": "shell height radius $r_h$ (cm)",
    "shell_major_radius_cm": "shell width radius $r_w$ (cm)",
    "shell_offset_cm": "shell offset $h_c$ (cm)",
    "required_torque_mNm": "required tail torque (mN·m)",
    "righting_time_ms": "righting time $t_r$ (ms)",
    "end_mass_fraction": "tail end mass (fraction of robot mass)",
    "end_mass_g": "tail end mass (g)",
    "motor_stall_torque_mNm": "motor stall torque (mN·m)",
    "initial_slip_cm_s": "initial slip (cm/s)",
    "contact_end_ms": "contact lost (ms)",
    "body_normal_peak": "shell normal force peak (× weight)",
    "slope_deg": r"slope $\alpha$ (°; > 0: righting uphill)",
}
_UNITS: dict[str, str] = {
    "cm": "cm",
    "ms": "ms",
    "mNm": "mN·m",
    "deg": "°",
    "gcm2": "g·cm²",
    "g": "g",
    "J": "J",
    "W": "W",
    "N": "N",
    "s": "s",
}


def require_matplotlib() -> Any:
    """Import matplotlib with the Agg backend, or raise the one-line install hint."""
    try:
        import matplotlib

        matplotlib.use("Agg", force=True)
        import matplotlib.pyplot  # registers the backend
    except ImportError:
        raise TailrightInputError(INSTALL_HINT) from None
    return matplotlib


def column_label(column: str) -> str:
    """An axis label with its unit for a table column: ``tail_length_cm`` -> ``tail length $l_t$ (cm)``."""
    if column in _LABELS:
        return _LABELS[column]
    if column.endswith("_cm_s"):
        return column[: -len("_cm_s")].replace("_", " ") + " (cm/s)"
    stem, _, unit = column.rpartition("_")
    if stem and unit in _UNITS:
        return f"{stem.replace('_', ' ')} ({_UNITS[unit]})"
    return column.replace("_", " ")


def save_figure(figure: Any, path: str | Path, *, dpi: int = DEFAULT_DPI) -> Path:
    """Write ``figure`` to ``path`` (``.png`` or ``.svg``), creating the folder; deterministic bytes."""
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in FIGURE_SUFFIXES:
        raise TailrightInputError(f"expected a .png or .svg file name, got {str(target)!r}", source="--out")
    target.parent.mkdir(parents=True, exist_ok=True)
    # No software version or date in the file: the same data give the same bytes.
    metadata: dict[str, Any] = {"Software": None} if suffix == ".png" else {"Date": None, "Creator": None}
    extra: dict[str, Any] = {"svg.hashsalt": "tailright"} if suffix == ".svg" else {}
    import matplotlib

    with matplotlib.rc_context(extra):
        figure.savefig(target, dpi=dpi, metadata=metadata)
    import matplotlib.pyplot as plt

    plt.close(figure)
    return target


def _new_figure(size: tuple[float, float] | None, nrows: int = 1, **kwargs: Any) -> tuple[Any, Any]:
    require_matplotlib()
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(nrows, 1, figsize=size or DEFAULT_SIZE, layout="constrained", **kwargs)
    return figure, axes


def _require_columns(table: Any, columns: Sequence[str], what: str) -> None:
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise TailrightInputError(
            f"{what} needs the column(s) {', '.join(missing)}; the table has {', '.join(map(str, table.columns))}",
            source="table",
        )


def _ok_rows(table: Any) -> Any:
    return table[table["status"] == "ok"] if "status" in table.columns else table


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
    legend_title: str | None = None,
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
    """Quasi-static required torque against slope, one line per surface (issue 13).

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
        label = "not righted" + (f" ({', '.join(reasons)})" if reasons else "")
        counts = rows.groupby(x).size()
        for length, group_rows in failed.groupby(x):
            ax.axvline(length, color="crimson", linestyle=":", linewidth=1.5, label=label)
            label = "_nolegend_"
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


# ----------------------------------------------------------------------------- Monte-Carlo sweeps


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


# ----------------------------------------------------------------------------- Fig. 5 (a trajectory)

_FORCE_SERIES: tuple[tuple[str, str, str, str], ...] = (
    ("body_force_E1_N", r"shell $F_b\cdot E_1$", "tab:blue", "--"),
    ("body_force_E2_N", r"shell $F_b\cdot E_2$", "tab:blue", "-"),
    ("tail_force_E1_N", r"tail $F_t\cdot E_1$", "tab:orange", "--"),
    ("tail_force_E2_N", r"tail $F_t\cdot E_2$", "tab:orange", "-"),
)


def mode_intervals(times: Sequence[float], labels: Sequence[str]) -> list[tuple[float, float, str]]:
    """Consecutive runs of equal labels as ``(start, end, label)``; each run ends where the next begins."""
    runs: list[tuple[float, float, str]] = []
    if len(times) == 0:
        return runs
    start = 0
    for k in range(1, len(labels) + 1):
        if k == len(labels) or labels[k] != labels[start]:
            end = times[k] if k < len(labels) else times[-1]
            runs.append((float(times[start]), float(end), str(labels[start])))
            start = k
    return runs


CONTACT_NAMES: dict[str, str] = {
    "body": "shell",
    "tail": "tail tip",
    "leg_minus": "leg −",
    "leg_plus": "leg +",
}
"""Readable names of the model's contacts (:data:`tailright.physics.layout.CONTACTS`)."""


@dataclass(frozen=True)
class ManeuverMark:
    """A moment of a maneuver worth marking on its plot or animation."""

    t_ms: float
    kind: str
    """``impact``, ``landing`` (the first impact of a leg), ``lock`` (the tail locks to the body),
    ``upright`` (the body first reaches 180 deg), ``decided`` (the outcome is decided), ``settled``."""
    label: str


def maneuver_marks(result: Mapping[str, Any] | None) -> list[ManeuverMark]:
    """The impacts, the tail lock, the landing, 180 deg, the decision and the rest of a maneuver, in time order.

    ``result`` is the JSON of ``tailright simulate --json`` (or the part of it a trajectory file
    records); keys it lacks (the paper's rule has no impacts, lock or decision) give no mark.
    """
    if not result:
        return []
    marks: list[ManeuverMark] = []
    landed = False
    for event in result.get("events") or ():
        # an impact is the switch into the "impact" label; its cause names the contact (leg_plus_touchdown)
        if event.get("after") != "impact":
            continue
        cause = str(event.get("cause", ""))
        contact = max((name for name in CONTACT_NAMES if cause.startswith(name + "_")), key=len, default=None)
        where = CONTACT_NAMES[contact] if contact is not None else cause.replace("_", " ")
        if contact is not None and contact.startswith("leg") and not landed:
            landed = True
            marks.append(ManeuverMark(float(event["t_ms"]), "landing", f"landing ({where})"))
        else:
            marks.append(ManeuverMark(float(event["t_ms"]), "impact", f"impact ({where})"))
    outcome = result.get("outcome")
    first = "first_180_ms" if result.get("first_180_ms") is not None else "righting_time_ms"
    for key, kind, label in (
        ("lock_time_ms", "lock", "tail locks"),
        (first, "upright", "180°"),
        ("decided_time_ms", "decided", f"decided: {str(outcome).replace('_', ' ')}" if outcome else "decided"),
        ("settle_time_ms", "settled", "at rest"),
    ):
        value = result.get(key)
        if value is not None and math.isfinite(float(value)):
            marks.append(ManeuverMark(float(value), kind, label))
    return sorted(marks, key=lambda m: m.t_ms)


_MARK_STYLE: dict[str, tuple[str, str]] = {
    "impact": ("0.45", "--"),
    "landing": ("tab:brown", "-"),
    "lock": ("tab:purple", "-."),
    "upright": ("tab:green", ":"),
    "decided": ("black", "-"),
    "settled": ("0.3", ":"),
}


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

    colors = plt.get_cmap("Pastel1").colors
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


def trajectory_figure(
    frame: Any,
    *,
    weight: float,
    title: str | None = None,
    size: tuple[float, float] | None = None,
    marks: Sequence[ManeuverMark] = (),
) -> Any:
    """Fig. 5 layout: contact modes, body and tail angle, contact forces / weight and motor torque vs time.

    ``frame`` is :meth:`Trajectory.to_pandas` output (``t_ms``, ``body_angle_deg``, ...,
    ``mode``, ``phase``); ``weight`` is the robot's m g in newtons. The interval without
    ground contact (``phase == "flight"``) is shaded in every panel. ``marks``
    (:func:`maneuver_marks`: impacts, the tail lock, the landing, the decision) are vertical
    lines through every panel, labelled in the angle panel. Any further contact-force columns
    the trajectory carries (``leg_minus_force_E2_N``: the legs of the physical maneuver) are
    drawn beside the shell's and the tail's.
    """
    needed = ["t_ms", "body_angle_deg", "tail_angle_deg", "motor_torque_mNm", "mode", "phase"]
    _require_columns(frame, needed + [c for c, *_ in _FORCE_SERIES], "the Fig. 5 plot")
    if not weight > 0:
        raise TailrightInputError(f"expected a positive robot weight, got {weight}", source="weight")
    require_matplotlib()
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(
        4,
        1,
        figsize=size or (8.0, 8.0),
        sharex=True,
        layout="constrained",
        gridspec_kw={"height_ratios": [0.55, 2, 2, 1.5]},
    )
    band_ax, angle_ax, force_ax, torque_ax = axes
    t = frame["t_ms"].to_numpy(dtype=float)
    modes = [str(m) for m in frame["mode"]]
    phases = [str(p) for p in frame["phase"]]

    # contact modes as bands: a label where it fits its interval, every colour in the legend below
    _mode_band(band_ax, figure, t, modes)
    band_ax.set_yticks([])
    band_ax.set_ylim(0, 1)
    band_ax.set_ylabel("mode", rotation=0, ha="right", va="center")
    band_ax.set_title(title or "Righting maneuver (Fig. 5 layout)")

    flights = [(s, e) for s, e, p in mode_intervals(t, phases) if p == "flight"]
    for ax in (angle_ax, force_ax, torque_ax):
        for start, end in flights:
            ax.axvspan(start, end, color="0.85", zorder=0)
        ax.grid(True, alpha=0.3)

    angle_ax.plot(t, frame["body_angle_deg"], label=r"body $\theta_b$", color="tab:green", linewidth=2)
    angle_ax.plot(t, frame["tail_angle_deg"], label=r"tail $\theta_t$", color="tab:purple", linewidth=2)
    angle_ax.set_ylabel("angle (°)")
    angles = frame[["body_angle_deg", "tail_angle_deg"]].to_numpy(dtype=float)
    low = min(-90, 45 * math.floor(float(angles.min()) / 45))
    high = max(180, 45 * math.ceil(float(angles.max()) / 45))
    angle_ax.set_yticks(range(low, high + 1, 45 if high - low <= 360 else 90))
    angle_ax.legend(loc="upper left", fontsize=9)

    for column, label, color, style in [*_FORCE_SERIES, *_extra_force_series(frame)]:
        force_ax.plot(
            t, frame[column].to_numpy(dtype=float) / weight, label=label, color=color, linestyle=style, linewidth=1.8
        )
    force_ax.axhline(0, color="black", linewidth=0.8)
    force_ax.set_ylabel("contact force (× weight)")
    force_ax.legend(loc="upper right", fontsize=9, ncols=2)

    torque_ax.plot(t, frame["motor_torque_mNm"], color="tab:red", linewidth=2, label=r"motor torque $\tau$")
    torque_ax.set_ylabel("motor torque (mN·m)")
    torque_ax.set_xlabel("time (ms)")
    if flights:
        start, end = flights[0]
        torque_ax.text(
            (start + end) / 2,
            0.5,
            "no ground contact",
            transform=torque_ax.get_xaxis_transform(),
            ha="center",
            va="center",
            fontsize=9,
            color="0.35",
        )
    # the marks' labels, rotated, need about their font's height of room: a mark closer than that to the
    # one labelled before it keeps its line but not its label (the lines' styles tell the kinds apart)
    room = 1.4 * 7 / 72.0 / (figure.get_size_inches()[0] * 0.85) * float(t[-1] - t[0])
    labelled = -math.inf
    for mark in marks:
        color, style = _MARK_STYLE.get(mark.kind, ("0.45", "--"))
        for ax in (angle_ax, force_ax, torque_ax):
            ax.axvline(mark.t_ms, color=color, linestyle=style, linewidth=1.0, zorder=1)
        if mark.t_ms - labelled < room:
            continue
        labelled = mark.t_ms
        angle_ax.text(
            mark.t_ms,
            0.98,
            f" {mark.label}",
            transform=angle_ax.get_xaxis_transform(),
            rotation=90,
            ha="right",
            va="top",
            fontsize=7,
            color=color,
        )
    torque_ax.set_xlim(t[0], t[-1])
    return figure


def _extra_force_series(frame: Any) -> list[tuple[str, str, str, str]]:
    """Force columns beyond the shell's and the tail's (the legs), as ``_FORCE_SERIES`` entries."""
    known = {column for column, *_ in _FORCE_SERIES}
    colors = ("tab:brown", "tab:pink", "tab:olive", "tab:cyan")
    series = []
    names = [c[: -len("_force_E2_N")] for c in frame.columns if c.endswith("_force_E2_N") and c not in known]
    for k, name in enumerate(names):
        label = CONTACT_NAMES.get(name, name.replace("_", " "))
        color = colors[k % len(colors)]
        if f"{name}_force_E1_N" in frame.columns:
            series.append((f"{name}_force_E1_N", f"{label} $E_1$", color, "--"))
        series.append((f"{name}_force_E2_N", f"{label} $E_2$", color, "-"))
    return series


__all__ = [
    "CONTACT_NAMES",
    "DEFAULT_DPI",
    "DEFAULT_SIZE",
    "FIGURE_SUFFIXES",
    "INSTALL_HINT",
    "ManeuverMark",
    "column_label",
    "fig4a_figure",
    "fig4b_figure",
    "fig6a_figure",
    "fig6b_figure",
    "friction_label",
    "heatmap_figure",
    "maneuver_marks",
    "mode_intervals",
    "require_matplotlib",
    "save_figure",
    "slope_figure",
    "tick_labels",
    "trajectory_figure",
]


# ----------------------------------------------------------------------------- an optimisation study


def pareto_figure(
    table: Any,
    objectives: Sequence[Mapping[str, str]],
    *,
    x: str | None = None,
    y: str | None = None,
    size: tuple[float, float] | None = None,
) -> Any:
    """A ``tailright optimize`` trial table: objective against objective, the Pareto front marked.

    ``objectives`` are the table metadata's (``column``, ``direction``). With two or more objectives,
    ``x`` and ``y`` (default: the first two objective columns) are plotted for every complete trial,
    infeasible trials grey, feasible ones blue, the front (the ``pareto`` column) red and joined in the
    order of ``x``. With one objective: the objective of each feasible trial by trial number, with the
    best so far as a line (the study's convergence) and the best trials red.
    """
    _require_columns(table, ["trial", "feasible", "pareto"], "plot pareto")
    columns = [str(o["column"]) for o in objectives]
    complete = table[table["state"] == "complete"] if "state" in table.columns else table
    figure, ax = _new_figure(size)
    feasible = complete[complete["feasible"].fillna(False).astype(bool)]
    front = complete[complete["pareto"].fillna(False).astype(bool)]
    if len(columns) >= 2 or (x is not None and y is not None):
        x = x or columns[0]
        y = y or columns[1]
        _require_columns(table, [x, y], "plot pareto")
        infeasible = complete[~complete["feasible"].fillna(False).astype(bool)]
        drawn = infeasible[infeasible[x].notna() & infeasible[y].notna()]
        # an infeasible trial may have no value of an objective (a time where the robot never righted): it
        # is counted, not drawn, and the legend says so
        missing = len(infeasible) - len(drawn)
        note = f"; {missing} without a value" if missing else ""
        ax.scatter(drawn[x], drawn[y], s=12, color="0.75", label=f"infeasible ({len(drawn)} drawn{note})")
        ax.scatter(feasible[x], feasible[y], s=14, color="tab:blue", label=f"feasible ({len(feasible)})")
        ordered = front.sort_values(x)
        ax.plot(
            ordered[x],
            ordered[y],
            "o-",
            color="tab:red",
            ms=6,
            drawstyle="steps-post",
            label=f"Pareto front ({len(front)})",
        )
        ax.set_xlabel(column_label(x))
        ax.set_ylabel(column_label(y))
        ax.set_title("trials of the study and their Pareto front")
    else:
        y = y or columns[0]
        _require_columns(table, [y], "plot pareto")
        direction = next((o["direction"] for o in objectives if o["column"] == y), "minimize")
        ordered = feasible.sort_values("trial")
        best = ordered[y].cummin() if direction == "minimize" else ordered[y].cummax()
        ax.scatter(ordered["trial"], ordered[y], s=14, color="tab:blue", label=f"feasible trials ({len(ordered)})")
        ax.plot(ordered["trial"], best, color="black", drawstyle="steps-post", label="best so far")
        ax.scatter(front["trial"], front[y], s=40, color="tab:red", zorder=3, label="best")
        ax.set_xlabel("trial")
        ax.set_ylabel(column_label(y))
        ax.set_title("feasible trials of the study and the best so far")
    ax.legend()
    ax.grid(True, alpha=0.3)
    return figure


def telemetry_figure(
    frame: Any,
    *,
    slope: float = 0.0,
    targets_deg: Sequence[float] = (),
    experiment_ms: float | None = None,
    title: str | None = None,
    size: tuple[float, float] | None = None,
    marks: Sequence[ManeuverMark] = (),
) -> Any:
    """Fig. 8/11 layout: the tail angle relative to the body with its reference and target lines, the body angle,
    the motor and battery voltages, the motor and battery currents, against time.

    ``frame`` is :meth:`Trajectory.to_pandas` output of a run with the electrical model (``voltage_V``,
    ``current_A``, ``terminal_voltage_V``, ``battery_current_A``, ``reference_deg``). The tail angle is drawn as
    the paper does (Fig. 8): relative to the body, clockwise from its initial angle, so the open-loop swing's
    target is +180 deg; ``targets_deg`` (the controller's targets in that convention: 180 for ``swing``,
    -30 and 210 for ``reflex``) are dashed lines. The intervals in which the robot is inverted (its leg side
    up, cos(theta_b - slope) > 0; the reflex swings only then) are shaded, as in Fig. 11. ``experiment_ms`` marks
    a measured righting time in the body-angle panel (Fig. 8: wood, 274 ms).
    """
    needed = [
        "t_ms",
        "body_angle_deg",
        "tail_angle_deg",
        "voltage_V",
        "current_A",
        "terminal_voltage_V",
        "battery_current_A",
        "reference_deg",
    ]
    missing = [c for c in needed if c not in frame.columns]
    if missing:
        raise TailrightInputError(
            "the telemetry plot needs a run with the tail drive's electrical model (--controller swing|reflex or "
            f"--battery NAME); this trajectory has no {', '.join(missing)}",
            source="telemetry",
        )
    require_matplotlib()
    import matplotlib.pyplot as plt
    import numpy as np

    figure, axes = plt.subplots(
        4,
        1,
        figsize=size or (8.0, 9.0),
        sharex=True,
        layout="constrained",
        gridspec_kw={"height_ratios": [2, 2, 1.3, 1.3]},
    )
    tail_ax, body_ax, volt_ax, amp_ax = axes
    t = frame["t_ms"].to_numpy(dtype=float)
    body = frame["body_angle_deg"].to_numpy(dtype=float)
    relative = frame["tail_angle_deg"].to_numpy(dtype=float) - body
    zero = float(relative[0]) if len(relative) else 0.0
    inverted = np.cos(np.radians(body) - slope) > 0.0
    shaded = False
    for start, end, state in mode_intervals(t, ["inverted" if flag else "upright" for flag in inverted]):
        if state == "inverted":
            for ax in axes:
                ax.axvspan(start, end, color="0.88", zorder=0, label=None if shaded else "robot inverted")
            shaded = True
    for ax in axes:
        ax.grid(True, alpha=0.3)
    for mark in marks:
        if mark.kind in ("upright", "decided", "settled"):
            color, style = _MARK_STYLE.get(mark.kind, ("0.5", ":"))
            for ax in axes:  # labelled once, in the body-angle panel's legend
                label = f"{mark.label} ({mark.t_ms:.0f} ms)" if ax is axes[1] else None
                ax.axvline(mark.t_ms, color=color, linestyle=style, linewidth=1, label=label)
    tail_ax.plot(t, zero - relative, color="tab:purple", linewidth=2, label="tail (relative to the body)")
    reference = frame["reference_deg"].to_numpy(dtype=float)
    if np.isfinite(reference).any():
        tail_ax.plot(t, zero - reference, color="black", linewidth=1, drawstyle="steps-post", label="reference")
    for target in targets_deg:
        tail_ax.axhline(target, color="black", linestyle="--", linewidth=0.8)
    tail_ax.set_ylabel("tail angle (°)\nclockwise from start")
    tail_ax.legend(loc="lower right", fontsize=8)
    tail_ax.set_title(title or "Tail telemetry (Fig. 8 / Fig. 11 layout)")
    body_ax.plot(t, body, color="tab:green", linewidth=2, label=r"body $\theta_b$")
    body_ax.axhline(180, color="tab:green", linestyle="--", linewidth=0.8)
    if experiment_ms is not None:
        body_ax.axvline(
            experiment_ms,
            color="tab:red",
            linestyle="-.",
            linewidth=1.2,
            label=f"experiment: 180° at {experiment_ms:g} ms",
        )
    body_ax.set_ylabel("body angle (°)")
    body_ax.legend(loc="lower right", fontsize=8)
    volt_ax.plot(t, frame["voltage_V"], color="tab:blue", label="motor voltage")
    volt_ax.plot(t, frame["terminal_voltage_V"], color="tab:orange", label="battery terminal voltage")
    volt_ax.set_ylabel("voltage (V)")
    volt_ax.legend(loc="lower right", fontsize=8)
    amp_ax.plot(t, frame["current_A"], color="tab:blue", label="motor current")
    amp_ax.plot(t, frame["battery_current_A"], color="tab:orange", label="battery current")
    amp_ax.set_ylabel("current (A)")
    amp_ax.set_xlabel("time (ms)")
    amp_ax.legend(loc="lower right", fontsize=8)
    return figure


def sensitivity_figure(result: Mapping[str, Any], *, size: tuple[float, float] | None = None) -> Any:
    """Sobol' indices (``tailright sensitivity --json``'s document): one panel per output, a pair of bars
    per parameter path (first-order ``S1`` and total ``ST``, their confidence half-widths as error bars),
    paths ranked by ``ST``. An output with undefined indices (constant over the design) says so."""
    outputs = result.get("outputs") if isinstance(result, Mapping) else None
    if not isinstance(outputs, Mapping) or not outputs:
        raise TailrightInputError(
            'expected {"outputs": {OUTPUT: {PATH: {"S1", "S1_conf", "ST", "ST_conf"}}}}', source="RESULT.json"
        )
    figure, axes = _new_figure(size or (DEFAULT_SIZE[0], 3.2 * len(outputs)), nrows=len(outputs), squeeze=False)
    for ax, (output, paths) in zip(axes[:, 0], outputs.items(), strict=True):

        def value(item: tuple[str, Mapping[str, Any]], key: str) -> float:
            number = item[1].get(key)
            return float(number) if isinstance(number, Real) else math.nan

        ranked = sorted(
            paths.items(), key=lambda item: -value(item, "ST") if math.isfinite(value(item, "ST")) else math.inf
        )
        names = [path for path, _ in ranked]
        positions = list(range(len(names)))
        if all(not math.isfinite(value(item, "ST")) for item in ranked):
            ax.text(
                0.5,
                0.5,
                f"{output}: constant over the design, no indices",
                ha="center",
                va="center",
                transform=ax.transAxes,
            )
            ax.set_title(output)
            ax.set_xticks([])
            ax.set_yticks([])
            continue
        for offset, key, color in ((-0.2, "S1", "tab:blue"), (0.2, "ST", "tab:orange")):
            heights = [value(item, key) for item in ranked]
            errors = [value(item, f"{key}_conf") for item in ranked]
            ax.bar(
                [p + offset for p in positions],
                [0.0 if math.isnan(h) else h for h in heights],
                width=0.4,
                yerr=[0.0 if math.isnan(e) else e for e in errors],
                capsize=3,
                color=color,
                label="first order $S_1$" if key == "S1" else "total $S_T$",
            )
        ax.set_xticks(positions, names)
        ax.axhline(0.0, color="0.3", linewidth=0.8)
        ax.set_ylabel("Sobol' index")
        ax.set_title(f"{output}: {column_label(output)}" if output in _LABELS else output)
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend()
    return figure
