"""Fill numba's on-disk cache with the compiled solver before anybody waits for it (``python -m
tailright.physics.warm``: ``make demo``, ``make test`` and the install step run it).

numba compiles a ``cache=True`` function the first time it is called with a new signature and keeps the
machine code on disk (``__pycache__`` beside the source, or ``$NUMBA_CACHE_DIR``); every later process loads
it in well under a second. Run here once, in one process, the compile is paid by the set-up step, not by the
user's first command, and parallel test workers start on a full cache instead of compiling the same
functions side by side. What it runs: one maneuver of the paper's robot under each flight model with the
compiled driver (``simulate``, ``motor-size``), the sweeps' compiled batch, and the reference driver's
compiled pieces (the supervisor's functions and the right-hand side, called from Python).
"""

from __future__ import annotations

import time


def warm(reference: bool = True) -> float:
    """Compile (or load) every compiled entry point the commands call; the seconds it took."""
    from tailright.physics.api import simulate_many, simulate_parameters
    from tailright.physics.layout import Parameters
    from tailright.physics.options import SimulationOptions
    from tailright.profiles.load import load_robot, load_surface

    started = time.perf_counter()
    p = Parameters.from_profiles(load_robot("velociroach"), load_surface("wood"))
    for flight in ("paper", "physical"):
        options = SimulationOptions(flight=flight)
        simulate_parameters(p, options)
        simulate_many([p], options)
        if reference:
            simulate_parameters(p, SimulationOptions(flight=flight, solver="reference", max_time=0.05))
    return time.perf_counter() - started


def main() -> None:
    seconds = warm()
    print(f"tailright: compiled solver ready ({seconds:.1f} s)")


if __name__ == "__main__":
    main()
