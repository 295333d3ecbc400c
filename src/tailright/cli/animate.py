"""``tailright animate``: the maneuver in the roll plane as a GIF (or MP4 with ffmpeg)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from tailright.cli._maneuver import (
    Flight,
    FlightOpt,
    InitialSlipOpt,
    ManeuverRobotOpt,
    ManeuverSurfaceOpt,
    TrajectoryOpt,
)
from tailright.cli.common import ProfilesOpt, SetOpt

EPILOG = """Examples:

  tailright animate --surface wood --out wood.gif

  tailright animate --trajectory traj.parquet --out traj.gif --fps 25 --frame-step 2ms      (the robot the file records)

  tailright animate -s high-pile-carpet --initial-slip 12.5cm/s --out carpet.mp4      (needs ffmpeg)

  tailright animate --flight physical --set surface.slope=-20deg --out downhill.gif      (impacts, lock, landing)

  tailright animate --model 3d --set tail.mount_x=-5cm --out 3d.gif      (in 3D, on MuJoCo)
"""


def register(app: typer.Typer) -> None:
    """Add ``animate`` to the app."""
    app.command(
        "animate",
        epilog=EPILOG,
        help="Animate a righting maneuver in the roll plane: ground, shell, body, tail, contact forces, clock, mode.",
    )(animate)


def animate(
    out: Annotated[Path, typer.Option("--out", "-o", metavar="FILE.gif|FILE.mp4", help="Animation to write.")],
    trajectory: TrajectoryOpt = None,
    robot: ManeuverRobotOpt = None,
    surface: ManeuverSurfaceOpt = None,
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    flight: FlightOpt = Flight.paper,
    initial_slip: InitialSlipOpt = "0 m/s",
    fps: Annotated[float, typer.Option("--fps", metavar="N", help="Playback frames per second.")] = 20.0,
    frame_step: Annotated[
        str, typer.Option("--frame-step", metavar="TIME", help="Maneuver time between frames (one frame each).")
    ] = "5 ms",
    dpi: Annotated[int, typer.Option("--dpi", metavar="N", help="Pixels per inch (6.4 x 4.8 in).")] = 80,
    model: Annotated[
        str,
        typer.Option(
            "--model",
            metavar="planar|3d",
            help="3d: the maneuver in 3D on MuJoCo (the 3d extra), drawn with matplotlib's 3D axes, or a "
            "`simulate --model 3d --out` file with --trajectory; no --flight (it is the physical maneuver) or "
            "--initial-slip.",
        ),
    ] = "planar",
) -> None:
    """Animate a righting maneuver."""
    from tailright.cli._maneuver import maneuver_frame
    from tailright.cli.common import err_console, parse_option_quantity
    from tailright.errors import TailrightInputError
    from tailright.plots.animation import ANIMATION_SUFFIXES
    from tailright.plots.animation import animate as write_animation
    from tailright.plots.figure import require_matplotlib
    from tailright.plots.outline import RobotOutline

    if out.suffix.lower() not in ANIMATION_SUFFIXES:
        raise TailrightInputError(f"expected a .gif or .mp4 file name, got {str(out)!r}", source="--out")
    require_matplotlib()
    step = parse_option_quantity(frame_step, "time", "--frame-step", unit="ms")
    if not step > 0:
        raise TailrightInputError("expected a positive time", source="--frame-step")
    if model not in ("planar", "3d"):
        raise TailrightInputError(f"expected planar or 3d, got {model!r}", source="--model")
    if model == "3d":
        _animate_3d(out, trajectory, robot, surface, sets, profiles, flight, initial_slip, fps, step, dpi)
        return
    frame, robot_profile, surface_profile, title, marks = maneuver_frame(
        trajectory, robot, surface, sets, profiles, flight, initial_slip
    )
    outline = RobotOutline.from_robot(robot_profile, surface_profile)
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

    with Progress(
        TextColumn("animate"), BarColumn(), MofNCompleteColumn(), TimeRemainingColumn(), console=err_console,
        transient=True,
    ) as progress:  # fmt: skip
        task = progress.add_task("frames", total=None)

        def on_frame(done: int, total: int) -> None:
            progress.update(task, completed=done, total=total)

        count = write_animation(
            frame, outline, out, fps=fps, frame_step_ms=step * 1e3, title=title, dpi=dpi, marks=marks,
            on_frame=on_frame,
        )  # fmt: skip
    err_console.print(f"animation written to [bold]{out}[/] ({count} frames at {fps:g} fps)")


def _animate_3d(
    out: Path,
    trajectory: Path | None,
    robot: str | None,
    surface: str | None,
    sets: list[str] | None,
    profiles: list[Path] | None,
    flight: Flight,
    initial_slip: str,
    fps: float,
    step: float,
    dpi: int,
) -> None:
    """``--model 3d``: simulate on MuJoCo and draw it."""
    from tailright.cli.common import err_console, resolve_inputs
    from tailright.errors import TailrightInputError
    from tailright.plots.animation_3d import animate_3d
    from tailright.threed.simulate import simulate_3d

    for given, name in (
        (flight is not Flight.paper, "--flight"),
        (initial_slip != "0 m/s", "--initial-slip"),
    ):
        if given:
            raise TailrightInputError(f"{name} is an option of the planar model only: drop it", source="--model 3d")
    if trajectory is not None:
        result, robot_profile, surface_profile = _read_3d(trajectory)
    else:
        robot_profile, surface_profile = resolve_inputs(robot or "velociroach", surface or "wood", sets, profiles)
        result = simulate_3d(robot_profile, surface_profile)
    count = animate_3d(
        result, robot_profile, out, fps=fps, frame_step_ms=step * 1e3, dpi=dpi,
        title=f"{robot_profile.name} on {surface_profile.name}: 3D (MuJoCo)",
    )  # fmt: skip
    err_console.print(f"animation written to [bold]{out}[/] ({count} frames at {fps:g} fps)")


def _read_3d(path: Path) -> tuple[Any, Any, Any]:
    """A ``simulate --model 3d --out`` file: (an object with its ``trajectory`` arrays, robot, surface)."""
    import math
    from types import SimpleNamespace

    import pandas as pd

    from tailright.errors import TailrightInputError
    from tailright.io import read_metadata
    from tailright.trajectories import robot_from_metadata, surface_from_metadata

    where = f"--trajectory {path}"
    if not path.is_file():
        raise TailrightInputError("no such file", source=where)
    metadata = read_metadata(path)
    if (metadata.get("options") or {}).get("model") != "3d":
        raise TailrightInputError(
            "not a 3D trajectory (written by `tailright simulate --model 3d --out`)", source=where
        )
    frame = pd.read_parquet(path)
    degrees = math.pi / 180.0
    arrays = {
        "time": frame["t_ms"].to_numpy() / 1e3,
        "roll": frame["body_angle_deg"].to_numpy() * degrees,
        "pitch": frame["pitch_deg"].to_numpy() * degrees,
        "yaw": frame["yaw_deg"].to_numpy() * degrees,
        "tail": frame["tail_hinge_deg"].to_numpy() * degrees,
        "x": frame["x_cm"].to_numpy() / 100,
        "y": frame["y_cm"].to_numpy() / 100,
        "z": frame["z_cm"].to_numpy() / 100,
        **{key: frame[key].to_numpy() for key in ("qw", "qx", "qy", "qz")},
    }
    return SimpleNamespace(trajectory=arrays), robot_from_metadata(metadata), surface_from_metadata(metadata)
