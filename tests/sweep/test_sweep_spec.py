"""Sweep specs: validation, point counts and order for grid, zip, Sobol and LHS, stable ids."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml

from tailright.errors import TailrightInputError
from tailright.sweep.spec import load_spec, parse_spec

ROOT = Path(__file__).resolve().parents[2]


def spec(text: str, **kw: Any):
    return parse_spec(yaml.safe_load(text), source="t.yaml", text=text, **kw)


def test_grid_is_the_product_of_axes_and_zip_moves_paths_together() -> None:
    s = spec(
        """
model: quasi-static
axes:
  tail.length: {from: 5 cm, to: 15 cm, num: 11}
  zip:
    surface.mu_body: [0, 0.5, 1]
    surface.mu_tail: [0, 0.5, 1]
"""
    )
    assert s.count == 33
    points = list(s.points())
    assert len(points) == 33
    assert points[0].values == {"tail.length": 0.05, "surface.mu_body": 0.0, "surface.mu_tail": 0.0}
    assert points[1].values["surface.mu_body"] == points[1].values["surface.mu_tail"] == 0.5
    assert points[3].values["tail.length"] == pytest.approx(0.06)  # first axis varies slowest
    assert points[-1].values == {"tail.length": 0.15, "surface.mu_body": 1.0, "surface.mu_tail": 1.0}
    assert s.input_columns == ["tail_length_cm", "mu_body", "mu_tail"]
    assert len({p.point_id for p in points}) == 33


def test_shipped_fig6b_spec_has_the_issue_grid() -> None:
    s = load_spec(ROOT / "sweeps" / "fig6b.yaml")
    assert s.model.name == "terrestrial" and s.count == 30
    assert [g.size for g in s.groups] == [6, 5]


@pytest.mark.parametrize("method", ["sobol", "lhs"])
def test_sampling_count_bounds_and_seeded_repeatability(method: str) -> None:
    text = f"""
model: aerial
options: {{end_mass_fraction: 0.05}}
axes:
  surface: [wood, tile]
sampling:
  method: {method}
  n: 100
  seed: 7
  bounds:
    tail.length: {{low: 5 cm, high: 15 cm}}
    motor.stall_torque: {{low: 10 mN*m, high: 40 mN*m}}
"""
    s = spec(text)
    assert s.count == 200
    values = [p.values for p in s.points()]
    assert all(0.05 <= v["tail.length"] <= 0.15 and 0.01 <= v["motor.stall_torque"] <= 0.04 for v in values)
    again = [p.values for p in spec(text).points()]
    assert values == again
    other_seed = [p.values for p in spec(text.replace("seed: 7", "seed: 8")).points()]
    assert values != other_seed
    # Latin hypercube: each of the n strata of every dimension holds exactly one sample
    if method == "lhs":
        strata = sorted(int((v["tail.length"] - 0.05) / 0.1 * 100) for v in values[:100])
        assert strata == list(range(100))


def test_point_is_decoded_directly_and_matches_iteration() -> None:
    s = spec("model: quasi-static\naxes:\n  tail.length: [6 cm, 7 cm]\n  shell.offset: [0 cm, 1 cm, 2 cm]\n")
    listed = list(s.points())
    assert [s.point(i) for i in range(s.count)] == listed
    assert s.point(4).values == {"tail.length": 0.07, "shell.offset": 0.01}


MIXED = """
model: terrestrial
set: {tail.mass: 1 g}
axes:
  tail.length: {from: 3 cm, to: 15 cm, num: 7}
  surface: [wood, tile]
  zip:
    surface.mu_tail: [0.2, 0.4, 0.6]
    options.initial_slip: [0 cm/s, 12.5 cm/s, -0 cm/s]
