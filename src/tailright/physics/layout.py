"""The one declaration of every flat layout the compiled physics core uses.

The compiled kernels (:mod:`tailright.physics.kernels`, :mod:`~tailright.physics.integrate`,
:mod:`~tailright.physics.hybrid`) work on flat float arrays, as MuJoCo's ``mjModel``/``mjData``
do. What each slot of those arrays means is declared here, once:

* :class:`Parameters` -- the model's parameters; its field order *is* the parameter vector;
* :data:`OPTIONS` -- the solver option vector;
* :data:`RESULTS` -- the result vector of one maneuver;
* :data:`CONTACTS` -- the contacts (a geometry kind and a friction coefficient each), and from
  them the contact-state, force and event-slot layouts;
* :data:`REASONS` and :data:`LABELS` -- the codes of failure reasons and of the special
  "before"/"after" entries of the event log;
* :data:`HYBRID`, :data:`STATS`, :data:`EVENT_LOG` -- the supervisor's state, the force statistics, the
  event log; :data:`WORKSPACE` -- the compiled integrator's scratch (one buffer, ``mjData``-style).

Packing (:func:`parameter_vector`), decoding (:mod:`tailright.physics.decode`), JSON keys
and table columns all follow from these tuples. numba freezes module globals when it compiles
and its on-disk cache only watches the file a function is defined in, so the integer constants
are *generated into* :mod:`tailright.physics.kernels.constants` as literals, and each compiled
module that calls into another carries the digest of the sources it depends on, so editing a kernel
invalidates the cache of its callers too (the generator: :mod:`tailright.physics.codegen`,
``python -m tailright.physics.codegen`` rewrites the blocks). ``tests/physics/test_layout.py`` fails when
a block is stale.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from tailright.profiles.schema import GRAVITY

if TYPE_CHECKING:
    from tailright.profiles.schema import Robot, Surface


@dataclass(frozen=True)
class Parameters:
    """The model's parameters as SI floats (Table I symbols, spelled out); field order = vector order."""

    body_mass: float
    body_inertia: float
    tail_mass: float
    tail_inertia: float
    tail_length: float
    tail_com_distance: float
    major_radius: float
    minor_radius: float
    shell_offset: float
    stall_torque: float
    no_load_speed: float
    mu_body: float
    mu_tail: float
    gravity: float = GRAVITY
    slope: float = 0.0
    """Ground slope alpha (rad): gravity in the ground frame is g (sin alpha, -cos alpha)."""
    roughness: float = 0.0
    """RMS height sigma of the rough ground under the point contacts (m; 0: the flat mean plane, the paper's)."""
    roughness_length: float = 0.0
    """Correlation length l of the rough ground (m): its covariance is sigma^2 exp(-r^2 / (2 l^2))."""
    terrain_seed: float = 0.0
    """Seed of the rough ground's profile (a whole number, :func:`terrain_coefficients`)."""
    terrain_mirror: float = 0.0
    """1: the profile mirrored, h(-x) (the downhill roll, :func:`tailright.physics.api.mirrored`)."""
    pivot_x: float = 0.0
    """Tail pivot, body-frame offset from the body C.o.M. along E1 at theta_b = 0 (m)."""
    pivot_y: float = 0.0
    """Tail pivot, body-frame offset from the body C.o.M. along E2 at theta_b = 0 (m)."""
    leg_span: float = math.nan
    """Distance between the leg tips, body points (-leg_span/2, leg_height) and (+leg_span/2, leg_height)
    (m). No default here: the robot's body profile has it (``Body.leg_tip_span``: Table I's width unless
    given), and :func:`Parameters.from_profiles` takes it from there."""
    leg_height: float = math.nan
    """Leg-tip height above the body C.o.M. in the body frame (m; ``Body.leg_tip_height``, half Table I's
    height unless given)."""
    # the tail's drive (:mod:`tailright.physics.motor`); the defaults are eq. (19) itself
    electrical: float = 0.0
    """1: the electrical model (DC motor, gearbox, battery, controller); 0: the paper's torque law, eq. (19)."""
    controller: float = 0.0
    """Controller code (index of ``profiles.schema.CONTROLLER_KINDS``: 0 open-loop, 1 swing, 2 reflex)."""
    supply_voltage: float = 0.0
    """Battery open-circuit voltage V_b (V)."""
    battery_resistance: float = 0.0
    """Battery (and driver) series resistance R_b (ohm)."""
    armature_resistance: float = 0.0
    """Motor armature resistance R (ohm)."""
    torque_constant: float = 0.0
    """Torque constant at the output shaft, k = N k_m (N m/A = V s/rad)."""
    drivetrain_damping: float = 0.0
    """Viscous friction of the gearbox and motor at the output shaft, b (N m s/rad)."""
    current_limit: float = math.inf
    """The driver's current limit (A; inf: none)."""
    kp: float = 0.0
    """PID proportional gain (V/rad)."""
    ki: float = 0.0
    """PID integral gain (V/(rad s))."""
    kd: float = 0.0
    """PID derivative gain (V s/rad)."""
    tolerance: float = 0.0
    """The tail is at its target within this angle (rad)."""
    reflex_period: float = 0.0
    """The reflex's swing period T (s)."""
    reflex_amplitude: float = 0.0
    """The reflex's swing amplitude about its centre (rad)."""
    reflex_centre: float = 0.0
    """The reflex's centre, clockwise from the tail's initial angle relative to the body (rad)."""

    @classmethod
    def from_profiles(cls, robot: Robot, surface: Surface) -> Parameters:
        """Collect the parameters of a robot on a surface (its drive: :func:`tailright.physics.motor.drive_of`)."""
        return cls(**robot_parameters(robot), **surface_parameters(surface))

    @property
    def total_mass(self) -> float:
        """m = m_b + m_t."""
        return self.body_mass + self.tail_mass

    @property
    def weight(self) -> float:
        """m g, the unit of reported contact forces."""
        return self.total_mass * self.gravity


