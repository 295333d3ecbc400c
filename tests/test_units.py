"""The quantity grammar: one number, then a unit expression; nothing pint could evaluate as arithmetic.

Issue 16: pint evaluates a whole string as an expression, so ``12,5 cm`` was read as 125 cm,
``12cm=3`` and ``12cm 3`` as 36 cm and ``12.5.3cm`` as 3.75 cm. Each must be an error now, and
every form the documentation shows must keep its value (to the bit).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from tailright.errors import TailrightInputError
from tailright.profiles.load import load_profile_of_kind
from tailright.profiles.overrides import parse_override
from tailright.units import parse_quantity, split_quantity

GRAMMAR_ERROR = "expected a number and a unit such as"

# SI factors written out by hand (not taken from pint), per dimension.
UNIT_FACTORS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "cm": 1e-2, "mm": 1e-3, "km": 1e3, "inch": 0.0254, "ft": 0.3048},
    "mass": {"g": 1e-3, "kg": 1.0, "mg": 1e-6},
    "inertia": {"g*cm^2": 1e-7, "g cm^2": 1e-7, "kg*m**2": 1.0, "g*mm^2": 1e-9, "kg * m ^ 2": 1.0},
    "torque": {"mN*m": 1e-3, "N*m": 1.0, "N m": 1.0, "kgf*cm": 9.80665e-2, "kgf*mm": 9.80665e-3},
    "angular_velocity": {"rad/s": 1.0, "rpm": 2 * math.pi / 60, "deg/s": math.pi / 180, "rad*s^-1": 1.0},
    "velocity": {"m/s": 1.0, "cm/s": 1e-2, "mm / s": 1e-3},
    "time": {"s": 1.0, "ms": 1e-3},
    "angle": {"deg": math.pi / 180, "rad": 1.0, "°": math.pi / 180, "turn": 2 * math.pi},
}


@pytest.mark.parametrize(
    ("text", "dimension", "si"),
    [
        ("583 g*cm^2", "inertia", 583e-7),
        ("29.5 mN*m", "torque", 29.5e-3),
        ("735 rpm", "angular_velocity", 735 * 2 * math.pi / 60),
        ("9cm", "length", 0.09),
        ("0.09 m", "length", 0.09),
        ("1e-1 m", "length", 0.1),
        ("76.7 g", "mass", 76.7e-3),
        ("20mN*m", "torque", 20e-3),
        ("77 rad/s", "angular_velocity", 77.0),
        ("12.5 cm/s", "velocity", 0.125),
        ("0.0758 kgf*cm", "torque", 0.0758 * 9.80665e-2),
        ("2.9 kgf*mm", "torque", 2.9 * 9.80665e-3),
        ("3.7 V", "voltage", 3.7),
        ("90 deg", "angle", math.pi / 2),
        ("1.5", "angle", 1.5),  # a bare angle is in radians, as before
        ("-0.8 g", "mass", -0.8e-3),  # the sign is the grammar's; positivity is the loader's check
        (".5 cm", "length", 0.005),
        ("  12 cm  ", "length", 0.12),
    ],
)
def test_documented_forms_keep_their_value(text: str, dimension: str, si: float) -> None:
    assert parse_quantity(text, dimension) == pytest.approx(si, rel=1e-12), text


@pytest.mark.parametrize(
    ("text", "read_before"),
    [("12,5 cm", "125 cm"), ("12cm=3", "36 cm"), ("12cm 3", "36 cm"), ("12.5.3cm", "3.75 cm")],
)
def test_issue_16_misparsed_lengths_are_refused(text: str, read_before: str) -> None:
    with pytest.raises(TailrightInputError) as info:
        parse_quantity(text, "length", source="robots/r.yaml", key="tail.length")
    message = str(info.value)
    assert message.startswith(f"robots/r.yaml: tail.length: {GRAMMAR_ERROR} '12.5 cm'; got {text!r}"), (
        f"was silently read as {read_before}: {message}"
    )


def test_a_decimal_comma_says_the_separator_is_a_point() -> None:
    with pytest.raises(TailrightInputError, match=r"the decimal separator is a point"):
        parse_quantity("12,5 cm", "length")
    with pytest.raises(TailrightInputError) as info:
        parse_quantity("12cm 3", "length")
    assert "decimal separator" not in str(info.value)


@pytest.mark.parametrize(
    "text",
    ["2 * 3 cm", "2 cm * 3", "1 1/s", "(2 cm)", "1 (g*cm)^2/g", "12 cm^0.5", "cm", "2 pi cm", "12 cm+3cm", "1e m"],
)
def test_other_expressions_are_refused(text: str) -> None:
    with pytest.raises(TailrightInputError):
        parse_quantity(text, "angular_velocity" if "/s" in text else "length")


def test_a_named_constant_is_not_a_unit() -> None:
    with pytest.raises(TailrightInputError, match=r"'pi' is a number, not a unit"):
        parse_quantity("2 pi cm", "length")


def test_wrong_dimension_and_unknown_unit_keep_their_messages() -> None:
    with pytest.raises(TailrightInputError, match=r"expected mass\*length\^2, got '583 g'"):
        parse_quantity("583 g", "inertia")
    with pytest.raises(TailrightInputError, match=r"cannot parse '5.5 zorks' as a length"):
        parse_quantity("5.5 zorks", "length")
    with pytest.raises(TailrightInputError, match=r"with a unit"):
        parse_quantity("12", "length")


def test_yaml_value_error_names_file_and_key(tmp_path: Path) -> None:
    path = tmp_path / "tails" / "comma.yaml"
    path.parent.mkdir()
    path.write_text("mass: 0.8 g\ninertia: 135 g*cm^2\nlength: 12,5 cm\ncom_distance: 1.5 cm\n")
    with pytest.raises(TailrightInputError) as info:
        load_profile_of_kind("tail", path)
    assert "comma.yaml: tail.length: expected a number and a unit such as '12.5 cm'; got '12,5 cm'" in str(info.value)


@pytest.mark.parametrize("value", ["12,5 cm", "12cm=3", "12cm 3", "12.5.3cm"])
def test_set_value_error_names_the_option_and_path(value: str) -> None:
    with pytest.raises(TailrightInputError) as info:
        parse_override(f"tail.length={value}")
    assert str(info.value).startswith(f"--set: tail.length: {GRAMMAR_ERROR}"), str(info.value)


# ----------------------------------------------------------------------------------------
# Properties

numbers = st.builds(
    lambda sign, whole, frac, exp: f"{sign}{whole}{frac}{exp}",
    st.sampled_from(["", "-", "+"]),
    st.integers(0, 99999).map(str),
    st.one_of(st.just(""), st.just("."), st.integers(0, 9999).map(lambda f: f".{f}")),
    st.one_of(st.just(""), st.integers(-30, 30).map(lambda e: f"e{e}"), st.integers(0, 9).map(lambda e: f"E+{e}")),
)
"""Number literals of the grammar: sign, digits, optional decimal part, optional exponent."""

unit_names = st.sampled_from(["cm", "m", "g", "mN", "rpm", "s", "deg", "kgf"])
# Separators that put a second number into the text: arithmetic, '=', a decimal comma, a space.
operators = st.sampled_from(["+", "-", "*", "/", "=", ",", " ", " * ", " / ", "**", "^", "(", ")", "%"])


@given(dimension=st.sampled_from(sorted(UNIT_FACTORS)), data=st.data())
def test_number_and_unit_equals_float_times_the_unit_factor(dimension: str, data: st.DataObject) -> None:
    number = data.draw(numbers)
    unit = data.draw(st.sampled_from(sorted(UNIT_FACTORS[dimension])))
    space = data.draw(st.sampled_from(["", " ", "  "]))
    value = parse_quantity(f"{number}{space}{unit}", dimension)
    assert value == pytest.approx(float(number) * UNIT_FACTORS[dimension][unit], rel=1e-12, abs=0.0)


@given(a=numbers, b=numbers, op=operators, unit=unit_names, layout=st.integers(0, 4))
def test_arithmetic_on_numbers_is_always_refused(a: str, b: str, op: str, unit: str, layout: int) -> None:
    text = [
        f"{a}{op}{b} {unit}",  # 12,5 cm / 12*3 cm / 12 3 cm
        f"{a}{unit}{op.strip() or ' '}{b}",  # 12cm=3 / 12cm 3 / 12cm*3
        f"{a} {unit}{op}{b} {unit}",  # 12 cm+3 cm
        f"{a}{op}{b}{unit}",  # 12.5.3cm-like
        f"({a}{op}{b}) {unit}",
    ][layout]
    if layout in (1, 2) and op.strip() in ("^", "**"):
        # cm^3 (and cm^3 cm) is a unit power, not arithmetic on numbers; cm^3.5 is
        text = f"{a}{unit}{op}{b}.5" if layout == 1 else f"{a} {unit}{op}{b}.5 {unit}"
    assert split_quantity(text) is None, text
    with pytest.raises(TailrightInputError, match=GRAMMAR_ERROR):
        parse_quantity(text, "length")


@given(st.text(alphabet="0123456789.,+-*/^=() ecmgs", max_size=14))
def test_whatever_is_accepted_holds_exactly_one_number(text: str) -> None:
    """An independent reading of any accepted string: a leading number, and every later digit is a power."""
    parts = split_quantity(text)
    if parts is None:
        return
    leading = re.match(r"\s*[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?", text)
    assert leading is not None, text
    rest = text[leading.end() :]
    rest = re.sub(r"(\^|\*\*)\s*[+-]?\d+", "", re.sub(r"[a-z]\w*", "u", rest))
    assert not re.search(r"[\d.,=()+-]", rest), (text, rest)
    assert parts[0] == float(leading.group(0))


# ----------------------------------------------------------------------------------------
# The generated conversion factors (the common units convert without pint's registry)


def test_generated_conversion_factors_are_pints_own() -> None:
    from tailright.units import current_factors, generated_factors

    assert current_factors() == generated_factors(), "stale: run python -m tailright.units"


def _through_pint(text: str, dimension: str, monkeypatch: pytest.MonkeyPatch) -> float:
    import tailright.units as units

    with monkeypatch.context() as patch:
        patch.setattr(units, "_TO_SI", {})
        return units.parse_quantity(text, dimension)


@given(data=st.data())
def test_table_units_parse_to_the_bit_as_pint_does(data: st.DataObject) -> None:
    from tailright.units import TABLE_UNITS

    dimension, unit = data.draw(st.sampled_from(TABLE_UNITS))
    text = f"{data.draw(numbers)}{data.draw(st.sampled_from(['', ' ']))}{unit}"
    with pytest.MonkeyPatch.context() as monkeypatch:
        expected = _through_pint(text, dimension, monkeypatch)
    value = parse_quantity(text, dimension)
    assert value == expected and math.copysign(1.0, value) == math.copysign(1.0, expected), text


def test_display_units_convert_to_the_bit_as_pint_does() -> None:
    import tailright.units as units

    ureg = units.registry()
    for unit in units.DISPLAY_UNITS:
        for si in (0.0, 1.0, 0.09, 5.83e-05, 0.0295, math.pi / 7, -12.5, 3.7):
            expected = float(ureg.Quantity(si, units._si_of(unit)).to(unit).magnitude)
            assert units.convert(si, unit) == expected, (unit, si)


def test_every_display_unit_of_a_parameter_path_converts_without_pint() -> None:
    """``display_value`` (the parameter paths' error messages) converts with the generated factors only."""
    import tailright.units as units
    from tailright.profiles.parameters import PARAMETER_PATHS

    shown = {unit for _, unit in PARAMETER_PATHS.values() if unit is not None}
    assert shown <= set(units.DISPLAY_UNITS), sorted(shown - set(units.DISPLAY_UNITS))


def test_a_table_unit_of_another_dimension_keeps_pints_message() -> None:
    with pytest.raises(TailrightInputError, match=r"expected mass\*length\^2, got '583 g'"):
        parse_quantity("583 g", "inertia")
    with pytest.raises(TailrightInputError, match=r"expected a length with a unit, e.g. '90 cm', got '90 deg'"):
        parse_quantity("90 deg", "length")


def test_loading_the_paper_profiles_and_sweeps_builds_no_unit_registry() -> None:
    """pint (0.2 s to import, with the dask it imports) stays out of a sweep of the shipped units."""
    import subprocess
    import sys

    root = Path(__file__).resolve().parent.parent
    code = (
        "import sys\n"
        "from tailright.profiles.load import load_robot, load_surface\n"
        "from tailright.sweep.spec import load_spec\n"
        "load_robot('velociroach'); load_surface('wood')\n"
        "for name in ('fig4a', 'fig4b', 'fig6a', 'fig6b', 'table2'):\n"
        f"    load_spec({str(root / 'sweeps')!r} + '/' + name + '.yaml')\n"
        "print('pint' in sys.modules)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=root)
    assert out.stdout.strip() == "False", "a shipped profile or sweep spec imported pint"


@pytest.mark.parametrize(
    ("text", "si"),
    [
        ("67.5 mN·m", 0.0675),  # the middle dot: how tailright prints a torque, typed back in
        ("67.5 mN⋅m", 0.0675),  # the dot operator
        ("67.5 mNm", 0.0675),
        ("67.5mNm", 0.0675),
        ("0.5 Nm", 0.5),
        ("10 oz*in", 10 * 0.28349523125e-1 * 9.80665 * 0.0254),  # ounce-force inch
        ("10 oz-in", 10 * 0.28349523125e-1 * 9.80665 * 0.0254),
        ("10 ozf*in", 10 * 0.28349523125e-1 * 9.80665 * 0.0254),
        ("2 kgf*cm", 2 * 9.80665 * 0.01),
        ("2 kg*cm", 2 * 9.80665 * 0.01),  # kilogram-force centimetre on a datasheet
        ("2 kg-cm", 2 * 9.80665 * 0.01),
    ],
)
def test_datasheet_torque_units_and_the_middle_dot(text: str, si: float) -> None:
    assert parse_quantity(text, "torque") == pytest.approx(si, rel=1e-12)


def test_the_middle_dot_multiplies_in_any_dimension_and_aliases_are_torques_only() -> None:
    assert parse_quantity("583 g·cm^2", "inertia") == pytest.approx(583e-7, rel=1e-12)
    with pytest.raises(TailrightInputError, match="expected length"):
        parse_quantity("2 kg*cm", "length")  # a mass times a length is no length: the alias is a torque's only
    for text in ("2 * 3 mNm", "1.5 mNm 2", "2 kg cm cm"):  # still one number and one unit
        with pytest.raises(TailrightInputError):
            parse_quantity(text, "torque")
