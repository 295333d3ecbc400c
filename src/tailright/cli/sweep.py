"""``tailright sweep SPEC``: run a parameter sweep into a Parquet table."""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape

from tailright.cli.common import JsonOpt, ProfilesOpt, err_console, out_console

EPILOG = """Examples:

  tailright sweep sweeps/fig6b.yaml --out fig6b.parquet --jobs 2

  tailright sweep sweeps/fig6b.yaml --out fig6b.parquet --resume      (finish an interrupted run)

  tailright sweep big.yaml --out big.parquet --backend dask --scheduler tcp://10.0.0.5:8786

  tailright sweep sweeps/fig4a.yaml --dry-run                          (count the points, run nothing)

  tailright sweep examples/montecarlo.yaml --out mc.parquet            (uncertain: every trial, and mc.summary.parquet)
"""
EPILOG += (
    "\nExit status: 0 done; 2 bad input (one error line); 75 the Dask cluster was lost (its scheduler, or "
    "every worker for --worker-timeout); 130 interrupted (Ctrl-C). After 75 or 130 the finished chunks are "
    "kept and the one stderr line gives the --resume command that continues.\n\n"
    "Rate: the progress bar's pts/s and --json's points_per_second are one number, the points computed in "
    "this run over the wall time of its compute phase (compute_seconds: first chunk handed out to last "
    "chunk written, worker start-up included; the checks before and the table assembly after left out).\n"
)

EXIT_CLUSTER_LOST = 75
"""Exit status when the Dask scheduler, or every worker, is lost mid-sweep (sysexits' EX_TEMPFAIL:
try again later; ``--resume`` continues from the checkpoints)."""
EXIT_INTERRUPTED = 130
"""Exit status on Ctrl-C (128 + SIGINT, as shells report it)."""


def register(app: typer.Typer) -> None:
    """Add ``sweep`` to the app."""
    app.command(
        "sweep",
        epilog=EPILOG,
        help="Run a parameter sweep (a YAML spec: the docs' sweep spec reference) in parallel into a Parquet table, "
        "checkpointed and resumable.",
    )(sweep)


OutOpt = Annotated[
    Path | None,
    typer.Option(
        "--out",
        "-o",
        metavar="TABLE.parquet|.csv|.json",
        help="Output table: Parquet, or CSV (its provenance in TABLE.csv.json) or JSON; a Monte-Carlo "
        "summary beside it in the same format \\[default: SPEC with .parquet].",
    ),
]
JobsOpt = Annotated[
    int | None,
    typer.Option(
        "--jobs",
        "-j",
        metavar="N",
        help="Parallel workers, -1 for all cores \\[default: all cores once the sweep has about 2 s of "
        "work per worker, fewer (down to in-process) for a small sweep].",
    ),
]
BackendOpt = Annotated[
    str,
    typer.Option(
        "--backend",
        metavar="loky|dask",
        help="loky: local worker processes (joblib); dask: every chunk on a Dask cluster (dask.distributed). "
        "With dask, --jobs is the most chunks on the cluster at once \\[default: two per worker thread].",
    ),
]
SchedulerOpt = Annotated[
    str | None,
    typer.Option(
        "--scheduler",
        metavar="tcp://HOST:PORT",
        help="Dask scheduler address (with --backend dask; without it a local cluster of --jobs workers).",
    ),
]
WorkerTimeoutOpt = Annotated[
    float | None,
    typer.Option(
        "--worker-timeout",
        metavar="SECONDS",
        help="With --backend dask: give up (exit 75, chunks kept) once the cluster has had no worker this long "
        "\\[default: 60].",
    ),
]
ResumeOpt = Annotated[
    bool,
    typer.Option("--resume", help="Complete an interrupted sweep from its checkpoints (TABLE.parquet.parts/)."),
]
MaxPointsOpt = Annotated[
    int, typer.Option("--max-points", metavar="N", help="Refuse specs with more points than this.")
]
ChunkSizeOpt = Annotated[
    int | None,
    typer.Option("--chunk-size", metavar="N", help="Points per task and checkpoint \\[default: per model]."),
]
DryRunOpt = Annotated[bool, typer.Option("--dry-run", help="Validate the spec and print the point count only.")]