def robot_parameters(robot: Robot) -> dict[str, float]:
    """The fields of :class:`Parameters` that the robot gives: body, tail, shell, motor, legs and its drive
    (:func:`tailright.physics.motor.drive_of`)."""
    from tailright.physics.motor import drive_of

    drive = drive_of(robot)
    return {
        **{field.name: getattr(drive, field.name) for field in dataclasses.fields(drive)},
        "body_mass": robot.body.mass,
        "body_inertia": robot.body.inertia,
        "tail_mass": robot.tail.mass,
        "tail_inertia": robot.tail.inertia,
        "tail_length": robot.tail.length,
        "tail_com_distance": robot.tail.com_distance,
        "major_radius": robot.shell.major_radius,
        "minor_radius": robot.shell.minor_radius,
        "shell_offset": robot.shell.offset,
        "stall_torque": robot.motor.stall_torque,
        "no_load_speed": robot.motor.no_load_speed,
        "pivot_x": robot.tail.pivot_x,
        "pivot_y": robot.tail.pivot_y,
        "leg_span": robot.body.leg_tip_span,
        "leg_height": robot.body.leg_tip_height,
    }


SURFACE_FIELDS: tuple[str, ...] = ("mu_body", "mu_tail", "slope", "roughness", "roughness_length", "terrain_seed")
"""The fields of :class:`Parameters` a surface gives (:func:`surface_parameters`: the Surface's attributes of
the same names)."""


def surface_parameters(surface: Surface) -> dict[str, float]:
    """The fields of :class:`Parameters` that the surface gives: friction, slope and the rough ground."""
    return {name: getattr(surface, name) for name in SURFACE_FIELDS}


PARAMETERS: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(Parameters))
"""The parameter vector, in order (then the rough ground's :data:`TERRAIN_MODES` wavenumbers and phases)."""

TERRAIN_MODES = 32
"""Random Fourier features of the rough ground's profile (:func:`terrain_coefficients`): the parameter
vector ends with their wavenumbers, then their phases."""

_SURFACE_COLUMNS = np.array(
    [
        PARAMETERS.index(name)
        for name in ("mu_body", "mu_tail", "slope", "roughness", "roughness_length", "terrain_seed")
    ]
    + list(range(len(PARAMETERS), len(PARAMETERS) + 2 * TERRAIN_MODES))
)
"""The columns of the parameter vector a surface sets (:func:`surface_parameters` and the rough ground's
coefficients): :func:`profile_matrix` gathers them per surface."""

