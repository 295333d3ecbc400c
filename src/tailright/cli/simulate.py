"""``tailright simulate``: one terrestrial righting maneuver."""

from __future__ import annotations

import math
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

from tailright.cli._measured import MeasuredOpt
from tailright.cli.common import (
    BatteryOpt,
    ControllerOpt,
    JsonOpt,
    ProfilesOpt,
    RobotOpt,
    Roll,
    RollOpt,
    SetOpt,
    SurfaceOpt,
    TerrainSeedOpt,
    err_console,
    out_console,
)
from tailright.cli.maneuver_options import Flight, check_controller_flight, parse_initial_slip

if TYPE_CHECKING:
    from tailright.physics.options import SimulationOptions
    from tailright.physics.results import RollResult
    from tailright.profiles.schema import Robot, Surface

EPILOG = """Examples:

  tailright simulate --robot velociroach --surface wood

  tailright simulate -s high-pile-carpet --initial-slip 12.5cm/s --json

  tailright simulate -s wood --flight physical --json

  tailright simulate -s wood --flight physical --set surface.slope=-20deg --out traj.parquet

  tailright simulate -s loose-rocks --flight physical --terrain-seed 3 --json      (rough ground, seed 3)

  tailright simulate -s wood --flight physical --set surface.slope=10deg --roll best

  tailright simulate -s wood --flight physical --controller swing --json      (PID swing from the 1S LiPo)

  tailright simulate -s wood --flight physical --controller reflex --set motor.stall_torque=22mN*m

  tailright simulate --set tail.length=15cm --out traj.parquet --force      (replace an existing file)

  tailright simulate -s wood --flight physical --measured telemetry.csv      (RMS deviation of the body angle)
"""


FLIGHT_HELP = (
    "paper: contact ends when the shell lifts, then constant rates to 180 deg (the paper's reading). "
    "ballistic: follow each contact until it is lost, then free flight, ending at the first touchdown. "
    "physical: the whole maneuver -- impacts, the tail locking to the body after its swing, landing on "
    "the legs -- until the outcome (righted, not_righted: over_rotated / fell_back / propped / tumbling / stalled, "
    "timeout) is decided; it is the final state, decided early only where proved."
)


class Until(StrEnum):
    """Where a physical maneuver stops (``SimulationOptions.until``)."""

    decided = "decided"
    rest = "rest"
    outcome = "outcome"


DEFAULT_FLIGHT = Flight.paper
"""The planar model's flight rule when ``--flight`` is not given (``--model 3d`` runs the physical maneuver)."""


class Model(StrEnum):
    """Which model runs the maneuver."""

    planar = "planar"
    three_d = "3d"


ModelOpt = Annotated[
    Model,
    typer.Option(
        "--model",
        help="planar: tailright's planar core (the paper's model and the physical maneuver). 3d: the robot in 3D "
        "on MuJoCo (the 3d extra): the physical maneuver with pitch, yaw and the 3D geometry keys (shell.length, "
        "shell.end_radius, tail.mount_x, tail.shaft_tilt, body.inertia_xx/yy, body.leg_base); on rough ground the "
        "shell meets the profile too; the paper's torque law only.",
    ),
]


class Solver(StrEnum):
    """Terrestrial solvers."""

    reference = "reference"
    fast = "fast"


def register(app: typer.Typer) -> None:
    """Add ``simulate`` to the app."""
    app.command("simulate", epilog=EPILOG, help="Simulate one righting maneuver (terrestrial model, eqs. 1-20).")(
        simulate
    )


