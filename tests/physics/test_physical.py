"""The physical maneuver (``flight='physical'``, issue 11 sections 2-4): impacts, the tail lock, landing,
the outcome rule, the energy ledger, and agreement of the two integrators over the same kernels."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from tailright.physics import hybrid, kernels
from tailright.physics.api import simulate_righting
from tailright.physics.impact import resolve_impact
from tailright.physics.layout import Parameters, parameter_vector
from tailright.physics.options import SimulationOptions, option_vector
from tailright.profiles.load import load_robot, load_surface
from tailright.profiles.schema import Robot, Surface

TABLE_II = ("wood", "polystyrene", "tile", "low-pile-carpet", "high-pile-carpet", "fixed-rocks", "loose-rocks")
PHYSICAL_KEYS = {"outcome", "decided_time_ms", "settle_time_ms", "lock_time_ms", "impacts", "impact_loss_J",
                 "lock_loss_J", "first_180_ms", "turns", "travel_mm"}  # fmt: skip
LEDGER = 1e-9  # J: motor work - friction work - impact and lock losses - change of mechanical energy


def physical(solver: str = "fast", **kw: object) -> SimulationOptions:
    return SimulationOptions(flight="physical", solver=solver, **kw)  # type: ignore[arg-type]


def with_parts(robot: Robot, **changes: float) -> Robot:
    """``with_parts(robot, motor__stall_torque=...)``: replace fields of the robot's parts."""
    for key, value in changes.items():
        part, name = key.split("__")
        robot = dataclasses.replace(robot, **{part: dataclasses.replace(getattr(robot, part), **{name: value})})
    return robot


@pytest.fixture(scope="module")
def robot() -> Robot:
    return load_robot("velociroach")


@pytest.fixture(scope="module")
def wood() -> Surface:
    return load_surface("wood")


def cases(robot: Robot, wood: Surface) -> dict[str, tuple[Robot, Surface]]:
    """The Done-when cases beyond Table II: strong motor, 5 cm tail, slopes +-20 deg, pivot offsets."""
    return {
        "strong motor": (with_parts(robot, motor__stall_torque=0.0675, motor__no_load_speed=51.0), wood),
        "5 cm tail": (with_parts(robot, tail__length=0.05), wood),
        "uphill 20 deg": (robot, dataclasses.replace(wood, slope=math.radians(20))),
        "downhill 20 deg": (robot, dataclasses.replace(wood, slope=math.radians(-20))),
        "pivot raised 1 cm": (with_parts(robot, tail__pivot_y=0.01), wood),
        "pivot back 1 cm": (with_parts(robot, tail__pivot_x=-0.01), wood),
        "pivot forward 1.5 cm, down 0.5 cm": (with_parts(robot, tail__pivot_x=0.015, tail__pivot_y=-0.005), wood),
    }


# ----------------------------------------------------------------------------- the paper robot, Table II


@pytest.mark.parametrize("name", TABLE_II)
def test_paper_robot_rights_and_settles_on_every_table_ii_surface(robot: Robot, name: str) -> None:
    result = simulate_righting(robot, load_surface(name), physical())
    data = result.to_dict()
    assert PHYSICAL_KEYS <= set(data)
    assert data["outcome"] == "righted" and data["reason"] is None, (data["outcome"], data["reason"], data["detail"])
    # the lock comes before the body reaches 180 deg, the decision after, at rest later still
    assert 0 < data["lock_time_ms"] < data["righting_time_ms"] < data["decided_time_ms"] < data["settle_time_ms"]
    assert data["settle_time_ms"] < 3000.0
    assert data["impacts"] >= 1 and data["impact_loss_J"] > 0 and data["lock_loss_J"] > 0
    assert abs(data["energy_residual_J"]) <= LEDGER, f"ledger residual {data['energy_residual_J']:.3g} J"
    causes = [e["cause"] for e in data["events"]]
    assert "swing_end" in causes and "decided" in causes
    assert any(e["after"] == "impact" for e in data["events"]) and any(e["after"] == "lock" for e in data["events"])
    assert data["events"][-1]["after"] == "settled"
    # the paper's righting time is the first time at 180 deg; until the lock the maneuver is the ballistic one
    # (which keeps the mean plane: on the rough rocks compare the physical maneuver on their mean plane)
    surface = load_surface(name)
    if surface.roughness > 0:
        flat = dataclasses.replace(surface, roughness=0.0, roughness_length=0.0, assumed=())
        result = simulate_righting(robot, flat, physical())
        assert result.outcome == "righted"
    ballistic = simulate_righting(robot, surface, SimulationOptions(flight="ballistic"))
    assert ballistic.righted and ballistic.shell_liftoff_time == pytest.approx(result.shell_liftoff_time, abs=1e-9)


