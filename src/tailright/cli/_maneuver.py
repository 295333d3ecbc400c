"""Options shared by ``tailright plot trajectory`` and ``tailright animate``: a trajectory from a file or a run."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from tailright.cli.simulate import Flight

TrajectoryOpt = Annotated[
    Path | None,
    typer.Option(
        "--trajectory",
        "-t",
        metavar="FILE.parquet",
        help="A trajectory written by `tailright simulate --out`; without it the maneuver is simulated. "
        "--robot/--set still give the geometry and weight used to draw it.",
    ),
]
FlightOpt = Annotated[
    Flight,
    typer.Option("--flight", help="Flight model when simulating: paper (default) or ballistic."),
]
InitialSlipOpt = Annotated[
    str,
    typer.Option(
        "--initial-slip",
        metavar="VELOCITY",
        help="Initial horizontal body velocity when simulating (the paper used 12.5cm/s on carpet and rocks).",
    ),
]


def maneuver_frame(
    trajectory: Path | None,
    robot: str,
    surface: str,
    sets: list[str] | None,
    profiles: list[Path] | None,
    flight: Flight,
    initial_slip: str,
) -> tuple[Any, Any, Any, str]:
    """``(frame, robot, surface, title)``: the trajectory DataFrame read from ``trajectory`` or simulated."""
    from tailright.cli.common import resolve_inputs
    from tailright.errors import TailrightInputError

    robot_profile, surface_profile = resolve_inputs(robot, surface, sets, profiles)
    if trajectory is not None:
        import pandas as pd

        if not trajectory.is_file():
            raise TailrightInputError("no such file", source=str(trajectory))
        try:
            frame = pd.read_parquet(trajectory)
        except Exception as exc:  # pyarrow's errors
            raise TailrightInputError(f"not a Parquet file: {exc}", source=str(trajectory)) from None
        if "t_ms" not in frame.columns or "mode" not in frame.columns:
            raise TailrightInputError(
                "not a trajectory (written by `tailright simulate --out`)", source=str(trajectory)
            )
        return frame, robot_profile, surface_profile, f"{trajectory.name} ({robot_profile.name})"

    from tailright.cli.simulate import parse_initial_slip
    from tailright.physics.terrestrial import SimulationOptions, simulate_righting

    slip = parse_initial_slip(initial_slip)
    result = simulate_righting(
        robot_profile, surface_profile, SimulationOptions(flight=flight.value, initial_slip=slip, trajectory=True)
    )
    assert result.trajectory is not None
    verdict = f"righted in {result.righting_time * 1e3:.1f} ms" if result.righted else f"not righted: {result.reason}"
    title = (
        f"{robot_profile.name} on {surface_profile.name} (μ_b {surface_profile.mu_body:g}, "
        f"μ_t {surface_profile.mu_tail:g}): {verdict}"
    )
    return result.trajectory.to_pandas(), robot_profile, surface_profile, title


def parse_size(text: str) -> tuple[float, float]:
    """``8x5`` -> (8.0, 5.0) inches."""
    from tailright.errors import TailrightInputError

    try:
        width, height = (float(v) for v in text.lower().split("x"))
    except ValueError:
        raise TailrightInputError(
            f"expected WIDTHxHEIGHT in inches such as 8x5, got {text!r}", source="--size"
        ) from None
    if not (width > 0 and height > 0):
        raise TailrightInputError(f"expected positive sizes, got {text!r}", source="--size")
    return width, height
