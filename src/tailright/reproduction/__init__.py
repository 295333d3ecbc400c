"""The paper-reproduction report: every published number the models compute, beside tailright's value.

:func:`~tailright.reproduction.checks.compute_checks` turns the paper's tables (``fig4a``, ``fig4b``,
``fig6a``, ``fig6b``, ``table2``: sweep tables from ``sweeps/*.yaml``) and the wood maneuver (Fig. 5)
into a list of :class:`~tailright.reproduction.checks.Check` rows: the published value, tailright's,
the deviation, the tolerance (the same as the physics tests in ``tests/physics/``) and
``pass``/``fail``. :func:`~tailright.reproduction.report.write_report` writes ``README.md`` (a
Markdown table, then the figures beside the paper's captions) and the PNGs.

Rows that are known not to reproduce are in :data:`~tailright.reproduction.checks.EXPECTED_FAILURES`
with the reason; the report says so beside them. ``tailright reproduce`` exits 1 when any *other*
row fails, so CI catches a regression. The Markdown holds no time stamp or commit: the same inputs
give the same bytes, and the committed copy only changes when a number does.

* :mod:`tailright.reproduction.inputs` reads (or runs) the sweep tables and simulates the two
  maneuvers drawn with trajectories (Fig. 5 on wood, Fig. 8's swing telemetry);
* :mod:`tailright.reproduction.checks` holds the :class:`~tailright.reproduction.checks.Check` row,
  the known failures and one function per figure or table of the paper;
* :mod:`tailright.reproduction.experiments` writes the "Simulation vs experiment" section (Table II's
  measurements beside the simulations, the actuation's sensitivity, the reflex);
* :mod:`tailright.reproduction.montecarlo` writes the "Success probability beside the experiments"
  section (every Table II surface as a Monte-Carlo sweep);
* :mod:`tailright.reproduction.figures` holds the paper's captions and how to draw each figure;
* :mod:`tailright.reproduction.readme` writes the README's Markdown, with the formatting of
  :mod:`tailright.reproduction.text`;
* :mod:`tailright.reproduction.report` computes every part and writes the report folder.

``write_report``, ``load_tables``, ``run_tables``, ``wood_maneuver``, ``compute_checks``, ``markdown``,
``Check``, ``Report``, ``EXPECTED_FAILURES``, ``CAPTIONS`` and ``TABLE_NAMES`` are importable from
``tailright.reproduction`` itself.
"""

from __future__ import annotations

from tailright.reproduction.checks import EXPECTED_FAILURES, Check, compute_checks
from tailright.reproduction.figures import CAPTIONS
from tailright.reproduction.inputs import TABLE_NAMES, load_tables, run_tables, wood_maneuver
from tailright.reproduction.readme import markdown
from tailright.reproduction.report import Report, write_report

__all__ = [
    "CAPTIONS",
    "EXPECTED_FAILURES",
    "TABLE_NAMES",
    "Check",
    "Report",
    "compute_checks",
    "load_tables",
    "markdown",
    "run_tables",
    "wood_maneuver",
    "write_report",
]
