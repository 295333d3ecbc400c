"""``tailright export mjcf``: the robot as an MJCF model for MuJoCo (:mod:`tailright.threed.mjcf`)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from tailright.cli.common import ProfilesOpt, RobotOpt, SetOpt, SurfaceOpt, err_console

export_app = typer.Typer(
    name="export",
    help="Export a robot for other tools: an MJCF model for MuJoCo.",
    epilog="Examples:\n\n  tailright export mjcf --out robot.xml\n\n"
    "  tailright export mjcf -s tile --set tail.mount_x=5cm --out robot.xml",
    no_args_is_help=True,
    rich_markup_mode="rich",
)

MJCF_EPILOG = """Examples:

  tailright export mjcf --out robot.xml                  (the paper's robot on wood)

  tailright export mjcf -s tile --set tail.mount_x=5cm --set shell.end_radius=2cm --out robot.xml

  python -m mujoco.viewer --mjcf robot.xml               (MuJoCo's own viewer, where a display exists)
"""


def register(app: typer.Typer) -> None:
    """Add the ``export`` group to the app."""
    export_app.command(
        "mjcf",
        epilog=MJCF_EPILOG,
        help="Write the robot inverted on its ground as an MJCF model (the model --model 3d runs): the shell, legs, "
        "tail on its hinge, the motor's torque-speed law as an actuator, the tail lock, the tilted gravity.",
    )(mjcf)
    app.add_typer(export_app)


def mjcf(
    out: Annotated[Path, typer.Option("--out", "-o", metavar="ROBOT.xml", help="The MJCF file to write.")],
    robot: RobotOpt = "velociroach",
    surface: SurfaceOpt = "wood",
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    force: Annotated[bool, typer.Option("--force", help="Replace an existing file.")] = False,
) -> None:
    """Write the MJCF model of a robot on a surface."""
    from tailright.cli.common import resolve_inputs
    from tailright.errors import TailrightInputError
    from tailright.io import write_text_atomically
    from tailright.threed.mjcf import mjcf_model

    if out.suffix.lower() not in (".xml", ".mjcf"):
        raise TailrightInputError(f"expected an .xml file name, got {str(out)!r}", source="--out")
    if out.exists() and not force:
        raise TailrightInputError(f"{out} exists: --force replaces it", source="--out")
    robot_profile, surface_profile = resolve_inputs(robot, surface, sets, profiles)
    text = mjcf_model(robot_profile, surface_profile)
    write_text_atomically(text, out)
    err_console.print(f"MJCF written to [bold]{out}[/] (open it with: python -m mujoco.viewer --mjcf {out})")