OPTIONS: tuple[str, ...] = (
    "flight",  # 0 paper, 1 ballistic, 2 physical (FLIGHT_MODELS order)
    "initial_slip",
    "rtol",
    "atol",
    "max_step",
    "max_time",
    "max_switches",
    "tol_force",
    "tol_velocity",
    "tol_gap",
    "tol_acceleration",
    "tol_lookahead",
    "swing_angle",
    "max_steps",
    "until",
)
"""The option vector, in order (``tol_*``: the zero thresholds of :class:`Tolerances`; ``max_steps``: the
accepted integration steps of one maneuver at most, over all its segments; ``until``: the index of
:data:`UNTIL` -- where the physical maneuver stops)."""

UNTIL: tuple[str, ...] = ("decided", "rest", "outcome")
"""Where a physical maneuver stops: ``decided`` -- as soon as a not-righted outcome is proved (a righted one
is always followed to rest: its settle time); ``rest`` -- always integrated on to rest (or the time limit), the
outcome read off the robot's final state; ``outcome`` -- as soon as the outcome is proved, a righted one too
(once the tail is locked, the energy below both barriers in a certain basin, and the body past 180 deg: the
righting time known). Under ``outcome`` a righted run has no settle time, and its totals (impacts, losses,
work, travel, final time) cover the run up to the decision. Codes: the index (``opt[O_UNTIL]``)."""

FLIGHT_MODELS: tuple[str, ...] = ("paper", "ballistic", "physical")
"""``paper``: the contact phase ends when the shell lifts, then constant rates to 180 deg (the paper's
numbers); ``ballistic``: every contact followed until lost, then free flight, ending at 180 deg or at
the first touchdown; ``physical``: the whole maneuver -- impacts, the tail lock, landing, the outcome."""

OUTCOMES: tuple[str | None, ...] = (None, "righted", "not_righted", "timeout")
"""Outcome codes of the physical maneuver (index = code); 0 under the paper's and the ballistic flight."""

RESULTS: tuple[str, ...] = (
    "righted",
    "righting_time",
    "reason",
    "contact_end_time",
    "shell_liftoff_time",
    "body_angle_at_contact_end",
    "body_normal_peak",
    "body_normal_peak_time",
    "body_tangential_min",
    "body_tangential_max",
    "tail_normal_min",
    "tail_normal_max",
    "tail_tangential_min",
    "tail_tangential_max",
    "motor_work",
    "friction_work",
    "energy_change",
    "switches",
    "final_time",
    "n_events",
    "consistent_mask",
    "steps",
    "outcome",
    "decided_time",
    "settle_time",
    "lock_time",
    "impacts",
    "impact_loss",
    "lock_loss",
    "attempts",
    "battery_energy",
    "joule_loss",
    "drivetrain_loss",
    "peak_current",
    "min_terminal_voltage",
    "hold_time",
    "hold_work",
    "first_180_time",
    "turns",
    "travel",
)
"""The result vector of one maneuver, in order (SI; forces in weights; NaN = none). ``righting_time`` is
the first time at 180 deg of a run that rights (NaN otherwise, under the physical maneuver);
``first_180_time`` that crossing in every run; ``turns`` the whole turns of the final orientation beyond its
basin's first (:func:`tailright.physics.outcome.turns_of`); ``travel`` the body C.o.M.'s displacement along
the ground, start to end (m)."""

REASONS: tuple[str | None, ...] = (
    None,
    "stalled",
    "timeout",
    "inconsistent_contact",
    "ambiguous_contact",
    "too_many_switches",
    "shell_touchdown",
    "tail_touchdown",
    "lifted_without_rotation",
    "impact",
    "integration_failed",
    "over_rotated",
    "fell_back",
    "inconsistent_impact",
    "out_of_attempts",
    "too_many_steps",
    "propped",
    "tumbling",
)
"""Reason codes (index = code); 0 is no failure."""

