"""``tailright motor-size``: rank the motor catalog (and a gear-ratio family) for a robot's tail."""

from __future__ import annotations

import time
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from tailright.cli.common import (
    BatteryOpt,
    ControllerOpt,
    JsonOpt,
    ProfilesOpt,
    RobotOpt,
    Roll,
    RollOpt,
    SetOpt,
    TerrainSeedOpt,
)
from tailright.cli.compare import PaperSlipOpt
from tailright.cli.maneuver_options import Flight
from tailright.design.motor_size import DEFAULT_FLIGHT

if TYPE_CHECKING:
    from tailright.design.motor_size import MotorEvaluation, MotorSizing

_DEFAULT_FLIGHT = Flight(DEFAULT_FLIGHT)


class RankBy(StrEnum):
    """The first ranking criterion of feasible motors (design.motor_size.RANK_BY)."""

    righting_time = "righting_time"
    settle_time = "settle_time"
    battery_energy = "battery_energy"


EPILOG = """Examples:

  tailright motor-size --robot velociroach

  tailright motor-size --flight paper      (the paper's rule: the maneuver ends at 180 deg)

  tailright motor-size --gear-ratios 5:300 --voltage 3.7V --out motors.parquet

  tailright motor-size -s wood -s tile --max-stall-current 1A --safety-factor 2 --json

  tailright motor-size --controller swing --rank-by settle_time      (the PID swing from the 1S LiPo)

  tailright motor-size --controller swing --rank-by battery_energy
"""


def register(app: typer.Typer) -> None:
    """Add ``motor-size`` to the app."""
    app.command(
        "motor-size",
        epilog=EPILOG,
        help="Evaluate every catalog motor (and optionally a continuous gear-ratio family) for the robot's tail: "
        "quasi-static torque margin, the outcome and righting time of the physical maneuver on each surface "
        "(over-rotation is a failure), power, mass; rank the feasible ones.",
    )(motor_size)


def _parse_ratios(text: str) -> tuple[float, float]:
    from tailright.errors import TailrightInputError

    parts = text.split(":")
    try:
        low, high = (float(p) for p in parts)
    except ValueError:
        raise TailrightInputError(f"expected LOW:HIGH such as 5:300, got {text!r}", source="--gear-ratios") from None
    if not (0 < low <= high < float("inf")):
        raise TailrightInputError(f"expected 0 < LOW <= HIGH, got {text!r}", source="--gear-ratios")
    return low, high


def _positive(text: str | None, dimension: str, source: str) -> float | None:
    from tailright.errors import TailrightInputError
    from tailright.units import parse_quantity

    if text is None:
        return None
    value = parse_quantity(text, dimension, source=source)
    if not value > 0:
        raise TailrightInputError(f"expected a positive {dimension}, got {text!r}", source=source)
    return value


def mean_planes(surfaces: list[Any]) -> list[Any]:
    """Without ``--terrain-seed``, rough surfaces are compared on their mean plane (:func:`mean_plane_note` says
    so): one random profile would rank the motors by its luck; ``--terrain-seed N`` uses the profile of seed N."""
    import dataclasses

    return [
        dataclasses.replace(s, roughness=0.0, roughness_length=0.0, terrain_seed=0.0, assumed=())
        if s.roughness > 0
        else s
        for s in surfaces
    ]


def mean_plane_note(surfaces: list[Any], flight: str) -> None:
    """The note on stderr that :func:`mean_planes` left the rough surfaces' roughness out."""
    from tailright.cli.common import err_console

    rough = [s.name for s in surfaces if s.roughness > 0]
    if rough and flight == "physical":
        err_console.print(
            f"[yellow]note[/]: {', '.join(rough)} compared on the mean plane (their roughness left out); "
            "--terrain-seed N runs each on its rough profile of seed N",
            soft_wrap=True,
        )


SurfacesOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--surface",
        "-s",
        metavar="NAME|PATH",
        help="Surface to right on (repeatable) \\[default: Table II's seven].",
    ),
]
SafetyFactorOpt = Annotated[
    float,
    typer.Option(
        "--safety-factor", min=0.01, help="Stall torque must be at least this times the quasi-static requirement."
    ),
]
VoltageOpt = Annotated[
    str | None,
    typer.Option(
        "--voltage", metavar="VOLTAGE", help="Drive every motor at this voltage \\[default: its catalog voltage]."
    ),
]
MaxStallCurrentOpt = Annotated[
    str | None, typer.Option("--max-stall-current", metavar="CURRENT", help="Largest stall current allowed.")
]
GearRatiosOpt = Annotated[
    str | None,
    typer.Option(
        "--gear-ratios",
        metavar="LOW:HIGH",
        help="Also evaluate a continuous gear-ratio family of one motor line over this range.",
    ),
]
RatioPointsOpt = Annotated[
    int, typer.Option("--ratio-points", min=2, help="Gear ratios sampled in the family (log-spaced).")
]
LineOpt = Annotated[
    str | None,
    typer.Option("--line", metavar="NAME", help="Motor line of the family \\[default: the robot's motor's line]."),
]
FlightOpt = Annotated[
    Flight,
    typer.Option(
        "--flight",
        help="physical: the whole maneuver (impacts, the tail lock, landing; a motor is judged by its outcome). "
        "paper: the paper's rule, which ends at 180 deg (reproduces the paper's ranking). "
        "ballistic: see tailright simulate --help.",
    ),
]
OutOpt = Annotated[
    Path | None,
    typer.Option(
        "--out",
        metavar="FILE.parquet|FILE.csv|FILE.json",
        help="Write every evaluated motor as a table (a .csv with its provenance in FILE.csv.json).",
    ),
]
RankByOpt = Annotated[
    RankBy,
    typer.Option(
        "--rank-by",
        help="Rank feasible motors first by their worst righting time (180 deg), their worst settle time "
        "(at rest on the legs), or the most battery energy a maneuver draws (needs --controller or --battery).",
    ),
]


def motor_size(
    robot: RobotOpt = "velociroach",
    surfaces: SurfacesOpt = None,
    safety_factor: SafetyFactorOpt = 1.5,
    voltage: VoltageOpt = None,
    max_mass: Annotated[str | None, typer.Option("--max-mass", metavar="MASS", help="Heaviest motor allowed.")] = None,
    max_stall_current: MaxStallCurrentOpt = None,
    gear_ratios: GearRatiosOpt = None,
    ratio_points: RatioPointsOpt = 40,
    line: LineOpt = None,
    paper_slip: PaperSlipOpt = False,
    flight: FlightOpt = _DEFAULT_FLIGHT,
    out: OutOpt = None,
    rank_by: RankByOpt = RankBy.righting_time,
    controller: ControllerOpt = None,
    battery: BatteryOpt = None,
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    terrain_seed: TerrainSeedOpt = None,
    roll: RollOpt = Roll.uphill,
    model: ModelOpt = "planar",
    as_json: JsonOpt = False,
) -> None:
    """Rank motors for the robot's tail and show how a line's gear ratio trades torque for speed."""
    from tailright.cli.common import (
        err_console,
        print_json,
        resolve_inputs,
        terrain_note,
        warm_fast_solver,
        with_terrain_seed,
    )
    from tailright.design.motor_size import SizingOptions, size_motors
    from tailright.design.paper import PAPER_INITIAL_SLIP, PAPER_SURFACES
    from tailright.errors import TailrightInputError
    from tailright.export import TABLE_SUFFIXES
    from tailright.profiles.catalog import catalog

    if out is not None and out.suffix not in TABLE_SUFFIXES:
        raise TailrightInputError(
            f"expected a file name ending in {', '.join(TABLE_SUFFIXES)}, got {str(out)!r}", source="--out"
        )
    for item in sets or []:
        if item.strip().startswith("motor."):
            raise TailrightInputError(
                f"motor-size replaces the robot's motor with each candidate, so {item!r} would have no effect",
                source="--set",
            )
    volts = _positive(voltage, "voltage", "--voltage")
    dirs = list(profiles) if profiles else None
    sets = with_terrain_seed(sets, terrain_seed)
    loaded = [
        resolve_inputs(robot, name, sets, profiles, controller=controller, battery=battery)
        for name in (surfaces or PAPER_SURFACES)
    ]
    robot_profile = loaded[0][0]
    surface_profiles = [surface for _, surface in loaded]
    rough_surfaces = surface_profiles
    if terrain_seed is None:
        surface_profiles = mean_planes(surface_profiles)
    motors = catalog(dirs)
    if volts is not None:
        motors = [m.at_voltage(volts) for m in motors]
    family, family_line, base_name = _gear_family(gear_ratios, line, ratio_points, robot_profile, dirs, volts)
    options = SizingOptions(
        safety_factor=safety_factor,
        max_mass=_positive(max_mass, "mass", "--max-mass"),
        max_stall_current=_positive(max_stall_current, "current", "--max-stall-current"),
        initial_slip=dict(PAPER_INITIAL_SLIP) if paper_slip else {},
        flight=flight.value,
        rank_by=rank_by.value,
        roll=roll.value,
        model=_check_model(model, flight.value, paper_slip, roll.value),
    )
    from tailright.cli.maneuver_options import check_controller_flight

    check_controller_flight(robot_profile, flight.value)
    if rank_by.value == "battery_energy" and not robot_profile.has_drive:
        raise TailrightInputError(
            "ranks by the energy drawn from a battery, which the ideal torque law has none of: add --battery "
            "(and --controller) or rank by righting_time or settle_time",
            source="--rank-by battery_energy",
        )
    if terrain_seed is not None:
        for surface_profile in surface_profiles:
            terrain_note(surface_profile, flight.value)
    else:
        mean_plane_note(rough_surfaces, flight.value)
    count = (len(motors) + len(family)) * len(surface_profiles)
    err_console.print(f"evaluating {len(motors) + len(family)} motors on {len(surface_profiles)} surfaces ...")
    if options.solver == "fast":
        warm_fast_solver(robot_profile, surface_profiles[0])
    started = time.perf_counter()
    sizing = size_motors(
        robot_profile,
        surface_profiles,
        motors,
        options,
        family=family,
        family_line=family_line,
        family_base_name=base_name,
    )
    elapsed = time.perf_counter() - started
    err_console.print(f"{count} righting simulations in {elapsed:.2f} s")
    if out is not None:
        _write_table(sizing, out)
        err_console.print(f"table written to [bold]{out}[/]")
    if as_json:
        data = sizing.to_dict()
        data["elapsed_s"] = elapsed
        print_json(data)
    else:
        _render(sizing)


