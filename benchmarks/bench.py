"""tailright benchmarks (``make bench``): throughput, sweep wall time, memory, start-up, accuracy.

Prints one table and writes ``benchmarks/results.json`` (with the machine and versions) so
runs can be compared over time. Targets (issue 7) are printed beside the measurements;
this script never fails on a missed target -- it reports it. ``--quick`` runs every
measurement at a small size (a smoke test of the script itself, used by the test suite).
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
TAILRIGHT = [sys.executable, "-m", "tailright"]


def _median_rate(run: Any, count: int, repeats: int) -> float:
    rates = []
    for _ in range(repeats):
        start = time.perf_counter()
        run()
        rates.append(count / (time.perf_counter() - start))
    return statistics.median(rates)


def fig6b_cases() -> list[tuple[Any, Any]]:
    """The Fig. 6b grid: tail length 5-15 cm x mu = mu_body = mu_tail 0.1-0.9 (30 points)."""
    from tailright.profiles.load import load_robot
    from tailright.profiles.schema import Surface

    robot = load_robot("velociroach")
    cases = []
    for length in np.linspace(0.05, 0.15, 6):
        tailed = dataclasses.replace(robot, tail=dataclasses.replace(robot.tail, length=float(length)))
        for mu in np.linspace(0.1, 0.9, 5):
            cases.append((tailed, Surface(f"mu {mu:.1f}", float(mu), float(mu))))
    return cases


def terrestrial_throughput(repeats: int, copies: int) -> dict[str, float]:
    """Simulations per second on one core (warm process), compiled batch and through the Python API."""
    from tailright.physics import fast
    from tailright.physics.dynamics import Parameters
    from tailright.physics.fast_api import option_vector, parameter_vector
    from tailright.physics.terrestrial import SimulationOptions, simulate_righting

    cases = fig6b_cases()
    options = SimulationOptions()
    prms = np.array([parameter_vector(Parameters.from_profiles(r, s)) for r, s in cases])
    batch = np.repeat(prms, copies, axis=0)
    opt = option_vector(options)
    fast.simulate_batch(batch[:2], opt)  # compile / load the cache
    core = _median_rate(lambda: fast.simulate_batch(batch, opt), len(batch), repeats)

    def api() -> None:
        for robot, surface in cases * max(1, copies // 4):
            simulate_righting(robot, surface, options)

    api_rate = _median_rate(api, len(cases) * max(1, copies // 4), repeats)
    return {"terrestrial_core_sims_per_s": core, "terrestrial_api_sims_per_s": api_rate}


def terrestrial_accuracy() -> dict[str, float]:
    """Largest righting-time difference fast vs reference (rtol 1e-10) over Fig. 6b and Table II."""
    from tailright.physics.terrestrial import SimulationOptions, simulate_righting
    from tailright.profiles.load import load_robot
    from tailright.profiles.schema import Surface

    robot = load_robot("velociroach")
    cases = [(r, s, 0.0) for r, s in fig6b_cases()]
    for mu_b, mu_t, slip in (
        (0.4, 0.5, 0),
        (0.3, 0.3, 0),
        (0.35, 0.45, 0),
        (0.25, 1, 0.125),
        (0.35, 1, 0.125),
        (0.35, 1.2, 0.125),
    ):
        cases.append((robot, Surface("table-ii", mu_b, mu_t), slip))
    worst = 0.0
    mismatches = 0
    for flight in ("paper", "ballistic"):
        for r, s, slip in cases:
            a = simulate_righting(r, s, SimulationOptions(flight=flight, initial_slip=slip))
            b = simulate_righting(r, s, SimulationOptions(flight=flight, initial_slip=slip, solver="reference"))
            if a.reason != b.reason:
                mismatches += 1
            elif a.righted:
                worst = max(worst, abs(a.righting_time - b.righting_time) * 1e3)
    return {
        "max_righting_time_diff_ms": worst,
        "verdict_mismatches": float(mismatches),
        "accuracy_cases": float(2 * len(cases)),
    }


def model_throughput(repeats: int, count: int) -> dict[str, float]:
    """Quasi-static and aerial evaluations per second on one core."""
    from tailright.physics.aerial import aerial_righting, end_mass_from_fraction
    from tailright.physics.quasistatic import quasi_static_torque
    from tailright.profiles.load import load_robot, load_surface

    robot, wood = load_robot("velociroach"), load_surface("wood")
    end_mass = end_mass_from_fraction(robot, 0.05)
    aerial = _median_rate(lambda: [aerial_righting(robot, end_mass) for _ in range(count)], count, repeats)
    qs_count = max(5, count // 50)
    quasi = _median_rate(lambda: [quasi_static_torque(robot, wood) for _ in range(qs_count)], qs_count, repeats)
    return {"aerial_evals_per_s": aerial, "quasi_static_evals_per_s": quasi}


def _timed(cmd: list[str], *, env: dict[str, str] | None = None) -> tuple[float, int]:
    """Wall time (s) and peak RSS (KiB) of the child process tree's largest process."""
    start = time.perf_counter()
    before = _children_maxrss()
    subprocess.run(cmd, check=True, capture_output=True, text=True, env=env, cwd=ROOT)
    wall = time.perf_counter() - start
    return wall, max(before, _children_maxrss())


