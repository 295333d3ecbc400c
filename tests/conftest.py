"""Shared fixtures: the paper's robot built directly from Table I (SI units)."""

from __future__ import annotations

import builtins
import os
import subprocess
from pathlib import Path

import pytest
from hypothesis import settings

from tailright.profiles.schema import Body, Motor, Robot, Shell, Surface, Tail

ROOT = Path(__file__).resolve().parent.parent

# No per-example deadline: a property test asserts a property, not a speed (speed lives in `make bench`);
# on a loaded machine hypothesis's default 200 ms deadline failed examples that were right.
# Derandomized: every property test draws the same examples on every run, in any order, in any xdist worker
# (a test passes anywhere or fails everywhere). To explore new examples: HYPOTHESIS_PROFILE=explore.
settings.register_profile("tailright", deadline=None, derandomize=True)
settings.register_profile("explore", deadline=None, derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "tailright"))


def _no_local_constants() -> None:
    """Keep hypothesis's examples a function of the test alone.

    Hypothesis (>= 6.131) also draws "local constants": literals it scans from every module of this project
    imported so far (``hypothesis.internal.conjecture.providers._get_local_constants``). That set grows with
    whatever earlier tests imported, so even a derandomized test drew different examples by test order and
    by how pytest-xdist split the suite. Its internal hook is replaced by an empty set (the documented
    strategies and their own constants are unchanged); under the ``explore`` profile it stays."""
    if os.environ.get("HYPOTHESIS_PROFILE") == "explore":
        return
    from hypothesis.internal.conjecture import providers

    if hasattr(providers, "_get_local_constants") and hasattr(providers, "Constants"):
        empty = providers.Constants()
        providers._get_local_constants = lambda: empty


_no_local_constants()


def table_i_robot() -> Robot:
    """VelociRoACH with shell and tail, Table I of Casarez & Fearing, in SI."""
    return Robot(
        name="velociroach",
        body=Body(mass=76.7e-3, inertia=583e-7, width=7.5e-2, height=4.5e-2),
        shell=Shell(major_radius=5.5e-2, minor_radius=3.5e-2, offset=0.0, name="table-i"),
        tail=Tail(mass=0.8e-3, inertia=135e-7, length=9e-2, com_distance=1.5e-2, name="table-i"),
        motor=Motor(name="pololu-30:1", stall_torque=29.5e-3, no_load_speed=77.0, voltage=3.7, gear_ratio=30.0),
        source="Casarez & Fearing, Table I",
    )


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """The tests marked ``slow`` first, each group in its usual order: on several pytest-xdist workers
    (``make test``) the long end-to-end runs start early, so that no worker is left running one alone
    at the end while the others wait."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


@pytest.fixture(scope="session")
def paper_robot() -> Robot:
    """The Table I robot (m_b 76.7 g, J_b 583 g cm^2, l_t 9 cm, tau_s 29.5 mN m, ...); frozen, so shared."""
    return table_i_robot()


@pytest.fixture
def wood() -> Surface:
    """Wood, Table II: mu_b 0.4, mu_t 0.5."""
    return Surface(name="wood", mu_body=0.4, mu_tail=0.5, source="Casarez & Fearing, Table II")


@pytest.fixture
def no_matplotlib(monkeypatch: pytest.MonkeyPatch) -> None:
    """Make ``import matplotlib`` (and its submodules) raise ImportError, as without the ``plot`` extra."""
    real_import = builtins.__import__

    def fake_import(name: str, *args, **kwargs):
        if name == "matplotlib" or name.startswith("matplotlib."):
            raise ImportError(f"No module named {name!r}")
        return real_import(name, *args, **kwargs)

    monkeypatch.setattr(builtins, "__import__", fake_import)


@pytest.fixture(scope="session")
def committed_report(tmp_path_factory: pytest.TempPathFactory) -> tuple[subprocess.CompletedProcess[str], Path]:
    """``tailright reproduce --out REPORT --tables sweeps --json``, run once per test process (in it:
    ``tests.cli.helpers.run_cli``): the reproduction report of the committed tables, with its figures, and
    the command's JSON summary. Its Monte-Carlo section alone is 700 simulations (some 10 s); the tests of
    the committed report, of the command and of its JSON keys read this one run and change nothing in it."""
    from tests.cli.helpers import run_cli

    out = tmp_path_factory.mktemp("committed-report") / "report"
    result = run_cli("reproduce", "--out", str(out), "--tables", str(ROOT / "sweeps"), "--json")
    assert result.returncode == 0, result.stderr
    return result, out
