"""The paper-reproduction report: every published number the models compute, beside tailright's value.

:func:`compute_checks` turns the paper's tables (``fig4a``, ``fig4b``, ``fig6a``, ``fig6b``,
``table2``: sweep tables from ``sweeps/*.yaml``) and the wood maneuver (Fig. 5) into a list of
:class:`Check` rows: the published value, tailright's, the deviation, the tolerance (the same
as the physics tests in ``tests/physics/``) and ``pass``/``fail``. :func:`write_report` writes
``README.md`` (a Markdown table, then the figures beside the paper's captions) and the PNGs.

Rows that are known not to reproduce are in :data:`EXPECTED_FAILURES` with the reason; the
report says so beside them. ``tailright reproduce`` exits 1 when any *other* row fails, so CI
catches a regression. The Markdown holds no time stamp or commit: the same inputs give the
same bytes, and the committed copy only changes when a number does.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

TABLE_NAMES: tuple[str, ...] = ("fig4a", "fig4b", "fig6a", "fig6b", "table2")
"""The sweep tables the report reads (``<name>.parquet``, made from ``sweeps/<name>.yaml``)."""

EXPECTED_FAILURES: dict[str, str] = {
    "fig6b.five_cm": "with a 5 cm tail the only consistent contact mode at t = 0 lifts the shell off on the stuck "
    "tail (the tail meets the ground at 44° and presses harder than the robot's weight); the paper's flight model "
    "then ends the maneuver without rotation. The paper's description does not say how it got a 5 cm curve.",
    "fig6b.vs_aerial_min": "the paper does not print the μ range of Fig. 6b; over the spec's μ 0.1–0.9 the spread is "
    "wider than 84–174 ms (see the note for μ 0.3–0.7)",
    "fig6b.vs_aerial_max": "as above: the published range depends on Fig. 6b's μ range, which the text does not give",
}
"""Rows known not to reproduce, with the reason printed in the report."""

CAPTIONS: dict[str, str] = {
    "fig5": "Fig. 5. Tail-assisted self-righting dynamic simulation results on flat ground with Coulomb friction at "
    "the shell and tail contacts. The body and tail coefficients of friction are μ_b = 0.4 and μ_t = 0.5. The "
    "shaded time interval indicates the loss of body and tail ground contact.",
    "fig4a": "Fig. 4. Tail torque required for quasi-static self-righting of a robot with an elliptical shell on "
    "flat terrain. (a) Varying tail length and tail-ground sliding coefficient of friction, with robot shell "
    "parameters held constant at r_h = 3.5 cm and h_c = 0.",
    "fig4b": "Fig. 4. [...] (b) Varying shell height radius and shell offset height above the C.o.M., with "
    "l_t = 9 cm and μ = 0.5.",
    "fig6a": "Fig. 6. Comparison of the time to perform a 180° roll reorientation of a robot body for (a) aerial "
    "self-righting with an inertial tail of varying mass and length [...]",
    "fig6b": "Fig. 6. [...] and (b) terrestrial righting with a low-mass tail of varying length on surfaces with "
    "varying coefficient of friction μ = μ_b = μ_t.",
    "fig8": "Fig. 8. Robot telemetry for ten repeated trials of open-loop tail-assisted self-righting on wood. The "
    "vertical dotted black lines mark the start of righting, the end of the period of tail work, and the end of "
    "righting. The dashed black line is the dynamic simulation result.",
}
"""The paper's captions, quoted (``[...]`` marks the part that belongs to the other panel)."""


@dataclass(frozen=True)
class Check:
    """One published number (or trend) beside tailright's."""

    key: str
    source: str
    quantity: str
    paper: str
    tailright: str
    deviation: str
    tolerance: str
    passed: bool
    note: str = ""

    @property
    def status(self) -> str:
        """``pass`` or ``fail``."""
        return "pass" if self.passed else "fail"

    @property
    def expected_failure(self) -> bool:
        """Known not to reproduce (:data:`EXPECTED_FAILURES`)."""
        return self.key in EXPECTED_FAILURES

    @property
    def unexpected(self) -> bool:
        """A failure that is not a known one: CI must stop."""
        return not self.passed and not self.expected_failure


def _fixed(value: float, digits: int, sign: bool = False) -> str:
    """``value`` with ``digits`` decimals; never ``-0.0`` (noise below the last digit must not flip the text)."""
    rounded = round(value, digits) + 0.0
    return f"{rounded:+.{digits}f}" if sign else f"{rounded:.{digits}f}"


def numeric(
    key: str,
    source: str,
    quantity: str,
    paper: float,
    value: float | None,
    tolerance: float,
    unit: str,
    *,
    digits: int = 1,
    paper_text: str | None = None,
    note: str = "",
) -> Check:
    """A number against the paper's within ``± tolerance`` (``value`` None: not computed, a failure)."""
    paper_str = paper_text or f"{_fixed(paper, digits)} {unit}".strip()
    if value is None or not math.isfinite(value):
        return Check(
            key, source, quantity, paper_str, "not computed", "—", f"± {tolerance:g} {unit}".strip(), False, note
        )
    deviation = value - paper
    return Check(
        key,
        source,
        quantity,
        paper_str,
        f"{_fixed(value, digits)} {unit}".strip(),
        f"{_fixed(deviation, digits, sign=True)} {unit}".strip(),
        f"± {tolerance:g} {unit}".strip(),
        abs(deviation) <= tolerance + 1e-12,
        note,
    )


def _series(values: Sequence[float], digits: int = 2) -> str:
    return " → ".join(f"{v:.{digits}f}" for v in values)


def _strict(values: Sequence[float], rising: bool) -> bool:
    return all((b > a) if rising else (b < a) for a, b in itertools.pairwise(values))


def _by(table: Any, index: str, columns: str, values: str) -> Any:
    rows = table[table["status"] == "ok"] if "status" in table.columns else table
    return rows.pivot_table(index=index, columns=columns, values=values, aggfunc="first", dropna=False)


