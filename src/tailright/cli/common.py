"""Options and helpers shared by every tailright command.

Use the ``Annotated`` option types as parameter annotations::

    from tailright.cli.common import JsonOpt, ProfilesOpt, RobotOpt, SetOpt, SurfaceOpt, print_json, resolve_inputs

    def simulate(robot: RobotOpt = "velociroach", surface: SurfaceOpt = "wood", sets: SetOpt = None,
                 profiles: ProfilesOpt = None, as_json: JsonOpt = False) -> None:
        robot_profile, surface_profile = resolve_inputs(robot, surface, sets, profiles)
        ...
        if as_json:
            print_json(result_dict)

Data goes to stdout (with ``--json``: one JSON document and nothing else); progress,
warnings and errors go to stderr (:data:`err_console`).
"""

from __future__ import annotations

import json
import sys
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, cast

import typer
from rich.console import Console
from rich.markup import escape

from tailright.jsonable import jsonable

if TYPE_CHECKING:
    from tailright.profiles.schema import Robot, Surface

SURFACE_NAMES = "wood, polystyrene, tile, low-pile-carpet, high-pile-carpet, fixed-rocks, loose-rocks"

RobotOpt = Annotated[
    str,
    typer.Option(
        "--robot",
        "-r",
        metavar="NAME|PATH",
        help="Robot profile: a name (velociroach) or a YAML file (./my-robot.yaml).",
    ),
]
SurfaceOpt = Annotated[
    str,
    typer.Option(
        "--surface",
        "-s",
        metavar="NAME|PATH",
        help=f"Surface: {SURFACE_NAMES}, or a YAML file (./lab-floor.yaml).",
    ),
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        metavar="PATH=VALUE",
        help="Override a parameter, unit inside the value (repeatable): "
        "--set tail.length=12cm --set motor.stall_torque=20mN*m --set surface.mu_tail=0.8; "
        "geometry and terrain: body.leg_span, body.leg_height, tail.pivot_x, tail.pivot_y (lengths), "
        "surface.slope=10deg (an angle, with its unit), surface.roughness=0.5cm, surface.roughness_length=1cm, "
        "surface.terrain_seed=3 (rough ground, --flight physical); the drive: controller.kp=40V/rad, controller.kd, "
        "controller.ki, controller.tolerance, battery.internal_resistance=0.2ohm, motor.stall_current=1A; "
        "or swap a part for a profile name or file: --set motor=pololu-hp-6v-30 (also tail=, shell=, "
        "controller=, battery=).",
    ),
]
ControllerOpt = Annotated[
    str | None,
    typer.Option(
        "--controller",
        metavar="NAME|PATH",
        help="Tail controller (configs/controllers/): open-loop (full voltage, then the tail locks: the paper's "
        "model), swing (PID step of the swing angle, the paper's experiments) or reflex (the autonomous reflex of "
        "Figs. 10-11, needs --flight physical), or a YAML file; its gains are controller.* paths for --set. "
        "Without it: the paper's ideal torque-speed line, eq. (19). swing and reflex run from their battery "
        "(the 1S 300 mAh LiPo) unless --battery says otherwise.",
    ),
]
BatteryOpt = Annotated[
    str | None,
    typer.Option(
        "--battery",
        metavar="NAME|PATH",
        help="The tail motor's supply (configs/batteries/): lipo-1s-300mah (the paper's), ideal (the motor's "
        "figure voltage, no resistance), or a YAML file; battery.* paths for --set. With it the motor runs on "
        "the electrical model (voltage sag, current, Joule losses).",
    ),
]
ProfilesOpt = Annotated[
    list[Path] | None,
    typer.Option(
        "--profiles",
        metavar="DIR",
        help="Profile folder (robots/, shells/, tails/, motors/, surfaces/) searched before "
        "$TAILRIGHT_PROFILES and the shipped configs/ (repeatable).",
    ),
]
JsonOpt = Annotated[bool, typer.Option("--json", help="Print one JSON object on stdout and nothing else.")]

TerrainSeedOpt = Annotated[
    int | None,
    typer.Option(
        "--terrain-seed",
        metavar="N",
        min=0,
        help="Seed of the rough ground's profile (a whole number; shorthand for --set surface.terrain_seed=N, "
        "applied after the --set options). Only rough surfaces (surface.roughness > 0) under --flight physical "
        "meet the profile; the same seed gives the same ground.",
    ),
]


class Roll(StrEnum):
    """Roll directions (:data:`tailright.physics.results.ROLLS`)."""

    uphill = "uphill"
    downhill = "downhill"
    best = "best"


RollOpt = Annotated[
    Roll,
    typer.Option(
        "--roll",
        help="Which way the robot rolls: uphill (the model's direction; on surface.slope > 0 the ground rises on "
        "the side it tips over), downhill (the mirror image: slope negated, tail.pivot_x mirrored, the rough "
        "profile read as h(-x)), or best (both; reports the one that rights first as roll_direction, and both "
        "results).",
    ),
]


