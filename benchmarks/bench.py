"""tailright benchmarks (``make bench``): throughput, sweep wall time, memory, start-up, accuracy.

Prints one table and writes ``benchmarks/results.json`` (with the machine and versions) so
runs can be compared over time. Targets (issues 7 and 11) are printed beside the measurements;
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
    from tailright.physics import hybrid
    from tailright.physics.api import simulate_righting
    from tailright.physics.layout import Parameters, parameter_vector
    from tailright.physics.options import SimulationOptions, option_vector

    cases = fig6b_cases()
    options = SimulationOptions()
    prms = np.array([parameter_vector(Parameters.from_profiles(r, s)) for r, s in cases])
    batch = np.repeat(prms, copies, axis=0)
    opt = option_vector(options)
    hybrid.simulate_batch(batch[:2], opt)  # compile / load the cache
    core = _median_rate(lambda: hybrid.simulate_batch(batch, opt), len(batch), repeats)

    def api() -> None:
        for robot, surface in cases * max(1, copies // 4):
            simulate_righting(robot, surface, options)

    api_rate = _median_rate(api, len(cases) * max(1, copies // 4), repeats)
    # the physical maneuver (actuation, lock, impacts, landing and rest: ~0.5 s simulated instead of
    # ~0.2 s) on the same grid, a tenth of the copies; run after the paper rule, same process
    physical_opt = option_vector(SimulationOptions(flight="physical"))
    physical_batch = batch[: max(len(cases), len(batch) // 10)]
    hybrid.simulate_batch(physical_batch[:2], physical_opt)
    physical = _median_rate(lambda: hybrid.simulate_batch(physical_batch, physical_opt), len(physical_batch), repeats)
    return {
        "terrestrial_core_sims_per_s": core,
        "terrestrial_api_sims_per_s": api_rate,
        "terrestrial_physical_core_sims_per_s": physical,
    }


def terrestrial_accuracy() -> dict[str, float]:
    """Largest righting-time difference fast vs reference (rtol 1e-10) over Fig. 6b and Table II."""
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions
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


def _timed(cmd: list[str]) -> float:
    """Wall time (s) of a command in a fresh process."""
    start = time.perf_counter()
    subprocess.run(cmd, check=True, capture_output=True, text=True, cwd=ROOT)
    return time.perf_counter() - start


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


_WITH_RSS = (
    "import resource, sys\n"
    "from tailright.cli import main\n"
    "sys.argv = ['tailright', *sys.argv[1:]]\n"
    "try:\n    main()\n"
    "except SystemExit as e:\n    code = e.code\nelse:\n    code = 0\n"
    "own = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss\n"
    "workers = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss\n"
    "print('MAXRSS', own, workers, file=sys.stderr)\nsys.exit(code or 0)\n"
)
"""``python -c _WITH_RSS ARGS...`` runs ``tailright ARGS...`` (through ``cli.main``: the console
script's ``entry`` ends the process with ``os._exit`` before a last line could be printed) and
prints the peak RSS (KiB) of the process and of its largest child (the loky workers) as its last
stderr line."""


def _run_with_rss(args: list[str]) -> tuple[float, str, float, float]:
    """``tailright args``: wall time (s), stdout, and the peak RSS (MiB) of the process and of its largest child."""
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", _WITH_RSS, *args], capture_output=True, text=True, check=True, cwd=ROOT
    )
    wall = time.perf_counter() - start
    line = next(line for line in reversed(proc.stderr.splitlines()) if line.startswith("MAXRSS"))
    own, child = (int(v) / 1024 for v in line.split()[1:])
    return wall, proc.stdout, own, child


def _sweep(path: Path, table: Path, jobs: int) -> tuple[float, float, float]:
    """``tailright sweep`` in a fresh process: wall time, its own compute_seconds, peak RSS of its largest process."""
    wall, stdout, own, child = _run_with_rss(
        ["sweep", str(path), "--out", str(table), "--jobs", str(jobs), "--force", "--json"]
    )
    return wall, float(json.loads(stdout)["compute_seconds"]), max(own, child)


def sweep_wall_times(folder: Path, side: int, large_mus: int, repeats: int) -> dict[str, float]:
    """Terrestrial grids through ``tailright sweep`` with --jobs 1 and 2, start-up included.

    * ``side x side`` (10,000 points): the issue's grid. ``parallel_efficiency_2_jobs`` is
      wall(1 job) / (2 x wall(2 jobs)), everything included.
    * ``side/20 x side``: the same per-point work minus 95 % of the points, so the fixed cost
      of a run (interpreter, imports, spec, JIT cache load, worker start, assembly) can be told
      apart from the per-point cost. ``marginal_parallel_efficiency_2_jobs`` compares the
      per-point costs; ``startup_s_jobs1/2`` are the fixed costs.
    * ``side x large_mus`` (100,000 points): end-to-end efficiency once the fixed cost is small
      beside the work.

    The two smaller grids are run ``repeats`` times, alternating the job counts, and the median
    is kept (this VM's timings move by +-20 % between runs); the large grid runs once.
    """
    small_lengths = max(2, side // 20)
    grids = {
        "big": (_grid_spec(folder, "grid.yaml", side, side), side * side),
        "small": (_grid_spec(folder, "small.yaml", small_lengths, side), small_lengths * side),
        "large": (_grid_spec(folder, "large.yaml", side, large_mus), side * large_mus),
    }
    walls: dict[tuple[str, int], float] = {}
    computes: dict[tuple[str, int], float] = {}
    rss: dict[tuple[str, int], float] = {}
    for label, (path, _) in grids.items():
        runs: dict[int, list[tuple[float, float, float]]] = {1: [], 2: []}
        for _ in range(1 if label == "large" else repeats):
            for jobs in (1, 2):
                runs[jobs].append(_sweep(path, folder / f"{label}-{jobs}.parquet", jobs))
        for jobs, timings in runs.items():
            walls[label, jobs] = statistics.median(wall for wall, _, _ in timings)
            computes[label, jobs] = statistics.median(compute for _, compute, _ in timings)
            rss[label, jobs] = max(peak for _, _, peak in timings)
    n_big, n_small, n_large = (grids[k][1] for k in ("big", "small", "large"))
    out: dict[str, float] = {"grid_points": float(n_big)}
    out["grid_wall_s_jobs1"] = walls["big", 1]
    out["grid_wall_s_jobs2"] = walls["big", 2]
    out["grid_compute_s_jobs1"] = computes["big", 1]
    out["grid_compute_s_jobs2"] = computes["big", 2]
    out["grid_peak_rss_MiB_jobs1"] = rss["big", 1]
    out["grid_peak_rss_MiB_jobs2"] = rss["big", 2]
    out["parallel_efficiency_2_jobs"] = walls["big", 1] / (2 * walls["big", 2])
    out["grid_speedup_2_jobs"] = walls["big", 1] / walls["big", 2]
    marginal = {j: (walls["big", j] - walls["small", j]) / (n_big - n_small) for j in (1, 2)}
    for jobs in (1, 2):
        out[f"startup_s_jobs{jobs}"] = walls["small", jobs] - marginal[jobs] * n_small
    out["marginal_parallel_efficiency_2_jobs"] = marginal[1] / (2 * marginal[2]) if marginal[2] > 0 else float("nan")
    out["large_grid_points"] = float(n_large)
    out["large_grid_wall_s_jobs1"] = walls["large", 1]
    out["large_grid_wall_s_jobs2"] = walls["large", 2]
    out["large_parallel_efficiency_2_jobs"] = walls["large", 1] / (2 * walls["large", 2])
    out["large_grid_peak_rss_MiB_jobs1"] = rss["large", 1]
    out["large_grid_peak_rss_MiB_jobs2"] = rss["large", 2]
    return out


_STARTUP_PARTS = """
import json, sys, time
t0 = time.perf_counter()
import tailright.cli  # noqa: F401
t1 = time.perf_counter()
from tailright.sweep.spec import load_spec
spec = load_spec(sys.argv[1])
t2 = time.perf_counter()
from tailright.sweep.chunk import run_chunk
run_chunk(spec.resolver, spec.batch(0, 1))
t3 = time.perf_counter()
import pyarrow.parquet  # noqa: F401
t4 = time.perf_counter()
print(json.dumps({"cli": t1 - t0, "spec": t2 - t1, "first_point": t3 - t2, "pyarrow": t4 - t3}))
import gc
gc.freeze()  # as tailright.cli.entry does before the interpreter shuts down
"""


_KERNEL_SPLIT = """
import importlib.abc, importlib.machinery, json, resource, sys, time
kernel = [0.0]


class _WrapKernel(importlib.abc.MetaPathFinder):
    # times hybrid.simulate_batch_with_events once the module is imported, where the sweep imports it
    def find_spec(self, name, path, target=None):
        if name != "tailright.physics.hybrid":
            return None
        sys.meta_path.remove(self)
        spec = importlib.machinery.PathFinder.find_spec(name, path)
        run = spec.loader.exec_module

        def exec_module(module):
            run(module)
            batch = module.simulate_batch_with_events

            def timed(*args):
                start = time.process_time()
                try:
                    return batch(*args)
                finally:
                    kernel[0] += time.process_time() - start

            module.simulate_batch_with_events = timed

        spec.loader.exec_module = exec_module
        return spec


sys.meta_path.insert(0, _WrapKernel())
from tailright.cli import main
sys.argv = ["tailright", "sweep", sys.argv[1], "--out", sys.argv[2], "--jobs", "1", "--force", "--json"]
try:
    main()
except SystemExit:
    pass
usage = resource.getrusage(resource.RUSAGE_SELF)
print(json.dumps({"cpu": usage.ru_utime + usage.ru_stime, "kernel": kernel[0]}), file=sys.stderr)
"""
"""``python -c _KERNEL_SPLIT SPEC TABLE``: ``tailright sweep SPEC --jobs 1`` in this process, then (last stderr
line) its CPU time (start-up included) and the part spent inside the compiled batch."""


def sweep_cpu_split(folder: Path, side: int, repeats: int) -> dict[str, float]:
    """CPU time of the ``side x side`` terrestrial sweep at one job (fresh process, in-process run): all of
    it, the compiled kernels' (``hybrid.simulate_batch_with_events``), and the rest (start-up, points,
    profiles, decoding, tables, files): the part the sweep side owns (issue 11: <= 1 s for 10,000 points).
    CPU time, not wall time, so that the shared VM's load matters less; medians of ``repeats`` runs."""
    spec = _grid_spec(folder, "split.yaml", side, side)
    runs = []
    for _ in range(repeats):
        proc = subprocess.run(
            [sys.executable, "-c", _KERNEL_SPLIT, str(spec), str(folder / "split.parquet")],
            capture_output=True,
            text=True,
            check=True,
            cwd=ROOT,
        )
        runs.append(json.loads(proc.stderr.strip().splitlines()[-1]))
    cpu = statistics.median(r["cpu"] for r in runs)
    kernel = statistics.median(r["kernel"] for r in runs)
    rest = statistics.median(r["cpu"] - r["kernel"] for r in runs)
    return {"grid_cpu_s_jobs1": cpu, "grid_kernel_cpu_s_jobs1": kernel, "grid_nonkernel_cpu_s_jobs1": rest}


def startup_breakdown(folder: Path) -> dict[str, float]:
    """Where a sweep's fixed cost goes (one fresh process): CLI import, spec (YAML, pint), the first
    terrestrial point (numba import + loading the compiled solver from its disk cache), pyarrow."""
    spec = _grid_spec(folder, "one.yaml", 2, 2)
    start = time.perf_counter()
    proc = subprocess.run(
        [sys.executable, "-c", _STARTUP_PARTS, str(spec)], check=True, capture_output=True, text=True, cwd=ROOT
    )
    total = time.perf_counter() - start
    parts = json.loads(proc.stdout)
    out = {f"startup_{name}_s": value for name, value in parts.items()}
    out["startup_interpreter_and_exit_s"] = total - sum(parts.values())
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
    wall, _, own, _ = _run_with_rss(["sweep", str(spec), "--out", str(table), "--jobs", "1", "--force"])
    return {"stream_points": float(side * side), "stream_wall_s": wall, "stream_peak_rss_MiB": own}


def startup_times(repeats: int) -> dict[str, float]:
    """``tailright --help`` and ``tailright simulate`` (each a fresh process)."""
    helps = [_timed([*TAILRIGHT, "--help"]) for _ in range(repeats)]
    sims = [_timed([*TAILRIGHT, "simulate", "--json"]) for _ in range(repeats)]
    fast_sims = [_timed([*TAILRIGHT, "simulate", "--solver", "fast", "--json"]) for _ in range(repeats)]
    return {
        "help_s": statistics.median(helps),
        "simulate_s": statistics.median(sims),
        "simulate_fast_cached_s": statistics.median(fast_sims),
    }


def _grid_spec_with(folder: Path, name: str, side: int, options: str) -> Path:
    """The ``side x side`` tail length x uniform friction grid of :func:`_grid_spec` with ``options``."""
    text = _grid_spec(folder, name, side, side).read_text()
    return _write_spec(folder, name, text.replace("axes:\n", f"options: {{{options}}}\naxes:\n", 1))


def physical_sweeps(folder: Path, side: int, repeats: int) -> dict[str, float]:
    """Points per second of the ``side x side`` grid (10,000 points) through ``tailright sweep --jobs 1`` (fresh
    processes, start-up included), under the paper rule and the physical maneuver (``until: decided``, the
    default: a righted robot followed to rest for its settle time; ``until: outcome``: stopped once the outcome
    is proved), in one run, alternating; medians of ``repeats``. ``physical_outcome_to_paper_points`` is the
    issue's ratio (target >= 0.5)."""
    specs = {
        "paper": _grid_spec_with(folder, "paper.yaml", side, "flight: paper"),
        "physical": _grid_spec_with(folder, "physical.yaml", side, "flight: physical"),
        "physical_outcome": _grid_spec_with(folder, "outcome.yaml", side, "flight: physical, until: outcome"),
    }
    walls: dict[str, list[float]] = {name: [] for name in specs}
    for _ in range(repeats):
        for name, spec in specs.items():
            walls[name].append(_sweep(spec, folder / f"{name}.parquet", 1)[0])
    points = side * side
    rates = {name: points / statistics.median(times) for name, times in walls.items()}
    return {
        "sweep_paper_points_per_s": rates["paper"],
        "sweep_physical_points_per_s": rates["physical"],
        "sweep_physical_outcome_points_per_s": rates["physical_outcome"],
        "physical_to_paper_points": rates["physical"] / rates["paper"],
        "physical_outcome_to_paper_points": rates["physical_outcome"] / rates["paper"],
    }


_PYTHON_LOOP = "import time; t = time.perf_counter(); sum(range(10**8)); print(time.perf_counter() - t)"
"""The issue's yardstick of this machine's speed: a pure-Python ``sum(range(10**8))``."""


def cold_compile(folder: Path) -> dict[str, float]:
    """A new user's first run: the demo sweep (``sweeps/fig6b.yaml``) then a physical ``simulate`` with an empty
    numba cache (``NUMBA_CACHE_DIR`` a new folder: numba compiles the solver), beside the same two commands
    warm, and the pure-Python yardstick (:data:`_PYTHON_LOOP`); ``cold_first_run_over_python_loop`` is the
    issue's ratio (target <= 8)."""
    loop = min(float(subprocess.run([sys.executable, "-c", _PYTHON_LOOP], capture_output=True, text=True,
                                     check=True).stdout) for _ in range(3))  # fmt: skip
    cache = folder / "numba-cache"
    cache.mkdir()
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache)}
    commands = [
        [*TAILRIGHT, "sweep", str(ROOT / "sweeps" / "fig6b.yaml"), "--out", str(folder / "demo.parquet"), "--force"],
        [*TAILRIGHT, "simulate", "--flight", "physical", "--solver", "fast", "--json"],
    ]
    out: dict[str, float] = {"python_loop_s": loop}
    for label in ("cold", "warm"):
        start = time.perf_counter()
        for command in commands:
            subprocess.run(command, check=True, capture_output=True, text=True, cwd=ROOT, env=env)
        out[f"{label}_first_run_s"] = time.perf_counter() - start
    out["cold_first_run_over_python_loop"] = out["cold_first_run_s"] / loop
    return out


