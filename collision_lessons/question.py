"""A lesson's predict-then-watch question: ``<lesson>.question.json`` beside its video.

A scene that asks a question has, after its render, an attribute ``question``: a plain dict
(absent or None when the lesson asks nothing)::

    {"prompt": "What will ball 1 do after it hits ball 2?",
     "choices": [{"key": "stop", "text": "It stops"}, {"key": "back", "text": "It bounces back"},
                 {"key": "on", "text": "It keeps going"}],
     "answer": "stop",     # a key of choices, worked out from the physics by the scene
     "ask_s": 12.4,        # video seconds: the question is on screen and the voice has asked
     "reveal_s": 21.0,     # video seconds: the event has played and the video says the answer
     "answer_text": "Ball 1 stops, and ball 2 moves off at +2 m/s."}

The render worker checks it (:func:`question_from`) against the video's length and writes it
with :func:`write_question`, adding ``"format": FORMAT``; every reader (the course page, the
SCORM packages) reads it with :func:`read_question`, which checks it again. What is checked:
exactly these keys; the texts are non-empty strings (the prompt and answer text at most
:data:`MAX_TEXT` characters, a choice's text at most :data:`MAX_CHOICE_TEXT`); 2 to
:data:`MAX_CHOICES` choices with distinct keys matching :data:`KEY_PATTERN` (keys go into HTML
attributes and the LMS's records); the answer is one of the keys; ``0 < ask_s < reveal_s <=``
the video's length (to :data:`END_SLACK_S`, the rounding of a length read back from the file).
"""

from __future__ import annotations

import json
import math
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = [
    "END_SLACK_S",
    "FORMAT",
    "KEY_PATTERN",
    "MAX_CHOICES",
    "MAX_CHOICE_TEXT",
    "MAX_TEXT",
    "QUESTION_SUFFIX",
    "Choice",
    "Question",
    "QuestionError",
    "question_from",
    "read_question",
    "write_question",
]

#: The format written into every question file; a reader refuses any other.
FORMAT = "collision-lessons-question/1"
#: ``<lesson><QUESTION_SUFFIX>`` in the lesson's quality folder.
QUESTION_SUFFIX = ".question.json"
#: A choice's key: a short identifier (it becomes an HTML attribute and the LMS's response).
KEY_PATTERN = re.compile(r"[A-Za-z0-9_.-]{1,64}")
#: At most this many choices: the LMS records a choice as one letter, a to z.
MAX_CHOICES = 26
MAX_TEXT = 500
MAX_CHOICE_TEXT = 200
#: How far past the video's length reveal_s may be (the length read back from the MP4 is
#: rounded to its time base).
END_SLACK_S = 0.001
_KEYS = ("prompt", "choices", "answer", "ask_s", "reveal_s", "answer_text")


class QuestionError(ValueError):
    """A question that cannot be used; the message names the field, the value and the fix."""


def _text(where: str, field: str, value: object, limit: int) -> str:
    if not isinstance(value, str) or not value.strip():
        raise QuestionError(f"{where}: {field} must be a non-empty string, got {value!r}")
    if len(value) > limit:
        raise QuestionError(f"{where}: {field} is {len(value)} characters long; at most "
                            f"{limit} are allowed (shorten it)")
    return value


