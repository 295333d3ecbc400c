"""``tailright profiles list`` and ``tailright profiles show NAME|PATH``."""

from __future__ import annotations

from collections.abc import Collection
from pathlib import Path
from typing import Annotated, Any

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt, SetOpt, out_console, print_json

# component -> [(field, paper symbol, dimension or None, display unit or None)]
_ROWS: dict[str, list[tuple[str, str, str | None, str | None]]] = {
    "body": [
        ("mass", "m_b", "mass", "g"),
        ("inertia", "J_b", "inertia", "g*cm^2"),
        ("width", "w", "length", "cm"),
        ("height", "h", "length", "cm"),
        ("leg_span", "", "length", "cm"),
        ("leg_height", "", "length", "cm"),
    ],
    "shell": [
        ("major_radius", "r_w", "length", "cm"),
        ("minor_radius", "r_h", "length", "cm"),
        ("offset", "h_c", "length", "cm"),
    ],
    "tail": [
        ("mass", "m_t", "mass", "g"),
        ("inertia", "J_t", "inertia", "g*cm^2"),
        ("length", "l_t", "length", "cm"),
        ("com_distance", "l_G,t", "length", "cm"),
        ("pivot_x", "", "length", "cm"),
        ("pivot_y", "", "length", "cm"),
    ],
    "motor": [
        ("stall_torque", "tau_s", "torque", "mN*m"),
        ("no_load_speed", "omega_nl", "angular_velocity", "rad/s"),
        ("voltage", "V", "voltage", "V"),
        ("rated_voltage", "", "voltage", "V"),
        ("gear_ratio", "", None, None),
        ("gearbox_efficiency", "", None, None),
        ("stall_current", "", "current", "A"),
        ("assumed_stall_current", "", "current", "A"),
        ("mass", "", "mass", "g"),
        ("peak_power", "tau_s omega_nl / 4", "power", "W"),
    ],
    "controller": [
        ("kp", "", "proportional_gain", "V/rad"),
        ("ki", "", "integral_gain", "V/rad/s"),
        ("kd", "", "derivative_gain", "V*s/rad"),
        ("tolerance", "", "angle", "deg"),
        ("period", "T", "time", "s"),
        ("amplitude", "p_amp", "angle", "deg"),
        ("centre", "", "angle", "deg"),
        ("current_limit", "", "current", "A"),
    ],
    "battery": [
        ("voltage", "V_b", "voltage", "V"),
        ("internal_resistance", "R_b", "resistance", "ohm"),
        ("capacity", "", "charge", "mA*h"),
    ],
    "surface": [
        ("mu_body", "mu_b", None, None),
        ("mu_tail", "mu_t", None, None),
        ("slope", "alpha", "angle", "deg"),
        ("roughness", "sigma", "length", "cm"),
        ("roughness_length", "l", "length", "cm"),
        ("terrain_seed", "", None, None),
    ],
}

# fields that may be None (a default): the property giving the value in use, and the note saying so
_DEFAULTED: dict[str, tuple[str, str]] = {
    "body.leg_span": ("leg_tip_span", "default: w"),
    "body.leg_height": ("leg_tip_height", "default: h / 2"),
}


