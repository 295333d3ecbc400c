"""Where profiles live and how their files are read: the search path and ``yaml.safe_load``-level YAML.

A *name* is looked up in ``--profiles`` folders, then ``TAILRIGHT_PROFILES``, then the shipped
``configs/`` (:func:`search_dirs`); a *path* (:func:`is_path_reference`) is read as given. Only plain
data is accepted: a tag that would construct a Python object is refused with the key it sits on, as
is a duplicate key (:func:`read_yaml`). The rest of :mod:`tailright.profiles.load` describes the layout.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from tailright.errors import ProfileError

KINDS: tuple[str, ...] = ("robot", "shell", "tail", "motor", "surface", "controller", "battery")
"""Profile kinds; each lives in the ``<kind>s/`` sub-folder of a profile folder."""

ENV_VAR = "TAILRIGHT_PROFILES"
"""Environment variable with extra profile folders, separated by ``os.pathsep``."""

PathLike = str | os.PathLike[str]


# ------------------------------------------------------------------------------------
# Where profiles live


def shipped_configs_dir() -> Path:
    """The folder of shipped profiles.

    An installed wheel carries them inside the package (``tailright/configs``,
    copied there by ``setup.py``'s ``build_py``); a source checkout or an editable
    install uses the repository's top-level ``configs/``.
    """
    package_dir = Path(__file__).resolve().parent.parent
    installed = package_dir / "configs"
    if installed.is_dir():
        return installed
    return package_dir.parent.parent / "configs"


def search_dirs(profiles_dirs: Iterable[PathLike] | None = None) -> list[tuple[Path, str]]:
    """Profile folders in search order, each with its origin (``"user"`` or ``"shipped"``).

    ``profiles_dirs`` (``--profiles``) come first, then ``TAILRIGHT_PROFILES``,
    then the shipped folder. A user folder that does not exist is an error.
    """
    dirs: list[tuple[Path, str]] = []
    for raw in profiles_dirs or ():
        path = Path(raw).expanduser()
        if not path.is_dir():
            raise ProfileError(f"profile folder {str(raw)!r} does not exist", source="--profiles")
        dirs.append((path, "user"))
    for raw in os.environ.get(ENV_VAR, "").split(os.pathsep):
        if not raw.strip():
            continue
        path = Path(raw.strip()).expanduser()
        if not path.is_dir():
            raise ProfileError(f"profile folder {raw!r} does not exist", source=ENV_VAR)
        dirs.append((path, "user"))
    dirs.append((shipped_configs_dir(), "shipped"))
    return dirs


def is_path_reference(name_or_path: PathLike) -> bool:
    """True when ``name_or_path`` names a file rather than a profile."""
    text = os.fspath(name_or_path)
    return "/" in text or os.sep in text or text.endswith((".yaml", ".yml"))


def folder_of(kind: str) -> str:
    """The sub-folder of a profile folder that holds profiles of ``kind`` (``batteries`` for batteries)."""
    return "batteries" if kind == "battery" else f"{kind}s"


KIND_BY_FOLDER = {folder_of(k): k for k in KINDS}


# ------------------------------------------------------------------------------------
# YAML reading


def display_path(path: Path) -> str:
    """A short, readable form of ``path`` for error messages (relative to the cwd when inside it)."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def read_yaml(path: Path, key_prefix: str = "") -> dict[str, Any]:
    """Read a profile file with ``yaml.safe_load`` semantics; the top level must be a mapping.

    ``key_prefix`` (``tail``) names keys in errors as parameter paths (``tail.mass``); it is
    not applied to collection files (``motors:``, ``surfaces:``).
    """
    import yaml

    source = display_path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ProfileError("no such file", source=source) from None
    except (OSError, UnicodeDecodeError) as exc:
        raise ProfileError(f"cannot read the file: {exc}", source=source) from None
    try:
        root = compose_yaml(text)
    except yaml.MarkedYAMLError as exc:
        raise ProfileError(_yaml_error_text(exc), source=source) from None
    except yaml.YAMLError as exc:
        raise ProfileError(f"malformed YAML: {exc}", source=source) from None
    if root is None:
        raise ProfileError("the file is empty", source=source)
    if isinstance(root, yaml.MappingNode) and any(k.value in ("motors", "surfaces") for k, _ in root.value):
        key_prefix = ""
    _check_nodes(root, key_prefix, source)
    try:
        data = yaml.SafeLoader("").construct_document(root)  # what yaml.safe_load builds from the same nodes
    except yaml.YAMLError as exc:
        raise ProfileError(f"malformed YAML: {exc}", source=source) from None
    if not isinstance(data, dict):
        raise ProfileError(f"expected a mapping of keys at the top level, got {type(data).__name__}", source=source)
    return data


def compose_yaml(text: str) -> Any:
    """The YAML node tree of ``text``, as ``yaml.compose(text, Loader=yaml.SafeLoader)`` makes it.

    Parsed by libyaml when PyYAML has it (``yaml.CSafeLoader``: the same resolver, so the same nodes,
    ten times faster: a sweep reads a dozen profile files); a text libyaml refuses is parsed again by
    the pure-Python parser, whose error messages the tools report.
    """
    import yaml

    fast = getattr(yaml, "CSafeLoader", None)
    if fast is not None:
        try:
            return yaml.compose(text, Loader=fast)
        except yaml.YAMLError:
            pass
    return yaml.compose(text, Loader=yaml.SafeLoader)


def _yaml_error_text(exc: Any) -> str:
    mark = exc.problem_mark or exc.context_mark
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    problem = exc.problem or exc.context or "syntax error"
    return f"malformed YAML{where}: {problem}"


_SAFE_TAG_PREFIX = "tag:yaml.org,2002:"
_SAFE_TAGS = {
    _SAFE_TAG_PREFIX + t
    for t in (
        "str",
        "int",
        "float",
        "bool",
        "null",
        "map",
        "seq",
        "timestamp",
        "binary",
        "omap",
        "pairs",
        "set",
        "merge",
    )
}


def _check_nodes(node: Any, key: str, source: str) -> None:
    """Refuse object-constructing tags and duplicate keys, naming the key they sit on."""
    import yaml

    if node.tag not in _SAFE_TAGS:
        tag = node.tag.replace(_SAFE_TAG_PREFIX, "!!")
        raise ProfileError(
            f"YAML tag {tag!r} (line {node.start_mark.line + 1}) is refused: profiles are plain data, "
            "tags that construct objects are not allowed",
            source=source,
            key=key or None,
        )
    if isinstance(node, yaml.MappingNode):
        seen: set[str] = set()
        for key_node, value_node in node.value:
            name = str(key_node.value)
            child = f"{key}.{name}" if key else name
            if name in seen:
                raise ProfileError(f"duplicate key (line {key_node.start_mark.line + 1})", source=source, key=child)
            seen.add(name)
            _check_nodes(key_node, child, source)
            _check_nodes(value_node, child, source)
    elif isinstance(node, yaml.SequenceNode):
        for index, item in enumerate(node.value):
            _check_nodes(item, f"{key}[{index}]", source)
