"""The question file: what a scene may ask, checked when the worker writes it and whenever it is
read, with errors that name the field, the value and the fix."""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any

import pytest

from collision_lessons.question import (
    FORMAT,
    QuestionError,
    question_from,
    read_question,
    write_question,
)

ASKED: dict[str, Any] = {
    "prompt": "What will ball 1 do after it hits ball 2?",
    "choices": [{"key": "stop", "text": "It stops"}, {"key": "back", "text": "It bounces back"},
                {"key": "on", "text": "It keeps going"}],
    "answer": "stop",
    "ask_s": 12.4,
    "reveal_s": 21.0,
    "answer_text": "Ball 1 stops, and ball 2 moves off at +2 m/s.",
}


def changed(**fields: Any) -> dict[str, Any]:
    data = copy.deepcopy(ASKED)
    data.update(fields)
    return data


def test_a_question_is_written_with_its_format_and_read_back_the_same(tmp_path: Path) -> None:
    path = tmp_path / "lesson.question.json"
    written = write_question(path, ASKED, duration=30.0)
    data = json.loads(path.read_text(encoding="utf-8"))
    assert data == {"format": FORMAT, **ASKED}
    read = read_question(path, 30.0)
    assert read.to_dict() == ASKED == written.to_dict()
    assert read.keys == ("stop", "back", "on")
    assert [read.letter(k) for k in read.keys] == ["a", "b", "c"]


@pytest.mark.parametrize(("data", "message"), [
    ({k: v for k, v in ASKED.items() if k != "answer"}, "missing key(s) answer"),
    (changed(hint="x"), "unknown key(s) hint"),
    (changed(prompt=""), "prompt must be a non-empty string, got ''"),
    (changed(prompt=3), "prompt must be a non-empty string, got 3"),
    (changed(choices="stop"), "choices must be a list"),
    (changed(choices=[{"key": "stop", "text": "It stops"}]), "1 choice(s); a question needs 2"),
    (changed(choices=[{"key": "stop"}, {"key": "on", "text": "On"}]),
     "choices[0] must be an object with exactly key and text"),
    (changed(choices=[{"key": "a b", "text": "A"}, {"key": "c", "text": "C"}]),
     "choice key 'a b' is not allowed"),
    (changed(choices=[{"key": "stop", "text": "A"}, {"key": "stop", "text": "B"}]),
     "choice key(s) 'stop' appear more than once"),
    (changed(answer="left"), "answer 'left' is not a key of its choices (stop, back, on)"),
    (changed(ask_s="12"), "ask_s must be a finite number of video seconds, got '12'"),
    (changed(ask_s=True), "ask_s must be a finite number"),
    (changed(reveal_s=float("nan")), "reveal_s must be a finite number"),
    (changed(ask_s=0), "must satisfy 0 < ask_s < reveal_s"),
    (changed(ask_s=21.0), "must satisfy 0 < ask_s < reveal_s"),
    (changed(reveal_s=31.0), "reveal_s = 31.0 is after the end of the video (30.000 s)"),
    (changed(answer_text="x" * 501), "answer_text is 501 characters long; at most 500"),
])
def test_a_bad_question_is_refused_saying_what_is_wrong(data: dict[str, Any],
                                                        message: str) -> None:
    with pytest.raises(QuestionError) as raised:
        question_from(data, 30.0)
    assert str(raised.value).startswith("the scene's question: ")
    assert message in str(raised.value)


def test_the_worker_writes_no_file_for_a_bad_question(tmp_path: Path) -> None:
    path = tmp_path / "lesson.question.json"
    with pytest.raises(QuestionError, match="after the end of the video"):
        write_question(path, changed(reveal_s=40.0), duration=30.0)
    assert not path.exists()


def test_reveal_may_be_the_last_instant_of_the_video() -> None:
    assert question_from(changed(reveal_s=30.0005), 30.0).reveal_s == 30.0005


@pytest.mark.parametrize(("text", "message"), [
    ("{", "not valid JSON"),
    (json.dumps(ASKED), "format None is not 'collision-lessons-question/1'"),
    (json.dumps({"format": "collision-lessons-question/0", **ASKED}), "format 'collision-"),
    (json.dumps({"format": FORMAT, **changed(answer="left")}), "answer 'left' is not a key"),
])
def test_every_read_checks_the_file_again(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "lesson.question.json"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(QuestionError) as raised:
        read_question(path)
    assert str(raised.value).startswith(str(path))
    assert message in str(raised.value)


def test_a_read_checks_the_question_against_the_video_it_is_read_with(tmp_path: Path) -> None:
    path = tmp_path / "lesson.question.json"
    write_question(path, ASKED, duration=30.0)
    with pytest.raises(QuestionError, match="after the end of the video"):
        read_question(path, duration=20.0)