def with_terrain_seed(sets: Sequence[str] | None, terrain_seed: int | None) -> list[str] | None:
    """``--set`` with ``--terrain-seed N`` appended as ``surface.terrain_seed=N``."""
    if terrain_seed is None:
        return list(sets) if sets is not None else None
    return [*(sets or []), f"surface.terrain_seed={terrain_seed}"]


def terrain_note(surface: Surface, flight: str, terrain_seed: int | None = None) -> None:
    """A note on stderr when a rough surface runs under a flight model that keeps the mean plane, or when
    ``--terrain-seed`` is given for a flat surface (no profile to draw)."""
    if terrain_seed is not None and not surface.roughness > 0:
        err_console.print(
            f"[yellow]note[/]: --terrain-seed {terrain_seed} has no effect: surface {surface.name!r} is flat "
            "(roughness 0); give a rough one (fixed-rocks, loose-rocks) or --set surface.roughness=...",
            soft_wrap=True,
        )
    if surface.roughness > 0 and flight != "physical":
        err_console.print(
            f"[yellow]note[/]: surface {surface.name!r} is rough (roughness "
            f"{surface.roughness * 100:g} cm), but --flight {flight} keeps the flat mean plane the paper simulated; "
            "the rough profile acts under --flight physical",
            soft_wrap=True,
        )


CONSOLE_ENVIRONMENT = (
    "COLUMNS",
    "LINES",
    "JUPYTER_COLUMNS",
    "JUPYTER_LINES",
    "NO_COLOR",
    "FORCE_COLOR",
    "TTY_COMPATIBLE",
    "TTY_INTERACTIVE",
    "TERM",
    "COLORTERM",
)
"""The environment variables a rich ``Console`` reads once, when it is made (its width, colours, terminal)."""


class _StreamConsole:
    """``Console()`` (or ``Console(stderr=True)``) made when first used, and made again when ``sys.stdout``
    (``sys.stderr``) or one of :data:`CONSOLE_ENVIRONMENT` has changed since.

    A console made at import would keep the ``$COLUMNS`` and the colour system of that moment for the
    whole process; in a command line that is the same thing, but a program that runs several commands
    in one process (the test suite, a notebook) would get the first command's width for every other.
    One console per stream and environment: the one a progress bar is live on is the one the same
    command prints through.
    """

    def __init__(self, *, stderr: bool) -> None:
        self._stderr = stderr
        self._made_for: tuple[Any, tuple[str | None, ...]] | None = None
        self._console: Console | None = None
        self._entered: list[Console] = []

    def _current(self) -> Console:
        import os

        stream = sys.stderr if self._stderr else sys.stdout
        environment = tuple(os.environ.get(name) for name in CONSOLE_ENVIRONMENT)
        made_for = self._made_for
        if self._console is None or made_for is None or made_for[0] is not stream or made_for[1] != environment:
            self._console = Console(stderr=True) if self._stderr else Console()
            self._made_for = (stream, environment)
        return self._console

    def __getattr__(self, name: str) -> Any:
        return getattr(self._current(), name)

    # (a live display enters its console: ``with console:`` finds no ``__enter__`` through ``__getattr__``)
    def __enter__(self) -> Console:
        console = self._current()
        self._entered.append(console)
        return console.__enter__()

    def __exit__(self, *exc_info: Any) -> None:
        self._entered.pop().__exit__(*exc_info)


out_console: Console = cast("Console", _StreamConsole(stderr=False))
"""Console for data on stdout (tables)."""

err_console: Console = cast("Console", _StreamConsole(stderr=True))
"""Console for progress, warnings and errors on stderr."""


def report_error(message: str) -> None:
    """Print ``message`` as one red ``error:`` line on stderr (never wrapped)."""
    line = " ".join(message.split())
    Console(stderr=True, soft_wrap=True, highlight=False).print(f"[bold red]error:[/] [red]{escape(line)}[/]")


def resolve_inputs(
    robot: str,
    surface: str,
    sets: Sequence[str] | None = None,
    profiles: Sequence[Path] | None = None,
    *,
    controller: str | None = None,
    battery: str | None = None,
) -> tuple[Robot, Surface]:
    """Load ``--robot`` and ``--surface`` (names or paths), put in ``--controller`` and ``--battery``, then
    apply ``--set`` overrides in order."""
    from tailright.profiles.load import load_robot, load_surface
    from tailright.profiles.overrides import apply_overrides, load_component
    from tailright.profiles.variants import with_component

    dirs = list(profiles) if profiles else None
    with from_option("--robot", robot):
        robot_profile = load_robot(robot, dirs)
    with from_option("--surface", surface):
        surface_profile = load_surface(surface, dirs)
    for kind, ref in (("controller", controller), ("battery", battery)):
        if ref is not None:
            with from_option(f"--{kind}", ref):
                part = load_component(kind, ref, dirs, source=f"--{kind}")
            robot_profile = with_component(robot_profile, kind, part)
    return apply_overrides(robot_profile, surface_profile, sets, dirs)