LABELS: tuple[str, ...] = (
    "righted",
    "impact",
    "inconsistent_contact",
    "ambiguous_contact",
    "shell_touchdown",
    "tail_touchdown",
    "rest",
    "flight (constant rates)",
    "lock",
    "decided",
    "settled",
    "hold",
    "release",
    "undecided",
    "reference",
    "upright",
    "inverted",
)
"""Special entries of the event log's before/after columns; label i has code -(i + 1) (modes are >= 0)."""

CONTACT_KINDS: tuple[str, ...] = ("shell", "body_point", "tail_point", "disabled")
"""Contact geometries: the shell's support function, a point fixed in the body, a point fixed in the tail;
``disabled``: a row every loop skips (the legs under the paper's and the ballistic flight, which end at
180 deg, before a leg can touch)."""

CONTACTS: tuple[tuple[str, str, str], ...] = (
    ("body", "shell", "mu_body"),
    ("tail", "tail_point", "mu_tail"),
    ("leg_minus", "body_point", "mu_tail"),
    ("leg_plus", "body_point", "mu_tail"),
)
"""(name, geometry kind, friction coefficient) of every contact, in order. The name prefixes its
event causes (``body_normal``, ``tail_cone_pos``); the geometry data of each row is built from
the parameters by :func:`tailright.physics.kernels.contact_table`."""

CONTACT_STATES: tuple[tuple[str, int], ...] = (("stick", 0), ("slide_pos", 1), ("slide_neg", -1), ("off", 2))
"""Contact states and their codes, in the order the mode selection enumerates them."""

EVENT_SLOTS_PER_CONTACT = 3
"""Per contact: 0 normal force / touchdown / separation, 1 cone (+) / slip stops, 2 cone (-)."""

GLOBAL_EVENTS: tuple[str, ...] = (
    "body_90",
    "righted",
    "motor_kink",
    "swing_end",
    "decided",
    "far_balance",
    "reference_step",
    "orientation",
    "windup",
)
"""Events after the contact slots: the shell's lowest point changes (arc <-> edge at 90 deg; in the
physical maneuver also edge <-> edge at 180 deg and edge <-> arc at 270 deg), body at 180 deg, motor
torque-speed kink (zero relative speed), the tail's swing completed (the lock; with a PID: the tail
entering or leaving its target's tolerance, the hold), the energy below both barriers (the outcome
decided; once decided with a PID hold: back above one, the decision withdrawn), the body past the far
balance angle (over-rotation), the reflex's next reference step (a time), the robot turning
upright or inverted (the reflex's switch between swinging and holding), and the PID's anti-windup
surface (the command reaching a saturation limit; once the integral slides on it, the sliding mode's
consistency: docs/guide/drive.md)."""

CONTACT_ROW: tuple[str, ...] = ("kind", "mu", "a", "b", "terrain")
"""A contact table row: geometry kind, friction coefficient, two geometry numbers (a body-frame
offset for a body point; the distance along the tail for a tail point), and 1 when the point
contact meets the rough ground's profile instead of the mean plane (``terrain``)."""

KINEMATICS: tuple[str, ...] = (
    "pos_t",
    "pos_n",
    "jac_t0",
    "jac_t1",
    "jac_t2",
    "jac_t3",
    "jac_n0",
    "jac_n1",
    "jac_n2",
    "jac_n3",
    "bias_t",
    "bias_n",
)
"""Per contact at a state: contact point position (tangential E1, normal E2 = the gap), the
rows of its Jacobian (velocity = J q_dot), and J_dot q_dot (acceleration = J q_ddot + bias)."""


