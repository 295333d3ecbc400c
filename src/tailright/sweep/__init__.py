"""Parameter sweeps: YAML spec -> points -> parallel model runs -> Parquet tables with provenance.

* :mod:`tailright.sweep.spec` reads and validates a spec and generates its points lazily, from
  :mod:`tailright.sweep.blocks` (the parsers of the spec's blocks), :mod:`tailright.sweep.axes` (what an
  axis path means, its values, the groups of paths that move together) and :mod:`tailright.sweep.points`
  (a point, a chunk of points by column, and their resolution into profiles and options);
* :mod:`tailright.sweep.models` is the registry of models (one module and one function per model);
* :mod:`tailright.sweep.run` runs the points in chunks (:mod:`tailright.sweep.chunk`: a chunk's columns in
  a worker), in this process or in joblib's loky workers (:mod:`tailright.sweep.local`) or on a Dask cluster
  (:mod:`tailright.sweep.cluster`), checkpoints and resumes (:mod:`tailright.sweep.checkpoints`);
* :mod:`tailright.sweep.tables` describes, assembles and compares the tables (their typed columns and
  provenance: :mod:`tailright.io`);
* :mod:`tailright.sweep.uncertain` parses and draws the distributions of a spec's ``uncertain:``
  block (pure; seeded per path and trial);
* :mod:`tailright.sweep.montecarlo` defines a trial's success and derives a Monte-Carlo sweep's
  per-design summary table.
"""

from __future__ import annotations

__all__: list[str] = []
