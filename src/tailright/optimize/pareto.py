"""Non-dominated designs: the Pareto front of the feasible trials.

Pure functions over plain sequences. A point ``a`` dominates ``b`` when it is no worse in every
objective and better in at least one (directions ``minimize``/``maximize``). The front is the set of
feasible points that no other feasible point dominates; points with equal objective values do not
dominate each other, so duplicates of a front point are on the front too. With one objective the
front is every feasible point at the best value.
"""

from __future__ import annotations

import math
from collections.abc import Sequence


def dominates(a: Sequence[float], b: Sequence[float], directions: Sequence[str]) -> bool:
    """Whether ``a`` dominates ``b`` (no worse everywhere, better somewhere)."""
    better = False
    for x, y, direction in zip(a, b, directions, strict=True):
        if direction == "maximize":
            x, y = -x, -y
        if x > y:
            return False
        if x < y:
            better = True
    return better


def pareto_mask(
    values: Sequence[Sequence[float] | None], directions: Sequence[str], feasible: Sequence[bool] | None = None
) -> list[bool]:
    """``True`` for each point on the front of the feasible points with finite values (``None``: not a point).

    Sorting by the first objective makes one pass enough to skip most comparisons; the result does
    not depend on the order of the points.
    """
    n = len(values)
    ok = [
        values[i] is not None and (feasible is None or bool(feasible[i])) and all(math.isfinite(v) for v in values[i])  # type: ignore[union-attr]
        for i in range(n)
    ]
    candidates = [i for i in range(n) if ok[i]]
    sign = -1.0 if directions and directions[0] == "maximize" else 1.0
    candidates.sort(key=lambda i: sign * values[i][0])  # type: ignore[index]
    front: list[int] = []
    for i in candidates:
        point = values[i]
        assert point is not None
        if any(dominates(values[j], point, directions) for j in front):  # type: ignore[arg-type]
            continue
        front = [j for j in front if not dominates(point, values[j], directions)]  # type: ignore[arg-type]
        front.append(i)
    mask = [False] * n
    for i in front:
        mask[i] = True
    return mask


__all__ = ["dominates", "pareto_mask"]