HYBRID: tuple[str, ...] = (
    "time",
    "edge",
    "cause",
    "cause_state",
    "before",
    "reason",
    "switches",
    "righting_time",
    "contact_end_time",
    "angle_at_contact_end",
    "rate_at_contact_end",
    "shell_liftoff_time",
    "n_events",
    "kink_sign",
    "step",
    "steps",
    "consistent_mask",
    "region_lo",
    "region_hi",
    "locked",
    "swing_target",
    "lock_time",
    "lock_loss",
    "impacts",
    "impact_loss",
    "near_angle",
    "far_angle",
    "near_barrier",
    "far_barrier",
    "passed_far",
    "decision",
    "decided_time",
    "settle_time",
    "righting_open",
    "holding",
    "basins",
    "reference",
    "attempts",
    "swinging",
    "next_step",
    "target",
    "inverted",
    "hold_time",
    "hold_start_work",
    "kink_offset",
    "windup",
    "windup_side",
    "upright_certain",
    "inverted_certain",
    "deferred",
)
"""The hybrid supervisor's state between continuous phases (besides the mode, the event log and the
force statistics): what caused the last switch and from which mode, the bookkeeping of the maneuver.
``edge`` is the shell region of the segment (0 the arc, 1 the edge (-r_w, -h_c), 2 the edge (+r_w, -h_c))
and ``region_lo``/``region_hi`` its body-angle bounds; ``locked``, ``swing_target``, the balance angles
and barriers (computed at the lock), ``passed_far`` and ``decision`` (outcome.decide's code) are the
physical maneuver's. The drive's: ``holding`` (the PID's tail within tolerance of its
target, the lock's part), ``basins`` (balance angles and barriers known: at the lock or the hold),
``reference`` (the PID's target, tail angle relative to the body), ``attempts`` (swings started), the
reflex's ``swinging`` (1 while inverted), ``next_step`` (time of its next reference step), ``target``
(0/1, which of its two targets) and ``inverted``, ``hold_time`` (when the hold began) and
``hold_start_work`` (the motor work then: the hold's own work is the rest), ``windup`` (+1/-1: the PID's
integral slides on the anti-windup surface at the upper/lower saturation limit, 0: it does not) and
``windup_side`` (the side of that surface the segment lies on, the event's orientation);
``upright_certain``/``inverted_certain`` (1: a robot held in that basin can only come to rest in it as
``righted``/``fell_back``-or-``over_rotated``, :func:`tailright.physics.outcome.basins_certain`) and
``deferred`` (1: the energy is below the barriers but the basin's verdict is not certain, or the ground is
sloped: the outcome waits for rest). The
kernels read the segment's fields (region, kink sign, lock, event targets, the reference) from this
array."""

STATS: tuple[str, ...] = (
    "body_normal_peak",
    "body_normal_peak_time",
    "body_tangential_min",
    "body_tangential_max",
    "tail_normal_min",
    "tail_normal_max",
    "tail_tangential_min",
    "tail_tangential_max",
    "tail_sampled",
    "peak_current",
    "min_terminal_voltage",
)
"""Force statistics folded over the samples of a maneuver (forces in weights), and the drive's peak
motor current and lowest battery terminal voltage (electrical model)."""

DRIVE_STATE: tuple[str, ...] = ("battery_energy", "joule_loss", "drivetrain_loss", "pid_integral", "clock")
"""State entries of the electrical model, after the mechanical ones (integrated only when it runs): the
battery's energy, the Joule losses (winding and battery), the drivetrain losses (gearbox and motor
friction), the PID's integral of the angle error (rad s), and the time (for the reflex's time events)."""

DRIVE_SOLUTION: tuple[str, ...] = (
    "voltage",
    "current",
    "terminal_voltage",
    "battery_current",
    "battery_power",
    "joule_power",
    "drivetrain_power",
    "integral_rate",
)
"""Entries of a mode solution after the motor torque (electrical model): motor voltage, motor current,
battery terminal voltage and current, the powers of the ledger, and the PID integral's rate."""

EVENT_LOG: tuple[str, ...] = ("time", "cause", "cause_state", "before", "after")
"""A row of the event log: time, cause (event slot, -1 start), the state the cause's contact had in the
mode it ended, the mode (code) or label before, and after."""


