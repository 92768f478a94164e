"""Every lesson says and writes its numbers as a teacher does (scenes/kit/numbers.py, the spoken
rule in scenes/speech/spoken.py), checked on every caption, text and formula of every lesson's
build, with the course's parameters and with changed ones:

- the voice never says a zero at the end of a decimal;
- an equation's number never stands alone ("equation (4)", never "(4)");
- a parameter of lessons.toml appears only in its given form (0.01, never 0.0100);
- "≈" stands only before a rounded value (three significant figures), "=" never before one;
- nothing the learner sees or hears names the lesson module or its mistakes.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from pathlib import Path

import pytest
from manim import MathTex, Text
from scene_support import lesson_named

from scenes.kit.lessons import Lesson, load_lessons
from scenes.kit.motion import LessonScene
from scenes.kit.numbers import APPROX, MINUS, NUMBER_PATTERN, SIG_FIGS, given
from scenes.speech.spoken import spoken_form

LESSONS = list(load_lessons())
BOTH = pytest.mark.parametrize("changed", [False, True], ids=["defaults", "changed"])
EACH = pytest.mark.parametrize("name", LESSONS)
#: A decimal as the voice is given it, ending in a zero ("0.980", "10.0").
TRAILING_ZERO = re.compile(r"\d\.\d*0(?!\d)")
#: An equation number in brackets, and the words it may follow.
EQUATION_NUMBER = re.compile(r"\((\d+)\)")
EQUATION_WORDS = ("equation", "equations", "and", "or", "to")
#: What a learner must not meet: the source text and its mistakes.
SOURCE_WORDS = re.compile(r"\b(module|NCERT|misprint\w*|textbook)\b", re.IGNORECASE)


def _seen(scene: LessonScene) -> list[str]:
    """Every text the learner reads: captions, texts on screen, formulas (their LaTeX)."""
    texts = [t.original_text for t in scene.shown_texts if isinstance(t, Text)]
    tex = [t.tex_string for t in scene.shown_texts if type(t) is MathTex]
    return [shown for shown, _ in scene.captions] + texts + tex


def _value(number: str) -> float:
    text = number.replace(MINUS, "-").replace("+", "")
    if "×10" in text:
        mantissa, power = text.split("×10")
        exponent = power.translate(str.maketrans("⁰¹²³⁴⁵⁶⁷⁸⁹⁻", "0123456789-"))
        return float(mantissa) * 10 ** int(exponent)
    return float(text)


def _figures(number: str) -> int:
    """Significant figures a number shows; in a whole number ending in zeros ("9500") the
    zeros are not counted (they hold places)."""
    body = number.replace(MINUS, "").replace("+", "").split("×")[0]
    digits = body.replace(".", "").lstrip("0") if "." in body else body.strip("0")
    return len(digits) or 1


@BOTH
@EACH
def test_the_voice_never_says_a_zero_at_the_end_of_a_decimal(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    scene = built(lesson_named(name, changed, tmp_path))
    assert scene.captions
    for shown, said in scene.captions:
        assert not TRAILING_ZERO.search(said), (shown, said)


@BOTH
@EACH
def test_an_equation_number_never_stands_alone(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    scene = built(lesson_named(name, changed, tmp_path))
    for shown, said in scene.captions:
        for found in EQUATION_NUMBER.finditer(shown):
            before = shown[:found.start()].split()
            assert before and before[-1].strip(",:").lower() in EQUATION_WORDS, shown
            heard = said.lower()
            assert f"equation {found[1]}" in heard or f"and {found[1]}" in heard or \
                f"equations {found[1]}" in heard, said


@BOTH
@EACH
def test_every_parameter_appears_only_as_the_lessons_file_gives_it(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    lesson = lesson_named(name, changed, tmp_path)
    scene = built(lesson)
    parameters = {abs(float(v)) for v in lesson.values.values()
                  if isinstance(v, int | float) and not isinstance(v, bool) and v != 0}
    for text in _seen(scene):
        # A rounded result equal to a parameter (e ≈ 0.900 worked out from rounded velocities)
        # restates no parameter: it is a result, and has the rule's three figures.
        plain = re.sub(rf"(?:{APPROX}|\\approx)\s*\S+", "", text.replace("\\,", " "))
        for number in NUMBER_PATTERN.findall(plain) + re.findall(r"(?<![\w.])\d+\.\d+", plain):
            value = abs(_value(number))
            for p in parameters:
                if math.isclose(value, p, rel_tol=1e-12):
                    assert number.lstrip("+" + MINUS) == given(p), (number, p, text)


@BOTH
@EACH
def test_approx_stands_only_before_a_rounded_value_and_equals_never_before_one(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    scene = built(lesson_named(name, changed, tmp_path))
    number = r"([+\u2212-]?\d+(?:\.\d+)?(?:\u00d710[⁻]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+)?)(\s*%)?"
    for text in _seen(scene):
        for found in re.finditer(rf"(?:{APPROX}|\\approx)\s*{number}", text):
            if found[2]:  # a share in whole percent: rounded to a whole number
                continue
            # Rounded: the rule's three figures (a trailing zero kept), never fewer; a whole
            # number's place-holding zeros aside (≈ 9500 is 9.50×10³ written plainly).
            figures = _figures(found[1])
            assert figures == SIG_FIGS or ("." not in found[1] and figures < SIG_FIGS
                                           and found[1].endswith("0")), (found[0], text)
        for found in re.finditer(rf"(?<![<>≤≥])=\s*{number}", text):
            decimals = found[1].split("×")[0].partition(".")[2]
            assert not decimals.endswith("0"), f"{found[0]!r} in {text!r}: a rounded value"


@EACH
def test_nothing_the_learner_sees_or_hears_names_the_lesson_module(
    built: Callable[[Lesson], LessonScene], name: str
) -> None:
    scene = built(load_lessons()[name])
    for text in [*_seen(scene), *(said for _, said in scene.captions)]:
        assert not SOURCE_WORDS.search(text), text


def test_the_checks_above_can_fail() -> None:
    # What the rule replaced: each of these would fail the checks above.
    assert TRAILING_ZERO.search(spoken_form("0.980 m")) is None  # the rule drops it ...
    assert TRAILING_ZERO.search("zero point 0.980")  # ... and the check sees one left
    assert given(0.01) == "0.01" and given(0.01) != "0.0100"
    assert _figures("0.294") == 3 and _figures("0.5") == 1 and _figures("1.98×10⁴") == 3
    assert _figures("0.980") == 3 and _figures("9500") == 2
    assert SOURCE_WORDS.search("as the module does")