def fig5_checks(result: Any, weight: float) -> list[Check]:
    """Fig. 5 (wood, μ_b 0.4 / μ_t 0.5), tests/physics/test_terrestrial.py tolerances."""
    src = "Fig. 5"
    t_r = result.righting_time * 1e3 if result.righted else None
    checks = [
        numeric("fig5.righting_time", src, "wood: righting time t_r", 235, t_r, 5, "ms"),
        numeric(
            "fig5.contact_lost",
            src,
            "wood: body and tail lose contact",
            134,
            None if result.contact_end_time is None else result.contact_end_time * 1e3,
            8,
            "ms",
        ),
        numeric(
            "fig5.tail_normal_min", src, "tail normal force, lowest", 31, result.tail_normal_min * 100, 2, "% of weight"
        ),
        numeric(
            "fig5.tail_normal_max",
            src,
            "tail normal force, highest",
            39,
            result.tail_normal_max * 100,
            2,
            "% of weight",
        ),
        numeric(
            "fig5.body_normal_peak",
            src,
            "shell normal force peak",
            112,
            result.body_normal_peak * 100,
            3,
            "% of weight",
        ),
        numeric(
            "fig5.body_normal_peak_time",
            src,
            "time of the shell normal force peak",
            35,
            result.body_normal_peak_time * 1e3,
            5,
            "ms",
        ),
    ]
    body, tail = tuple(result.body_slip_directions), tuple(result.tail_slip_directions)

    def direction(dirs: tuple[int, ...]) -> str:
        return ", ".join({1: "+E1", -1: "−E1"}.get(d, str(d)) for d in dirs) or "none"

    checks.append(
        Check(
            "fig5.slip_directions",
            src,
            "slip directions (shell / tail)",
            "+E1 / −E1",
            f"{direction(body)} / {direction(tail)}",
            "—",
            "exact",
            body == (1,) and tail == (-1,),
        )
    )
    lo_b, hi_b = result.body_tangential_range
    lo_t, hi_t = result.tail_tangential_range
    checks.append(
        Check(
            "fig5.horizontal_forces",
            src,
            "horizontal forces: shell negative, tail positive",
            "F_b·E1 < 0, F_t·E1 > 0",
            f"shell {_fixed(lo_b, 2)}…{_fixed(hi_b, 2)}, tail {_fixed(lo_t, 2)}…{_fixed(hi_t, 2)} × weight",
            "—",
            "sign (shell ≤ 1e-9)",
            hi_b <= 1e-9 and lo_t > 0,
        )
    )
    return checks


def table2_checks(table: Any) -> list[Check]:
    """Table II simulation column (tests/physics/test_terrestrial.py: ± 5 ms, ± 8 ms for the starred rows)."""
    published = [
        ("wood", 235, False),
        ("polystyrene", 217, False),
        ("tile", 226, False),
        ("low-pile-carpet", 214, True),
        ("high-pile-carpet", 229, True),
        ("fixed-rocks", 231, True),
        ("loose-rocks", 231, True),
    ]
    checks = []
    rows = {str(r["surface"]): r for r in table.to_dict("records")}
    for name, paper, starred in published:
        row = rows.get(name)
        value = None if row is None or not row.get("righted") else float(row["righting_time_ms"])
        slip = "" if row is None else f"initial slip {row.get('initial_slip_cm_s', 0):g} cm/s"
        checks.append(
            numeric(
                f"table2.{name}",
                "Table II",
                f"{name.replace('-', ' ')}{'*' if starred else ''}: t_r",
                paper,
                value,
                8 if starred else 5,
                "ms",
                paper_text=f"{paper}{'*' if starred else ''} ms",
                note=slip,
            )
        )
    return checks


def fig6b_checks(table: Any, aerial: Any) -> list[Check]:
    """Fig. 6b trends and the terrestrial-vs-aerial range (tests/physics/test_terrestrial.py tolerances)."""
    src = "Fig. 6b"
    t = _by(table, "tail_length_cm", "mu_body", "righting_time_ms")

    def at(length: float, mu: float) -> float | None:
        try:
            value = float(t.loc[length, mu])
        except KeyError:
            return None
        return value if math.isfinite(value) else None

    def delta(a: float | None, b: float | None) -> float | None:
        return None if a is None or b is None else b - a

    checks = [
        numeric(
            "fig6b.mu_effect",
            src,
            "l_t 9 cm, μ 0.3 → 0.7: t_r increases by",
            90,
            delta(at(9, 0.3), at(9, 0.7)),
            15,
            "ms",
            paper_text="+90 ms",
        ),
        numeric(
            "fig6b.length_effect",
            src,
            "μ 0.5, l_t 7 → 15 cm: t_r increases by",
            37,
            delta(at(7, 0.5), at(15, 0.5)),
            8,
            "ms",
            paper_text="+37 ms",
        ),
    ]
    long_enough = t[t.index >= 7]
    spread = (long_enough.max() - long_enough.min()).to_dict()
    widest = max(spread, key=lambda mu: spread[mu])
    checks.append(
        Check(
            "fig6b.greatest_length_effect",
            src,
            "the greatest tail-length effect is at μ = 0.5",
            "μ = 0.5",
            f"μ = {widest:g} (spread over 7–15 cm: "
            + ", ".join(f"{mu:g}: {v:.0f}" for mu, v in spread.items())
            + " ms)",
            "—",
            "largest spread",
            widest == 0.5,
        )
    )
    five = table[table["tail_length_cm"] == 5]
    righted = int(five["righted"].astype(bool).sum()) if len(five) else 0
    reasons = sorted({str(r) for r in five.get("reason", []) if r is not None and str(r) != "nan"})
    checks.append(
        Check(
            "fig6b.five_cm",
            src,
            "l_t 5 cm: the robot rights (a curve point for every μ)",
            "righted (plotted)",
            f"{righted}/{len(five)} righted"
            + (f" ({', '.join(reasons)}: the shell lifts at t = 0)" if reasons else ""),
            "—",
            "all righted",
            len(five) > 0 and righted == len(five),
        )
    )
    fastest = float(aerial["righting_time_ms"].min())
    terrestrial = table[table["righted"].astype(bool)]["righting_time_ms"].astype(float)
    core = table[table["righted"].astype(bool) & table["mu_body"].between(0.3, 0.7)]["righting_time_ms"]
    note = (
        (
            f"fastest aerial case {fastest:.1f} ms; over μ 0.3–0.7 only: {core.min() - fastest:.1f}–"
            f"{core.max() - fastest:.1f} ms"
        )
        if len(core)
        else ""
    )
    checks += [
        numeric(
            "fig6b.vs_aerial_min",
            "Fig. 6",
            "terrestrial minus fastest aerial t_r, least",
            84,
            float(terrestrial.min()) - fastest,
            15,
            "ms",
            note=note,
        ),
        numeric(
            "fig6b.vs_aerial_max",
            "Fig. 6",
            "terrestrial minus fastest aerial t_r, most",
            174,
            float(terrestrial.max()) - fastest,
            15,
            "ms",
            note=note,
        ),
    ]
    return checks


