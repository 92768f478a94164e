"""Building the lesson scenes in tests without video, once per session, and what they called.

``built(lesson)`` (a session fixture, tests/conftest.py) runs a scene's ``construct`` with Manim's
``skip_animations`` and ``dry_run``: every mobject is created and placed, the timeline is counted,
captions are made, but no frame is drawn or encoded (about a second per scene).

When the run needs ``lesson_calls`` (what each lesson's build called, which the render's depfile
must hold: tests/pipeline/test_render_lessons.py, test_core_edits.py), the worker that makes
``built`` first builds every lesson of ``scenes/lessons.toml`` with the project's functions
instrumented (:meth:`Builds.record_lessons`, tests/call_recorder.py), which records every
project function that ran and whether another package called it, keeps those scenes for the
tests, and shares the calls of each with the other workers (tests/conftest.py): one build of
each lesson serves both.
"""

from __future__ import annotations

import contextlib
import importlib
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from unittest.mock import patch

import numpy as np
from call_recorder import CallRecorder

ROOT = Path(__file__).resolve().parents[1]
QUIET = {"progress_bar": "none", "verbosity": "ERROR", "disable_caching": True}
LOW = {"quality": "low_quality", **QUIET}


@dataclass
class Advance:
    """What the scene drew at the end of one ``advance``: physical time, centres, and half-sizes
    along each body's line (radii)."""

    key: str
    t: float
    centres: list[np.ndarray]
    radii: list[float]


def build(lesson: Any, media_dir: Path, recorder: CallRecorder | None = None) -> Any:
    """Run ``construct`` of ``lesson``'s scene without encoding video (its calls recorded by
    ``recorder``).

    The scene gets two test-only attributes: ``test_advances`` (an :class:`Advance` per run
    each ``advance`` or ``advance_together`` moved) and ``test_tex_calls`` (how many formulas
    it asked LaTeX for).
    """
    import manim.mobject.text.tex_mobject as tex_mobject
    from manim import tempconfig

    from scenes.kit.lessons import scene_modules
    from scenes.kit.motion import LessonScene

    advances: list[Advance] = []
    tex_calls: list[str] = []
    advance = LessonScene.advance_together  # advance() moves one run through it
    to_svg = tex_mobject.tex_to_svg_file

    def spy_advance(self: Any, keys: Any, phys_t1: float, **kwargs: Any) -> float:
        t = advance(self, keys, phys_t1, **kwargs)
        for key in keys:
            drawn = self.track_mobjects[key]
            # The drawn half-size along the body's line (a block falling is measured upright).
            along = [m.height if abs(b.axis[1]) > abs(b.axis[0]) else m.width
                     for m, b in zip(drawn, self.track_bodies[key], strict=True)]
            advances.append(Advance(key, t, [m.get_center().copy() for m in drawn],
                                    [a / 2 for a in along]))
        return t

    def spy_tex(expression: str, *args: Any, **kwargs: Any) -> Any:
        tex_calls.append(expression)
        return to_svg(expression, *args, **kwargs)

    cls = getattr(importlib.import_module(scene_modules()[lesson.scene]), lesson.scene)
    # The scene is made inside the recording: its set-up runs lesson code too (the answer to
    # its question, from the core).
    with tempconfig({**LOW, "media_dir": str(media_dir), "dry_run": True}), \
            patch.object(LessonScene, "advance_together", spy_advance), \
            patch.object(tex_mobject, "tex_to_svg_file", spy_tex), \
            contextlib.nullcontext() if recorder is None else recorder.recording():
        scene = cls(lesson=lesson, skip_animations=True)
        scene.render()
    scene.test_advances = advances  # type: ignore[attr-defined]
    scene.test_tex_calls = len(tex_calls)  # type: ignore[attr-defined]
    return scene


class Builds:
    """Scenes built once per session, by lesson name and parameters."""

    def __init__(self, media_dir: Path) -> None:
        from shared_runs import seed_tex_cache

        self.media_dir = media_dir
        self.scenes: dict[tuple[str, str], Any] = {}
        seed_tex_cache(media_dir / "Tex")  # Manim's tex_dir under media_dir, as build() sets it

    @staticmethod
    def key(lesson: Any) -> tuple[str, str]:
        return lesson.name, repr(lesson.params)

    def __call__(self, lesson: Any) -> Any:
        key = self.key(lesson)
        if key not in self.scenes:
            self.scenes[key] = build(lesson, self.media_dir)
        return self.scenes[key]

    def record_lessons(self) -> dict[str, dict[str, list[list[str]]]]:
        """Build every lesson of the lessons file with its calls recorded (kept like any other
        build); per lesson, ``{"called", "direct"}`` (tests/call_recorder.py) as JSON-ready
        lists."""
        from scenes.kit.lessons import load_lessons, scene_modules

        lessons = load_lessons()
        modules = scene_modules()
        for lesson in lessons.values():  # imported before the project's code is instrumented
            importlib.import_module(modules[lesson.scene])
        found = {}
        with CallRecorder(ROOT, PROJECT) as recorder:
            for name, lesson in lessons.items():
                self.scenes[self.key(lesson)] = build(lesson, self.media_dir, recorder)
                found[name] = {kind: sorted([m, n] for m, n in pairs)
                               for kind, pairs in recorder.take().items()}
        return found


PROJECT = ("collision_core", "scenes")