sampling: {method: sobol, n: 4, seed: 3, bounds: {motor.stall_torque: {low: 10 mN*m, high: 40 mN*m}}}
"""


def _decoded_one_by_one(s: Any, index: int) -> dict[str, Any]:
    """A point's values as the spec defines them: mixed radix, then each group's :meth:`Group.row`."""
    positions = []
    for group in reversed(s.groups):
        index, position = divmod(index, group.size)
        positions.append(position)
    values = {}
    for group, position in zip(s.groups, reversed(positions), strict=True):
        values.update(zip((p.path for p in group.paths), group.row(position), strict=True))
    return values


def test_points_decoded_by_column_are_the_one_by_one_values_to_the_bit() -> None:
    s = spec(MIXED)
    batch = s.batch(0, s.count)
    assert len(batch) == s.count == 7 * 2 * 3 * 4
    for k in range(s.count):
        expected = _decoded_one_by_one(s, k)
        values = batch.point_values(k)
        assert list(values) == list(expected)
        assert all(repr(values[p]) == repr(expected[p]) for p in values), k  # (-0.0 is not 0.0 here)
    middle = s.batch(5, 9)
    assert middle.point_ids == batch.point_ids[5:9] and middle.point_values(0) == batch.point_values(5)


def _id_by_definition(s: Any, values: dict[str, Any]) -> str:
    """A point id as defined: the sha256 of the canonical JSON of the model, the base robot, the surface,
    the parameter values (set, then swept) and the hashed options, joined by ``|``."""
    import hashlib
    import json

    from tailright.profiles.schema import profile_data
    from tailright.sweep.models.model import set_option

    def canonical(data: Any) -> str:
        return json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)

    surface = s.surfaces[values["surface"]] if "surface" in values else s.surface
    sets = [[path, value] for path, value in s.fixed.items()]
    sets += [[p.path, values[p.path]] for p in s.axis_paths if p.kind == "parameter"]
    options = dict(s.options)
    for p in s.axis_paths:
        if p.kind == "option":
            options = set_option(s.model, options, p.option.name, values[p.path])
    parts = [
        canonical({"model": s.model.name, "version": s.model.version, "robot": profile_data(s.robot)}),
        canonical(profile_data(surface)),
        canonical(sets),
        canonical(s.model.canonical_options(options)),
    ]
    return hashlib.sha256("|".join(parts).encode()).hexdigest()[:16]


@pytest.mark.parametrize(
    "text",
    [MIXED, "model: quasi-static\naxes:\n  tail.length: [6 cm, 7 cm]\n", "model: aerial\noptions: {end_mass: 2 g}\n"],
    ids=["mixed", "one-axis", "no-axis"],
)
def test_point_ids_of_a_batch_are_the_defined_hash(text: str) -> None:
    s = spec(text)
    batch = s.batch(0, s.count)
    assert batch.point_ids == [_id_by_definition(s, batch.point_values(k)) for k in range(s.count)]


def test_a_column_is_displayed_as_its_values_one_by_one() -> None:
    s = spec(MIXED)
    batch = s.batch(0, s.count)
    for axis in s.axis_paths:
        values = batch.values[axis.path] + [0.0, -0.0, 0.0] * (axis.kind in ("parameter", "option"))
        assert [repr(v) for v in axis.display_column(values)] == [repr(axis.display(v)) for v in values], axis.path


def test_batch_resolution_equals_resolving_each_point_alone() -> None:
    """Each distinct robot and surface is built once per chunk: the same profiles, options and errors."""
    from tailright.profiles.variants import with_parameters
    from tailright.sweep.models.model import set_option

    s = spec(MIXED)
    batch = s.batch(0, s.count)
    resolved = s.resolver.resolve_batch(batch.values, s.count)
    errors = 0
    for k, got in enumerate(resolved):
        values = batch.point_values(k)
        surface = s.surfaces[values["surface"]]
        parameters = {**s.fixed, **{p.path: values[p.path] for p in s.axis_paths if p.kind == "parameter"}}
        options = set_option(s.model, s.options, "initial_slip", values["options.initial_slip"])
        try:
            expected: Any = (*with_parameters(s.robot, surface, parameters), options)
        except Exception as exc:
            expected = exc
        if isinstance(expected, Exception):
            errors += 1
            assert isinstance(got, type(expected)) and str(got) == str(expected), k
        else:
            assert got == expected, k
            assert repr(got[2]["initial_slip"]) == repr(expected[2]["initial_slip"]), "-0.0 kept apart from 0.0"
    assert errors == 2 * 3 * 4, "the 3 cm tail cannot reach the ground: every such point is an error"


def test_point_id_is_stable_and_depends_on_inputs_and_model_version() -> None:
    text = "model: quasi-static\naxes:\n  tail.length: [6 cm, 7 cm]\n"
    a, b = spec(text), spec(text + "# a comment\n")
    assert [p.point_id for p in a.points()] == [p.point_id for p in b.points()]
    assert a.fingerprint() == b.fingerprint()
    c = spec(text.replace("7 cm", "8 cm"))
    assert a.point(0).point_id == c.point(0).point_id and a.point(1).point_id != c.point(1).point_id
    d = spec("model: quasi-static\noptions: {num_angles: 361}\naxes:\n  tail.length: [6 cm, 7 cm]\n")
    assert a.point(0).point_id != d.point(0).point_id


def test_surface_axis_and_option_zip_as_in_table_ii() -> None:
    s = load_spec(ROOT / "sweeps" / "table2.yaml")
    assert s.count == 7
    points = list(s.points())
    _, surface, options = s.resolve(points[3].values)
    assert surface.name == "low-pile-carpet" and options["initial_slip"] == pytest.approx(0.125)
    assert s.resolve(points[0].values)[2]["initial_slip"] == 0.0
    assert s.input_columns == ["surface", "initial_slip_cm_s"]


def test_set_block_fixes_parameters_and_aerial_end_mass_paths() -> None:
    s = load_spec(ROOT / "sweeps" / "fig4b.yaml")
    robot, surface, _ = s.resolve(s.point(0).values)
    assert surface.mu_body == surface.mu_tail == 0.5 and robot.tail.length == pytest.approx(0.09)
    a = load_spec(ROOT / "sweeps" / "fig6a.yaml")
    _, _, options = a.resolve(a.point(0).values)
    assert options["end_mass_fraction"] == 0.026 and options["end_mass"] is None
    assert a.input_columns == ["end_mass_fraction", "tail_length_cm"]


BAD = [
    ("model: magic\n", "model", "unknown model"),
    ("model: quasi-static\naxes:\n  tail.lenght: [5 cm]\n", "axes.tail.lenght", "did you mean 'tail.length'"),
    ("model: quasi-static\naxes:\n  tail.length: [5]\n", "axes.tail.length[0]", "with a unit"),
    ("model: quasi-static\naxes:\n  tail.length: {from: 5 cm, to: 9 cm}\n", "axes.tail.length.num", "missing"),
    (
        "model: quasi-static\naxes:\n  zip:\n    surface.mu_body: [0, 1]\n    surface.mu_tail: [0, 1, 2]\n",
        "axes.zip",
        "same number of values",
    ),
    ("model: quasi-static\nsampling: {method: halton, n: 8, bounds: {}}\n", "sampling.method", "sobol"),
    ("model: terrestrial\noptions: {flight: bouncy}\n", "options.flight", "paper"),
    ("model: terrestrial\naxes:\n  aerial.end_mass: [2 g]\n", "axes.aerial.end_mass", "aerial model"),
    ("model: aerial\naxes:\n  tail.length: [9 cm]\n", "axes", "end mass"),
    ("model: quasi-static\naxes:\n  surface: [wood, lava]\n", "axes.surface[1]", "unknown surface"),
    ("model: quasi-static\nset: {tail.length: 9 cm}\naxes:\n  tail.length: [8 cm]\n", "axes.tail.length", "already"),
    ("model: quasi-static\nsweep: {}\n", "sweep", "unknown spec key"),
]


@pytest.mark.parametrize(("text", "key", "fragment"), BAD)
def test_bad_specs_name_the_key(text: str, key: str, fragment: str) -> None:
    with pytest.raises(TailrightInputError) as info:
        spec(text)
    assert info.value.source == "t.yaml" and info.value.key == key, (info.value.source, info.value.key)
    assert fragment in str(info.value), str(info.value)