def parameter_rows(kind: str, profile: Any, overridden: Collection[str] = ()) -> list[dict[str, Any]]:
    """Every parameter of a profile: path, paper symbol, value in the paper's unit and in SI, provenance.

    Provenance is ``--set`` for the ``overridden`` paths; for motor fields ``published``,
    ``derived`` or ``unknown`` (:func:`tailright.profiles.catalog.provenance`); ``assumed`` for the
    surface keys its ``assumed:`` lists (the rocks' roughness).
    """
    from tailright.profiles.catalog import provenance
    from tailright.units import DIMENSIONS, convert

    parts = ["body", "shell", "tail", "motor"] if kind == "robot" else [kind]
    if kind == "robot":
        parts += [part for part in ("controller", "battery") if _part(profile, part) is not None]
    rows: list[dict[str, Any]] = []
    for part in parts:
        obj = _part(profile, part) if kind == "robot" else profile
        origin = (
            provenance(obj)
            if part == "motor"
            else _drive_provenance(obj)
            if part == "battery"
            else {name: "assumed" for name in obj.assumed}
            if part == "surface"
            else {}
        )
        for field, symbol, dimension, unit in _ROWS[part]:
            si = getattr(obj, field)
            note = "derived" if field == "peak_power" else origin.get(field, "")
            if si is None and f"{part}.{field}" in _DEFAULTED:
                in_use, note = _DEFAULTED[f"{part}.{field}"]
                si = getattr(obj, in_use)
            si_unit = DIMENSIONS[dimension][0] if dimension else None
            value = None if si is None else (si if unit is None else convert(si, unit))
            if f"{part}.{field}" in overridden:
                note = "--set"
            rows.append(
                {
                    "path": f"{part}.{field}",
                    "symbol": symbol,
                    "value": value,
                    "unit": unit,
                    "si": si,
                    "si_unit": si_unit,
                    "provenance": note,
                }
            )
    if kind == "robot":
        rows.append(
            {
                "path": "robot.total_mass",
                "symbol": "m = m_b + m_t",
                "value": convert(profile.total_mass, "g"),
                "unit": "g",
                "si": profile.total_mass,
                "si_unit": "kg",
                "provenance": "derived",
            }
        )
    return rows


def _part(robot: Any, part: str) -> Any:
    """A robot's part (``battery``: the battery in use, the controller's when the robot names none)."""
    return robot.supply if part == "battery" else getattr(robot, part)


def _drive_provenance(battery: Any) -> dict[str, str]:
    """``published`` / ``assumed`` / ``unknown`` for a battery's fields."""
    result = {}
    for field in ("voltage", "internal_resistance", "capacity"):
        value = getattr(battery, field)
        if value is None:
            result[field] = "motor voltage" if field == "voltage" else "unknown"
        elif field in battery.assumed:
            result[field] = "assumed"
        else:
            result[field] = "published" if field in battery.published else ""
    return result


def _fmt(value: Any, unit: str | None) -> str:
    if value is None:
        return "[dim]unknown[/dim]"
    text = f"{value:.6g}"
    return f"{text} {unit}" if unit else text


def _components(kind: str, profile: Any) -> dict[str, dict[str, str]]:
    if kind != "robot":
        return {}
    return {
        part: {"name": _part(profile, part).name, "source": _part(profile, part).source}
        for part in ("shell", "tail", "motor", "controller", "battery")
        if _part(profile, part) is not None
    }


def _list(as_json: JsonOpt = False, profiles: ProfilesOpt = None) -> None:
    """List every profile by kind, user folders first, with its file and source.

    A file that cannot be read is listed as broken, with the reason; it does not stop the
    other profiles from loading.
    """
    from rich.markup import escape
    from rich.table import Table

    from tailright.profiles.load import KINDS, list_profiles

    entries = list_profiles(profiles or None)
    if as_json:
        print_json(
            [
                {
                    "kind": e.kind,
                    "name": e.name,
                    "origin": e.origin,
                    "shadowed": e.shadowed,
                    "file": str(e.path),
                    "source": e.source,
                    "description": e.description,
                    "broken": e.broken,
                    "error": e.error or None,
                }
                for e in entries
            ]
        )
        return
    table = Table(title="tailright profiles", show_lines=False)
    table.add_column("kind", no_wrap=True)
    table.add_column("name", no_wrap=True)
    for column in ("origin", "file", "source"):
        table.add_column(column, overflow="fold")
    for e in sorted(entries, key=lambda e: KINDS.index(e.kind)):
        origin = f"{e.origin} (shadowed)" if e.shadowed else e.origin
        if e.broken:
            reason = e.error.removeprefix(f"{_short(e.path)}: ")
            table.add_row(e.kind, e.name, f"{origin}, [bold red]broken[/]", _short(e.path), f"[red]{escape(reason)}[/]")
            continue
        table.add_row(e.kind, e.name, origin, _short(e.path), e.source)
    out_console.print(table)


