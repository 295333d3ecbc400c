"""Verdict audit (issue 20): does the physical maneuver's outcome equal what the robot's final state says?

Draws random designs of the paper robot (stall torque 15-80 mN m, tail 5-15 cm, mu_body 0.2-0.7, mu_tail
0.3-1.2, slope -20..+20 deg, pivot +-1 cm in x and y, leg height 1.5-4 cm, wood or tile), runs each
twice with the compiled solver:

* as the product reports it (``until: decided``, ``max_time`` 3 s: the defaults);
* integrated on to rest, or to a long time limit (``until: rest``, ``max_time`` 10 s): the outcome read off
  the final state by what carries the weight.

and prints the agreement of (outcome, reason), the designs that differ, and where it cannot be decided.
With ``--json FILE`` it writes the per-design rows. ``--solver-only`` runs only the product's settings
(used to audit an older checkout: ``PYTHONPATH=old/src python benchmarks/verdicts.py --solver-only``).

    python benchmarks/verdicts.py --count 300 --seed 2026
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import math
import sys
import time
from typing import Any

import numpy as np


def random_designs(count: int, seed: int) -> list[tuple[str, Any]]:
    """``count`` (surface name, Parameters) of the issue's random design family, reproducible from ``seed``."""
    from tailright.physics.layout import Parameters
    from tailright.profiles.load import load_robot, load_surface

    robot = load_robot("velociroach")
    surfaces = {name: load_surface(name) for name in ("wood", "tile")}
    rng = np.random.default_rng(seed)
    designs: list[tuple[str, Any]] = []
    while len(designs) < count:
        name = str(rng.choice(list(surfaces)))
        base = Parameters.from_profiles(robot, surfaces[name])
        p = dataclasses.replace(
            base,
            stall_torque=float(rng.uniform(15e-3, 80e-3)),
            tail_length=float(rng.uniform(0.05, 0.15)),
            mu_body=float(rng.uniform(0.2, 0.7)),
            mu_tail=float(rng.uniform(0.3, 1.2)),
            slope=math.radians(float(rng.uniform(-20.0, 20.0))),
            pivot_x=float(rng.uniform(-0.01, 0.01)),
            pivot_y=float(rng.uniform(-0.01, 0.01)),
            leg_height=float(rng.uniform(0.015, 0.04)),
        )
        if p.tail_length > p.minor_radius + p.shell_offset + p.pivot_y:  # the tail reaches the ground (eq. 6)
            designs.append((name, p))
    return designs


def run(designs: list[tuple[str, Any]], **options: Any) -> list[dict[str, Any]]:
    """Each design's outcome, reason and times under ``SimulationOptions(flight="physical", **options)``."""
    from tailright.physics import layout
    from tailright.physics.api import simulate_many
    from tailright.physics.options import SimulationOptions

    simulation = SimulationOptions(flight="physical", **options)
    results, _ = simulate_many([p for _, p in designs], simulation)
    col = {name: i for i, name in enumerate(layout.RESULTS)}
    rows = []
    for (surface, p), r in zip(designs, results, strict=True):
        row = {
            "surface": surface,
            "stall_torque_mNm": p.stall_torque * 1e3,
            "tail_length_cm": p.tail_length * 1e2,
            "mu_body": p.mu_body,
            "mu_tail": p.mu_tail,
            "slope_deg": math.degrees(p.slope),
            "pivot_x_cm": p.pivot_x * 1e2,
            "pivot_y_cm": p.pivot_y * 1e2,
            "leg_height_cm": p.leg_height * 1e2,
            "outcome": layout.OUTCOMES[int(r[col["outcome"]])],
            "reason": layout.REASONS[int(r[col["reason"]])] if not r[col["righted"]] else None,
            "final_time_ms": float(r[col["final_time"]]) * 1e3,
        }
        for name in ("decided_time", "settle_time", "first_180_time", "turns"):
            if name in col:
                value = float(r[col[name]])
                row[name] = None if math.isnan(value) else value
        rows.append(row)
    return rows


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--count", type=int, default=300)
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--json", default=None, help="write the per-design rows here")
    parser.add_argument("--solver-only", action="store_true", help="only the product's settings (no rest run)")
    args = parser.parse_args(argv)
    designs = random_designs(args.count, args.seed)
    start = time.perf_counter()
    product = run(designs)
    print(f"{len(designs)} designs, product settings: {time.perf_counter() - start:.1f} s", file=sys.stderr)
    out: dict[str, Any] = {"seed": args.seed, "count": args.count, "product": product}
    if not args.solver_only:
        start = time.perf_counter()
        rest = run(designs, until="rest", max_time=10.0)
        print(f"integrated on to rest (10 s): {time.perf_counter() - start:.1f} s", file=sys.stderr)
        out["rest"] = rest
        differ = [
            (k, a, b)
            for k, (a, b) in enumerate(zip(product, rest, strict=True))
            if (a["outcome"], a["reason"]) != (b["outcome"], b["reason"])
        ]
        same = len(designs) - len(differ)
        print(f"agreement: {same}/{len(designs)} = {same / len(designs):.1%}")
        wrong_righted = [k for k, a, b in differ if a["outcome"] == "righted"]
        print(f"reported righted but not righted at rest: {len(wrong_righted)}")
        for k, a, b in differ:
            keys = ("surface", "slope_deg", "stall_torque_mNm", "tail_length_cm", "mu_body", "mu_tail")
            design = ", ".join(
                f"{key}={a[key]:.3g}" if isinstance(a[key], float) else f"{key}={a[key]}" for key in keys
            )
            print(f"  #{k}: {a['outcome']}/{a['reason']} vs at rest {b['outcome']}/{b['reason']} "
                  f"({b['final_time_ms']:.0f} ms)  {design}")  # fmt: skip
        undecided = [b for b in rest if b["outcome"] == "timeout" or b["reason"] == "tumbling"]
        print(f"not at rest after 10 s: {len(undecided)}")
    if args.json:
        with open(args.json, "w") as fh:
            json.dump(out, fh, indent=1)
    return 0


if __name__ == "__main__":
    sys.exit(main())
