"""Make the tutorial's "measurements" (docs/tutorials/calibrate-your-robot.md): synthetic, by tailright itself.

    python examples/calibration/make_synthetic.py      # rewrites examples/calibration/data/*.csv

A robot builder's three prototypes: the paper's robot with 7, 9 and 12 cm tails, driven by the swing PID from
the 1S LiPo, ten trials each on a wood board. The "true" robot differs from its profile in two places the
calibration is to find: the shell's friction on this board (mu_body 0.45, the profile says 0.40) and the motor's
stall torque under load (27 mN m, the datasheet-derived profile says 29.5). Trial times get 5 ms of Gaussian
noise, the 9 cm tail's telemetry (three trials, 500 Hz) 1.5 deg (the paper's 3-8 ms and 1-2 deg). Seeded: the
files are the same on every machine up to the last printed digit.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from tailright.physics.api import simulate_righting
from tailright.physics.options import SimulationOptions
from tailright.profiles.load import load_controller, load_robot, load_surface
from tailright.profiles.variants import with_component, with_parameters

HIDDEN = {"surface.mu_body": 0.45, "motor.stall_torque": 0.027}
TAILS_CM = (7, 9, 12)
FOLDER = Path(__file__).parent / "data"


def main() -> None:
    rng = np.random.default_rng(2024)
    robot = with_component(load_robot("velociroach"), "controller", load_controller("swing"))
    FOLDER.mkdir(exist_ok=True)
    for cm in TAILS_CM:
        candidate, surface = with_parameters(robot, load_surface("wood"), {**HIDDEN, "tail.length": cm / 100})
        result = simulate_righting(
            candidate, surface, SimulationOptions(flight="physical", trajectory=True, sample_every=1e-3)
        )
        assert result.outcome == "righted" and result.righting_time is not None and result.trajectory is not None
        times = result.righting_time * 1e3 + rng.normal(0.0, 5.0, 10)
        rows = "".join(f"{k + 1},true,{t:.1f}\n" for k, t in enumerate(times))
        (FOLDER / f"tail-{cm}cm.csv").write_text("trial,righted,righting_time_ms\n" + rows)
        if cm == 9:
            sample = np.arange(0.0, 0.5, 0.002)
            lines = []
            for trial in (1, 2, 3):
                angle = np.degrees(np.interp(sample, result.trajectory.time, result.trajectory.body_angle))
                angle += rng.normal(0.0, 1.5, len(sample))
                lines += [f"{trial},{t * 1e3:.0f},{a:.2f}\n" for t, a in zip(sample, angle, strict=True)]
            (FOLDER / "tail-9cm-telemetry.csv").write_text("trial,t_ms,body_angle_deg\n" + "".join(lines))


if __name__ == "__main__":
    main()
