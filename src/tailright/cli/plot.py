"""``tailright plot``: the paper's figures from a maneuver or a sweep table (PNG or SVG)."""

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
from tailright.cli._measured import MeasuredOpt
from tailright.cli.common import BatteryOpt, ControllerOpt, ProfilesOpt, RobotOpt, SetOpt

EPILOG = """Examples:

  tailright plot trajectory --surface wood --out fig5.png

  tailright plot trajectory --trajectory traj.parquet --out fig5.svg

  tailright plot telemetry --controller reflex --out fig11.png

  tailright plot fig4a sweeps/fig4a.parquet --out fig4a.png

  tailright plot heatmap sweeps/fig6b.parquet --x tail_length_cm --y mu_body --z righting_time_ms --out map.png

  tailright plot slope -s wood -s fixed-rocks --out slope.png

  tailright plot sensitivity sobol.json --out sobol.png
"""


def _examples(*lines: str) -> str:
    """A subcommand's own epilog: each example on its own line."""
    return "Examples:\n\n" + "\n\n".join(f"  {line}" for line in lines) + "\n"


EXAMPLES = {
    "trajectory": _examples(
        "tailright plot trajectory --surface wood --out fig5.png",
        "tailright plot trajectory --trajectory traj.parquet --out fig5.svg      (the robot the file records)",
        "tailright plot trajectory -s polystyrene --set tail.length=12cm --out poly.png --size 10x8",
        "tailright plot trajectory --flight physical --out physical.png      (impacts, tail lock, landing marked)",
        "tailright plot trajectory --flight physical --measured telemetry.csv --out compare.png      "
        "(measured traces and their RMS deviation)",
    ),
    "telemetry": _examples(
        "tailright plot telemetry --out telemetry.png      (the swing PID on wood, from the 1S LiPo)",
        "tailright plot telemetry --controller reflex --set motor.stall_torque=22mN*m --out reflex.png",
        "tailright plot telemetry --trajectory traj.parquet --out telemetry.svg      (a simulate --out file)",
        "tailright plot telemetry --measured telemetry.csv --out compare.png      (measured angles, current, voltage)",
    ),
    "fig4a": _examples(
        "tailright plot fig4a sweeps/fig4a.parquet --out fig4a.png",
        "tailright plot fig4a sweeps/fig4a.parquet --motor pololu-hp-6v-30 --out fig4a-hp.png",
    ),
    "fig4b": _examples("tailright plot fig4b sweeps/fig4b.parquet --out fig4b.png"),
    "fig6a": _examples("tailright plot fig6a sweeps/fig6a.parquet --out fig6a.svg"),
    "fig6b": _examples(
        "tailright plot fig6b sweeps/fig6b.parquet --out fig6b.png",
        "tailright plot fig6b my-mu-body-sweep.parquet --out mu.png      (mu_tail fixed: the legend gives both)",
    ),
    "pareto": _examples(
        "tailright plot pareto build/optimize.parquet --out pareto.png",
        "tailright plot pareto build/optimize.parquet --x added_mass_g --y worst_righting_time_ms --out p.svg",
    ),
    "slope": _examples(
        "tailright plot slope --out slope.png      (the robot on wood, -20 to +30 deg)",
        "tailright plot slope -s wood -s polystyrene -s fixed-rocks --from -10deg --to 25deg --out slope.svg",
        "tailright plot slope my-slope-sweep.parquet --out slope.png      (a quasi-static sweep over surface.slope)",
    ),
    "success": _examples(
        "tailright plot success montecarlo.summary.parquet --out success.png      (one design axis: CI error bars)",
        "tailright plot success mc.summary.parquet --x tail_length_cm --y mu_body --out success-map.png",
    ),
    "histogram": _examples(
        "tailright plot histogram montecarlo.parquet --design 0 --out times.png      (design_index 0)",
        "tailright plot histogram montecarlo.parquet --design 76d6b07e7cca51b1 --column settle_time_ms --out s.png",
    ),
    "sensitivity": _examples(
        "tailright plot sensitivity sobol.json --out sobol.png      (sobol.json: what sensitivity --json printed)",
        "tailright plot sensitivity sobol.json --out sobol.svg --size 8x10",
    ),
    "heatmap": _examples(
        "tailright plot heatmap sweeps/fig6b.parquet --x tail_length_cm --y mu_body --z righting_time_ms --out map.png",
        "tailright plot heatmap sweeps/fig4b.parquet --x shell_minor_radius_cm --y shell_offset_cm "
        "--z required_torque_mNm --out fig4b-map.png --title 'torque over shell shape'",
    ),
}