def _short(path: Path) -> str:
    from tailright.profiles.load import display_path

    return display_path(path)


def _show(
    name: Annotated[
        str,
        typer.Argument(
            metavar="NAME|PATH", help="A profile name (velociroach, wood, pololu-hp-30, carbon-9cm...) or a YAML file."
        ),
    ],
    sets: SetOpt = None,
    as_json: JsonOpt = False,
    profiles: ProfilesOpt = None,
) -> None:
    """Show every parameter of a robot, surface, motor, shell, tail, controller or battery in the paper's units
    and in SI.

    With --set, show a robot or surface after the overrides (the check a simulation would do).
    """
    from rich.table import Table

    from tailright.profiles.load import load_any
    from tailright.profiles.overrides import parse_override

    kind, profile, path = load_any(name, profiles or None)
    if sets:
        profile = _with_overrides(kind, profile, sets, profiles or None)
    rows = parameter_rows(kind, profile, {parse_override(text)[0] for text in sets or ()})
    info = {
        "kind": kind,
        "name": profile.name,
        "file": str(path),
        "source": profile.source,
        "description": getattr(profile, "description", ""),
        "components": _components(kind, profile),
        "parameters": rows,
    }
    if as_json:
        print_json(info)
        return
    table = Table(title=f"{kind} {profile.name}", caption=f"{_short(path)} — {profile.source}", caption_justify="left")
    table.add_column("parameter", no_wrap=True)
    for column in ("symbol", "value (paper units)", "SI", "note"):
        table.add_column(column, overflow="fold")
    for row in rows:
        table.add_row(
            row["path"],
            row["symbol"],
            _fmt(row["value"], row["unit"]),
            _fmt(row["si"], row["si_unit"]),
            row["provenance"],
        )
    out_console.print(table)
    for part, comp in info["components"].items():
        out_console.print(f"[bold]{part}[/bold]: {comp['name']} — {comp['source']}")


def _with_overrides(kind: str, profile: Any, sets: list[str], profiles: list[Path] | None = None) -> Any:
    """Apply ``--set`` to a robot (``body/shell/tail/motor.*``, ``motor=NAME``) or a surface (``surface.*``)."""
    from tailright.errors import TailrightInputError
    from tailright.profiles.load import load_robot
    from tailright.profiles.overrides import apply_overrides, parse_override
    from tailright.profiles.schema import Surface

    if kind not in ("robot", "surface"):
        raise TailrightInputError(f"--set applies to a robot or a surface, not to a {kind}", source="--set")
    for text in sets:
        path, _ = parse_override(text)
        if (path.startswith("surface.")) != (kind == "surface"):
            raise TailrightInputError(f"this path does not belong to a {kind} profile", source="--set", key=path)
    if kind == "robot":
        return apply_overrides(profile, Surface(name="-", mu_body=0.0, mu_tail=0.0), sets, profiles)[0]
    return apply_overrides(load_robot("velociroach"), profile, sets, profiles)[1]


def _examples(*lines: str) -> str:
    """An epilog with each example on its own line (typer's rich help joins lines that no blank line parts)."""
    return "Examples:\n\n" + "\n\n".join(f"  [bold]{line}[/bold]" for line in lines) + "\n"


def register(app: typer.Typer) -> None:
    """Add the ``profiles`` command group to ``app``."""
    group = typer.Typer(
        help="Hardware profiles: robots, shells, tails, motors, surfaces, controllers and batteries.",
        no_args_is_help=True,
        epilog=_examples("tailright profiles list", "tailright profiles show velociroach"),
    )
    group.command(
        "list",
        epilog=_examples("tailright profiles list", "tailright profiles list --profiles ./my-profiles --json"),
    )(_list)
    group.command(
        "show",
        epilog=_examples(
            "tailright profiles show velociroach",
            "tailright profiles show wood --json",
            "tailright profiles show ./my-robot.yaml",
            "tailright profiles show velociroach --set tail.length=12cm",
        ),
    )(_show)
    app.add_typer(group, name="profiles")
