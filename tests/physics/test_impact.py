"""The plastic impact law with Coulomb friction: closed-form cases, conservation laws, random-system invariants."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tailright.physics.impact import (
    IMPACT_OK,
    SEPARATE,
    SLIDE_NEG,
    SLIDE_POS,
    STICK,
    resolve_impact,
)

MASS = 0.0775


def _point_mass(vx: float, vy: float, mu: float):
    """A point mass (x, y) meeting the ground y = 0."""
    return resolve_impact(np.diag([MASS, MASS]), np.array([vx, vy]), [[0.0, 1.0]], [[1.0, 0.0]], mu)


def test_point_mass_inside_the_cone_sticks():
    result = _point_mass(0.3, -1.0, 0.5)
    assert result.states == (STICK,)
    np.testing.assert_allclose(result.velocity, [0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(result.impulses[0], [-MASS * 0.3, MASS * 1.0], rtol=1e-12)
    assert result.energy_loss == pytest.approx(0.5 * MASS * (0.3**2 + 1.0), rel=1e-12)


@pytest.mark.parametrize("vx", [0.8, -0.8])
def test_point_mass_outside_the_cone_slides_with_the_coulomb_impulse(vx: float):
    mu = 0.5
    result = _point_mass(vx, -1.0, mu)
    assert result.states == ((SLIDE_POS if vx > 0 else SLIDE_NEG),)
    # the normal impulse stops the normal velocity; friction removes mu * P_n / m of the slip
    np.testing.assert_allclose(result.velocity, [vx - math.copysign(mu * 1.0, vx), 0.0], atol=1e-12)
    assert result.impulses[0, 1] == pytest.approx(MASS, rel=1e-12)
    assert result.impulses[0, 0] == pytest.approx(-math.copysign(mu * MASS, vx), rel=1e-12)


def test_a_closed_contact_moving_away_separates_without_impulse():
    result = _point_mass(0.5, 0.2, 0.5)
    assert result.states == (SEPARATE,)
    np.testing.assert_allclose(result.velocity, [0.5, 0.2])
    assert result.energy_loss == pytest.approx(0.0, abs=1e-15)


def _rigid_body(mass: float, inertia: float):
    return np.diag([mass, mass, inertia])


def _point_rows(offset: tuple[float, float]) -> tuple[list[float], list[float]]:
    """Rows of a body point's velocity (v_x, v_y) for a free planar body with u = (x_dot, y_dot, omega)."""
    rx, ry = offset
    return [0.0, 1.0, rx], [1.0, 0.0, -ry]


def test_sticking_corner_impact_conserves_angular_momentum_about_the_contact_point():
    """An independent check: no external impulse has a moment about the contact point itself."""
    mass, inertia = MASS, 5.83e-5
    offset = (0.04, -0.02)  # contact point from the C.o.M., world frame
    velocity = np.array([0.05, -0.6, 2.0])
    normal, tangent = _point_rows(offset)
    result = resolve_impact(_rigid_body(mass, inertia), velocity, [normal], [tangent], 5.0)
    assert result.states == (STICK,)

    def momentum_about_contact(u: np.ndarray) -> float:
        # H_P = J w + (G - P) x m v_G, with G - P = -offset
        gx, gy = -offset[0], -offset[1]
        return inertia * u[2] + mass * (gx * u[1] - gy * u[0])

    assert momentum_about_contact(result.velocity) == pytest.approx(momentum_about_contact(velocity), rel=1e-10)
    np.testing.assert_allclose([np.dot(normal, result.velocity), np.dot(tangent, result.velocity)], [0, 0], atol=1e-12)


def test_two_legs_landing_at_once_share_the_impulse_symmetrically():
    """Simultaneous impact, redundant contacts (4 constraints on 3 freedoms): the body stops, loads split evenly."""
    mass, inertia = MASS, 5.83e-5
    rows = [_point_rows((-0.0375, -0.0225)), _point_rows((0.0375, -0.0225))]
    result = resolve_impact(
        _rigid_body(mass, inertia),
        np.array([0.0, -0.8, 0.0]),
        [r[0] for r in rows],
        [r[1] for r in rows],
        0.9,
    )
    assert result.status == IMPACT_OK
    np.testing.assert_allclose(result.velocity, [0.0, 0.0, 0.0], atol=1e-12)
    assert result.impulses[:, 1].sum() == pytest.approx(mass * 0.8, rel=1e-10)
    assert result.impulses[0, 1] == pytest.approx(result.impulses[1, 1], rel=1e-9)
    assert result.energy_loss == pytest.approx(0.5 * mass * 0.64, rel=1e-10)


