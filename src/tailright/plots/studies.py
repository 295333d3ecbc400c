"""Figures of a design study: an optimisation's trials and Pareto front, Sobol' sensitivity indices."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from numbers import Real
from typing import Any

from tailright.errors import TailrightInputError
from tailright.plots.figure import DEFAULT_SIZE, _new_figure, _require_columns
from tailright.plots.labels import _LABELS, column_label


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
