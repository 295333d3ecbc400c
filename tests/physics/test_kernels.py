"""The compiled kernels against a Lagrangian derived independently with sympy.

T and V of body + tail are written in the generalised coordinates (x, y, theta_b, theta_t) from
the positions of the two C.o.M.s alone; the mass matrix, the gravity/centripetal/motor terms and
each contact point's Jacobian and Jacobian rate follow by symbolic differentiation. Random
states and parameters (slope and tail-pivot offset included) are compared with the kernels.
"""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
import sympy as sp

from tailright.physics import kernels
from tailright.physics.layout import PARAMETERS, Parameters

x, y, tb, tt, xd, yd, wb, wt = sp.symbols("x y theta_b theta_t xd yd wb wt", real=True)
mb, jb, mt, jt, lt, lg, rw, rh, hc, g, alpha, px, py, tau = sp.symbols(
    "m_b J_b m_t J_t l_t l_G r_w r_h h_c g alpha p_x p_y tau", real=True
)
Q = sp.Matrix([x, y, tb, tt])
QD = sp.Matrix([xd, yd, wb, wt])


def _rot(angle: sp.Expr, vx: sp.Expr, vy: sp.Expr) -> sp.Matrix:
    return sp.Matrix([sp.cos(angle) * vx - sp.sin(angle) * vy, sp.sin(angle) * vx + sp.cos(angle) * vy])


def _velocity(p: sp.Matrix) -> sp.Matrix:
    return p.jacobian(Q) * QD


BODY_COM = sp.Matrix([x, y])
PIVOT = BODY_COM + _rot(tb, px, py)
TAIL_COM = PIVOT + lg * sp.Matrix([sp.cos(tt), sp.sin(tt)])
TAIL_TIP = PIVOT + lt * sp.Matrix([sp.cos(tt), sp.sin(tt)])
GRAVITY = g * sp.Matrix([sp.sin(alpha), -sp.cos(alpha)])

T = (
    sp.Rational(1, 2) * mb * (_velocity(BODY_COM).T * _velocity(BODY_COM))[0]
    + sp.Rational(1, 2) * mt * (_velocity(TAIL_COM).T * _velocity(TAIL_COM))[0]
    + sp.Rational(1, 2) * jb * wb**2
    + sp.Rational(1, 2) * jt * wt**2
)
V = -(GRAVITY.T * (mb * BODY_COM + mt * TAIL_COM))[0]
MASS = sp.hessian(T, QD)
# Lagrange: M q_ddot = dT/dq - (dM/dt) q_dot - dV/dq + (0, 0, -tau, tau)
M_DOT_QD = sp.Matrix(
    [sum(sp.diff(MASS[i, j], Q[k]) * QD[k] * QD[j] for j in range(4) for k in range(4)) for i in range(4)]
)
FORCES = (
    sp.Matrix([sp.diff(T, q) for q in Q])
    - M_DOT_QD
    - sp.Matrix([sp.diff(V, q) for q in Q])
    + sp.Matrix([0, 0, -tau, tau])
)
ARGS = (x, y, tb, tt, xd, yd, wb, wt, mb, jb, mt, jt, lt, lg, rw, rh, hc, g, alpha, px, py, tau)


def _point_rows(p: sp.Matrix) -> tuple[sp.Matrix, sp.Matrix, sp.Matrix]:
    jac = p.jacobian(Q)
    bias = (jac * QD).jacobian(Q) * QD
    return p, jac, bias


lam_mass = sp.lambdify(ARGS, MASS, "numpy")
lam_forces = sp.lambdify(ARGS, FORCES, "numpy")
lam_energy = sp.lambdify(ARGS, T + V, "numpy")
lam_tip = sp.lambdify(ARGS, _point_rows(TAIL_TIP), "numpy")
a_leg, b_leg = sp.symbols("a b", real=True)
lam_leg = sp.lambdify((*ARGS, a_leg, b_leg), _point_rows(BODY_COM + _rot(tb, a_leg, b_leg)), "numpy")
SUPPORT = hc * sp.cos(tb) + sp.sqrt(rw**2 * sp.sin(tb) ** 2 + rh**2 * sp.cos(tb) ** 2)
lam_support = sp.lambdify(ARGS, (SUPPORT, sp.diff(SUPPORT, tb), sp.diff(SUPPORT, tb, 2)), "numpy")


