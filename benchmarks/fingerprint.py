"""Bit-identity guard for refactors of the physics core (issue 22): record, then compare, raw result vectors.

``record FILE.npz`` runs a fixed family of maneuvers and stores their inputs (parameter vectors, option
vectors) with the raw result vectors and event logs; ``compare FILE.npz`` reruns the *stored inputs* with
the code of the checkout and reports every slot that is not bit-identical (NaN equals NaN). The family:

* ``--count`` random designs of the verdict audit (:mod:`benchmarks.verdicts`: slopes, pivots, legs,
  wood and tile), each under the physical maneuver (``until`` decided and rest) and the paper flight;
* the same designs driven by the swing and the reflex controllers from the 1-cell LiPo;
* a quarter of them on rough ground (the rocks' roughness, seeds 1..);
* the first 12 of each group through the reference (scipy) driver as well.

    python benchmarks/fingerprint.py record /tmp/before.npz --count 320
    python benchmarks/fingerprint.py compare /tmp/before.npz
"""

from __future__ import annotations

import argparse
import dataclasses
import sys
import time
from typing import Any

import numpy as np

sys.path.insert(0, str(__import__("pathlib").Path(__file__).resolve().parent))

GROUPS = ("physical", "physical-rest", "paper", "swing", "reflex", "rough")
REFERENCE_COUNT = 12


def _drive_parameters(controller: str) -> dict[str, float]:
    """The drive fields of Parameters for the paper robot with ``controller`` and the 1-cell LiPo."""
    from tailright.physics.motor import drive_of
    from tailright.profiles.load import load_robot
    from tailright.profiles.overrides import load_component
    from tailright.profiles.variants import with_component

    robot = load_robot("velociroach")
    robot = with_component(robot, "controller", load_component("controller", controller, None, source="fingerprint"))
    robot = with_component(robot, "battery", load_component("battery", "lipo-1s-300mah", None, source="fingerprint"))
    return dataclasses.asdict(drive_of(robot))


def cases(count: int, seed: int) -> list[tuple[str, Any, dict[str, Any]]]:
    """``(group, Parameters, SimulationOptions kwargs)`` of the whole family."""
    from verdicts import random_designs

    designs = [p for _, p in random_designs(count, seed)]
    out: list[tuple[str, Any, dict[str, Any]]] = []
    out += [("physical", p, {"flight": "physical"}) for p in designs]
    out += [("physical-rest", p, {"flight": "physical", "until": "rest", "max_time": 6.0}) for p in designs]
    out += [("paper", p, {"flight": "paper"}) for p in designs]
    for controller in ("swing", "reflex"):
        drive = _drive_parameters(controller)
        out += [(controller, dataclasses.replace(p, **drive), {"flight": "physical"}) for p in designs[: count // 2]]
    rough = [
        dataclasses.replace(p, roughness=2e-3, roughness_length=5e-3, terrain_seed=float(k + 1))
        for k, p in enumerate(designs[: count // 4])
    ]
    out += [("rough", p, {"flight": "physical"}) for p in rough]
    return out


def run_cases(items: list[tuple[str, Any, dict[str, Any]]]) -> dict[str, np.ndarray]:
    """Raw outputs of every case: fast batch per group, and the reference driver for the first few."""
    from tailright.physics import layout
    from tailright.physics.api import simulate_many, simulate_parameters
    from tailright.physics.options import SimulationOptions

    arrays: dict[str, np.ndarray] = {}
    for group in GROUPS:
        chosen = [(p, kw) for g, p, kw in items if g == group]
        if not chosen:
            continue
        options = SimulationOptions(**chosen[0][1])
        parameters = [p for p, _ in chosen]
        results, events = simulate_many(parameters, options)
        arrays[f"{group}/parameters"] = layout.parameter_matrix(parameters)
        arrays[f"{group}/results"] = results
        arrays[f"{group}/events"] = events
        reference = SimulationOptions(**{**chosen[0][1], "solver": "reference"})
        rows = []
        for p in parameters[:REFERENCE_COUNT]:
            r = simulate_parameters(p, reference).to_dict()
            rows.append([_number(r.get(key)) for key in sorted(r) if _is_scalar(r.get(key))])
        arrays[f"{group}/reference"] = np.array(rows, dtype=np.float64)
    return arrays


def _is_scalar(value: Any) -> bool:
    return value is None or isinstance(value, (bool, int, float, str))


def _number(value: Any) -> float:
    if value is None:
        return float("nan")
    if isinstance(value, str):
        return float(int.from_bytes(value.encode()[:6].ljust(6, b"\0"), "little"))
    return float(value)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("action", choices=("record", "compare"))
    parser.add_argument("file")
    parser.add_argument("--count", type=int, default=320)
    parser.add_argument("--seed", type=int, default=2222)
    args = parser.parse_args(argv)
    start = time.perf_counter()
    if args.action == "record":
        arrays = run_cases(cases(args.count, args.seed))
        np.savez_compressed(args.file, count=args.count, seed=args.seed, **arrays)
        total = sum(len(v) for k, v in arrays.items() if k.endswith("/results"))
        print(f"recorded {total} fast runs in {time.perf_counter() - start:.1f} s -> {args.file}")
        return 0
    stored = np.load(args.file)
    arrays = run_cases(cases(int(stored["count"]), int(stored["seed"])))
    bad = 0
    for key, value in arrays.items():
        old = stored[key]
        if old.shape != value.shape or not np.array_equal(old, value, equal_nan=True):
            rows = (
                np.nonzero(~np.all((old == value) | (np.isnan(old) & np.isnan(value)), axis=tuple(range(1, old.ndim))))[
                    0
                ]
                if old.shape == value.shape
                else "shape"
            )
            print(f"DIFFERS {key}: rows {rows}")
            bad += 1
    n = sum(len(v) for k, v in arrays.items() if k.endswith("/results"))
    print(f"compared {n} fast runs + reference subsets in {time.perf_counter() - start:.1f} s: "
          f"{'all bit-identical' if not bad else f'{bad} arrays differ'}")  # fmt: skip
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