FlightOpt = Annotated[
    Flight | None,
    typer.Option("--flight", help=FLIGHT_HELP + " \\[default: paper; physical with --model 3d]"),
]
InitialSlipOpt = Annotated[
    str,
    typer.Option(
        "--initial-slip",
        metavar="VELOCITY",
        help="Initial horizontal body velocity, positive = +E1 (the paper used 12.5cm/s on carpet and rocks).",
    ),
]
SolverOpt = Annotated[
    Solver,
    typer.Option(
        "--solver",
        help="Which integrator drives the one compiled physics core. reference: scipy DOP853 at rtol 1e-10 "
        "(one maneuver in ~0.05 s). fast: the compiled Dormand-Prince 5(4) loop used by sweeps (~0.4 ms; the "
        "first use on a machine compiles for one to four minutes on 2 cores). Both agree to 0.1 ms. With --out "
        "the run uses reference (the fast solver records no trajectory): a note says so and the file's "
        "metadata records it.",
    ),
]
SwingAngleOpt = Annotated[
    str | None,
    typer.Option(
        "--swing-angle",
        metavar="ANGLE",
        help="--flight physical: how far the tail swings relative to the body before it locks "
        "(the experiments' open-loop command) \\[default: 180 deg]; with --controller swing, the PID's step.",
    ),
]
UntilOpt = Annotated[
    Until | None,
    typer.Option(
        "--until",
        help="--flight physical: stop once a not-righted outcome is proved (decided; a righted robot is "
        "always followed to rest), follow every run to rest or --max-time (rest: the outcome read off the "
        "final state), or stop once any outcome is proved (outcome: a righted run has no settle time) "
        "\\[default: decided].",
    ),
]
OutOpt = Annotated[
    Path | None,
    typer.Option(
        "--out",
        metavar="FILE.parquet|FILE.csv",
        help="Write the sampled trajectory here, with its provenance (robot, surface, --set, options, "
        "versions) in the file's metadata (a .csv: in FILE.csv.json beside it); animate and plot trajectory "
        "draw the robot from the Parquet file.",
    ),
]
SampleStepOpt = Annotated[
    str,
    typer.Option(
        "--sample-step",
        metavar="TIME",
        help="Trajectory sample spacing within each segment (about this; both segment ends kept, so an event's "
        "time appears twice).",
    ),
]
SampleEveryOpt = Annotated[
    str | None,
    typer.Option(
        "--sample-every",
        metavar="TIME",
        help="Sample the trajectory exactly every TIME from t = 0 (strictly increasing times, each from the "
        "integrator's dense output: ready for np.interp / interp1); replaces --sample-step.",
    ),
]
EventRowsOpt = Annotated[
    bool | None,
    typer.Option(
        "--event-rows/--no-event-rows",
        help="With --sample-every: also keep the rows at each event (its time twice, before and after the "
        "jump, and the state after the last one) \\[default: --no-event-rows].",
    ),
]


