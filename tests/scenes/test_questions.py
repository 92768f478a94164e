"""Predict, then watch: a lesson asks its question before its key event, holds the picture for
the learner to think, plays the event and then says the answer, which the physics decides
(the parameter class's claims, from the core), never the lessons file.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from pathlib import Path

import pytest
from scene_support import changed_lessons_file

from scenes.kit.lessons import Lesson, load_lessons
from scenes.kit.motion import LessonScene
from scenes.kit.params import LessonError
from scenes.kit.timeline import THINK_S

ASKING = [name for name, lesson in load_lessons().items() if lesson.question is not None]
BOTH = pytest.mark.parametrize("changed", [False, True], ids=["defaults", "changed"])


def _lesson(name: str, changed: bool, tmp_path: Path) -> Lesson:
    lessons = load_lessons(changed_lessons_file(tmp_path)) if changed else load_lessons()
    return lessons[name]


def test_every_lesson_but_the_one_still_to_come_asks_a_question() -> None:
    assert len(ASKING) >= 9


@BOTH
@pytest.mark.parametrize("name", ASKING)
def test_the_question_is_asked_then_the_picture_holds_then_the_answer_is_said(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    lesson = _lesson(name, changed, tmp_path)
    scene = built(lesson)
    asked = scene.question
    assert asked is not None and lesson.question is not None
    assert asked["answer"] == lesson.question.answer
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
        f"the answer: {lesson.question.answer_text.lower()}")
    assert any(text == asked["answer_text"] for text in shown[asking + 1:])
    # The event plays between the hold and the answer (a collision, the numbers put in, the
    # curve drawn): the answer is not said as soon as the hold ends.
    assert asked["reveal_s"] > think_end + 1.0


def _table(question: str) -> str:
    return ('[lessons.x]\nscene = "EqualMassExchange"\ntitle = "T"\ndescription = "D"\n'
            f"{question}\n[lessons.x.params]\nm = 1.0\nu1 = 2.0\nu2 = -1.0\nsecond_u1 = 2.0\n"
            "second_u2 = 0.0\n")


def test_choices_the_physics_contradicts_fail_saying_so(tmp_path: Path) -> None:
    # Ball 2 comes in at -1 m/s: equal masses swap, so ball 1 bounces back; neither choice is
    # right.
    path = tmp_path / "lessons.toml"
    path.write_text(_table('[lessons.x.question]\nprompt = "What will ball 1 do?"\n'
                           'choices = { stops = "It stops", "keeps-going" = "It keeps going" }'),
                    encoding="utf-8")
    with pytest.raises(LessonError, match=r"lesson 'x' / scene EqualMassExchange: the "
                                          r"question's choices 'stops', 'keeps-going': with "
                                          r"these parameters none of them is right"):
        load_lessons(path)


def test_a_choice_the_physics_cannot_judge_is_refused_naming_those_it_can(
        tmp_path: Path) -> None:
    path = tmp_path / "lessons.toml"
    path.write_text(_table('[lessons.x.question]\nprompt = "What will ball 1 do?"\n'
                           'choices = { stops = "It stops", explodes = "It explodes" }'),
                    encoding="utf-8")
    with pytest.raises(LessonError, match=re.escape(
            "the question's choice 'explodes' is not one the physics of EqualMassExchange can "
            "judge; its choices may be 'stops', 'bounces-back', 'keeps-going', "
            "'stays-at-rest', 'moves-off'")):
        load_lessons(path)


def test_the_answer_follows_the_parameters_not_the_file(tmp_path: Path) -> None:
    path = tmp_path / "lessons.toml"
    choices = ('choices = { stops = "It stops", "bounces-back" = "It bounces back", '
               '"keeps-going" = "It keeps going" }')
    path.write_text(_table(f'[lessons.x.question]\nprompt = "What will ball 1 do?"\n{choices}'),
                    encoding="utf-8")
    question = load_lessons(path)["x"].question
    assert question is not None and question.answer == "bounces-back"
    at_rest = path.read_text(encoding="utf-8").replace("u2 = -1.0", "u2 = 0.0")
    path.write_text(at_rest, encoding="utf-8")
    question = load_lessons(path)["x"].question
    assert question is not None and question.answer == "stops"
