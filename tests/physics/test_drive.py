"""The tail drive (issue 12): the DC motor and battery, the PID against its analytic step response,
the energy ledger on the electrical side, the controllers' outcome rules, fast against reference."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tailright.errors import ProfileError
from tailright.physics import kernels
from tailright.physics.api import simulate_righting
from tailright.physics.layout import Parameters, parameter_vector
from tailright.physics.motor import drive_of, motor_constants
from tailright.physics.options import SimulationOptions
from tailright.profiles.catalog import catalog
from tailright.profiles.load import load_battery, load_controller, load_robot, load_surface
from tailright.profiles.schema import Motor
from tailright.profiles.variants import with_component, with_parameters

TABLE_II = ("wood", "polystyrene", "tile", "low-pile-carpet", "high-pile-carpet", "fixed-rocks", "loose-rocks")


def _robot(controller: str | None = None, battery: str | None = None, **values: float):
    robot = load_robot("velociroach")
    if controller is not None:
        robot = with_component(robot, "controller", load_controller(controller))
    if battery is not None:
        robot = with_component(robot, "battery", load_battery(battery))
    if values:
        robot, _ = with_parameters(robot, load_surface("wood"), {k.replace("__", "."): v for k, v in values.items()})
    return robot


def _physical(robot, surface: str, solver: str = "fast", **options):
    s = load_surface(surface)
    slip = 0.125 if s.mu_tail >= 1 else 0.0  # the paper's starred rows
    options = SimulationOptions(flight="physical", solver=solver, initial_slip=slip, **options)
    return simulate_righting(robot, s, options)


# ------------------------------------------------------------------------------ motor and battery


def _drive_torque(prm: np.ndarray, relative_speed: float) -> tuple[float, np.ndarray]:
    z = np.zeros(kernels.N_STATE)
    z[7] = relative_speed
    hs = np.zeros(kernels.N_HYBRID)
    sol = np.zeros(kernels.N_SOLUTION)
    return kernels.drive(prm, z, hs, sol), sol


def _full_voltage_ideal(motor: Motor) -> np.ndarray:
    """Parameters of the velociroach with ``motor``, open-loop from the ideal source."""
    robot = dataclasses.replace(_robot("open-loop", "ideal"), motor=motor)
    return parameter_vector(Parameters.from_profiles(robot, load_surface("wood")))


def test_full_voltage_from_an_ideal_source_is_eq19s_line_for_every_catalog_motor() -> None:
    """At full voltage, no battery resistance and no current limit the DC motor is eq. (19)'s torque-speed
    line: the same numbers to 1e-15 of the stall torque, at every speed of the driving quadrant and beyond."""
    motors = [m for m in catalog() if m.stall_current_in_use is not None]
    assert len(motors) >= 20
    for motor in motors:
        prm = _full_voltage_ideal(motor)
        for fraction in np.linspace(-2.0, 0.0, 41):  # relative speed, the no-load speed at -1
            w = fraction * motor.no_load_speed
            torque, _ = _drive_torque(prm, w)
            line = kernels.motor_torque(w, motor.stall_torque, motor.no_load_speed)
            assert abs(torque - line) <= 1e-15 * motor.stall_torque, (motor.name, fraction, torque, line)


@settings(max_examples=200, deadline=None)
@given(
    stall_torque=st.floats(1e-3, 0.5),
    no_load_speed=st.floats(1.0, 2000.0),
    voltage=st.floats(1.0, 24.0),
    efficiency=st.floats(0.05, 1.0),
    fraction=st.floats(-3.0, 0.0),
)
def test_the_reduction_holds_for_any_datasheet(stall_torque, no_load_speed, voltage, efficiency, fraction) -> None:
    stall_current = stall_torque * no_load_speed / (voltage * efficiency)
    motor = Motor("m", stall_torque, no_load_speed, voltage, stall_current=stall_current)
    prm = _full_voltage_ideal(motor)
    w = fraction * no_load_speed
    torque, sol = _drive_torque(prm, w)
    assert abs(torque - kernels.motor_torque(w, stall_torque, no_load_speed)) <= 1e-14 * stall_torque
    assert sol[kernels.S_VOLTAGE] == voltage and sol[kernels.S_TERMINAL_VOLTAGE] == voltage


def test_motor_constants_from_the_figures() -> None:
    """R = V / i_s, k = tau_s / i_s, and the viscous drivetrain friction that gives the no-load speed."""
    paper = load_robot("velociroach").motor
    assert paper.stall_current is None and paper.assumed_stall_current == pytest.approx(0.925)
    c = motor_constants(paper)
    assert c.armature_resistance == pytest.approx(3.7 / 0.925)
    assert c.torque_constant == pytest.approx(0.0295 / 0.925)
    assert c.no_load_speed == pytest.approx(77.0, rel=1e-12)
    assert c.efficiency == pytest.approx(0.0295 * 77 / (3.7 * 0.925))  # 0.66
    assert c.drivetrain_damping > 0 and 0 < c.no_load_current < c.stall_current
    # a gearbox efficiency (the apparent one) stands in for an unknown stall current
    eta = dataclasses.replace(paper, assumed_stall_current=None, gearbox_efficiency=0.5)
    assert motor_constants(eta).stall_current == pytest.approx(0.0295 * 77 / (3.7 * 0.5))


def test_motor_constants_refuse_missing_or_impossible_figures() -> None:
    paper = load_robot("velociroach").motor
    with pytest.raises(ProfileError, match="stall current") as missing:
        motor_constants(dataclasses.replace(paper, assumed_stall_current=None))
    assert missing.value.key == "motor.stall_current"
    with pytest.raises(ProfileError, match="apparent efficiency") as weak:
        motor_constants(dataclasses.replace(paper, stall_current=0.1))  # 0.57 W out of 0.37 W in
    assert weak.value.key == "motor.stall_current"


def test_no_controller_and_no_battery_is_the_ideal_torque_law() -> None:
    prm = parameter_vector(Parameters.from_profiles(load_robot("velociroach"), load_surface("wood")))
    assert prm[kernels.P_ELECTRICAL] == 0.0 and prm[kernels.P_CONTROLLER] == 0.0
    assert drive_of(load_robot("velociroach")).electrical == 0.0


def test_battery_sag_and_current_limit() -> None:
    """The terminal voltage sags with the current (V_t = V_b - R_b i_b); the driver's limit holds the current."""
    robot = _robot("open-loop", "lipo-1s-300mah")
    prm = parameter_vector(Parameters.from_profiles(robot, load_surface("wood")))
    c = motor_constants(robot.motor)
    torque, sol = _drive_torque(prm, 0.0)  # stall: full duty, i = V_b / (R + R_b)
    stall = 3.7 / (c.armature_resistance + 0.3)
    assert sol[kernels.S_CURRENT] == pytest.approx(stall, rel=1e-14)
    assert sol[kernels.S_TERMINAL_VOLTAGE] == pytest.approx(3.7 - 0.3 * stall, rel=1e-14)
    assert -torque == pytest.approx(0.0295 * c.armature_resistance / (c.armature_resistance + 0.3), rel=1e-14)
    limited = dataclasses.replace(robot.controller, current_limit=0.5)
    limited_robot = dataclasses.replace(robot, controller=limited)
    prm = parameter_vector(Parameters.from_profiles(limited_robot, load_surface("wood")))
    for w in (0.0, -20.0, 10.0):
        _, sol = _drive_torque(prm, w)
        assert abs(sol[kernels.S_CURRENT]) <= 0.5 * (1 + 1e-12)
    result = _physical(dataclasses.replace(robot, controller=limited), "wood")
    assert result.peak_current <= 0.5 * (1 + 1e-9)


