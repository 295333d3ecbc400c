"""``tailright sensitivity SPEC``: Sobol' indices of the chosen outputs over a spec's ranges (SALib)."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated, Any

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt, err_console, out_console

EPILOG = """Examples:

  tailright sensitivity examples/sensitivity.yaml --jobs 2

  tailright sensitivity examples/sensitivity.yaml --output righting_time_ms --json

  tailright sensitivity examples/sensitivity.yaml --resume --plot sobol.png      (the table is complete: no recompute)
"""
EPILOG += (
    "\nThe spec is a sweep spec whose axes are ranges {from, to}, plus samples: N (SALib's base sample size, a "
    "power of two), seed: and second_order:. The design (N (D + 2) points for D ranges) runs as a sweep into "
    "--out; a point that failed, or a time output where a point did not right, is an error naming the points "
    "(analyse --output success, or narrow the ranges).\n\n"
    "Exit status: 0 done; 2 bad input or an incomplete design (one error line); 75 the Dask cluster was lost; "
    "130 interrupted (Ctrl-C; --resume continues from the checkpoints).\n"
)


def register(app: typer.Typer) -> None:
    """Add ``sensitivity`` to the app."""
    app.command(
        "sensitivity",
        epilog=EPILOG,
        help="Global sensitivity: Sobol' first-order and total indices, with confidence intervals, of the chosen "
        "outputs over a spec's parameter ranges (SALib; the design runs as a sweep into a Parquet table).",
    )(sensitivity)


SpecOpt = Annotated[
    Path, typer.Argument(metavar="SPEC.yaml", help="Sensitivity spec (a sweep spec with ranges and samples: N).")
]
OutputsOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--output",
        metavar="NAME",
        help="Output to analyse (repeatable): success (1 where the robot rights) or a numeric table column "
        "(righting_time_ms, settle_time_ms, motor_work_J, ...) \\[default: righting_time_ms, settle_time_ms "
        "(flight: physical), success].",
    ),
]
OutOpt = Annotated[
    Path | None,
    typer.Option(
        "--out",
        "-o",
        metavar="TABLE.parquet|.csv|.json",
        help="Table of the evaluated design (a .csv with its provenance in TABLE.csv.json) "
        "\\[default: SPEC with .parquet].",
    ),
]
JobsOpt = Annotated[
    int | None,
    typer.Option(
        "--jobs", "-j", metavar="N", help="Parallel workers, -1 for all cores \\[default: as for tailright sweep]."
    ),
]
BackendOpt = Annotated[
    str, typer.Option("--backend", metavar="loky|dask", help="Where the points run (as for tailright sweep).")
]
SchedulerOpt = Annotated[
    str | None,
    typer.Option("--scheduler", metavar="tcp://HOST:PORT", help="Dask scheduler address (with --backend dask)."),
]
ResumeOpt = Annotated[
    bool,
    typer.Option(
        "--resume",
        help="Complete an interrupted design from its checkpoints; a complete table is "
        "re-analysed without computing anything.",
    ),
]
MaxPointsOpt = Annotated[
    int, typer.Option("--max-points", metavar="N", help="Refuse designs with more points than this.")
]
ResamplesOpt = Annotated[
    int, typer.Option("--resamples", metavar="N", help="Bootstrap resamples of the 95 % confidence intervals.")
]
PlotOpt = Annotated[
    Path | None,
    typer.Option("--plot", metavar="FILE.png|FILE.svg", help="Also draw the indices as bars (needs the plot extra)."),
]
DryRunOpt = Annotated[bool, typer.Option("--dry-run", help="Validate the spec and print the design's size only.")]


def sensitivity(
    spec: SpecOpt,
    outputs: OutputsOpt = None,
    out: OutOpt = None,
    jobs: JobsOpt = None,
    backend: BackendOpt = "loky",
    scheduler: SchedulerOpt = None,
    resume: ResumeOpt = False,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing table and its checkpoints.")] = False,
    max_points: MaxPointsOpt = 1_000_000,
    resamples: ResamplesOpt = 1000,
    plot: PlotOpt = None,
    dry_run: DryRunOpt = False,
    profiles: ProfilesOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Sobol' indices of the chosen outputs over a spec's ranges."""
    from tailright.cli.common import from_option, print_json
    from tailright.cli.sweep import counted, reporting_stops
    from tailright.errors import TailrightInputError
    from tailright.sensitivity.run import check_outputs, run_sensitivity
    from tailright.sensitivity.spec import load_sensitivity_spec
    from tailright.sweep.run import check_size

    with from_option("SPEC.yaml", spec):
        loaded = load_sensitivity_spec(spec, profiles_dirs=profiles)
    chosen = check_outputs(loaded, outputs)
    if resamples < 1:
        raise TailrightInputError(f"expected a positive number of resamples, got {resamples}", source="--resamples")
    if jobs is not None and jobs < 1 and jobs != -1:
        raise TailrightInputError(
            f"expected a positive number of jobs (or -1 for all cores), got {jobs}", source="--jobs"
        )
    if plot is not None:
        from tailright.cli.plot import _check_out

        with _renamed_option("--out", "--plot"):
            _check_out(plot)
    target = out if out is not None else spec.with_suffix(".parquet")
    dims = len(loaded.axes)
    per = f"{2 * dims + 2 if loaded.second_order else dims + 2}"
    if dry_run:
        check_size(loaded, max_points)
        summary = {
            "spec": loaded.source,
            "points": loaded.count,
            "samples": loaded.samples,
            "paths": list(loaded.problem.paths),
            "outputs": chosen,
            "out": str(target),
        }
        if as_json:
            print_json(summary)
        else:
            out_console.print(
                f"{counted(loaded.count, 'point')} ({loaded.samples} x {per}) over "
                f"{', '.join(loaded.problem.paths)}; would write {target}",
                soft_wrap=True,
            )
        return

    check_size(loaded, max_points)
    progress = _Progress()
    resume_command = f"tailright sensitivity {spec} --out {target} --resume"
    with reporting_stops(target, resume_command):
        try:
            report, result = run_sensitivity(
                loaded,
                target,
                chosen,
                resamples=resamples,
                on_progress=progress.update,
                skip_undefined=outputs is None,
                jobs=jobs,
                backend=backend,
                scheduler=scheduler,
                resume=resume,
                force=force,
                max_points=max_points,
            )
        finally:
            progress.stop()
    for name, why in result.skipped.items():
        err_console.print(
            f"note: {name} left out of the default outputs: {why}, where it is undefined (name it with "
            "--output to see the points; --output success analyses whether the robot rights)",
            soft_wrap=True,
        )
    if plot is not None:
        from tailright.plots.figure import save_figure
        from tailright.plots.studies import sensitivity_figure

        save_figure(sensitivity_figure(result.to_dict()), plot)
        err_console.print(f"figure written to [bold]{plot}[/]")
    if as_json:
        print_json(result.to_dict())
        return
    done = "re-read" if report.already_complete else f"{report.computed:,} computed in {report.seconds:.1f} s"
    out_console.print(
        f"{counted(loaded.count, 'point')} ({loaded.samples} x {per}) in [bold]{report.out}[/] ({done})", soft_wrap=True
    )
    out_console.print("Sobol' indices ± 95 % bootstrap half-widths, ranked by ST")
    for found in result.outputs.values():
        _print_output(found, loaded.second_order)


