"""The rule for saying a caption (scenes/speech/spoken.py): units, signs, symbols, operators, roots,
arrows and limits in words; anything else refused with where it is."""

from __future__ import annotations

import re

import pytest
from hypothesis import given
from hypothesis import strategies as st

from scenes.kit.numbers import UNITS, fmt, quantity
from scenes.speech.spoken import SPOKEN_CHARACTERS, Unsayable, sentences, spoken_form

THIN = "\u2009"


@pytest.mark.parametrize(("shown", "spoken"), [
    (f"+2{THIN}m/s", "plus 2 metres per second"),
    (f"+2.00{THIN}m/s", "plus 2 metres per second"),
    (f"−1.96{THIN}m/s", "minus 1.96 metres per second"),
    (f"20.0{THIN}kg·m/s", "20 kilogram metres per second"),
    (f"9.8{THIN}m/s²", "9.8 metres per second squared"),
    (f"1{THIN}kg and 1.00{THIN}kg", "1 kilogram and 1 kilogram"),
    (f"0.200{THIN}J", "0.2 joules"),
    (f"0.015{THIN}kg", "0.015 kilograms"),
    (f"A 0.02{THIN}kg dart and a 1{THIN}kg block", "A 0.02-kilogram dart and a 1-kilogram block"),
    (f"a block of 1{THIN}kg.", "a block of 1 kilogram."),
    ("Momentum is conserved: equation (1).", "Momentum is conserved: equation 1."),
    ("equations (3) and (4); divide equation (4) by equation (3)",
     "equations 3 and 4; divide equation 4 by equation 3"),
    ("the fraction lost is M/(m + M)", "the fraction lost is capital M over m plus capital M"),
    ("m₁ and M", "m one and capital M"),
    (f"≈ 56{THIN}% of it", "about 56 percent of it"),
    ("ball 1's energy", "ball 1's energy"),
    ("a² − b² = (a − b)(a + b)", "a squared minus b squared equals a minus b, times a plus b"),
    (f"1.23×10⁴{THIN}kg", "1.23 times ten to the power 4 kilograms"),
    ("4.5×10⁻³", "4.5 times ten to the power minus 3"),
    ("u₁ and m₂", "u one and m two"),
    ("h′ = e²h", "h prime equals e squared h"),
    ("√(h′/h)", "the square root of h prime over h"),
    ("√(2gh)", "the square root of 2 g h"),
    ("√0.6", "the square root of 0.6"),
    ("v₁ = −0.980 u₁", "v one equals minus 0.98 u one"),
    ("m₂/m₁ → ∞", "as m two over m one tends to infinity"),
    ("limit m₂/m₁ → ∞: v₁ → −u₁", "limit as m two over m one tends to infinity: v one tends to "
                                  "minus u one"),
    ("e ≈ 0.775", "e is about 0.775"),
    ("≈ 3 m", "about 3 metres"),
    ("e = (v₂ − v₁)/(u₁ − u₂)", "e equals v two minus v one, over u one minus u two"),
    ("0 ≤ e ≤ 1", "0 is at most e is at most 1"),
    ("Δp = F Δt", "delta p equals F delta t"),
    ("slowed 4× (real time)", "slowed 4 times, real time"),
    ("the 2nd ball", "the 2nd ball"),
    ("Start from e, with up as positive.", "Start from e, with up as positive."),
    ("A ball's speed — I think", "A ball's speed, I think"),
])
def test_the_rule_says_each_form_in_words(shown: str, spoken: str) -> None:
    assert spoken_form(shown) == spoken


@pytest.mark.parametrize(("text", "char"), [("x^2", "^"), ("a_b", "_"), ("v₁ ≅ u₁", "≅"),
                                            ("see [1]", "["), ("2*3", "*"), ("a\\b", "\\"),
                                            ("Momentum is conserved (1).", "(")])
def test_a_character_the_rule_cannot_say_is_an_error_naming_it_and_where(text: str,
                                                                        char: str) -> None:
    with pytest.raises(Unsayable) as caught:
        spoken_form(text)
    assert caught.value.text[caught.value.index] == char
    assert repr(char) in str(caught.value) and repr(text) in str(caught.value)
    assert "spoken=" in str(caught.value)  # the fix: a hand-written spoken text


numbers = st.floats(allow_nan=False, allow_infinity=False, min_value=-1e30, max_value=1e30)


@given(numbers, st.sampled_from(sorted(set(UNITS.values()))), st.booleans())
def test_every_quantity_the_screen_can_show_is_said_in_plain_words(x: float, unit: str,
                                                                   signed: bool) -> None:
    shown = quantity(x, unit, signed=signed)
    spoken = spoken_form(shown)
    assert set(spoken) <= SPOKEN_CHARACTERS
    assert "/" not in spoken and "slash" not in spoken
    digits = fmt(x, signed=signed).lstrip("+−").split("×")[0]
    said = digits.rstrip("0").rstrip(".") if "." in digits else digits
    assert said in spoken  # the same value is said as is shown, less trailing zeros
    assert not re.search(r"\d\.\d*0(?!\d)", spoken)  # never "point ... zero" at the end
    if shown.startswith("−"):
        assert spoken.startswith("minus ")
    elif shown.startswith("+"):
        assert spoken.startswith("plus ")


symbols = st.sampled_from("uvmehgpKM")
subscripts = st.text(alphabet="₁₂", max_size=1)


@given(st.lists(st.tuples(symbols, subscripts, st.sampled_from(["", "′", "²"])), min_size=1,
                max_size=4), st.sampled_from([" = ", " + ", " − ", "/", " ≈ ", " → "]))
def test_formulas_of_symbols_are_said_without_any_symbol_left(parts: list[tuple[str, str, str]],
                                                              op: str) -> None:
    text = op.join(f"{s}{sub}{mark}" for s, sub, mark in parts)
    spoken = spoken_form(text)
    assert set(spoken) <= SPOKEN_CHARACTERS
    # Every subscript is said: none is lost as Piper loses the 2 of "m₂".
    count = sum(1 for _, sub, _ in parts if sub)
    assert spoken.count(" one") + spoken.count(" two") >= count


def test_a_caption_splits_into_sentences_after_full_stops_not_decimal_points() -> None:
    assert sentences(f"Ball 1 moves at +2.00{THIN}m/s. Why? It was hit!") == [
        f"Ball 1 moves at +2.00{THIN}m/s.", "Why?", "It was hit!"]


def test_plain_words_are_said_as_they_are() -> None:
    text = "Momentum and kinetic energy are the same before and after."
    assert spoken_form(text) == text