ModelOpt = Annotated[
    str,
    typer.Option(
        "--model",
        metavar="planar|3d",
        help="3d: judge every candidate in 3D on MuJoCo (the 3d extra; the physical maneuver, flat ground (the rocks' "
        "mean plane), the paper's torque law, about 0.3 s per run): no --paper-slip, --roll, --controller or "
        "--battery.",
    ),
]


def _check_model(model: str, flight: str, paper_slip: bool, roll: str) -> str:
    """``--model``: ``planar`` or ``3d`` (with what the 3D model takes); a one-line error otherwise."""
    from tailright.errors import TailrightInputError

    if model not in ("planar", "3d"):
        raise TailrightInputError(f"expected planar or 3d, got {model!r}", source="--model")
    if model == "3d":
        for given, name in (
            (flight != "physical", f"--flight {flight}"),
            (paper_slip, "--paper-slip"),
            (roll != "uphill", "--roll"),
        ):
            if given:
                raise TailrightInputError(
                    f"the 3D model runs the physical maneuver uphill from rest: drop {name}", source="--model 3d"
                )
    return model


def _gear_family(
    gear_ratios: str | None,
    line: str | None,
    ratio_points: int,
    robot_profile: Any,
    dirs: list[Any] | None,
    volts: float | None,
) -> tuple[list[Any], str | None, str | None]:
    """``(family, its line, the catalog motor it re-gears)`` of ``--gear-ratios`` (empty without it)."""
    from tailright.design.motor_size import family_base, log_spaced_ratios
    from tailright.errors import TailrightInputError
    from tailright.profiles.catalog import catalog, gear_ratio_family, motor_line

    family: list[Any] = []
    family_line: str | None = None
    base_name: str | None = None
    if gear_ratios is not None:
        low, high = _parse_ratios(gear_ratios)
        family_line = line or robot_profile.motor.line
        if not family_line:
            raise TailrightInputError("the robot's motor belongs to no line: name one with --line", source="--line")
        members = motor_line(family_line, dirs)
        if not members:
            known = sorted({m.line for m in catalog(dirs) if m.line})
            raise TailrightInputError(
                f"no catalog motor of line {family_line!r}; lines: {', '.join(known)}", source="--line"
            )
        base = family_base(members, robot_profile.motor.gear_ratio)
        base_name = base.name
        if volts is not None:
            base = base.at_voltage(volts)
        family = gear_ratio_family(base, log_spaced_ratios(low, high, ratio_points))
    elif line is not None:
        raise TailrightInputError("--line names the motor line of a --gear-ratios family", source="--line")
    return family, family_line, base_name