OutOpt = Annotated[Path, typer.Option("--out", "-o", metavar="FILE.png|FILE.svg", help="Image to write (by suffix).")]
TableArg = Annotated[Path, typer.Argument(metavar="TABLE.parquet", help="A sweep table (tailright sweep).")]
SizeOpt = Annotated[str, typer.Option("--size", metavar="WxH", help="Figure size in inches.")]
DpiOpt = Annotated[int, typer.Option("--dpi", metavar="N", help="Pixels per inch (PNG).")]

app = typer.Typer(
    name="plot",
    help="Plot the paper's figures: a maneuver (Fig. 5), the tail drive's telemetry (Figs. 8, 11) or a sweep "
    "table (Fig. 4a/4b, 6a/6b, any heatmap), and the quasi-static torque against slope.",
    epilog=EPILOG,
    no_args_is_help=True,
    rich_markup_mode="rich",
)


def register(main_app: typer.Typer) -> None:
    """Add the ``plot`` group to the app."""
    main_app.add_typer(app, name="plot")


def _table(path: Path) -> Any:
    import pandas as pd

    from tailright.errors import TailrightInputError

    where = f"TABLE.parquet {path}"
    if not path.is_file():
        raise TailrightInputError("no such file", source=where)
    try:
        return pd.read_parquet(path)
    except Exception as exc:  # pyarrow's errors
        raise TailrightInputError(f"not a Parquet file: {exc}", source=where) from None


def _save(figure: Any, out: Path, dpi: int) -> None:
    from tailright.cli.common import err_console
    from tailright.plots.figure import save_figure

    save_figure(figure, out, dpi=dpi)
    err_console.print(f"figure written to [bold]{out}[/]")


def _check_out(out: Path) -> None:
    from tailright.errors import TailrightInputError
    from tailright.plots.figure import FIGURE_SUFFIXES, require_matplotlib

    if out.suffix.lower() not in FIGURE_SUFFIXES:
        raise TailrightInputError(f"expected a .png or .svg file name, got {str(out)!r}", source="--out")
    require_matplotlib()


@app.command("trajectory", epilog=EXAMPLES["trajectory"])
def trajectory_cmd(
    out: OutOpt,
    trajectory: TrajectoryOpt = None,
    robot: ManeuverRobotOpt = None,
    surface: ManeuverSurfaceOpt = None,
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    flight: FlightOpt = Flight.paper,
    initial_slip: InitialSlipOpt = "0 m/s",
    measured: MeasuredOpt = None,
    size: SizeOpt = "8x8",
    dpi: DpiOpt = 100,
) -> None:
    """Fig. 5 layout: contact modes, body and tail angle, contact forces (x weight), motor torque vs time;
    with --measured, the measured angles over the simulated ones and the body angle's RMS deviation."""
    from tailright.cli._maneuver import maneuver_frame, parse_size
    from tailright.plots.trajectory import trajectory_figure

    _check_out(out)
    figsize = parse_size(size)
    telemetry = _read_measured(measured)
    frame, robot_profile, _surface, title, marks = maneuver_frame(
        trajectory, robot, surface, sets, profiles, flight, initial_slip
    )
    traces = _measured_frame(telemetry)
    figure = trajectory_figure(
        frame, weight=robot_profile.weight, title=title, size=figsize, marks=marks, measured=traces
    )
    _save(figure, out, dpi)
    _print_measured(measured, telemetry, frame)