def _random_case(rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray, tuple[float, ...], float]:
    values = {
        "body_mass": rng.uniform(0.04, 0.15),
        "body_inertia": rng.uniform(3e-5, 1.5e-4),
        "tail_mass": rng.uniform(2e-4, 3e-3),
        "tail_inertia": rng.uniform(1e-6, 2e-5),
        "tail_length": rng.uniform(0.05, 0.15),
        "tail_com_distance": rng.uniform(0.0, 0.08),
        "major_radius": rng.uniform(0.03, 0.08),
        "minor_radius": rng.uniform(0.01, 0.03),
        "shell_offset": rng.uniform(-0.005, 0.01),
        "stall_torque": rng.uniform(0.005, 0.06),
        "no_load_speed": rng.uniform(30, 150),
        "mu_body": rng.uniform(0.05, 1.2),
        "mu_tail": rng.uniform(0.05, 1.2),
        "gravity": 9.81,
        "slope": rng.uniform(-0.4, 0.4),
        "pivot_x": rng.uniform(-0.02, 0.02),
        "pivot_y": rng.uniform(-0.01, 0.01),
        "leg_span": rng.uniform(0.04, 0.1),
        "leg_height": rng.uniform(0.01, 0.03),
    }
    # the drive's fields at their defaults: eq. (19), no electrical model
    defaults = {f.name: f.default for f in dataclasses.fields(Parameters) if f.default is not dataclasses.MISSING}
    prm = np.array([values.get(name, defaults.get(name)) for name in PARAMETERS])
    z = np.zeros(kernels.N_STATE)
    z[:4] = rng.uniform(-0.05, 0.05), rng.uniform(0.0, 0.05), rng.uniform(-3, 3), rng.uniform(-3, 3)
    z[4:8] = rng.uniform(-5, 5, 4)
    torque = rng.uniform(-0.05, 0.05)
    symbolic = (
        *z[:8],
        *(values[k] for k in ("body_mass", "body_inertia", "tail_mass", "tail_inertia", "tail_length")),
        *(values[k] for k in ("tail_com_distance", "major_radius", "minor_radius", "shell_offset", "gravity")),
        values["slope"],
        values["pivot_x"],
        values["pivot_y"],
        torque,
    )
    return prm, z, symbolic, torque


CASES = [_random_case(np.random.default_rng(seed)) for seed in range(40)]


@pytest.mark.parametrize("case", CASES, ids=[f"seed{k}" for k in range(len(CASES))])
def test_mass_matrix_and_forces_match_the_lagrangian(case) -> None:
    prm, z, symbolic, torque = case
    a = np.zeros((4, 4))
    b = np.zeros(4)
    kernels.mass_matrix(prm, z, a)
    kernels.generalized_forces(prm, z, torque, b)
    np.testing.assert_allclose(a, np.array(lam_mass(*symbolic), dtype=float), rtol=1e-12, atol=1e-16)
    np.testing.assert_allclose(b, np.array(lam_forces(*symbolic), dtype=float).ravel(), rtol=1e-10, atol=1e-13)
    energy = float(lam_energy(*symbolic))
    assert kernels.mechanical_energy(prm, z) == pytest.approx(energy, rel=1e-12, abs=1e-15)


def _kinematics_row(pos: np.ndarray, jac: np.ndarray, bias: np.ndarray) -> np.ndarray:
    return np.array([pos[0], pos[1], *jac[0], *jac[1], bias[0], bias[1]], dtype=float)