def test_suite_time() -> dict[str, float]:
    """Wall time of ``make test`` (the README's test command) in this checkout."""
    start = time.perf_counter()
    proc = subprocess.run(["make", "test"], capture_output=True, text=True, cwd=ROOT)
    if proc.returncode != 0:  # reported, not raised: the other measurements are kept
        print(proc.stdout[-3000:] + proc.stderr[-3000:], file=sys.stderr)
        return {"make_test_failed": 1.0}
    return {"make_test_s": time.perf_counter() - start}


TARGETS = {
    "terrestrial_core_sims_per_s": (">=", 3900.0),  # the hand-specialised core of b6691da on this VM
    "max_righting_time_diff_ms": ("<=", 0.1),
    "verdict_mismatches": ("<=", 0.0),
    "grid_wall_s_jobs1": ("<=", 4.0),
    "grid_wall_s_jobs2": ("<=", 3.5),
    "parallel_efficiency_2_jobs": (">=", 0.85),
    "grid_nonkernel_cpu_s_jobs1": ("<=", 1.0),  # everything but the compiled kernels, start-up included
    "grid_speedup_2_jobs": (">=", 1.6),  # issue 23
    "physical_outcome_to_paper_points": (">=", 0.5),  # issue 23
    "cold_first_run_over_python_loop": ("<=", 8.0),  # issue 23
    "stream_peak_rss_MiB": ("<", 1024.0),
    "help_s": ("<", 0.5),
    "simulate_s": ("<", 2.0),
}