def fig6a_checks(table: Any, wood_ms: float | None) -> list[Check]:
    """Aerial righting (tests/physics/test_aerial.py: ± 3 ms) and the wood-vs-aerial gap of section IV."""
    src = "Fig. 6a"
    t = _by(table, "tail_length_cm", "end_mass_fraction", "righting_time_ms")

    def at(length: float, fraction: float) -> float | None:
        try:
            return float(t.loc[length, fraction])
        except KeyError:
            return None

    light, heavy = at(9, 0.026), at(9, 0.103)
    checks = [
        numeric("fig6a.light", src, "aerial t_r, l_t 9 cm, end mass 2.6 %", 223, light, 3, "ms"),
        numeric("fig6a.heavy", src, "aerial t_r, l_t 9 cm, end mass 10.3 %", 146, heavy, 3, "ms"),
    ]
    grid = t.sort_index().sort_index(axis=1).to_numpy(dtype=float)
    import numpy as np

    falls_l = bool((np.diff(grid, axis=0) < 0).all())
    falls_m = bool((np.diff(grid, axis=1) < 0).all())
    checks.append(
        Check(
            "fig6a.trends",
            src,
            "aerial t_r decreases as l_t and m_t increase",
            "decreases with both",
            f"{'strictly falls' if falls_l else 'does not fall'} with l_t, "
            f"{'strictly falls' if falls_m else 'does not fall'} with m_t",
            "—",
            "strict, every grid step",
            falls_l and falls_m,
        )
    )
    short = (at(5, 0.026) or math.nan) - (at(10, 0.026) or math.nan)
    long = (at(10, 0.026) or math.nan) - (at(15, 0.026) or math.nan)
    checks.append(
        Check(
            "fig6a.short_tails_matter_more",
            src,
            "greater effect of l_t from 5 to 10 cm (than 10–15)",
            "5–10 cm > 10–15 cm",
            f"−{short:.1f} ms vs −{long:.1f} ms (2.6 %)",
            "—",
            "strict",
            short > long,
        )
    )
    wood_note = "sum of the two tolerances (Fig. 5 ± 5, Fig. 6a ± 3)"
    checks += [
        numeric(
            "conclusion.wood_vs_light",
            "Sec. IV",
            "wood t_r minus aerial t_r (2.6 %)",
            12,
            None if wood_ms is None or light is None else wood_ms - light,
            8,
            "ms",
            note=wood_note,
        ),
        numeric(
            "conclusion.wood_vs_heavy",
            "Sec. IV",
            "wood t_r minus aerial t_r (10.3 %)",
            89,
            None if wood_ms is None or heavy is None else wood_ms - heavy,
            8,
            "ms",
            note=wood_note,
        ),
    ]
    return checks


def fig4a_checks(table: Any, stall_torque_mNm: float) -> list[Check]:
    """Fig. 4a trends (tests/physics/test_quasistatic.py)."""
    src = "Fig. 4a"
    t = _by(table, "tail_length_cm", "mu_body", "required_torque_mNm").sort_index()
    lengths = list(t.index)
    rises_mu = all(_strict(list(t.loc[length]), rising=True) for length in lengths)
    checks = [
        Check(
            "fig4a.rises_with_mu",
            src,
            "required torque increases with μ",
            "increases with μ",
            f"strictly at every l_t ({lengths[0]:g}–{lengths[-1]:g} cm)" if rises_mu else "not everywhere",
            "—",
            "strict, every l_t",
            rises_mu,
        )
    ]
    mu0, mu1 = list(t[0.0]), list(t[1.0])
    checks.append(
        Check(
            "fig4a.mu0_rises",
            src,
            "μ = 0: torque increases with tail length",
            "increases",
            _series([mu0[0], mu0[-1]]) + " mN·m" + (", strictly" if _strict(mu0, True) else ""),
            "—",
            "strict, 5–15 cm",
            _strict(mu0, True),
        )
    )
    checks.append(
        Check(
            "fig4a.mu1_falls",
            src,
            "μ = 1: shorter tails need more torque",
            "decreases",
            _series([mu1[0], mu1[-1]]) + " mN·m" + (", strictly" if _strict(mu1, False) else ""),
            "—",
            "strict, 5–15 cm",
            _strict(mu1, False),
        )
    )
    feasible = t[t.index >= 6]
    spread = {mu: float(feasible[mu].max() - feasible[mu].min()) for mu in (0.0, 0.5, 1.0)}
    mean = float(feasible[0.5].mean())
    little = spread[0.5] < 0.05 * mean and spread[0.5] < 0.25 * min(spread[0.0], spread[1.0])
    checks.append(
        Check(
            "fig4a.mu_half_flat",
            src,
            "μ = 0.5: tail length has a relatively minor effect",
            "minor effect",
            f"spread {spread[0.5]:.2f} mN·m over 6–15 cm ({spread[0.5] / mean:.1%} of the mean; μ 0: "
            f"{spread[0.0]:.2f}, μ 1: {spread[1.0]:.2f})",
            "—",
            "< 5 % of the mean and < ¼ of the μ 0 / 1 spreads",
            little,
        )
    )
    at9 = table[(table["tail_length_cm"] == 9)]
    needed = float(at9["required_torque_mNm"].max())
    ok = (
        bool(at9["feasible"].astype(bool).all() and at9["shell_in_cone"].astype(bool).all())
        and needed < stall_torque_mNm
    )
    checks.append(
        Check(
            "fig4a.motor_suffices",
            src,
            "the 29.5 mN·m motor suffices at l_t 9 cm for every μ",
            f"{stall_torque_mNm:.1f} mN·m is enough",
            f"at most {needed:.2f} mN·m needed (μ = 1; margin {stall_torque_mNm / needed:.2f})",
            "—",
            "required < stall torque, shell rolling",
            ok,
        )
    )
    return checks


