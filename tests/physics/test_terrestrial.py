"""The terrestrial solver against the paper's published simulation numbers and against invariants."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tailright.physics import kernels
from tailright.physics.api import simulate_righting
from tailright.physics.layout import Parameters, parameter_vector
from tailright.physics.modes import SLIDE_NEG, SLIDE_POS
from tailright.physics.options import SimulationOptions
from tailright.profiles.schema import Body, Motor, Robot, Shell, Surface, Tail

PAPER_SLIP = 0.125  # m/s, the initial horizontal velocity of the starred Table II rows


def surface(mu_body: float, mu_tail: float) -> Surface:
    return Surface(name=f"{mu_body}/{mu_tail}", mu_body=mu_body, mu_tail=mu_tail)


def with_tail_length(robot: Robot, length: float) -> Robot:
    return dataclasses.replace(robot, tail=dataclasses.replace(robot.tail, length=length))


@pytest.fixture(scope="module")
def wood_result(paper_robot: Robot):
    return simulate_righting(paper_robot, surface(0.4, 0.5), SimulationOptions(trajectory=True))


# ----------------------------------------------------------------------------- Fig. 5 (wood)


def test_wood_righting_time_matches_fig5(wood_result) -> None:
    assert wood_result.righted, wood_result.reason
    t_ms = wood_result.righting_time * 1e3
    assert abs(t_ms - 235) <= 5, f"Fig. 5 / Table II: t_r = 235 ms (+/- 5), tailright {t_ms:.1f} ms"


def test_wood_slip_directions_match_fig5(wood_result) -> None:
    assert wood_result.body_slip_directions == (SLIDE_POS,), "Fig. 5: the shell slips in +E1"
    assert wood_result.tail_slip_directions == (SLIDE_NEG,), "Fig. 5: the tail slips in -E1"
    assert wood_result.body_tangential_range[1] <= 1e-9, "Fig. 5: negative horizontal body force"
    assert wood_result.tail_tangential_range[0] > 0, "Fig. 5: positive horizontal tail force"


def test_wood_contact_loss_time_matches_fig5(wood_result) -> None:
    t_ms = wood_result.contact_end_time * 1e3
    assert abs(t_ms - 134) <= 8, f"Fig. 5: contact lost at 134 ms (+/- 8), tailright {t_ms:.1f} ms"


def test_wood_tail_normal_force_band_matches_fig5(wood_result) -> None:
    lo, hi = wood_result.tail_normal_min, wood_result.tail_normal_max
    assert abs(lo - 0.31) <= 0.02 and abs(hi - 0.39) <= 0.02, (
        f"Fig. 5: tail normal force 31-39% of weight (+/- 2 points), tailright {lo:.1%}-{hi:.1%}"
    )


def test_wood_body_normal_peak_matches_fig5(wood_result) -> None:
    peak, t_ms = wood_result.body_normal_peak, wood_result.body_normal_peak_time * 1e3
    assert abs(peak - 1.12) <= 0.03, f"Fig. 5: body normal peak 112% of weight (+/- 3), tailright {peak:.1%}"
    assert abs(t_ms - 35) <= 5, f"Fig. 5: body normal peak at 35 ms (+/- 5), tailright {t_ms:.1f} ms"


def test_wood_energy_balance(wood_result) -> None:
    residual = wood_result.energy_residual
    assert abs(residual) <= 1e-9, f"motor work - friction work - dE = {residual:.3g} J, expected ~0"
    assert wood_result.motor_work > 0 and wood_result.friction_work > 0


def test_wood_trajectory_is_sampled_through_flight(wood_result) -> None:
    traj = wood_result.trajectory
    assert traj is not None
    assert traj.time[0] == 0.0 and abs(traj.time[-1] - wood_result.righting_time) < 1e-12
    assert abs(traj.body_angle[-1] - math.pi) < 1e-9
    assert "flight" in traj.phase and "contact" in traj.phase
    frame = traj.to_pandas()
    assert {"t_ms", "body_angle_deg", "tail_force_E2_N", "mode"} <= set(frame.columns)


# ----------------------------------------------------------------------------- Table II

TABLE_II = [
    # surface, mu_b, mu_t, paper t_r (ms), tolerance, initial slip
    ("polystyrene", 0.3, 0.3, 217, 5, 0.0),
    ("tile", 0.35, 0.45, 226, 5, 0.0),
    ("low-pile carpet*", 0.25, 1.0, 214, 8, PAPER_SLIP),
    ("high-pile carpet*", 0.35, 1.0, 229, 8, PAPER_SLIP),
    ("rocks*", 0.35, 1.2, 231, 8, PAPER_SLIP),
]


@pytest.mark.parametrize(("name", "mu_body", "mu_tail", "paper_ms", "tol_ms", "slip"), TABLE_II)
def test_table_ii_simulation_column(paper_robot, name, mu_body, mu_tail, paper_ms, tol_ms, slip) -> None:
    result = simulate_righting(paper_robot, surface(mu_body, mu_tail), SimulationOptions(initial_slip=slip))
    assert result.righted, f"{name}: {result.reason} {result.detail}"
    t_ms = result.righting_time * 1e3
    assert abs(t_ms - paper_ms) <= tol_ms, f"Table II {name}: {paper_ms} ms (+/- {tol_ms}), tailright {t_ms:.1f} ms"


@pytest.mark.parametrize(("mu_body", "mu_tail"), [(0.25, 1.0), (0.35, 1.0), (0.35, 1.2)])
def test_high_friction_from_rest_tail_sticks_then_slides(paper_robot, mu_body, mu_tail) -> None:
    """The paper could not resolve these from rest; here the tail sticks, reaches its cone, then slides."""
    result = simulate_righting(paper_robot, surface(mu_body, mu_tail))
    assert result.righted, result.reason
    assert result.events[0].after == "shell slip+ / tail stick"
    assert result.events[1].cause == "tail_cone_pos" and result.events[1].after == "shell slip+ / tail slip-"
    # within 10 ms of the paper's slip-started value: the initial slip barely matters
    slipped = simulate_righting(paper_robot, surface(mu_body, mu_tail), SimulationOptions(initial_slip=PAPER_SLIP))
    assert abs(result.righting_time - slipped.righting_time) < 0.010


# ----------------------------------------------------------------------------- Fig. 6b trends


def test_fig6b_friction_raises_righting_time(paper_robot) -> None:
    low = simulate_righting(paper_robot, surface(0.3, 0.3)).righting_time
    high = simulate_righting(paper_robot, surface(0.7, 0.7)).righting_time
    delta = (high - low) * 1e3
    assert abs(delta - 90) <= 15, f"Fig. 6b: mu 0.3 -> 0.7 at 9 cm adds about 90 ms (+/- 15), tailright {delta:.1f} ms"


def test_fig6b_tail_length_effect_at_mu_half(paper_robot) -> None:
    short = simulate_righting(with_tail_length(paper_robot, 0.07), surface(0.5, 0.5)).righting_time
    long = simulate_righting(with_tail_length(paper_robot, 0.15), surface(0.5, 0.5)).righting_time
    delta = (long - short) * 1e3
    assert abs(delta - 37) <= 8, f"Fig. 6b: 7 -> 15 cm at mu 0.5 adds about 37 ms (+/- 8), tailright {delta:.1f} ms"


# ----------------------------------------------------------------------------- flight models and failures


def test_ballistic_flight_is_faster_and_keeps_the_tail_pushing(paper_robot) -> None:
    paper = simulate_righting(paper_robot, surface(0.4, 0.5))
    ballistic = simulate_righting(paper_robot, surface(0.4, 0.5), SimulationOptions(flight="ballistic"))
    assert ballistic.righted
    assert ballistic.righting_time < paper.righting_time - 0.02
    assert ballistic.shell_liftoff_time == pytest.approx(paper.contact_end_time, abs=1e-9)
    assert any(e.before.startswith("shell off / tail slip") for e in ballistic.events)
    assert abs(ballistic.energy_residual) < 1e-9


def test_weak_motor_reports_stalled(paper_robot) -> None:
    weak = dataclasses.replace(paper_robot, motor=dataclasses.replace(paper_robot.motor, stall_torque=2e-3))
    result = simulate_righting(weak, surface(0.4, 0.5), SimulationOptions(max_time=2.0))
    assert not result.righted and result.reason == "stalled", (result.reason, result.detail)
    assert result.final_time < 2.0


def test_short_tail_lifts_the_shell_at_rest(paper_robot) -> None:
    """A 5 cm tail presses harder than the robot's weight: the shell lifts at t = 0 on the stuck tail."""
    short = with_tail_length(paper_robot, 0.05)
    result = simulate_righting(short, surface(0.5, 0.5))
    assert result.reason == "lifted_without_rotation"
    assert result.events[0].after == "shell off / tail stick"
    vault = simulate_righting(short, surface(0.5, 0.5), SimulationOptions(flight="ballistic"))
    assert vault.reason == "shell_touchdown"


