"""Options shared by ``tailright plot trajectory`` and ``tailright animate``: a trajectory from a file or a run."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from tailright.cli.common import SURFACE_NAMES
from tailright.cli.maneuver_options import Flight, check_controller_flight, parse_initial_slip

TrajectoryOpt = Annotated[
    Path | None,
    typer.Option(
        "--trajectory",
        "-t",
        metavar="FILE.parquet",
        help="A trajectory written by `tailright simulate --out`; without it the maneuver is simulated. "
        "The robot is drawn as the file records it (its metadata: robot, surface and --set of the run); "
        "--robot, --surface and --set given here override the file's, with a note.",
    ),
]
ManeuverRobotOpt = Annotated[
    str | None,
    typer.Option(
        "--robot",
        "-r",
        metavar="NAME|PATH",
        help="Robot profile: a name (velociroach) or a YAML file (./my-robot.yaml). "
        "\\[default: the --trajectory file's robot, else velociroach]",
        show_default=False,
    ),
]
ManeuverSurfaceOpt = Annotated[
    str | None,
    typer.Option(
        "--surface",
        "-s",
        metavar="NAME|PATH",
        help=f"Surface: {SURFACE_NAMES}, or a YAML file (./lab-floor.yaml). "
        "\\[default: the --trajectory file's surface, else wood]",
        show_default=False,
    ),
]
FlightOpt = Annotated[
    Flight,
    typer.Option(
        "--flight",
        help="Flight model when simulating: paper (default), ballistic, or physical (the whole maneuver, with "
        "its impacts, the tail lock and the landing marked).",
    ),
]
InitialSlipOpt = Annotated[
    str,
    typer.Option(
        "--initial-slip",
        metavar="VELOCITY",
        help="Initial horizontal body velocity when simulating (the paper used 12.5cm/s on carpet and rocks).",
    ),
]

MARK_KEYS: tuple[str, ...] = (
    "outcome",
    "righting_time_ms",
    "first_180_ms",
    "decided_time_ms",
    "settle_time_ms",
    "lock_time_ms",
    "events",
)
"""What :func:`tailright.plots.marks.maneuver_marks` reads of a result; a trajectory file records these."""

DEFAULT_ROBOT = "velociroach"
DEFAULT_SURFACE = "wood"


def maneuver_frame(
    trajectory: Path | None,
    robot: str | None,
    surface: str | None,
    sets: list[str] | None,
    profiles: list[Path] | None,
    flight: Flight,
    initial_slip: str,
    *,
    controller: str | None = None,
    battery: str | None = None,
) -> tuple[Any, Any, Any, str, list[Any]]:
    """``(frame, robot, surface, title, marks)``: the trajectory DataFrame read from ``trajectory`` or simulated.

    The robot and surface that draw a trajectory file are the ones its metadata records
    (:func:`trajectory_inputs`); without a file they come from ``robot``/``surface``/``sets``.
    ``marks`` are the maneuver's impacts, landing, tail lock and decision
    (:func:`tailright.plots.marks.maneuver_marks`), from the run or from what the file records.
    """
    from tailright.cli.common import resolve_inputs
    from tailright.plots.marks import maneuver_marks

    if trajectory is not None:
        from tailright.trajectories import read_trajectory

        frame, metadata = read_trajectory(trajectory)
        robot_profile, surface_profile, title = trajectory_inputs(trajectory, metadata, robot, surface, sets, profiles)
        return frame, robot_profile, surface_profile, title, maneuver_marks((metadata or {}).get("result"))

    robot_profile, surface_profile = resolve_inputs(
        robot or DEFAULT_ROBOT, surface or DEFAULT_SURFACE, sets, profiles, controller=controller, battery=battery
    )
    check_controller_flight(robot_profile, flight.value)
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions

    slip = parse_initial_slip(initial_slip)
    result = simulate_righting(
        robot_profile, surface_profile, SimulationOptions(flight=flight.value, initial_slip=slip, trajectory=True)
    )
    assert result.trajectory is not None
    data = result.to_dict()
    title = (
        f"{robot_profile.name} on {surface_profile.name} (μ_b {surface_profile.mu_body:g}, "
        f"μ_t {surface_profile.mu_tail:g}): {verdict_text(data)}"
    )
    return result.trajectory.to_pandas(), robot_profile, surface_profile, title, maneuver_marks(data)


def verdict_text(result: dict[str, Any]) -> str:
    """``righted in 234.8 ms`` / ``not righted: stalled``; with the physical maneuver's outcome when there is one."""
    outcome = result.get("outcome")
    if outcome == "righted":
        time = result.get("righting_time_ms")
        return "righted" + (f" (180° at {time:.1f} ms)" if time is not None else "")
    if outcome is not None:
        return outcome.replace("_", " ") + (f": {result['reason']}" if result.get("reason") else "")
    if result.get("righted"):
        return f"righted in {result['righting_time_ms']:.1f} ms"
    return f"not righted: {result.get('reason')}"