def _write_table(sizing: MotorSizing, path: Path) -> None:
    """Every evaluated motor as one typed Parquet table with the settings in its metadata (atomic)."""
    import dataclasses

    from tailright import __version__
    from tailright.export import write_table
    from tailright.io import rows_to_table, table_schema

    rows = sizing.rows()
    kinds = {bool: "bool", int: "int64", float: "float64", str: "string"}
    types = {
        "rank": "int64",
        "gear_ratio": "float64",
        "mass_g": "float64",
        "body_mass_change_g": "float64",
        "stall_current_A": "float64",
    }
    for row in rows:
        for key, value in row.items():
            if value is not None and key not in types:
                types[key] = kinds.get(type(value), "string")
    columns = [(key, types.get(key, "float64")) for key in rows[0]] if rows else []
    metadata = {
        "tailright_version": __version__,
        "command": "motor-size",
        "robot": sizing.robot,
        "options": dataclasses.asdict(sizing.options),
        "surfaces": [dataclasses.asdict(req) for req in sizing.requirements],
        "family_line": sizing.family_line,
        "family_base": sizing.family_base,
    }
    write_table(rows_to_table(rows, table_schema(columns, metadata)), path)


def _ms(value: float | None) -> str:
    return "—" if value is None else f"{value:.1f}"


def _grams(change: float | None, *, unit: bool = True) -> str:
    """A body-mass change in grams with its sign (``+15 g``, ``0 g``); ``?`` when a motor mass is unknown."""
    if change is None:
        return "?"
    text = "0" if change == 0 else f"{change * 1e3:+.3g}"
    return f"{text} g" if unit else text


def _mass_line(sizing: MotorSizing) -> str:
    """The robot's body mass, the motor mass it includes, and what a swap does to it."""
    body = "unknown" if sizing.body_mass is None else f"{sizing.body_mass * 1e3:.4g} g"
    motor = "of unknown mass" if sizing.motor_mass is None else f"{sizing.motor_mass * 1e3:.3g} g"
    return (
        f"body mass m_b {body} with its own motor {sizing.motor} ({motor}); each candidate replaces it, "
        "changing m_b by the difference of the motor masses (Δm_b; ? where a mass is unknown)"
    )


