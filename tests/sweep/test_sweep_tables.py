"""Sweep tables: a chunk's columns scattered and read back as rows; a sweep's start-up imports."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np


def test_columns_read_back_as_the_rows_a_table_holds() -> None:
    from tailright.io import columns_to_rows
    from tailright.sweep.tables import scatter

    columns = {"x": np.array([1.5, np.nan]), "n": np.ma.array([3, 4], mask=[False, True]), "s": ["a", None]}
    assert columns_to_rows(columns) == [{"x": 1.5, "n": 3, "s": "a"}, {"x": None, "n": None, "s": None}]
    spread = scatter([([0, 2], {"x": np.array([1.0, 2.0]), "s": ["a", "b"]}), ([1], {"s": ["c"]})], 3)
    assert columns_to_rows(spread) == [{"x": 1.0, "s": "a"}, {"x": None, "s": "c"}, {"x": 2.0, "s": "b"}]


def test_a_terrestrial_sweep_imports_neither_pandas_nor_pint(tmp_path: Path) -> None:
    """Start-up budget (issue 11): pandas (0.2 s) and pint (0.2 s) stay out of a sweep's process."""
    spec = tmp_path / "s.yaml"
    spec.write_text("model: terrestrial\naxes:\n  tail.length: [7 cm, 9 cm]\n  surface.mu_body: [0.3, 0.5]\n")
    code = (
        "import sys\n"
        "from pathlib import Path\n"
        "from tailright.sweep.run import run_sweep\n"
        "from tailright.sweep.spec import load_spec\n"
        f"run_sweep(load_spec({str(spec)!r}), Path({str(tmp_path / 't.parquet')!r}), jobs=1)\n"
        "print(sorted(m for m in ('pandas', 'pint') if m in sys.modules))\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]", out.stdout
