"""Whether numba's on-disk cache holds an up-to-date compiled solver (without importing numba).

numba (``@njit(cache=True)``) stores, for each function, an index file
``<module>.<function>-<line>.py<XY><abiflags>.nbi`` and one data file per compiled signature
(``...<n>.nbc``) in the cache folder of the module's source file. The index starts with the
numba version (a plain pickle), then ``(source_stamp, overloads)``: the stamp is the SHA-256 of
the source file in numba >= 0.61 (``(st_mtime, st_size)`` before), and ``overloads`` maps each
signature to its data file. numba ignores an index of another numba version or source stamp
and recompiles (``numba/core/caching.py``: ``IndexDataCacheFile._load_index``). The folder is,
in numba's order: ``$NUMBA_CACHE_DIR/<parent>_<sha1 of the folder>``, else ``__pycache__`` beside
the source when writable, else the user cache folder (``~/.cache/numba/<parent>_<sha1>``).

:func:`fast_solver_cache_is_warm` repeats those checks, so the CLI can say "compiling ..."
exactly when numba will compile, whatever the machine's load. A named function's index is found
by name, at any line: only an index stamped for the current source counts, and that one is at the
function's current line, so the source is not parsed (30 ms of every command's start). It reads the index with a
pickle loader that builds no numba objects (numba's import costs ~0.3 s and the CLI's parent
process of a sweep never needs it). A cache built on another CPU model (the signature keys also
record the target CPU) is not detected: numba would recompile without a notice.
"""

from __future__ import annotations

import ast
import hashlib
import os
import pickle
import sys
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

FAST_SOLVER_MODULE = Path(__file__).resolve().parent / "physics" / "hybrid" / "supervisor.py"
"""Source file of the compiled terrestrial solver."""

FAST_SOLVER_ENTRY_POINTS: tuple[str, ...] = ("simulate_core",)
"""The compiled function ``simulate``/``motor-size``/``compare`` call from Python (its cached code
includes its callees)."""

SWEEP_ENTRY_POINTS: tuple[str, ...] = ("simulate_batch_with_events",)
"""The compiled batch a sweep's workers call (compiled separately from :data:`FAST_SOLVER_ENTRY_POINTS`)."""


def fast_solver_cache_is_warm(
    module: str | Path = FAST_SOLVER_MODULE, functions: Sequence[str] | None = FAST_SOLVER_ENTRY_POINTS
) -> bool:
    """Whether numba will load every one of ``functions`` of ``module`` from its disk cache.

    ``module`` is the path of the Python source file; ``functions`` are names of top-level
    ``cache=True`` functions in it (``None``: all of them). False when the module or a function
    is missing, an index is absent, written by another numba version, stamped for another
    version of the source, lists no compiled signature, or points at a data file that is gone.
    """
    source = Path(module)
    try:
        text = source.read_bytes()
    except OSError:
        return False
    version = _numba_version()
    if version is None:
        return False
    stamps = _accepted_stamps(source, text)
    folders = cache_folders(source)
    if functions is not None:  # an index stamped for this very source is the one at the function's line
        names = list(functions)
        return bool(names) and all(
            any(
                _index_is_fresh(index, version, stamps)
                for folder in folders
                for index in folder.glob(index_name(source, name, "*"))
            )
            for name in names
        )
    lines = cached_functions(text.decode("utf-8", errors="replace"))
    return bool(lines) and all(
        any(_index_is_fresh(folder / index_name(source, name, line), version, stamps) for folder in folders)
        for name, line in lines.items()
    )


def cached_functions(source_text: str) -> dict[str, int]:
    """``{name: line}`` of the top-level functions decorated ``...(cache=True)`` in a module's source.

    The line is the first decorator's, as in ``code.co_firstlineno`` (the number in numba's file names).
    """
    found: dict[str, int] = {}
    try:
        tree = ast.parse(source_text)
    except SyntaxError:
        return found
    for node in tree.body:
        if not isinstance(node, ast.FunctionDef) or not node.decorator_list:
            continue
        for decorator in node.decorator_list:
            if isinstance(decorator, ast.Call) and any(
                kw.arg == "cache" and isinstance(kw.value, ast.Constant) and kw.value.value is True
                for kw in decorator.keywords
            ):
                found[node.name] = node.decorator_list[0].lineno
                break
    return found


def index_name(source: Path, function: str, line: int | str) -> str:
    """numba's index file name of ``function`` (defined at ``line`` of ``source``; ``"*"``: a glob pattern
    for any line) for this Python."""
    abiflags = getattr(sys, "abiflags", "")
    return f"{source.stem}.{function}-{line}.py{sys.version_info[0]}{sys.version_info[1]}{abiflags}.nbi"


def cache_folders(source: Path) -> list[Path]:
    """Where numba keeps (or would keep) the cache of functions defined in ``source``, in its order.

    ``$NUMBA_CACHE_DIR`` wins when set; otherwise the ``__pycache__`` beside the source is used when
    it can be written, else the user-wide folder. Both of the latter are returned when the first is
    not writable, since a cache written elsewhere by another user may still be read.
    """
    folder = source.resolve().parent
    subpath = f"{folder.name}_{hashlib.sha1(str(folder).encode()).hexdigest()}"
    configured = os.environ.get("NUMBA_CACHE_DIR")
    if configured:
        return [Path(configured) / subpath]
    in_tree = folder / "__pycache__"
    writable = os.access(in_tree if in_tree.exists() else folder, os.W_OK)
    user_wide = _user_cache_dir() / "numba" / subpath
    return [in_tree] if writable else [in_tree, user_wide]


def _user_cache_dir() -> Path:
    if sys.platform == "darwin":
        return Path.home() / "Library" / "Caches"
    if sys.platform == "win32":
        return Path(os.environ.get("LOCALAPPDATA", Path.home() / "AppData" / "Local"))
    return Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")


def _numba_version() -> str | None:
    from importlib import metadata

    try:
        return metadata.version("numba")
    except metadata.PackageNotFoundError:
        return None


def _accepted_stamps(source: Path, text: bytes) -> list[Any]:
    """The source stamps numba would accept: the content hash (numba >= 0.61) or ``(mtime, size)``."""
    stat = source.stat()
    return [hashlib.sha256(text).digest(), (stat.st_mtime, stat.st_size)]


def _index_is_fresh(index: Path, version: str, stamps: Iterable[Any]) -> bool:
    try:
        with index.open("rb") as handle:
            if pickle.load(handle) != version:
                return False
            stamp, overloads = _InertUnpickler(handle).load()
    except (OSError, EOFError, pickle.UnpicklingError, ValueError, TypeError, AttributeError, IndexError):
        return False
    if not any(stamp == accepted for accepted in stamps) or not isinstance(overloads, dict) or not overloads:
        return False
    return all(isinstance(name, str) and (index.parent / name).is_file() for name in overloads.values())


class _Inert:
    """Stands for any object of the pickle (numba types in the signature keys): accepts and keeps nothing."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        pass

    def __setstate__(self, state: Any) -> None:
        pass

    def __call__(self, *args: Any, **kwargs: Any) -> _Inert:
        return _Inert()


class _InertUnpickler(pickle.Unpickler):
    """Reads ``(stamp, overloads)`` of a numba index without importing the classes it names."""

    def find_class(self, module: str, name: str) -> Any:
        return _Inert


__all__ = [
    "FAST_SOLVER_ENTRY_POINTS",
    "FAST_SOLVER_MODULE",
    "SWEEP_ENTRY_POINTS",
    "cache_folders",
    "cached_functions",
    "fast_solver_cache_is_warm",
    "index_name",
]
