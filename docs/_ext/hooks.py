"""MkDocs hooks: put the committed reproduction report (``report/``) and the root ``CHANGELOG.md`` into the
site as they stand.

``report/README.md`` and its PNGs are written by ``tailright reproduce`` (``make tables``) and
checked by ``tests/reproduction/``; copying them into ``docs/`` would leave a second copy to go
stale. Instead the build adds them as generated files: the report becomes the page
``report/index.md`` (its figure links are relative, so the PNGs go beside it as ``report/*.png``).
The changelog page ``changelog.md`` is the root ``CHANGELOG.md`` (its links into ``docs/`` made relative to
the site). Listed in ``mkdocs.yml`` under ``hooks``.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from mkdocs.structure.files import File, Files

ROOT = Path(__file__).resolve().parents[2]
REPORT = ROOT / "report"


def on_files(files: Files, *, config: Any) -> Files:
    """Add ``report/README.md`` as ``report/index.md``, every ``report/*.png`` beside it, and ``CHANGELOG.md``
    as ``changelog.md``."""
    readme = REPORT / "README.md"
    files.append(File.generated(config, "report/index.md", content=readme.read_text(encoding="utf-8")))
    for image in sorted(REPORT.glob("*.png")):
        files.append(File.generated(config, f"report/{image.name}", abs_src_path=str(image)))
    changelog = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8").replace("](docs/", "](")
    files.append(File.generated(config, "changelog.md", content=changelog))
    return files