WORKSPACE: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("kinematics", ("N_CONTACTS", "N_KINEMATICS"), "the contacts' kinematics of the last evaluation"),
    ("solution", ("N_SOLUTION",), "the mode's solution at the step's start and at its stages"),
    ("solution_new", ("N_SOLUTION",), "the mode's solution at the step's end"),
    ("solution_mid", ("N_SOLUTION",), "the mode's solution at a dense-output point (midpoint, root search)"),
    ("system", ("N_UNKNOWNS", "N_UNKNOWNS"), "the mode's augmented linear system"),
    ("rhs", ("N_UNKNOWNS",), "its right-hand side"),
    ("stages", ("7", "N_STATE"), "the Dormand-Prince stages k_1 .. k_7"),
    ("stage_state", ("N_STATE",), "the state at a stage (and at the midpoint)"),
    ("state_new", ("N_STATE",), "the state at the step's end"),
    ("state_root", ("N_STATE",), "the dense output at a root-search point"),
    ("derivative", ("N_STATE",), "the right-hand side at a dense-output point"),
    ("stage_derivative", ("N_STATE",), "the right-hand side at a stage"),
    ("dense", ("N_STATE", "4"), "the dense-output coefficients K^T P"),
    ("events_old", ("N_EVENTS",), "the event values at the step's start (shifted)"),
    ("events_new", ("N_EVENTS",), "the event values at the step's end (unshifted)"),
    ("events_probe", ("N_EVENTS",), "the event values at a dense-output point (unshifted)"),
    ("events_shift", ("N_EVENTS",), "each event function's shift: its value at the segment start when negative"),
    ("events_start", ("N_EVENTS",), "the event values at the segment start (unshifted)"),
)
"""The compiled integrator's scratch, one flat float buffer per segment (MuJoCo's ``mjData`` arena): each entry
is ``(name, shape, meaning)``; its offset is the generated constant ``W_<NAME>`` and the buffer's length is
``N_WORKSPACE``. The integrator takes views of it by these offsets (:func:`tailright.physics.kernels.vector_view`,
:func:`~tailright.physics.kernels.matrix_view`) instead of one argument per array."""


def _sizes() -> dict[str, int]:
    """The sizes the workspace's shapes are written in (the generated ``N_*`` constants)."""
    return {
        "N_CONTACTS": len(CONTACTS),
        "N_KINEMATICS": len(KINEMATICS),
        "N_SOLUTION": 4 + 2 * len(CONTACTS) + 1 + len(DRIVE_SOLUTION),
        "N_UNKNOWNS": 4 + 2 * len(CONTACTS) + 1,
        "N_STATE": 8 + 1 + len(CONTACTS) + len(DRIVE_STATE),
        "N_EVENTS": EVENT_SLOTS_PER_CONTACT * len(CONTACTS) + len(GLOBAL_EVENTS),
    }


def workspace_offsets() -> tuple[dict[str, int], int]:
    """Offset of each :data:`WORKSPACE` entry, and the buffer's length."""
    sizes = _sizes()
    offsets: dict[str, int] = {}
    total = 0
    for name, shape, _ in WORKSPACE:
        offsets[name] = total
        count = 1
        for dim in shape:
            count *= sizes[dim] if dim in sizes else int(dim)
        total += count
    return offsets, total


# ------------------------------------------------------------------------------ packing


def terrain_coefficients(p: Parameters) -> np.ndarray:
    """The rough ground's wavenumbers (rad/m) then phases (rad), :data:`TERRAIN_MODES` each.

    The profile is a random Fourier feature sample of a Gaussian-covariance process,
    ``h(x) = sigma sqrt(2/M) sum_i cos(k_i x + phi_i)`` with ``k_i ~ N(0, 1/l^2)`` and
    ``phi_i ~ U(0, 2 pi)``, drawn by ``numpy.random.default_rng(terrain_seed)`` (wavenumbers first,
    then phases): the same seed, the same ground, on any machine and any number of jobs. Mirrored
    (``terrain_mirror``) the wavenumbers change sign: ``h(-x)``, the same ground seen from the other
    side. Flat ground (``roughness`` 0) has zeros, which the kernels never read.
    """
    out = np.zeros(2 * TERRAIN_MODES)
    if p.roughness > 0.0:
        rng = np.random.default_rng(int(p.terrain_seed))
        out[:TERRAIN_MODES] = rng.standard_normal(TERRAIN_MODES) / p.roughness_length
        out[TERRAIN_MODES:] = rng.uniform(0.0, 2.0 * math.pi, TERRAIN_MODES)
        if p.terrain_mirror:
            out[:TERRAIN_MODES] = -out[:TERRAIN_MODES]
    return out


