"""The package's public API: importable from ``tailright`` without loading the heavy libraries."""

from __future__ import annotations

import subprocess
import sys

import pytest

import tailright


def test_public_names_resolve() -> None:
    for name in tailright.__all__:
        assert getattr(tailright, name) is not None, name


def test_unknown_attribute_is_an_attribute_error() -> None:
    with pytest.raises(AttributeError, match="no attribute 'simulate'"):
        tailright.simulate  # noqa: B018


def test_import_stays_light_and_the_api_works() -> None:
    code = (
        "import sys, tailright\n"
        "heavy = [m for m in ('numpy', 'scipy', 'numba', 'pint', 'pandas') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
        "from tailright import load_robot, load_surface, simulate_righting\n"
        "r = simulate_righting(load_robot('velociroach'), load_surface('wood'))\n"
        "print(round(r.righting_time * 1e3, 1))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert abs(float(proc.stdout) - 235) <= 5, "Fig. 5: 235 ms (+/- 5)"
