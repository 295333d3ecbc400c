"""The index of named profiles: every profile in the search path, shadowed and unreadable ones marked."""

from __future__ import annotations

import dataclasses
import difflib
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

from tailright.errors import ProfileError
from tailright.profiles.files import KINDS, PathLike, display_path, folder_of, read_yaml, search_dirs

# ------------------------------------------------------------------------------------
# Index of named profiles


@dataclass(frozen=True)
class ProfileEntry:
    """One named profile found in a profile folder."""

    kind: str
    name: str
    path: Path
    origin: str
    """``"user"`` or ``"shipped"``."""
    source: str = ""
    """The citation the profile gives (paper table, datasheet)."""
    description: str = ""
    shadowed: bool = False
    """True when a profile of the same kind and name earlier in the search path hides this one."""
    error: str = ""
    """Why the file cannot be read (one line, naming the file and key); ``""`` for a readable profile.

    A broken file is listed under its file stem, and is an error only when that profile is
    the one asked for (:func:`find_profile`); lookups of other names skip it."""

    @property
    def broken(self) -> bool:
        """True when the file could not be read or indexed (see :attr:`error`)."""
        return bool(self.error)


def _entries_in_file(kind: str, path: Path, origin: str) -> list[ProfileEntry]:
    """The profiles a file holds, or one broken entry (named by the file stem) when it cannot be read."""
    try:
        return list(_read_entries(kind, path, origin))
    except ProfileError as exc:
        return [ProfileEntry(kind, path.stem, path, origin, error=str(exc))]


def _read_entries(kind: str, path: Path, origin: str) -> Iterator[ProfileEntry]:
    data = read_yaml(path)
    source = display_path(path)
    file_source = str(data.get("source", "") or "")
    if kind == "surface" and "surfaces" in data:
        surfaces = data["surfaces"]
        if not isinstance(surfaces, dict):
            raise ProfileError("expected a mapping of surface names", source=source, key="surfaces")
        for name, item in surfaces.items():
            item = item if isinstance(item, dict) else {}
            yield ProfileEntry(
                kind,
                str(name),
                path,
                origin,
                str(item.get("source") or file_source),
                str(item.get("description") or ""),
            )
    elif kind == "motor" and "motors" in data:
        motors = data["motors"]
        if not isinstance(motors, list):
            raise ProfileError("expected a list of motors", source=source, key="motors")
        for index, item in enumerate(motors):
            if not isinstance(item, dict) or not item.get("name"):
                raise ProfileError("every catalog motor needs a name", source=source, key=f"motors[{index}].name")
            yield ProfileEntry(
                kind,
                str(item["name"]),
                path,
                origin,
                str(item.get("source") or file_source),
                str(item.get("description") or data.get("description") or ""),
            )
    else:
        yield ProfileEntry(
            kind, str(data.get("name") or path.stem), path, origin, file_source, str(data.get("description", "") or "")
        )


def list_profiles(profiles_dirs: Iterable[PathLike] | None = None, kind: str | None = None) -> list[ProfileEntry]:
    """Every profile of every kind (or of ``kind``) in search order, user folders first.

    A profile hidden by an earlier one of the same kind and name is listed with
    ``shadowed=True``. A file that cannot be read is listed once, under its file stem, with
    its :attr:`~ProfileEntry.error`; it never stops the listing.
    """
    kinds = KINDS if kind is None else (kind,)
    entries: list[ProfileEntry] = []
    seen: set[tuple[str, str]] = set()
    for directory, origin in search_dirs(profiles_dirs):
        for k in kinds:
            folder = directory / folder_of(k)
            if not folder.is_dir():
                continue
            for path in sorted([*folder.glob("*.yaml"), *folder.glob("*.yml")]):
                for entry in _entries_in_file(k, path, origin):
                    shadowed = (k, entry.name) in seen
                    seen.add((k, entry.name))
                    entries.append(dataclasses.replace(entry, shadowed=shadowed))
    return entries


def find_profile(kind: str, name: str, profiles_dirs: Iterable[PathLike] | None = None) -> ProfileEntry:
    """The first profile of ``kind`` called ``name`` in the search path; an error lists the known ones.

    A file that cannot be read is an error only when it is the one asked for (its stem is
    ``name`` and nothing earlier in the search path is called so); otherwise it is left out
    of the lookup and of the suggestions.
    """
    entries = [e for e in list_profiles(profiles_dirs, kind) if not e.shadowed]
    for entry in entries:
        if entry.name == name:
            return entry  # a broken one raises its own error when it is loaded
    raise ProfileError(
        unknown_name_message(
            f"{kind} profile", name, [e.name for e in entries if not e.broken], entries, f"known {folder_of(kind)}"
        ),
        key=f"--{kind}" if kind in ("robot", "surface") else kind,
    )


def unknown_name_message(
    what: str, name: str, known: Sequence[str], entries: Sequence[ProfileEntry], known_label: str
) -> str:
    """``unknown tail profile 'x'; did you mean 'y'? known tails: ...``, naming unreadable files last."""
    close = difflib.get_close_matches(name, known, n=1)
    hint = f"did you mean {close[0]!r}? " if close else ""
    broken = [display_path(e.path) for e in entries if e.broken]
    unreadable = f" (unreadable, see tailright profiles list: {', '.join(broken)})" if broken else ""
    return f"unknown {what} {name!r}; {hint}{known_label}: {', '.join(known) or '(none)'}{unreadable}"
