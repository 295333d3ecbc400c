"""``tailright calibrate EXPERIMENT.yaml``: fit the unknowns to measured trials and telemetry, with intervals,
and predict the held-out experiments."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from tailright.cli.common import JsonOpt, ProfilesOpt, err_console, out_console

EPILOG = """Examples:

  tailright calibrate examples/calibration/table2-wood.yaml --out fit.yaml    (fit on wood, predict the rest)

  tailright calibrate experiments.yaml --out fit.yaml --json --plot fit.png

  tailright calibrate experiments.yaml --out fit.yaml --cross-validate --jobs 2
"""
EPILOG += (
    "\nThe experiment file names the robot, how the trials were run (options:), the experiments (a surface, "
    "optional set:, and the measurements: trials: FILE.csv or righting_time_ms: {mean, sd, n} with successes: "
    "K/N, optional telemetry: FILE.csv), the parameters to fit with their bounds, and the held-out experiments. "
    "See the guide: docs/guide/calibration.md.\n\n"
    "Exit status: 0 done; 2 bad input (one error line naming the file and the key or row).\n"
)


def register(app: typer.Typer) -> None:
    """Add ``calibrate`` to the app."""
    app.command(
        "calibrate",
        epilog=EPILOG,
        help="Fit unknown parameters (friction, motor, battery, ...) to measured righting trials and telemetry "
        "by maximum likelihood (scipy least_squares), with 95 % intervals (Jacobian, profile likelihood), and "
        "predict held-out experiments with intervals; writes FIT.yaml with set:/uncertain: blocks for specs.",
    )(calibrate)


ExperimentsArg = Annotated[
    Path, typer.Argument(metavar="EXPERIMENT.yaml", help="Experiment file (robot, experiments, parameters, holdout).")
]
OutOpt = Annotated[
    Path | None,
    typer.Option("--out", "-o", metavar="FIT.yaml", help="The fit \\[default: EXPERIMENT with .fit.yaml]."),
]
PlotOpt = Annotated[
    Path | None,
    typer.Option("--plot", metavar="FIG.png|FIG.svg", help="Measured vs predicted, and the telemetry overlay."),
]
CrossOpt = Annotated[
    bool, typer.Option("--cross-validate", help="Also predict each fitted experiment from a fit to the others.")
]
JobsOpt = Annotated[int, typer.Option("--jobs", "-j", metavar="N", help="Parallel workers (-1: all cores).")]
BackendOpt = Annotated[
    str, typer.Option("--backend", metavar="loky|dask", help="Where the simulations run (as for tailright sweep).")
]
SchedulerOpt = Annotated[
    str | None,
    typer.Option("--scheduler", metavar="tcp://HOST:PORT", help="Dask scheduler address (with --backend dask)."),
]
PosteriorOpt = Annotated[
    int,
    typer.Option(
        "--posterior",
        metavar="N",
        help="Also draw an MCMC posterior of N samples (emcee, the calibrate extra) and predict from it.",
    ),
]
ForceOpt = Annotated[bool, typer.Option("--force", help="Replace an existing FIT.yaml.")]


def calibrate(
    experiments: ExperimentsArg,
    out: OutOpt = None,
    plot: PlotOpt = None,
    cross_validate: CrossOpt = False,
    jobs: JobsOpt = 1,
    backend: BackendOpt = "loky",
    scheduler: SchedulerOpt = None,
    posterior: PosteriorOpt = 0,
    force: ForceOpt = False,
    profiles: ProfilesOpt = None,
    as_json: JsonOpt = False,
) -> None:
    """Fit the experiment file's parameters and predict its held-out experiments."""
    import os

    from tailright.calibration.fit import calibrate as run_calibration
    from tailright.calibration.model import Runner
    from tailright.calibration.results import to_dict, write_fit
    from tailright.calibration.spec import load_calibration_spec
    from tailright.cli.common import from_option, print_json
    from tailright.errors import TailrightInputError

    if backend not in ("loky", "dask"):
        raise TailrightInputError(f"expected loky or dask, got {backend!r}", source="--backend")
    if jobs == -1:
        jobs = os.cpu_count() or 1
    if jobs < 1:
        raise TailrightInputError(
            f"expected a positive number of jobs (or -1 for all cores), got {jobs}", source="--jobs"
        )
    target = out if out is not None else experiments.with_name(experiments.stem + ".fit.yaml")
    if posterior < 0:
        raise TailrightInputError(f"expected a number of samples >= 0, got {posterior}", source="--posterior")
    if posterior:
        from tailright.calibration.posterior import emcee_module

        emcee_module()
    if target.suffix.lower() not in (".yaml", ".yml"):
        raise TailrightInputError(f"expected a .yaml file name, got {str(target)!r}", source="--out")
    if target.exists() and not force:
        raise TailrightInputError(f"{target} exists: --force replaces it", source="--out")
    if plot is not None:
        from tailright.cli.plot import _check_out
        from tailright.cli.sensitivity import _renamed_option

        with _renamed_option("--out", "--plot"):
            _check_out(plot)
    with from_option("EXPERIMENT.yaml", experiments):
        spec = load_calibration_spec(experiments, profiles_dirs=profiles)

    runner = Runner(jobs, "dask" if backend == "dask" else "local", scheduler)
    status = err_console.status("calibrating: simulating the starts", spinner="dots")
    interactive = err_console.is_terminal
    if interactive:
        status.start()

    def progress(message: str) -> None:
        if interactive:
            status.update(f"calibrating: {message}")

    try:
        result = run_calibration(
            spec, runner=runner, cross_validate=cross_validate, posterior=posterior, progress=progress
        )
    finally:
        if interactive:
            status.stop()
        runner.close()
    write_fit(result, target)
    if plot is not None:
        from tailright.plots.calibration import calibration_figure
        from tailright.plots.figure import save_figure

        save_figure(calibration_figure(result), plot)
        err_console.print(f"figure written to [bold]{plot}[/]")
    document = to_dict(result)
    if as_json:
        print_json(document)
        return
    _print(document, target)


