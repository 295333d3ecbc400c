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

import numpy as np

PHASES = ("push", "flight", "landing", "settling")


def _designs(count: int, seed: int) -> np.ndarray:
    from benchmarks.bench import fig6b_cases  # type: ignore[import-not-found]

    from tailright.physics.layout import Parameters, parameter_vector

    rng = np.random.default_rng(seed)
    cases = fig6b_cases()
    rows = [parameter_vector(Parameters.from_profiles(*cases[k])) for k in rng.integers(0, len(cases), count)]
    return np.array(rows)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--count", type=int, default=60)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--until", default="decided")
    args = parser.parse_args()

    from tailright.physics import kernels
    from tailright.physics.hybrid import simulate_batch
    from tailright.physics.hybrid.loop import RunState, compiled_segment, supervise
    from tailright.physics.hybrid.state import log_rows
    from tailright.physics.options import SimulationOptions, option_vector

    opt = option_vector(SimulationOptions(flight="physical", until=args.until))
    prms = _designs(args.count, args.seed)
    simulate_batch(prms[:2], opt)
    steps: dict[str, float] = defaultdict(float)
    segments: dict[str, int] = defaultdict(int)
    wall: dict[str, float] = defaultdict(float)
    sim_time: dict[str, float] = defaultdict(float)
    supervisor_wall = 0.0
    impacts = []
    for prm in prms:
        events = np.zeros((log_rows(opt), kernels.N_EVENT_LOG))
        run = RunState(prm=prm, opt=opt, events=events)

        def timed(run: RunState) -> tuple[int, int, float]:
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
            wall[phase] += time.perf_counter() - start
            steps[phase] += hs[kernels.H_STEPS] - before
            segments[phase] += 1
            sim_time[phase] += out[2] - t0
            return out

        start = time.perf_counter()
        supervise(run, timed)
        supervisor_wall += time.perf_counter() - start
        impacts.append(run.hs[kernels.H_IMPACTS])
    total_steps = sum(steps.values())
    segment_wall = sum(wall.values())
    print(f"{args.count} runs, until={args.until}; per run:")
    print(f"{'phase':<10}{'segments':>10}{'steps':>10}{'rhs evals':>11}{'sim ms':>9}{'wall ms':>9}{'share':>8}")
    for phase in PHASES:
        n = args.count
        print(
            f"{phase:<10}{segments[phase] / n:>10.1f}{steps[phase] / n:>10.1f}{7 * steps[phase] / n:>11.0f}"
            f"{1e3 * sim_time[phase] / n:>9.1f}{1e3 * wall[phase] / n:>9.3f}{wall[phase] / supervisor_wall:>8.1%}"
        )
    print(
        f"supervisor (select, jumps, impacts, decisions): {1e3 * (supervisor_wall - segment_wall) / args.count:.3f} ms"
        f" per run ({(supervisor_wall - segment_wall) / supervisor_wall:.1%}); steps {total_steps / args.count:.0f};"
        f" impacts mean {np.mean(impacts):.1f}, max {np.max(impacts):.0f}"
    )


if __name__ == "__main__":
    main()
