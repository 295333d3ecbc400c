"""``tailright table info FILE``, ``table show FILE``, ``table export FILE OUT`` and ``table check FRESH REFERENCE``."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Any

import typer

from tailright.cli.common import JsonOpt, out_console
from tailright.cli.sweep import counted

INFO_EPILOG = """Example:

  tailright table info sweeps/fig6b.parquet
"""

CHECK_EPILOG = """Examples:

  tailright table check build/tables/fig6b.parquet sweeps/fig6b.parquet

  tailright table check build/tables sweeps --tol righting_time_ms=0.5

Exit status 0 when every table matches, 1 when some row differs.
Default tolerances (|fresh - ref| <= abs + rel |ref|): *_ms abs 1e-3; *_J abs 1e-9; other
floats abs 1e-6, rel 1e-6; text, booleans and integers exactly.
"""

SHOW_EPILOG = """Examples:

  tailright table show mc.summary.parquet

  tailright table show sweeps/fig6b.parquet --columns tail_length_cm,mu_body,righting_time_ms --where "mu_body > 0.5"

  tailright table show t.parquet --where "outcome != 'righted'" --head 5 --json
"""

EXPORT_EPILOG = """Examples:

  tailright table export mc.summary.parquet mc.csv       (also writes mc.csv.json: the provenance)

  tailright table export sweeps/table2.parquet table2.json --columns surface,righting_time_ms
"""

GROUP_EPILOG = """Examples:

  tailright table info sweeps/fig6b.parquet

  tailright table info traj.parquet      (a trajectory from simulate --out: its robot, --set and solver)

  tailright table show mc.summary.parquet

  tailright table export fig6b.parquet fig6b.csv

  tailright table check build/tables sweeps --tol righting_time_ms=0.5