@app.command("telemetry", epilog=EXAMPLES["telemetry"])
def telemetry_cmd(
    out: OutOpt,
    trajectory: TrajectoryOpt = None,
    robot: ManeuverRobotOpt = None,
    surface: ManeuverSurfaceOpt = None,
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    controller: ControllerOpt = "swing",
    battery: BatteryOpt = None,
    flight: FlightOpt = Flight.physical,
    initial_slip: InitialSlipOpt = "0 m/s",
    measured: MeasuredOpt = None,
    size: SizeOpt = "8x9",
    dpi: DpiOpt = 100,
) -> None:
    """Figs. 8 and 11 layout: tail angle with its reference and targets, body angle, voltages and currents vs time,
    the inverted intervals shaded (the physical maneuver with a controller: swing by default); with --measured,
    the measured traces over the simulated ones and the body angle's RMS deviation."""
    import math

    from tailright.cli._maneuver import maneuver_frame, parse_size
    from tailright.plots.telemetry import telemetry_figure

    _check_out(out)
    figsize = parse_size(size)
    telemetry = _read_measured(measured)
    frame, robot_profile, surface_profile, title, marks = maneuver_frame(
        trajectory, robot, surface, sets, profiles, flight, initial_slip, controller=controller, battery=battery
    )
    targets: list[float] = []
    ctrl = robot_profile.controller
    if ctrl is not None and ctrl.kind == "reflex":
        targets = [math.degrees((ctrl.centre or 0) + side * (ctrl.amplitude or 0)) for side in (-1, 1)]
    elif ctrl is not None and ctrl.kind == "swing":
        targets = [180.0]  # the experiments' step (the file or --swing-angle of simulate may differ)
    figure = telemetry_figure(
        frame,
        slope=surface_profile.slope,
        targets_deg=targets,
        title=title,
        size=figsize,
        marks=marks,
        measured=_measured_frame(telemetry),
    )
    _save(figure, out, dpi)
    _print_measured(measured, telemetry, frame)


def _read_measured(path: Path | None) -> Any:
    """The ``--measured`` telemetry (read before the maneuver runs: a bad file fails at once), or ``None``."""
    from tailright.cli._measured import read_measured

    return None if path is None else read_measured(path)


def _measured_frame(telemetry: Any) -> Any:
    from tailright.calibration.data import telemetry_frame

    return None if telemetry is None else telemetry_frame(telemetry)


def _print_measured(path: Path | None, telemetry: Any, frame: Any) -> None:
    """The body angle's RMS deviation on stdout (after the figure's line on stderr)."""
    from tailright.cli._measured import frame_summary, print_summary

    if path is not None and telemetry is not None:
        print_summary(frame_summary(path, telemetry, frame))


@app.command("fig4a", epilog=EXAMPLES["fig4a"])
def fig4a_cmd(
    table: TableArg,
    out: OutOpt,
    motor: Annotated[
        str | None,
        typer.Option(
            "--motor", metavar="NAME|PATH", help="Motor whose stall torque is drawn \\[default: the robot's]."
        ),
    ] = None,
    robot: RobotOpt = "velociroach",
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    size: SizeOpt = "8x5",
    dpi: DpiOpt = 100,
) -> None:
    """Fig. 4a: quasi-static required torque vs tail length, one line per mu, the motor's stall torque as a line."""
    from tailright.cli._maneuver import parse_size
    from tailright.cli.common import from_option, resolve_inputs
    from tailright.plots.sweeps import fig4a_figure
    from tailright.profiles.load import load_motor

    _check_out(out)
    figsize = parse_size(size)
    data = _table(table)
    if motor is not None:
        with from_option("--motor", motor):
            chosen = load_motor(motor, list(profiles) if profiles else None)
    else:
        chosen = resolve_inputs(robot, "wood", sets, profiles)[0].motor
    figure = fig4a_figure(
        data, stall_torque_mNm=chosen.stall_torque * 1e3, motor_label=f"{chosen.name} stall torque", size=figsize
    )
    _save(figure, out, dpi)