def fig4b_checks(table: Any, tail_weight_moment_mNm: float) -> list[Check]:
    """Fig. 4b trends (tests/physics/test_quasistatic.py)."""
    src = "Fig. 4b"
    t = _by(table, "shell_minor_radius_cm", "shell_offset_cm", "required_torque_mNm").sort_index().sort_index(axis=1)
    falls_r = all(_strict(list(t[h]), rising=False) for h in t.columns)
    falls_h = all(_strict(list(t.loc[r]), rising=False) for r in t.index)
    checks = [
        Check(
            "fig4b.falls_with_rh",
            src,
            "torque decreases as r_h increases",
            "decreases",
            f"{_series([t[0.0].iloc[0], t[0.0].iloc[-1]])} mN·m at h_c 0"
            + (", strictly for every h_c" if falls_r else ""),
            "—",
            "strict, every h_c",
            falls_r,
        ),
        Check(
            "fig4b.falls_with_hc",
            src,
            "torque decreases as h_c increases",
            "decreases",
            f"{_series([t.loc[3.5].iloc[0], t.loc[3.5].iloc[-1]])} mN·m at r_h 3.5 cm"
            + (", strictly for every r_h" if falls_h else ""),
            "—",
            "strict, every r_h",
            falls_h,
        ),
    ]
    circle = float(t.loc[t.index.max(), 0.0])
    table_i = float(t.loc[3.5, 0.0])
    ok = circle <= tail_weight_moment_mNm * (1 + 1e-9) and circle < 0.01 * table_i
    checks.append(
        Check(
            "fig4b.circle",
            src,
            "r_h → r_w, h_c 0 (circle): no torque needed",
            "→ 0",
            f"{circle:.3f} mN·m (the tail's own weight moment {tail_weight_moment_mNm:.3f})",
            "—",
            f"≤ tail weight moment and < 1 % of {table_i:.2f} (r_h 3.5 cm)",
            ok,
        )
    )
    return checks


def motor_check(robot: Any, trajectory: Any | None) -> Check:
    """Table III: peak motor power tau_s omega_nl / 4 (tests/profiles/test_load.py: ± 0.005 W)."""
    note = ""
    if trajectory is not None:
        import numpy as np

        power = np.abs(trajectory.motor_torque * (trajectory.tail_rate - trajectory.body_rate))
        note = f"the wood maneuver itself peaks at {float(power.max()):.2f} W"
    return numeric(
        "table3.peak_power",
        "Table III",
        "peak motor power τ_s ω_nl / 4",
        0.57,
        robot.motor.peak_power,
        0.005,
        "W",
        digits=3,
        paper_text="0.57 W",
        note=note,
    )


def compute_checks(tables: Mapping[str, Any], robot: Any, wood: Any) -> list[Check]:
    """Every row of the report, from the sweep tables, the robot profile and the wood maneuver result."""
    from tailright.profiles.schema import GRAVITY

    wood_ms = wood.righting_time * 1e3 if wood.righted else None
    tail_moment = robot.tail.mass * GRAVITY * robot.tail.com_distance * 1e3
    return [
        *fig5_checks(wood, robot.weight),
        *table2_checks(tables["table2"]),
        *fig6b_checks(tables["fig6b"], tables["fig6a"]),
        *fig6a_checks(tables["fig6a"], wood_ms),
        motor_check(robot, wood.trajectory),
        *fig4a_checks(tables["fig4a"], robot.motor.stall_torque * 1e3),
        *fig4b_checks(tables["fig4b"], tail_moment),
    ]


TABLE_II_EXPERIMENT: tuple[tuple[str, float, float, int], ...] = (
    ("wood", 274, 7.71, 10),
    ("polystyrene", 264, 15.8, 10),
    ("tile", 336, 51.7, 10),
    ("low-pile-carpet", 259, 41.3, 10),
    ("high-pile-carpet", 256, 35.0, 10),
    ("fixed-rocks", 292, 65.8, 9),
    ("loose-rocks", 358, 138, 8),
)
"""Table II's experiments: surface, measured righting time mean and standard deviation (ms), successes of 10."""

UNIFORM_SURFACES: tuple[str, ...] = ("wood", "polystyrene", "low-pile-carpet")
"""The surfaces on which the paper's simulation "consistently underpredicts righting times by 39-47 ms"."""


@dataclass(frozen=True)
class ExperimentRow:
    """One Table II surface: the experiment beside the simulations (times in ms; ``None``: not righted)."""

    surface: str
    mu: str
    measured: float
    spread: float
    successes: int
    paper_rule: float | None
    paper_rule_swing: float | None
    physical: float | None
    physical_swing: float | None
    swing_outcome: str

    @property
    def gap(self) -> float | None:
        """Experiment minus the paper-rule simulation (the paper's 39-47 ms on the uniform surfaces)."""
        return None if self.paper_rule is None else self.measured - self.paper_rule

    @property
    def actuation_paper_rule(self) -> float | None:
        """What the swing PID from the LiPo adds to the paper-rule righting time."""
        if self.paper_rule is None or self.paper_rule_swing is None:
            return None
        return self.paper_rule_swing - self.paper_rule

    @property
    def actuation_physical(self) -> float | None:
        """What the swing PID from the LiPo adds to the physical maneuver's righting time."""
        if self.physical is None or self.physical_swing is None:
            return None
        return self.physical_swing - self.physical


def experiment_rows(table2: Any, robot: Any) -> list[ExperimentRow]:
    """Table II's measurements beside the paper-rule simulation (the committed ``table2`` sweep), the same rule
    with the ``swing`` controller from its battery, and the physical maneuver without and with it; the initial
    slip of each surface is the table's (the paper's 12.5 cm/s on the starred rows)."""
    from tailright.physics.terrestrial import SimulationOptions, simulate_righting
    from tailright.profiles.load import load_controller, load_surface
    from tailright.profiles.variants import with_component

    swing = with_component(robot, "controller", load_controller("swing"))
    rows = {str(r["surface"]): r for r in table2.to_dict("records")}
    out = []
    for name, measured, spread, successes in TABLE_II_EXPERIMENT:
        surface = load_surface(name)
        slip = float(rows[name].get("initial_slip_cm_s") or 0.0) / 100 if name in rows else 0.0

        def run(candidate: Any, flight: str, surface: Any = surface, slip: float = slip) -> Any:
            return simulate_righting(candidate, surface, SimulationOptions(flight=flight, initial_slip=slip))

        def ms(result: Any) -> float | None:
            ok = result.outcome == "righted" if result.outcome is not None else result.righted
            return result.righting_time * 1e3 if ok and result.righting_time is not None else None

        table = rows.get(name, {})
        paper = float(table["righting_time_ms"]) if table.get("righted") else None
        physical_swing = run(swing, "physical")
        out.append(
            ExperimentRow(
                name,
                f"{surface.mu_body:g}/{surface.mu_tail:g}",
                measured,
                spread,
                successes,
                paper,
                ms(run(swing, "paper")),
                ms(run(robot, "physical")),
                ms(physical_swing),
                physical_swing.outcome or "",
            )
        )
    return out