def test_tail_lock_equalises_rates_and_conserves_angular_momentum():
    """The lock as a bilateral row: tail rate - body rate = 0 after the impact."""
    body_inertia, tail_inertia = 5.83e-5, 1.35e-5
    w_body, w_tail = 8.0, -30.0
    result = resolve_impact(
        np.diag([body_inertia, tail_inertia]),
        np.array([w_body, w_tail]),
        np.zeros((0, 2)),
        np.zeros((0, 2)),
        np.zeros(0),
        bilateral_rows=[[-1.0, 1.0]],
    )
    common = (body_inertia * w_body + tail_inertia * w_tail) / (body_inertia + tail_inertia)
    np.testing.assert_allclose(result.velocity, [common, common], rtol=1e-12)
    reduced = body_inertia * tail_inertia / (body_inertia + tail_inertia)
    assert result.energy_loss == pytest.approx(0.5 * reduced * (w_body - w_tail) ** 2, rel=1e-10)


@st.composite
def impact_systems(draw):
    n = draw(st.integers(2, 5))
    k = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, n))
    mass = a @ a.T + 0.1 * np.eye(n)
    normals = rng.normal(size=(k, n))
    tangents = rng.normal(size=(k, n))
    velocity = rng.normal(size=n)
    mu = rng.uniform(0.0, 1.5, size=k)
    bilateral = rng.normal(size=(1, n)) if (draw(st.booleans()) and n > k + 1) else np.zeros((0, n))
    return mass, velocity, normals, tangents, mu, bilateral


@settings(max_examples=300, deadline=None)
@given(impact_systems())
def test_random_impacts_are_consistent_and_never_gain_energy(system):
    mass, velocity, normals, tangents, mu, bilateral = system
    result = resolve_impact(mass, velocity, normals, tangents, mu, bilateral_rows=bilateral)
    # Anitescu-Potra: the velocity-level frictional impact problem always has a solution
    assert result.ok, "no consistent contact combination found"
    scale = max(1.0, float(np.max(np.abs(velocity))))
    kinetic = 0.5 * velocity @ mass @ velocity
    assert result.energy_loss >= -1e-9 * max(kinetic, 1e-12), "an impact created kinetic energy"
    u_plus = result.velocity
    # the velocity jump is M^-1 J^T P
    jump = normals.T @ result.impulses[:, 1] + tangents.T @ result.impulses[:, 0]
    if bilateral.shape[0]:
        jump = jump + bilateral.T @ result.bilateral_impulses
        np.testing.assert_allclose(bilateral @ u_plus, 0.0, atol=1e-7 * scale)
    np.testing.assert_allclose(mass @ (u_plus - velocity), jump, atol=1e-7 * scale * np.max(np.abs(mass)))
    for i, state in enumerate(result.states):
        p_t, p_n = result.impulses[i]
        v_n, v_t = normals[i] @ u_plus, tangents[i] @ u_plus
        tol_p = 1e-7 * (1.0 + abs(p_n) + abs(p_t))
        if state == SEPARATE:
            assert p_n == 0.0 and p_t == 0.0
            assert v_n >= -1e-7 * scale
            continue
        assert abs(v_n) <= 1e-7 * scale
        assert p_n >= -tol_p, "pulling normal impulse"
        assert abs(p_t) <= mu[i] * p_n + tol_p, "impulse outside the friction cone"
        if state == STICK:
            assert abs(v_t) <= 1e-7 * scale
        else:
            sign = 1.0 if state == SLIDE_POS else -1.0
            assert sign * v_t >= -1e-7 * scale, "friction does not oppose the post-impact slip"
            assert p_t == pytest.approx(-sign * mu[i] * p_n)
