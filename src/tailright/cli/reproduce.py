"""``tailright reproduce``: every number of the paper the models compute, in a Markdown report with figures."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt

EPILOG = """Examples:

  tailright reproduce --out report/                          (runs the paper's sweeps in-process, ~10 s)

  tailright reproduce --out report/ --tables build/tables    (reuse tables from `make tables`)

Exit status 1 when a row fails that is not a known failure (the report lists the known ones).
"""


def register(app: typer.Typer) -> None:
    """Add ``reproduce`` to the app."""
    app.command(
        "reproduce",
        epilog=EPILOG,
        help="Reproduce the paper: a Markdown table of every published number beside tailright's, with "
        "pass/fail against stated tolerances, and the figures beside the paper's captions.",
    )(reproduce)


def _default_specs() -> Path:
    import tailright

    repo = Path(tailright.__file__).resolve().parents[2] / "sweeps"
    return repo if repo.is_dir() else Path("sweeps")


def reproduce(
    out: Annotated[Path, typer.Option("--out", "-o", metavar="DIR", help="Report folder (README.md + PNGs).")],
    tables: Annotated[
        Path | None,
        typer.Option(
            "--tables",
            metavar="DIR",
            help="Read fig4a/fig4b/fig6a/fig6b/table2.parquet from here instead of running the sweeps.",
        ),
    ] = None,
    specs: Annotated[
        Path | None,
        typer.Option("--specs", metavar="DIR", help="Sweep specs to run \\[default: the repository's sweeps/]."),
    ] = None,
    robot: Annotated[str, typer.Option("--robot", "-r", metavar="NAME|PATH", help="Robot profile (Table I).")] = (
        "velociroach"
    ),
    profiles: ProfilesOpt = None,
    figures: Annotated[bool, typer.Option("--figures/--no-figures", help="Write the PNGs too.")] = True,
    as_json: JsonOpt = False,
) -> None:
    """Write the reproduction report."""
    import tempfile

    from tailright.cli.common import err_console, out_console, print_json, warm_fast_solver
    from tailright.profiles.load import load_robot, load_surface
    from tailright.reproduction import load_tables, run_tables, write_report

    robot_profile = load_robot(robot, list(profiles) if profiles else None)
    if tables is not None:
        data = load_tables(tables)
        inputs = (
            "the sweep tables `"
            + "`, `".join(f"{n}.parquet" for n in ("fig4a", "fig4b", "fig6a", "fig6b", "table2"))
            + "` made from `sweeps/*.yaml`, and a reference-solver run of the wood maneuver (Fig. 5)."
        )
        report = write_report(out, data, robot_profile, inputs=inputs, figures=figures)
    else:
        spec_dir = specs or _default_specs()
        with tempfile.TemporaryDirectory(prefix="tailright-reproduce-") as work:
            err_console.print(f"running the paper's sweeps from {spec_dir} ...")
            warm_fast_solver(robot_profile, load_surface("wood"))
            data = run_tables(spec_dir, work)
            inputs = "the sweeps `sweeps/*.yaml` run in-process, and a reference-solver run of the wood maneuver."
            report = write_report(out, data, robot_profile, inputs=inputs, figures=figures)
    passed = sum(c.passed for c in report.checks)
    summary = {
        "report": str(report.readme),
        "figures": [str(f) for f in report.figures],
        "rows": len(report.checks),
        "pass": passed,
        "fail": len(report.checks) - passed,
        "unexpected_failures": [c.key for c in report.unexpected_failures],
        "unexpected_passes": [c.key for c in report.unexpected_passes],
    }
    if as_json:
        print_json(summary)
    else:
        out_console.print(
            f"wrote [bold]{report.readme}[/]: {len(report.checks)} rows, [green]{passed} pass[/], "
            f"{len(report.checks) - passed} fail ({len(report.unexpected_failures)} unexpected)"
        )
    for c in report.unexpected_passes:
        err_console.print(f"[yellow]note[/]: known failure {c.key} now passes; remove it from EXPECTED_FAILURES")
    if report.unexpected_failures:
        for c in report.unexpected_failures:
            err_console.print(
                f"[red]fail[/]: {c.source}, {c.quantity}: paper {c.paper}, tailright {c.tailright} "
                f"(tolerance {c.tolerance})"
            )
        raise typer.Exit(1)
