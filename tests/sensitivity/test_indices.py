"""The Sobol' estimators on the Ishigami function: SALib (through tailright) and scipy against the analytic indices."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tailright.sensitivity.indices import IncompleteDesign, Problem, design, design_size, indices

A, B = 7.0, 0.1
"""The Ishigami function's usual constants (Ishigami & Homma 1990; Saltelli et al. 2010)."""
N = 2**12


def ishigami(x: np.ndarray) -> np.ndarray:
    """``sin x1 + a sin^2 x2 + b x3^4 sin x1`` for ``x`` of shape ``(3, n)``, each input uniform on [-pi, pi]."""
    return np.sin(x[0]) + A * np.sin(x[1]) ** 2 + B * x[2] ** 4 * np.sin(x[0])


def analytic() -> tuple[np.ndarray, np.ndarray]:
    """The Ishigami function's exact first-order and total indices (from its variance decomposition)."""
    pi = math.pi
    variance = A**2 / 8 + B * pi**4 / 5 + B**2 * pi**8 / 18 + 0.5
    v1, v2, v13 = 0.5 * (1 + B * pi**4 / 5) ** 2, A**2 / 8, 8 * B**2 * pi**8 / 225
    return np.array([v1, v2, 0.0]) / variance, np.array([v1 + v13, v2, v13]) / variance


PROBLEM = Problem(("x1", "x2", "x3"), (-math.pi,) * 3, (math.pi,) * 3)


def test_the_analytic_values_are_the_published_ones() -> None:
    s1, st = analytic()
    assert np.allclose(s1, [0.3139, 0.4424, 0.0], atol=1e-4), s1
    assert np.allclose(st, [0.5576, 0.4424, 0.2437], atol=1e-4), st


def test_salib_recovers_the_ishigami_indices_within_its_intervals() -> None:
    x = design(PROBLEM, N, seed=1)
    assert x.shape == (design_size(3, N, False), 3) == (N * 5, 3)
    found = indices(PROBLEM, "y", ishigami(x.T), seed=1)
    s1, st = analytic()
    for j, path in enumerate(PROBLEM.paths):
        got = found.paths[path]
        assert abs(got.S1 - s1[j]) <= got.S1_conf, f"{path}: S1 {got.S1:.4f} ± {got.S1_conf:.4f}, exact {s1[j]:.4f}"
        assert abs(got.ST - st[j]) <= got.ST_conf, f"{path}: ST {got.ST:.4f} ± {got.ST_conf:.4f}, exact {st[j]:.4f}"
    assert [path for path, _ in found.ranked()] == ["x1", "x2", "x3"]  # by ST: 0.558, 0.442, 0.244


def test_scipy_recovers_the_same_indices_and_agrees_with_salib() -> None:
    from scipy.stats import sobol_indices, uniform

    result = sobol_indices(
        func=ishigami, n=N, dists=[uniform(loc=-math.pi, scale=2 * math.pi)] * 3, rng=np.random.default_rng(1)
    )
    intervals = result.bootstrap(confidence_level=0.95, n_resamples=999)
    s1, st = analytic()
    for name, exact, interval in (("S1", s1, intervals.first_order), ("ST", st, intervals.total_order)):
        low, high = interval.confidence_interval
        assert np.all((low <= exact) & (exact <= high)), f"scipy {name}: exact {exact} outside [{low}, {high}]"
    salib = indices(PROBLEM, "y", ishigami(design(PROBLEM, N, seed=1).T), seed=1)
    for j, path in enumerate(PROBLEM.paths):
        got = salib.paths[path]
        for name, ours, theirs, half in (
            ("S1", got.S1, result.first_order[j], got.S1_conf),
            ("ST", got.ST, result.total_order[j], got.ST_conf),
        ):
            assert abs(ours - theirs) <= half, f"{path} {name}: SALib {ours:.4f} ± {half:.4f}, scipy {theirs:.4f}"


def test_second_order_rows_and_the_x1_x3_interaction() -> None:
    x = design(PROBLEM, 2**10, second_order=True, seed=2)
    assert x.shape == (2**10 * 8, 3)
    found = indices(PROBLEM, "y", ishigami(x.T), second_order=True, seed=2)
    s2, conf = found.second_order[("x1", "x3")]
    exact = analytic()[1][2]  # S13 = ST3 (x3 acts only through x1)
    assert abs(s2 - exact) <= max(conf, 0.05), (s2, conf, exact)
    assert set(found.second_order) == {("x1", "x2"), ("x1", "x3"), ("x2", "x3")}


def test_the_same_seed_gives_the_same_design_and_indices() -> None:
    first, second = design(PROBLEM, 64, seed=3), design(PROBLEM, 64, seed=3)
    assert np.array_equal(first, second)
    assert not np.array_equal(first, design(PROBLEM, 64, seed=4))
    y = ishigami(first.T)
    found = indices(PROBLEM, "y", y, seed=3)
    assert indices(PROBLEM, "y", y, seed=3) == found, "the same seed, the same bootstrap"
    other = indices(PROBLEM, "y", y, seed=4)  # the seed drives the bootstrap of the intervals, not the estimates
    assert [(v.S1, v.ST) for v in other.paths.values()] == [(v.S1, v.ST) for v in found.paths.values()]
    assert None not in [v.S1_conf for v in found.paths.values()]
    conf = [(v.S1_conf, v.ST_conf) for v in found.paths.values()]
    assert [(v.S1_conf, v.ST_conf) for v in other.paths.values()] != conf, "another seed, other intervals"


def test_a_base_size_that_is_not_a_power_of_two_is_refused() -> None:
    with pytest.raises(ValueError, match="power of two"):
        design(PROBLEM, 100)


def test_a_missing_value_is_refused_with_its_rows_never_dropped() -> None:
    y = ishigami(design(PROBLEM, 16).T)
    y[[3, 40]] = np.nan
    with pytest.raises(IncompleteDesign) as caught:
        indices(PROBLEM, "y", y)
    assert caught.value.rows == [3, 40]


def test_a_constant_output_has_undefined_indices_not_zeros() -> None:
    found = indices(PROBLEM, "success", np.ones(design_size(3, 16, False)))
    assert found.constant and found.s1_sum() is None
    assert all(v.as_dict() == {"S1": None, "S1_conf": None, "ST": None, "ST_conf": None} for v in found.paths.values())