@pytest.mark.parametrize("case", CASES[:20], ids=[f"seed{k}" for k in range(20)])
def test_contact_points_match_symbolic_jacobians(case) -> None:
    prm, z, symbolic, _ = case
    row = np.zeros(kernels.N_KINEMATICS)
    kernels.tail_point(prm, z, prm[kernels.P_TAIL_LENGTH], row)
    pos, jac, bias = (np.array(m, dtype=float) for m in lam_tip(*symbolic))
    np.testing.assert_allclose(row, _kinematics_row(pos.ravel(), jac, bias.ravel()), rtol=1e-12, atol=1e-14)
    leg = (-0.0375, 0.0225)  # a leg tip of Table I's robot
    kernels.body_point(prm, z, *leg, row)
    pos, jac, bias = (np.array(m, dtype=float) for m in lam_leg(*symbolic, *leg))
    np.testing.assert_allclose(row, _kinematics_row(pos.ravel(), jac, bias.ravel()), rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("case", CASES[:20], ids=[f"seed{k}" for k in range(20)])
def test_shell_support_matches_the_ellipse_and_its_edge(case) -> None:
    prm, z, symbolic, _ = case
    body_angle = float(np.clip(z[2], -1.5, 1.5))
    z = z.copy()
    z[2] = body_angle
    symbolic = (*symbolic[:2], body_angle, *symbolic[3:])
    # the support height is the depth of the shell's lowest point below the C.o.M. (brute force)
    phi = np.linspace(np.pi, 2 * np.pi, 200001)
    rw_, rh_, hc_ = prm[kernels.P_MAJOR_RADIUS], prm[kernels.P_MINOR_RADIUS], prm[kernels.P_SHELL_OFFSET]
    ex, ey = rw_ * np.cos(phi), -hc_ + rh_ * np.sin(phi)  # lower half-ellipse, body frame
    depth = -(np.sin(body_angle) * ex + np.cos(body_angle) * ey).min()
    h, dh, d2h = kernels.support(prm, body_angle, 0)
    assert h == pytest.approx(depth, abs=1e-9)
    np.testing.assert_allclose((h, dh, d2h), np.array(lam_support(*symbolic), dtype=float), rtol=1e-10, atol=1e-13)
    row = np.zeros(kernels.N_KINEMATICS)
    kernels.shell_point(prm, z, 0, row)
    expected = [z[0] - dh, z[1] - h, 1.0, 0.0, h, 0.0, 0.0, 1.0, -dh, 0.0, dh * z[6] ** 2, -d2h * z[6] ** 2]
    np.testing.assert_allclose(row, expected, rtol=1e-12, atol=1e-15)
    # past 90 deg the shell pivots on its edge: exactly the body point (-r_w, -h_c); past 180 deg on
    # the other edge, the body point (+r_w, -h_c)
    for region, edge_x in ((1, -rw_), (2, rw_)):
        edge_row = np.zeros(kernels.N_KINEMATICS)
        point_row = np.zeros(kernels.N_KINEMATICS)
        kernels.shell_point(prm, z, region, edge_row)
        kernels.body_point(prm, z, edge_x, -hc_, point_row)
        np.testing.assert_allclose(edge_row, point_row, rtol=1e-12, atol=1e-15)


@pytest.mark.parametrize("body_angle", np.linspace(-7.0, 7.0, 57))
def test_shell_region_gives_the_lowest_point_at_any_body_angle(body_angle: float) -> None:
    """A physical run can fall back below 0 or over-rotate past 270 deg: in the region chosen for any
    body angle, the support height is the depth of the half-ellipse shell's lowest point (brute force)."""
    prm = CASES[0][0].copy()
    rw_, rh_, hc_ = prm[kernels.P_MAJOR_RADIUS], prm[kernels.P_MINOR_RADIUS], prm[kernels.P_SHELL_OFFSET]
    phi = np.linspace(np.pi, 2 * np.pi, 200001)
    ex, ey = rw_ * np.cos(phi), -hc_ + rh_ * np.sin(phi)
    depth = -(np.sin(body_angle) * ex + np.cos(body_angle) * ey).min()
    for rate in (-1.0, 0.0, 1.0):
        region, lo, hi = kernels.region_of(body_angle, rate, True)
        assert lo <= body_angle + 1e-8 and body_angle - 1e-8 <= hi
        assert hi - lo <= np.pi + 2 * kernels.REGION_HYSTERESIS + 1e-12
        h, _, _ = kernels.support(prm, body_angle, region)
        assert h == pytest.approx(depth, abs=1e-9), (np.degrees(body_angle), region)


def test_shell_region_bounds_follow_the_body_rate_on_a_bound() -> None:
    assert kernels.region_of(np.pi / 2, 1.0, True)[0] == 1
    assert kernels.region_of(np.pi / 2, -1.0, True)[0] == 0
    assert kernels.region_of(np.pi, 1.0, True)[0] == 2
    assert kernels.region_of(np.pi, -1.0, True)[0] == 1
    assert kernels.region_of(1.5 * np.pi, 1.0, True)[0] == 0
    # the paper's and the ballistic flight: two regions, the edge unbounded above (they end at 180 deg)
    assert kernels.region_of(2.0, 1.0, False) == (1, np.pi / 2, np.inf)
    assert kernels.region_of(0.3, 1.0, False) == (0, -np.inf, np.pi / 2)


def test_mode_solution_satisfies_balance_laws_and_constraints() -> None:
    """For every mode at random states: M q_ddot = Q + sum J^T F, and J q_ddot + J_dot q_dot = 0 where active."""
    rng = np.random.default_rng(3)
    opt_states = (kernels.STICK, kernels.SLIDE_POS, kernels.SLIDE_NEG, kernels.OFF)
    checked = {"solved": 0, "locked": 0, "stick": 0, "slide": 0}  # what the loop actually checked
    for _ in range(30):
        prm, z, symbolic, _ = _random_case(rng)
        table = np.zeros((kernels.N_CONTACTS, kernels.N_CONTACT_ROW))
        kernels.contact_table(prm, True, table)
        kin = np.zeros((kernels.N_CONTACTS, kernels.N_KINEMATICS))
        kernels.contact_kinematics(prm, table, z, 0, kin)
        n = kernels.N_UNKNOWNS
        for states in itertools.product(opt_states, repeat=kernels.N_CONTACTS):
            if sum(2 if s == kernels.STICK else 0 if s == kernels.OFF else 1 for s in states) > 3:
                continue  # more constraints than the coordinates can take with the lock
            modes = np.array(states, dtype=np.int64)
            for locked in (False, True):
                sol = np.zeros(kernels.N_SOLUTION)
                ok = kernels.solve_mode(prm, table, modes, z, kin, sol, np.zeros((n, n)), np.zeros(n), locked)
                if not ok:
                    continue
                checked["solved"] += 1
                torque = sol[kernels.S_TORQUE]
                mass = np.array(lam_mass(*symbolic[:-1], torque), dtype=float)
                forces = np.array(lam_forces(*symbolic[:-1], torque), dtype=float).ravel()
                contact = np.zeros(4)
                for c in range(kernels.N_CONTACTS):
                    ft, fn = sol[4 + 2 * c], sol[5 + 2 * c]
                    jt_row = kin[c, kernels.KIN_JAC_T0 : kernels.KIN_JAC_T3 + 1]
                    jn_row = kin[c, kernels.KIN_JAC_N0 : kernels.KIN_JAC_N3 + 1]
                    contact += ft * jt_row + fn * jn_row
                    if modes[c] != kernels.OFF:
                        gap_acc = jn_row @ sol[:4] + kin[c, kernels.KIN_BIAS_N]
                        assert abs(gap_acc) < 1e-8 * (1 + np.abs(sol[:4]).max())
                    if modes[c] == kernels.STICK:
                        checked["stick"] += 1
                        slip_acc = jt_row @ sol[:4] + kin[c, kernels.KIN_BIAS_T]
                        assert abs(slip_acc) < 1e-8 * (1 + np.abs(sol[:4]).max())
                    elif modes[c] != kernels.OFF:
                        checked["slide"] += 1
                        sigma = 1.0 if modes[c] > 0 else -1.0
                        assert ft == pytest.approx(-table[c, kernels.C_MU] * sigma * fn, rel=1e-12, abs=1e-15)
                if locked:  # no motor; an internal torque keeps theta_t_ddot = theta_b_ddot
                    checked["locked"] += 1
                    assert torque == 0.0
                    assert sol[3] == pytest.approx(sol[2], rel=1e-9, abs=1e-9)
                    internal = (mass @ sol[:4] - forces - contact)[3]
                    contact += internal * np.array([0.0, 0.0, -1.0, 1.0])
                np.testing.assert_allclose(mass @ sol[:4], forces + contact, rtol=1e-8, atol=1e-10)
    # 30 states x 93 modes x (free, locked) = 5,580 tries: 4,380 solve (1,830 locked); 1,680 sticking and
    # 6,960 sliding contacts checked. A solver that refused every mode would check nothing and pass.
    least = {"solved": 4000, "locked": 1500, "stick": 1500, "slide": 6000}
    assert all(checked[k] >= n for k, n in least.items()), f"checked {checked}, expected at least {least}"


def test_borrowed_view_shares_the_owners_data_without_owning_it() -> None:
    """kernels.borrowed: a view of its owner's data, rows included (its point, no reference counting,
    is measured by `make bench`; the solvers' results are unchanged by it, bit for bit)."""
    from numba import njit

    @njit
    def write_through(owner: np.ndarray) -> tuple[float, bool, bool]:
        view = kernels.borrowed(owner)
        view[1] = 7.0
        row = kernels.borrowed(owner.reshape((2, 2)))[1]
        row[0] = 5.0
        return view[1] + owner[2], view.shape == owner.shape, row.shape == (2,)

    owner = np.zeros(4)
    total, same_shape, row_shape = write_through(owner)
    assert owner.tolist() == [0.0, 7.0, 5.0, 0.0]
    assert total == 12.0 and same_shape and row_shape
