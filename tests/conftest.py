"""Shared fixtures: the paper's robot built directly from Table I (SI units)."""

from __future__ import annotations

import builtins

import pytest
from hypothesis import settings

from tailright.profiles.schema import Body, Motor, Robot, Shell, Surface, Tail

# No per-example deadline: a property test asserts a property, not a speed (speed lives in `make bench`);
# on a loaded machine hypothesis's default 200 ms deadline failed examples that were right.
settings.register_profile("tailright", deadline=None)
settings.load_profile("tailright")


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