def _simple(name: str, doc: str, make: str) -> None:
    def command(table: TableArg, out: OutOpt, size: SizeOpt = "8x5", dpi: DpiOpt = 100) -> None:
        from tailright.cli._maneuver import parse_size
        from tailright.plots import sweeps

        _check_out(out)
        figsize = parse_size(size)
        _save(getattr(sweeps, make)(_table(table), size=figsize), out, dpi)

    command.__doc__ = doc
    app.command(name, epilog=EXAMPLES[name])(command)


_simple(
    "fig4b",
    "Fig. 4b: quasi-static required torque vs shell height radius r_h, one line per offset h_c.",
    "fig4b_figure",
)
_simple("fig6a", "Fig. 6a: aerial righting time vs tail length, one line per tail end mass.", "fig6a_figure")


@app.command("fig6b", epilog=EXAMPLES["fig6b"])
def fig6b_cmd(table: TableArg, out: OutOpt, size: SizeOpt = "8x5", dpi: DpiOpt = 100) -> None:
    """Fig. 6b: terrestrial righting time vs tail length, one line per friction pair (failed maneuvers marked).

    The legend gives mu_body and mu_tail when they differ (a coefficient that was not swept is the
    table's surface, from its metadata), one mu when they are equal.
    """
    from tailright.cli._maneuver import parse_size
    from tailright.plots.sweeps import fig6b_figure

    _check_out(out)
    figsize = parse_size(size)
    data = _table(table)
    fixed = _table_surface(table)
    _save(fig6b_figure(data, mu_body=fixed.get("mu_body"), mu_tail=fixed.get("mu_tail"), size=figsize), out, dpi)


def _table_surface(path: Path) -> dict[str, Any]:
    """The surface a sweep table's metadata records (empty for a table without tailright metadata)."""
    import pyarrow.parquet as pq

    from tailright.io import METADATA_KEY, read_metadata

    if METADATA_KEY not in (pq.read_schema(path).metadata or {}):
        return {}
    surface = read_metadata(path).get("profiles", {}).get("surface")
    return surface if isinstance(surface, dict) else {}


@app.command("heatmap", epilog=EXAMPLES["heatmap"])
def heatmap_cmd(
    table: TableArg,
    out: OutOpt,
    x: Annotated[str, typer.Option("--x", metavar="COLUMN", help="Column along the horizontal axis.")],
    y: Annotated[str, typer.Option("--y", metavar="COLUMN", help="Column along the vertical axis.")],
    z: Annotated[str, typer.Option("--z", metavar="COLUMN", help="Column shown as colour.")],
    title: Annotated[str | None, typer.Option("--title", help="Figure title.")] = None,
    size: SizeOpt = "8x5",
    dpi: DpiOpt = 100,
) -> None:
    """A heatmap of any output over two swept columns of a table."""
    from tailright.cli._maneuver import parse_size
    from tailright.plots.sweeps import heatmap_figure

    _check_out(out)
    figsize = parse_size(size)
    _save(heatmap_figure(_table(table), x=x, y=y, z=z, title=title, size=figsize), out, dpi)


@app.command("success", epilog=EXAMPLES["success"])
def success_cmd(
    table: Annotated[
        Path,
        typer.Argument(
            metavar="T.summary.parquet", help="A Monte-Carlo summary table (tailright sweep with uncertain:)."
        ),
    ],
    out: OutOpt,
    x: Annotated[
        str | None,
        typer.Option(
            "--x", metavar="COLUMN", help="Design column along the horizontal axis \\[default: the first that varies]."
        ),
    ] = None,
    y: Annotated[
        str | None,
        typer.Option(
            "--y",
            metavar="COLUMN",
            help="Design column along the vertical axis (a heatmap) \\[default: "
            "the second that varies; none: error bars].",
        ),
    ] = None,
    title: Annotated[str | None, typer.Option("--title", help="Figure title.")] = None,
    size: SizeOpt = "8x5",
    dpi: DpiOpt = 100,
) -> None:
    """Success probability per design point: a heatmap over two design axes, or one axis with Wilson 95 % bars."""
    from tailright.cli._maneuver import parse_size
    from tailright.plots.montecarlo import success_figure

    _check_out(out)
    _save(success_figure(_table(table), x=x, y=y, title=title, size=parse_size(size)), out, dpi)


