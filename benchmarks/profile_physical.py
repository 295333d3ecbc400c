"""Where the physical maneuver's time goes (issue 23's profile): integration steps, right-hand-side
evaluations and wall time per phase, from the Python supervisor loop driving the compiled integrator
segment by segment (:func:`tailright.physics.hybrid.loop.supervise`, the same compiled functions as
:func:`~tailright.physics.hybrid.simulate_core`).

Phases of a run, by the supervisor's state at the start of each segment:

* ``push``    -- the tail swinging with the shell or tail on the ground, before the tail locks;
* ``flight``  -- no contact on the ground;
* ``landing`` -- after the lock (or the first impact), up to the outcome's decision;
* ``settling``-- after the decision, to rest.

Usage: ``python benchmarks/profile_physical.py [--count N] [--seed S] [--until decided|rest]``
"""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any

import numpy as np

PHASES = ("push", "flight", "landing", "settling")


def _designs(kind: str, count: int, seed: int) -> np.ndarray:
    """``grid``: ``count`` points drawn from the benchmark's tail length (5-15 cm) x uniform friction (0.1-0.9)
    grid on wood; ``random``: the verdict audit's random designs (slopes, pivots, legs, motors)."""
    import dataclasses
    import sys
    from pathlib import Path

    from tailright.physics.layout import Parameters, parameter_vector
    from tailright.profiles.load import load_robot, load_surface

    rng = np.random.default_rng(seed)
    if kind == "random":
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        from verdicts import random_designs  # type: ignore[import-not-found]

        return np.array([parameter_vector(p) for _, p in random_designs(count, seed)])
    base = Parameters.from_profiles(load_robot("velociroach"), load_surface("wood"))
    rows = []
    for _ in range(count):
        mu = float(rng.uniform(0.1, 0.9))
        p = dataclasses.replace(base, tail_length=float(rng.uniform(0.05, 0.15)), mu_body=mu, mu_tail=mu)
        rows.append(parameter_vector(p))
    return np.array(rows)


@dataclass
class Profile:
    """Per-phase counts and seconds of a set of runs (:func:`profile`)."""

    runs: int = 0
    steps: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    segments: dict[str, int] = field(default_factory=lambda: defaultdict(int))
    wall: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    sim_time: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    calls: dict[str, float] = field(default_factory=lambda: defaultdict(float))
    total: float = 0.0
    impacts: list[float] = field(default_factory=list)

    def segment(self, run: Any) -> tuple[int, int, float]:
        """One compiled segment, timed and counted under the phase the supervisor's state says."""
        from tailright.physics import kernels
        from tailright.physics.hybrid.loop import compiled_segment

        hs = run.hs
        if hs[kernels.H_DECISION] != 0.0:
            phase = "settling"
        elif hs[kernels.H_LOCKED] != 0.0 or hs[kernels.H_IMPACTS] > 0:
            phase = "landing"
        elif all(m == kernels.OFF for m in run.modes):
            phase = "flight"
        else:
            phase = "push"
        before, t0 = hs[kernels.H_STEPS], hs[kernels.H_TIME]
        start = time.perf_counter()
        out = compiled_segment(run)
        self.wall[phase] += time.perf_counter() - start
        self.steps[phase] += hs[kernels.H_STEPS] - before
        self.segments[phase] += 1
        self.sim_time[phase] += out[2] - t0
        return out

    def timed(self, name: str, function: Any, *args: Any) -> Any:
        start = time.perf_counter()
        out = function(*args)
        self.calls[name] += time.perf_counter() - start
        return out


def profile(prms: np.ndarray, opt: np.ndarray) -> Profile:
    """Run every design through the supervisor's loop (:func:`tailright.physics.hybrid.loop.supervise`'s steps),
    timing each compiled call."""
    from tailright.physics import kernels
    from tailright.physics.hybrid.loop import RunState
    from tailright.physics.hybrid.result import finish
    from tailright.physics.hybrid.state import CONTINUE, END, log_rows
    from tailright.physics.hybrid.state import start as begin
    from tailright.physics.hybrid.supervisor import after_segment, select

    out = Profile()
    for prm in prms:
        run = RunState(prm=prm, opt=opt, events=np.zeros((log_rows(opt), kernels.N_EVENT_LOG)))
        start = time.perf_counter()
        begin(run.prm, run.opt, run.table, run.z, run.hs, run.stats)
        state = (run.prm, run.opt, run.table, run.z, run.hs, run.modes, run.events)
        while out.timed("select", select, *state) == CONTINUE:
            status, fired, t = out.segment(run)
            if out.timed("after_segment", after_segment, *state, status, fired, t) == END:
                break
        out.timed("finish", finish, run.prm, run.opt, run.z, run.hs, run.modes, run.events, run.stats, run.result)
        out.total += time.perf_counter() - start
        out.runs += 1
        out.impacts.append(run.hs[kernels.H_IMPACTS])
    return out


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=60)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--until", default="decided")
    parser.add_argument("--designs", choices=("grid", "random"), default="grid")
    args = parser.parse_args()

    from tailright.physics.options import SimulationOptions, option_vector

    opt = option_vector(SimulationOptions(flight="physical", until=args.until))
    prms = _designs(args.designs, args.count, args.seed)
    profile(prms[:3], opt)  # loads the Python-called compiled functions from the cache
    p = profile(prms, opt)
    n = p.runs
    print(f"{n} {args.designs} runs, until={args.until}; per run:")
    print(f"{'phase':<10}{'segments':>10}{'steps':>10}{'rhs evals':>11}{'sim ms':>9}{'wall ms':>9}{'share':>8}")
    for phase in PHASES:
        print(
            f"{phase:<10}{p.segments[phase] / n:>10.1f}{p.steps[phase] / n:>10.1f}{7 * p.steps[phase] / n:>11.0f}"
            f"{1e3 * p.sim_time[phase] / n:>9.1f}{1e3 * p.wall[phase] / n:>9.3f}{p.wall[phase] / p.total:>8.1%}"
        )
    for name, seconds in p.calls.items():
        print(f"  {name}: {1e3 * seconds / n:.3f} ms per run ({seconds / p.total:.1%})")
    print(
        f"per run {1e3 * p.total / n:.3f} ms; steps {sum(p.steps.values()) / n:.0f};"
        f" impacts mean {np.mean(p.impacts):.1f}, max {np.max(p.impacts):.0f}"
    )


if __name__ == "__main__":
    main()
