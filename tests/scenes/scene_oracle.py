"""What each scene must show, computed from the core and the parameters alone (not from the
scene), written with the one number rule; and what a built scene did show."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from manim import MathTex, Text

from collision_core import (
    bounce_schedule,
    collide,
    kinetic_energy,
    momentum,
    restitution_from_heights,
)
from scenes.base import LessonScene
from scenes.numbers import fmt, numbers_in
from scenes.params import Lesson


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


def _collision(exp: Expected, m1: float, m2: float, u1: float, u2: float, *,
               table: bool = True) -> tuple[float, float, float]:
    """Velocities, momentum and kinetic-energy readouts of one collision on the track."""
    v1, v2 = collide(m1, m2, u1, u2)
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


def expected(lesson: Lesson, slowdowns: set[float]) -> Expected:
    """What ``lesson``'s video must show; ``slowdowns`` are the paces its track really has."""
    exp = Expected()
    for slowdown in slowdowns:
        exp.add(str(int(slowdown)) if slowdown % 1 == 0 else fmt(slowdown), required=True)
    p = lesson.params
    if lesson.scene == "EqualMassExchange":
        _collision(exp, p.m, p.m, p.u1, p.u2)
        _collision(exp, p.m, p.m, p.second_u1, p.second_u2)
    elif lesson.scene == "LightOnHeavyRebound":
        v1, v2, s = _collision(exp, p.m1, p.m2, p.u1, 0.0)
        exp.add(fmt(p.m2 / p.m1), fmt(v1 / p.u1, signed=True), fmt(v2 / p.u1, signed=True),
                required=True)
        lim1, lim2 = collide(p.m1, math.inf, p.u1, 0.0)
        exp.add(fmt(lim1, signed=True, scale=s), fmt(lim2, signed=True, scale=s), required=True)
        w1, _, _ = _collision(exp, p.m1, math.inf, p.u1, 0.0, table=False)
        exp.add(fmt(w1, signed=True), fmt(w1 / p.u1, signed=True),
                fmt(kinetic_energy(p.m1, p.u1)), fmt(kinetic_energy(p.m1, w1)), required=True)
    elif lesson.scene == "HeavyOnLightTwiceU":
        v1, v2, s = _collision(exp, p.m1, p.m2, p.u1, 0.0)
        exp.add(fmt(p.m1 / p.m2), fmt(v1 / p.u1, signed=True), fmt(v2 / p.u1, signed=True),
                required=True)
        lim1, lim2 = collide(math.inf, p.m2, p.u1, 0.0)
        exp.add(fmt(lim1, signed=True, scale=s), fmt(lim2, signed=True, scale=s), required=True)
    elif lesson.scene == "ReboundHeightDerivation":
        from collision_core.derivations import derivation, rebound_height_substitution
        from scenes.rebound_height_derivation import nice_step

        e = restitution_from_heights(p.h, p.h_rebound)
        apexes = bounce_schedule(p.h, e, p.g, p.bounces).apex_heights
        exp.add(fmt(p.h), fmt(p.g), *(fmt(float(x)) for x in apexes), required=True)
        exp.add(fmt(e))  # in the captions
        step = nice_step(p.h)
        exp.add(*(fmt(k * step) for k in range(int(p.h / step + 1e-9) + 1)))
        exp.tex = {s.latex for s in derivation("rebound_height")}
        exp.tex.add(rebound_height_substitution(p.h, p.h_rebound, digits=3,
                                                height_digits=3).latex)
    else:
        raise AssertionError(f"no oracle for scene {lesson.scene}")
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
    numbers = [n for t in texts for n in numbers_in(t)]
    return Shown(numbers, texts, tex, captions)


def slowdowns(scene: LessonScene) -> set[float]:
    """The real pace of every moving piece of the video (video seconds per physical second)."""
    return {round((s.video_t1 - s.video_t0) / (s.phys_t1 - s.phys_t0), 9)
            for s in scene.track_segments}