def sweep(
    spec: Annotated[Path, typer.Argument(metavar="SPEC.yaml", help="Sweep spec (model, robot, surface, axes).")],
    out: OutOpt = None,
    jobs: JobsOpt = None,
    backend: BackendOpt = "loky",
    scheduler: SchedulerOpt = None,
    worker_timeout: WorkerTimeoutOpt = None,
    resume: ResumeOpt = False,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing table and its checkpoints.")] = False,
    max_points: MaxPointsOpt = 1_000_000,
    chunk_size: ChunkSizeOpt = None,
    dry_run: DryRunOpt = False,
    profiles: ProfilesOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Run a parameter sweep into a Parquet table."""

    from tailright.cli.common import compile_notice, from_option, print_json
    from tailright.errors import TailrightInputError
    from tailright.jit_cache import SWEEP_ENTRY_POINTS
    from tailright.sweep.run import check_size, run_sweep
    from tailright.sweep.spec import load_spec

    with from_option("SPEC.yaml", spec):  # a missing spec names the argument
        loaded = load_spec(spec, profiles_dirs=profiles)
    if jobs is not None and jobs < 1 and jobs != -1:
        raise TailrightInputError(
            f"expected a positive number of jobs (or -1 for all cores), got {jobs}", source="--jobs"
        )
    target = out if out is not None else spec.with_suffix(".parquet")
    if dry_run:
        check_size(loaded, max_points)
        summary = _summary(loaded, target)
        if as_json:
            print_json(summary)
        else:
            sizes = " x ".join(str(n) for n in summary["group_sizes"]) or "1"
            out_console.print(
                f"{counted(summary['points'], 'point')} of the {summary['model']} model ({sizes}); "
                f"would write {target}",
                soft_wrap=True,
            )
        return

    check_size(loaded, max_points)
    progress, task = _progress(loaded.count)
    resume_command = _resume_command(
        spec,
        target,
        jobs=jobs,
        backend=backend,
        scheduler=scheduler,
        worker_timeout=worker_timeout,
        max_points=max_points,
        chunk_size=chunk_size,
        profiles=profiles,
        as_json=as_json,
    )
    started = stopped_early = False
    first: int | None = None
    # local workers run the compiled batch: say so when numba's disk cache for it is cold or stale
    compiled = loaded.model.name == "terrestrial" and loaded.options.get("solver") == "fast" and backend == "loky"
    notice = compile_notice(functions=SWEEP_ENTRY_POINTS) if compiled else contextlib.nullcontext(lambda: None)

    def on_progress(done: int, total: int) -> None:
        nonlocal started, first
        if not started:  # only once the checks have passed: an input error stays one line
            progress.start()
            started = True
        if first is None:  # called right before the compute phase starts: the rate counts from here
            first = done
            progress.update(
                task, completed=done, total=total, compute_started=time.perf_counter(), first=done, rate=None
            )
            return
        if done > first:
            first_chunk_done()  # the first chunk is in: the solver is loaded, no compile notice
        fields = progress.tasks[task].fields
        elapsed = time.perf_counter() - fields["compute_started"]
        progress.update(task, completed=done, total=total, rate=(done - first) / elapsed if elapsed > 0 else None)

    with reporting_stops(target, resume_command), notice as first_chunk_done:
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
                worker_timeout=worker_timeout,
            )
        except BaseException:
            stopped_early = True  # said in one line below: no half-drawn bar above it
            raise
        finally:
            if started:
                _stop(progress, erase=stopped_early)
    _print_report(report, loaded, backend, as_json)


SUMMARY_SHOWN = 20
"""Design points of a Monte-Carlo summary printed when the sweep ends (``table show`` prints any)."""


def _print_report(report: Any, loaded: Any, backend: str, as_json: bool) -> None:
    """What a finished sweep says: the JSON, or a line per table written (and a Monte-Carlo summary's values)."""
    from tailright.cli.common import print_json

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
    summary_table = _summary_table(loaded, report.out)
    if summary_table is not None:
        data["summary_table"] = str(summary_table)
    if backend == "dask":
        data["dask_workers"] = list(report.dask_workers)
    if as_json:
        print_json(data)
        return
    if report.already_complete:
        out_console.print(f"{report.out} is already complete ({counted(report.points, 'point')}); nothing to do")
        return
    reused = f", {report.reused:,} from checkpoints" if report.reused else ""
    errors = f", [red]{counted(report.errors, 'error row')}[/]" if report.errors else ""
    out_console.print(
        f"wrote [bold]{report.out}[/]: {counted(report.points, 'point')}{reused}{errors} in {report.seconds:.1f} s"
        + (f" ({report.rate:.1f} points/s, {_ran_on(report)})" if report.computed else "")
    )
    if summary_table is not None and loaded.trials is not None:  # (a summary table: a Monte-Carlo sweep)
        out_console.print(
            f"wrote [bold]{summary_table}[/]: success probability of "
            f"{counted(loaded.design_spec.count, 'design point')}, {loaded.trials.samples:,} trials each"
        )
        _print_summary(summary_table)


def _print_summary(path: Path) -> None:
    """A Monte-Carlo summary's values: per design point its inputs, the successes, the probability with its
    Wilson interval, and the righting time's mean and sd among the successes."""
    from rich.table import Table

    from tailright.export import read_frame

    frame, metadata = read_frame(path)
    inputs = [c for c in metadata.get("input_columns", []) if c in frame.columns]
    table = Table(show_edge=False, header_style="bold")
    for name in (*inputs, "successes", "P(success) [95 % CI]", "righting ms (successes)"):
        table.add_column(name, justify="right", overflow="fold")
    for _, row in frame.head(SUMMARY_SHOWN).iterrows():
        mean, sd = row.get("righting_time_ms_mean"), row.get("righting_time_ms_std")
        time = "—" if mean is None or mean != mean else f"{mean:.1f}" + ("" if sd != sd else f" ± {sd:.1f}")
        table.add_row(
            *(f"{row[c]:g}" if isinstance(row[c], float) else str(row[c]) for c in inputs),
            f"{row['successes']}/{row['trials']}",
            f"{row['success_probability']:.3f} [{row['success_ci_low']:.3f}, {row['success_ci_high']:.3f}]",
            time,
        )
    out_console.print(table)
    if len(frame) > SUMMARY_SHOWN:
        out_console.print(
            f"... {len(frame) - SUMMARY_SHOWN} more: tailright table show {path} --head 0", soft_wrap=True
        )


def _summary_table(spec: Any, out: Path) -> Path | None:
    """A Monte-Carlo sweep's summary table (``T.summary.parquet``), else ``None``."""
    if spec.trials is None:
        return None
    from tailright.sweep.montecarlo import summary_path

    return summary_path(out)


def counted(n: int, noun: str, plural: str | None = None) -> str:
    """``1 point``, ``2 points``, ``1,000 points``: a count and its noun, singular for one."""
    return f"{n:,} {noun if n == 1 else (plural or noun + 's')}"


def _ran_on(report: Any) -> str:
    """Where the points were computed: the Dask workers that did it, else the local workers."""
    from tailright.cli.common import describe_workers

    if report.dask_workers:
        return counted(len(report.dask_workers), "Dask worker")
    return describe_workers(report.workers)


def _resume_command(
    spec: Path,
    target: Path,
    *,
    jobs: int | None,
    backend: str,
    scheduler: str | None,
    worker_timeout: float | None,
    max_points: int,
    chunk_size: int | None,
    profiles: list[Path] | None,
    as_json: bool,
) -> str:
    """The command that continues this sweep from its checkpoints: the same options, ``--resume``, no ``--force``."""
    import shlex

    from tailright.sweep.run import DEFAULT_MAX_POINTS

    words = ["tailright", "sweep", str(spec), "--out", str(target)]
    if jobs is not None:
        words += ["--jobs", str(jobs)]
    if backend != "loky":
        words += ["--backend", backend]
    if scheduler is not None:
        words += ["--scheduler", scheduler]
    if worker_timeout is not None:
        words += ["--worker-timeout", f"{worker_timeout:g}"]
    if max_points != DEFAULT_MAX_POINTS:
        words += ["--max-points", str(max_points)]
    if chunk_size is not None:
        words += ["--chunk-size", str(chunk_size)]
    for folder in profiles or []:
        words += ["--profiles", str(folder)]
    if as_json:
        words.append("--json")
    return shlex.join([*words, "--resume"])


def _stop(progress: Any, *, erase: bool) -> None:
    """Stop the bar; with ``erase``, leave nothing of it (a terminal's line is cleared, a log gets no last frame)."""
    if not erase:
        progress.stop()
    elif progress.console.is_terminal:
        progress.live.transient = True
        progress.stop()
    else:
        with progress.console.capture():  # (rich's transient stop still writes a newline to a file)
            progress.stop()


def _summary(spec: Any, target: Path) -> dict[str, Any]:
    return {
        "spec": spec.source,
        "model": spec.model.name,
        "points": spec.count,
        "group_sizes": [g.size for g in spec.groups],
        "axes": [[p.path for p in g.paths] for g in spec.groups],
        "columns": spec.input_columns,
        "out": str(target),
        **(
            {
                "design_points": spec.design_spec.count,
                "samples": spec.trials.samples,
                "summary_table": str(_summary_table(spec, target)),
            }
            if spec.trials is not None
            else {}
        ),
    }


def _progress(total: int) -> tuple[Any, Any]:
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        ProgressColumn,
        TextColumn,
        TimeElapsedColumn,
    )
    from rich.text import Text

    class RateColumn(ProgressColumn):
        """Points computed in this run per second of its compute phase, as of the last finished chunk
        (:attr:`tailright.sweep.run.SweepReport.rate`, ``--json``'s ``points_per_second``)."""

        def render(self, task: Any) -> Text:
            rate = task.fields.get("rate")
            return Text("" if rate is None else f"{rate:,.1f} pts/s", style="cyan")

    class RemainingColumn(ProgressColumn):
        """Time left at that rate."""

        def render(self, task: Any) -> Text:
            rate = task.fields.get("rate")
            if not rate or task.total is None:
                return Text("-:--:--", style="progress.remaining")
            left = int(max(0.0, task.total - task.completed) / rate)
            return Text(f"{left // 3600}:{left // 60 % 60:02d}:{left % 60:02d}", style="progress.remaining")

    progress = Progress(
        TextColumn("sweep"),
        BarColumn(),
        MofNCompleteColumn(),
        RateColumn(),
        TimeElapsedColumn(),
        TextColumn("ETA"),
        RemainingColumn(),
        console=err_console,
        transient=False,
    )
    task = progress.add_task("sweep", total=total, rate=None)
    return progress, task


@contextlib.contextmanager
def reporting_stops(target: Path, resume_command: str) -> Iterator[None]:
    """A sweep stopped by Ctrl-C or by a lost cluster: one line saying what was saved and the command that
    finishes it, and the exit status (:data:`EXIT_INTERRUPTED`, :data:`EXIT_CLUSTER_LOST`)."""
    from tailright.cli.common import report_error
    from tailright.sweep.checkpoints import parts_dir
    from tailright.sweep.run import SweepClusterLost, SweepInterrupted

    try:
        yield
    except SweepInterrupted as exc:
        err_console.print(
            f"[yellow]interrupted[/]: {exc.done} of {counted(exc.total, 'chunk')} saved in {parts_dir(target)}; "
            f"to finish: [bold]{escape(resume_command)}[/]",
            soft_wrap=True,
            highlight=False,
        )
        raise typer.Exit(EXIT_INTERRUPTED) from None
    except SweepClusterLost as exc:
        report_error(
            f"{exc.reason}; {exc.done} of {counted(exc.total, 'chunk')} saved in {parts_dir(target)}; "
            f"to continue: {resume_command}"
        )
        raise typer.Exit(EXIT_CLUSTER_LOST) from None
