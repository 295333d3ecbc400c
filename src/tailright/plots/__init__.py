"""Figures: the paper's Fig. 4, 5 and 6 layouts and a heatmap, from tables and trajectories; the animation.

Every figure function takes data (a pandas DataFrame: a sweep table or a trajectory frame from
:meth:`tailright.physics.results.Trajectory.to_pandas`) and returns a matplotlib ``Figure``;
:func:`~tailright.plots.figure.save_figure` writes it as PNG or SVG by the file's suffix. matplotlib is
an optional dependency (the ``plot`` extra), imported only when a function runs, always with the
non-interactive Agg backend (:mod:`tailright.plots.figure`); importing this package does not import it.
Without it every function raises a :class:`~tailright.errors.TailrightInputError` that says how to
install it.

Physics stays out: the functions only read columns. Column names carry their units
(``tail_length_cm``, ``righting_time_ms``); :func:`~tailright.plots.labels.column_label` turns them into
axis labels.

The package, one module per figure family:

* :mod:`tailright.plots.figure`: matplotlib on demand, a new figure, the column check, ``save_figure``;
* :mod:`tailright.plots.labels`: axis labels of table columns;
* :mod:`tailright.plots.sweeps`: a sweep table's figures (Fig. 4a, 4b, 6a, 6b, the torque against slope,
  any heatmap);
* :mod:`tailright.plots.montecarlo`: a Monte-Carlo sweep's success probability and trial histogram;
* :mod:`tailright.plots.studies`: an optimisation's Pareto front, Sobol' indices;
* :mod:`tailright.plots.marks`: the moments (impacts, lock, 180 deg, decision, rest) and intervals of one
  maneuver;
* :mod:`tailright.plots.mode_band`: the contact-mode band above the trajectory plot;
* :mod:`tailright.plots.trajectory`: Fig. 5 layout of one maneuver;
* :mod:`tailright.plots.telemetry`: Fig. 8/11 layout (the tail drive's telemetry);
* :mod:`tailright.plots.outline`: the robot's outline in the roll plane;
* :mod:`tailright.plots.animation`: the animation of a maneuver (GIF, MP4).

This package re-exports the public names of the figure modules and lists them, once, in its
``__all__`` (``from tailright import plots; plots.fig4a_figure(table)``); the outline and the animation
keep theirs (``from tailright.plots.animation import animate``).
"""

from __future__ import annotations

from tailright.plots.figure import (
    DEFAULT_DPI,
    DEFAULT_SIZE,
    FIGURE_SUFFIXES,
    INSTALL_HINT,
    require_matplotlib,
    save_figure,
)
from tailright.plots.labels import column_label
from tailright.plots.marks import CONTACT_NAMES, ManeuverMark, maneuver_marks, mode_intervals
from tailright.plots.mode_band import BAND_FONT, CHARACTER_WIDTH, band_labels
from tailright.plots.montecarlo import design_columns, histogram_figure, success_figure
from tailright.plots.studies import pareto_figure, sensitivity_figure
from tailright.plots.sweeps import (
    fig4a_figure,
    fig4b_figure,
    fig6a_figure,
    fig6b_figure,
    friction_label,
    heatmap_figure,
    slope_figure,
    tick_labels,
)
from tailright.plots.telemetry import telemetry_figure
from tailright.plots.trajectory import trajectory_figure

__all__ = [
    "BAND_FONT",
    "CHARACTER_WIDTH",
    "CONTACT_NAMES",
    "DEFAULT_DPI",
    "DEFAULT_SIZE",
    "FIGURE_SUFFIXES",
    "INSTALL_HINT",
    "ManeuverMark",
    "band_labels",
    "column_label",
    "design_columns",
    "fig4a_figure",
    "fig4b_figure",
    "fig6a_figure",
    "fig6b_figure",
    "friction_label",
    "heatmap_figure",
    "histogram_figure",
    "maneuver_marks",
    "mode_intervals",
    "pareto_figure",
    "require_matplotlib",
    "save_figure",
    "sensitivity_figure",
    "slope_figure",
    "success_figure",
    "telemetry_figure",
    "tick_labels",
    "trajectory_figure",
]