# ------------------------------------------------------------------------------ the PID, analytically


def _tail_alone(kp: float, ki: float, kd: float) -> tuple[np.ndarray, Motor]:
    """The paper robot with its body held (mass and inertia 1e9 times larger), no gravity, no contacts."""
    robot = _robot("swing", "ideal")
    robot = dataclasses.replace(robot, controller=dataclasses.replace(robot.controller, kp=kp, ki=ki, kd=kd))
    p = dataclasses.replace(
        Parameters.from_profiles(robot, load_surface("wood")),
        body_mass=robot.body.mass * 1e9,
        body_inertia=robot.body.inertia * 1e9,
        gravity=0.0,
    )
    return parameter_vector(p), robot.motor


@pytest.mark.parametrize("gains", [(40.0, 80.0, 0.3), (10.0, 20.0, 0.15), (40.0, 0.0, 0.0)])
def test_pid_matches_the_analytic_step_response_of_the_tail_alone(gains) -> None:
    """Body held, tail in the air: the closed loop of the DC motor and the PID is linear while the voltage stays
    below the battery's (a 2 deg step): J e'' = -(k/R)(kp e + ki I + kd e') - (k^2/R + b) e', I' = e, with
    J = J_t + m_t l_G,t^2 about the pivot. Its solution, exp(A t) x0, against the kernels integrated by scipy."""
    from scipy.integrate import solve_ivp
    from scipy.linalg import expm

    kp, ki, kd = gains
    prm, motor = _tail_alone(kp, ki, kd)
    c = motor_constants(motor)
    r, k, b = c.armature_resistance, c.torque_constant, c.drivetrain_damping
    inertia = prm[kernels.P_TAIL_INERTIA] + prm[kernels.P_TAIL_MASS] * prm[kernels.P_TAIL_COM_DISTANCE] ** 2
    g = k / r  # torque per volt
    a = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, 0.0]])  # x = (I, e, e')
    a[2] = [-g * ki / inertia, -g * kp / inertia, -(g * kd + k * k / r + b) / inertia]
    step = math.radians(2.0)
    x0 = np.array([0.0, step, 0.0])

    table = np.zeros((kernels.N_CONTACTS, kernels.N_CONTACT_ROW))
    kernels.contact_table(prm, False, table)
    modes = np.full(kernels.N_CONTACTS, kernels.OFF, dtype=np.int64)
    hs = np.zeros(kernels.N_HYBRID)
    hs[kernels.H_REFERENCE] = -step  # the tail starts at 0 relative to the body: e(0) = step
    z0 = np.zeros(kernels.N_STATE)
    z0[1] = 1.0  # in the air
    kin = np.empty((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    sol = np.empty(kernels.N_SOLUTION)
    work_a = np.empty((kernels.N_UNKNOWNS, kernels.N_UNKNOWNS))
    work_b = np.empty(kernels.N_UNKNOWNS)
    dz = np.empty(kernels.N_STATE)

    def rhs(_t: float, z: np.ndarray) -> np.ndarray:
        kernels.evaluate(prm, table, modes, np.ascontiguousarray(z), hs, kin, sol, work_a, work_b, dz)
        assert abs(sol[kernels.S_VOLTAGE]) < 3.7  # linear: the clamp never acts
        return dz.copy()

    times = np.linspace(0.0, 0.15, 61)
    run = solve_ivp(rhs, (0.0, 0.15), z0, method="DOP853", rtol=1e-12, atol=1e-15, t_eval=times)
    assert run.success
    for t, z in zip(run.t, run.y.T, strict=True):
        analytic = expm(a * t) @ x0
        error = (z[3] - z[2]) - hs[kernels.H_REFERENCE]
        # the body moves by J_tail / J_body ~ 2e-13 of the tail: far below this tolerance
        assert error == pytest.approx(analytic[1], abs=1e-8 * step), f"t = {t * 1e3:.1f} ms"
        if ki > 0:  # without an integral gain the kernel does not integrate the error
            assert z[kernels.Z_PID_INTEGRAL] == pytest.approx(analytic[0], abs=1e-8 * step)
    if (kp, ki, kd) == (40.0, 80.0, 0.3):  # the shipped gains: the documented design point
        omega = math.sqrt(g * kp / inertia)
        zeta = (g * kd + k * k / r + b) / (2.0 * inertia * omega)
        assert omega == pytest.approx(153, abs=1) and zeta == pytest.approx(0.66, abs=0.01)


def test_shipped_gains_are_one_set_for_both_pid_controllers() -> None:
    swing, reflex = load_controller("swing"), load_controller("reflex")
    assert (swing.kp, swing.ki, swing.kd, swing.tolerance) == (reflex.kp, reflex.ki, reflex.kd, reflex.tolerance)


# ------------------------------------------------------------------------------ ledger, outcomes, integrators


@pytest.mark.parametrize("surface", TABLE_II)
def test_swing_rights_every_table_ii_surface_and_the_ledger_closes(surface: str) -> None:
    result = _physical(_robot("swing"), surface)
    assert result.outcome == "righted", result.reason
    assert result.attempts == 1 and result.lock_time is None  # the PID holds; nothing locks
    assert result.hold_time is not None and result.decided_time >= result.hold_time
    assert abs(result.energy_residual) <= 1e-9, "motor - friction - impacts = dE"
    assert abs(result.electrical_residual) <= 1e-9, "battery = Joule + drivetrain + motor work"
    assert result.joule_loss > 0 and result.drivetrain_loss > 0 and result.battery_energy > result.motor_work
    assert result.min_terminal_voltage < 3.7  # the LiPo sags under load


def test_open_loop_from_the_ideal_battery_equals_the_ideal_torque_law() -> None:
    """The electrical model at full voltage from the ideal source is the core issue's physical maneuver."""
    ideal = _physical(load_robot("velociroach"), "wood")
    electrical = _physical(_robot("open-loop", "ideal"), "wood")
    assert [(e.cause, e.after) for e in electrical.events] == [(e.cause, e.after) for e in ideal.events]
    for key in ("righting_time", "lock_time", "decided_time", "settle_time"):
        assert getattr(electrical, key) == pytest.approx(getattr(ideal, key), abs=1e-9), key
    assert electrical.motor_work == pytest.approx(ideal.motor_work, rel=1e-7)
    assert ideal.battery_energy is None and electrical.battery_energy > electrical.motor_work
    assert abs(electrical.electrical_residual) <= 1e-12


def test_battery_sag_slows_the_open_loop_swing() -> None:
    ideal = _physical(_robot("open-loop", "ideal"), "wood")
    lipo = _physical(_robot("open-loop", "lipo-1s-300mah"), "wood")
    assert lipo.outcome == "righted" and lipo.righting_time > ideal.righting_time + 5e-3
    assert lipo.min_terminal_voltage == pytest.approx(3.7 - 0.3 * lipo.peak_current, rel=1e-9)


@pytest.mark.parametrize(
    ("controller", "surface", "values"),
    [
        ("swing", "wood", {}),
        ("swing", "high-pile-carpet", {}),
        ("reflex", "wood", {}),
        ("reflex", "wood", {"motor__stall_torque": 0.022}),
        ("open-loop", "tile", {}),
    ],
)
def test_fast_and_reference_integrators_agree_with_each_controller(controller, surface, values) -> None:
    battery = "lipo-1s-300mah" if controller == "open-loop" else None
    robot = _robot(controller, battery, **values)
    fast, reference = _physical(robot, surface), _physical(robot, surface, "reference")
    assert (fast.outcome, fast.reason, fast.attempts) == (reference.outcome, reference.reason, reference.attempts)
    for key in ("righting_time", "hold_time", "lock_time", "decided_time"):
        a, b = getattr(fast, key), getattr(reference, key)
        assert (a is None) == (b is None), key
        if a is not None:
            assert a == pytest.approx(b, abs=1e-4), f"{key}: {a * 1e3} vs {b * 1e3} ms"
    decided = fast.decided_time if fast.decided_time is not None else math.inf
    if fast.attempts == 1:
        early = [(e.cause, e.after) for e in fast.events if e.time <= decided]
        assert early == [(e.cause, e.after) for e in reference.events[: len(early)]], "same events to the decision"
    else:  # several swings: a grazing re-touch between them may be an impact for one integrator only
        phases = ("reference", "upright", "inverted", "hold", "decided")
        a = [(e.after, e.time) for e in fast.events if e.after in phases]
        b = [(e.after, e.time) for e in reference.events if e.after in phases]
        assert [x for x, _ in a] == [x for x, _ in b]
        assert [t for _, t in a] == pytest.approx([t for _, t in b], abs=1e-4)
    for r in (fast, reference):
        assert abs(r.energy_residual) <= 1e-9 and abs(r.electrical_residual) <= 1e-9


def test_reflex_swings_again_after_a_failed_swing() -> None:
    """A borderline motor (22 mN m): the reflex's first swing (its first half period, 0.2 s) ends with the robot
    still inverted, the reference steps to the other target and the reflex swings again until it rights."""
    result = _physical(_robot("reflex", motor__stall_torque=0.022), "wood")
    assert result.outcome == "righted" and result.attempts >= 2
    steps = [e.time for e in result.events if e.after == "reference"]
    assert steps[0] == pytest.approx(0.2) and result.decided_time > steps[0]
    assert abs(result.energy_residual) <= 1e-9 and abs(result.electrical_residual) <= 1e-9
    # the swing controller has no time limit on its one push: this motor rights with it, slowly
    single = _physical(_robot("swing", motor__stall_torque=0.022), "wood")
    assert single.outcome == "righted" and single.attempts == 1 and single.righting_time > 0.3


def test_reflex_runs_out_of_attempts_when_no_swing_can_right() -> None:
    result = _physical(_robot("reflex", motor__stall_torque=0.014), "wood", max_time=1.0)
    assert (result.outcome, result.reason) == ("not_righted", "out_of_attempts")
    assert result.attempts == 5  # one swing every half period of 0.4 s within 1 s
    assert [e.after for e in result.events].count("reference") == 4


def test_reflex_needs_the_physical_maneuver() -> None:
    with pytest.raises(ValueError, match="physical"):
        simulate_righting(_robot("reflex"), load_surface("wood"), SimulationOptions(flight="paper"))


def test_hold_and_withdraw_events() -> None:
    """With a PID the swing's end slot is the hold (e^2 - tol^2 entering, its negative leaving), and once decided
    with the tail held (not locked) the decision slot watches the energy coming back over a barrier."""
    robot = _robot("swing")
    prm = parameter_vector(Parameters.from_profiles(robot, load_surface("wood")))
    table = np.zeros((kernels.N_CONTACTS, kernels.N_CONTACT_ROW))
    kernels.contact_table(prm, True, table)
    z = np.zeros(kernels.N_STATE)
    kernels.initial_state(prm, 0.0, False, z)
    hs = np.zeros(kernels.N_HYBRID)
    hs[kernels.H_REGION_LO], hs[kernels.H_REGION_HI] = -1.0, 1.0
    hs[kernels.H_SWING_TARGET] = np.inf
    tol = robot.controller.tolerance
    hs[kernels.H_REFERENCE] = (z[3] - z[2]) - 2 * tol  # the tail 2 tol short of its target
    modes = np.full(kernels.N_CONTACTS, kernels.OFF, dtype=np.int64)
    kin = np.empty((kernels.N_CONTACTS, kernels.N_KINEMATICS))
    sol = np.zeros(kernels.N_SOLUTION)
    kernels.contact_kinematics(prm, table, z, 0, kin)
    out = np.ones(kernels.N_EVENTS)
    kinds = np.zeros(3 * kernels.N_CONTACTS, dtype=np.int64)
    opt = np.zeros(kernels.N_OPTIONS)

    def values() -> np.ndarray:
        kernels.event_values(prm, table, modes, z, kin, sol, hs, opt, out, kinds)
        return out.copy()

    assert values()[kernels.EV_SWING_END] == pytest.approx(3.0)  # (e^2 - tol^2) / tol^2, e = 2 tol: fires entering
    hs[kernels.H_REFERENCE] = (z[3] - z[2]) - 0.5 * tol  # inside, e = tol / 2
    hs[kernels.H_HOLDING] = 1.0
    assert values()[kernels.EV_SWING_END] == pytest.approx(0.75)  # (tol^2 - e^2) / tol^2: fires leaving
    energy = kernels.mechanical_energy(prm, z)
    hs[kernels.H_NEAR_BARRIER], hs[kernels.H_FAR_BARRIER] = energy + 1e-3, energy + 2e-3
    scale = (prm[kernels.P_BODY_MASS] + prm[kernels.P_TAIL_MASS]) * prm[kernels.P_GRAVITY] * prm[kernels.P_TAIL_LENGTH]
    assert values()[kernels.EV_DECIDED] == pytest.approx(-1e-3 / scale)  # held, E below both: decided now
    hs[kernels.H_DECISION] = 1.0
    hs[kernels.H_BASINS] = 1.0
    assert values()[kernels.EV_DECIDED] == pytest.approx(1e-3 / scale)  # decided: fires if E climbs back over
    hs[kernels.H_LOCKED] = 1.0  # the open-loop lock: the motor does no work, nothing to watch
    assert values()[kernels.EV_DECIDED] == 1.0
