"""The lessons in tests: their scene classes and a changed lessons file.

(A module with its own name, not conftest.py, so that ``from scene_support import ...`` can never
pick up another folder's conftest.) Scenes built without video are ``built`` (tests/conftest.py,
tests/scene_builds.py); rendered videos come from the session's render of the repository by the
real command (``rendered_repo``).
"""

from __future__ import annotations

import importlib
import json
from pathlib import Path
from typing import Any

from oracles import oracle_for

from scenes.kit.lessons import Lesson, load_lessons, scene_modules
from scenes.kit.motion import LessonScene

QUIET = {"progress_bar": "none", "verbosity": "ERROR", "disable_caching": True}
LOW = {"quality": "low_quality", **QUIET}

def scene_class(name: str) -> type[LessonScene]:
    cls: type[LessonScene] = getattr(importlib.import_module(scene_modules()[name]), name)
    return cls


def changed_params(lesson: Lesson) -> dict[str, Any]:
    """The second parameter set of the lesson's scene (its oracle's ``CHANGED``)."""
    return dict(oracle_for(lesson.scene).CHANGED)


def lesson_named(name: str, changed: bool, tmp_path: Path) -> Lesson:
    """The lesson ``name`` of lessons.toml, with its scene's CHANGED parameters if ``changed``
    (the changed file written in ``tmp_path``)."""
    lessons = load_lessons(changed_lessons_file(tmp_path)) if changed else load_lessons()
    return lessons[name]


def changed_lessons_file(tmp_path: Path) -> Path:
    """A copy of lessons.toml with every lesson's parameters set to its scene's CHANGED."""
    out = []
    for name, lesson in load_lessons().items():
        out += [f"[lessons.{name}]", f"scene = {json.dumps(lesson.scene)}",
                f"title = {json.dumps(lesson.title)}",
                f"description = {json.dumps(lesson.description)}"]
        if lesson.question is not None:  # its answer worked out again, for the new numbers
            choices = ", ".join(f"{json.dumps(k)} = {json.dumps(t)}"
                                for k, t in lesson.question.choices)
            out += [f"[lessons.{name}.question]", f"prompt = {json.dumps(lesson.question.prompt)}",
                    f"choices = {{ {choices} }}"]
        out += [f"[lessons.{name}.params]"]
        out += [f"{k} = {v!r}" for k, v in changed_params(lesson).items()]
    path = tmp_path / "lessons.toml"
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path
