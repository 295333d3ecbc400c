"""``tailright quasi-static``: the torque a tail motor must hold to right the robot slowly (section II.C)."""

from __future__ import annotations

from typing import Annotated

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt, RobotOpt, SetOpt, SurfaceOpt

EPILOG = """Examples:

  tailright quasi-static --robot velociroach --surface wood

  tailright quasi-static -s fixed-rocks --set tail.length=12cm --json
"""


def register(app: typer.Typer) -> None:
    """Add ``quasi-static`` to the app."""
    app.command(
        "quasi-static",
        epilog=EPILOG,
        help="Quasi-static tail torque required for righting (section II.C, Fig. 4) against the robot's motor.",
    )(quasi_static)


def quasi_static(
    robot: RobotOpt = "velociroach",
    surface: SurfaceOpt = "wood",
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    num_angles: Annotated[
        int, typer.Option("--num-angles", min=3, help="Body angles sampled from 0 to the critical angle.")
    ] = 721,
    as_json: JsonOpt = False,
) -> None:
    """Print the required torque, where it peaks, the critical angle, and the motor's margin."""
    from tailright.cli.common import print_json, resolve_inputs
    from tailright.sweep.models import quasi_static as quasi_static_row

    robot_profile, surface_profile = resolve_inputs(robot, surface, sets, profiles)
    data = {
        "robot": robot_profile.name,
        "surface": surface_profile.name,
        "mu_body": surface_profile.mu_body,
        "mu_tail": surface_profile.mu_tail,
        "tail_length_cm": robot_profile.tail.length * 100.0,
        **quasi_static_row(robot_profile, surface_profile, {"num_angles": num_angles}),
    }
    motor = robot_profile.motor
    required = data["required_torque_mNm"]
    data["motor"] = motor.name
    data["stall_torque_mNm"] = motor.stall_torque * 1e3
    data["margin"] = data["stall_torque_mNm"] / required if required > 0 else None
    data["motor_suffices"] = bool(data["feasible"] and data["stall_torque_mNm"] >= required)
    if as_json:
        print_json(data)
    else:
        _render(data)


def _render(data: dict) -> None:
    from rich.table import Table

    from tailright.cli.common import out_console

    title = (
        f"{data['robot']} on {data['surface']} (mu_body {data['mu_body']:g}, mu_tail {data['mu_tail']:g}), "
        f"tail {data['tail_length_cm']:g} cm"
    )
    table = Table(title=title, show_header=False, title_justify="left")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    peak = f"[bold]{data['required_torque_mNm']:.2f} mN·m[/] at {data['peak_angle_deg']:.1f}°"
    table.add_row("required torque", peak)
    table.add_row("critical angle", f"{data['critical_angle_deg']:.2f}°")
    if data["shell_in_cone"]:
        table.add_row("shell static force", "inside its friction cone")
    else:
        table.add_row("shell static force", f"[yellow]leaves its cone at {data['cone_exit_angle_deg']:.1f}°[/]")
    if not data["tail_reaches"]:
        table.add_row("tail", f"[red]stops reaching the ground at {data['reach_angle_deg']:.1f}°[/]")
    margin = "—" if data["margin"] is None else f"{data['margin']:.2f}"
    verdict = "[green]suffices[/]" if data["motor_suffices"] else "[red]too weak[/]"
    table.add_row("motor", f"{data['motor']}: stall {data['stall_torque_mNm']:.1f} mN·m, margin {margin}, {verdict}")
    if not data["feasible"]:
        table.add_row("not feasible", f"[red]{data['reason']}[/]")
    out_console.print(table)