def test_paper_and_ballistic_json_keep_their_keys(robot: Robot, wood: Surface) -> None:
    for flight in ("paper", "ballistic"):
        data = simulate_righting(robot, wood, SimulationOptions(flight=flight)).to_dict()
        assert not PHYSICAL_KEYS & set(data), flight
        assert data["righted"]


# ----------------------------------------------------------------------------- beyond the paper


@pytest.mark.parametrize(
    ("name", "outcomes"),
    [
        ("strong motor", {"not_righted"}),
        ("5 cm tail", {"not_righted"}),
        ("uphill 20 deg", {"righted"}),
        ("downhill 20 deg", {"righted"}),  # over its back and a full turn down the slope onto its legs
        ("pivot raised 1 cm", {"not_righted"}),
        ("pivot back 1 cm", {"righted"}),
        ("pivot forward 1.5 cm, down 0.5 cm", {"righted"}),
    ],
)
def test_done_when_cases_give_an_outcome_and_close_the_ledger(
    robot: Robot, wood: Surface, name: str, outcomes: set[str]
) -> None:
    r, s = cases(robot, wood)[name]
    data = simulate_righting(r, s, physical()).to_dict()
    assert PHYSICAL_KEYS <= set(data)
    assert data["outcome"] in outcomes, (name, data["outcome"], data["reason"], data["detail"])
    if data["outcome"] == "not_righted":
        assert data["reason"] in {"over_rotated", "fell_back", "stalled"}
    else:
        assert data["settle_time_ms"] is not None
    assert abs(data["energy_residual_J"]) <= LEDGER, f"{name}: ledger residual {data['energy_residual_J']:.3g} J"
    assert data["impact_loss_J"] >= 0 and data["lock_loss_J"] >= 0


def test_strong_motor_over_rotates_and_downhill_tumbles_on_to_its_legs(robot: Robot, wood: Surface) -> None:
    """Too strong a motor flips the robot past its legs onto its back: a design failure reported, with the
    first 180 deg crossing but no righting time. 20 deg downhill it flips past its legs too, but rolls on
    over its back down the slope and comes to rest on its legs a full turn later: righted, one more turn."""
    r, s = cases(robot, wood)["strong motor"]
    data = simulate_righting(r, s, physical()).to_dict()
    assert (data["outcome"], data["reason"]) == ("not_righted", "over_rotated")
    assert data["righting_time_ms"] is None and data["first_180_ms"] is not None  # it did pass 180 deg
    r, s = cases(robot, wood)["downhill 20 deg"]
    data = simulate_righting(r, s, physical()).to_dict()
    assert (data["outcome"], data["turns"]) == ("righted", 1)
    assert data["righting_time_ms"] == data["first_180_ms"] and data["travel_mm"] < -500.0


def test_a_stalling_motor_is_stalled(robot: Robot, wood: Surface) -> None:
    weak = with_parts(robot, motor__stall_torque=2e-3)
    data = simulate_righting(weak, wood, physical(max_time=1.0)).to_dict()
    assert (data["outcome"], data["reason"]) == ("not_righted", "stalled")
    assert data["lock_time_ms"] is None


def test_a_tail_that_cannot_reach_the_ground_is_an_input_error(robot: Robot, wood: Surface) -> None:
    with pytest.raises(ValueError, match="does not reach the ground"):
        simulate_righting(with_parts(robot, tail__pivot_y=0.08), wood, physical())