def _seconds(where: str, field: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise QuestionError(f"{where}: {field} must be a finite number of video seconds, got "
                            f"{value!r}")
    return float(value)


@dataclass(frozen=True)
class Choice:
    """One answer the learner can pick: its ``key`` (an identifier) and the ``text`` shown."""

    key: str
    text: str

    def __post_init__(self) -> None:
        if not isinstance(self.key, str) or not KEY_PATTERN.fullmatch(self.key):
            raise QuestionError(f"choice key {self.key!r} is not allowed: use 1 to 64 letters, "
                                "digits, '_', '.' and '-'")
        _text(f"choice {self.key!r}", "text", self.text, MAX_CHOICE_TEXT)


@dataclass(frozen=True)
class Question:
    """A checked question (see the module docstring); ``duration`` is the video's length in
    seconds when it is known (a question is always checked against it before it is written)."""

    prompt: str
    choices: tuple[Choice, ...]
    answer: str
    ask_s: float
    reveal_s: float
    answer_text: str
    duration: float | None = None

    def __post_init__(self) -> None:
        where = "question"
        _text(where, "prompt", self.prompt, MAX_TEXT)
        _text(where, "answer_text", self.answer_text, MAX_TEXT)
        if not isinstance(self.choices, tuple) or not all(
                isinstance(c, Choice) for c in self.choices):
            raise QuestionError(f"{where}: choices must be a tuple of Choice, got "
                                f"{self.choices!r}")
        if not 2 <= len(self.choices) <= MAX_CHOICES:
            raise QuestionError(f"{where}: {len(self.choices)} choice(s); a question needs 2 to "
                                f"{MAX_CHOICES}")
        keys = [c.key for c in self.choices]
        repeated = sorted({k for k in keys if keys.count(k) > 1})
        if repeated:
            raise QuestionError(f"{where}: choice key(s) {', '.join(map(repr, repeated))} "
                                "appear more than once; every choice needs its own key")
        if self.answer not in keys:
            raise QuestionError(f"{where}: answer {self.answer!r} is not a key of its choices "
                                f"({', '.join(keys)})")
        ask = _seconds(where, "ask_s", self.ask_s)
        reveal = _seconds(where, "reveal_s", self.reveal_s)
        if not 0 < ask < reveal:
            raise QuestionError(f"{where}: ask_s = {ask!r} and reveal_s = {reveal!r} must satisfy "
                                "0 < ask_s < reveal_s (ask before the event, tell after it)")
        if self.duration is not None:
            length = _seconds(where, "the video's length", self.duration)
            if reveal > length + END_SLACK_S:
                raise QuestionError(f"{where}: reveal_s = {reveal!r} is after the end of the "
                                    f"video ({length:.3f} s); reveal before it ends")

    @property
    def keys(self) -> tuple[str, ...]:
        return tuple(c.key for c in self.choices)

    def letter(self, key: str) -> str:
        """The letter (``a`` for the first choice) an LMS records for ``key``: SCORM 1.2 writes
        a choice as one character of 0-9 and a-z."""
        return "abcdefghijklmnopqrstuvwxyz"[self.keys.index(key)]

    def to_dict(self) -> dict[str, Any]:
        """The question as the scene gave it (the file's content, without ``format``)."""
        return {
            "prompt": self.prompt,
            "choices": [{"key": c.key, "text": c.text} for c in self.choices],
            "answer": self.answer,
            "ask_s": self.ask_s,
            "reveal_s": self.reveal_s,
            "answer_text": self.answer_text,
        }


def question_from(data: object, duration: float | None = None, *,
                  source: str = "the scene's question") -> Question:
    """The :class:`Question` in ``data`` (the scene's dict, or a file's content without its
    ``format``), checked against a video of ``duration`` seconds; :class:`QuestionError`
    names what is wrong, prefixed with ``source``."""
    try:
        if not isinstance(data, dict):
            raise QuestionError(f"must be a JSON object (a dict), got {type(data).__name__}")
        missing = [k for k in _KEYS if k not in data]
        unknown = sorted(set(data) - set(_KEYS))
        if missing or unknown:
            raise QuestionError(
                "; ".join(part for part in (
                    f"missing key(s) {', '.join(missing)}" if missing else "",
                    f"unknown key(s) {', '.join(map(str, unknown))}" if unknown else "") if part)
                + f" (a question has exactly {', '.join(_KEYS)})")
        choices = data["choices"]
        if not isinstance(choices, list):
            raise QuestionError(f"choices must be a list of {{key, text}} objects, got "
                                f"{choices!r}")
        made = []
        for i, choice in enumerate(choices):
            if not isinstance(choice, dict) or set(choice) != {"key", "text"}:
                raise QuestionError(f"choices[{i}] must be an object with exactly key and text, "
                                    f"got {choice!r}")
            made.append(Choice(choice["key"], choice["text"]))
        return Question(prompt=data["prompt"], choices=tuple(made), answer=data["answer"],
                        ask_s=data["ask_s"], reveal_s=data["reveal_s"],
                        answer_text=data["answer_text"], duration=duration)
    except QuestionError as error:
        raise QuestionError(f"{source}: {error}") from None


def write_question(path: Path, question: Question | dict[str, Any], duration: float) -> Question:
    """Check ``question`` against a video of ``duration`` seconds and write it to ``path``."""
    checked = question_from(question.to_dict() if isinstance(question, Question) else question,
                            duration)
    data = {"format": FORMAT, **checked.to_dict()}
    path.write_text(json.dumps(data, indent=2, ensure_ascii=False) + "\n", encoding="utf-8")
    return checked


def read_question(path: Path, duration: float | None = None) -> Question:
    """The question written at ``path`` by :func:`write_question`, checked again (against a
    video of ``duration`` seconds when given)."""
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as error:
        raise QuestionError(f"{path}: cannot read it ({error.strerror})") from None
    except json.JSONDecodeError as error:
        raise QuestionError(f"{path}: not valid JSON ({error}); render the lesson again") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else None
        raise QuestionError(f"{path}: format {found!r} is not {FORMAT!r}; render the lesson "
                            "again")
    body = {k: v for k, v in data.items() if k != "format"}
    return question_from(body, duration, source=str(path))