def _print_output(found: Any, second_order: bool) -> None:
    from rich.table import Table

    if found.constant:
        out_console.print(
            f"[bold]{found.output}[/]: {found.mean:g} at every point, no variance to apportion: "
            "indices undefined (null in --json)",
            soft_wrap=True,
        )
        return
    total, half = found.s1_sum()
    table = Table(
        title=f"{found.output} (mean {found.mean:.4g}, std {found.std:.3g})",
        caption=f"sum of S1: {total:.3f} ± {half:.3f}",
        title_justify="left",
    )
    for column in ("#", "path", "S1", "ST"):
        table.add_column(column, justify="left" if column == "path" else "right")
    for rank, (path, values) in enumerate(found.ranked(), 1):
        table.add_row(str(rank), path, _pm(values.S1, values.S1_conf), _pm(values.ST, values.ST_conf))
    out_console.print(table)
    if second_order and found.second_order:
        pairs = Table(title=f"{found.output}: second order", title_justify="left")
        for column in ("paths", "S2"):
            pairs.add_column(column, justify="left" if column == "paths" else "right")
        for (a, b), (s2, conf) in found.second_order.items():
            pairs.add_row(f"{a} x {b}", _pm(s2, conf))
        out_console.print(pairs)


def _pm(value: float | None, conf: float | None) -> str:
    if value is None:
        return "-"
    return f"{value:.3f} ± {conf:.3f}" if conf is not None else f"{value:.3f}"


class _Progress:
    """The sweep's progress bar on stderr, started once the checks have passed (an input error stays one line)."""

    def __init__(self) -> None:
        from tailright.cli.sweep import _progress

        self.bar, self.task = _progress(0)
        self.started = False
        self.first: tuple[int, float] | None = None

    def update(self, done: int, total: int) -> None:
        if not self.started:
            self.bar.start()
            self.started = True
        now = time.perf_counter()
        if self.first is None:  # right before the compute phase: the rate counts from here
            self.first = (done, now)
            self.bar.update(self.task, completed=done, total=total, rate=None)
            return
        elapsed = now - self.first[1]
        self.bar.update(
            self.task, completed=done, total=total, rate=(done - self.first[0]) / elapsed if elapsed > 0 else None
        )

    def stop(self) -> None:
        from tailright.cli.sweep import _stop

        if self.started:
            _stop(self.bar, erase=True)


@contextlib.contextmanager
def _renamed_option(old: str, new: str) -> Iterator[None]:
    """Re-label an error raised for the option ``old`` (``--out``) as ``new`` (``--plot``)."""
    from tailright.errors import TailrightInputError

    try:
        yield
    except TailrightInputError as exc:
        if exc.source != old:
            raise
        raise TailrightInputError(exc.message, source=new) from None
