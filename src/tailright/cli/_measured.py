"""``--measured TELEMETRY.csv`` of ``simulate``, ``plot trajectory`` and ``plot telemetry``: a measurement
beside the simulated maneuver, and the RMS deviation of its body angle.

The file is read by :func:`tailright.calibration.data.read_telemetry` (columns ``trial, t_ms, body_angle_deg``
and optionally ``tail_angle_deg, current_A, voltage_V``, in :meth:`~tailright.physics.results.Trajectory.to_pandas`'s
conventions); a bad file is its one-line error (file, row, column). The deviation is
:func:`~tailright.calibration.data.body_angle_rms_deg`: over every measured sample, the simulated body angle
interpolated at the sample's time and held at its last value after the run's end.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any

import typer

if TYPE_CHECKING:
    from tailright.calibration.data import Telemetry

MeasuredOpt = Annotated[
    Path | None,
    typer.Option(
        "--measured",
        metavar="TELEMETRY.csv",
        help="Measured telemetry to compare with: a CSV with the columns trial, t_ms (from the swing start), "
        "body_angle_deg (0 inverted, 180 on its legs) and optionally tail_angle_deg (absolute, like the body's), "
        "current_A, voltage_V; prints the RMS deviation of the body angle (deg) over every sample, the simulated "
        "angle held at its last value after the run's end.",
    ),
]


def read_measured(path: Path) -> Telemetry:
    """The ``--measured`` file (its errors name the file, the row and the column)."""
    from tailright.calibration.data import read_telemetry

    return read_telemetry(path, source="--measured")


def measured_summary(path: Path, telemetry: Telemetry, time: Any, body_angle: Any) -> dict[str, Any]:
    """``{"file", "trials", "samples", "body_angle_rms_deg"}`` of ``telemetry`` against a simulated body angle
    (``time`` in s, ``body_angle`` in rad, as :class:`~tailright.physics.results.Trajectory` holds them)."""
    import numpy as np

    from tailright.calibration.data import body_angle_rms_deg

    rms = body_angle_rms_deg(telemetry, np.asarray(time, dtype=float), np.asarray(body_angle, dtype=float))
    return {
        "file": str(path),
        "trials": len(telemetry.traces),
        "samples": telemetry.samples,
        "body_angle_rms_deg": rms,
    }


def frame_summary(path: Path, telemetry: Telemetry, frame: Any) -> dict[str, Any]:
    """:func:`measured_summary` against a trajectory frame (``t_ms``, ``body_angle_deg``)."""
    import numpy as np

    time = frame["t_ms"].to_numpy(dtype=float) * 1e-3
    return measured_summary(path, telemetry, time, np.radians(frame["body_angle_deg"].to_numpy(dtype=float)))


def summary_text(summary: dict[str, Any]) -> str:
    """``3 trials, 450 samples: body angle RMS deviation 1.23°``."""
    trials = summary["trials"]
    return (
        f"{trials} trial{'' if trials == 1 else 's'}, {summary['samples']} samples: "
        f"body angle RMS deviation {summary['body_angle_rms_deg']:.2f}°"
    )


def print_summary(summary: dict[str, Any]) -> None:
    """The comparison as one line on stdout (``measured FILE: ...``)."""
    from rich.markup import escape

    from tailright.cli.common import out_console

    out_console.print(
        f"measured [bold]{escape(summary['file'])}[/]: {summary_text(summary)} from the simulation",
        soft_wrap=True,
        highlight=False,
    )