"""

SHOWN_BY_DEFAULT: tuple[str, ...] = (
    "status",
    "righted",
    "outcome",
    "reason",
    "righting_time_ms",
    "settle_time_ms",
    "required_torque_mNm",
    "trials",
    "success_probability",
    "success_ci_low",
    "success_ci_high",
    "righting_time_ms_mean",
    "righting_time_ms_std",
    "t_ms",
    "body_angle_deg",
    "tail_angle_deg",
    "mode",
)
"""``table show``'s columns without ``--columns``: the table's inputs, then these outputs where it has them
(a sweep's verdict and times, a Monte-Carlo summary's probability, a trajectory's angles)."""

table_app = typer.Typer(
    name="table",
    help="Inspect and compare sweep tables (Parquet written by `tailright sweep`) and trajectory files.",
    epilog=GROUP_EPILOG,
    no_args_is_help=True,
    rich_markup_mode="rich",
)


def register(app: typer.Typer) -> None:
    """Add the ``table`` group to the app."""
    table_app.command("info", epilog=INFO_EPILOG, help="Print a table's provenance: spec, profiles, versions.")(info)
    table_app.command("show", epilog=SHOW_EPILOG, help="Print a table's rows (some columns, some rows).")(show)
    table_app.command(
        "export", epilog=EXPORT_EPILOG, help="Copy a table to CSV (with a .csv.json provenance sidecar) or JSON."
    )(export)
    table_app.command(
        "check", epilog=CHECK_EPILOG, help="Compare fresh tables with reference ones; print the rows that differ."
    )(check)
    app.add_typer(table_app)


ColumnsOpt = Annotated[
    str | None,
    typer.Option("--columns", metavar="A,B,...", help="The columns, in this order (comma-separated)."),
]
WhereOpt = Annotated[
    str | None,
    typer.Option(
        "--where",
        metavar="EXPR",
        help='Only the rows where this pandas expression holds: "righted and tail_length_cm > 8", '
        "\"outcome != 'righted'\".",
    ),
]


def _columns(text: str | None) -> list[str] | None:
    if text is None:
        return None
    names = [name.strip() for name in text.split(",") if name.strip()]
    if not names:
        from tailright.errors import TailrightInputError

        raise TailrightInputError("expected column names separated by commas", source="--columns")
    return names


def _default_columns(frame: Any, metadata: dict[str, Any]) -> list[str]:
    inputs = [c for c in metadata.get("input_columns", []) if c in frame.columns]
    chosen = [*inputs, *(c for c in SHOWN_BY_DEFAULT if c in frame.columns and c not in inputs)]
    return chosen if len(chosen) > len(inputs) else [str(c) for c in frame.columns]


def _text(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, float):
        return "—" if value != value else f"{value:.6g}"
    return str(value)


def show(
    file: Annotated[Path, typer.Argument(metavar="TABLE.parquet", help="A table written by tailright.")],
    columns: ColumnsOpt = None,
    where: WhereOpt = None,
    head: Annotated[int, typer.Option("--head", metavar="N", help="At most this many rows (0: all).", min=0)] = 20,
    as_json: JsonOpt = False,
) -> None:
    """Print the rows of a table: its inputs and main outputs, or --columns; --where selects rows."""
    from rich.table import Table

    from tailright.cli.common import from_option, print_json
    from tailright.export import read_frame, select

    with from_option("TABLE.parquet", file):
        frame, metadata = read_frame(file)
    names = _columns(columns) or _default_columns(frame, metadata)
    matching = select(frame, columns=names, where=where)
    shown = matching.head(head) if head else matching
    if as_json:
        from tailright.export import _cell

        print_json(
            {
                "file": str(file),
                "rows": len(frame),
                "matching": len(matching),
                "columns": names,
                "data": [{k: _cell(v) for k, v in row.items()} for row in shown.to_dict(orient="records")],
            }
        )
        return
    table = Table(show_edge=False, header_style="bold")
    for name in names:
        table.add_column(name, justify="right" if frame[name].dtype.kind in "fiub" else "left", overflow="fold")
    for row in shown.itertuples(index=False):
        table.add_row(*(_text(value) for value in row))
    out_console.print(table)
    selected = f", {len(matching)} where {where}" if where else ""
    out_console.print(f"{len(shown)} of {counted(len(frame), 'row')}{selected}", soft_wrap=True)


def export(
    file: Annotated[Path, typer.Argument(metavar="TABLE.parquet", help="A table written by tailright.")],
    out: Annotated[Path, typer.Argument(metavar="OUT.csv|OUT.json", help="The copy to write (by its suffix).")],
    columns: ColumnsOpt = None,
    where: WhereOpt = None,
    force: Annotated[bool, typer.Option("--force", help="Overwrite an existing OUT file.")] = False,
) -> None:
    """Copy a table (all of it, or --columns and --where) to CSV or JSON, with its provenance."""
    from tailright.cli.common import err_console, from_option
    from tailright.errors import TailrightInputError
    from tailright.export import FORMATS, read_frame, select
    from tailright.export import export as write

    if out.suffix.lower() not in FORMATS:
        raise TailrightInputError(f"expected a file ending in {' or '.join(FORMATS)}, got {str(out)!r}", source="OUT")
    if out.exists() and not force:
        raise TailrightInputError("already exists; pass --force to overwrite it", source=str(out))
    with from_option("TABLE.parquet", file):
        frame, metadata = read_frame(file)
    chosen = select(frame, columns=_columns(columns), where=where)
    written = write(chosen, {**metadata, "exported_from": str(file), "where": where}, out)
    err_console.print(
        f"wrote {' and '.join(str(p) for p in written)}: {counted(len(chosen), 'row')}, "
        f"{counted(len(chosen.columns), 'column')}",
        soft_wrap=True,
    )


def info(
    file: Annotated[
        Path,
        typer.Argument(
            metavar="TABLE.parquet", help="A table written by tailright sweep, or a trajectory by simulate --out."
        ),
    ],
    as_json: JsonOpt = False,
) -> None:
    """Print a table's provenance metadata and columns."""
    import pyarrow.parquet as pq
    from rich.table import Table

    from tailright.cli.common import from_option, print_json
    from tailright.io import read_metadata

    with from_option("TABLE.parquet", file):
        meta = read_metadata(file)
    parquet = pq.ParquetFile(file)
    schema = parquet.schema_arrow
    if as_json:
        print_json(
            {
                "file": str(file),
                "rows": parquet.metadata.num_rows,
                "columns": {f.name: str(f.type) for f in schema},
                "metadata": meta,
            }
        )
        return
    summary = Table(title=f"{file}", show_header=False, title_justify="left")
    summary.add_column("key", style="bold")
    summary.add_column("value")
    libs = ", ".join(f"{k} {v}" for k, v in meta.get("libraries", {}).items())
    run = meta.get("run", {})
    profiles = meta.get("profiles", {})
    if meta.get("kind") == "trajectory":
        _trajectory_info(summary, meta, parquet.metadata.num_rows, libs)
        return
    if meta.get("kind") == "montecarlo-summary":
        trials = meta.get("montecarlo", {})
        summary.add_row(
            "kind",
            f"Monte-Carlo summary of {meta.get('trial_table')}: one row per design point, "
            f"{trials.get('samples')} trials each (seed {trials.get('seed')})",
        )
    elif meta.get("montecarlo"):
        trials = meta["montecarlo"]
        summary.add_row(
            "kind",
            f"Monte-Carlo trials: {trials.get('design_count')} design points x "
            f"{trials.get('samples')} trials (seed {trials.get('seed')}); summary in "
            f"{trials.get('summary_table')}",
        )
    for key, value in (
        ("rows", f"{parquet.metadata.num_rows:,} ({counted(meta.get('error_count', 0), 'error row')})"),
        ("model", f"{meta.get('model')} ({meta.get('model_version')})"),
        ("spec", f"{meta.get('spec_file')} (fingerprint {meta.get('spec_fingerprint')})"),
        ("axes", " x ".join("+".join(g) for g in meta.get("axes", []))),
        ("robot", f"{profiles.get('robot_ref')} -> {profiles.get('robot', {}).get('name')}"),
        ("surface", f"{profiles.get('surface_ref')}"),
        ("options", _compact(meta.get("options", {}))),
        ("solver", _compact(meta.get("solver_settings", {}))),
        ("tailright", f"{meta.get('tailright_version')} (git {meta.get('git_commit') or 'unknown'})"),
        ("libraries", libs),
        ("ran", f"{run.get('backend')} backend, {_ran_with(run)}, chunks of {run.get('chunk_size')}"),
        ("started", str(meta.get("started_at"))),
        ("finished", str(meta.get("finished_at"))),
    ):
        summary.add_row(key, value)
    out_console.print(summary)
    columns = Table(title="Columns", title_justify="left")
    columns.add_column("name")
    columns.add_column("type")
    for f in schema:
        columns.add_row(f.name, str(f.type))
    out_console.print(columns)
    out_console.print("[bold]Spec[/]")
    out_console.print(meta.get("spec_text", ""), markup=False, highlight=False)


def _trajectory_info(summary: Any, meta: dict[str, Any], rows: int, libs: str) -> None:
    """``table info`` of a trajectory file (``tailright simulate --out``)."""
    profiles = meta.get("profiles", {})
    robot = profiles.get("robot", {})
    surface = profiles.get("surface", {})
    result = meta.get("result", {})
    options = {k: v for k, v in meta.get("options", {}).items() if not isinstance(v, dict)}
    solver = meta.get("solver")
    if meta.get("requested_solver") not in (None, solver):
        solver = f"{solver} (--solver {meta.get('requested_solver')} asked; trajectories come from reference)"
    verdict = (
        f"righted in {result.get('righting_time_ms'):.1f} ms"
        if result.get("righted")
        else f"not righted: {result.get('reason')}"
    )
    for key, value in (
        ("kind", f"trajectory, {rows:,} samples"),
        (
            "robot",
            f"{profiles.get('robot_ref')} -> {robot.get('name')} "
            f"(tail length {robot.get('tail', {}).get('length', float('nan')) * 100:g} cm)",
        ),
        (
            "surface",
            f"{profiles.get('surface_ref')} -> {surface.get('name')} "
            f"(mu_body {surface.get('mu_body')}, mu_tail {surface.get('mu_tail')})",
        ),
        ("--set", " ".join(profiles.get("overrides", [])) or "none"),
        ("result", verdict),
        ("solver", str(solver)),
        ("options", _compact(options)),
        ("tailright", f"{meta.get('tailright_version')} (git {meta.get('git_commit') or 'unknown'})"),
        ("libraries", libs),
        ("written", str(meta.get("written_at"))),
    ):
        summary.add_row(key, value)
    out_console.print(summary)


def _compact(data: dict[str, Any]) -> str:
    return ", ".join(f"{k}={v}" for k, v in data.items())


def _ran_with(run: dict[str, Any]) -> str:
    """``--jobs`` as asked and the workers it gave (tables made before ``workers`` was recorded: jobs only)."""
    if "workers" not in run:  # then an unset --jobs meant all cores
        return f"jobs {run.get('jobs') or 'all'}"
    jobs = "auto" if run.get("jobs") is None else run.get("jobs")
    from tailright.cli.common import describe_workers

    if run.get("dask_workers"):  # the Dask workers that computed this run's chunks
        return f"{counted(len(run['dask_workers']), 'Dask worker')} (--jobs {jobs})"
    return f"{describe_workers(run['workers'])} (--jobs {jobs})"


def check(
    fresh: Annotated[Path, typer.Argument(metavar="FRESH", help="Fresh table, or a folder of them.")],
    reference: Annotated[Path, typer.Argument(metavar="REFERENCE", help="Reference table, or a folder of them.")],
    tol: Annotated[
        list[str] | None,
        typer.Option("--tol", metavar="COLUMN=ABS[:REL]", help="Tolerance for one column (repeatable)."),
    ] = None,
    max_rows: Annotated[int, typer.Option("--max-rows", metavar="N", help="Differences to print per table.")] = 20,
    as_json: JsonOpt = False,
) -> None:
    """Compare fresh tables with reference tables (per-column tolerances); exit 1 on a difference."""
    from rich.table import Table

    from tailright.cli.common import err_console, print_json
    from tailright.errors import TailrightInputError
    from tailright.sweep.tables import compare_tables, parse_tolerance, table_pairs

    tolerances = dict(parse_tolerance(t) for t in tol or [])
    for name, path in (("FRESH", fresh), ("REFERENCE", reference)):
        if not path.exists():
            raise TailrightInputError("no such file or folder", source=f"{name} {path}")
    results = []
    for new, ref in table_pairs(fresh, reference):
        if not new.exists():
            raise TailrightInputError(f"no fresh table to compare with {ref}", source=str(new))
        results.append(compare_tables(new, ref, tolerances))
    failed = [r for r in results if not r.ok]
    if as_json:
        print_json(
            [
                {
                    "fresh": r.fresh,
                    "reference": r.reference,
                    "rows": r.rows,
                    "ok": r.ok,
                    "problems": r.problems,
                    "notes": r.notes,
                    "missing_rows": r.missing_rows,
                    "extra_rows": r.extra_rows,
                    "differences": [d.__dict__ for d in r.differences],
                }
                for r in results
            ]
        )
    else:
        for r in results:
            if r.ok:
                out_console.print(f"[green]same[/]  {r.fresh} ({counted(r.rows, 'row')}) matches {r.reference}")
                continue
            cells = len(r.differences) - r.missing_rows - r.extra_rows
            counts = [f"{counted(cells, 'differing cell')}"] if cells else []
            if r.missing_rows:
                counts.append(f"{counted(r.missing_rows, 'row')} only in the reference")
            if r.extra_rows:
                counts.append(f"{counted(r.extra_rows, 'row')} only in the fresh table")
            what = ([", ".join(counts)] if counts else []) + r.problems
            out_console.print(f"[red]differs[/] {r.fresh} vs {r.reference}: {'; '.join(what)}")
            for note in r.notes:
                out_console.print(f"  [yellow]note[/]: {note}")
            if r.differences:
                table = Table()
                for name in ("point_id", "inputs", "column", "fresh", "reference"):
                    table.add_column(name)
                for d in r.differences[:max_rows]:
                    inputs = ", ".join(f"{k}={v}" for k, v in d.inputs.items())
                    if d.column == "(row)":
                        fresh_text = "[dim]no such point[/]" if d.fresh is None else "present"
                        reference_text = "[dim]no such point[/]" if d.reference is None else "present"
                    else:
                        fresh_text, reference_text = repr(d.fresh), repr(d.reference)
                    table.add_row(d.point_id, inputs, d.column, fresh_text, reference_text)
                out_console.print(table)
                if len(r.differences) > max_rows:
                    out_console.print(f"... and {len(r.differences) - max_rows} more")
    if failed:
        differ = "table differs" if len(failed) == 1 else "tables differ"
        err_console.print(f"[red]{len(failed)} of {len(results)} {differ}[/]")
        raise typer.Exit(1)
