"""Global sensitivity (``tailright sensitivity``): Sobol' indices over a sweep spec's ranges, with SALib.

* :mod:`tailright.sensitivity.spec` parses a spec (a sweep spec whose axes are ranges, plus
  ``samples``, ``seed``, ``second_order``) into a design that runs as a sweep;
* :mod:`tailright.sensitivity.indices` is the math: the Saltelli design and the estimators (pure);
* :mod:`tailright.sensitivity.run` evaluates the design through the sweep runner and refuses an
  incomplete one (failed points, undefined times) before analysing it.
"""

from __future__ import annotations

__all__: list[str] = []