def simulate(
    robot: RobotOpt = "velociroach",
    surface: SurfaceOpt = "wood",
    sets: SetOpt = None,
    profiles: ProfilesOpt = None,
    controller: ControllerOpt = None,
    battery: BatteryOpt = None,
    flight: FlightOpt = None,
    model: ModelOpt = Model.planar,
    initial_slip: InitialSlipOpt = "0 m/s",
    solver: SolverOpt = Solver.reference,
    max_time: Annotated[str, typer.Option("--max-time", metavar="TIME", help="Give up after this long.")] = "3 s",
    swing_angle: SwingAngleOpt = None,
    until: UntilOpt = None,
    out: OutOpt = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing --out file.")] = False,
    measured: MeasuredOpt = None,
    sample_step: SampleStepOpt = "0.5 ms",
    sample_every: SampleEveryOpt = None,
    event_rows: EventRowsOpt = None,
    terrain_seed: TerrainSeedOpt = None,
    roll: RollOpt = Roll.uphill,
    as_json: JsonOpt = False,
) -> None:
    """Simulate one righting maneuver and print a summary and the event sequence."""
    from tailright.cli._measured import read_measured
    from tailright.cli.common import print_json, resolve_inputs, terrain_note, with_terrain_seed
    from tailright.errors import TailrightInputError

    robot_profile, surface_profile = resolve_inputs(
        robot, surface, with_terrain_seed(sets, terrain_seed), profiles, controller=controller, battery=battery
    )
    if model is Model.three_d:
        planar = _planar_options_given(
            solver, until, measured, sample_step, sample_every, event_rows, roll, initial_slip
        )
        provenance = {"robot_ref": robot, "surface_ref": surface, "overrides": sets, "profile_dirs": profiles}
        _simulate_3d(
            robot_profile, surface_profile, flight, max_time, swing_angle, as_json, planar, out, force, provenance
        )
        return
    flight = flight or DEFAULT_FLIGHT
    check_controller_flight(robot_profile, flight.value)
    terrain_note(surface_profile, flight.value, terrain_seed)
    pid_step = robot_profile.controller is not None and robot_profile.controller.kind == "swing"
    for given, name in ((None if pid_step else swing_angle, "--swing-angle"), (until, "--until")):
        if given is not None and flight.value != "physical":  # (the swing PID's step acts under every rule)
            raise TailrightInputError(
                f"acts only under --flight physical (the {flight.value} rule ends at 180 deg); add --flight physical "
                f"or drop {name}",
                source=name,
            )
    for path, name, what in (
        (out, "--out", "a trajectory file draws"),
        (measured, "--measured", "a measurement is compared with"),
    ):
        if path is not None and roll is not Roll.uphill:
            raise TailrightInputError(
                f"{what} the uphill roll only (a downhill run is computed as its mirror image); drop {name} or --roll",
                source=f"--roll {roll.value}",
            )
    options = _simulation_options(
        flight,
        initial_slip,
        max_time,
        sample_step,
        swing_angle,
        sample_every,
        event_rows,
        out,
        force,
        solver,
        until,
        trajectory=out is not None or measured is not None,
    )
    telemetry = read_measured(measured) if measured is not None else None
    solver_used = "fast" if options.uses_fast_path else "reference"
    rolled = _run(robot_profile, surface_profile, options, roll, solver, with_file=out is not None)
    result = rolled.result
    data = result.to_dict() if roll is Roll.uphill else rolled.to_dict()
    data["robot"] = robot_profile.name
    data["surface"] = surface_profile.name
    data["solver"] = solver_used
    data["controller"] = robot_profile.controller.name if robot_profile.controller is not None else None
    data["battery"] = robot_profile.supply.name if robot_profile.supply is not None else None
    if telemetry is not None and measured is not None and result.trajectory is not None:
        from tailright.cli._measured import measured_summary

        trajectory = result.trajectory
        data["measured"] = measured_summary(measured, telemetry, trajectory.time, trajectory.body_angle)
    if out is not None and result.trajectory is not None:
        from tailright.cli._maneuver import MARK_KEYS
        from tailright.trajectories import trajectory_metadata, write_trajectory

        metadata = trajectory_metadata(
            robot_profile,
            surface_profile,
            options,
            solver=solver_used,
            requested_solver=solver.value,
            robot_ref=robot,
            surface_ref=surface,
            overrides=sets,
            profile_dirs=profiles,
            result={k: data.get(k) for k in ("righted", "reason", *MARK_KEYS)},
        )
        if out.suffix == ".csv":
            from tailright.export import export

            export(result.trajectory.to_pandas(), metadata, out)  # with its provenance in OUT.csv.json
        else:
            write_trajectory(result.trajectory.to_pandas(), out, metadata)
    if as_json:
        print_json(data)
    else:
        _render(data, robot_profile.name, surface_profile)
    if out is not None:
        err_console.print(f"trajectory written to [bold]{out}[/]")


def _planar_options_given(
    solver: Solver,
    until: Until | None,
    measured: Path | None,
    sample_step: str,
    sample_every: str | None,
    event_rows: bool | None,
    roll: Roll,
    initial_slip: str,
) -> dict[str, bool]:
    """Which planar-only options were given (not at their defaults), by name."""
    return {
        "--solver": solver is not Solver.reference,
        "--until": until is not None,
        "--measured": measured is not None,
        "--sample-step": sample_step != "0.5 ms",
        "--sample-every": sample_every is not None,
        "--event-rows": event_rows is not None,
        "--roll": roll is not Roll.uphill,
        "--initial-slip": initial_slip != "0 m/s",
    }


