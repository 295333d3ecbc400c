"""What the report reads and runs: the sweep tables, and the two maneuvers it simulates with trajectories."""

from __future__ import annotations

from pathlib import Path
from typing import Any

TABLE_NAMES: tuple[str, ...] = ("fig4a", "fig4b", "fig6a", "fig6b", "table2")
"""The sweep tables the report reads (``<name>.parquet``, made from ``sweeps/<name>.yaml``)."""


def load_tables(folder: str | Path) -> dict[str, Any]:
    """Read ``fig4a.parquet`` ... ``table2.parquet`` from ``folder``."""
    import pandas as pd

    from tailright.errors import TailrightInputError

    base = Path(folder)
    missing = [n for n in TABLE_NAMES if not (base / f"{n}.parquet").is_file()]
    if missing:
        raise TailrightInputError(
            f"missing table(s) {', '.join(f'{n}.parquet' for n in missing)} (make them with `make tables` or "
            "`tailright sweep sweeps/NAME.yaml`)",
            source=str(base),
        )
    return {n: pd.read_parquet(base / f"{n}.parquet") for n in TABLE_NAMES}


def run_tables(specs: str | Path, work: str | Path) -> dict[str, Any]:
    """Run ``specs/<name>.yaml`` for every table in-process (one job) into ``work`` and read them."""
    from tailright.errors import TailrightInputError
    from tailright.sweep.run import run_sweep
    from tailright.sweep.spec import load_spec

    base = Path(specs)
    for name in TABLE_NAMES:
        spec_file = base / f"{name}.yaml"
        if not spec_file.is_file():
            raise TailrightInputError(f"no sweep spec {name}.yaml here", source=str(base))
        run_sweep(load_spec(spec_file), Path(work) / f"{name}.parquet", jobs=1, force=True)
    return load_tables(work)


def wood_maneuver(robot: Any) -> Any:
    """The Fig. 5 maneuver: the robot on wood (μ_b 0.4, μ_t 0.5), from rest, with its trajectory."""
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions
    from tailright.profiles.schema import Surface

    wood = Surface(name="wood", mu_body=0.4, mu_tail=0.5, source="Casarez & Fearing, Table II")
    return simulate_righting(robot, wood, SimulationOptions(trajectory=True))


def swing_telemetry(robot: Any) -> Any:
    """The wood maneuver of Fig. 8 as the experiments ran it: the physical maneuver with the ``swing`` controller
    from its LiPo, with its trajectory."""
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions
    from tailright.profiles.load import load_controller, load_surface
    from tailright.profiles.variants import with_component

    swing = with_component(robot, "controller", load_controller("swing"))
    options = SimulationOptions(flight="physical", trajectory=True, max_time=0.4)
    return simulate_righting(swing, load_surface("wood"), options)


__all__ = ["TABLE_NAMES", "load_tables", "run_tables", "swing_telemetry", "wood_maneuver"]