SLOW_RESULTS = ("cold_first_run_over_python_loop", "make_test_s")
"""Results of the steps that take minutes (a cold compile, the whole test suite): not measured by ``--quick``
(nor ``make_test_s`` with ``--no-tests``); a record lists the ones it skipped."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="small sizes: check that the benchmark runs")
    parser.add_argument("--out", type=Path, default=ROOT / "benchmarks" / "results.json")
    parser.add_argument("--no-tests", action="store_true", help="skip timing `make test` (the full run times it)")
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
            (
                "10,000- and 100,000-point sweeps",
                lambda: sweep_wall_times(
                    folder, side=10 if quick else 100, large_mus=20 if quick else 1000, repeats=1 if quick else 3
                ),
            ),
            (
                "kernel / non-kernel CPU of the 10,000-point sweep",
                lambda: sweep_cpu_split(folder, side=10 if quick else 100, repeats=1 if quick else 3),
            ),
            ("start-up breakdown", lambda: startup_breakdown(folder)),
            ("1,000,000-point stream", lambda: streaming_memory(folder, points=400 if quick else 1_000_000)),
            ("start-up", lambda: startup_times(repeats=1 if quick else 5)),
            (
                "physical maneuver vs paper rule, 10,000-point sweeps",
                lambda: physical_sweeps(folder, side=10 if quick else 100, repeats=1 if quick else 3),
            ),
        ]
        if not quick:  # minutes each: a cold compile of the solver, the whole test suite
            steps.append(("cold first run (empty numba cache)", lambda: cold_compile(folder)))
            if not args.no_tests:
                steps.append(("make test", test_suite_time))
        for label, step in steps:
            print(f"... {label}", file=sys.stderr, flush=True)
            results.update(step())
    skipped = [key for key in SLOW_RESULTS if key not in results]
    record = {
        "results": results,
        "targets": {k: f"{op} {v:g}" for k, (op, v) in TARGETS.items() if k in results},
        "skipped": skipped,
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