def _render(sizing: MotorSizing) -> None:
    from tailright.cli.common import out_console
    from tailright.design.motor_size import family_trend

    reqs = ", ".join(f"{r.surface} {r.required_torque * 1e3:.1f}" for r in sizing.requirements)
    out_console.print(
        f"[bold]{sizing.robot}[/]: quasi-static required torque (mN·m) {reqs}; "
        f"safety factor {sizing.options.safety_factor:g}"
    )
    out_console.print(_mass_line(sizing))
    physical = sizing.options.flight == "physical"
    order = (
        "worst-case righting time, then decided time, then mass" if physical else "worst-case righting time, then mass"
    )
    if sizing.options.rank_by != "righting_time":
        order = f"worst-case {sizing.options.rank_by.replace('_', ' ')}, then " + order
    rule = "the physical maneuver" if physical else f"the {sizing.options.flight} flight rule"
    if sizing.options.model == "3d":
        rule += " in 3D (MuJoCo)"
    table = _table(
        f"Catalog motors with {rule} (feasible: righted on every surface; safety factor met first, then by {order})",
        with_name=True,
        sizing=sizing,
    )
    for e in sizing.catalog:
        table.add_row(*_cells(e, sizing, with_name=True))
    out_console.print(table)
    best = sizing.best
    if best is not None:
        out_console.print(
            f"best: [bold green]{best.motor.name}[/] at {best.motor.voltage:g} V, worst case "
            f"{_ms(best.worst_righting_time and best.worst_righting_time * 1e3)} ms on {best.worst_surface}"
        )
    else:
        out_console.print("[red]no catalog motor is feasible[/]")
    if sizing.family_line is None:
        return
    first = sizing.family[0].motor
    mass = "" if first.mass is None else f", {first.mass * 1e3:g} g (Δm_b {_grams(sizing.family[0].body_mass_change)})"
    family = _table(
        f"Gear-ratio family of {sizing.family_line} at {first.voltage:g} V{mass} (re-geared from {sizing.family_base})",
        with_name=False,
        sizing=sizing,
    )
    for e in sizing.family:
        family.add_row(*_cells(e, sizing, with_name=False))
    out_console.print(family)
    trend = family_trend(sizing.family)
    fbest = sizing.family_best
    parts = []
    if trend["stalls_up_to"] is not None:
        parts.append(f"stalls up to {trend['stalls_up_to']:g}:1 (too little torque)")
    if trend["window"] is not None:
        parts.append(
            f"rights everywhere from {trend['window'][0]:g}:1 to {trend['window'][1]:g}:1, fastest at "
            f"{trend['fastest_gear_ratio']:g}:1 ({trend['fastest_worst_righting_time_ms']:.1f} ms worst case)"
        )
    if trend["slower_above_fastest"]:
        parts.append(f"slower above it (too little speed; up to {trend['slowest_above_fastest_ms']:.1f} ms)")
    if trend["over_rotates_from"] is not None:
        parts.append(f"from {trend['over_rotates_from']:g}:1 the robot over-rotates past its legs (too much torque)")
    if trend["lifts_from"] is not None:
        parts.append(f"from {trend['lifts_from']:g}:1 the stall torque lifts the shell off on the stuck tail")
    out_console.print("; ".join(parts) + ".")
    if fbest is not None:
        out_console.print(f"best ratio of the family: [bold green]{fbest.motor.gear_ratio:g}:1[/]")
    else:
        out_console.print("[red]no ratio of the family is feasible[/]")


_COLUMNS = (
    "#",
    "motor",
    "V",
    "ratio",
    "τs mN·m",
    "ω rad/s",
    "margin",
    "worst ms",
    "mean ms",
    "decided ms",
    "settle ms",
    "battery J",
    "W",
    "g",
    "Δm_b g",
    "verdict",
)
_NARROW_DROPS = {"ω rad/s", "mean ms", "W", "g", "Δm_b g"}
_NARROWEST_DROPS = {"V", "decided ms", "settle ms", "battery J"}
"""Also left out below :data:`_NARROW` columns (an 80-column terminal keeps rank, motor, ratio, stall torque,
margin, worst time and the verdict; ``--json``/``--out`` have every value)."""
_NARROW = 100
_PHYSICAL_ONLY = {"decided ms", "settle ms"}
"""Columns of the physical maneuver only: the paper's rule decides nothing after 180 deg."""
"""Columns left out on a terminal narrower than :data:`_WIDE` (the rank and verdict must stay readable)."""
_WIDE = 130


def _shown(name: str, *, with_name: bool, sizing: MotorSizing) -> bool:
    from tailright.cli.common import out_console

    if name in ("motor", "V", "g", "Δm_b g") and not with_name:
        return False
    if name in _PHYSICAL_ONLY and sizing.options.flight != "physical":
        return False
    if name == "battery J" and not any(r.battery_energy is not None for e in sizing.evaluations for r in e.runs):
        return False  # the ideal torque law: no electrical model
    if out_console.width < _NARROW and name in _NARROWEST_DROPS:
        return False
    return not (out_console.width < _WIDE and name in _NARROW_DROPS)


