"""The report's "Success probability beside the experiments" section: every Table II surface as a Monte-Carlo sweep."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tailright.reproduction.experiments import TABLE_II_EXPERIMENT

MC_FRICTION_SPREAD = 0.10
"""The Monte-Carlo beside the experiments: each friction coefficient normal about its Table II value with
this relative standard deviation (the paper gives its inclined-plane measurements without a spread; an
assumption, the same for every surface and both coefficients)."""
MC_TRIALS = 100
"""Trials per surface of the Monte-Carlo beside the experiments."""
MC_SEED = 2017
"""The seed of its draws (friction coefficients and, on the rough rocks, one terrain profile per trial)."""


@dataclass(frozen=True)
class MonteCarloRow:
    """One Table II surface under the stated input uncertainty: the model's success probability and times."""

    surface: str
    measured: float
    spread: float
    successes: int
    trials: int
    model_successes: int
    probability: float
    ci_low: float
    ci_high: float
    time_mean: float
    time_std: float
    time_p05: float
    time_p95: float


def monte_carlo_rows(table2: Any, work: Path, trials: int = MC_TRIALS) -> list[MonteCarloRow]:
    """Every Table II surface as a Monte-Carlo sweep (the ``uncertain:`` machinery, run in-process into ``work``):
    the physical maneuver, the experiments' drive (``swing`` from the LiPo), the table's initial slip, each
    friction coefficient normal with :data:`MC_FRICTION_SPREAD` relative spread, and on the rocks their assumed
    rough profile with a terrain seed drawn per trial. One set of assumptions for all surfaces."""
    import pandas as pd

    from tailright.profiles.load import load_surface
    from tailright.sweep.montecarlo import summary_path
    from tailright.sweep.run import run_sweep
    from tailright.sweep.spec import parse_spec

    slips = {str(r["surface"]): float(r.get("initial_slip_cm_s") or 0.0) for r in table2.to_dict("records")}
    out = []
    for name, measured, spread, successes in TABLE_II_EXPERIMENT:
        surface = load_surface(name)
        uncertain = {
            f"surface.{key}": {"dist": "normal", "mean": value, "std": MC_FRICTION_SPREAD * value}
            for key, value in (("mu_body", surface.mu_body), ("mu_tail", surface.mu_tail))
        }
        spec = parse_spec(
            {
                "model": "terrestrial",
                "robot": "velociroach",
                "surface": name,
                "set": {"controller": "swing"},
                "options": {"flight": "physical", "initial_slip": f"{slips.get(name, 0.0)} cm/s"},
                "uncertain": uncertain,
                "samples": trials,
                "seed": MC_SEED,
            },
            source=f"<report: Monte-Carlo on {name}>",
        )
        table = work / f"montecarlo-{name}.parquet"
        run_sweep(spec, table, jobs=1, force=True)
        row = pd.read_parquet(summary_path(table)).iloc[0]
        out.append(
            MonteCarloRow(
                name,
                measured,
                spread,
                successes,
                int(row["trials"]),
                int(row["successes"]),
                float(row["success_probability"]),
                float(row["success_ci_low"]),
                float(row["success_ci_high"]),
                float(row["righting_time_ms_mean"]),
                float(row["righting_time_ms_std"]),
                float(row["righting_time_ms_p05"]),
                float(row["righting_time_ms_p95"]),
            )
        )
    return out


def monte_carlo_section(rows: Sequence[MonteCarloRow]) -> str:
    """The report's "Success probability beside the experiments" section (Markdown)."""
    lines = [
        "## Success probability beside the experiments",
        "",
        f"Each Table II surface as a Monte-Carlo sweep of {rows[0].trials if rows else MC_TRIALS} trials "
        "(a sweep spec's `uncertain:` block, the Monte-Carlo tutorial of the docs): the physical maneuver with the "
        "experiments' drive (the `swing` PID from the LiPo), the table's initial slip, and one set of input "
        f"uncertainties for every surface, all assumed: each friction coefficient normal about its Table II value "
        f"with a {MC_FRICTION_SPREAD:.0%} standard deviation (the paper gives no spread of its inclined-plane "
        "measurements), and on fixed and loose rocks their assumed rough profiles (`configs/surfaces/paper.yaml`: "
        "0.4 cm and 0.6 cm RMS) with a terrain profile drawn per trial. The other surfaces are flat. Success is the "
        f"physical maneuver's `righted` outcome; times are among the successes. Seed {MC_SEED}.",
        "",
        "| surface | experiment: successes | model: success probability [95 % CI] | experiment: time (ms) "
        "| model: time mean ± sd (ms) | model: p05–p95 (ms) |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            "| "
            + " | ".join(
                (
                    r.surface.replace("-", " "),
                    f"{r.successes}/10",
                    f"{r.model_successes}/{r.trials} = {r.probability:.2f} [{r.ci_low:.2f}, {r.ci_high:.2f}]",
                    f"{r.measured:g} ± {r.spread:g}",
                    "—" if math.isnan(r.time_mean) else f"{r.time_mean:.1f} ± {r.time_std:.1f}",
                    "—" if math.isnan(r.time_p05) else f"{r.time_p05:.1f}–{r.time_p95:.1f}",
                )
            )
            + " |"
        )
    rough = [r for r in rows if r.surface in ("fixed-rocks", "loose-rocks")]
    spread_ratio = [r.spread / r.time_std for r in rough if r.time_std > 0]
    lines += [
        "",
        (
            "**What the model says, and does not.** Under these assumptions the model rights "
            + ", ".join(f"{r.surface.replace('-', ' ')} {r.probability:.0%}" for r in rows)
            + " of the time, against the experiments' "
            + ", ".join(f"{r.successes}/10" for r in rows)
            + ". "
            + (
                "On the rocks the measured spread of the righting time is "
                + " and ".join(f"{x:.0f}×" for x in spread_ratio)
                + " the model's: the assumed roughness and friction spread do not reproduce the experiments' scatter "
                '(the paper blames a tail that "can intermittently lose surface contact"; the model\'s tail tip does '
                "lose and regain contact on the profile, but the shell stays on the mean plane and the tail moves only "
                "in the roll plane). "
                if spread_ratio
                else ""
            )
            + "The assumptions are not fitted to the measurements; a larger assumed spread or roughness would widen "
            "the model's intervals, and only measured input spreads make the comparison a test."
        ),
    ]
    return "\n".join(lines)


__all__ = ["MC_FRICTION_SPREAD", "MC_SEED", "MC_TRIALS", "MonteCarloRow", "monte_carlo_rows", "monte_carlo_section"]