def test_painleve_type_non_uniqueness_is_reported_not_guessed() -> None:
    """Three consistent contact modes at rest (found by fuzzing): the solver must say so."""
    robot = Robot(
        name="r",
        body=Body(mass=0.10385, inertia=1.15905e-4, width=0.07, height=0.04),
        shell=Shell(major_radius=0.078757, minor_radius=0.055349, offset=-0.010772),
        tail=Tail(mass=0.0034359, inertia=4.70386e-6, length=0.049644, com_distance=0.020306),
        motor=Motor(name="m", stall_torque=0.026832, no_load_speed=29.537, voltage=3.7),
    )
    result = simulate_righting(robot, surface(1.4948, 0.63578))
    assert result.reason == "ambiguous_contact"
    assert "shell roll / tail slip-" in result.detail and "shell off / tail stick" in result.detail


def test_frictionless_rocking_times_out(paper_robot) -> None:
    weak = dataclasses.replace(paper_robot, motor=dataclasses.replace(paper_robot.motor, stall_torque=8e-3))
    result = simulate_righting(weak, surface(0.0, 0.5), SimulationOptions(max_time=0.6))
    assert result.reason in ("timeout", "stalled"), result.reason
    assert not result.righted


def test_invalid_flight_model_is_rejected() -> None:
    with pytest.raises(ValueError, match="flight"):
        SimulationOptions(flight="warp")


