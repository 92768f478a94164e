"""Building the lesson scenes in tests: without video (numbers, track) and rendered (MP4, .srt).

(A module with its own name, not conftest.py, so that ``from scene_support import ...`` can never
pick up another folder's conftest; ``conftest.py`` only re-exports the fixtures.)


``built(scene, lesson)`` runs a scene's ``construct`` with Manim's ``skip_animations`` and
``dry_run``: every mobject is created and placed, the timeline is counted, captions are made,
but no frame is encoded (about a second per scene). ``rendered`` renders each default lesson once
per session at -ql (854x480, 15 fps) into a temporary folder.
"""

from __future__ import annotations

import importlib
import json
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from unittest.mock import patch

import manim.mobject.text.tex_mobject as tex_mobject
import numpy as np
import pytest
from manim import tempconfig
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


def changed_lessons_file(tmp_path: Path) -> Path:
    """A copy of lessons.toml with every lesson's parameters set to its scene's CHANGED."""
    out = []
    for name, lesson in load_lessons().items():
        out += [f"[lessons.{name}]", f"scene = {json.dumps(lesson.scene)}",
                f"title = {json.dumps(lesson.title)}",
                f"description = {json.dumps(lesson.description)}", f"[lessons.{name}.params]"]
        out += [f"{k} = {v!r}" for k, v in changed_params(lesson).items()]
    path = tmp_path / "lessons.toml"
    path.write_text("\n".join(out) + "\n", encoding="utf-8")
    return path


@dataclass
class Advance:
    """What the scene drew at the end of one ``advance``: physical time, centres, radii."""

    key: str
    t: float
    centres: list[np.ndarray]
    radii: list[float]


def build(lesson: Lesson, media_dir: Path) -> LessonScene:
    """Run ``construct`` of ``lesson``'s scene without encoding video.

    The scene gets two test-only attributes: ``test_advances`` (an :class:`Advance` per call of
    ``advance``) and ``test_tex_calls`` (how many formulas it asked LaTeX for).
    """
    advances: list[Advance] = []
    tex_calls: list[str] = []
    advance = LessonScene.advance
    to_svg = tex_mobject.tex_to_svg_file

    def spy_advance(self: LessonScene, key: str, phys_t1: float, **kwargs: Any) -> float:
        t = advance(self, key, phys_t1, **kwargs)
        drawn = self.track_mobjects[key]
        advances.append(Advance(key, t, [m.get_center().copy() for m in drawn],
                                [m.width / 2 for m in drawn]))
        return t

    def spy_tex(expression: str, *args: Any, **kwargs: Any) -> Any:
        tex_calls.append(expression)
        return to_svg(expression, *args, **kwargs)

    with tempconfig({**LOW, "media_dir": str(media_dir), "dry_run": True}), \
            patch.object(LessonScene, "advance", spy_advance), \
            patch.object(tex_mobject, "tex_to_svg_file", spy_tex):
        scene = scene_class(lesson.scene)(lesson=lesson, skip_animations=True)
        scene.render()
    scene.test_advances = advances  # type: ignore[attr-defined]
    scene.test_tex_calls = len(tex_calls)  # type: ignore[attr-defined]
    return scene


@pytest.fixture(scope="session")
def media_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One media folder for the session, so LaTeX is compiled once per formula."""
    return tmp_path_factory.mktemp("media")


@pytest.fixture(scope="session")
def built(media_dir: Path) -> Callable[[Lesson], LessonScene]:
    cache: dict[tuple[str, str], LessonScene] = {}

    def cached(lesson: Lesson) -> LessonScene:
        key = (lesson.name, repr(lesson.params))
        if key not in cache:
            cache[key] = build(lesson, media_dir)
        return cache[key]

    return cached


@dataclass
class Rendered:
    scene: Any
    mp4: Path
    srt: Path
    seconds: float


@pytest.fixture(scope="session")
def rendered(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Rendered]]:
    """Every default lesson rendered once at -ql, as the pipeline does (tempconfig, lesson=)."""
    import time

    out: dict[str, Rendered] = {}
    root = tmp_path_factory.mktemp("renders")
    for lesson in load_lessons().values():
        media = root / lesson.name
        start = time.perf_counter()
        with tempconfig({**LOW, "media_dir": str(media)}):
            scene = scene_class(lesson.scene)(lesson=lesson)
            scene.render()
        seconds = time.perf_counter() - start
        mp4 = next(media.rglob(f"{lesson.scene}.mp4"))
        out[lesson.name] = Rendered(scene, mp4, mp4.with_suffix(".srt"), seconds)
    yield out
