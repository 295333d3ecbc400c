"""The report's figures: the paper's captions, and how to draw each of tailright's figures."""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import Any

from tailright.reproduction.experiments import ExperimentRow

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


def telemetry_spec(result: Any, rows: Sequence[ExperimentRow]) -> tuple[str, Callable[[], Any], str, str]:
    """``(file, make_figure, caption, comment)`` of Fig. 8: the swing telemetry ``result`` beside the wood
    experiment of ``rows``."""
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


__all__ = ["CAPTIONS", "figure_specs", "telemetry_spec"]
