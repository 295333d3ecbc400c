"""matplotlib on demand and the figure files: a new figure, the column check every figure makes, :func:`save_figure`.

matplotlib is an optional dependency (the ``plot`` extra), imported only here and only when a function
runs, always with the non-interactive Agg backend. Without it :func:`require_matplotlib` (which every
figure function calls) raises a :class:`~tailright.errors.TailrightInputError` that says how to install it.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from tailright.errors import TailrightInputError

if TYPE_CHECKING:
    from matplotlib.typing import RcKeyType

INSTALL_HINT = "plotting needs matplotlib: pip install 'tailright[plot]'"
FIGURE_SUFFIXES: tuple[str, ...] = (".png", ".svg")
DEFAULT_SIZE: tuple[float, float] = (8.0, 5.0)
"""Default figure size in inches; at :data:`DEFAULT_DPI` a PNG is 800 x 500 pixels."""
DEFAULT_DPI = 100


def require_matplotlib() -> Any:
    """Import matplotlib with the Agg backend, or raise the one-line install hint."""
    try:
        import matplotlib

        matplotlib.use("Agg", force=True)
        import matplotlib.pyplot  # registers the backend
    except ImportError:
        raise TailrightInputError(INSTALL_HINT) from None
    return matplotlib


def save_figure(figure: Any, path: str | Path, *, dpi: int = DEFAULT_DPI) -> Path:
    """Write ``figure`` to ``path`` (``.png`` or ``.svg``), creating the folder; deterministic bytes."""
    target = Path(path)
    suffix = target.suffix.lower()
    if suffix not in FIGURE_SUFFIXES:
        raise TailrightInputError(f"expected a .png or .svg file name, got {str(target)!r}", source="--out")
    target.parent.mkdir(parents=True, exist_ok=True)
    # No software version or date in the file: the same data give the same bytes.
    metadata: dict[str, Any] = {"Software": None} if suffix == ".png" else {"Date": None, "Creator": None}
    extra: dict[RcKeyType, Any] = {"svg.hashsalt": "tailright"} if suffix == ".svg" else {}
    import matplotlib

    with matplotlib.rc_context(extra):
        figure.savefig(target, dpi=dpi, metadata=metadata)
    import matplotlib.pyplot as plt

    plt.close(figure)
    return target


def _new_figure(size: tuple[float, float] | None, nrows: int = 1, **kwargs: Any) -> tuple[Any, Any]:
    require_matplotlib()
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(nrows, 1, figsize=size or DEFAULT_SIZE, layout="constrained", **kwargs)
    return figure, axes


def _require_columns(table: Any, columns: Sequence[str], what: str) -> None:
    missing = [c for c in columns if c not in table.columns]
    if missing:
        raise TailrightInputError(
            f"{what} needs the column(s) {', '.join(missing)}; the table has {', '.join(map(str, table.columns))}",
            source="table",
        )


def _ok_rows(table: Any) -> Any:
    return table[table["status"] == "ok"] if "status" in table.columns else table
