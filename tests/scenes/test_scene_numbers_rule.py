"""The one number rule (scenes/kit/numbers.py) and the shared theme (scenes/kit/theme.py)."""

from __future__ import annotations

import colorsys
import math

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples

from scenes.kit import numbers, theme
from scenes.kit.numbers import (
    APPROX,
    MINUS,
    THIN_SPACE,
    fmt,
    marked,
    multiple,
    numbers_in,
    percent,
    quantity,
    relation,
    stated,
    times,
)


@pytest.mark.parametrize(
    ("x", "kwargs", "shown"),
    [
        # Exact values: the shortest decimal they are.
        (2.0, {}, "2"),
        (2.0, {"signed": True}, "+2"),
        (-1.0, {"signed": True}, f"{MINUS}1"),
        (-1.0, {}, f"{MINUS}1"),
        (20.0, {}, "20"),
        (-10.000000000000002, {"signed": True}, f"{MINUS}10"),  # a float result of exactly -10
        (0.5, {}, "0.5"),
        (2.25, {}, "2.25"),
        (9.8, {}, "9.8"),
        (100.0, {}, "100"),
        (5000.0, {}, "5000"),
        (0.00784, {}, "0.00784"),
        (1e4, {}, "1×10⁴"),
        # Rounded values: three significant figures, trailing zeros kept.
        (0.0198019801980198, {}, "0.0198"),
        (1.98019801980198, {}, "1.98"),
        (-0.980198019801980, {"signed": True}, f"{MINUS}0.980"),
        (1234.0, {}, "1230"),
        (9.996, {}, "10.0"),
        (0.9996, {}, "1.00"),
        (0.29411764705882354, {}, "0.294"),
        (0.7745966692414834, {}, "0.775"),
        (12345.0, {}, "1.23×10⁴"),
        (0.000123, {}, "1.23×10⁻⁴"),
        (0.0, {"signed": True}, "0"),
        (-0.0, {"signed": True}, "0"),
        (2.2e-16, {"signed": True, "scale": 2.0}, "0"),
        (2.2e-16, {}, "2.2×10⁻¹⁶"),
        (3e-9, {"scale": 1.0}, "3×10⁻⁹"),
        (3.3333e-9, {"scale": 1.0}, "3.33×10⁻⁹"),
    ],
)
def test_numbers_follow_the_documented_rule(x: float, kwargs: dict[str, object], shown: str) \
        -> None:
    assert fmt(x, **kwargs) == shown  # type: ignore[arg-type]


@pytest.mark.parametrize(("x", "relation_"), [
    (-10.000000000000002, "="), (0.0, "="), (2.25, "="), (5000.0, "="), (0.5, "="),
    (0.29411764705882354, APPROX), (0.980198, APPROX), (1234.0, APPROX), (12.25, APPROX),
])
def test_equals_or_approx_follows_from_the_value(x: float, relation_: str) -> None:
    assert relation(x) == relation_
    assert stated("V", x) == f"V {relation_} {fmt(x)}"


def test_a_given_value_is_written_as_the_lessons_file_gives_it() -> None:
    assert [numbers.given(x) for x in (0.01, 5.0, 50.0, 0.1, 0.7, 12.83, 0.057, -5.0)] == [
        "0.01", "5", "50", "0.1", "0.7", "12.83", "0.057", f"{MINUS}5"]
    assert numbers.given(5.0, signed=True) == "+5"
    assert quantity(0.01, "kg", as_given=True) == f"0.01{THIN_SPACE}kg"


def test_a_quantity_has_a_thin_space_before_its_si_unit() -> None:
    assert quantity(0.2, "momentum", signed=True) == f"+0.2{THIN_SPACE}kg·m/s"
    assert quantity(9.8, "acceleration") == f"9.8{THIN_SPACE}m/s²"
    assert quantity(-1.96, "m/s", signed=True) == f"{MINUS}1.96{THIN_SPACE}m/s"
    assert stated("v₂", 1e-17, "m/s", scale=2.0) == "v₂ = 0"  # zero takes no unit


def test_a_share_is_given_in_whole_percent_and_a_multiple_as_a_teacher_says_it() -> None:
    assert (percent(0.75), percent(0.5625), percent(1.0)) == (
        f"75{THIN_SPACE}%", f"{APPROX} 56{THIN_SPACE}%", f"100{THIN_SPACE}%")
    assert (times(10.0, "his weight"), times(1.0, "his weight"), times(2.0, "it")) == (
        "10 times his weight", "equal to his weight", "twice it")
    assert times(16.23, "his weight") == "about 16.2 times his weight"
    assert multiple("v₁", -0.9801980198, "u₁") == f"v₁ {APPROX} {MINUS}0.980 u₁"
    assert multiple("v₁", -1.0000000000000002, "u₁") == f"v₁ = {MINUS}u₁"
    assert marked(0.0441176, "J") == f"{APPROX} 0.0441{THIN_SPACE}J"
    assert marked(2.25, "J") == f"2.25{THIN_SPACE}J"


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_non_finite_number_is_never_shown(bad: float) -> None:
    with pytest.raises(ValueError, match="non-finite"):
        fmt(bad)


