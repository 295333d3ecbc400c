"""The report folder: :func:`write_report` computes every part and writes ``README.md`` and the PNGs."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tailright.reproduction.calibration import calibration_results, calibration_section
from tailright.reproduction.checks import Check, compute_checks
from tailright.reproduction.experiments import experiment_rows, experiment_section, reflex_note, sensitivity_rows
from tailright.reproduction.figures import figure_specs, telemetry_spec
from tailright.reproduction.inputs import swing_telemetry, wood_maneuver
from tailright.reproduction.montecarlo import monte_carlo_rows, monte_carlo_section
from tailright.reproduction.readme import markdown
from tailright.reproduction.threed import three_d_rows, three_d_section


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
        """Known failures that now pass: :data:`~tailright.reproduction.checks.EXPECTED_FAILURES` should lose them."""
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
    specs.append(telemetry_spec(telemetry, rows))
    from tailright.profiles.load import load_controller

    battery = load_controller("swing").battery
    assumed = (battery.internal_resistance if battery else 0.0, robot.motor.stall_current_in_use or math.nan)
    section = experiment_section(rows, sensitivity_rows(robot), reflex_note(robot), assumed)
    import tempfile

    with tempfile.TemporaryDirectory(prefix="tailright-report-") as work:
        monte_carlo = monte_carlo_section(monte_carlo_rows(tables["table2"], Path(work)))
    calibrated = calibration_section(*calibration_results())
    three_d = three_d_section(three_d_rows(robot))
    written: list[Path] = []
    if figures:
        plots.require_matplotlib()
        for file_name, make, _caption, _comment in specs:
            written.append(plots.save_figure(make(), folder / file_name))
    text = markdown(
        checks,
        [(f, cap, com) for f, _m, cap, com in specs],
        inputs=inputs,
        sections=[section, monte_carlo, calibrated, three_d],
    )
    readme = folder / "README.md"
    tmp = readme.with_name(".README.md.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(readme)
    return Report(readme, written, checks)


__all__ = ["Report", "write_report"]
