"""The report's rows: every published number (or trend) the models compute, beside tailright's value.

:func:`compute_checks` turns the paper's tables (``fig4a``, ``fig4b``, ``fig6a``, ``fig6b``,
``table2``: sweep tables from ``sweeps/*.yaml``) and the wood maneuver (Fig. 5) into a list of
:class:`Check` rows: the published value, tailright's, the deviation, the tolerance (the same
as the physics tests in ``tests/physics/``) and ``pass``/``fail``. Rows that are known not to
reproduce are in :data:`EXPECTED_FAILURES` with the reason.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from tailright.reproduction.text import fixed

EXPECTED_FAILURES: dict[str, str] = {
    "fig6b.five_cm": "with a 5 cm tail the only consistent contact mode at t = 0 lifts the shell off on the stuck "
    "tail (the tail meets the ground at 44° and presses harder than the robot's weight); the paper's flight model "
    "then ends the maneuver without rotation. The paper's description does not say how it got a 5 cm curve.",
    "fig6b.vs_aerial_min": "the paper does not print the μ range of Fig. 6b; over the spec's μ 0.1–0.9 the spread is "
    "wider than 84–174 ms (see the note for μ 0.3–0.7)",
    "fig6b.vs_aerial_max": "as above: the published range depends on Fig. 6b's μ range, which the text does not give",
}
"""Rows known not to reproduce, with the reason printed in the report."""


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


def numeric(  # noqa: PLR0913  (public API: a check's fields, one call per paper number)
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
    paper_str = paper_text or f"{fixed(paper, digits)} {unit}".strip()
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
        f"{fixed(value, digits)} {unit}".strip(),
        f"{fixed(deviation, digits, sign=True)} {unit}".strip(),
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
            f"shell {fixed(lo_b, 2)}…{fixed(hi_b, 2)}, tail {fixed(lo_t, 2)}…{fixed(hi_t, 2)} × weight",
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


__all__ = [
    "EXPECTED_FAILURES",
    "Check",
    "compute_checks",
    "fig4a_checks",
    "fig4b_checks",
    "fig5_checks",
    "fig6a_checks",
    "fig6b_checks",
    "motor_check",
    "numeric",
    "table2_checks",
]
