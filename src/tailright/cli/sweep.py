"""``tailright sweep SPEC``: run a parameter sweep into a Parquet table."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt, err_console, out_console

EPILOG = """Examples:

  tailright sweep sweeps/fig6b.yaml --out fig6b.parquet --jobs 2

  tailright sweep sweeps/fig6b.yaml --out fig6b.parquet --resume      (finish an interrupted run)

  tailright sweep big.yaml --out big.parquet --backend dask --scheduler tcp://10.0.0.5:8786

  tailright sweep sweeps/fig4a.yaml --dry-run                          (count the points, run nothing)
"""


def register(app: typer.Typer) -> None:
    """Add ``sweep`` to the app."""
    app.command(
        "sweep",
        epilog=EPILOG,
        help="Run a parameter sweep (a YAML spec, see README 'Sweeps') in parallel into a Parquet table, "
        "checkpointed and resumable.",
    )(sweep)


def sweep(
    spec: Annotated[Path, typer.Argument(metavar="SPEC.yaml", help="Sweep spec (model, robot, surface, axes).")],
    out: Annotated[
        Path | None,
        typer.Option("--out", "-o", metavar="TABLE.parquet", help="Output table \\[default: SPEC with .parquet]."),
    ] = None,
    jobs: Annotated[
        int | None,
        typer.Option(
            "--jobs",
            "-j",
            metavar="N",
            help="Parallel workers, -1 for all cores \\[default: all cores once the sweep has about 2 s of "
            "work per worker, fewer (down to in-process) for a small sweep].",
        ),
    ] = None,
    backend: Annotated[
        str, typer.Option("--backend", metavar="loky|dask", help="joblib backend: loky (local processes) or dask.")
    ] = "loky",
    scheduler: Annotated[
        str | None,
        typer.Option(
            "--scheduler",
            metavar="tcp://HOST:PORT",
            help="Dask scheduler address (with --backend dask; without it a local cluster of --jobs workers).",
        ),
    ] = None,
    resume: Annotated[
        bool,
        typer.Option("--resume", help="Complete an interrupted sweep from its checkpoints (TABLE.parquet.parts/)."),
    ] = False,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing table and its checkpoints.")] = False,
    max_points: Annotated[
        int, typer.Option("--max-points", metavar="N", help="Refuse specs with more points than this.")
    ] = 1_000_000,
    chunk_size: Annotated[
        int | None,
        typer.Option("--chunk-size", metavar="N", help="Points per task and checkpoint \\[default: per model]."),
    ] = None,
    dry_run: Annotated[
        bool, typer.Option("--dry-run", help="Validate the spec and print the point count only.")
    ] = False,
    profiles: ProfilesOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Run a parameter sweep into a Parquet table."""
    import contextlib

    from tailright.cli.common import compile_notice, describe_workers, from_option, print_json
    from tailright.errors import TailrightInputError
    from tailright.sweep.run import SweepInterrupted, check_size, parts_dir, run_sweep
    from tailright.sweep.spec import load_spec

    with from_option("SPEC.yaml", spec):  # a missing spec names the argument
        loaded = load_spec(spec, profiles_dirs=profiles)
    if jobs is not None and jobs < 1 and jobs != -1:
        raise TailrightInputError(f"expected a positive number of jobs (or -1 for all cores), got {jobs}",
                                  source="--jobs")
    target = out if out is not None else spec.with_suffix(".parquet")
    if dry_run:
        check_size(loaded, max_points)
        summary = _summary(loaded, target)
        if as_json:
            print_json(summary)
        else:
            sizes = " x ".join(str(n) for n in summary["group_sizes"]) or "1"
            out_console.print(
                f"{summary['points']:,} points of the {summary['model']} model ({sizes}); would write {target}",
                soft_wrap=True,
            )
        return

    check_size(loaded, max_points)
    progress, task = _progress(loaded.count)
    started = False
    first: int | None = None
    # a first chunk of the compiled solver slower than a few seconds means numba is compiling it
    compiled = loaded.model.name == "terrestrial" and loaded.options.get("solver") == "fast" and backend == "loky"
    notice = compile_notice() if compiled else contextlib.nullcontext(lambda: None)

    def on_progress(done: int, total: int) -> None:
        nonlocal started, first
        if not started:  # only once the checks have passed: an input error stays one line
            progress.start()
            started = True
        if first is None:
            first = done
        elif done > first:
            first_chunk_done()  # the first chunk is in: the solver is loaded, no compile notice
        progress.update(task, completed=done, total=total)

    try:
        with notice as first_chunk_done:
            try:
                report = run_sweep(
                    loaded,
                    target,
                    jobs=jobs,
                    backend=backend,
                    scheduler=scheduler,
                    resume=resume,
                    force=force,
                    max_points=max_points,
                    chunk_size=chunk_size,
                    on_progress=on_progress,
                )
            finally:
                if started:
                    progress.stop()
    except SweepInterrupted as exc:
        err_console.print(
            f"[yellow]interrupted[/]: {exc.done} of {exc.total} chunks are saved in {parts_dir(target)}; "
            f"run the same command with [bold]--resume[/] to finish"
        )
        raise typer.Exit(130) from None
    data = {
        "table": str(report.out),
        "points": report.points,
        "computed": report.computed,
        "reused": report.reused,
        "errors": report.errors,
        "seconds": round(report.seconds, 3),
        "compute_seconds": round(report.compute_seconds, 3),
        "workers": report.workers,
        "points_per_second": round(report.rate, 2) if report.computed else None,
        "already_complete": report.already_complete,
    }
    if as_json:
        print_json(data)
        return
    if report.already_complete:
        out_console.print(f"{report.out} is already complete ({report.points:,} points); nothing to do")
        return
    reused = f", {report.reused:,} from checkpoints" if report.reused else ""
    errors = f", [red]{report.errors:,} error rows[/]" if report.errors else ""
    out_console.print(
        f"wrote [bold]{report.out}[/]: {report.points:,} points{reused}{errors} in {report.seconds:.1f} s"
        + (f" ({report.rate:.1f} points/s, {describe_workers(report.workers)})" if report.computed else "")
    )


def _summary(spec: Any, target: Path) -> dict[str, Any]:
    return {
        "spec": spec.source,
        "model": spec.model.name,
        "points": spec.count,
        "group_sizes": [g.size for g in spec.groups],
        "axes": [[p.path for p in g.paths] for g in spec.groups],
        "columns": spec.input_columns,
        "out": str(target),
    }


def _progress(total: int) -> tuple[Any, Any]:
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        ProgressColumn,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )
    from rich.text import Text

    class RateColumn(ProgressColumn):
        """Points per second."""

        def render(self, task: Any) -> Text:
            speed = task.finished_speed or task.speed
            return Text("" if speed is None else f"{speed:,.1f} pts/s", style="cyan")

    progress = Progress(
        TextColumn("sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        RateColumn(),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        TimeRemainingColumn(),
        console=err_console,
        transient=False,
    )
    task = progress.add_task("sweep", total=total)
    return progress, task
