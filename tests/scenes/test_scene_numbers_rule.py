"""The one number rule (scenes/kit/numbers.py) and the shared theme (scenes/kit/theme.py)."""

from __future__ import annotations

import math

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples

from scenes.kit import theme
from scenes.kit.numbers import MINUS, THIN_SPACE, fmt, numbers_in, quantity


@pytest.mark.parametrize(
    ("x", "kwargs", "shown"),
    [
        (2.0, {}, "2.00"),
        (2.0, {"signed": True}, "+2.00"),
        (-1.0, {"signed": True}, f"{MINUS}1.00"),
        (-1.0, {}, f"{MINUS}1.00"),
        (20.0, {}, "20.0"),
        (0.0198019801980198, {}, "0.0198"),
        (1.98019801980198, {}, "1.98"),
        (-0.980198019801980, {"signed": True}, f"{MINUS}0.980"),
        (0.00784, {}, "0.00784"),
        (100.0, {}, "100"),
        (1234.0, {}, "1230"),
        (9.996, {}, "10.0"),
        (0.9996, {}, "1.00"),
        (9.8, {}, "9.80"),
        (0.7745966692414834, {}, "0.775"),
        (12345.0, {}, "1.23×10⁴"),
        (0.000123, {}, "1.23×10⁻⁴"),
        (0.0, {"signed": True}, "0"),
        (-0.0, {"signed": True}, "0"),
        (2.2e-16, {"signed": True, "scale": 2.0}, "0"),
        (2.2e-16, {}, "2.20×10⁻¹⁶"),
        (3e-9, {"scale": 1.0}, "3.00×10⁻⁹"),
    ],
)
def test_numbers_follow_the_documented_rule(x: float, kwargs: dict[str, object], shown: str) \
        -> None:
    assert fmt(x, **kwargs) == shown  # type: ignore[arg-type]


def test_a_quantity_has_a_thin_space_before_its_si_unit() -> None:
    assert quantity(0.2, "momentum", signed=True) == f"+0.200{THIN_SPACE}kg·m/s"
    assert quantity(9.8, "acceleration") == f"9.80{THIN_SPACE}m/s²"
    assert quantity(-1.96, "m/s", signed=True) == f"{MINUS}1.96{THIN_SPACE}m/s"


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
    else:
        value = float(plain)
        digits = plain.lstrip("+-").replace(".", "").lstrip("0")
        # Three significant figures; 1000-9999 are written as four digits ending in 0.
        assert len(digits) == 3 or (len(digits) == 4 and digits.endswith("0")), shown
        step = 10.0 ** (math.floor(math.log10(abs(value))) - 2)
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
    assert {theme.HIGHLIGHT, theme.LIMIT} <= okabe_ito


def test_a_drawn_ball_has_no_outline_so_its_edge_is_its_radius() -> None:
    ball = theme.ball(0.5, theme.BALL_COLOURS[0])
    assert ball.stroke_width == 0
    assert ball.width == pytest.approx(1.0, rel=1e-6)