@app.command("histogram", epilog=EXAMPLES["histogram"])
def histogram_cmd(
    table: Annotated[Path, typer.Argument(metavar="T.parquet", help="A Monte-Carlo trial table.")],
    out: OutOpt,
    design: Annotated[
        str, typer.Option("--design", metavar="ID", help="The design point: its design_id, or its design_index.")
    ],
    column: Annotated[
        str, typer.Option("--column", metavar="COLUMN", help="The trial column to histogram (successful trials only).")
    ] = "righting_time_ms",
    bins: Annotated[int, typer.Option("--bins", metavar="N", help="Histogram bins.", min=1)] = 20,
    title: Annotated[str | None, typer.Option("--title", help="Figure title.")] = None,
    size: SizeOpt = "8x5",
    dpi: DpiOpt = 100,
) -> None:
    """Histogram of the righting time (or another column) over one design point's successful trials."""
    from tailright.cli._maneuver import parse_size
    from tailright.plots.montecarlo import histogram_figure

    _check_out(out)
    frame = _table(table)
    figure = histogram_figure(
        frame,
        design=design,
        column=column,
        bins=bins,
        title=title,
        size=parse_size(size),
        design_columns=_design_columns(table),
    )
    _save(figure, out, dpi)


def _design_columns(path: Path) -> list[str]:
    """A Monte-Carlo trial table's design columns, from its metadata (none without it)."""
    import pyarrow.parquet as pq

    from tailright.io import METADATA_KEY, read_metadata

    if METADATA_KEY not in (pq.read_schema(path).metadata or {}):
        return []
    return list(read_metadata(path).get("montecarlo", {}).get("design_columns", []))


@app.command("pareto", epilog=EXAMPLES["pareto"])
def pareto_cmd(
    table: Annotated[Path, typer.Argument(metavar="RESULTS.parquet", help="A trial table (tailright optimize).")],
    out: OutOpt,
    x: Annotated[
        str | None, typer.Option("--x", metavar="COLUMN", help="Horizontal axis \\[default: the first objective].")
    ] = None,
    y: Annotated[
        str | None, typer.Option("--y", metavar="COLUMN", help="Vertical axis \\[default: the second objective].")
    ] = None,
    size: SizeOpt = "8x5",
    dpi: DpiOpt = 100,
) -> None:
    """The trials of an optimisation study, objective against objective, with the Pareto front."""
    from tailright.cli._maneuver import parse_size
    from tailright.errors import TailrightInputError
    from tailright.io import read_metadata
    from tailright.plots import pareto_figure

    _check_out(out)
    frame = _table(table)
    objectives = read_metadata(table).get("objectives")
    if read_metadata(table).get("kind") != "optimize" or not objectives:
        raise TailrightInputError("not a trial table of `tailright optimize`", source=f"RESULTS.parquet {table}")
    _save(pareto_figure(frame, objectives, x=x, y=y, size=parse_size(size)), out, dpi)


