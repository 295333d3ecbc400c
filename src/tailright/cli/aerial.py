"""``tailright aerial``: aerial righting with an inertial tail end mass (Fig. 6a; Johnson, Libby et al. 2012)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Annotated

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt, RobotOpt, SetOpt

if TYPE_CHECKING:
    from tailright.profiles.schema import Robot, Surface

EPILOG = """Examples:

  tailright aerial --robot velociroach --tail-end-mass 5%

  tailright aerial --tail-end-mass 4g --set tail.length=12cm --json
"""

END_MASS_HELP = (
    "Tail end mass: a fraction of the robot's mass m_b + m_t with '%' (2.6% is 2 g on the 77.5 g robot), "
    "or a mass (4g)."
)


def register(app: typer.Typer) -> None:
    """Add ``aerial`` to the app."""
    app.command(
        "aerial",
        epilog=EPILOG,
        help="Aerial righting time with an inertial tail end mass at the tail's length (the paper's Fig. 6a model).",
    )(aerial)


def parse_end_mass(text: str, robot: Robot, *, source: str = "--tail-end-mass") -> float:
    """``"5%"`` (of :func:`~tailright.physics.aerial.robot_mass`) or ``"4g"`` -> end mass in kg."""
    from tailright.errors import TailrightInputError
    from tailright.physics.aerial import end_mass_from_fraction
    from tailright.units import parse_quantity

    value = text.strip()
    if value.endswith("%"):
        try:
            percent = float(value[:-1])
        except ValueError:
            raise TailrightInputError(
                f"expected a percentage such as 5% or a mass such as 4g, got {text!r}", source=source
            ) from None
        if not 0 < percent <= 100:
            raise TailrightInputError(f"expected a percentage above 0% and at most 100%, got {text!r}", source=source)
        return end_mass_from_fraction(robot, percent / 100.0)
    try:
        mass = parse_quantity(value, "mass", source=source)
    except TailrightInputError:
        raise TailrightInputError(
            f"expected a fraction of the robot's mass such as 5% or a mass such as 4g, got {text!r}", source=source
        ) from None
    if not mass > 0:
        raise TailrightInputError(f"expected a positive mass, got {text!r}", source=source)
    return mass


def aerial(
    robot: RobotOpt = "velociroach",
    tail_end_mass: Annotated[
        str, typer.Option("--tail-end-mass", "-m", metavar="PERCENT|MASS", help=END_MASS_HELP)
    ] = "2.6%",
    include_tail_rod: Annotated[
        bool,
        typer.Option(
            "--include-tail-rod", help="Lump the Table I tail rod with the end mass (the paper leaves it out)."
        ),
    ] = False,
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Print the aerial righting time and how many tail turns (relative to the body) it takes."""
    from tailright.cli.common import print_json, resolve_inputs

    robot_profile, surface_profile = resolve_inputs(robot, "wood", sets, profiles)
    end_mass = parse_end_mass(tail_end_mass, robot_profile)
    data = aerial_row(robot_profile, surface_profile, end_mass, include_tail_rod)
    if as_json:
        print_json(data)
    else:
        _render(data)


def aerial_row(robot: Robot, surface: Surface, end_mass: float, include_tail_rod: bool = False) -> dict:
    """The aerial model's row (:func:`tailright.sweep.models.aerial.aerial`; ``surface`` is unused by the model)
    with the robot, motor and tail length."""
    from tailright.sweep.models import MODELS
    from tailright.sweep.models.aerial import aerial as aerial_model

    options = MODELS["aerial"].resolve_options({"end_mass": end_mass, "include_tail_rod": include_tail_rod})
    row = aerial_model(robot, surface, options)
    return {
        "robot": robot.name,
        "motor": robot.motor.name,
        "tail_length_cm": robot.tail.length * 100.0,
        "include_tail_rod": include_tail_rod,
        **row,
    }


def _render(data: dict) -> None:
    from rich.table import Table

    from tailright.cli.common import out_console

    title = (
        f"{data['robot']}: aerial righting, end mass {data['end_mass_g']:.2f} g "
        f"({data['end_mass_fraction']:.1%} of the robot) at {data['tail_length_cm']:g} cm"
    )
    table = Table(title=title, show_header=False, title_justify="left")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    if data["righted"]:
        table.add_row("righting time (180° body roll)", f"[bold]{data['righting_time_ms']:.1f} ms[/]")
        turns = f"{data['tail_revolutions']:.2f}"
        if data["needs_multiple_revolutions"]:
            turns += " [yellow](more than one: a tail with a limited sweep could not do it)[/]"
        table.add_row("tail turns relative to the body", turns)
    else:
        table.add_row("righted", f"[red]no[/]: {data['reason']}")
    table.add_row("tail inertia term I_t", f"{data['tail_inertia_gcm2']:.1f} g·cm²")
    table.add_row("motor spin-up time constant", f"{data['time_constant_ms']:.1f} ms")
    table.add_row("tail rod included", "yes" if data["include_tail_rod"] else "no (as in Fig. 6a)")
    out_console.print(table)
