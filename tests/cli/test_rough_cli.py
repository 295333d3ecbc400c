"""Rough ground and roll direction through the real command line (issue 13)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from tests.cli.helpers import run_cli


def simulate_json(*args: str) -> dict:
    proc = run_cli("simulate", "-s", "loose-rocks", "--flight", "physical", *args, "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_terrain_seed_runs_and_another_seed_differs() -> None:
    three, again, four = (
        simulate_json("--terrain-seed", "3"),
        simulate_json("--terrain-seed", "3"),
        simulate_json("--set", "surface.terrain_seed=4"),
    )
    assert three == again, "the same seed, the same run"
    assert three["righting_time_ms"] != four["righting_time_ms"]
    assert three["events"] != four["events"]


def test_roll_best_reports_both_directions() -> None:
    data = simulate_json("--terrain-seed", "3", "--roll", "best")
    assert data["roll_direction"] in ("uphill", "downhill")
    assert set(data["rolls"]) == {"uphill", "downhill"}
    chosen = data["rolls"][data["roll_direction"]]
    assert chosen["righting_time_ms"] == data["righting_time_ms"]
    downhill = simulate_json("--terrain-seed", "3", "--roll", "downhill")
    assert downhill["roll_direction"] == "downhill" and "rolls" not in downhill
    assert data["rolls"]["downhill"]["events"] == downhill["events"]


def test_paper_flight_on_rough_rocks_notes_the_mean_plane() -> None:
    proc = run_cli("simulate", "-s", "loose-rocks", "--terrain-seed", "2", "--json")
    assert proc.returncode == 0, proc.stderr
    assert "keeps the flat mean plane" in " ".join(proc.stderr.split())
    flat = run_cli("simulate", "-s", "loose-rocks", "--set", "surface.roughness=0cm", "--json")
    assert json.loads(proc.stdout) == json.loads(flat.stdout)


def test_bad_rough_ground_is_a_one_line_error_naming_the_key(tmp_path: Path) -> None:
    bad = tmp_path / "bumpy.yaml"
    bad.write_text("name: bumpy\nmu_body: 0.3\nmu_tail: 0.5\nroughness: 1 cm\n")
    proc = run_cli("simulate", "-s", str(bad))
    assert proc.returncode == 2
    message = proc.stderr.strip()
    assert len(message.splitlines()) == 1 and "roughness_length" in message and "bumpy.yaml" in message, message
    proc = run_cli("simulate", "--set", "surface.roughness=-1cm")
    assert proc.returncode == 2 and "surface.roughness" in proc.stderr
    proc = run_cli("simulate", "--set", "surface.terrain_seed=1.5")
    assert proc.returncode == 2 and "surface.terrain_seed" in proc.stderr


def test_sweep_over_terrain_seeds_with_best_roll(tmp_path: Path) -> None:
    spec = tmp_path / "rocks.yaml"
    spec.write_text(
        "model: terrestrial\nrobot: velociroach\nsurface: loose-rocks\n"
        "options: {flight: physical, initial_slip: 12.5 cm/s, roll: best}\n"
        "axes:\n  surface.terrain_seed: [1, 2]\n"
    )
    out = tmp_path / "rocks.parquet"
    proc = run_cli("sweep", str(spec), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    table = pd.read_parquet(out)
    assert list(table["terrain_seed"]) == [1.0, 2.0]
    for column in (
        "roll_direction",
        "uphill_righted",
        "uphill_righting_time_ms",
        "downhill_righted",
        "downhill_righting_time_ms",
    ):
        assert column in table.columns, column
    assert table["righting_time_ms"].nunique() == 2
    for _, row in table.iterrows():
        assert row["righting_time_ms"] == row[f"{row['roll_direction']}_righting_time_ms"]
        one = simulate_json(
            "--terrain-seed",
            str(int(row["terrain_seed"])),
            "--initial-slip",
            "12.5cm/s",
            "--solver",
            "fast",
            "--roll",
            "best",
        )
        assert one["roll_direction"] == row["roll_direction"]
        assert one["rolls"]["downhill"]["righting_time_ms"] == row["downhill_righting_time_ms"]


def test_motor_size_compares_on_the_mean_plane_unless_seeded() -> None:
    def sizing(*args: str) -> tuple[dict, str]:
        proc = run_cli("motor-size", "-s", "loose-rocks", "--paper-slip", *args, "--json")
        assert proc.returncode == 0, proc.stderr
        return json.loads(proc.stdout), " ".join(proc.stderr.split())

    mean, note = sizing()
    assert "compared on the mean plane" in note
    flat, _ = sizing("--set", "surface.roughness=0cm")
    seeded, _ = sizing("--terrain-seed", "3", "--roll", "best")
    assert mean["motors"] == flat["motors"], "no seed: the mean plane"
    assert seeded["roll"] == "best" and mean["roll"] == "uphill"
    assert seeded["motors"] != mean["motors"], "a seed runs the rough profile"
