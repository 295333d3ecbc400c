"""The Pareto front: mutually non-dominated, and every other feasible point dominated by it."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from tailright.optimize.pareto import dominates, pareto_mask

MIN2 = ["minimize", "minimize"]


def test_dominates_needs_no_worse_everywhere_and_better_somewhere():
    assert dominates([1, 1], [2, 1], MIN2)
    assert not dominates([1, 1], [1, 1], MIN2)  # equal points do not dominate each other
    assert not dominates([1, 3], [2, 1], MIN2)
    assert dominates([2, 1], [1, 1], ["maximize", "minimize"])


def test_front_of_a_small_set_infeasible_and_undefined_left_out():
    values = [[1, 5], [2, 2], [5, 1], [3, 3], [0, 0], None, [2, 2]]
    feasible = [True, True, True, True, False, True, True]
    assert pareto_mask(values, MIN2, feasible) == [True, True, True, False, False, False, True]
    assert pareto_mask([[float("inf"), 0.0], [1.0, 1.0]], MIN2) == [False, True]


def test_one_objective_front_is_every_point_at_the_best_value():
    assert pareto_mask([[3.0], [1.0], [2.0], [1.0]], ["minimize"]) == [False, True, False, True]
    assert pareto_mask([[3.0], [1.0], [3.0]], ["maximize"]) == [True, False, True]


points = st.lists(st.lists(st.integers(0, 6).map(float), min_size=3, max_size=3), min_size=1, max_size=40)


@settings(max_examples=200, deadline=None)
@given(points, st.lists(st.sampled_from(["minimize", "maximize"]), min_size=3, max_size=3))
def test_front_is_mutually_non_dominated_and_dominates_the_rest(values, directions):
    mask = pareto_mask(values, directions)
    front = [v for v, m in zip(values, mask, strict=True) if m]
    assert front
    for a in front:
        assert not any(dominates(b, a, directions) for b in front)
    for v, m in zip(values, mask, strict=True):
        if not m:
            assert any(dominates(f, v, directions) for f in front)
    # the result does not depend on the order of the points
    assert pareto_mask(values[::-1], directions)[::-1] == mask