# ----------------------------------------------------------------------------- invariants (property tests)


@st.composite
def robots_and_surfaces(draw: st.DrawFn) -> tuple[Robot, Surface]:
    major = draw(st.floats(0.03, 0.08))
    minor = major * draw(st.floats(0.35, 0.95))
    offset = minor * draw(st.floats(-0.2, 0.4))
    length = (minor + offset) * draw(st.floats(1.3, 3.5))
    robot = Robot(
        name="random",
        body=Body(mass=draw(st.floats(0.04, 0.15)), inertia=draw(st.floats(3e-5, 1.5e-4)), width=0.07, height=0.04),
        shell=Shell(major_radius=major, minor_radius=minor, offset=offset),
        tail=Tail(
            mass=draw(st.floats(2e-4, 3e-3)),
            inertia=draw(st.floats(1e-6, 2e-5)),
            length=length,
            com_distance=length * draw(st.floats(0.0, 0.6)),
        ),
        motor=Motor(
            name="m", stall_torque=draw(st.floats(0.005, 0.06)), no_load_speed=draw(st.floats(30, 150)), voltage=3.7
        ),
    )
    return robot, surface(draw(st.floats(0.05, 1.2)), draw(st.floats(0.05, 1.2)))


def _contact_state(label: str, contact: str) -> str:
    part = label.split(" / ")[0 if contact == "shell" else 1]
    return part.split()[1]


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=robots_and_surfaces(), flight=st.sampled_from(["paper", "ballistic", "physical"]))
def test_invariants_hold_on_random_robots(case: tuple[Robot, Surface], flight: str) -> None:
    check_invariants(*case, flight)


@settings(max_examples=12, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    case=robots_and_surfaces(),
    roughness=st.floats(0.001, 0.008),
    length=st.floats(0.008, 0.03),
    seed=st.integers(0, 2**31),
)
def test_invariants_hold_on_rough_ground(
    case: tuple[Robot, Surface], roughness: float, length: float, seed: int
) -> None:
    """Energy balance, non-negative normal forces, friction cones and slip directions with the tail tip and
    the legs on a rough profile (the forces in its local frame)."""
    robot, ground = case
    rough = dataclasses.replace(ground, roughness=roughness, roughness_length=length, terrain_seed=float(seed))
    check_invariants(robot, rough, "physical")


