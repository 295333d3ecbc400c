"""``tailright compare``: terrestrial (tail on the ground) vs aerial (inertial tail) righting, Fig. 6."""

from __future__ import annotations

from typing import Annotated, Any

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt, RobotOpt, SetOpt
from tailright.cli.maneuver_options import Flight
from tailright.design.motor_size import DEFAULT_FLIGHT

EPILOG = """Examples:

  tailright compare --robot velociroach

  tailright compare -s wood -s tile --end-masses 2.6%,5%,10.3% --json

  tailright compare -s high-pile-carpet --paper-slip --set tail.length=12cm

  tailright compare --flight paper      (the paper's rule: the maneuver ends at 180 deg)
"""

PaperSlipOpt = Annotated[
    bool,
    typer.Option(
        "--paper-slip",
        help="Start carpet and rocks at the paper's 12.5 cm/s initial slip (Table II *) instead of from rest.",
    ),
]
"""``--paper-slip``, shared with ``motor-size``."""

_DEFAULT_FLIGHT = Flight(DEFAULT_FLIGHT)

PAPER_NOTE = "paper (section IV): on wood (235 ms) terrestrial righting is 12 to 89 ms slower than aerial at 2.6-10.3 %"


def register(app: typer.Typer) -> None:
    """Add ``compare`` to the app."""
    app.command(
        "compare",
        epilog=EPILOG,
        help="Terrestrial righting time on the surface(s) vs aerial righting time with tail end masses at the "
        "same tail length (the paper's Fig. 6 comparison).",
    )(compare)


def compare(
    robot: RobotOpt = "velociroach",
    surfaces: Annotated[
        list[str] | None,
        typer.Option("--surface", "-s", metavar="NAME|PATH", help="Surface for the terrestrial model (repeatable)."),
    ] = None,
    end_masses: Annotated[
        str,
        typer.Option(
            "--end-masses",
            metavar="LIST",
            help="Comma-separated aerial tail end masses: fractions of the robot's mass (2.6%) or masses (2g).",
        ),
    ] = "2.6%,10.3%",
    paper_slip: PaperSlipOpt = False,
    flight: Annotated[
        Flight,
        typer.Option(
            "--flight",
            help="Terrestrial flight rule. physical: the whole maneuver, the time counts only if its outcome is "
            "righted. paper: the paper's rule, ending at 180 deg. ballistic: see tailright simulate --help.",
        ),
    ] = _DEFAULT_FLIGHT,
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Print each surface's terrestrial time, each end mass's aerial time, and their differences."""
    from tailright.cli.aerial import aerial_row, parse_end_mass
    from tailright.cli.common import print_json, resolve_inputs, warm_fast_solver
    from tailright.design.paper import paper_initial_slip
    from tailright.errors import TailrightInputError
    from tailright.sweep.models import MODELS
    from tailright.sweep.models.terrestrial import terrestrial as terrestrial_model

    masses = [m for m in (part.strip() for part in end_masses.split(",")) if m]
    if not masses:
        raise TailrightInputError("expected at least one end mass, e.g. 2.6%,10.3%", source="--end-masses")
    terrestrial: list[dict[str, Any]] = []
    aerial: list[dict[str, Any]] = []
    robot_profile = None
    for name in surfaces or ["wood"]:
        robot_profile, surface_profile = resolve_inputs(robot, name, sets, profiles)
        slip = paper_initial_slip(surface_profile.name) if paper_slip else 0.0
        options = MODELS["terrestrial"].resolve_options({"initial_slip": slip, "flight": flight.value})
        if not terrestrial and options["solver"] == "fast":
            warm_fast_solver(robot_profile, surface_profile)
        row = terrestrial_model(robot_profile, surface_profile, options)
        outcome = row.get("outcome")  # the physical maneuver's; None under the paper's and the ballistic rule
        righted = row["righted"] if outcome is None else outcome == "righted"
        terrestrial.append(
            {
                "surface": surface_profile.name,
                "mu_body": surface_profile.mu_body,
                "mu_tail": surface_profile.mu_tail,
                "initial_slip_cm_s": slip * 100.0,
                "flight_model": flight.value,
                "righted": righted,
                "outcome": outcome,
                "righting_time_ms": row["righting_time_ms"] if righted else None,
                "reason": None if righted else row["reason"],
                "contact_end_ms": row["contact_end_ms"],
                "decided_time_ms": row.get("decided_time_ms"),
            }
        )
    assert robot_profile is not None
    for text in masses:
        end_mass = parse_end_mass(text, robot_profile, source="--end-masses")
        row = aerial_row(robot_profile, surface_profile, end_mass)
        aerial.append(
            {
                k: row[k]
                for k in (
                    "end_mass_fraction",
                    "end_mass_g",
                    "righted",
                    "righting_time_ms",
                    "tail_revolutions",
                    "needs_multiple_revolutions",
                )
            }
        )
    differences = [
        {
            "surface": t["surface"],
            "end_mass_fraction": a["end_mass_fraction"],
            "terrestrial_minus_aerial_ms": None
            if t["righting_time_ms"] is None or a["righting_time_ms"] is None
            else t["righting_time_ms"] - a["righting_time_ms"],
        }
        for t in terrestrial
        for a in aerial
    ]
    data = {
        "robot": robot_profile.name,
        "tail_length_cm": robot_profile.tail.length * 100.0,
        "terrestrial": terrestrial,
        "aerial": aerial,
        "differences": differences,
    }
    if as_json:
        print_json(data)
    else:
        _render(data)


def _ms(value: float | None) -> str:
    return "—" if value is None else f"{value:.1f} ms"


def _render(data: dict) -> None:
    from rich.table import Table

    from tailright.cli.common import out_console

    flight = data["terrestrial"][0]["flight_model"] if data["terrestrial"] else "physical"
    table = Table(
        title=f"{data['robot']}: terrestrial ({flight} flight) vs aerial righting at tail length "
        f"{data['tail_length_cm']:g} cm",
        title_justify="left",
        caption=PAPER_NOTE,
        caption_justify="left",
    )
    table.add_column("terrestrial on")
    table.add_column("time", justify="right")
    for a in data["aerial"]:
        table.add_column(f"aerial {a['end_mass_fraction']:.1%} ({a['end_mass_g']:.2f} g)", justify="right")
    aerial_row = ["", "aerial time"] + [
        _ms(a["righting_time_ms"]) + (f", {a['tail_revolutions']:.2f} turns" if a["tail_revolutions"] else "")
        for a in data["aerial"]
    ]
    for t in data["terrestrial"]:
        slip = f", slip {t['initial_slip_cm_s']:g} cm/s" if t["initial_slip_cm_s"] else ""
        label = f"{t['surface']} ({t['mu_body']:g}/{t['mu_tail']:g}{slip})"
        time = _ms(t["righting_time_ms"]) if t["righted"] else f"[red]{t['reason']}[/]"
        cells = []
        for d in data["differences"]:
            if d["surface"] != t["surface"]:
                continue
            diff = d["terrestrial_minus_aerial_ms"]
            cells.append("—" if diff is None else f"{diff:.1f} ms slower" if diff >= 0 else f"{-diff:.1f} ms faster")
        table.add_row(label, time, *cells)
    table.add_section()
    table.add_row(*aerial_row)
    out_console.print(table)