def _children_maxrss() -> int:
    import resource

    return resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss


def _write_spec(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text)
    return path


def _grid_spec(folder: Path, name: str, lengths: int, mus: int) -> Path:
    return _write_spec(
        folder,
        name,
        f"""model: terrestrial
robot: velociroach
surface: wood
axes:
  tail.length: {{from: 5 cm, to: 15 cm, num: {lengths}}}
  zip:
    surface.mu_body: {{from: 0.1, to: 0.9, num: {mus}}}
    surface.mu_tail: {{from: 0.1, to: 0.9, num: {mus}}}
""",
    )


def sweep_wall_times(folder: Path, side: int) -> dict[str, float]:
    """A side x side terrestrial grid through ``tailright sweep`` with --jobs 1 and 2 (start-up included).

    Also a grid of a twentieth of the points, so that the fixed start-up can be told apart from
    the per-point cost: ``marginal_parallel_efficiency_2_jobs`` compares the per-point costs.
    """
    spec = _grid_spec(folder, "grid.yaml", side, side)
    small_lengths = max(2, side // 20)
    small = _grid_spec(folder, "small.yaml", small_lengths, side)
    n_big, n_small = side * side, small_lengths * side
    out: dict[str, float] = {"grid_points": float(n_big)}
    walls: dict[tuple[str, int], float] = {}
    for label, path in (("big", spec), ("small", small)):
        for jobs in (1, 2):
            table = folder / f"{label}-{jobs}.parquet"
            wall, _ = _timed([*TAILRIGHT, "sweep", str(path), "--out", str(table), "--jobs", str(jobs), "--force"])
            walls[label, jobs] = wall
    out["grid_wall_s_jobs1"] = walls["big", 1]
    out["grid_wall_s_jobs2"] = walls["big", 2]
    out["parallel_efficiency_2_jobs"] = walls["big", 1] / (2 * walls["big", 2])
    marginal_1 = walls["big", 1] - walls["small", 1]
    marginal_2 = walls["big", 2] - walls["small", 2]
    out["startup_s_jobs1"] = walls["small", 1] - marginal_1 * n_small / (n_big - n_small)
    out["marginal_parallel_efficiency_2_jobs"] = marginal_1 / (2 * marginal_2) if marginal_2 > 0 else float("nan")
    return out


def streaming_memory(folder: Path, points: int) -> dict[str, float]:
    """Peak RSS of an aerial sweep of ``points`` points streaming to Parquet (in-process, --jobs 1)."""
    side = round(points**0.5)
    spec = _write_spec(
        folder,
        "aerial.yaml",
        f"""model: aerial
robot: velociroach
axes:
  tail.length: {{from: 5 cm, to: 15 cm, num: {side}}}
  aerial.end_mass_fraction: {{from: 0.02, to: 0.12, num: {side}}}
""",
    )
    table = folder / "aerial.parquet"
    code = (
        "import resource, runpy, sys; sys.argv = ['tailright', 'sweep', sys.argv[1], '--out', sys.argv[2], "
        "'--jobs', '1', '--force']\n"
        "try:\n    runpy.run_module('tailright', run_name='__main__')\n"
        "except SystemExit as e:\n    code = e.code\nelse:\n    code = 0\n"
        "print('MAXRSS', resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)\nsys.exit(code or 0)\n"
    )
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", code, str(spec), str(table)], capture_output=True, text=True, check=True, cwd=ROOT
    )
    wall = time.perf_counter() - start
    rss_kib = int(next(line.split()[1] for line in proc.stdout.splitlines() if line.startswith("MAXRSS")))
    return {"stream_points": float(side * side), "stream_wall_s": wall, "stream_peak_rss_MiB": rss_kib / 1024}