def test_swing_angle_is_an_option(robot: Robot, wood: Surface) -> None:
    full = simulate_righting(robot, wood, physical())
    short = simulate_righting(robot, wood, physical(swing_angle=math.radians(120)))
    assert short.lock_time is not None and full.lock_time is not None
    assert short.lock_time < full.lock_time
    with pytest.raises(ValueError, match="swing_angle"):
        physical(swing_angle=-1.0)


# ----------------------------------------------------------------------------- the two integrators


def _sequence(data: dict) -> list[tuple[str, str, str]]:
    return [(e["cause"], e["before"], e["after"]) for e in data["events"]]


GRID = ["strong motor", "uphill 20 deg", "downhill 20 deg", "pivot raised 1 cm", "pivot back 1 cm",
        "pivot forward 1.5 cm, down 0.5 cm"]  # fmt: skip


@pytest.mark.parametrize("name", [*GRID, "wood", "tile", "high-pile-carpet"])
def test_fast_and_reference_agree_on_outcomes_events_and_times(robot: Robot, wood: Surface, name: str) -> None:
    r, s = cases(robot, wood)[name] if name in GRID else (robot, load_surface(name))
    fast = simulate_righting(r, s, physical("fast")).to_dict()
    ref = simulate_righting(r, s, physical("reference")).to_dict()
    assert (fast["outcome"], fast["reason"]) == (ref["outcome"], ref["reason"])
    assert _sequence(fast) == _sequence(ref)
    for key in ("righting_time_ms", "lock_time_ms", "decided_time_ms", "settle_time_ms"):
        a, b = fast[key], ref[key]
        assert (a is None) == (b is None), key
        if a is not None:
            assert abs(a - b) <= 0.1, f"{name}: {key} fast {a:.4f} vs reference {b:.4f} ms"
    assert fast["impacts"] == ref["impacts"]


def test_fast_and_reference_agree_on_the_5cm_tail_outcome(robot: Robot, wood: Surface) -> None:
    """The 5 cm tail lifts the shell at t = 0 and lands in a cascade of shell/tail impacts within 0.3 ms;
    a sub-nanosecond grazing re-touch in that cascade may be logged by one integrator only, so here the
    outcome, the lock and the decision are compared, not the event log."""
    r, s = cases(robot, wood)["5 cm tail"]
    fast = simulate_righting(r, s, physical("fast")).to_dict()
    ref = simulate_righting(r, s, physical("reference")).to_dict()
    assert (fast["outcome"], fast["reason"]) == (ref["outcome"], ref["reason"])
    assert abs(fast["lock_time_ms"] - ref["lock_time_ms"]) <= 0.1
    assert abs(fast["decided_time_ms"] - ref["decided_time_ms"]) <= 0.1


def test_lp_150_motor_rights_as_a_leg_lands_upright_at_180_deg(robot: Robot, wood: Surface) -> None:
    """The Pololu LP 150:1 motor on wood: the second leg lands exactly as the body reaches 180 deg (on
    level ground both legs touch at 180 deg), the body goes on turning over it. The 180 deg event was
    renamed after the leg that had just left the ground (its gap still on zero) and fired again at once:
    ~190 zero-length segments ending ``too_many_switches``. Both integrators must right it, log the same
    events (the leg's 26 ns hop after the tail's impact included) and close the ledger."""
    from tailright.profiles.overrides import apply_overrides

    r, s = apply_overrides(robot, wood, ["motor=pololu-lp-6v-150"])
    fast = simulate_righting(r, s, physical("fast")).to_dict()
    ref = simulate_righting(r, s, physical("reference")).to_dict()
    for data in (fast, ref):
        assert (data["outcome"], data["reason"]) == ("righted", None), (data["reason"], data["detail"])
        assert data["switches"] < 60, data["switches"]
        assert abs(data["energy_residual_J"]) <= LEDGER, f"ledger residual {data['energy_residual_J']:.3g} J"
        causes = [e["cause"] for e in data["events"]]
        landing = causes.index("righted")
        assert causes[landing - 1] == "leg_plus_touchdown" and data["events"][landing - 1]["after"] != "impact"
    assert _sequence(fast) == _sequence(ref)
    for key in ("righting_time_ms", "lock_time_ms", "decided_time_ms", "settle_time_ms"):
        assert abs(fast[key] - ref[key]) <= 0.1, f"{key} fast {fast[key]:.4f} vs reference {ref[key]:.4f} ms"
    assert fast["impacts"] == ref["impacts"]