def check_invariants(robot: Robot, ground: Surface, flight: str) -> None:
    """The invariants of one maneuver, checked on its trajectory (the reference integrator)."""
    options = SimulationOptions(flight=flight, max_time=1.0, trajectory=True, sample_step=1e-3)
    result = simulate_righting(robot, ground, options)
    assert result.reason is None or result.reason in {
        "stalled",
        "timeout",
        "lifted_without_rotation",
        "shell_touchdown",
        "tail_touchdown",
        "impact",
        "ambiguous_contact",
        "inconsistent_contact",
        "too_many_switches",
        "over_rotated",
        "fell_back",
        "propped",
        "tumbling",
        "inconsistent_impact",
    }
    assert (result.outcome is not None) == (flight == "physical")
    # energy balance: motor work - friction dissipation - impact and lock losses = change of kinetic +
    # potential energy
    scale = max(result.motor_work, 1e-4)
    assert abs(result.energy_residual) <= 1e-6 * scale, f"energy residual {result.energy_residual:.3g} J"
    assert result.friction_work >= -1e-12, "friction never adds energy"
    traj = result.trajectory
    assert traj is not None
    p = Parameters.from_profiles(robot, ground)
    weight = p.weight
    prm = parameter_vector(p)
    table = np.empty((kernels.N_CONTACTS, kernels.N_CONTACT_ROW))
    kernels.contact_table(prm, flight == "physical", table)
    kin = np.empty((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    for k in range(len(traj.time)):
        if traj.phase[k] != "contact" or traj.mode[k].startswith("flight"):
            continue
        z = np.zeros(kernels.N_STATE)
        z[:8] = (
            traj.x[k],
            traj.y[k],
            traj.body_angle[k],
            traj.tail_angle[k],
            traj.x_rate[k],
            traj.y_rate[k],
            traj.body_rate[k],
            traj.tail_rate[k],
        )
        region = int(kernels.region_of(traj.body_angle[k], traj.body_rate[k], flight == "physical")[0])
        kernels.contact_kinematics(prm, table, z, region, kin)
        body_slip = kernels.slip_velocity(kin, kernels.CONTACT_BODY, z)
        tail_slip = kernels.slip_velocity(kin, kernels.CONTACT_TAIL, z)
        for contact, fn, ft, mu, slip in (
            ("shell", traj.body_force_normal[k], traj.body_force_tangential[k], ground.mu_body, body_slip),
            ("tail", traj.tail_force_normal[k], traj.tail_force_tangential[k], ground.mu_tail, tail_slip),
        ):
            state = _contact_state(traj.mode[k], contact)
            if state == "off":
                assert fn == 0.0 and ft == 0.0
                continue
            assert fn >= -1e-6 * weight, f"{contact} normal force {fn / weight:.3g} W < 0 at {traj.time[k]:.4f} s"
            assert abs(ft) <= mu * fn + 1e-6 * weight, f"{contact} force outside its friction cone"
            if state.startswith("slip"):
                # opposes the slip, to the same 1e-6 m/s as the slip direction below (a sample taken as
                # the slip reaches zero at an event lies within that of it, on either side)
                assert ft * slip <= max(abs(ft) * 1e-6, 1e-9), f"{contact} sliding friction must oppose slip"
                assert (slip >= -1e-6) if state == "slip+" else (slip <= 1e-6)
            else:
                assert abs(slip) <= 1e-5, f"{contact} sticks but slips at {slip:.3g} m/s"


def test_the_reference_solver_locates_the_shell_force_peak_between_its_samples() -> None:
    """Fig. 5's shell normal force peak is flat: the largest sample's time depends on where the steps fall (a few
    tenths of a ms; a printed 34.8 or 34.9 ms by machine), so the reference solver locates the maximum itself. An
    independent check: the largest of a dense trajectory sampled every microsecond around it."""
    from tailright.physics.api import simulate_parameters
    from tailright.physics.layout import Parameters
    from tailright.profiles.load import load_robot, load_surface

    p = Parameters.from_profiles(load_robot("velociroach"), load_surface("wood"))
    located = simulate_parameters(p, SimulationOptions(solver="reference"))
    dense = simulate_parameters(p, SimulationOptions(trajectory=True, sample_step=1e-6, max_time=0.05)).trajectory
    k = int(np.argmax(dense.body_force_normal))
    assert located.body_normal_peak_time == pytest.approx(dense.time[k], abs=2e-6), "34.81 ms"
    assert located.body_normal_peak == pytest.approx(dense.body_force_normal[k] / p.weight, rel=1e-9)
    assert 34.75 < located.body_normal_peak_time * 1e3 < 34.85, "far from a rounding edge of the shown 34.8 ms"