@contextmanager
def from_option(option: str, value: str | Path) -> Iterator[None]:
    """Name the option (or argument) a missing file came from: ``--robot nope.yaml: no such file``
    instead of ``nope.yaml: no such file``. Other errors pass unchanged (they name their file and key)."""
    from tailright.errors import TailrightInputError

    try:
        yield
    except TailrightInputError as exc:
        if exc.message != "no such file" or exc.key or not exc.source or Path(exc.source).name != Path(value).name:
            raise
        raise type(exc)(exc.message, source=f"{option} {exc.source}") from None


def parse_option_quantity(text: str, dimension: str, option: str, *, unit: str) -> float:
    """An option's quantity (``--max-time 3 s``) in SI. A bare number is refused with the option's
    own documented ``unit`` as the suggestion (``--max-time 3`` -> ``e.g. '3 s'``, not ``'3 ms'``)."""
    from tailright.errors import TailrightInputError
    from tailright.units import DIMENSIONS, parse_quantity

    stripped = text.strip()
    try:
        float(stripped)
    except ValueError:
        return parse_quantity(text, dimension, source=option)
    human = DIMENSIONS[dimension][1]
    raise TailrightInputError(
        f"expected a {human} with a unit, e.g. '{stripped} {unit}', got {stripped!r}", source=option
    )


def print_json(data: Any) -> None:
    """Write ``data`` as one JSON document on stdout (the only thing a ``--json`` command prints there)."""
    sys.stdout.write(json.dumps(jsonable(data), indent=2, allow_nan=False) + "\n")
    sys.stdout.flush()


COMPILE_NOTICE = (
    "[dim]compiling the fast terrestrial solver: numba's disk cache of it is missing or out of date "
    "(the first run on a machine, or of a new tailright version); on a 2-core machine this takes one to "
    "four minutes of CPU (measured 80-210 s), later runs load it from the cache in under a second[/]"
)


def compile_is_due(module: str | Path | None = None, functions: Sequence[str] | None = None) -> bool:
    """Whether running the fast solver now makes numba compile it: its disk cache is missing or
    stale (:func:`tailright.jit_cache.fast_solver_cache_is_warm`) and JIT is not disabled."""
    import os

    from tailright import jit_cache

    if os.environ.get("NUMBA_DISABLE_JIT", "0").strip() not in ("", "0"):
        return False
    return not jit_cache.fast_solver_cache_is_warm(
        jit_cache.FAST_SOLVER_MODULE if module is None else module,
        jit_cache.FAST_SOLVER_ENTRY_POINTS if functions is None else functions,
    )


@contextmanager
def compile_notice(
    console: Console | None = None, *, module: str | Path | None = None, functions: Sequence[str] | None = None
) -> Iterator[Any]:
    """Around a block that runs the fast solver: say on stderr, before it starts, that numba is
    compiling it when :func:`compile_is_due` (the disk cache is cold or stale), never otherwise.

    The decision reads the cache, not the clock: a busy machine loading a warm cache slowly gets no
    notice, a quick machine compiling gets it. Yields a no-op ``done`` (kept for callers that mark
    the end of the loading phase).
    """
    if not compile_is_due(module, functions):
        yield lambda: None
        return
    target = console if console is not None else err_console
    target.print(COMPILE_NOTICE)
    # a spinner with the elapsed time while numba compiles (a terminal only: rich shows nothing elsewhere)
    with target.status("[dim]compiling the terrestrial solver (numba) ...[/]", spinner="dots"):
        yield lambda: None


def warm_fast_solver(robot: Any, surface: Any) -> None:
    """Load the compiled terrestrial solver (compiling it on first use) before a command's real work,
    with :func:`compile_notice` when numba has to compile it."""
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions

    with compile_notice():  # 1 ms of the maneuver: enough to load (or compile) the whole solver
        simulate_righting(robot, surface, SimulationOptions(solver="fast", max_time=1e-3))


def describe_workers(workers: int | None) -> str:
    """How a sweep ran: ``in-process``, ``N workers`` or, with Dask and no ``--jobs``, every worker."""
    if workers is None:
        return "every Dask worker"
    return "in-process" if workers == 1 else f"{workers} workers"


__all__ = [
    "COMPILE_NOTICE",
    "SURFACE_NAMES",
    "BatteryOpt",
    "ControllerOpt",
    "JsonOpt",
    "ProfilesOpt",
    "RobotOpt",
    "SetOpt",
    "SurfaceOpt",
    "compile_is_due",
    "compile_notice",
    "describe_workers",
    "err_console",
    "from_option",
    "out_console",
    "print_json",
    "report_error",
    "resolve_inputs",
    "warm_fast_solver",
]
