"""What each scene must show, computed from the core and the parameters alone (not from the
scene), written with the one number rule; and what a built scene did show.

One oracle module per scene file, ``oracles/<scene module>.py``, holds what the tests need to
know of its lessons: ``DEFAULTS`` (lesson name -> the parameters the course asked for),
``CHANGED`` (a second parameter set), ``BAD`` (``(parameters, parameter named, text of the
allowed range)`` cases the loader must refuse) and ``expected(exp, params)``, which adds to
``exp`` every number the video may show and those it must show. A new lesson brings its oracle
with its own tests; the generic tests find it through the scene class.
"""

from __future__ import annotations

import importlib
import math
import re
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

from manim import MathTex, Text

from collision_core import collide, kinetic_energy, momentum
from scenes.kit.lessons import Lesson
from scenes.kit.motion import LessonScene
from scenes.kit.numbers import fmt, numbers_in, percent


@dataclass
class Expected:
    """``allowed``: every number the scene may show; ``required``: the ones it must show."""

    allowed: set[str] = field(default_factory=set)
    required: set[str] = field(default_factory=set)
    tex: set[str] = field(default_factory=set)

    def add(self, *shown: str, required: bool = False) -> None:
        self.allowed.update(shown)
        if required:
            self.required.update(shown)


def collision_readouts(exp: Expected, m1: float, m2: float, u1: float, u2: float, *,
                       e: float = 1.0, table: bool = True) -> tuple[float, float, float]:
    """Velocities, momentum and kinetic-energy readouts of one collision on the track."""
    v1, v2 = collide(m1, m2, u1, u2, e)
    s = max(abs(u1), abs(u2), abs(v1), abs(v2))
    finite = [(m1, u1, v1)] + ([(m2, u2, v2)] if math.isfinite(m2) else [])
    for m, u, v in finite:
        exp.add(fmt(m), required=True)
        exp.add(fmt(u, signed=True, scale=s), fmt(v, signed=True, scale=s), required=True)
    if table:
        p = {k: [momentum(m, x) for m, x in zip((m1, m2), vel, strict=True)]
             for k, vel in (("before", (u1, u2)), ("after", (v1, v2)))}
        k_ = {k: [kinetic_energy(m, x) for m, x in zip((m1, m2), vel, strict=True)]
              for k, vel in (("before", (u1, u2)), ("after", (v1, v2)))}
        sp = max(abs(x) for row in p.values() for x in row)
        sk = max(x for row in k_.values() for x in row)
        for row in p.values():
            # The first term carries its sign; later ones follow a + or − operator.
            exp.add(fmt(row[0], signed=True, scale=sp), fmt(abs(row[1]), scale=sp))
            exp.add(fmt(row[0] + row[1], signed=True, scale=sp), required=True)
        for row in k_.values():
            exp.add(fmt(row[0], scale=sk), fmt(row[1], scale=sk))
            exp.add(fmt(row[0] + row[1], scale=sk), required=True)
    return v1, v2, s


def percent_number(share: float) -> str:
    """The number a share is given as on screen, in whole percent ("56" for 0.5625)."""
    (number,) = numbers_in(percent(share))
    return number


def oracle_for(scene: type | str) -> ModuleType:
    """The oracle module of a scene: ``oracles/<module of the scene or of the nearest base
    scene that has one>.py``."""
    from scenes.kit.lessons import scene_modules

    if isinstance(scene, str):
        modules = scene_modules()
        if scene not in modules:
            raise AssertionError(f"no scene {scene}")
        candidates = [modules[scene]]
    else:
        candidates = [k.__module__ for k in scene.__mro__]
    for module in candidates:
        name = module.rpartition(".")[2]
        try:
            return importlib.import_module(f"oracles.{name}")
        except ModuleNotFoundError as error:
            if error.name != f"oracles.{name}":
                raise
    raise AssertionError(f"no oracle for scene {scene}: write tests/scenes/oracles/"
                         f"{candidates[0].rpartition('.')[2]}.py (DEFAULTS, CHANGED, BAD, "
                         "expected)")


def expected(lesson: Lesson, slowdowns: set[float]) -> Expected:
    """What ``lesson``'s video must show; ``slowdowns`` are the paces its track really has."""
    exp = Expected()
    for slowdown in slowdowns:
        exp.add(str(int(slowdown)) if slowdown % 1 == 0 else fmt(slowdown), required=True)
    oracle_for(lesson.scene).expected(exp, lesson.params)
    return exp


@dataclass
class Shown:
    numbers: list[str]
    texts: list[str]
    tex: list[str]
    captions: list[str]


def shown(scene: LessonScene) -> Shown:
    """Every number in the scene's Text mobjects (all ever added), its formulas and captions."""
    texts = [t.original_text for t in scene.shown_texts if isinstance(t, Text)]
    tex = [t.tex_string for t in scene.shown_texts if type(t) is MathTex]
    captions = [c.content for c in scene.renderer.file_writer.subcaptions]
    # "Ball 1" and "ball 2" (a question's prompt, a caption's twin) are names, not values.
    numbers = [n for t in texts for n in numbers_in(re.sub(r"\b[Bb]all [12]\b", "ball", t))]
    return Shown(numbers, texts, tex, captions)


def slowdowns(scene: LessonScene) -> set[float]:
    """The real pace of every moving piece of the video (video seconds per physical second)."""
    return {round((s.video_t1 - s.video_t0) / (s.phys_t1 - s.phys_t0), 9)
            for s in scene.track_segments}


def equation_labels(exp: Expected, d: Any) -> None:
    """The equation numbers of derivation ``d`` ("(7)" beside a step, "(7)" in a caption) are
    names of equations, not values: they may be shown."""
    for step in d:
        if step.label:
            exp.add(step.label.strip("()"))


def chart_totals(exp: Expected, masses: tuple[float, float], before: tuple[float, float],
            after: tuple[float, float], *, lost: float | None = None) -> None:
    """The totals of the momentum and kinetic-energy bars before and after (and the energy
    lost, when the bars show it), each under the scale of its own bars."""
    p = [[momentum(m, x) for m, x in zip(masses, vel, strict=True)] for vel in (before, after)]
    k = [[kinetic_energy(m, x) for m, x in zip(masses, vel, strict=True)]
         for vel in (before, after)]
    sp = max(abs(x) for row in p for x in row)
    sk = max(x for row in k for x in row)
    for row in p:
        exp.add(fmt(math.fsum(row), signed=True, scale=sp), required=True)
    for row in k:
        exp.add(fmt(math.fsum(row), scale=sk), required=True)
    if lost is not None:
        exp.add(fmt(lost, scale=sk), required=True)