MC_FRICTION_SPREAD = 0.10
"""The Monte-Carlo beside the experiments: each friction coefficient normal about its Table II value with
this relative standard deviation (the paper gives its inclined-plane measurements without a spread; an
assumption, the same for every surface and both coefficients)."""
MC_TRIALS = 100
"""Trials per surface of the Monte-Carlo beside the experiments."""
MC_SEED = 2017
"""The seed of its draws (friction coefficients and, on the rough rocks, one terrain profile per trial)."""


@dataclass(frozen=True)
class MonteCarloRow:
    """One Table II surface under the stated input uncertainty: the model's success probability and times."""

    surface: str
    measured: float
    spread: float
    successes: int
    trials: int
    model_successes: int
    probability: float
    ci_low: float
    ci_high: float
    time_mean: float
    time_std: float
    time_p05: float
    time_p95: float


def monte_carlo_rows(table2: Any, work: Path, trials: int = MC_TRIALS) -> list[MonteCarloRow]:
    """Every Table II surface as a Monte-Carlo sweep (the ``uncertain:`` machinery, run in-process into ``work``):
    the physical maneuver, the experiments' drive (``swing`` from the LiPo), the table's initial slip, each
    friction coefficient normal with :data:`MC_FRICTION_SPREAD` relative spread, and on the rocks their assumed
    rough profile with a terrain seed drawn per trial. One set of assumptions for all surfaces."""
    import pandas as pd

    from tailright.profiles.load import load_surface
    from tailright.sweep.montecarlo import summary_path
    from tailright.sweep.run import run_sweep
    from tailright.sweep.spec import parse_spec

    slips = {str(r["surface"]): float(r.get("initial_slip_cm_s") or 0.0) for r in table2.to_dict("records")}
    out = []
    for name, measured, spread, successes in TABLE_II_EXPERIMENT:
        surface = load_surface(name)
        uncertain = {
            f"surface.{key}": {"dist": "normal", "mean": value, "std": MC_FRICTION_SPREAD * value}
            for key, value in (("mu_body", surface.mu_body), ("mu_tail", surface.mu_tail))
        }
        spec = parse_spec(
            {
                "model": "terrestrial",
                "robot": "velociroach",
                "surface": name,
                "set": {"controller": "swing"},
                "options": {"flight": "physical", "initial_slip": f"{slips.get(name, 0.0)} cm/s"},
                "uncertain": uncertain,
                "samples": trials,
                "seed": MC_SEED,
            },
            source=f"<report: Monte-Carlo on {name}>",
        )
        table = work / f"montecarlo-{name}.parquet"
        run_sweep(spec, table, jobs=1, force=True)
        row = pd.read_parquet(summary_path(table)).iloc[0]
        out.append(
            MonteCarloRow(
                name,
                measured,
                spread,
                successes,
                int(row["trials"]),
                int(row["successes"]),
                float(row["success_probability"]),
                float(row["success_ci_low"]),
                float(row["success_ci_high"]),
                float(row["righting_time_ms_mean"]),
                float(row["righting_time_ms_std"]),
                float(row["righting_time_ms_p05"]),
                float(row["righting_time_ms_p95"]),
            )
        )
    return out


def monte_carlo_section(rows: Sequence[MonteCarloRow]) -> str:
    """The report's "Success probability beside the experiments" section (Markdown)."""
    lines = [
        "## Success probability beside the experiments",
        "",
        f"Each Table II surface as a Monte-Carlo sweep of {rows[0].trials if rows else MC_TRIALS} trials "
        "(a sweep spec's `uncertain:` block, the Monte-Carlo tutorial of the docs): the physical maneuver with the "
        "experiments' drive (the `swing` PID from the LiPo), the table's initial slip, and one set of input "
        f"uncertainties for every surface, all assumed: each friction coefficient normal about its Table II value "
        f"with a {MC_FRICTION_SPREAD:.0%} standard deviation (the paper gives no spread of its inclined-plane "
        "measurements), and on fixed and loose rocks their assumed rough profiles (`configs/surfaces/paper.yaml`: "
        "0.4 cm and 0.6 cm RMS) with a terrain profile drawn per trial. The other surfaces are flat. Success is the "
        f"physical maneuver's `righted` outcome; times are among the successes. Seed {MC_SEED}.",
        "",
        "| surface | experiment: successes | model: success probability [95 % CI] | experiment: time (ms) "
        "| model: time mean ± sd (ms) | model: p05–p95 (ms) |",
        "|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            "| "
            + " | ".join(
                (
                    r.surface.replace("-", " "),
                    f"{r.successes}/10",
                    f"{r.model_successes}/{r.trials} = {r.probability:.2f} [{r.ci_low:.2f}, {r.ci_high:.2f}]",
                    f"{r.measured:g} ± {r.spread:g}",
                    "—" if math.isnan(r.time_mean) else f"{r.time_mean:.1f} ± {r.time_std:.1f}",
                    "—" if math.isnan(r.time_p05) else f"{r.time_p05:.1f}–{r.time_p95:.1f}",
                )
            )
            + " |"
        )
    rough = [r for r in rows if r.surface in ("fixed-rocks", "loose-rocks")]
    spread_ratio = [r.spread / r.time_std for r in rough if r.time_std > 0]
    lines += [
        "",
        (
            "**What the model says, and does not.** Under these assumptions the model rights "
            + ", ".join(f"{r.surface.replace('-', ' ')} {r.probability:.0%}" for r in rows)
            + " of the time, against the experiments' "
            + ", ".join(f"{r.successes}/10" for r in rows)
            + ". "
            + (
                "On the rocks the measured spread of the righting time is "
                + " and ".join(f"{x:.0f}×" for x in spread_ratio)
                + " the model's: the assumed roughness and friction spread do not reproduce the experiments' scatter "
                '(the paper blames a tail that "can intermittently lose surface contact"; the model\'s tail tip does '
                "lose and regain contact on the profile, but the shell stays on the mean plane and the tail moves only "
                "in the roll plane). "
                if spread_ratio
                else ""
            )
            + "The assumptions are not fitted to the measurements; a larger assumed spread or roughness would widen "
            "the model's intervals, and only measured input spreads make the comparison a test."
        ),
    ]
    return "\n".join(lines)


