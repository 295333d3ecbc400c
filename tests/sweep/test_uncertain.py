"""Distributions of uncertain inputs (tailright.sweep.uncertain): parsing, the seeding rule, the Wilson interval."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import stats

from tailright.errors import TailrightInputError
from tailright.sweep.uncertain import Distribution, draw, parse_distribution, uniforms, wilson_interval


def parse(raw, *, numeric: bool = True, integer_only: bool = False) -> Distribution:
    return parse_distribution(
        raw,
        parse_value=lambda v, key: v,
        numeric=numeric,
        integer_only=integer_only,
        source="t.yaml",
        key="uncertain.x",
    )


def test_wilson_interval_matches_the_hand_computed_value() -> None:
    # 8 of 10 (the paper's loose rocks), z = 1.96: p = 0.8, centre = (0.8 + 0.19208) / 1.38416 = 0.716738,
    # half = 1.96 sqrt(0.016 + 0.009604) / 1.38416 = 0.226581 -> [0.490157, 0.943319] (the tabulated 0.490, 0.943)
    low, high = wilson_interval([8], [10], z=1.96)
    assert low[0] == pytest.approx(0.490157, abs=1e-6), "Wilson low of 8/10"
    assert high[0] == pytest.approx(0.943319, abs=1e-6), "Wilson high of 8/10"
    low, high = wilson_interval([0, 64], [64, 64])
    assert low[0] == 0.0 and high[1] == 1.0
    assert high[0] == pytest.approx(1.959963984540054**2 / (64 + 1.959963984540054**2)), "0 of n: z²/(n+z²)"
    low, high = wilson_interval([0], [0])
    assert math.isnan(low[0]) and math.isnan(high[0])


def test_trial_k_does_not_depend_on_the_trial_count_and_paths_have_their_own_streams() -> None:
    normal = parse({"dist": "normal", "mean": 1.2, "std": 0.12})
    few, many = draw(normal, 7, "surface.mu_tail", 10), draw(normal, 7, "surface.mu_tail", 1000)
    assert few == many[:10]
    assert draw(normal, 7, "surface.mu_body", 10) != few, "another path, another stream"
    assert draw(normal, 8, "surface.mu_tail", 10) != few, "another seed, other draws"
    u = uniforms(7, "p", 100_000)
    assert 0.0 < u.min() and u.max() < 1.0


@pytest.mark.parametrize(
    ("raw", "reference"),
    [
        ({"dist": "normal", "mean": 1.2, "std": 0.12}, stats.norm(1.2, 0.12)),
        (
            {"dist": "truncnormal", "mean": 0.3, "std": 0.2, "low": 0.0, "high": 0.6},
            stats.truncnorm(-1.5, 1.5, loc=0.3, scale=0.2),
        ),
        ({"dist": "uniform", "low": 0.3, "high": 0.4}, stats.uniform(0.3, 0.1)),
        ({"dist": "lognormal", "median": 2.0, "sigma": 0.25}, stats.lognorm(s=0.25, scale=2.0)),
    ],
    ids=["normal", "truncnormal", "uniform", "lognormal"],
)
def test_draws_follow_their_distribution(raw, reference) -> None:
    values = np.array(draw(parse(raw), 1, "x", 4000))
    assert stats.kstest(values, reference.cdf).pvalue > 1e-3
    if raw["dist"] == "truncnormal":
        assert values.min() >= 0.0 and values.max() <= 0.6


def test_integers_are_inclusive_and_choice_follows_its_weights() -> None:
    integers = draw(parse({"dist": "integers", "low": 0, "high": 3}), 2, "x", 4000)
    assert set(integers) == {0, 1, 2, 3} and all(type(v) is int for v in integers)
    choice = draw(parse({"dist": "choice", "values": ["wood", "tile"], "weights": [3, 1]}), 2, "x", 4000)
    assert choice.count("wood") / 4000 == pytest.approx(0.75, abs=0.03)


@pytest.mark.parametrize(
    ("raw", "key", "message"),
    [
        ({"dist": "gauss", "mean": 1, "std": 1}, "uncertain.x.dist", "unknown distribution 'gauss'"),
        ({"mean": 1, "std": 1}, "uncertain.x.dist", "missing key dist"),
        ({"dist": "normal", "mean": 1}, "uncertain.x.std", "missing key for normal"),
        ({"dist": "normal", "mean": 1, "std": 1, "low": 0}, "uncertain.x.low", "unknown key for normal"),
        ({"dist": "normal", "mean": 1, "std": 0}, "uncertain.x.std", "std must be positive"),
        ({"dist": "uniform", "low": 2, "high": 1}, "uncertain.x.high", "high must exceed low"),
        ({"dist": "lognormal", "median": 1, "sigma": -1}, "uncertain.x.sigma", "sigma must be positive"),
        ({"dist": "integers", "low": 0.5, "high": 3}, "uncertain.x.low", "whole number"),
        ({"dist": "choice", "values": []}, "uncertain.x.values", "non-empty list"),
        ({"dist": "choice", "values": [1, 2], "weights": [1]}, "uncertain.x.weights", "2 weights"),
        ({"dist": "choice", "values": [1, 2], "weights": [0, 0]}, "uncertain.x.weights", "all be zero"),
    ],
    ids=lambda v: v if isinstance(v, str) else None,
)
def test_bad_distributions_are_one_line_errors_naming_the_key(raw, key, message) -> None:
    with pytest.raises(TailrightInputError, match=message) as info:
        parse(raw)
    assert info.value.key == key and info.value.source == "t.yaml"
    assert "\n" not in str(info.value)


def test_names_take_choice_and_whole_numbers_take_no_continuous_distribution() -> None:
    with pytest.raises(TailrightInputError, match="takes names"):
        parse({"dist": "normal", "mean": 1, "std": 1}, numeric=False)
    with pytest.raises(TailrightInputError, match="whole numbers"):
        parse({"dist": "uniform", "low": 1, "high": 2}, integer_only=True)