@app.command("sensitivity", epilog=EXAMPLES["sensitivity"])
def sensitivity_cmd(
    result: Annotated[Path, typer.Argument(metavar="RESULT.json", help="The indices: tailright sensitivity --json.")],
    out: OutOpt,
    size: Annotated[
        str | None,
        typer.Option("--size", metavar="WxH", help="Figure size in inches \\[default: 8 wide, 3.2 per output]."),
    ] = None,
    dpi: DpiOpt = 100,
) -> None:
    """Sobol' indices as bars: one panel per output, S1 and ST per parameter path with their intervals,
    ranked by ST."""
    import json

    from tailright.cli._maneuver import parse_size
    from tailright.errors import TailrightInputError
    from tailright.plots.studies import sensitivity_figure

    _check_out(out)
    figsize = parse_size(size) if size is not None else None
    where = f"RESULT.json {result}"
    if not result.is_file():
        raise TailrightInputError("no such file", source=where)
    try:
        data = json.loads(result.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise TailrightInputError(f"not a JSON document: {exc}", source=where) from None
    try:
        figure = sensitivity_figure(data, size=figsize)
    except TailrightInputError as exc:
        raise TailrightInputError(exc.message, source=where) from None
    _save(figure, out, dpi)


@app.command("slope", epilog=EXAMPLES["slope"])
def slope_cmd(
    out: OutOpt,
    table: Annotated[
        Path | None,
        typer.Argument(
            metavar="[TABLE.parquet]",
            help="A quasi-static sweep table over surface.slope \\[default: compute the curve here].",
        ),
    ] = None,
    robot: RobotOpt = "velociroach",
    surfaces: Annotated[
        list[str] | None,
        typer.Option(
            "--surface", "-s", metavar="NAME|PATH", help="Surface, one line each (repeatable) \\[default: wood]."
        ),
    ] = None,
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    start: Annotated[str, typer.Option("--from", metavar="ANGLE", help="First slope (negative: downhill).")] = "-20deg",
    stop: Annotated[str, typer.Option("--to", metavar="ANGLE", help="Last slope (positive: uphill).")] = "30deg",
    step: Annotated[str, typer.Option("--step", metavar="ANGLE", help="Slope step.")] = "1deg",
    size: SizeOpt = "8x5",
    dpi: DpiOpt = 100,
) -> None:
    """Quasi-static required torque against slope, one line per surface, the motor's stall torque and each
    surface's two slope limits marked: max slope (the shell may slip; filled circle) and max slope rolling
    without slip (diamond). Dashed where the shell slips. Without TABLE the curves are computed here for
    --robot on each --surface (--from/--to/--step); the limits are searched, not read off the grid."""
    import math

    from tailright.cli._maneuver import parse_size
    from tailright.cli.common import parse_option_quantity, resolve_inputs
    from tailright.errors import TailrightInputError
    from tailright.plots.sweeps import slope_figure

    _check_out(out)
    figsize = parse_size(size)
    robot_profile = resolve_inputs(robot, (surfaces or ["wood"])[0], sets, profiles)[0]
    if table is not None:
        data = _table(table)
    else:
        first, last, by = (
            parse_option_quantity(text, "angle", option, unit="deg")
            for text, option in ((start, "--from"), (stop, "--to"), (step, "--step"))
        )
        if by <= 0 or not -math.pi / 2 < first < last < math.pi / 2:
            raise TailrightInputError(
                f"expected -90 deg < --from < --to < 90 deg and a positive --step, got {start}, {stop}, {step}",
                source="--from/--to/--step",
            )
        count = math.floor((last - first) / by + 1e-9) + 1
        slopes = [first + k * by for k in range(count)]
        pairs = [resolve_inputs(robot, name, sets, profiles) for name in surfaces or ["wood"]]
        data = _slope_table(pairs, slopes)
    motor = robot_profile.motor
    figure = slope_figure(
        data, stall_torque_mNm=motor.stall_torque * 1e3, motor_label=f"{motor.name} stall torque", size=figsize
    )
    _save(figure, out, dpi)


def _slope_table(pairs: list[tuple[Any, Any]], slopes: list[float]) -> Any:
    """The quasi-static rows (the sweep model's) of each (robot, surface) over ``slopes`` and at its two slope
    limits, with the limits as columns: what a sweep over surface.slope with slope_limits gives."""
    import dataclasses
    import math

    import pandas as pd

    from tailright.physics.quasistatic import slope_limits
    from tailright.sweep.models.quasi_static import quasi_static

    rows = []
    for robot, surface in pairs:
        limits = slope_limits(robot, surface)
        found = {"max_slope_deg": limits.max_slope, "max_slope_in_cone_deg": limits.max_slope_in_cone}
        extra = {column: None if value is None else math.degrees(value) for column, value in found.items()}
        at = sorted({*slopes, *(value for value in found.values() if value is not None)})
        for slope in at:
            row = quasi_static(robot, dataclasses.replace(surface, slope=slope), {"num_angles": 721})
            rows.append({"surface": surface.name, "slope_deg": math.degrees(slope), **row, **extra})
    return pd.DataFrame(rows)
