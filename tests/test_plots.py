"""Plot and animation functions on the committed paper tables and a real maneuver."""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd
import pytest
from PIL import Image

from tailright import plots
from tailright.errors import TailrightInputError
from tailright.physics.api import simulate_righting
from tailright.physics.options import SimulationOptions
from tailright.plots.animation import animate, frame_indices
from tailright.plots.outline import RobotOutline, shell_contact_point, shell_outline
from tailright.profiles.schema import Robot, Surface

SWEEPS = Path(__file__).resolve().parents[1] / "sweeps"


@pytest.fixture(scope="module")
def wood_frame(paper_robot: Robot) -> pd.DataFrame:
    result = simulate_righting(paper_robot, Surface("wood", 0.4, 0.5), SimulationOptions(trajectory=True))
    assert result.trajectory is not None
    return result.trajectory.to_pandas()


def _table(name: str) -> pd.DataFrame:
    return pd.read_parquet(SWEEPS / f"{name}.parquet")


@pytest.mark.parametrize(
    ("make", "table"),
    [
        (lambda t: plots.fig4a_figure(t, stall_torque_mNm=29.5), "fig4a"),
        (plots.fig4b_figure, "fig4b"),
        (plots.fig6a_figure, "fig6a"),
        (plots.fig6b_figure, "fig6b"),
        (lambda t: plots.heatmap_figure(t, x="tail_length_cm", y="mu_body", z="righting_time_ms"), "fig6b"),
    ],
)
def test_table_figures_write_pngs_of_the_requested_size(tmp_path: Path, make, table: str) -> None:
    out = plots.save_figure(make(_table(table)), tmp_path / f"{table}.png", dpi=100)
    assert out.stat().st_size > 10_000
    with Image.open(out) as image:
        assert image.size == (800, 500), "8 x 5 in at 100 dpi"


def test_fig4a_draws_one_line_per_mu_and_the_stall_torque(tmp_path: Path) -> None:
    figure = plots.fig4a_figure(_table("fig4a"), stall_torque_mNm=29.5, motor_label="paper motor")
    ax = figure.axes[0]
    labels = [line.get_label() for line in ax.get_lines() if not line.get_label().startswith("_")]
    assert [lb for lb in labels if lb.startswith("$\\mu$")] == ["$\\mu$ = 0", "$\\mu$ = 0.5", "$\\mu$ = 1"]
    assert "paper motor: 29.5 mN·m" in labels
    assert ax.get_xlabel() == "tail length $l_t$ (cm)" and ax.get_ylabel() == "required tail torque (mN·m)"


def test_fig6b_marks_failed_tail_lengths_without_inventing_a_time() -> None:
    table = _table("fig6b")
    failed = sorted(set(table.loc[~table["righted"], "tail_length_cm"]))
    assert failed == [5.0], "the 5 cm tail does not right in the model (see docs/model/validation.md)"
    ax = plots.fig6b_figure(table).axes[0]
    marks = [line for line in ax.get_lines() if line.get_linestyle() == ":"]
    assert [list(line.get_xdata()) for line in marks] == [[5.0, 5.0]], "one vertical line at 5 cm"
    data = [line for line in ax.get_lines() if line not in marks]
    drawn = [(x, y) for line in data for x, y in zip(line.get_xdata(), line.get_ydata(), strict=True)]
    assert all(math.isnan(y) for x, y in drawn if x == 5.0), "no point drawn at 5 cm: a failure has no time"
    assert [t.get_text() for t in ax.texts] == ["5 of 5 $\\mu$\nnot righted"]


def test_trajectory_figure_shades_the_flight_and_bands_the_modes(tmp_path: Path, wood_frame, paper_robot) -> None:
    figure = plots.trajectory_figure(wood_frame, weight=paper_robot.weight)
    band, _angles, forces, torque = figure.axes
    texts = [t.get_text() for t in band.texts]
    assert texts == ["shell slip+ / tail slip-", "flight (constant rates)"]
    peak = max(line.get_ydata().max() for line in forces.get_lines() if "E_2" in line.get_label())
    assert 1.09 < peak < 1.15, "Fig. 5: shell normal force peaks at 112 % of the weight"
    assert torque.get_xlabel() == "time (ms)" and forces.get_ylabel() == "contact force (× weight)"
    out = plots.save_figure(figure, tmp_path / "fig5.svg")
    assert out.read_text().startswith("<?xml") and "<dc:date>" not in out.read_text()


