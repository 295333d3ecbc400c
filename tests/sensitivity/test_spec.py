"""Sensitivity specs: the sweep parser's checks, the design as a sweep, one-line errors naming the key."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from tailright.errors import TailrightInputError
from tailright.sensitivity.spec import SHARED_KEYS, parse_sensitivity_spec
from tailright.sweep.spec import TOP_KEYS as SWEEP_KEYS

RANGES = {
    "tail.length": {"from": "7 cm", "to": "11 cm"},
    "surface.mu_body": {"from": 0.25, "to": 0.4},
}


def spec(**changes: Any) -> dict[str, Any]:
    data: dict[str, Any] = {
        "model": "terrestrial",
        "robot": "velociroach",
        "surface": "wood",
        "options": {"flight": "paper"},
        "axes": dict(RANGES),
        "samples": 8,
    }
    data.update(changes)
    return {k: v for k, v in data.items() if v is not None}


def error(data: dict[str, Any]) -> TailrightInputError:
    with pytest.raises(TailrightInputError) as caught:
        parse_sensitivity_spec(data, source="s.yaml")
    return caught.value


def test_the_shared_keys_are_sweep_keys() -> None:
    assert set(SHARED_KEYS) <= set(SWEEP_KEYS)


def test_the_design_is_a_sweep_of_one_zip_group_inside_the_ranges() -> None:
    parsed = parse_sensitivity_spec(spec(seed=5), source="s.yaml")
    assert parsed.problem.paths == ("tail.length", "surface.mu_body")
    assert parsed.problem.lows == pytest.approx((0.07, 0.25)) and parsed.problem.highs == pytest.approx((0.11, 0.4))
    assert parsed.count == 8 * (2 + 2) == parsed.sweep.count
    assert [[p.path for p in g.paths] for g in parsed.sweep.groups] == [["tail.length", "surface.mu_body"]]
    batch = parsed.sweep.batch(0, parsed.count)
    lengths, mus = np.array(batch.values["tail.length"]), np.array(batch.values["surface.mu_body"])
    assert np.array_equal(np.column_stack([lengths, mus]), parsed.design)
    assert 0.07 <= lengths.min() and lengths.max() <= 0.11 and 0.25 <= mus.min() and mus.max() <= 0.4
    again = parse_sensitivity_spec(spec(seed=5), source="s.yaml")
    assert again.sweep.fingerprint() == parsed.sweep.fingerprint()
    assert parse_sensitivity_spec(spec(seed=6), source="s.yaml").sweep.fingerprint() != parsed.sweep.fingerprint()
    assert parse_sensitivity_spec(spec(second_order=True), source="s.yaml").count == 8 * (2 * 2 + 2)


@pytest.mark.parametrize(
    ("changes", "key", "fragment"),
    [
        ({"samples": 100}, "samples", "power of two"),
        ({"samples": None}, "samples", "missing key"),
        ({"samples": True}, "samples", "power of two"),
        ({"axes": {"tail.length": {"from": "7 cm"}}}, "axes.tail.length.to", "missing range key"),
        (
            {"axes": {"tail.length": {"from": "7 cm", "to": "9 cm", "num": 3}}},
            "axes.tail.length.num",
            "unknown range key",
        ),
        ({"axes": {"tail.length": ["7 cm", "9 cm"]}}, "axes.tail.length", "expected a range"),
        ({"axes": {"tail.length": {"from": "9 cm", "to": "7 cm"}}}, "axes.tail.length", "empty range"),
        ({"axes": {"tail.length": {"from": "7 kg", "to": "9 cm"}}}, "axes.tail.length.from", ""),
        ({"axes": {"tail.lenght": {"from": "7 cm", "to": "9 cm"}}}, "axes.tail.lenght", "did you mean"),
        ({"axes": {"surface": {"from": "wood", "to": "tile"}}}, "axes.surface", "not a number"),
        ({"axes": {"zip": {"tail.length": ["7 cm"]}}}, "axes.zip", "not zip groups"),
        ({"axes": {}}, "axes", "ranges"),
        ({"set": {"tail.length": "9 cm"}}, "axes.tail.length", "already swept"),
        ({"sampling": {"method": "sobol"}}, "sampling", "draws its own design"),
        ({"seed": -1}, "seed", "non-negative"),
        ({"second_order": "yes"}, "second_order", "true or false"),
        ({"sample": 8}, "sample", "did you mean 'samples'"),
    ],
)
def test_a_bad_spec_is_one_error_naming_the_key(changes: dict[str, Any], key: str, fragment: str) -> None:
    exc = error(spec(**changes))
    assert exc.key == key, (exc.key, str(exc))
    assert fragment in exc.message, exc.message
    assert "\n" not in str(exc)
