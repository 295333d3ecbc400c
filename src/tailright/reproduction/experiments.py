"""The report's "Simulation vs experiment" section: Table II's measurements beside the simulations.

:func:`experiment_rows` runs every Table II surface under the paper's rule and the physical maneuver,
without and with the experiments' drive (the ``swing`` controller from its battery);
:func:`sensitivity_rows` runs wood over the two unsourced actuation inputs, :func:`reflex_note` the
autonomous reflex; :func:`experiment_section` writes the section's Markdown from them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from tailright.reproduction.text import cell, fixed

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
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions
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


def sensitivity_rows(robot: Any) -> list[tuple[float, float, float, float]]:
    """Wood with the swing controller: (R_b ohm, i_s A, paper-rule ms, physical ms) over the two unsourced values."""
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions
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
            assert paper is not None and physical is not None  # the swing rights wood at every one of these
            out.append((resistance, stall, paper * 1e3, physical * 1e3))
    return out


def _rows_table(rows: Sequence[ExperimentRow]) -> list[str]:
    """The section's table: one line per Table II surface, the experiment beside the simulations."""

    def ms(value: float | None, sign: bool = False) -> str:
        return "—" if value is None else fixed(value, 1, sign=sign)

    lines = [
        "| surface | μ_b/μ_t | experiment | successes | paper rule | paper rule, swing | experiment − paper rule "
        "| actuation (paper rule) | physical | physical, swing | outcome (swing) | actuation (physical) |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        lines.append(
            "| "
            + " | ".join(
                cell(v)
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
    return lines


def _sensitivity_table(sensitivity: Sequence[tuple[float, float, float, float]]) -> list[str]:
    """The table of wood's righting times over the series resistance (rows) and the stall current (columns)."""
    stalls = sorted({stall for _, stall, *_ in sensitivity})
    lines = [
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
    return lines


def experiment_section(
    rows: Sequence[ExperimentRow],
    sensitivity: Sequence[tuple[float, float, float, float]],
    reflex: Any,
    assumed: tuple[float, float],
) -> str:
    """The report's "Simulation vs experiment" section (Markdown), from :func:`experiment_rows`; ``assumed``:
    the swing controller's battery resistance (ohm) and the motor's assumed stall current (A)."""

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
    ]
    lines += _rows_table(rows)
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
    lines += _sensitivity_table(sensitivity)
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


def reflex_note(robot: Any) -> tuple[str, int] | None:
    """(the reflex's wood result as text, the attempts a 22 mN·m motor needs) for the report."""
    from tailright.physics.api import simulate_righting
    from tailright.physics.options import SimulationOptions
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


__all__ = [
    "TABLE_II_EXPERIMENT",
    "UNIFORM_SURFACES",
    "ExperimentRow",
    "experiment_rows",
    "experiment_section",
    "reflex_note",
    "sensitivity_rows",
]
