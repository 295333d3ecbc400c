"""``tailright optimize SPEC``: find the best tail and motor for a robot (Optuna), resumable, in parallel."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Annotated, Any

import typer
from rich.markup import escape

from tailright.cli.common import JsonOpt, ProfilesOpt, err_console, out_console

EPILOG = """Examples:

  tailright optimize examples/optimize.yaml --out build/optimize.parquet

  tailright optimize examples/optimize.yaml --out build/optimize.parquet --resume      (continue after a kill)

  tailright optimize examples/optimize.yaml --jobs 2 --trials 400      (two workers, a bigger budget)

  tailright optimize examples/optimize-robust.yaml      (uncertain: success probability over Monte-Carlo trials)

  tailright optimize big.yaml --storage postgresql://db/studies --study big      (the same on every machine)

  tailright plot pareto build/optimize.parquet --out pareto.png
"""
EPILOG += (
    "\nStorage: a SQLite file next to the output by default (RESULTS.optuna.db); --storage takes a database URL "
    "(sqlite:///FILE, postgresql://...) or journal:FILE (for shared file systems). "
    "Exit status: 0 done; 2 bad input (one error line); 130 interrupted (Ctrl-C): the finished trials are kept "
    "and the one stderr line gives the --resume command that continues.\n"
)

EXIT_INTERRUPTED = 130


def register(app: typer.Typer) -> None:
    """Add ``optimize`` to the app."""
    app.command(
        "optimize",
        epilog=EPILOG,
        help="Optimise design variables (tail length, motor, gear ratio, ...) for objectives over surfaces "
        "(a YAML spec, see examples/optimize.yaml): Optuna, stored and resumable, into a Parquet table of trials.",
    )(optimize)


OutOpt = Annotated[
    Path | None,
    typer.Option(
        "--out",
        "-o",
        metavar="RESULTS.parquet|.csv|.json",
        help="Trial table (a .csv with its provenance in RESULTS.csv.json) \\[default: SPEC with .parquet].",
    ),
]
TrialsOpt = Annotated[
    int | None, typer.Option("--trials", "-n", metavar="N", help="Trial budget \\[default: the spec's trials].")
]
JobsOpt = Annotated[
    int, typer.Option("--jobs", "-j", metavar="N", help="Worker processes filling the study (1: in-process).")
]
StorageOpt = Annotated[
    str | None,
    typer.Option(
        "--storage",
        metavar="URL",
        help="Study storage: sqlite:///FILE, a database URL, or "
        "journal:FILE \\[default: sqlite next to the output, RESULTS.optuna.db].",
    ),
]
StudyOpt = Annotated[
    str | None,
    typer.Option(
        "--study",
        metavar="NAME",
        help="Study name in the storage; an existing study of the same "
        "spec is joined (other machines fill it too) \\[default: the spec's file name].",
    ),
]
ResumeOpt = Annotated[
    bool, typer.Option("--resume", help="Continue the stored study (after a kill: lost trials are retried).")
]


def optimize(
    spec: Annotated[Path, typer.Argument(metavar="SPEC.yaml", help="Optimisation spec (variables, objectives).")],
    out: OutOpt = None,
    trials: TrialsOpt = None,
    jobs: JobsOpt = 1,
    storage: StorageOpt = None,
    study: StudyOpt = None,
    resume: ResumeOpt = False,
    force: Annotated[bool, typer.Option("--force", help="Delete the stored study and the table, start over.")] = False,
    top: Annotated[int, typer.Option("--top", metavar="N", help="Best designs to show.")] = 10,
    profiles: ProfilesOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Optimise a design into a table of trials."""
    from tailright.cli.common import from_option, print_json, warm_fast_solver
    from tailright.errors import TailrightInputError
    from tailright.optimize.spec import load_optimize_spec

    _require_optuna()
    with from_option("SPEC.yaml", spec):
        loaded = load_optimize_spec(spec, profiles_dirs=profiles)
    if jobs < 1:
        raise TailrightInputError(f"expected a positive number of workers, got {jobs}", source="--jobs")
    if trials is not None and trials < 1:
        raise TailrightInputError(f"expected a positive number of trials, got {trials}", source="--trials")
    if top < 1:
        raise TailrightInputError(f"expected a positive number, got {top}", source="--top")
    if resume and force:
        raise TailrightInputError("give --resume or --force, not both", source="--force")
    budget = trials if trials is not None else loaded.trials
    target = out if out is not None else spec.with_suffix(".parquet")
    from tailright.export import TABLE_SUFFIXES

    if target.suffix not in TABLE_SUFFIXES:
        raise TailrightInputError(f"expected a file name ending in {', '.join(TABLE_SUFFIXES)}", source="--out")

    from tailright.optimize.results import best_rows, provenance, write_results
    from tailright.optimize.study import (
        StudyInterrupted,
        default_storage,
        load_study,
        prepare_study,
        run_study,
        trial_rows,
    )

    storage_url = storage if storage is not None else default_storage(target)
    study_name = study if study is not None else spec.stem
    if target.exists() and not (resume or force or study is not None):
        raise TailrightInputError(
            "the table exists: --resume continues its study, --force starts over", source=str(target)
        )
    info = prepare_study(loaded, storage_url, study_name, resume=resume, force=force, join=study is not None)
    warm_fast_solver(loaded.sweep.robot, loaded.sweep.surface)

    progress, task = _progress(budget, loaded)
    resume_command = _resume_command(
        spec, target, trials=trials, jobs=jobs, storage=storage, study=study, profiles=profiles, as_json=as_json
    )
    started = time.perf_counter()

    def on_progress(state: Any) -> None:
        progress.update(task, completed=min(state.complete, budget), best=_best_text(loaded, state))

    progress.start()
    try:
        report = run_study(loaded, info, budget, jobs=jobs, on_progress=on_progress)
    except StudyInterrupted as exc:
        progress.stop()
        err_console.print(
            f"[yellow]interrupted[/]: {exc.complete} of {exc.budget} trials done in study {escape(study_name)} "
            f"({escape(storage_url)}); to continue: [bold]{escape(resume_command)}[/]",
            soft_wrap=True,
            highlight=False,
        )
        raise typer.Exit(EXIT_INTERRUPTED) from None
    progress.stop()
    seconds = time.perf_counter() - started

    stored = load_study(loaded, info)
    rows = trial_rows(loaded, stored)
    run = {
        "jobs": jobs,
        "budget": budget,
        "trials_before": info.trials_before,
        "trials_told": report.told,
        "seconds": round(seconds, 3),
        "resumed": resume,
    }
    write_results(loaded, rows, target, provenance(loaded, info, run))
    best = best_rows(loaded, rows, top)
    states = [r["state"] for r in rows]
    summary = {
        "table": str(target),
        "storage": storage_url,
        "study": study_name,
        "trials": len(rows),
        "complete": states.count("complete"),
        "failed": states.count("fail"),
        "feasible": sum(bool(r.get("feasible")) for r in rows),
        "pareto": sum(bool(r.get("pareto")) for r in rows),
        "told_this_run": report.told,
        "seconds": round(seconds, 3),
        "trials_per_second": round(report.told / report.seconds, 3) if report.seconds > 0 and report.told else None,
        "workers": jobs,
        "objectives": [{"metric": o.metric, "direction": o.direction} for o in loaded.objectives],
        "best": best,
    }
    if as_json:
        print_json(summary)
        return
    _print_summary(loaded, summary, best)


