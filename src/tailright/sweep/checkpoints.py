"""A sweep's checkpoints: the parts folder beside its table (``TABLE.parquet.parts/``), the folder's manifest
and chunk files, and what a run has written there (:class:`Checkpoints`).

Each finished chunk is written, atomically, as ``chunk-NNNNNN.parquet``; ``manifest.json`` holds the spec's
fingerprint, the chunk size and the point count, so that ``--resume`` reuses the chunks already there and
refuses parts made by a different sweep (:func:`open_checkpoints`).
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from tailright.errors import TailrightInputError
from tailright.io import Column
from tailright.sweep.spec import SweepSpec

ASSEMBLY_MEMORY = 32 * 2**20
"""Bytes of the chunk tables a run keeps in memory to assemble the output without reading their
parts back (a 10,000-point terrestrial grid takes about 5 MB); the others are read from their parts."""
MANIFEST = "manifest.json"
"""The parts folder's manifest: what sweep its chunks belong to."""


def parts_dir(out: Path) -> Path:
    """Where the checkpoints of ``out`` live: ``TABLE.parquet.parts/``."""
    return out.with_name(out.name + ".parts")


HOLD_ENV = "TAILRIGHT_HOLD_AFTER_CHECKPOINT"
"""A file's path: while that file exists, the sweep waits after each chunk it checkpoints (before the next).

A test hook, for the tests of an interrupted sweep: they create the file, start the sweep, signal it once the
first checkpoint is on disk -- the sweep cannot finish first, however fast or loaded the machine -- and remove
the file. Nothing else reads it; unset (the default) it costs one environment lookup per chunk."""


def hold_after_checkpoint() -> None:
    """Wait while the file named by :data:`HOLD_ENV` exists (a Ctrl-C still interrupts the wait)."""
    hold = os.environ.get(HOLD_ENV)
    while hold and os.path.exists(hold):
        time.sleep(0.01)


def part_path(parts: Path, chunk: int) -> Path:
    return parts / f"chunk-{chunk:06d}.parquet"


def saved_chunks(parts: Path, all_chunks: list[tuple[int, int, int]]) -> int:
    """The chunks checkpointed on disk, what ``--resume`` reuses (:meth:`Checkpoints.read`). Counted there, not
    from the run's own tally: a Ctrl-C between a chunk's atomic write and its tally had said one chunk fewer."""
    return sum(1 for c, _, _ in all_chunks if part_path(parts, c).exists())


def _write_json_atomically(data: dict[str, Any], path: Path) -> None:
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps(data, indent=2, sort_keys=True, default=str) + "\n", encoding="utf-8")
    os.replace(tmp, path)


def timestamp() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def open_checkpoints(spec: SweepSpec, parts: Path, fingerprint: str, size: int) -> dict[str, Any]:
    """Create the parts folder, or check that its checkpoints are this sweep's; its manifest, written."""
    manifest = {
        "spec_fingerprint": fingerprint,
        "chunk_size": size,
        "point_count": spec.count,
        "model": spec.model.name,
        "model_version": spec.model.version,
        "spec_file": spec.source,
        "started_at": timestamp(),
    }
    if parts.exists():
        old = json.loads((parts / MANIFEST).read_text()) if (parts / MANIFEST).exists() else {}
        for key in ("spec_fingerprint", "chunk_size", "point_count"):
            if old.get(key) != manifest[key]:
                raise TailrightInputError(
                    f"the checkpoints in {parts} belong to a different sweep ({key} {old.get(key)} != "
                    f"{manifest[key]}); pass --force to start over",
                    source="--resume",
                )
        manifest["started_at"] = old.get("started_at", manifest["started_at"])
        manifest["resumed_at"] = [*old.get("resumed_at", []), timestamp()]
    parts.mkdir(parents=True, exist_ok=True)
    _write_json_atomically(manifest, parts / MANIFEST)
    return manifest


@dataclass
class Checkpoints:
    """What the parts folder holds as a run goes: chunks done, points done and reused, error rows, the
    Dask workers that computed chunks, and the tables of parts kept in memory for the assembly."""

    done: set[int]
    reused: int
    completed: int
    errors: int
    computed_by: dict[str, dict[str, Any]] = field(default_factory=dict)
    kept: dict[Path, Any] = field(default_factory=dict)
    """The tables of parts written by this run, up to :data:`ASSEMBLY_MEMORY` bytes."""
    kept_bytes: int = 0

    @classmethod
    def read(cls, parts: Path, all_chunks: list[tuple[int, int, int]]) -> Checkpoints:
        """The chunks already checkpointed in ``parts`` (a resumed run), with their error rows."""
        done = {c for c, _, _ in all_chunks if part_path(parts, c).exists()}
        reused = sum(stop - start for c, start, stop in all_chunks if c in done)
        errors = sum(_errors_in(part_path(parts, c)) for c in sorted(done))
        return cls(done, reused, reused, errors)

    def add(self, part: Path, chunk: int, table: Any, columns: dict[str, Column], where: dict[str, Any] | None) -> None:
        """Count the chunk just written to ``part`` (its ``table``, computed on the Dask worker ``where``)."""
        if self.kept_bytes + table.nbytes <= ASSEMBLY_MEMORY:
            self.kept[part] = table
            self.kept_bytes += table.nbytes
        self.done.add(chunk)
        status = columns["status"]
        assert isinstance(status, list)  # run_chunk's status column: a list of names
        self.completed += len(status)
        self.errors += status.count("error")
        if where is not None:
            self.computed_by.setdefault(where["address"], {**where, "chunks": 0})["chunks"] += 1


def _errors_in(part: Path) -> int:
    """Error rows of a checkpointed chunk (read back when resuming)."""
    import pyarrow.parquet as pq

    return pq.ParquetFile(part).read(columns=["status"]).column("status").to_pylist().count("error")


__all__ = [
    "ASSEMBLY_MEMORY",
    "HOLD_ENV",
    "MANIFEST",
    "Checkpoints",
    "hold_after_checkpoint",
    "open_checkpoints",
    "part_path",
    "parts_dir",
    "saved_chunks",
    "timestamp",
]