def _simulate_3d(
    robot: Robot,
    surface: Surface,
    flight: Flight | None,
    max_time: str,
    swing_angle: str | None,
    as_json: bool,
    given: dict[str, bool],
    out: Path | None = None,
    force: bool = False,
    provenance: dict[str, Any] | None = None,
) -> None:
    """``--model 3d`` (:mod:`tailright.cli.simulate_3d`)."""
    from tailright.errors import TailrightInputError

    if out is not None and out.suffix not in (".parquet", ".csv"):
        raise TailrightInputError(f"expected a .parquet or .csv file name, got {str(out)!r}", source="--out")
    if out is not None and out.exists() and not force:
        raise TailrightInputError(f"{out} exists: --force replaces it", source="--out")
    from tailright.cli.common import parse_option_quantity
    from tailright.cli.simulate_3d import check_options, run_3d

    check_options((flight or Flight.physical).value, given)
    limit = parse_option_quantity(max_time, "time", "--max-time", unit="s")
    swing = parse_option_quantity(swing_angle, "angle", "--swing-angle", unit="deg") if swing_angle else math.pi
    run_3d(robot, surface, swing, limit, as_json, out, provenance)


def _run(
    robot: Robot, surface: Surface, options: SimulationOptions, roll: Roll, solver: Solver, *, with_file: bool
) -> RollResult:
    """The maneuver in ``roll``'s direction: on the fast solver behind the compile notice, or on the reference
    one, with a note when ``--solver fast`` was asked for but a trajectory (``--out``, ``--measured``) needs it."""
    from tailright.physics.api import simulate_roll

    if options.uses_fast_path:
        from tailright.cli.common import compile_notice

        with compile_notice():
            return simulate_roll(robot, surface, options, roll.value)
    if solver is not Solver.reference:
        why = "--out records" if with_file else "--measured compares"
        err_console.print(
            f"[yellow]note[/]: {why} a trajectory, which only the reference solver produces: "
            f"this run ({'summary and file' if with_file else 'summary'}) uses --solver reference",
            soft_wrap=True,
        )
    return simulate_roll(robot, surface, options, roll.value)


def _simulation_options(
    flight: Flight,
    initial_slip: str,
    max_time: str,
    sample_step: str,
    swing_angle: str | None,
    sample_every: str | None,
    event_rows: bool | None,
    out: Path | None,
    force: bool,
    solver: Solver,
    until: Until | None,
    *,
    trajectory: bool,
) -> SimulationOptions:
    """The run's options from the command's, each checked (one line naming the option when it is wrong);
    ``trajectory``: record one (``--out``, ``--measured``)."""
    from tailright.cli.common import parse_option_quantity
    from tailright.errors import TailrightInputError
    from tailright.physics.options import SimulationOptions

    slip = parse_initial_slip(initial_slip)
    limit = parse_option_quantity(max_time, "time", "--max-time", unit="s")
    step = parse_option_quantity(sample_step, "time", "--sample-step", unit="ms")
    defaults = SimulationOptions()
    swing = (
        parse_option_quantity(swing_angle, "angle", "--swing-angle", unit="deg")
        if swing_angle
        else defaults.swing_angle
    )
    if not swing > 0:
        raise TailrightInputError("expected a positive angle such as '180 deg'", source="--swing-angle")
    if not limit > 0:
        raise TailrightInputError("expected a positive time", source="--max-time")
    if not step > 0:
        raise TailrightInputError("expected a positive time", source="--sample-step")
    if out is not None and out.suffix not in (".parquet", ".csv"):
        raise TailrightInputError(f"expected a .parquet or .csv file name, got {str(out)!r}", source="--out")
    every = None if sample_every is None else parse_option_quantity(sample_every, "time", "--sample-every", unit="ms")
    if every is not None and not every > 0:
        raise TailrightInputError("expected a positive time such as '1 ms'", source="--sample-every")
    if (every is not None or event_rows is not None) and out is None:
        raise TailrightInputError(
            "samples a trajectory file: add --out FILE.parquet|FILE.csv",
            source="--sample-every" if every is not None else "--event-rows",
        )
    if event_rows is not None and every is None:
        raise TailrightInputError(
            "chooses the event rows of --sample-every's grid (the default spacing keeps them)", source="--event-rows"
        )
    if out is not None and out.exists() and not force:
        raise TailrightInputError("already exists; pass --force to overwrite it", source=f"--out {out}")
    options = SimulationOptions(
        flight=flight.value,
        initial_slip=slip,
        max_time=limit,
        trajectory=trajectory,
        sample_step=step,
        sample_every=every,
        event_rows=bool(event_rows),
        solver=solver.value,
        swing_angle=swing,
        until=until.value if until is not None else defaults.until,
    )
    return options


