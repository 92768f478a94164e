"""Predict, then watch: a lesson asks its question before its key event, holds the picture for
the learner to think, plays the event and then says the answer, which the physics decides
(the parameter class's claims, from the core), never the lessons file.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import pytest
from manim import VGroup
from scene_support import lesson_named

from scenes.kit import theme
from scenes.kit.layout import drawn_size, glyphs_of
from scenes.kit.lessons import Lesson, Question, load_lessons
from scenes.kit.motion import LessonScene
from scenes.kit.params import LessonError, LessonParams
from scenes.kit.timeline import THINK_S, question_panel

ASKING = [name for name, lesson in load_lessons().items() if lesson.question is not None]
BOTH = pytest.mark.parametrize("changed", [False, True], ids=["defaults", "changed"])


def test_every_lesson_asks_a_question() -> None:
    assert sorted(ASKING) == sorted(load_lessons())


CHOICES = ["It stops", "It bounces back", "It keeps going"]


def _sizes(panel: VGroup) -> set[float]:
    return {round(drawn_size(glyphs_of(part)), 1) for part in panel}


def test_a_question_with_room_is_asked_at_body_size_its_choices_side_by_side() -> None:
    panel = question_panel("What will ball 1 do?", CHOICES, width=16.0, height=1.9)
    assert panel.height <= 1.9 and panel.width <= 16.0
    prompt, *choices = panel
    assert _sizes(panel) == {float(theme.BODY)}
    assert len({round(c.get_center()[1], 3) for c in choices}) == 1  # one line of choices
    assert all(c.get_top()[1] < prompt.get_bottom()[1] for c in choices)


def test_a_narrow_band_puts_the_prompt_beside_the_stacked_choices() -> None:
    panel = question_panel("What will ball 1 do?", CHOICES, width=13.6, height=2.2)
    assert panel.height <= 2.2 and panel.width <= 13.6
    prompt, *choices = panel
    assert _sizes(panel) == {float(theme.BODY)}
    assert all(prompt.get_right()[0] < c.get_left()[0] for c in choices)
    assert len({round(c.get_left()[0], 3) for c in choices}) == 1  # a left-aligned column


def test_a_prompt_word_wider_than_the_room_beside_the_choices_is_not_shrunk_into_it() -> None:
    # Beside the choices a 9-unit band leaves about 3.5 units: too narrow for this word.
    panel = question_panel("Incomprehensibilities here?", CHOICES, width=9.0, height=5.0)
    assert _sizes(panel) == {float(theme.BODY)}
    prompt, *choices = panel
    assert all(c.get_top()[1] < prompt.get_bottom()[1] for c in choices)  # stacked under it


def test_a_question_too_large_for_every_layout_is_left_to_the_layout_check_at_small_size(
) -> None:
    panel = question_panel("What will ball 1 do when it meets ball 2 on the track?", CHOICES,
                           width=13.6, height=0.5)
    assert panel.height > 0.5  # not shrunk to fit: the layout check names the overflow
    assert _sizes(panel) == {float(theme.SMALL)}


@pytest.mark.parametrize(("width", "height"), [(0.0, 1.0), (5.0, -1.0)])
def test_a_band_without_room_is_refused_naming_both_sides(width: float, height: float) -> None:
    with pytest.raises(ValueError, match=r"width=.* and height=.* must both be positive"):
        question_panel("What?", CHOICES, width=width, height=height)


@BOTH
@pytest.mark.parametrize("name", ASKING)
def test_the_question_is_asked_then_the_picture_holds_then_the_answer_is_said(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    lesson = lesson_named(name, changed, tmp_path)
    scene = built(lesson)
    asked = scene.question
    assert asked is not None and lesson.question is not None
    assert asked["answer"] == lesson.question.answer_for(lesson.params)
    assert [c["key"] for c in asked["choices"]] == [k for k, _ in lesson.question.choices]
    # The voice asks: the prompt is a caption, the choices said with it, before ask_s.
    shown = [text for text, _ in scene.captions]
    asking = next(i for i, text in enumerate(shown) if text.startswith(lesson.question.prompt))
    for _, choice in lesson.question.choices:
        assert choice[1:] in shown[asking]
    # Then the picture holds for the learner to think: nothing moves, no new caption.
    fps = scene.frame_rate
    think_end = asked["ask_s"] + THINK_S
    for seg in scene.track_segments:
        assert seg.video_t1 <= asked["ask_s"] + 1e-9 or seg.video_t0 >= think_end - 1e-9
    # The answer comes after the hold and says the right choice.
    assert asked["reveal_s"] >= think_end - 1 / fps
    assert asked["answer_text"].lower().startswith(
        f"the answer: {lesson.question.text_of(asked['answer']).lower()}")
    assert any(text == asked["answer_text"] for text in shown[asking + 1:])
    # The event plays between the hold and the answer (a collision, the numbers put in, the
    # curve drawn): the answer is not said as soon as the hold ends.
    assert asked["reveal_s"] > think_end + 1.0


def _table(question: str) -> str:
    return ('[lessons.x]\nscene = "EqualMassExchange"\ntitle = "T"\ndescription = "D"\n'
            f"{question}\n[lessons.x.params]\nm = 1.0\nu1 = 2.0\nu2 = -1.0\nsecond_u1 = 2.0\n"
            "second_u2 = 0.0\n")


def _question_lesson(tmp_path: Path, choices: str, *, u2: float = -1.0) -> Lesson:
    path = tmp_path / "lessons.toml"
    table = _table(f'[lessons.x.question]\nprompt = "What will ball 1 do?"\n{choices}')
    path.write_text(table.replace("u2 = -1.0", f"u2 = {u2!r}"), encoding="utf-8")
    return load_lessons(path)["x"]


def test_choices_the_physics_contradicts_fail_the_scene_before_its_first_frame(
        tmp_path: Path) -> None:
    # Ball 2 comes in at -1 m/s: equal masses swap, so ball 1 bounces back; neither choice is
    # right. The file reads (its answer needs the core, which reading it does not import); the
    # scene refuses to start.
    from scenes.equal_mass_exchange import EqualMassExchange

    lesson = _question_lesson(
        tmp_path, 'choices = { stops = "It stops", "keeps-going" = "It keeps going" }')
    with pytest.raises(LessonError, match=r"lesson 'x' / scene EqualMassExchange: the "
                                          r"question's choices 'stops', 'keeps-going': with "
                                          r"these parameters none of them is right"):
        EqualMassExchange(lesson=lesson)


@dataclass(frozen=True)
class _TwoTrue(LessonParams):
    def claims(self) -> dict[str, bool]:
        return {"a": True, "b": True, "c": False}


def test_choices_of_which_two_are_right_fail_naming_both() -> None:
    question = Question("Which?", (("a", "A"), ("b", "B"), ("c", "C")))
    with pytest.raises(LessonError, match=r"'a' and 'b' all are right; exactly one must be"):
        question.answer_for(_TwoTrue())


def test_a_choice_the_physics_cannot_judge_is_refused_naming_those_it_can(
        tmp_path: Path) -> None:
    lesson = _question_lesson(tmp_path,
                              'choices = { stops = "It stops", explodes = "It explodes" }')
    assert lesson.question is not None
    with pytest.raises(LessonError, match=re.escape(
            "the question's choice 'explodes' is not one the physics of EqualMassExchange can "
            "judge; its choices may be 'stops', 'bounces-back', 'keeps-going', "
            "'stays-at-rest', 'moves-off'")):
        lesson.question.answer_for(lesson.params, lesson="x", scene=lesson.scene)


def test_the_answer_follows_the_parameters_not_the_file(tmp_path: Path) -> None:
    choices = ('choices = { stops = "It stops", "bounces-back" = "It bounces back", '
               '"keeps-going" = "It keeps going" }')
    coming_back = _question_lesson(tmp_path, choices, u2=-1.0)
    at_rest = _question_lesson(tmp_path, choices, u2=0.0)
    assert coming_back.question is not None and at_rest.question is not None
    assert coming_back.question.answer_for(coming_back.params) == "bounces-back"
    assert at_rest.question.answer_for(at_rest.params) == "stops"