def trajectory_inputs(
    path: Path,
    metadata: dict[str, Any] | None,
    robot: str | None = None,
    surface: str | None = None,
    sets: list[str] | None = None,
    profiles: list[Path] | None = None,
) -> tuple[Any, Any, str]:
    """``(robot, surface, title)`` that draw the trajectory file at ``path``.

    The rule: start from what the file's metadata records (the robot and surface after the run's
    ``--set``); an explicit ``robot`` or ``surface`` replaces the file's, then ``sets`` apply on
    top. Anything that changes the file's robot or surface gets a note on stderr (the motion is
    still the file's). A file without metadata (written before trajectories carried it) is drawn
    with ``robot``/``surface``/``sets`` or the defaults, with a note.
    """
    from tailright.cli.common import err_console, resolve_inputs
    from tailright.profiles.load import load_robot, load_surface
    from tailright.profiles.overrides import apply_overrides
    from tailright.trajectories import robot_from_metadata, surface_from_metadata

    dirs = list(profiles) if profiles else None
    if metadata is None:
        err_console.print(
            f"[yellow]note[/]: {path} records no robot (written before trajectories carried their "
            f"provenance): drawn with --robot {robot or DEFAULT_ROBOT}"
            + (f" and --set {' '.join(sets)}" if sets else "")
            + "; simulate it again with --out to record it",
            soft_wrap=True,
            highlight=False,
        )
        robot_profile, surface_profile = resolve_inputs(
            robot or DEFAULT_ROBOT, surface or DEFAULT_SURFACE, sets, profiles
        )
        return robot_profile, surface_profile, f"{path.name} ({robot_profile.name})"

    where = f"--trajectory {path}"
    recorded_robot = robot_from_metadata(metadata, where)
    recorded_surface = surface_from_metadata(metadata, where)
    base_robot = load_robot(robot, dirs) if robot is not None else recorded_robot
    base_surface = load_surface(surface, dirs) if surface is not None else recorded_surface
    robot_profile, surface_profile = apply_overrides(base_robot, base_surface, sets, dirs)
    changed = [f"--robot {robot}"] if robot is not None else []
    changed += [f"--surface {surface}"] if surface is not None else []
    changed += [f"--set {text}" for text in sets or []]
    if changed and (robot_profile != recorded_robot or surface_profile != recorded_surface):
        err_console.print(
            f"[yellow]note[/]: drawing with {', '.join(changed)} instead of what {path.name} records "
            "(its motion is unchanged: simulate again to see the motion of this robot)",
            soft_wrap=True,
            highlight=False,
        )
    result = metadata.get("result", {})
    verdict = f": {verdict_text(result)}" if result else ""
    title = f"{path.name}: {robot_profile.name} on {surface_profile.name}{verdict}"
    return robot_profile, surface_profile, title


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