def _fmt(value: float | None, spec: str = ".1f", unit: str = "") -> str:
    return "—" if value is None else f"{value:{spec}}{unit}"


def _outcome_rows(summary: object, data: dict) -> None:
    """The physical maneuver's outcome, reason and times."""
    outcome, reason = data["outcome"], data.get("reason")
    add = summary.add_row  # type: ignore[attr-defined]
    if outcome == "righted":
        add("outcome", "[green]righted[/]")
    elif outcome == "timeout":
        add("outcome", f"[yellow]timeout[/] (undecided at {data['final_time_ms']:.0f} ms)")
    else:
        add("outcome", f"[red]{outcome.replace('_', ' ')}[/]: {reason}")
    first, turns = data.get("first_180_ms"), data.get("turns") or 0
    add(
        "body reaches 180°",
        _fmt(first, ".1f", " ms") + ("" if outcome == "righted" or first is None else " (not a righting)"),
    )
    if turns:
        add("turns beyond the first", f"{turns:+d}")
    add("travel along the ground", _fmt(data.get("travel_mm"), ".1f", " mm"))
    add("outcome decided", _fmt(data.get("decided_time_ms"), ".1f", " ms"))
    add("at rest", _fmt(data.get("settle_time_ms"), ".1f", " ms"))
    add("tail locks to the body", _fmt(data.get("lock_time_ms"), ".1f", " ms"))
    add("impacts", str(data["impacts"]))


def _ledger(data: dict) -> str:
    """motor work - friction work (- impact and lock losses) = change of mechanical energy, and the residual."""
    mj = 1e3
    terms = f"{data['motor_work_J'] * mj:.2f} − {data['friction_work_J'] * mj:.2f}"
    if data.get("outcome") is not None:
        terms += f" − {data['impact_loss_J'] * mj:.2f} − {data['lock_loss_J'] * mj:.2f}"
        what = "motor − friction − impacts − lock"
    else:
        what = "motor − friction"
    return f"{what} = ΔE: {terms} = {data['energy_change_J'] * mj:.2f} mJ (residual {data['energy_residual_J']:.1e} J)"


def _drive_rows(summary: object, data: dict) -> None:
    """The tail drive's rows: controller and battery, swings, the hold, the electrical side of the ledger."""
    add = summary.add_row  # type: ignore[attr-defined]
    if data.get("controller") is not None or data.get("battery") is not None:
        add(
            "tail drive", f"{data.get('controller') or 'open-loop'} controller, {data.get('battery') or 'ideal source'}"
        )
    if "attempts" in data:
        add("tail swings", str(data["attempts"]))
    if data.get("hold_time_ms") is not None:
        add("tail held at its target", _fmt(data["hold_time_ms"], ".1f", " ms"))
    if data.get("battery_energy_J") is None:
        return
    add("peak motor current", f"{data['peak_current_A']:.3f} A")
    add("lowest battery terminal voltage", f"{data['min_terminal_voltage_V']:.3f} V")
    add(
        "electrical ledger",
        (
            f"battery − Joule − gearbox = motor: {data['battery_energy_J'] * 1e3:.2f}"
            f" − {data['joule_loss_J'] * 1e3:.2f}"
            f" − {data['gearbox_loss_J'] * 1e3:.2f} = {data['motor_work_J'] * 1e3:.2f} mJ "
            f"(residual {data['electrical_residual_J']:.1e} J)"
        ),
    )