def test_svg_and_png_are_deterministic(tmp_path: Path) -> None:
    for suffix in (".png", ".svg"):
        a = plots.save_figure(plots.fig6a_figure(_table("fig6a")), tmp_path / f"a{suffix}").read_bytes()
        b = plots.save_figure(plots.fig6a_figure(_table("fig6a")), tmp_path / f"b{suffix}").read_bytes()
        assert a == b, suffix


def test_column_labels_carry_units() -> None:
    assert plots.column_label("righting_time_ms") == "righting time $t_r$ (ms)"
    assert plots.column_label("peak_angle_deg") == "peak angle (°)"
    assert plots.column_label("initial_slip_cm_s") == "initial slip (cm/s)"
    assert plots.column_label("motor_work_J") == "motor work (J)"


def test_bad_inputs_are_one_line_errors(tmp_path: Path) -> None:
    with pytest.raises(TailrightInputError, match=r"\.png or \.svg"):
        plots.save_figure(plots.fig6a_figure(_table("fig6a")), tmp_path / "x.jpg")
    with pytest.raises(TailrightInputError, match="needs the column"):
        plots.fig4b_figure(_table("fig6a"))


def test_missing_matplotlib_gives_the_install_hint(no_matplotlib: None) -> None:
    with pytest.raises(TailrightInputError) as info:
        plots.fig6a_figure(_table("fig6a"))
    assert str(info.value) == "plotting needs matplotlib: pip install 'tailright[plot]'"


def test_frame_indices_one_per_sampled_time() -> None:
    times = [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.2]
    assert frame_indices(times, 1.0) == [0, 2, 4, 6, 7]
    assert frame_indices(times, 0.1) == list(range(8)), "never the same row twice"
    with pytest.raises(TailrightInputError):
        frame_indices(times, 0.0)


def test_shell_geometry_follows_the_conventions(paper_robot: Robot) -> None:
    outline = RobotOutline.from_robot(paper_robot)
    # inverted at rest: C.o.M. r_h above the ground, shell below it, lowest point on the ground under the C.o.M.
    x, y = shell_contact_point(outline, 0.0, 3.5, 0.0)
    assert abs(x) < 1e-9 and abs(y) < 1e-9
    points = shell_outline(outline, 0.0, 3.5, 0.0)
    assert points[:, 1].max() == pytest.approx(3.5) and abs(points[:, 0]).max() == pytest.approx(5.5)


def test_animation_has_one_frame_per_sampled_time(tmp_path: Path, wood_frame, paper_robot) -> None:
    out = tmp_path / "wood.gif"
    count = animate(wood_frame, RobotOutline.from_robot(paper_robot), out, fps=10, frame_step_ms=20.0, dpi=40)
    expected = frame_indices(wood_frame["t_ms"].to_numpy(), 20.0)
    assert count == len(expected) == 13, "0, 20, ..., 220 ms and the last sample (234.8 ms)"
    with Image.open(out) as gif:
        assert gif.n_frames == count
        assert gif.size == (256, 192), "6.4 x 4.8 in at 40 dpi"


def test_mp4_without_ffmpeg_says_so(tmp_path: Path, wood_frame, paper_robot, monkeypatch) -> None:
    from matplotlib import animation as mpl_animation

    monkeypatch.setattr(mpl_animation.writers, "is_available", lambda name: False)
    with pytest.raises(TailrightInputError, match="ffmpeg"):
        animate(wood_frame, RobotOutline.from_robot(paper_robot), tmp_path / "a.mp4")


def _legend(ax) -> list[str]:
    return [line.get_label() for line in ax.get_lines() if not line.get_label().startswith("_")]


def test_fig6b_legend_gives_both_frictions_when_they_differ() -> None:
    table = _table("fig6b")
    assert "$\\mu$ = 0.5" in _legend(plots.fig6b_figure(table).axes[0]), "uniform mu: one coefficient"
    split = table.assign(mu_tail=table["mu_body"] + 0.1)
    labels = _legend(plots.fig6b_figure(split).axes[0])
    assert "$\\mu_b$ = 0.3, $\\mu_t$ = 0.4" in labels, labels
    only_body = table.drop(columns=["mu_tail"])  # mu_body swept, mu_tail fixed by the table's surface
    labels = _legend(plots.fig6b_figure(only_body, mu_tail=0.5).axes[0])
    assert "$\\mu_b$ = 0.1, $\\mu_t$ = 0.5" in labels and "$\\mu$ = 0.5" in labels, labels


