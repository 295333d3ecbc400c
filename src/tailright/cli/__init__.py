"""The ``tailright`` command line (typer + rich).

The CLI is thin: parse arguments, call one library function, render the result.

Adding a command
----------------
1. Create ``src/tailright/cli/<name>.py`` with a function ``register(app: typer.Typer) -> None``
   that adds the command(s) to ``app`` (``@app.command(...)``, or ``app.add_typer(...)``
   for a group such as ``tailright profiles``).
2. Add ``"<name>"`` to :data:`COMMAND_MODULES` below. That is all.

Use the shared options and helpers of :mod:`tailright.cli.common` (``--robot``,
``--surface``, ``--set``, ``--profiles``, ``--json``, :func:`~tailright.cli.common.resolve_inputs`,
:func:`~tailright.cli.common.print_json`). Give every command an example in its
``epilog``. Keep heavy imports (numpy, scipy, pandas, pint, the physics) *inside*
the command functions so that ``tailright --help`` stays fast (< 0.5 s).

Errors: raise :class:`tailright.errors.TailrightInputError` for anything the user got
wrong; :func:`main` prints it as one red line on stderr and exits with status 2,
without a traceback.
"""

from __future__ import annotations

import importlib
from collections.abc import Sequence
from typing import Annotated, Any

import typer

from tailright import __version__

COMMAND_MODULES: list[str] = [
    "profiles",
    "simulate",
    "sweep",
    "table",
    "quasi_static",
    "aerial",
    "compare",
    "motor_size",
    "optimize",
    "sensitivity",
    "calibrate",
    "export",
    "plot",
    "animate",
    "reproduce",
]
"""Command modules under ``tailright.cli``, registered in this order."""

app = typer.Typer(
    name="tailright",
    help="Size and evaluate a tail that lets a small legged robot flip itself back upright "
    "(Casarez & Fearing's terrestrial self-righting model).",
    epilog="Example: [bold]tailright profiles show velociroach[/bold]",
    no_args_is_help=True,
    add_completion=False,
    rich_markup_mode="rich",
    pretty_exceptions_show_locals=False,
)


def _show_version(value: bool) -> None:
    if value:
        typer.echo(f"tailright {__version__}")
        raise typer.Exit()


@app.callback()
def _root(
    version: Annotated[
        bool,
        typer.Option("--version", help="Print the tailright version and exit.", callback=_show_version, is_eager=True),
    ] = False,
) -> None:
    """Size and evaluate a ground-contact tail for self-righting legged robots."""


def _hide_flag_types() -> None:
    """Show no type placeholder beside an on/off flag (``--json``, ``--help``) in the rich help.

    typer >= 0.2x prints ``<bool>`` there, as if the flag took a value (``--json <bool>``); a flag
    takes none. Options with values keep their metavar or type.
    """
    try:
        from typer.core import TyperOption
    except ImportError:  # pragma: no cover - a typer without it prints no placeholder
        return
    original = getattr(TyperOption, "display_type_rich", None)
    if original is None or getattr(original, "_tailright_hides_flags", False):
        return

    def display_type_rich(self: Any, ctx: Any) -> str | None:
        if getattr(self, "is_flag", False) and self.metavar is None:
            return None
        return original(self, ctx)

    display_type_rich._tailright_hides_flags = True  # type: ignore[attr-defined]
    TyperOption.display_type_rich = display_type_rich  # type: ignore[method-assign]


_hide_flag_types()

for _name in COMMAND_MODULES:
    importlib.import_module(f"{__name__}.{_name}").register(app)


def main(args: Sequence[str] | None = None, *, prog_name: str | None = None) -> None:
    """Console-script entry point: run the app; bad input is one red line and exit status 2.

    That holds for the command line's own usage errors too (an unknown option, a value not
    among an option's choices, a missing argument): they are printed as one line with a
    pointer to ``--help`` instead of typer's boxed block, with click's exit status (2).

    ``args`` (default: ``sys.argv[1:]``) and ``prog_name`` (default: click's guess from how the
    process was started, ``tailright`` or ``python -m tailright``) let a program run a command in
    its own process, as the test suite does.
    """
    from tailright.errors import TailrightInputError

    try:
        status = app(args=args, prog_name=prog_name, standalone_mode=False)
    except TailrightInputError as exc:
        from tailright.cli.common import report_error

        report_error(str(exc))
        raise SystemExit(2) from None
    except KeyboardInterrupt:
        from tailright.cli.common import report_error

        report_error("interrupted")
        raise SystemExit(130) from None
    except Exception as exc:
        if not (hasattr(exc, "format_message") and hasattr(exc, "exit_code")):
            raise
        from tailright.cli.common import report_error

        if type(exc).__name__ == "Abort":
            report_error("aborted")
            raise SystemExit(130) from None
        message = " ".join(str(exc.format_message()).replace("Value error, ", "").split())
        if message:  # (no message: a bare group or command, whose help was printed instead)
            ctx = getattr(exc, "ctx", None)
            where = f" (see: {ctx.command_path} --help)" if ctx is not None else ""
            report_error(f"{message}{where}")
        raise SystemExit(exc.exit_code) from None
    if isinstance(status, int) and status != 0:
        raise SystemExit(status)


def exit_status(status: object) -> int:
    """The process's exit status for a ``SystemExit`` code, as Python sets it: ``None`` is 0, a number
    is itself, anything else (``SystemExit("message")``) is printed on stderr and is 1."""
    import sys

    if status is None:
        return 0
    if isinstance(status, int):
        return status
    print(status, file=sys.stderr)
    return 1


def entry() -> None:
    """The ``tailright`` console script and ``python -m tailright``: :func:`main`, then a quick, safe exit.

    Once the command has finished (or failed with an exit status), the process ends without the
    interpreter's native teardown:

    * ``gc.freeze()`` first moves every live object out of the cyclic collector's reach, so no final
      collection walks the large object graphs of numba and pandas (0.25 s of every command that ran
      the solver, about a fifth of a ``tailright simulate``);
    * then, in the order the interpreter's own finalization uses, non-daemon threads are joined and
      their exit hooks run (``threading._shutdown``: concurrent.futures and loky executors), the
      ``atexit`` handlers run (Dask, logging, temporary files), stdout and stderr are flushed, and
      ``os._exit`` ends the process with the command's status. Finalizing the interpreter
      would tear down pyarrow's native thread pools while a worker thread may still be alive, which
      now and then aborts a finished command with ``terminate called without an active exception``
      (SIGABRT, exit -6: apache/arrow#34314; seen here under load). Every file the command wrote is
      closed by then (the writers close them, and ``os._exit`` happens after the flush).

    An exception that is not an exit status (a bug: its traceback) takes the normal path. Kept out
    of :func:`main`, which tests call in-process.
    """
    import atexit
    import gc
    import os
    import sys
    import threading

    try:
        main()
        status: object = 0
    except SystemExit as exc:
        status = exc.code
    finally:
        gc.freeze()
    code = exit_status(status)
    try:
        shutdown_threads = getattr(threading, "_shutdown", None)
        if shutdown_threads is not None:
            shutdown_threads()
        atexit._run_exitfuncs()
    finally:
        for stream in (sys.stdout, sys.stderr):
            try:
                stream.flush()
            except Exception:  # a closed pipe (tailright ... | head): nothing left to say
                pass
        os._exit(code)


__all__ = ["COMMAND_MODULES", "app", "entry", "exit_status", "main"]