def _sensitivity(robot: Any) -> list[tuple[float, float, float, float]]:
    """Wood with the swing controller: (R_b ohm, i_s A, paper-rule ms, physical ms) over the two unsourced values."""
    from tailright.physics.terrestrial import SimulationOptions, simulate_righting
    from tailright.profiles.load import load_controller, load_surface
    from tailright.profiles.variants import with_component, with_parameters

    wood = load_surface("wood")
    swing = with_component(robot, "controller", load_controller("swing"))
    out = []
    for resistance in (0.0, 0.3, 0.6):
        # the least stall current the figures allow (4 x peak power / V), the profile's, the HP 6V line's at 6 V
        for stall in (4 * robot.motor.peak_power / robot.motor.voltage, robot.motor.stall_current_in_use, 1.5):
            candidate, _ = with_parameters(
                swing, wood, {"battery.internal_resistance": resistance, "motor.stall_current": stall}
            )
            paper = simulate_righting(candidate, wood, SimulationOptions(flight="paper")).righting_time
            physical = simulate_righting(candidate, wood, SimulationOptions(flight="physical")).righting_time
            out.append((resistance, stall, paper * 1e3, physical * 1e3))
    return out


def experiment_section(
    rows: Sequence[ExperimentRow],
    sensitivity: Sequence[tuple[float, float, float, float]],
    reflex: Any,
    assumed: tuple[float, float],
) -> str:
    """The report's "Simulation vs experiment" section (Markdown), from :func:`experiment_rows`; ``assumed``:
    the swing controller's battery resistance (ohm) and the motor's assumed stall current (A)."""

    def ms(value: float | None, sign: bool = False) -> str:
        return "—" if value is None else _fixed(value, 1, sign=sign)

    lines = [
        "## Simulation vs experiment",
        "",
        "Table II's measured righting times (mean ± standard deviation of ten trials, and the successes) beside "
        "the paper-rule simulation (`sweeps/table2.parquet`, the reproduction above), the same rule with the "
        "tail driven as in the experiments — the `swing` controller: a PID step of 180° clockwise from the "
        "single-cell 300 mAh LiPo (`configs/controllers/swing.yaml`, `configs/batteries/lipo-1s-300mah.yaml`), "
        "one set of gains and inputs for every surface — and the physical maneuver (`--flight physical`) "
        "without and with it. Times in ms; *actuation* is what the swing controller and battery add.",
        "",
        "| surface | μ_b/μ_t | experiment | successes | paper rule | paper rule, swing | experiment − paper rule "
        "| actuation (paper rule) | physical | physical, swing | outcome (swing) | actuation (physical) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            "| "
            + " | ".join(
                _cell(v)
                for v in (
                    r.surface.replace("-", " "),
                    r.mu,
                    f"{r.measured:g} ± {r.spread:g}",
                    f"{r.successes}/10",
                    ms(r.paper_rule),
                    ms(r.paper_rule_swing),
                    ms(r.gap, True),
                    ms(r.actuation_paper_rule, True),
                    ms(r.physical),
                    ms(r.physical_swing),
                    r.swing_outcome,
                    ms(r.actuation_physical, True),
                )
            )
            + " |"
        )
    uniform = [r for r in rows if r.surface in UNIFORM_SURFACES]
    gaps = [r.gap for r in uniform if r.gap is not None]
    adds = [r.actuation_paper_rule for r in uniform if r.actuation_paper_rule is not None]
    shares = [a / g for a, g in zip(adds, gaps, strict=True) if g]
    ideal = next(((paper, phys) for res, _, paper, phys in sensitivity if res == 0.0), (math.nan, math.nan))
    base = next((r for r in rows if r.surface == "wood"), None)
    lines += [
        "",
        (
            f"**How much of the gap the actuation explains.** On the uniform surfaces (wood, polystyrene, low-pile "
            f"carpet) the paper's simulation is {min(gaps):.0f}–{max(gaps):.0f} ms faster than the experiments (the "
            f"paper's 39–47 ms). Driving the tail as the experiments did adds {min(adds):.0f}–{max(adds):.0f} ms under "
            f"the paper's rule, {min(shares):.0%}–{max(shares):.0%} of the gap, with one set of inputs for all "
            "surfaces."
            if gaps and adds
            else "**How much of the gap the actuation explains**: not computed."
        ),
        "",
        (
            f"Almost all of it is the battery's and driver's series resistance, not the controller: with no "
            f"resistance the PID swing rights wood in {ideal[0]:.1f} ms under the paper's rule, exactly the ideal "
            f"torque law's time (the PID stays saturated while the tail pushes), and in the physical maneuver its "
            f"braking of the tail near the target costs "
            f"{(ideal[1] - (base.physical or math.nan)) if base else math.nan:.1f} ms against the ideal lock."
        ),
        "",
        (
            "That resistance (cell, leads, connector, the driver's switches) is published nowhere; "
            f"{assumed[0]:g} Ω is "
            "assumed (`lipo-1s-300mah.yaml` says why), and so is the paper motor's stall current at 3.7 V "
            f"({assumed[1]:.3g} A, the HP 6V line's 1.5 A scaled; `pololu-hp-30.yaml`). The righting time on wood "
            "depends on both (swing controller; "
            "the smallest i_s is the least stall current the motor's figures allow, 4 × peak power / V):"
        ),
        "",
    ]
    stalls = sorted({stall for _, stall, *_ in sensitivity})
    lines += [
        "| series resistance R_b | "
        + " | ".join(f"i_s {stall:.3g} A: paper rule | physical" for stall in stalls)
        + " |",
        "|---" * (1 + 2 * len(stalls)) + "|",
    ]
    for resistance in sorted({res for res, *_ in sensitivity}):
        cells = [f"{resistance:g} Ω"]
        for res, _stall, paper, phys in sensitivity:
            if res == resistance:
                cells += [f"{paper:.1f}", f"{phys:.1f}"]
        lines.append("| " + " | ".join(cells) + " |")
    high = max(sensitivity, key=lambda row: (row[0], row[1] == assumed[1]))
    lines += [
        "",
        (
            f"So the actuation can explain anything from nothing (an ideal supply) to the whole gap ({high[0]:g} Ω in "
            f"series with the assumed stall current gives {high[2]:.1f} ms on wood under the paper's rule, against the "
            f"measured {base.measured if base else math.nan:g} ms), and the simulation cannot tell which without a "
            "measured resistance; tailright does not fit it. Other unmodelled effects the paper names — the tail's "
            "pitch and yaw out of the roll plane — remain. The physical maneuver is faster than the paper's rule on "
            "every surface (after the shell "
            "lifts the tail keeps pushing, pole-vault fashion, where the paper's rule holds the rates constant), so it "
            "widens the gap rather than closing it. On fixed and loose rocks the physical columns run on the rocks' "
            "assumed rough profile (terrain seed 0, `configs/surfaces/paper.yaml`; the paper's rule keeps the flat "
            "plane it simulated): one profile, not the spread of ten trials, which a Monte-Carlo sweep over "
            "`surface.terrain_seed` gives; tile's millimetre roughness is not modelled."
        ),
    ]
    if reflex is not None:
        lines += [
            "",
            (
                f"The autonomous reflex (`--controller reflex`, Figs. 10–11: period 0.4 s, ±120° about the vertical) "
                f"rights wood on its first swing ({reflex[0]}); a weaker motor (22 mN·m) fails its first swing and "
                f'rights on attempt {reflex[1]}, the paper\'s "the robot could still swing its tail again".'
            ),
        ]
    return "\n".join(lines)