@pytest.mark.parametrize(("motor", "surface"), [("pololu-hp-6v-298", "tile"), ("pololu-hp-6v-1000", "low-pile-carpet")])
def test_the_motor_kink_does_not_refire_at_its_own_root(robot: Robot, motor: str, surface: str) -> None:
    """At the motor kink the relative speed is zero only to the root's resolution; the reference
    integrator's root left it at +1e-12 rad/s with the relative acceleration negative, the next segment
    was oriented by that residual and the kink fired again at once (``too_many_switches``, reference only).
    The event is oriented by the relative acceleration at its own root: both integrators agree."""
    from tailright.profiles.overrides import apply_overrides

    r, s = apply_overrides(robot, load_surface(surface), [f"motor={motor}"])
    fast = simulate_righting(r, s, physical("fast")).to_dict()
    ref = simulate_righting(r, s, physical("reference")).to_dict()
    assert (fast["outcome"], fast["reason"]) == (ref["outcome"], ref["reason"])
    for data in (fast, ref):
        assert data["reason"] != "too_many_switches", (motor, surface, data["detail"])
        assert abs(data["energy_residual_J"]) <= LEDGER, f"ledger residual {data['energy_residual_J']:.3g} J"
        kinks = [e["t_ms"] for e in data["events"] if e["cause"] == "motor_kink"]
        assert len(kinks) == len(set(kinks)), "a motor kink fired twice at one time"


def test_a_slot_still_on_its_starting_zero_is_not_a_simultaneous_cause() -> None:
    """simultaneous_cause names the lowest slot that reached zero with the fired one, not one that
    started the segment on zero and stayed there (the boundary of the mode just entered)."""
    from tailright.physics.integrate import simultaneous_cause

    start = np.ones(kernels.N_EVENTS)
    shift = np.zeros(kernels.N_EVENTS)
    values = np.ones(kernels.N_EVENTS)
    values[kernels.EV_RIGHTED] = 0.0
    start[kernels.EV_RIGHTED] = 0.0
    values[6] = 1e-14  # leg- touchdown: left the ground at the start, gap still ~0
    start[6] = 1e-14
    assert simultaneous_cause(values, start, shift, kernels.EV_RIGHTED) == kernels.EV_RIGHTED
    start[6] = 0.3  # a slot that came down to zero in the segment does count
    assert simultaneous_cause(values, start, shift, kernels.EV_RIGHTED) == 6


@st.composite
def maneuvers(draw: st.DrawFn) -> tuple[Robot, Surface]:
    base = load_robot("velociroach")
    robot = with_parts(
        base,
        motor__stall_torque=draw(st.floats(0.015, 0.07)),
        motor__no_load_speed=draw(st.floats(30.0, 80.0)),
        tail__length=draw(st.floats(0.07, 0.14)),
        tail__pivot_x=draw(st.floats(-0.01, 0.01)),
        tail__pivot_y=draw(st.floats(-0.005, 0.005)),
    )
    mu = draw(st.floats(0.2, 1.0))
    surface = Surface(name="fuzz", mu_body=mu, mu_tail=draw(st.floats(0.2, 1.0)), slope=draw(st.floats(-0.3, 0.3)))
    return robot, surface


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(case=maneuvers())
def test_fuzz_integrators_agree_energy_never_grows_nothing_crashes(case: tuple[Robot, Surface]) -> None:
    robot, surface = case
    fast = simulate_righting(robot, surface, physical("fast"))
    ref = simulate_righting(robot, surface, physical("reference"))
    for result in (fast, ref):
        assert result.outcome in {"righted", "not_righted", "timeout"}
        assert result.impact_loss >= -1e-15 and result.lock_loss >= -1e-15, "an impact never adds energy"
        assert result.friction_work >= -1e-12
        assert abs(result.energy_residual) <= LEDGER, f"ledger residual {result.energy_residual:.3g} J"
    assert (fast.outcome, fast.reason) == (ref.outcome, ref.reason)
    if fast.righting_time is not None and ref.righting_time is not None:
        assert abs(fast.righting_time - ref.righting_time) <= 1e-4


