"""The verdict audit's module (``benchmarks/verdicts.py``: the issue's random design family and its runner),
loaded by path for the physics tests that draw from it."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

ROOT = Path(__file__).resolve().parents[2]


def audit_module() -> ModuleType:
    """``benchmarks/verdicts.py`` as a module."""
    spec = importlib.util.spec_from_file_location("verdicts", ROOT / "benchmarks" / "verdicts.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module