def _table(title: str, *, with_name: bool, sizing: MotorSizing) -> Any:
    from rich import box
    from rich.table import Table

    table = Table(
        title=title,
        title_justify="left",
        caption="τs stall torque, ω no-load speed, W peak power, g mass, Δm_b body-mass change"
        + ("; V, τs, ω, W and the margin as the drive runs each motor" if _driven(sizing) else "")
        + ("; decided: when the outcome was decided (worst case)" if sizing.options.flight == "physical" else "")
        + "; full reasons: --json or --out",
        caption_justify="left",
        box=box.SIMPLE_HEAD,
        padding=(0, 1),
        collapse_padding=True,
        pad_edge=False,
    )
    for name in _COLUMNS:
        if not _shown(name, with_name=with_name, sizing=sizing):
            continue
        left = name in ("motor", "verdict")
        table.add_column(
            name,
            justify="left" if left else "right",
            no_wrap=name != "verdict",
            min_width=14 if left else len(name),  # a number column never shrinks below its header (no "…")
        )
    return table


def _driven(sizing: MotorSizing) -> bool:
    """Whether the motors run on a drive (a controller or battery): the table shows the drive's figures."""
    return any(e.driven is not None for e in sizing.evaluations)


def _verdict(e: MotorEvaluation, sizing: MotorSizing) -> str:
    """A few words for the table; the full reason is in ``e.reason``."""
    options, motor, tags = sizing.options, e.motor, []
    if e.feasible:
        if e.meets_safety_factor:
            return "[green]feasible[/]"
        return f"[yellow]feasible, margin < {options.safety_factor:g}[/]"
    if any(not req.feasible for req in sizing.requirements):
        tags.append("tail too short")
    if e.margin < 1.0:
        tags.append("margin < 1")
    failures: dict[str, int] = {}
    for run in e.runs:
        if not run.righted:
            failures[run.reason or "failed"] = failures.get(run.reason or "failed", 0) + 1
    words = {
        "stalled": "stalls",
        "over_rotated": "over-rotates",
        "fell_back": "falls back",
        "propped": "propped",
        "tumbling": "tumbles",
        "lifted_without_rotation": "lifts off",  # the paper's rule only
        "timeout": "too slow",
        # no verdict on the motor: the model cannot say (shown apart from the failures)
        "ambiguous_contact": "undecided",
        "inconsistent_contact": "undecided",
        "too_many_switches": "undecided",
    }
    undecided = sum(n for reason, n in failures.items() if words.get(reason) == "undecided")
    tags += [
        f"{words.get(reason, reason.replace('_', ' '))} ×{n}"
        for reason, n in failures.items()
        if words.get(reason) != "undecided"
    ]
    if undecided:
        tags.append(f"undecided ×{undecided}")
    if options.max_mass is not None and (motor.mass is None or motor.mass > options.max_mass):
        tags.append("mass")
    if options.max_stall_current is not None and (
        motor.stall_current is None or motor.stall_current > options.max_stall_current
    ):
        tags.append("current?" if motor.stall_current is None else "current")
    color = "yellow" if undecided and len(tags) == 1 else "red"  # no verdict on the motor, not a failure
    return f"[{color}]" + ", ".join(tags) + "[/]"


def _cells(e: MotorEvaluation, sizing: MotorSizing, *, with_name: bool) -> list[str]:
    m = e.shown  # with a drive: the voltage, stall torque and speed the drive gives the motor
    worst, mean, decided = e.worst_righting_time, e.mean_righting_time, e.worst_decided_time
    cells = {
        "#": "" if e.rank is None else str(e.rank),
        "motor": m.name,
        "V": f"{m.voltage:g}",
        "ratio": "—" if m.gear_ratio is None else f"{m.gear_ratio:.4g}",
        "τs mN·m": f"{m.stall_torque * 1e3:.1f}",
        "ω rad/s": f"{m.no_load_speed:.1f}",
        "margin": f"{e.margin:.2f}",
        "worst ms": _ms(None if worst is None else worst * 1e3),
        "mean ms": _ms(None if mean is None else mean * 1e3),
        "decided ms": _ms(None if decided is None else decided * 1e3),
        "settle ms": _ms(None if e.worst_settle_time is None else e.worst_settle_time * 1e3),
        "battery J": "—" if e.worst_battery_energy is None else f"{e.worst_battery_energy:.3f}",
        "W": f"{m.peak_power:.2f}",
        "g": "—" if m.mass is None else f"{m.mass * 1e3:g}",
        "Δm_b g": _grams(e.body_mass_change, unit=False),
        "verdict": _verdict(e, sizing),
    }
    return [cells[name] for name in _COLUMNS if _shown(name, with_name=with_name, sizing=sizing)]
