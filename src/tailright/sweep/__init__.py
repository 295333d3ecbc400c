"""Parameter sweeps: YAML spec -> points -> parallel model runs -> Parquet tables with provenance.

* :mod:`tailright.sweep.spec` reads and validates a spec and generates its points lazily;
* :mod:`tailright.sweep.models` is the registry of models (one function per model);
* :mod:`tailright.sweep.run` runs the points in chunks (joblib: loky or dask), checkpoints
  and resumes;
* :mod:`tailright.sweep.tables` writes, describes and compares the tables.
"""

from __future__ import annotations

__all__: list[str] = []