def test_a_tail_stalled_on_the_motor_kink_while_the_robot_slides_to_rest_is_no_zeno() -> None:
    """Found by the fuzz test above: a weak motor (15 mN m) whose tail stalls at zero relative speed --
    the kink of eq. (19) -- with the relative acceleration zero while the legs and the tail slide to
    rest. The kink event, oriented by rounding, fired again at the same instant until the compiled
    integrator ran out of switches (``too_many_switches``) while the reference escaped to ``stalled``.
    With the kink's hysteresis (:func:`~tailright.physics.kernels.motor_kink_offset`) both stall."""
    robot = with_parts(
        load_robot("velociroach"), motor__stall_torque=0.015, motor__no_load_speed=30.0, tail__length=0.07
    )
    surface = Surface(name="fuzz", mu_body=0.953125, mu_tail=0.2734375, slope=0.0625)
    fast = simulate_righting(robot, surface, physical("fast"))
    ref = simulate_righting(robot, surface, physical("reference"))
    for result in (fast, ref):
        # the motor stalls before the swing ends, with the robot on its legs and tail tip: at rest upright
        assert (result.outcome, result.reason) == ("righted", None)
        assert result.lock_time is None and result.decided_time == result.settle_time
        assert result.switches < 0.5 * physical().max_switches
        stuck = [e for e in result.events if e.cause == "motor_kink"]
        times = [e.time for e in stuck]
        assert len(times) - len(set(times)) <= 2, "motor-kink events without progress"
    assert fast.final_time == pytest.approx(ref.final_time, abs=1e-6)


# ----------------------------------------------------------------------------- impacts in the supervisor