def _reflex_note(robot: Any) -> tuple[str, int] | None:
    """(the reflex's wood result as text, the attempts a 22 mN·m motor needs) for the report."""
    from tailright.physics.terrestrial import SimulationOptions, simulate_righting
    from tailright.profiles.load import load_controller, load_surface
    from tailright.profiles.variants import with_component, with_parameters

    wood = load_surface("wood")
    reflex = with_component(robot, "controller", load_controller("reflex"))
    first = simulate_righting(reflex, wood, SimulationOptions(flight="physical"))
    weak, _ = with_parameters(reflex, wood, {"motor.stall_torque": 0.022})
    retry = simulate_righting(weak, wood, SimulationOptions(flight="physical"))
    if first.righting_time is None or retry.outcome != "righted":
        return None
    return f"180° at {first.righting_time * 1e3:.1f} ms, {first.attempts} swing", retry.attempts


def _cell(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def markdown(
    checks: Sequence[Check], figures: Sequence[tuple[str, str, str]], *, inputs: str, sections: Sequence[str] = ()
) -> str:
    """The report's README.md: summary, the table, the known failures, the figures with the paper's captions."""
    passed = sum(c.passed for c in checks)
    known = [c for c in checks if not c.passed and c.expected_failure]
    unexpected = [c for c in checks if c.unexpected]
    lines = [
        "# Reproduction report: Casarez & Fearing, *Dynamic Terrestrial Self-Righting with a Minimal Tail*",
        "",
        "Generated by `tailright reproduce` (`make tables` regenerates it); do not edit by hand.",
        f"Inputs: {inputs}",
        "",
        f"**{len(checks)} published numbers and trends: {passed} pass, {len(checks) - passed} fail** "
        f"({len(known)} known and explained below, {len(unexpected)} unexpected).",
        "Tolerances are those of the test suite (`tests/physics/`); a trend passes only if it holds strictly at "
        "every grid step.",
        "",
        "| # | source | quantity | paper | tailright | deviation | tolerance | status | note |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for k, c in enumerate(checks, 1):
        note = c.note
        if c.expected_failure and not c.passed:
            note = ("known: " + note) if note else "known failure, see below"
        lines.append(
            "| "
            + " | ".join(
                _cell(v)
                for v in (
                    str(k),
                    c.source,
                    c.quantity,
                    c.paper,
                    c.tailright,
                    c.deviation,
                    c.tolerance,
                    f"**{c.status}**" if not c.passed else c.status,
                    note,
                )
            )
            + " |"
        )
    if known:
        lines += ["", "## What tailright does not reproduce", ""]
        for c in known:
            lines.append(f"- **{c.source}, {c.quantity}** (`{c.key}`): {EXPECTED_FAILURES[c.key]}")
    for section in sections:
        lines += ["", section]
    lines += ["", "## Figures", "", "The paper's captions are quoted; below each, what the tailright figure shows.", ""]
    for file_name, caption, comment in figures:
        lines += [f"> {caption}", "", f"![{file_name}]({file_name})", "", comment, ""]
    return "\n".join(lines).rstrip() + "\n"


def figure_specs(tables: Mapping[str, Any], robot: Any, wood: Any) -> list[tuple[str, Callable[[], Any], str, str]]:
    """``(file, make_figure, caption, comment)`` for each figure of the report."""
    from tailright import plots

    stall = robot.motor.stall_torque * 1e3
    return [
        (
            "fig5.png",
            lambda: plots.trajectory_figure(
                wood.trajectory.to_pandas(), weight=robot.weight, title="Wood (μ_b 0.4, μ_t 0.5): tailright's Fig. 5"
            ),
            CAPTIONS["fig5"],
            "tailright: the shell slips in +E1 and the tail in −E1 throughout contact; contact is lost at "
            f"{wood.contact_end_time * 1e3:.1f} ms (grey), then constant rates to 180° at "
            f"{wood.righting_time * 1e3:.1f} ms (the paper's flight model).",
        ),
        (
            "fig4a.png",
            lambda: plots.fig4a_figure(
                tables["fig4a"], stall_torque_mNm=stall, motor_label=f"{robot.motor.name} stall torque"
            ),
            CAPTIONS["fig4a"],
            "tailright (`sweeps/fig4a.yaml`): hollow points are infeasible — a 5 cm tail is shorter than r_w and "
            "stands vertical at 57.3° before the critical angle.",
        ),
        (
            "fig4b.png",
            lambda: plots.fig4b_figure(tables["fig4b"]),
            CAPTIONS["fig4b"],
            "tailright (`sweeps/fig4b.yaml`): at r_h = r_w = 5.5 cm and h_c = 0 only the tail's own weight moment "
            "remains.",
        ),
        (
            "fig6a.png",
            lambda: plots.fig6a_figure(tables["fig6a"]),
            CAPTIONS["fig6a"],
            "tailright (`sweeps/fig6a.yaml`): closed-form aerial model, end masses as fractions of the 77.5 g robot.",
        ),
        (
            "fig6b.png",
            lambda: plots.fig6b_figure(tables["fig6b"]),
            CAPTIONS["fig6b"],
            "tailright (`sweeps/fig6b.yaml`): the 5 cm tail does not right (crosses; the shell lifts at t = 0 on the "
            "stuck tail), see the known failures above.",
        ),
    ]


def load_tables(folder: str | Path) -> dict[str, Any]:
    """Read ``fig4a.parquet`` ... ``table2.parquet`` from ``folder``."""
    import pandas as pd

    from tailright.errors import TailrightInputError

    base = Path(folder)
    missing = [n for n in TABLE_NAMES if not (base / f"{n}.parquet").is_file()]
    if missing:
        raise TailrightInputError(
            f"missing table(s) {', '.join(f'{n}.parquet' for n in missing)} (make them with `make tables` or "
            "`tailright sweep sweeps/NAME.yaml`)",
            source=str(base),
        )
    return {n: pd.read_parquet(base / f"{n}.parquet") for n in TABLE_NAMES}


def run_tables(specs: str | Path, work: str | Path) -> dict[str, Any]:
    """Run ``specs/<name>.yaml`` for every table in-process (one job) into ``work`` and read them."""
    from tailright.errors import TailrightInputError
    from tailright.sweep.run import run_sweep
    from tailright.sweep.spec import load_spec

    base = Path(specs)
    for name in TABLE_NAMES:
        spec_file = base / f"{name}.yaml"
        if not spec_file.is_file():
            raise TailrightInputError(f"no sweep spec {name}.yaml here", source=str(base))
        run_sweep(load_spec(spec_file), Path(work) / f"{name}.parquet", jobs=1, force=True)
    return load_tables(work)


def wood_maneuver(robot: Any) -> Any:
    """The Fig. 5 maneuver: the robot on wood (μ_b 0.4, μ_t 0.5), from rest, with its trajectory."""
    from tailright.physics.terrestrial import SimulationOptions, simulate_righting
    from tailright.profiles.schema import Surface

    wood = Surface(name="wood", mu_body=0.4, mu_tail=0.5, source="Casarez & Fearing, Table II")
    return simulate_righting(robot, wood, SimulationOptions(trajectory=True))


def swing_telemetry(robot: Any) -> Any:
    """The wood maneuver of Fig. 8 as the experiments ran it: the physical maneuver with the ``swing`` controller
    from its LiPo, with its trajectory."""
    from tailright.physics.terrestrial import SimulationOptions, simulate_righting
    from tailright.profiles.load import load_controller, load_surface
    from tailright.profiles.variants import with_component

    swing = with_component(robot, "controller", load_controller("swing"))
    options = SimulationOptions(flight="physical", trajectory=True, max_time=0.4)
    return simulate_righting(swing, load_surface("wood"), options)


def _telemetry_spec(result: Any, rows: Sequence[ExperimentRow]) -> tuple[str, Callable[[], Any], str, str]:
    from tailright import plots

    wood = next(r for r in rows if r.surface == "wood")
    t_r = result.righting_time * 1e3 if result.righting_time is not None else math.nan
    return (
        "fig8.png",
        lambda: plots.telemetry_figure(
            result.trajectory.to_pandas(),
            targets_deg=[180.0],
            experiment_ms=wood.measured,
            title="Wood: the swing PID from the 1S LiPo (physical maneuver, first 0.4 s)",
        ),
        CAPTIONS["fig8"],
        f"tailright: one run (the model is deterministic) of the `swing` controller; the body reaches 180° at "
        f"{t_r:.1f} ms against the experiments' {wood.measured:g} ± {wood.spread:g} ms (dash-dot); the paper-rule "
        f"simulation, the paper's dashed line, reaches it at {wood.paper_rule or math.nan:.1f} ms. The battery "
        "sags from 3.7 V at the stall current, the PID holds full voltage until the tail is within about 5° of "
        "its 180° target and then brakes it; the shaded interval is the robot inverted.",
    )


@dataclass(frozen=True)
class Report:
    """What :func:`write_report` wrote."""

    readme: Path
    figures: list[Path]
    checks: list[Check]

    @property
    def unexpected_failures(self) -> list[Check]:
        """Failed rows that are not known failures."""
        return [c for c in self.checks if c.unexpected]

    @property
    def unexpected_passes(self) -> list[Check]:
        """Known failures that now pass: :data:`EXPECTED_FAILURES` should lose them."""
        return [c for c in self.checks if c.passed and c.expected_failure]


def write_report(
    out: str | Path, tables: Mapping[str, Any], robot: Any, *, inputs: str, figures: bool = True
) -> Report:
    """Compute every check and write ``out/README.md`` and (with ``figures``) its PNGs."""
    from tailright import plots

    folder = Path(out)
    folder.mkdir(parents=True, exist_ok=True)
    wood = wood_maneuver(robot)
    checks = compute_checks(tables, robot, wood)
    specs = figure_specs(tables, robot, wood)
    rows = experiment_rows(tables["table2"], robot)
    telemetry = swing_telemetry(robot)
    specs.append(_telemetry_spec(telemetry, rows))
    from tailright.profiles.load import load_controller

    battery = load_controller("swing").battery
    assumed = (battery.internal_resistance if battery else 0.0, robot.motor.stall_current_in_use or math.nan)
    section = experiment_section(rows, _sensitivity(robot), _reflex_note(robot), assumed)
    import tempfile

    with tempfile.TemporaryDirectory(prefix="tailright-report-") as work:
        monte_carlo = monte_carlo_section(monte_carlo_rows(tables["table2"], Path(work)))
    written: list[Path] = []
    if figures:
        plots.require_matplotlib()
        for file_name, make, _caption, _comment in specs:
            written.append(plots.save_figure(make(), folder / file_name))
    text = markdown(
        checks, [(f, cap, com) for f, _m, cap, com in specs], inputs=inputs, sections=[section, monte_carlo]
    )
    readme = folder / "README.md"
    tmp = readme.with_name(".README.md.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(readme)
    return Report(readme, written, checks)


__all__ = [
    "CAPTIONS",
    "EXPECTED_FAILURES",
    "TABLE_NAMES",
    "Check",
    "Report",
    "compute_checks",
    "load_tables",
    "markdown",
    "run_tables",
    "wood_maneuver",
    "write_report",
]