def _render(data: dict, robot_name: str, surface: object) -> None:
    from rich.table import Table

    title = (
        f"{robot_name} on {getattr(surface, 'name', '?')} (mu_body {surface.mu_body:g}, mu_tail {surface.mu_tail:g})"  # type: ignore[attr-defined]
    )
    slope = getattr(surface, "slope", 0.0)
    if slope:
        title += f", slope {math.degrees(slope):+g}°"
    roughness = getattr(surface, "roughness", 0.0)
    if roughness:
        title += f", rough {roughness * 100:g} cm (seed {getattr(surface, 'terrain_seed', 0.0):.0f})"
    summary = Table(title=title, show_header=False, title_justify="left")
    summary.add_column("quantity")
    summary.add_column("value", justify="right")
    if data.get("roll_direction") is not None:
        rolls = data.get("rolls")
        text = data["roll_direction"]
        if rolls:
            times = ", ".join(
                f"{name} {_fmt(r.get('righting_time_ms'), '.1f', ' ms') if r['righted'] else 'not righted'}"
                for name, r in rolls.items()
            )
            text += f" (best of: {times})"
        summary.add_row("roll", text)
    if data.get("outcome") is not None:
        _outcome_rows(summary, data)
    elif data["righted"]:
        summary.add_row("righted", f"[green]yes[/], in [bold]{data['righting_time_ms']:.1f} ms[/]")
    else:
        summary.add_row("righted", f"[red]no[/]: {data['reason']}")
    if data.get("detail"):
        summary.add_row("why", str(data["detail"]))
    summary.add_row("flight model", data["flight_model"])
    summary.add_row("shell leaves the ground", _fmt(data["shell_liftoff_ms"], ".1f", " ms"))
    summary.add_row("ground contact ends", _fmt(data["contact_end_ms"], ".1f", " ms"))
    summary.add_row(
        "shell normal force peak",
        f"{data['body_normal_peak']:.1%} of weight at {data['body_normal_peak_ms']:.1f} ms",
    )
    summary.add_row("tail normal force", f"{data['tail_normal_min']:.1%} – {data['tail_normal_max']:.1%} of weight")
    summary.add_row("motor work", f"{data['motor_work_J'] * 1e3:.2f} mJ")
    summary.add_row("friction dissipation", f"{data['friction_work_J'] * 1e3:.2f} mJ")
    if data.get("outcome") is not None:
        summary.add_row("impact losses", f"{data['impact_loss_J'] * 1e3:.2f} mJ in {data['impacts']} impacts")
        summary.add_row("tail lock loss", f"{data['lock_loss_J'] * 1e3:.2f} mJ")
    summary.add_row("mechanical energy change", f"{data['energy_change_J'] * 1e3:.2f} mJ")
    summary.add_row("energy ledger", _ledger(data))
    _drive_rows(summary, data)
    if data.get("measured") is not None:
        from rich.markup import escape

        from tailright.cli._measured import summary_text

        summary.add_row(f"measured ({escape(data['measured']['file'])})", summary_text(data["measured"]))
    out_console.print(summary)
    events = Table(title="Events", title_justify="left")
    events.add_column("t (ms)", justify="right")
    events.add_column("cause")
    events.add_column("mode before")
    events.add_column("mode after")
    contact_end = data.get("contact_end_ms")
    for e in data["events"]:
        after = e["after"]
        if data["flight_model"] == "paper" and contact_end is not None and after.startswith("shell off"):
            if abs(e["t_ms"] - contact_end) < 1e-9:
                # the contact solver's mode at lift-off; the paper's model stops following the tail here
                after = f"{after}: contact phase ends; constant rates (paper flight)"
        events.add_row(f"{e['t_ms']:.2f}", e["cause"], e["before"], after)
    out_console.print(events)
