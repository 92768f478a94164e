"""Every number a scene shows is the core's value under the number rule, for the default
lessons and for a changed lessons file; the formulas are the core's verified LaTeX."""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import pytest
from manim import MathTex
from oracles import expected, shown, slowdowns
from scene_support import lesson_named

from scenes.kit.lessons import Lesson, load_lessons
from scenes.kit.motion import LessonScene
from scenes.kit.numbers import fmt, numbers_in

LESSONS = list(load_lessons())


@pytest.mark.parametrize("changed", [False, True], ids=["defaults", "changed"])
@pytest.mark.parametrize("name", LESSONS)
def test_every_number_shown_is_the_cores_value_under_the_rule(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    lesson = lesson_named(name, changed, tmp_path)
    scene = built(lesson)
    exp = expected(lesson, slowdowns(scene))
    seen = shown(scene)
    unexplained = sorted(set(seen.numbers) - exp.allowed)
    assert not unexplained, f"numbers on screen that the core does not give: {unexplained}"
    missing = sorted(exp.required - set(seen.numbers))
    assert not missing, f"values the scene must show but does not: {missing}"
    # Captions name the balls "ball 1" and "ball 2"; those are names, not values.
    caption_numbers = {n for c in seen.captions
                       for n in numbers_in(re.sub(r"\b[Bb]all [12]\b", "ball", c))}
    assert caption_numbers <= exp.allowed, sorted(caption_numbers - exp.allowed)


#: Parameters a lesson does not write on screen, only what they do: the opening lesson names
#: the kinds of collision in words (the coefficient of restitution is taught later), so its
#: second bumper's e is seen as the kinetic energy that comes back.
NOT_SHOWN = {"inside-the-collision": ("e",)}


@pytest.mark.parametrize("name", LESSONS)
def test_a_changed_lessons_file_changes_what_the_scene_shows(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str
) -> None:
    before = set(shown(built(load_lessons()[name])).numbers)
    changed = lesson_named(name, True, tmp_path)
    after = set(shown(built(changed)).numbers)
    assert before != after
    # The changed parameters themselves are on screen (but for those a lesson shows only
    # through what they do: NOT_SHOWN).
    for key, value in changed.values.items():
        if isinstance(value, float) and name != "rebound-height-derivation" \
                and key not in NOT_SHOWN.get(name, ()):
            assert fmt(abs(value)) in {n.lstrip("+−") for n in after}, value


@pytest.mark.parametrize("changed", [False, True], ids=["defaults", "changed"])
def test_the_derivation_shows_the_cores_latex_step_by_step_then_the_numbers(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, changed: bool
) -> None:
    lesson = lesson_named("rebound-height-derivation", changed, tmp_path)
    scene = built(lesson)
    exp = expected(lesson, slowdowns(scene))
    seen = shown(scene)
    assert set(seen.tex) == exp.tex, "every derivation step and the substitution, nothing else"
    numeric = [t for t in seen.tex if r"\approx" in t]
    assert len(numeric) == 1
    written = re.findall(r"\d+(?:\.\d+)?", numeric[0].replace("\\,", " "))
    p = lesson.params
    from collision_core import restitution_from_heights
    from scenes.kit.numbers import fmt, given
    # The heights as the lessons file gives them, e rounded (after "≈").
    assert written == [given(p.h_rebound), given(p.h),
                       fmt(restitution_from_heights(p.h, p.h_rebound))]


def test_the_derivation_steps_appear_in_the_cores_order(
    built: Callable[[Lesson], LessonScene]
) -> None:
    from collision_core.derivations import derivation

    scene = built(load_lessons()["rebound-height-derivation"])
    order = [s.latex for s in derivation("rebound_height")]
    tex = [t for t in shown(scene).tex if t in order]
    assert tex == order


@pytest.mark.parametrize("changed", [False, True], ids=["defaults", "changed"])
@pytest.mark.parametrize("name", LESSONS)
def test_every_formula_shown_is_a_step_the_checker_proves(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    # The oracle derives each formula from the core's derivations and the parameters, and
    # proves the numeric ones with check_with (every derivation itself: tests/core).
    lesson = lesson_named(name, changed, tmp_path)
    scene = built(lesson)
    exp = expected(lesson, slowdowns(scene))
    assert set(shown(scene).tex) == exp.tex


@pytest.mark.parametrize("name", LESSONS)
def test_a_scene_asks_latex_only_for_the_formulas_it_shows(
    built: Callable[[Lesson], LessonScene], name: str
) -> None:
    # A formula is typeset at most once per process (the theme keeps it), so a build asks for
    # at most the formulas it shows; a lesson that shows none asks for nothing.
    scene = built(load_lessons()[name])
    formulas = {t.tex_string for t in scene.shown_texts if isinstance(t, MathTex)}
    assert scene.test_tex_calls <= len(formulas)  # type: ignore[attr-defined]


def test_the_formula_scene_does_use_latex(built: Callable[[Lesson], LessonScene]) -> None:
    # The spy counts: without this the check above could never fail.
    scene = built(load_lessons()["rebound-height-derivation"])
    assert scene.test_tex_calls >= len(shown(scene).tex) > 0  # type: ignore[attr-defined]


@pytest.mark.parametrize("name", LESSONS)
def test_every_scene_shows_its_title_and_a_takeaway(
    built: Callable[[Lesson], LessonScene], name: str
) -> None:
    lesson = load_lessons()[name]
    texts = shown(built(lesson)).texts
    assert lesson.title in texts
    # The takeaway, the last text shown (a sentence of one or two lines), says what it means.
    ending = " ".join(texts[-2:])
    assert ":" in ending and len(ending) > 40, texts[-2:]