def _ms(value: float | None) -> str:
    return "—" if value is None else f"{value:.1f}"


def _print(document: dict[str, Any], target: Path) -> None:
    from rich.table import Table

    fit = document["fit"]
    parameters = Table(title=f"fitted parameters ({fit['simulations']:,} simulations)", title_justify="left")
    for column in ("parameter", "value", "sd", "95 % interval", "method"):
        parameters.add_column(column, justify="left" if column == "parameter" else "right")
    for name, p in document["parameters"].items():
        u = f" {p['unit']}" if p["unit"] else ""
        if p["identifiable"]:
            bounded = {"from": " (at the lower bound)", "to": " (at the upper bound)"}.get(p["bounded"] or "", "")
            parameters.add_row(
                name,
                f"{p['best']:.4g}{u}",
                "—" if p["sd"] is None else f"{p['sd']:.2g}{u}",
                f"{p['ci_low']:.4g} .. {p['ci_high']:.4g}{u}{bounded}",
                p["interval"],
            )
        else:
            parameters.add_row(
                name, "not identifiable", "—", f"spans the bounds {p['from']:g} .. {p['to']:g}{u}", p["interval"]
            )
    out_console.print(parameters)
    if document["posterior"] is not None:
        post = document["posterior"]
        table = Table(
            title=f"posterior ({post['samples']} samples, {post['walkers']} walkers, acceptance "
            f"{post['acceptance_fraction']:.2f})",
            title_justify="left",
        )
        for column in ("parameter", "median", "95 % credible interval"):
            table.add_column(column, justify="left" if column == "parameter" else "right")
        for name, q in post["parameters"].items():
            u = f" {q['unit']}" if q["unit"] else ""
            table.add_row(name, f"{q['median']:.4g}{u}", f"{q['ci_low']:.4g} .. {q['ci_high']:.4g}{u}")
        out_console.print(table)
    fitted = Table(title="fitted experiments (ms)", title_justify="left")
    for column in ("experiment", "measured", "model", "residual", "successes", "telemetry RMS"):
        fitted.add_column(column, justify="left" if column == "experiment" else "right")
    for x in fit["experiments"]:
        measured = _ms(x["measured_mean_ms"]) + ("" if x["measured_sd_ms"] is None else f" ± {x['measured_sd_ms']:.1f}")
        fitted.add_row(
            x["name"],
            measured,
            _ms(x["predicted_ms"]),
            "—" if x["residual_ms"] is None else f"{x['residual_ms']:+.1f}",
            f"{x['measured_successes']}/{x['trials']} (model {x['predicted_success_probability']:.0%})",
            "—" if x["telemetry_rmse_deg"] is None else f"{x['telemetry_rmse_deg']:.2f}°",
        )
    out_console.print(fitted)
    for title, rows in (
        ("held-out predictions (ms)", document["holdout"]),
        ("cross-validation (ms)", document["cross_validation"]),
    ):
        if not rows:
            continue
        table = Table(title=title, title_justify="left")
        for column in ("experiment", "measured", "predicted", "95 % interval", "within", "successes"):
            table.add_column(column, justify="left" if column == "experiment" else "right")
        for h in rows:
            measured = _ms(h["measured_mean_ms"]) + (
                "" if h["measured_sd_ms"] is None else f" ± {h['measured_sd_ms']:.1f}"
            )
            interval = (
                "—" if h["predicted_low_ms"] is None else f"{h['predicted_low_ms']:.1f} .. {h['predicted_high_ms']:.1f}"
            )
            within = {True: "yes", False: "[bold red]no[/]", None: "—"}[h["within"]]
            table.add_row(
                h["name"],
                measured,
                _ms(h["predicted_ms"]),
                interval,
                within,
                f"{h['measured_successes']}/{h['trials']} (model {h['predicted_success_probability']:.0%})",
            )
        out_console.print(table)
    rmse = "—" if fit["rmse_ms"] is None else f"{fit['rmse_ms']:.1f} ms"
    out_console.print(f"fit: RMS error of the means {rmse}; written to [bold]{target}[/]", soft_wrap=True)