@settings(max_examples=examples(200), deadline=None)
@given(st.floats(allow_nan=False, allow_infinity=False, min_value=-1e300, max_value=1e300),
       st.booleans())
def test_every_formatted_number_reads_back_as_one_number_within_half_a_last_digit(
    x: float, signed: bool
) -> None:
    shown = fmt(x, signed=signed)
    assert numbers_in(f"v = {shown} m/s") == [shown]
    assert "-" not in shown
    if shown == "0":
        assert x == 0
        return
    plain = shown.replace(MINUS, "-")
    if "×10" in plain:
        mantissa, exponent = plain.split("×10")
        exp = int(exponent.translate(str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")))
        value, step = float(mantissa) * 10.0 ** exp, 0.01 * 10.0 ** exp
        digits = mantissa.lstrip("+-").replace(".", "")
    else:
        value = float(plain)
        digits = plain.lstrip("+-").replace(".", "").lstrip("0")
        step = 10.0 ** (math.floor(math.log10(abs(value))) - 2)
    if numbers.is_exact(x):
        # "=": the value itself, in at most three figures, with no zero its decimals end in.
        assert abs(value - x) <= 1e-12 * abs(x), shown
        assert "." not in plain.split("×")[0] or not plain.split("×")[0].endswith("0"), shown
    else:
        # "≈": rounded once to three figures (1000-9999 as four digits ending in 0).
        assert len(digits) == 3 or (len(digits) == 4 and digits.endswith("0")), shown
        assert abs(value - x) <= step * 0.5000001 + 1e-300


def test_coefficients_glued_to_symbols_are_not_numbers() -> None:
    assert numbers_in("v₂ → 2u₁ = +4.00 m/s") == ["+4.00"]
    assert numbers_in("√(2gh′) and e⁴h = 0.360 m, slowed 4×") == ["0.360", "4"]


def test_ball_size_grows_with_mass_as_a_cube_root_and_is_clamped() -> None:
    assert theme.ball_radius(1.0) == pytest.approx(theme.BALL_RADIUS_1KG)
    assert theme.ball_radius(8.0) == pytest.approx(2 * theme.BALL_RADIUS_1KG)
    assert theme.ball_radius(0.1) < theme.ball_radius(1.0) < theme.ball_radius(10.0)
    assert theme.ball_radius(1e-9) == theme.BALL_RADIUS_MIN
    assert theme.ball_radius(1e9) == theme.BALL_RADIUS_MAX
    with pytest.raises(ValueError, match="m must be"):
        theme.ball_radius(0.0)


def test_the_ball_colours_are_okabe_ito_and_reserved_for_balls() -> None:
    okabe_ito = {"#E69F00", "#56B4E9", "#009E73", "#F0E442", "#0072B2", "#D55E00", "#CC79A7"}
    assert set(theme.BALL_COLOURS) <= okabe_ito
    others = {theme.ARROW, theme.HIGHLIGHT, theme.LIMIT, theme.TEXT, theme.MUTED, theme.RAIL,
              theme.FLOOR, theme.WALL_FILL, theme.BACKGROUND}
    assert not set(theme.BALL_COLOURS) & others
    assert theme.LIMIT in okabe_ito
    # The highlight is Okabe and Ito's bluish green, lighter (tests/scenes/test_theme_colours.py:
    # its contrast): the same hue.
    (hue, lightness), (okabe_hue, okabe_lightness) = (
        colorsys.rgb_to_hls(*(int(c.lstrip("#")[k:k + 2], 16) / 255 for k in (0, 2, 4)))[:2]
        for c in (theme.HIGHLIGHT, "#009E73"))
    assert abs(hue - okabe_hue) * 360 < 2 and lightness > okabe_lightness


def test_a_drawn_ball_has_no_outline_so_its_edge_is_its_radius() -> None:
    ball = theme.ball(0.5, theme.BALL_COLOURS[0])
    assert ball.stroke_width == 0
    assert ball.width == pytest.approx(1.0, rel=1e-6)


@settings(max_examples=examples(300), deadline=None)
@given(st.floats(min_value=1e-3, max_value=9999.0, allow_nan=False), st.booleans())
def test_a_given_value_round_trips_to_its_shortest_decimal(x: float, negative: bool) -> None:
    x = -x if negative else x
    written = numbers.given(x)
    assert float(written.replace(MINUS, "-")) == x  # exactly the float the file held
    assert written == repr(x).removesuffix(".0").replace("-", MINUS) or "e" in repr(x)


@settings(max_examples=examples(300), deadline=None)
@given(st.floats(min_value=-1e6, max_value=1e6, allow_nan=False).filter(lambda x: x != 0))
@example(x=0.98)
@example(x=0.9803921568627451)
@example(x=-10.000000000000002)
def test_approx_exactly_when_writing_the_value_changed_it(x: float) -> None:
    shown = fmt(x)
    plain = shown.replace(MINUS, "-")
    if "×10" in plain:
        mantissa, exponent = plain.split("×10")
        value = float(mantissa) * 10.0 ** int(
            exponent.translate(str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-")))
    else:
        value = float(plain)
    changed = abs(value - x) > numbers.EXACT_RELATIVE * abs(x)
    assert relation(x) == (APPROX if changed else "=")
