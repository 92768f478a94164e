"""Building the lesson scenes in tests without video, once per session, and what they called.

``built(lesson)`` (a session fixture, tests/conftest.py) runs a scene's ``construct`` with Manim's
``skip_animations`` and ``dry_run``: every mobject is created and placed, the timeline is counted,
captions are made, but no frame is drawn or encoded (about a second per scene).

When the run needs ``lesson_calls`` (what each lesson's build called, which the render's depfile
must hold: tests/pipeline/test_render_lessons.py, test_core_edits.py), the worker that makes
``built`` first builds every lesson of ``scenes/lessons.toml`` under cProfile
(:meth:`Builds.profile_lessons`), which records every function called and its callers at C
speed, keeps those scenes for the tests, and shares :func:`project_calls` of each with the
other workers (tests/conftest.py): one build of each lesson serves both.
"""

from __future__ import annotations

import ast
import cProfile
import functools
import importlib
import pstats
from dataclasses import dataclass
from pathlib import Path
from typing import Any
from unittest.mock import patch

import numpy as np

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


def build(lesson: Any, media_dir: Path, profile: cProfile.Profile | None = None) -> Any:
    """Run ``construct`` of ``lesson``'s scene without encoding video (under ``profile``).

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
    with tempconfig({**LOW, "media_dir": str(media_dir), "dry_run": True}), \
            patch.object(LessonScene, "advance_together", spy_advance), \
            patch.object(tex_mobject, "tex_to_svg_file", spy_tex):
        scene = cls(lesson=lesson, skip_animations=True)
        if profile is not None:
            profile.enable()
        try:
            scene.render()
        finally:
            if profile is not None:
                profile.disable()
    scene.test_advances = advances  # type: ignore[attr-defined]
    scene.test_tex_calls = len(tex_calls)  # type: ignore[attr-defined]
    return scene


class Builds:
    """Scenes built once per session, by lesson name and parameters."""

    def __init__(self, media_dir: Path) -> None:
        self.media_dir = media_dir
        self.scenes: dict[tuple[str, str], Any] = {}

    @staticmethod
    def key(lesson: Any) -> tuple[str, str]:
        return lesson.name, repr(lesson.params)

    def __call__(self, lesson: Any) -> Any:
        key = self.key(lesson)
        if key not in self.scenes:
            self.scenes[key] = build(lesson, self.media_dir)
        return self.scenes[key]

    def profile_lessons(self) -> dict[str, dict[str, list[list[str]]]]:
        """Build every lesson of the lessons file under cProfile (kept like any other build);
        per lesson, :func:`project_calls` as JSON-ready lists."""
        from scenes.kit.lessons import load_lessons

        found = {}
        for name, lesson in load_lessons().items():
            # C functions are never project code; leaving them out makes profiling 15 % cheaper.
            profile = cProfile.Profile(builtins=False)
            self.scenes[self.key(lesson)] = build(lesson, self.media_dir, profile)
            found[name] = {kind: sorted([m, n] for m, n in pairs)
                           for kind, pairs in project_calls(profile).items()}
        return found


def module_of(filename: str) -> str:
    return ".".join(Path(filename).relative_to(ROOT).with_suffix("").parts).removesuffix(
        ".__init__")


@functools.cache
def _top_level(filename: str) -> list[tuple[int, int, str]]:
    tree = ast.parse(Path(filename).read_bytes())
    return [(node.lineno, node.end_lineno or node.lineno, node.name) for node in tree.body
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef)]


def top_level_name(filename: str, line: int) -> str | None:
    """The top-level def or class of ``filename`` holding ``line`` (a method counts as its
    class, a nested function as the function that holds it); None for module-level code."""
    for first, last, name in _top_level(filename):
        if first <= line <= last:
            return name
    return None


PROJECT = ("collision_core", "scenes")


def project_calls(profile: cProfile.Profile) -> dict[str, set[tuple[str, str]]]:
    """``{"called": every (module, top-level name) of project code that ran, "direct": those
    of them that code of another package called (the core functions a scene calls itself)}``.
    """
    prefix = str(ROOT) + "/"
    stats = pstats.Stats(profile).stats  # type: ignore[attr-defined]
    called: set[tuple[str, str]] = set()
    direct: set[tuple[str, str]] = set()
    for (filename, line, _), (*_, callers) in stats.items():
        if not filename.startswith(prefix):
            continue
        module = module_of(filename)
        top = top_level_name(filename, line)
        if top is None or module.split(".")[0] not in PROJECT:
            continue
        called.add((module, top))
        package = module.split(".")[0]
        for caller_file, _, _ in callers:
            if (caller_file.startswith(prefix)
                    and module_of(caller_file).split(".")[0] != package):
                direct.add((module, top))
    return {"called": called, "direct": direct}