def _require_optuna() -> None:
    from tailright.errors import TailrightInputError

    try:
        import optuna  # noqa: F401
    except ImportError:
        raise TailrightInputError("tailright optimize needs optuna: pip install 'tailright[optimize]'") from None


def _best_text(spec: Any, state: Any) -> str:
    parts = []
    for objective, value in zip(spec.objectives, state.best, strict=True):
        parts.append(f"{objective.column} {'-' if value is None else f'{value:.4g}'}")
    front = f", front {state.front}" if len(spec.objectives) > 1 else ""
    return f"best {', '.join(parts)} ({state.feasible} feasible{front})"


def _progress(total: int, spec: Any) -> tuple[Any, Any]:
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    progress = Progress(
        TextColumn("optimize"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("[cyan]{task.fields[best]}"),
        console=err_console,
        transient=False,
    )
    task = progress.add_task("optimize", total=total, best="")
    return progress, task


def _print_summary(spec: Any, summary: dict[str, Any], best: list[dict[str, Any]]) -> None:
    from rich.table import Table

    title = "Pareto front" if len(spec.objectives) > 1 else "best designs"
    table = Table(title=f"{title}: {len(best)} distinct design{'s' if len(best) != 1 else ''}", title_justify="left")
    table.add_column("trial", justify="right")
    for variable in spec.variables:
        profile = variable.is_choice and variable.axis.profile
        table.add_column(_header(variable.column), justify="left" if profile else "right", no_wrap=profile)
    for objective in spec.objectives:
        table.add_column(
            f"{_header(objective.column)} ({'min' if objective.direction == 'minimize' else 'max'})",
            justify="right",
            style="bold",
        )
    extra = [c for c in ("worst_righting_time_ms", "added_mass_g") if c not in {o.column for o in spec.objectives}]
    for column in extra:
        table.add_column(_header(column), justify="right")
    for row in best:
        cells = [str(row["trial"]) + (f" (+{row['repeats']})" if row.get("repeats") else "")]
        cells += [_cell(row.get(v.column)) for v in spec.variables]
        cells += [_cell(row.get(o.column)) for o in spec.objectives]
        cells += [_cell(row.get(c)) for c in extra]
        table.add_row(*cells)
    if best:
        out_console.print(table)
    else:
        out_console.print("[yellow]no feasible design[/] among the trials")
    rate, workers = summary["trials_per_second"], summary["workers"]
    speed = f" ({rate:.1f} trials/s, {workers} worker{'s' if workers > 1 else ''})" if rate else ""
    out_console.print(
        f"wrote [bold]{escape(summary['table'])}[/]: {summary['trials']} trials ({summary['complete']} complete, "
        f"{summary['failed']} failed), {summary['feasible']} feasible, {summary['pareto']} on the front, "
        f"in {summary['seconds']:.1f} s{speed}; study {escape(summary['study'])} in {escape(summary['storage'])}",
        soft_wrap=True,
        highlight=False,
    )


def _header(column: str) -> str:
    """A column name as a header that can wrap: ``worst_settle_time_ms`` -> ``worst settle time ms``."""
    return column.replace("_", " ")


def _cell(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, float):
        return "—" if not math.isfinite(value) else f"{value:.4g}"
    return str(value)


def _resume_command(
    spec: Path,
    target: Path,
    *,
    trials: int | None,
    jobs: int,
    storage: str | None,
    study: str | None,
    profiles: list[Path] | None,
    as_json: bool,
) -> str:
    """The command that continues this study: the same options and ``--resume``, never ``--force``."""
    import shlex

    words = ["tailright", "optimize", str(spec), "--out", str(target)]
    if trials is not None:
        words += ["--trials", str(trials)]
    if jobs != 1:
        words += ["--jobs", str(jobs)]
    if storage is not None:
        words += ["--storage", storage]
    if study is not None:
        words += ["--study", study]
    for folder in profiles or []:
        words += ["--profiles", str(folder)]
    if as_json:
        words.append("--json")
    return shlex.join([*words, "--resume"])