def test_heatmap_ticks_have_sensible_significant_digits() -> None:
    assert plots.tick_labels([5.0, 6.111111111, 7.222222222, 15.0]) == ["5", "6.11", "7.22", "15"]
    assert plots.tick_labels([1.0, 1.0001]) == ["1", "1.0001"], "more digits only where labels would collide"
    assert plots.tick_labels(["wood", "tile"]) == ["wood", "tile"]
    lengths = [5 + 10 * k / 9 for k in range(10)]  # linspace(5, 15, 10): 6.11111, 7.22222, ...
    table = pd.DataFrame(
        [{"tail_length_cm": x, "mu_body": mu, "righting_time_ms": 200 + x + mu} for x in lengths for mu in (0.1, 0.3)]
    )
    ax = plots.heatmap_figure(table, x="tail_length_cm", y="mu_body", z="righting_time_ms").axes[0]
    ticks = [t.get_text() for t in ax.get_xticklabels()]
    assert ticks[:3] == ["5", "6.11", "7.22"], ticks


def test_sensitivity_bars_are_ranked_by_total_index_with_their_intervals(tmp_path: Path) -> None:
    def entry(s1: float | None, st: float | None) -> dict[str, float | None]:
        return {"S1": s1, "S1_conf": None if s1 is None else 0.05, "ST": st, "ST_conf": None if st is None else 0.04}

    result = {
        "outputs": {
            "righting_time_ms": {"tail.length": entry(0.02, 0.03), "motor.stall_torque": entry(0.8, 0.83)},
            "success": {"tail.length": entry(None, None), "motor.stall_torque": entry(None, None)},
        }
    }
    figure = plots.sensitivity_figure(result)
    times, success = figure.axes
    assert [t.get_text() for t in times.get_xticklabels()] == ["motor.stall_torque", "tail.length"]
    from matplotlib.container import BarContainer

    s1_bars, st_bars = [c for c in times.containers if isinstance(c, BarContainer)]
    assert [round(b.get_height(), 3) for b in s1_bars.patches] == [0.8, 0.02]
    assert [round(b.get_height(), 3) for b in st_bars.patches] == [0.83, 0.03]
    assert "constant over the design" in success.texts[0].get_text()
    assert tuple(figure.get_size_inches()) == (8.0, 6.4)  # 3.2 inches per output
    plots.save_figure(figure, tmp_path / "bars.png")
    with pytest.raises(TailrightInputError, match="expected"):
        plots.sensitivity_figure({"indices": {}})


def test_mode_band_labels_only_the_intervals_they_fit() -> None:
    from tailright.plots import band_labels

    intervals = [(0.0, 1.0, "shell slip+ / tail slip-"), (1.0, 2.0, "shell off / tail slip-"), (2.0, 200.0, "off")]
    shown = band_labels(intervals, 200.0, 6.8)  # 8-inch figure: 1 ms of 200 is 0.03 inch
    assert shown == [None, None, "off"], "the first milliseconds' labels would overlap: the legend names them"
    assert band_labels([(0.0, 100.0, "shell slip+ / tail slip-")], 200.0, 6.8) == ["shell slip+ / tail slip-"]


def test_animation_reports_its_progress_frame_by_frame(tmp_path: Path, wood_frame, paper_robot) -> None:
    seen: list[tuple[int, int]] = []
    count = animate(
        wood_frame, RobotOutline.from_robot(paper_robot), tmp_path / "a.gif", fps=10, frame_step_ms=40.0, dpi=30,
        on_frame=lambda done, total: seen.append((done, total)),
    )  # fmt: skip
    assert [done for done, _ in seen] == list(range(1, count + 1)) and {total for _, total in seen} == {count}


def test_pareto_legend_counts_what_it_draws() -> None:
    import pandas as pd

    from tailright.plots import pareto_figure

    table = pd.DataFrame(
        {
            "trial": [0, 1, 2, 3],
            "state": ["complete"] * 4,
            "feasible": [True, True, False, False],
            "pareto": [True, False, False, False],
            "a": [1.0, 2.0, 3.0, float("nan")],  # an infeasible trial without a value: counted, not drawn
            "b": [2.0, 1.0, 0.5, 0.4],
        }
    )
    figure = pareto_figure(table, [{"column": "a", "direction": "minimize"}, {"column": "b", "direction": "minimize"}])
    labels = [text.get_text() for text in figure.axes[0].get_legend().get_texts()]
    assert "infeasible (1 drawn; 1 without a value)" in labels
    offsets = figure.axes[0].collections[0].get_offsets()
    assert len(offsets) == 1
