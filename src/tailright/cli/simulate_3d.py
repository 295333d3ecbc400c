"""``tailright simulate --model 3d``: one maneuver on MuJoCo (:mod:`tailright.threed`), printed or as JSON."""

from __future__ import annotations

from typing import Any

from tailright.cli.common import err_console, out_console

PLANAR_ONLY = (
    "--solver",
    "--until",
    "--measured",
    "--sample-step",
    "--sample-every",
    "--event-rows",
    "--roll",
    "--initial-slip",
)
"""Options of ``simulate`` the 3D model does not take (yet)."""


def check_options(flight: str, given: dict[str, bool]) -> None:
    """``--model 3d`` runs the physical maneuver with the paper's torque law: a planar-only
    option given with it is a one-line error naming it."""
    from tailright.errors import TailrightInputError

    if flight != "physical":
        raise TailrightInputError(
            f"the 3D model runs the physical maneuver (impacts, lock, landing): drop --flight {flight}",
            source="--model 3d",
        )
    for name in PLANAR_ONLY:
        if given.get(name):
            raise TailrightInputError(f"{name} is an option of the planar model only: drop it", source="--model 3d")


def run_3d(
    robot: Any,
    surface: Any,
    swing_angle: float,
    max_time: float,
    as_json: bool,
    out: Any = None,
    provenance: dict[str, Any] | None = None,
) -> None:
    """Run and show one 3D maneuver; ``out``: also write its trajectory (Parquet or CSV) with ``provenance``
    (the command's robot/surface references, ``--set`` and profile folders)."""
    import contextlib

    from tailright.cli.common import print_json
    from tailright.threed.simulate import simulate_3d

    status = err_console.status("simulating in MuJoCo", spinner="dots")
    with status if err_console.is_terminal else contextlib.nullcontext():
        result = simulate_3d(robot, surface, swing_angle=swing_angle, max_time=max_time)
    data = result.to_dict()
    data["robot"] = robot.name
    data["surface"] = surface.name
    if out is not None:
        _write(result, robot, surface, out, {"swing_angle": swing_angle, "max_time": max_time}, provenance or {})
        err_console.print(f"trajectory written to [bold]{out}[/]")
    if as_json:
        print_json(data)
        return
    from rich.table import Table

    table = Table(title=f"{robot.name} on {surface.name}: 3D (MuJoCo)", title_justify="left", show_header=False)
    table.add_column("quantity")
    table.add_column("value", justify="right")
    outcome = data["outcome"] + (f" ({data['reason']})" if data["reason"] else "")

    def ms(key: str) -> str:
        return "—" if data[key] is None else f"{data[key]:.2f} ms"

    rows = [
        ("outcome", outcome),
        ("righting time (180° of roll)", ms("righting_time_ms")),
        ("decided at", ms("decided_time_ms")),
        ("settle time", ms("settle_time_ms")),
        ("tail locked at", ms("lock_time_ms")),
        ("largest pitch", f"{data['max_pitch_deg']:.2f}°"),
        ("largest yaw", f"{data['max_yaw_deg']:.2f}°"),
        ("lateral travel", f"{data['lateral_travel_mm']:.2f} mm"),
        ("final body angle", f"{data['final_body_angle_deg']:.1f}°"),
        ("simulated", f"{data['simulated_time_ms']:.0f} ms in {data['steps']:,} steps"),
    ]
    for name, value in rows:
        table.add_row(name, value)
    out_console.print(table)


def _write(
    result: Any, robot: Any, surface: Any, out: Any, options: dict[str, Any], provenance: dict[str, Any]
) -> None:
    import dataclasses

    from tailright.threed.mjcf import ContactSettings
    from tailright.trajectories import trajectory_metadata, write_trajectory

    metadata = trajectory_metadata(
        robot,
        surface,
        {"model": "3d", **options, "contact_settings": dataclasses.asdict(ContactSettings())},
        solver="mujoco",
        requested_solver="mujoco",
        result={k: v for k, v in result.to_dict().items() if k in ("righted", "outcome", "reason", "righting_time_ms")},
        **provenance,
    )
    frame = result.to_pandas()
    if str(out).endswith(".csv"):
        from tailright.export import export

        export(frame, metadata, out)
    else:
        write_trajectory(frame, out, metadata)


__all__ = ["PLANAR_ONLY", "check_options", "run_3d"]