def startup_times(repeats: int) -> dict[str, float]:
    """``tailright --help`` and ``tailright simulate`` (each a fresh process)."""
    helps = [_timed([*TAILRIGHT, "--help"])[0] for _ in range(repeats)]
    sims = [_timed([*TAILRIGHT, "simulate", "--json"])[0] for _ in range(repeats)]
    fast_sims = [_timed([*TAILRIGHT, "simulate", "--solver", "fast", "--json"])[0] for _ in range(repeats)]
    return {
        "help_s": statistics.median(helps),
        "simulate_s": statistics.median(sims),
        "simulate_fast_cached_s": statistics.median(fast_sims),
    }


TARGETS = {
    "terrestrial_core_sims_per_s": (">=", 2000.0),
    "max_righting_time_diff_ms": ("<=", 0.1),
    "verdict_mismatches": ("<=", 0.0),
    "grid_wall_s_jobs2": ("<", 10.0),
    "parallel_efficiency_2_jobs": (">=", 0.85),
    "stream_peak_rss_MiB": ("<", 1024.0),
    "help_s": ("<", 0.5),
    "simulate_s": ("<", 2.0),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="small sizes: check that the benchmark runs")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results.json")
    args = parser.parse_args()
    quick = args.quick
    results: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        steps = [
            (
                "terrestrial throughput",
                lambda: terrestrial_throughput(repeats=1 if quick else 5, copies=2 if quick else 100),
            ),
            ("fast vs reference", terrestrial_accuracy),
            ("quasi-static / aerial", lambda: model_throughput(repeats=1 if quick else 5, count=50 if quick else 5000)),
            ("10,000-point sweep", lambda: sweep_wall_times(folder, side=10 if quick else 100)),
            ("1,000,000-point stream", lambda: streaming_memory(folder, points=400 if quick else 1_000_000)),
            ("start-up", lambda: startup_times(repeats=1 if quick else 5)),
        ]
        for label, step in steps:
            print(f"... {label}", file=sys.stderr, flush=True)
            results.update(step())
    record = {
        "results": results,
        "targets": {k: f"{op} {v:g}" for k, (op, v) in TARGETS.items()},
        "quick": quick,
        "machine": {"cpus": os.cpu_count(), "platform": platform.platform(), "python": platform.python_version()},
        "date": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
    }
    try:
        import numba

        record["machine"]["numba"] = numba.__version__
    except ImportError:  # pragma: no cover
        pass
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps(record, indent=2) + "\n")
    width = max(len(k) for k in results)
    for key, value in results.items():
        target = TARGETS.get(key)
        verdict = ""
        if target is not None:
            op, bound = target
            ok = {">=": value >= bound, "<=": value <= bound, "<": value < bound}[op]
            verdict = f"  target {op} {bound:g}: {'met' if ok else 'MISSED'}"
        print(f"{key:<{width}}  {value:12.4g}{verdict}")
    print(f"written to {args.out}")


if __name__ == "__main__":
    main()
