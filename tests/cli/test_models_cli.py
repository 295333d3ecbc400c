"""``tailright quasi-static``, ``aerial`` and ``compare`` through the real command line."""

from __future__ import annotations

import json

import pytest

from .helpers import run_cli as run


def run_json(*args: str) -> dict:
    proc = run(*args, "--json")
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout)


def test_quasi_static_wood_json_and_the_paper_motor_suffices() -> None:
    data = run_json("quasi-static", "--robot", "velociroach", "--surface", "wood")
    for key in (
        "required_torque_mNm", "peak_angle_deg", "critical_angle_deg", "shell_in_cone", "stall_torque_mNm",
        "margin", "feasible", "reason", "motor_suffices",
    ):  # fmt: skip
        assert key in data, key
    assert abs(data["required_torque_mNm"] - 15.53) < 0.05, f"Fig. 4b at r_h 3.5 cm, mu 0.5-ish: 15.5, got {data}"
    assert data["stall_torque_mNm"] == pytest.approx(29.5)
    assert data["motor_suffices"] and data["feasible"] and data["reason"] is None
    assert data["margin"] == pytest.approx(29.5 / data["required_torque_mNm"])
    assert 90.0 < data["critical_angle_deg"] < 90.5 and data["shell_in_cone"] is True


def test_quasi_static_set_and_human_output() -> None:
    data = run_json("quasi-static", "-s", "wood", "--set", "tail.length=5cm")
    assert data["feasible"] is False and data["motor_suffices"] is False and data["reason"]
    proc = run("quasi-static", "-s", "wood")
    assert proc.returncode == 0 and "15.53 mN·m" in proc.stdout and "suffices" in proc.stdout


@pytest.mark.parametrize(("mass", "paper_ms"), [("2.6%", 223.0), ("10.3%", 146.0)])
def test_aerial_matches_fig_6a_at_9_cm(mass: str, paper_ms: float) -> None:
    data = run_json("aerial", "--robot", "velociroach", "--tail-end-mass", mass)
    for key in ("righting_time_ms", "tail_revolutions", "needs_multiple_revolutions", "end_mass_g"):
        assert key in data, key
    assert abs(data["righting_time_ms"] - paper_ms) <= 3, (
        f"Fig. 6a, {mass} at 9 cm: {paper_ms} ms (+/- 3), got {data['righting_time_ms']:.1f}"
    )
    assert data["needs_multiple_revolutions"] is (mass == "2.6%")


def test_aerial_accepts_a_mass_and_tail_length_override() -> None:
    four = run_json("aerial", "--tail-end-mass", "4g")
    assert four["end_mass_g"] == pytest.approx(4.0)
    longer = run_json("aerial", "--tail-end-mass", "4 g", "--set", "tail.length=12cm")
    assert longer["tail_length_cm"] == pytest.approx(12.0)
    assert longer["righting_time_ms"] < four["righting_time_ms"], "Fig. 6a: longer tails right faster"


@pytest.mark.parametrize("bad", ["abc", "-5%", "0%", "5", "0g", "3 cm", "x%"])
def test_aerial_bad_end_mass_is_one_line_and_exit_2(bad: str) -> None:
    proc = run("aerial", "--tail-end-mass", bad)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: --tail-end-mass:"), proc.stderr
    assert proc.stdout == ""


def test_compare_wood_against_fig_6_numbers() -> None:
    data = run_json("compare", "--robot", "velociroach", "--flight", "paper")  # the paper's rule: Fig. 6 numbers
    (wood,) = data["terrestrial"]
    assert wood["surface"] == "wood" and abs(wood["righting_time_ms"] - 235) <= 2, "Table II wood 235 ms"
    light, heavy = data["aerial"]
    assert abs(light["righting_time_ms"] - 223) <= 3 and abs(heavy["righting_time_ms"] - 146) <= 3
    slower = [d["terrestrial_minus_aerial_ms"] for d in data["differences"]]
    assert abs(slower[0] - 12) <= 2 and abs(slower[1] - 89) <= 2, f"section IV: 12 to 89 ms slower, got {slower}"


def test_compare_surfaces_end_masses_and_paper_slip() -> None:
    data = run_json(
        "compare", "-s", "wood", "-s", "high-pile-carpet", "--end-masses", "2.6%,5%,2g", "--paper-slip",
        "--flight", "paper",
    )  # fmt: skip
    assert [t["surface"] for t in data["terrestrial"]] == ["wood", "high-pile-carpet"]
    assert [t["initial_slip_cm_s"] for t in data["terrestrial"]] == [0.0, 12.5]
    assert abs(data["terrestrial"][1]["righting_time_ms"] - 229) <= 2, "Table II high-pile carpet* 229 ms"
    assert len(data["aerial"]) == 3 and len(data["differences"]) == 6
    proc = run("compare", "--end-masses", "2.6%,nope")
    assert proc.returncode == 2 and proc.stderr.startswith("error: --end-masses:")
