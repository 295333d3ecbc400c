"""``tailright quasi-static``: the torque a tail motor must hold to right the robot slowly (section II.C)."""

from __future__ import annotations

import math
from typing import Annotated

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt, RobotOpt, SetOpt, SurfaceOpt

EPILOG = """Examples:

  tailright quasi-static --robot velociroach --surface wood

  tailright quasi-static -s fixed-rocks --set tail.length=12cm --json

  tailright quasi-static --set surface.slope=10deg      (righting uphill; -10deg: downhill)

  tailright plot slope -s wood -s fixed-rocks --out slope.png      (required torque against slope)
"""


def register(app: typer.Typer) -> None:
    """Add ``quasi-static`` to the app."""
    app.command(
        "quasi-static",
        epilog=EPILOG,
        help="Quasi-static tail torque required for righting (section II.C, Fig. 4) against the robot's motor, "
        "on level ground or a slope (--set surface.slope=10deg: righting uphill; negative: downhill), and two slope "
        "limits: max_slope_deg, the steepest uphill slope within the motor's stall torque with the tail on the ground "
        "and both normal forces positive (the shell may slip there, as on level wood in the paper's own simulation), "
        "and max_slope_in_cone_deg, where the shell also rolls without slipping.",
    )(quasi_static)


def quasi_static(
    robot: RobotOpt = "velociroach",
    surface: SurfaceOpt = "wood",
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    num_angles: Annotated[
        int,
        typer.Option(
            "--num-angles",
            min=3,
            help="Body angles sampled from the start (0, or downhill the resting angle) to the critical angle.",
        ),
    ] = 721,
    as_json: JsonOpt = False,
) -> None:
    """Print the required torque, where it peaks, the critical angle, the motor's margin and the slope limits.

    The slope limits search the slope, whatever surface.slope is: max_slope_deg is the steepest uphill slope at
    which the required torque stays within the motor's stall torque, with the tail reaching the ground and both
    normal forces positive; the shell may slip there (as on level wood in the paper's own simulation).
    max_slope_in_cone_deg is stricter: the shell also stays inside its friction cone (it rolls without slipping).
    A negative limit is a downhill slope: level ground already fails.
    """
    from tailright.cli.common import print_json, resolve_inputs
    from tailright.sweep.models.quasi_static import quasi_static as quasi_static_row

    robot_profile, surface_profile = resolve_inputs(robot, surface, sets, profiles)
    data = {
        "robot": robot_profile.name,
        "surface": surface_profile.name,
        "mu_body": surface_profile.mu_body,
        "mu_tail": surface_profile.mu_tail,
        "tail_length_cm": robot_profile.tail.length * 100.0,
        "slope_deg": math.degrees(surface_profile.slope),
        **quasi_static_row(robot_profile, surface_profile, {"num_angles": num_angles, "slope_limits": True}),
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

    slope = data["slope_deg"]
    title = (
        f"{data['robot']} on {data['surface']} (mu_body {data['mu_body']:g}, mu_tail {data['mu_tail']:g}), "
        f"tail {data['tail_length_cm']:g} cm" + (f", slope {slope:+g}°" if slope else "")
    )
    table = Table(title=title, show_header=False, title_justify="left")
    table.add_column("quantity")
    table.add_column("value", justify="right")
    peak = f"[bold]{data['required_torque_mNm']:.2f} mN·m[/] at {data['peak_angle_deg']:.1f}°"
    if slope:
        table.add_row("slope", f"{slope:+g}° (it rights " + ("uphill)" if slope > 0 else "downhill)"))
    if data["rolls_by_itself"]:
        table.add_row("required torque", "[bold]0[/]: it rolls onto its legs by itself")
    else:
        table.add_row("required torque", peak)
        if data["start_angle_deg"] > 0:
            table.add_row("rests at", f"{data['start_angle_deg']:.2f}° first (rolled by itself, tail unloaded)")
        table.add_row("critical angle", f"{data['critical_angle_deg']:.2f}°")
        table.add_row(
            "normal forces",
            f"shell ≥ {_zeroed(data['body_normal_min']):.3f}, tail ≥ {_zeroed(data['tail_normal_min']):.3f} (× weight)",
        )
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
    table.add_row("max slope (shell may slip)", _limit(data["max_slope_deg"], data["max_slope_limited_by"]))
    table.add_row("max slope, rolling", _limit(data["max_slope_in_cone_deg"], data["max_slope_in_cone_limited_by"]))
    out_console.print(table)


LIMITED_BY = {
    "tail_reach": "the tail stops reaching the ground",
    "tail_normal": "the tail would have to pull",
    "body_normal": "the shell lifts: it tips back over the tail",
    "stall_torque": "the motor's stall torque",
    "shell_cone": "the shell's friction cone",
}


def _limit(degrees: float | None, limited_by: str | None) -> str:
    """A slope limit for the table: ``+24.22° (then: the motor's stall torque)``; negative = downhill."""
    if degrees is None:
        return "[red]none[/] between -89° and +89°"
    then = f" (then: {LIMITED_BY[limited_by]})" if limited_by else ""
    return f"{degrees:+.2f}°{then}"


def _zeroed(value: float) -> float:
    """``value`` rounded for display without a ``-0.000`` (a zero force computed as -3e-17)."""
    return round(value, 3) + 0.0