def _locked_upright(p: Parameters, drop_rate: float, spin: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A locked robot upright (theta_b = 180 deg) with both leg tips exactly on level ground, falling."""
    prm = parameter_vector(p)
    opt = option_vector(SimulationOptions(flight="physical"))
    table = np.zeros((kernels.N_CONTACTS, kernels.N_CONTACT_ROW))
    kernels.contact_table(prm, True, table)
    z = np.zeros(kernels.N_STATE)
    z[2] = math.pi
    z[3] = math.pi + 0.5 * math.pi  # the tail pointing straight up, locked
    z[1] = p.leg_height  # leg tips at (+-span/2, -leg_height) from the C.o.M., on the ground
    z[5] = -drop_rate
    z[4] = 0.05
    z[6] = z[7] = spin
    return prm, opt, table, z


def test_both_legs_landing_at_once_is_one_joint_impact() -> None:
    p = Parameters.from_profiles(load_robot("velociroach"), load_surface("wood"))
    prm, opt, table, z = _locked_upright(p, drop_rate=0.5, spin=0.0)
    hs = np.zeros(kernels.N_HYBRID)
    hs[kernels.H_LOCKED] = 1.0
    kin = np.zeros((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    kernels.contact_kinematics(prm, table, z, 2, kin)
    legs = (kernels.CONTACT_LEG_MINUS, kernels.CONTACT_LEG_PLUS)
    assert all(abs(kin[c, kernels.KIN_POS_N]) < 1e-12 for c in legs)
    before = kernels.mechanical_energy(prm, z)
    loss = hybrid.jump(prm, opt, table, z, hs, True)
    kernels.contact_kinematics(prm, table, z, 2, kin)
    for c in legs:  # both legs stop; no leg bounces, nothing spins up
        assert abs(kernels.gap_rate(kin, c, z)) <= 1e-9
    assert abs(z[6]) <= 1e-9 and abs(z[7] - z[6]) <= 1e-12
    assert loss >= 0 and kernels.mechanical_energy(prm, z) == pytest.approx(before - loss, abs=1e-15)
    # the same impact through the impact law directly: the normal impulses split between the legs
    m = np.zeros((4, 4))
    kernels.mass_matrix(prm, z, m)


@settings(max_examples=60, deadline=None)
@given(
    drop=st.floats(0.01, 2.0),
    spin=st.floats(-20.0, 20.0),
    slide=st.floats(-1.0, 1.0),
    mu=st.floats(0.0, 1.5),
)
def test_an_impact_never_adds_energy(drop: float, spin: float, slide: float, mu: float) -> None:
    """Random landings on the legs (one or both closing, sliding or not, spinning): the supervisor's impact
    step never raises the mechanical energy and leaves no contact approaching the ground."""
    p = dataclasses.replace(
        Parameters.from_profiles(load_robot("velociroach"), load_surface("wood")), mu_tail=mu, mu_body=mu
    )
    prm, opt, table, z = _locked_upright(p, drop_rate=drop, spin=spin)
    z[4] = slide
    hs = np.zeros(kernels.N_HYBRID)
    hs[kernels.H_LOCKED] = 1.0
    before = kernels.mechanical_energy(prm, z)
    loss = hybrid.jump(prm, opt, table, z, hs, True)
    assert not math.isnan(loss), "the plastic impact law has a consistent solution"
    assert loss >= -1e-15 and kernels.mechanical_energy(prm, z) <= before + 1e-15
    kin = np.zeros((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    kernels.contact_kinematics(prm, table, z, 2, kin)
    for c in (kernels.CONTACT_LEG_MINUS, kernels.CONTACT_LEG_PLUS):
        assert kernels.gap_rate(kin, c, z) >= -1e-9


def test_resolve_impact_matches_the_supervisor_on_two_legs() -> None:
    """The supervisor calls the one impact law: the same rows through the Python entry give the same jump."""
    p = Parameters.from_profiles(load_robot("velociroach"), load_surface("wood"))
    prm, opt, table, z = _locked_upright(p, drop_rate=0.7, spin=1.0)
    kin = np.zeros((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    kernels.contact_kinematics(prm, table, z, 2, kin)
    legs = [kernels.CONTACT_LEG_MINUS, kernels.CONTACT_LEG_PLUS]
    m = np.zeros((4, 4))
    kernels.mass_matrix(prm, z, m)
    normal = kin[legs][:, kernels.KIN_JAC_N0 : kernels.KIN_JAC_N3 + 1]
    tangent = kin[legs][:, kernels.KIN_JAC_T0 : kernels.KIN_JAC_T3 + 1]
    direct = resolve_impact(m, z[4:8], normal, tangent, p.mu_tail, bilateral_rows=np.array([0.0, 0.0, -1.0, 1.0]))
    hs = np.zeros(kernels.N_HYBRID)
    hs[kernels.H_LOCKED] = 1.0
    loss = hybrid.jump(prm, opt, table, z, hs, True)
    np.testing.assert_allclose(z[4:8], direct.velocity, rtol=1e-9, atol=1e-12)
    assert loss == pytest.approx(direct.energy_loss, rel=1e-9, abs=1e-15)


# ----------------------------------------------------------------------------- sweep rows


def test_sweep_batch_rows_carry_the_physical_columns(robot: Robot, wood: Surface) -> None:
    from tailright.io import columns_to_rows
    from tailright.sweep.models import MODELS
    from tailright.sweep.tables import rows_to_columns

    model = MODELS["terrestrial"]
    options = model.resolve_options({"flight": "physical"})
    points = [(robot, wood, options), (with_parts(robot, tail__pivot_y=0.01), wood, options)]
    batch = columns_to_rows(model.evaluate_batch(points))
    single = columns_to_rows(rows_to_columns([model.evaluate(*point) for point in points]))
    assert batch == single  # the compiled batch path builds the JSON's rows, cell for cell
    assert batch[0]["outcome"] == "righted" and batch[1]["reason"] == "over_rotated"
    columns = [name for name, _ in model.table_outputs([options])]
    assert set(columns) >= PHYSICAL_KEYS and set(batch[0]) == set(columns)
    paper = model.resolve_options({})
    assert not PHYSICAL_KEYS & {name for name, _ in model.table_outputs([paper])}
    assert not PHYSICAL_KEYS & set(model.evaluate_batch([(robot, wood, paper)]))
