"""Rough ground under the point contacts (issue 13): the profile, the contact rows in its local frame
(against finite differences of an independent gap function), the start on the profile, seeds, the
flat-ground bit-identity, and the roll direction's mirror image."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from tailright.physics import kernels
from tailright.physics.api import mirrored, simulate_parameters, simulate_righting, simulate_roll
from tailright.physics.layout import TERRAIN_MODES, Parameters, parameter_vector, terrain_coefficients
from tailright.physics.options import SimulationOptions
from tailright.profiles.load import load_robot, load_surface

PAPER_SLIP = 0.125  # m/s, the starred Table II rows' initial velocity


def rough_parameters(seed: int = 3, roughness: float = 0.006, length: float = 0.015, **more: float) -> Parameters:
    p = Parameters.from_profiles(load_robot("velociroach"), load_surface("wood"))
    return dataclasses.replace(p, roughness=roughness, roughness_length=length, terrain_seed=float(seed), **more)


def independent_height(p: Parameters, x: float) -> float:
    """h(x) written out from the coefficients (numpy), not through the kernel."""
    c = terrain_coefficients(p)
    k, phi = c[:TERRAIN_MODES], c[TERRAIN_MODES:]
    return float(p.roughness * math.sqrt(2.0 / TERRAIN_MODES) * np.sum(np.cos(k * x + phi)))


# ----------------------------------------------------------------------------- the profile


def test_profile_derivatives_match_finite_differences() -> None:
    p = rough_parameters()
    prm = parameter_vector(p)
    eps = 1e-5
    for x in np.linspace(-0.1, 0.1, 17):
        h, dh, d2h = kernels.terrain_profile(prm, x)
        assert h == pytest.approx(independent_height(p, x), abs=1e-15)
        fd1 = (independent_height(p, x + 1e-6) - independent_height(p, x - 1e-6)) / 2e-6
        fd2 = (independent_height(p, x + eps) - 2 * independent_height(p, x) + independent_height(p, x - eps)) / eps**2
        assert dh == pytest.approx(fd1, abs=1e-7), "h' against central differences of h"
        assert d2h == pytest.approx(fd2, rel=1e-4, abs=1e-3), "h'' against second differences of h"


def test_profile_rms_is_the_roughness() -> None:
    """Over many correlation lengths one sample's RMS height is sigma (each feature's mean square is 1/2)."""
    p = rough_parameters(seed=11, roughness=0.004, length=0.01)
    x = np.linspace(-50.0, 50.0, 200001)
    heights = np.array([kernels.terrain_profile(parameter_vector(p), xi)[0] for xi in x[::50]])
    rms = float(np.sqrt(np.mean(heights**2)))
    assert rms == pytest.approx(0.004, rel=0.15), f"RMS height {rms * 100:.3f} cm, expected 0.4 cm +-15 %"


def test_profile_is_reproducible_from_its_seed() -> None:
    a, b, c = (terrain_coefficients(rough_parameters(seed=s)) for s in (5, 5, 6))
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_mirrored_profile_is_the_same_ground_seen_from_the_other_side() -> None:
    p = rough_parameters()
    prm, prm_m = parameter_vector(p), parameter_vector(mirrored(p))
    for x in (-0.05, -0.013, 0.0, 0.021, 0.07):
        h, dh, d2h = kernels.terrain_profile(prm, -x)
        hm, dhm, d2hm = kernels.terrain_profile(prm_m, x)
        assert (hm, dhm, d2hm) == pytest.approx((h, -dh, d2h), abs=1e-15)


def test_flat_ground_reads_no_terrain_slots() -> None:
    """roughness 0: zeros after the parameters, whatever the length and seed (no draw at all)."""
    p = rough_parameters(seed=9, roughness=0.0)
    assert not terrain_coefficients(p).any()


# ----------------------------------------------------------------------------- contact rows


def _gap(p: Parameters, prm: np.ndarray, q: np.ndarray) -> tuple[float, float, float]:
    """Independent gap of the tail tip: world point from the flat kernel row, then (y - h)/s with h by numpy."""
    z = np.zeros(kernels.N_STATE)
    z[:4] = q
    row = np.empty(kernels.N_KINEMATICS)
    kernels.tail_point(prm, z, p.tail_length, row)
    x, y = row[kernels.KIN_POS_T], row[kernels.KIN_POS_N]
    eps = 1e-6
    dh = (independent_height(p, x + eps) - independent_height(p, x - eps)) / (2 * eps)
    return (y - independent_height(p, x)) / math.sqrt(1 + dh * dh), x, y


def _rows(prm: np.ndarray, z: np.ndarray) -> np.ndarray:
    table = np.empty((kernels.N_CONTACTS, kernels.N_CONTACT_ROW))
    kernels.contact_table(prm, True, table)
    assert table[kernels.CONTACT_TAIL, kernels.C_TERRAIN] == 1.0
    assert table[kernels.CONTACT_BODY, kernels.C_TERRAIN] == 0.0, "the shell stays on the mean plane"
    kin = np.empty((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    kernels.contact_kinematics(prm, table, z, 0, kin)
    return kin[kernels.CONTACT_TAIL]


def _tip_gap(prm: np.ndarray, z: np.ndarray, angle: float) -> float:
    zz = z.copy()
    zz[3] = angle
    return float(_rows(prm, zz)[kernels.KIN_POS_N])


def _angle_on_profile(prm: np.ndarray, z: np.ndarray) -> float:
    """The steepest-down tail angle from horizontal whose tip is on the profile (scan, then brentq)."""
    from scipy.optimize import brentq

    angles = np.linspace(0.0, -0.5 * math.pi, 721)
    gaps = [_tip_gap(prm, z, a) for a in angles]
    for i in range(720):
        if gaps[i] > 0.0 >= gaps[i + 1]:
            return float(brentq(lambda a: _tip_gap(prm, z, a), angles[i + 1], angles[i], xtol=1e-15))
    raise AssertionError("the tail cannot reach the profile")


def _on_profile_state(p: Parameters, prm: np.ndarray, rng: np.random.Generator) -> np.ndarray:
    """A state with the tail tip on the profile (the tail angle from the kernel's start rule) and random rates."""
    z = np.zeros(kernels.N_STATE)
    kernels.initial_state(prm, 0.0, True, z)
    z[0] += rng.uniform(-0.01, 0.01)
    z[2] = rng.uniform(-0.3, 0.3)
    z[3] = _angle_on_profile(prm, z)
    z[4:8] = rng.normal(0.0, 1.0, 4) * (0.1, 0.1, 3.0, 10.0)
    return z


@pytest.mark.parametrize("seed", [1, 2, 3, 4])
def test_tail_rows_match_finite_differences_of_the_gap(seed: int) -> None:
    """On the profile: gap 0, J_n q_dot = d(gap)/dt, J_t q_dot = t . v; with q_dot tangent to the
    contact manifold, J_n q_ddot + bias_n is the gap's second derivative (curvature included)."""
    p = rough_parameters(seed=seed, pivot_x=0.004, pivot_y=-0.003)
    prm = parameter_vector(p)
    rng = np.random.default_rng(seed)
    z = _on_profile_state(p, prm, rng)
    row = _rows(prm, z)
    jn = row[kernels.KIN_JAC_N0 : kernels.KIN_JAC_N0 + 4]
    jt = row[kernels.KIN_JAC_T0 : kernels.KIN_JAC_T0 + 4]
    assert row[kernels.KIN_POS_N] == pytest.approx(0.0, abs=1e-13)
    q, qd = z[:4].copy(), z[4:8].copy()
    eps = 1e-6
    gap_plus, x_plus, y_plus = _gap(p, prm, q + eps * qd)
    gap_minus, x_minus, y_minus = _gap(p, prm, q - eps * qd)
    assert jn @ qd == pytest.approx((gap_plus - gap_minus) / (2 * eps), rel=1e-5, abs=1e-9)
    x0 = row[kernels.KIN_POS_T]
    dh = (independent_height(p, x0 + 1e-6) - independent_height(p, x0 - 1e-6)) / 2e-6
    tangent = np.array([1.0, dh]) / math.hypot(1.0, dh)
    velocity = np.array([x_plus - x_minus, y_plus - y_minus]) / (2 * eps)
    assert jt @ qd == pytest.approx(tangent @ velocity, rel=1e-5, abs=1e-9)
    # second derivative along q(t) = q + t qd + t^2/2 qdd with qd on the manifold (gap rate 0)
    qd = qd - (jn @ qd) / (jn @ jn) * jn
    z[4:8] = qd
    row = _rows(prm, z)
    qdd = rng.normal(0.0, 1.0, 4) * (1.0, 1.0, 50.0, 200.0)
    h = 2e-4
    gaps = [_gap(p, prm, q + t * qd + 0.5 * t * t * qdd)[0] for t in (-h, 0.0, h)]
    second = (gaps[0] - 2 * gaps[1] + gaps[2]) / h**2
    predicted = jn @ qdd + row[kernels.KIN_BIAS_N]
    assert predicted == pytest.approx(second, rel=2e-3, abs=2e-3), "gap acceleration (curvature term)"


@pytest.mark.parametrize("seed", [1, 5])
def test_tail_rates_are_the_derivatives_of_the_row_velocities(seed: int) -> None:
    """Anywhere (on the profile or not): d/dt (J q_dot) = J q_ddot + bias for both rows, by central differences."""
    p = rough_parameters(seed=seed)
    prm = parameter_vector(p)
    rng = np.random.default_rng(100 + seed)
    z = _on_profile_state(p, prm, rng)
    z[1] += 0.003  # off the profile too
    qdd = rng.normal(0.0, 1.0, 4) * (1.0, 1.0, 50.0, 200.0)
    row = _rows(prm, z)
    eps = 1e-7
    plus, minus = z.copy(), z.copy()
    plus[:4] += eps * z[4:8]
    plus[4:8] += eps * qdd
    minus[:4] -= eps * z[4:8]
    minus[4:8] -= eps * qdd
    rp, rm = _rows(prm, plus), _rows(prm, minus)
    for base, bias in ((kernels.KIN_JAC_T0, kernels.KIN_BIAS_T), (kernels.KIN_JAC_N0, kernels.KIN_BIAS_N)):
        rate = (rp[base : base + 4] @ plus[4:8] - rm[base : base + 4] @ minus[4:8]) / (2 * eps)
        assert row[base : base + 4] @ qdd + row[bias] == pytest.approx(rate, rel=1e-5, abs=1e-6)


def test_tail_tip_starts_on_a_bump_or_over_a_dip() -> None:
    """Eq. (6)'s tip inside a bump: the tail is turned up onto the profile (gap 0); over a dip the tail
    keeps eq. (6)'s angle, its tip in the air (the swing brings it down). Both happen among 16 seeds."""
    seen = set()
    for seed in range(16):
        p = rough_parameters(seed=seed)
        prm = parameter_vector(p)
        z = np.zeros(kernels.N_STATE)
        kernels.initial_state(prm, 0.0, True, z)
        assert z[1] == kernels.support(prm, 0.0, 0)[0], "the shell rests on the mean plane"
        angle_6 = kernels.initial_tail_angle(prm)
        gap_6 = _tip_gap(prm, z, angle_6)
        gap = float(_rows(prm, z)[kernels.KIN_POS_N])
        if gap_6 < 0.0:
            seen.add("bump")
            assert gap == pytest.approx(0.0, abs=1e-13), f"seed {seed}: turned up onto h(x)"
            assert angle_6 < z[3] < 0.0
            assert all(_tip_gap(prm, z, a) < 0.0 for a in np.linspace(angle_6, z[3], 50)[:-1]), "the first angle"
        else:
            seen.add("dip")
            assert z[3] == angle_6 and gap == gap_6 >= 0.0, f"seed {seed}: eq. (6)'s angle over a dip"
    assert seen == {"bump", "dip"}


def test_a_short_tail_over_a_deep_dip_starts_in_the_air_and_touches_down() -> None:
    """A 4.5 cm tail on the rocks' profile of seed 654637821: eq. (6)'s tip is over a dip it could not reach
    by turning (Newton found no start: the run failed with NaNs). It starts in the air and comes down."""
    robot = dataclasses.replace(
        load_robot("velociroach"), tail=dataclasses.replace(load_robot("velociroach").tail, length=0.045)
    )
    surface = dataclasses.replace(
        load_surface("fixed-rocks"), mu_tail=0.195739, mu_body=0.476224, terrain_seed=654637821.0
    )
    for solver in ("fast", "reference"):
        result = simulate_righting(robot, surface, dataclasses.replace(PHYSICAL, solver=solver))
        assert result.outcome in {"righted", "not_righted"}, (solver, result.reason)
        assert "tail off" in result.events[0].after, "the tip starts in the air"
        assert any(e.cause == "tail_touchdown" for e in result.events), "and comes down onto the profile"
        assert abs(result.energy_residual) < 1e-9


# ----------------------------------------------------------------------------- whole maneuvers


PHYSICAL = SimulationOptions(flight="physical", initial_slip=PAPER_SLIP)


def test_roughness_zero_is_bit_identical_to_flat_ground() -> None:
    """roughness 0 skips the terrain rows: the same bits whatever the length and seed."""
    flat = Parameters.from_profiles(load_robot("velociroach"), load_surface("loose-rocks"))
    flat = dataclasses.replace(flat, roughness=0.0, roughness_length=0.0, terrain_seed=0.0)
    other = dataclasses.replace(flat, roughness_length=0.02, terrain_seed=7.0, terrain_mirror=1.0)
    for options in (PHYSICAL, SimulationOptions(initial_slip=PAPER_SLIP)):
        a, b = simulate_parameters(flat, options), simulate_parameters(other, options)
        assert a.to_dict() == b.to_dict()


def test_paper_flight_keeps_the_mean_plane_on_rough_rocks() -> None:
    """The paper's rule (Table II) on the rough loose rocks is the flat run, bit for bit."""
    robot = load_robot("velociroach")
    rough = load_surface("loose-rocks")
    assert rough.roughness > 0 and "roughness" in rough.assumed
    flat = dataclasses.replace(rough, roughness=0.0, roughness_length=0.0, assumed=())
    options = SimulationOptions(initial_slip=PAPER_SLIP)
    assert simulate_righting(robot, rough, options).to_dict() == simulate_righting(robot, flat, options).to_dict()


def test_seeds_give_different_ground_and_the_same_seed_the_same_run() -> None:
    robot, rocks = load_robot("velociroach"), load_surface("loose-rocks")
    runs = {
        seed: simulate_righting(robot, dataclasses.replace(rocks, terrain_seed=float(seed)), PHYSICAL).to_dict()
        for seed in (1, 2)
    }
    again = simulate_righting(robot, dataclasses.replace(rocks, terrain_seed=1.0), PHYSICAL).to_dict()
    assert runs[1] == again
    assert runs[1]["righting_time_ms"] != runs[2]["righting_time_ms"]


def test_rough_ground_fast_and_reference_agree() -> None:
    p = Parameters.from_profiles(load_robot("velociroach"), load_surface("fixed-rocks"))
    p = dataclasses.replace(p, terrain_seed=4.0)
    fast = simulate_parameters(p, PHYSICAL)
    reference = simulate_parameters(p, dataclasses.replace(PHYSICAL, solver="reference"))
    assert fast.outcome == reference.outcome
    assert fast.righting_time == pytest.approx(reference.righting_time, abs=1e-4), "0.1 ms"
    assert abs(fast.energy_residual) < 1e-9 and abs(reference.energy_residual) < 1e-9


# ----------------------------------------------------------------------------- roll direction


@pytest.mark.parametrize("slope_deg", [-12.0, 0.0, 8.0])
def test_downhill_is_uphill_on_the_mirrored_slope_and_pivot(slope_deg: float) -> None:
    base = Parameters.from_profiles(load_robot("velociroach"), load_surface("wood"))
    p = dataclasses.replace(base, slope=math.radians(slope_deg), pivot_x=0.005, pivot_y=-0.002)
    options = SimulationOptions(flight="physical")
    robot, wood = load_robot("velociroach"), load_surface("wood")
    robot = dataclasses.replace(robot, tail=dataclasses.replace(robot.tail, pivot_x=0.005, pivot_y=-0.002))
    ground = dataclasses.replace(wood, slope=math.radians(slope_deg))
    downhill = simulate_roll(robot, ground, options, "downhill")
    mirror = dataclasses.replace(p, slope=-p.slope, pivot_x=-p.pivot_x)
    assert downhill.direction == "downhill"
    assert downhill.result.to_dict() == simulate_parameters(mirror, options).to_dict()


def test_level_centred_downhill_equals_uphill() -> None:
    """Level flat ground, pivot at the C.o.M.: the mirror image is the same run."""
    robot, wood = load_robot("velociroach"), load_surface("wood")
    up = simulate_roll(robot, wood, SimulationOptions(flight="physical"), "uphill").result
    down = simulate_roll(robot, wood, SimulationOptions(flight="physical"), "downhill").result
    assert up.to_dict() == down.to_dict()


@pytest.mark.parametrize("slope_deg", [10.0, -10.0, 4.0])
def test_best_reports_both_directions_and_picks_the_first_to_right(slope_deg: float) -> None:
    robot, wood = load_robot("velociroach"), load_surface("wood")
    ground = dataclasses.replace(wood, slope=math.radians(slope_deg))
    best = simulate_roll(robot, ground, SimulationOptions(flight="physical"), "best")
    up, down = best.uphill, best.downhill
    assert up is not None and down is not None
    if up.righted != down.righted:
        expected = "uphill" if up.righted else "downhill"
    elif up.righted:
        expected = "downhill" if down.righting_time < up.righting_time else "uphill"
    else:
        expected = "uphill"
    assert best.direction == expected, (up.righted, up.righting_time, down.righted, down.righting_time)
    assert best.result is (up if expected == "uphill" else down)
    data = best.to_dict()
    assert data["roll_direction"] == best.direction and set(data["rolls"]) == {"uphill", "downhill"}
    assert data["rolls"]["downhill"] == down.to_dict()


def test_rights_first_rule() -> None:
    from tailright.physics.results import rights_first

    assert rights_first(True, 0.2, True, 0.19) == "downhill"
    assert rights_first(True, 0.2, True, 0.2) == "uphill", "a tie goes uphill"
    assert rights_first(False, 0.1, True, 0.3) == "downhill", "righting beats not righting"
    assert rights_first(False, 0.1, False, 0.05) == "uphill", "neither: uphill"
    # righted without a time at 180 deg (landed upright short of it): a time never reached
    assert rights_first(True, None, True, 0.3) == "downhill"
    assert rights_first(True, 0.3, True, float("nan")) == "uphill"