def parameter_vector(p: Parameters) -> np.ndarray:
    """The flat parameter vector of the kernels (order of :data:`PARAMETERS`, then :func:`terrain_coefficients`)."""
    return np.concatenate(
        [np.array([getattr(p, name) for name in PARAMETERS], dtype=np.float64), terrain_coefficients(p)]
    )


def parameter_matrix(parameters: list[Parameters]) -> np.ndarray:
    """Parameter vectors of many runs as rows (the batch path's input)."""
    matrix = np.zeros((len(parameters), len(PARAMETERS) + 2 * TERRAIN_MODES))
    if parameters:
        matrix[:, : len(PARAMETERS)] = [[getattr(p, name) for name in PARAMETERS] for p in parameters]
    for k, p in enumerate(parameters):
        if p.roughness > 0.0:
            matrix[k, len(PARAMETERS) :] = terrain_coefficients(p)
    return matrix


def profile_matrix(pairs: Sequence[tuple[Robot, Surface]]) -> tuple[np.ndarray, list[Parameters]]:
    """:func:`parameter_matrix` of ``Parameters.from_profiles(robot, surface)`` for each pair, and the
    parameters of each distinct robot (on the first pair's surface, for :func:`check_parameters`-style checks of
    the robot's fields).

    The same numbers without one :class:`Parameters` per row: a sweep's chunk shares few robot and surface
    objects (a 100 x 100 grid: 100 of each), so each distinct robot's vector and each distinct surface's
    columns (its fields and the rough ground's coefficients, :func:`terrain_coefficients`) are built once,
    by identity, and the rows are gathered from them.
    """
    robots: dict[int, int] = {}
    surfaces: dict[int, int] = {}
    robot_rows: list[np.ndarray] = []
    robot_parameters_list: list[Parameters] = []
    surface_rows: list[np.ndarray] = []
    robot_index = np.empty(len(pairs), dtype=np.int64)
    surface_index = np.empty(len(pairs), dtype=np.int64)
    if not pairs:
        return np.zeros((0, len(PARAMETERS) + 2 * TERRAIN_MODES)), []
    first_robot, first_surface = pairs[0]
    for k, (robot, surface) in enumerate(pairs):
        r = robots.get(id(robot))
        if r is None:
            r = robots[id(robot)] = len(robot_rows)
            p = Parameters.from_profiles(robot, first_surface)
            robot_parameters_list.append(p)
            robot_rows.append(parameter_vector(p))
        s = surfaces.get(id(surface))
        if s is None:
            s = surfaces[id(surface)] = len(surface_rows)
            surface_rows.append(parameter_vector(Parameters.from_profiles(first_robot, surface))[_SURFACE_COLUMNS])
        robot_index[k], surface_index[k] = r, s
    matrix = np.array(robot_rows)[robot_index]
    matrix[:, _SURFACE_COLUMNS] = np.array(surface_rows)[surface_index]
    return matrix, robot_parameters_list


def mode_code(states: tuple[int, ...]) -> int:
    """Code of a mode (one state per contact): mixed radix 4, first contact most significant."""
    code = 0
    for state in states:
        code = 4 * code + state + 1
    return code


def mode_states(code: int) -> tuple[int, ...]:
    """Inverse of :func:`mode_code`."""
    states = []
    for _ in CONTACTS:
        states.append(code % 4 - 1)
        code //= 4
    return tuple(reversed(states))


def event_slot_name(slot: int, state: int) -> str:
    """Cause name of event ``slot`` ending a mode in which its contact had ``state``."""
    n_contact_slots = EVENT_SLOTS_PER_CONTACT * len(CONTACTS)
    if slot >= n_contact_slots:
        return GLOBAL_EVENTS[slot - n_contact_slots]
    contact = CONTACTS[slot // EVENT_SLOTS_PER_CONTACT][0]
    local = slot % EVENT_SLOTS_PER_CONTACT
    off, stick = 2, 0
    if local == 0:
        return f"{contact}_touchdown" if state == off else f"{contact}_normal"
    if local == 1:
        return f"{contact}_cone_pos" if state == stick else f"{contact}_slip_stop"
    return f"{contact}_cone_neg"
