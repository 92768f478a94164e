"""BallStackDrop: a light ball resting on a heavy one, dropped together (the "interesting
activity" of the module's section 9), perfectly elastic beside realistic.

Each column is one ``collision_core.simulate`` run with gravity and the floor (nothing is
hand-made): the floor, the heavy ball, the light ball on it, dropped from h. Contacts at one
instant are resolved as the core resolves them, lowest pair first. The light ball's rise above
where it was at the bounce is the core's verified ``ball_stack`` derivation with the numbers put
in: ((3M - m)/(M + m))^2 h for e = 1 (tending to 9 h, not the module's "about 3 m"), and
((e (2 + e) M - m)/(M + m))^2 h for real balls, whose e of about 0.7-0.75 gives the module's
"about 3 m". The balls are drawn larger than life so that they can be seen; the rise does not
depend on their size.

Render: ``manim -ql scenes/ball_stack_drop.py BallStackDrop``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from manim import DOWN, LEFT, RIGHT, UP, DashedLine, FadeIn, FadeOut, Line, VGroup

from collision_core import Body, simulate
from collision_core.derivations import derivation, substitute
from collision_core.derivations import symbols as sym
from scenes.kit import theme
from scenes.kit.derive import as_given, step_row
from scenes.kit.motion import DrawnBody, LessonScene
from scenes.kit.numbers import SIG_FIGS, fmt, marked, quantity
from scenes.kit.params import ExpectedRun, LessonParams, param
from scenes.kit.two_ball import choose_slowdown, slowed_text

__all__ = ["BallStackDrop", "BallStackDropParams"]


@dataclass(frozen=True)
class BallStackDropParams(LessonParams):
    """A light ball (m) on a heavy one (M), dropped together from h; e for the realistic
    column, and the top of the range of real balls."""

    M: float = param("kg", "mass of the heavy ball, below (a basketball)")
    m: float = param("kg", "mass of the light ball, on top (a tennis ball)")
    h: float = param("m", "height the heavy ball's bottom is dropped from")
    g: float = param("m/s²", "gravitational acceleration")
    e: float = param("", "coefficient of restitution of the realistic column")
    e_high: float = param("", "the top of the range of e of real balls (named, not drawn)")

    def __post_init__(self) -> None:
        for name in ("M", "m", "h", "g"):
            self.require_positive(name)
        if not self.m < self.M:
            raise self.fail("m", f"less than M = {self.M!r} kg (a light ball on a heavy one)")
        self.require_restitution("e")
        self.require_restitution("e_high")
        if not self.e < 1:
            raise self.fail("e", "less than 1 (the realistic column; the ideal one is e = 1)")
        if not self.e <= self.e_high <= 1:
            raise self.fail("e_high", f"in [e, 1] = [{self.e!r}, 1] (the top of the range)")

    def claims(self) -> dict[str, bool]:
        """How high the real tennis ball rises above the bounce, against the drop: the stack
        lands at u0 = √(2gh), the basketball leaves the floor at e u0 and meets the tennis ball
        still coming down at u0."""
        from collision_core import collide, landing_speed
        u0 = landing_speed(self.h, self.g)
        _, up = collide(self.M, self.m, self.e * u0, -u0, self.e)
        rise = up * up / (2 * self.g)
        same = abs(rise - self.h) <= 1e-9 * self.h
        return {"higher": rise > self.h and not same, "as-high": same,
                "lower": rise < self.h and not same}

    def expected_runs(self) -> list[ExpectedRun]:
        # drop_height: the heavy ball's bottom starts h above the floor (verify checks it).
        return [ExpectedRun(f"the stack with e = {e}", (math.inf, self.M, self.m),
                            (0.0, 0.0, 0.0), e=e, gravity=self.g, drop_height=self.h)
                for e in (1.0, self.e)]


#: The columns: the shared height axis on the left, the ideal column, the realistic one, the
#: formulas on the right.
FLOOR_Y = -2.35
AXIS_X = -5.9
COLUMN_X = (-4.6, -1.6)
COLUMN_HALF = 1.4
COLUMN_TOP = 2.8
#: Each column's name, at its top, over the highest the light ball goes.
HEADER_Y = 2.5
HEAVY_RADIUS = 0.4
#: Where the ideal light ball's centre may reach at most (scene y): the scale follows.
APEX_ROOM = 2.0
PANEL_LEFT = 0.35
PANEL_WIDTH = theme.FRAME_RIGHT - PANEL_LEFT - 0.1
PANEL_TOP = theme.STAGE_TOP - 0.6
ROW_GAP = 0.35
MATH_SIZE = 44
#: Physical seconds shown: a little after the realistic ball's top, then after the ideal one's.
PAUSES = (1.25, 1.75)
MARK_WIDTH = 1.1


class BallStackDrop(LessonScene):
    """A tennis ball on a basketball, dropped together (lessons.toml)."""

    Params = BallStackDropParams

    def prepare(self) -> None:
        p = self.params
        self.es = (1.0, p.e)
        d = self.derivation = derivation("ball_stack")
        heavy_r, light_r = theme.ball_radii(p.M, p.m, big=HEAVY_RADIUS)
        given = {sym.M: as_given(p.M), sym.m: as_given(p.m), sym.h: as_given(p.h)}
        self.ideal_step = substitute(d.step("H elastic"), given, digits=SIG_FIGS,
                                     key="H elastic with numbers")
        self.real_steps = [substitute(d.step("H"), {**given, sym.e: as_given(e)},
                                      digits=SIG_FIGS, key=f"H with numbers {n}")
                           for n, e in enumerate((p.e, p.e_high))]
        rise = float(self.ideal_step.value)
        # The scale: the ideal ball's top fits under the header (the rise does not depend on
        # the balls' drawn size, so the physics may take the drawn size).
        top = APEX_ROOM - FLOOR_Y - 2 * heavy_r - light_r
        self.scale = top / (rise + p.h)
        R, r = heavy_r / self.scale, light_r / self.scale
        self.runs = []
        self.bodies: list[list[DrawnBody]] = []
        for column, e in zip(COLUMN_X, self.es, strict=True):
            bodies = [Body(math.inf, 0.0, 0.0, radius=0.0, name="floor"),
                      Body(p.M, p.h + R, 0.0, radius=R, name="heavy ball"),
                      Body(p.m, p.h + 2 * R + r, 0.0, radius=r, name="light ball")]
            self.runs.append(simulate(bodies, restitution=e, gravity=p.g, t_end=PAUSES[-1]))
            self.bodies.append([
                DrawnBody(name=name, mass=mass, radius=radius, colour=colour, index=index,
                          origin=(column, FLOOR_Y, 0.0), axis=(0.0, 1.0, 0.0), scale=self.scale)
                for name, mass, radius, colour, index in (
                    ("heavy ball", p.M, R, theme.BALL_COLOURS[0], 1),
                    ("light ball", p.m, r, theme.BALL_COLOURS[1], 2))])
        # The fastest ball sets the pace: the ideal light ball leaving the stack.
        fastest = max(abs(float(ev.v_j)) for run in self.runs for ev in run.events)
        self.slowdown = choose_slowdown(fastest, scale=self.scale)
        # Where the light ball is at the bounce (the second contact, at the same instant).
        self.bounce_x = [float(run.positions(np.array([run.events[1].time]))[0][2])
                         for run in self.runs]
        # And at the top of its flight, when its speed up from the bounce has gone.
        self.top_x = [float(run.positions(np.array([run.events[1].time + run.events[1].v_j
                                                    / p.g]))[0][2]) for run in self.runs]

    # -- pieces --------------------------------------------------------------------------------

    def _axis(self) -> VGroup:
        top_m = (COLUMN_TOP - FLOOR_Y) / self.scale
        axis = Line((AXIS_X, FLOOR_Y, 0.0), (AXIS_X, COLUMN_TOP, 0.0), color=theme.MUTED,
                    stroke_width=3)
        group = VGroup(axis)
        step = 2.0 if top_m > 6 else 1.0
        k = 0
        while k * step <= top_m:
            y = FLOOR_Y + self.scale * k * step
            tick = Line((AXIS_X - 0.1, y, 0.0), (AXIS_X, y, 0.0), color=theme.MUTED,
                        stroke_width=3)
            label = theme.text(fmt(k * step), theme.SMALL, theme.MUTED)
            label.next_to(tick, LEFT, buff=0.08)
            group.add(tick, label)
            k += 1
        unit = theme.text("m", theme.SMALL, theme.MUTED)
        unit.next_to(axis, UP, buff=0.1)
        return VGroup(group, unit)

    def _rise_mark(self, n: int, rise: float) -> VGroup:
        """Dashed lines where the light ball's bottom is at the bounce and at the top of its
        flight (both from the run), with the rise (the derivation's, the same under the number
        rule) written beside them."""
        light = self.bodies[n][1]
        bottom = self.bounce_x[n] - light.radius  # the light ball's bottom at the bounce
        y0 = float(light.to_scene(bottom)[1])
        y1 = float(light.to_scene(self.top_x[n] - light.radius)[1])
        x = COLUMN_X[n] + light.radius_scene + 0.15
        top = DashedLine((COLUMN_X[n] - MARK_WIDTH / 2, y1, 0.0),
                         (COLUMN_X[n] + MARK_WIDTH / 2, y1, 0.0), color=theme.MUTED,
                         stroke_width=2, dash_length=0.08)
        base = DashedLine((COLUMN_X[n] - MARK_WIDTH / 2, y0, 0.0),
                          (COLUMN_X[n] + MARK_WIDTH / 2, y0, 0.0), color=theme.MUTED,
                          stroke_width=2, dash_length=0.08)
        span = Line((x + 0.45, y0, 0.0), (x + 0.45, y1, 0.0), color=theme.HIGHLIGHT,
                    stroke_width=3)
        label = theme.text(marked(rise, "m"), theme.SMALL, theme.HIGHLIGHT)
        label.next_to(span, RIGHT, buff=0.08)
        return VGroup(top, base, span, label)

    def _drop_mark(self) -> VGroup:
        y0, y1 = FLOOR_Y, FLOOR_Y + self.scale * self.params.h
        x = AXIS_X + 0.35
        span = Line((x, y0, 0.0), (x, y1, 0.0), color=theme.TEXT, stroke_width=3)
        label = theme.text(f"h = {quantity(self.params.h, 'm', as_given=True)}", theme.SMALL)
        label.next_to(span, RIGHT, buff=0.08)
        return VGroup(span, label)

    # -- the lesson ----------------------------------------------------------------------------

    def construct(self) -> None:
        p = self.params
        title = self.title_card()
        self.play(FadeIn(title), run_time=0.8)
        # The balls are drawn (and simulated) larger than life so that they can be seen; the
        # rise does not depend on their size, and the screen says so.
        g = quantity(p.g, "acceleration", as_given=True)
        given = theme.slowed_label(f"g = {g}    balls drawn larger than life    "
                                   f"{slowed_text(self.slowdown)}")
        floor = theme.floor(FLOOR_Y, AXIS_X, COLUMN_X[1] + COLUMN_HALF)
        drawn = []
        for n, run in enumerate(self.runs):
            balls = [theme.ball(b.radius_scene, b.colour) for b in self.bodies[n]]
            region = (COLUMN_X[n] - COLUMN_HALF, FLOOR_Y - 0.3, COLUMN_X[n] + COLUMN_HALF,
                      theme.TITLE_BOTTOM)
            self.add_run(f"e = {self.es[n]}", run, self.bodies[n], balls,
                         slowdown=self.slowdown, region=region)
            drawn += balls
        headers = [theme.text(words, theme.SMALL, theme.HIGHLIGHT) for words in
                   ("ideal: e = 1", f"real: e = {fmt(self.es[1])}")]
        for header, x in zip(headers, COLUMN_X, strict=True):
            header.move_to((x, HEADER_Y, 0.0))
        masses = theme.lines([f"basketball: M = {quantity(p.M, 'kg', as_given=True)}",
                              f"tennis ball: m = {quantity(p.m, 'kg', as_given=True)}"],
                             theme.BODY, width=PANEL_WIDTH)
        for line in masses:
            line.align_to(masses, LEFT)
        masses.move_to((PANEL_LEFT, PANEL_TOP, 0.0), aligned_edge=UP + LEFT)
        self.play(*[FadeIn(m) for m in (self._axis(), floor, *drawn, *headers, given, masses)],
                  run_time=1.0)
        self.narrate(caption=f"A tennis ball of {quantity(p.m, 'kg', as_given=True)} rests on a "
                             f"basketball of {quantity(p.M, 'kg', as_given=True)}. They are "
                             "dropped together.")
        self.ask(top=masses.get_bottom()[1] - ROW_GAP,
                 x=PANEL_LEFT + PANEL_WIDTH / 2, width=PANEL_WIDTH)
        drop = self._drop_mark()
        self.narrate(FadeIn(drop), run_time=0.6,
                     caption=f"On the left the balls are perfectly elastic; on the right, "
                             f"real balls with e = {fmt(self.es[1])}. Both stacks fall "
                             f"{quantity(p.h, 'm', as_given=True)}.")
        keys = list(self.track_runs)
        self.play(FadeOut(drop), run_time=0.5)
        self.advance_together(keys, PAUSES[0],
                              subcaption="The basketball bounces off the floor and hits the "
                                         "tennis ball on its way down.")
        self.finish_caption()
        ideal, real = float(self.ideal_step.value), float(self.real_steps[0].value)
        real_mark = self._rise_mark(1, real)
        self.narrate(FadeIn(real_mark), run_time=0.6,
                     caption=f"The real tennis ball rises {marked(real, 'm')} above where it "
                             "was at the bounce.")
        self.advance_together(keys, PAUSES[1])
        ideal_mark = self._rise_mark(0, ideal)
        self.narrate(FadeIn(ideal_mark), run_time=0.6,
                     caption=f"The perfectly elastic one rises {marked(ideal, 'm')}.",
                     poster=True)
        self.reveal(f"From a drop of {quantity(p.h, 'm', as_given=True)}, even the real tennis "
                    f"ball rises {marked(real, 'm')} above the bounce.")

        d = self.derivation
        # Two pages on the right: the perfectly elastic balls, then the real ones.
        ideal_rows = VGroup(*[step_row([step], width=PANEL_WIDTH, size=MATH_SIZE)
                              for step in (d.step("H elastic"), self.ideal_step,
                                           d.step("limit"))])
        ideal_rows.arrange(DOWN, aligned_edge=LEFT, buff=ROW_GAP)
        ideal_rows.move_to((PANEL_LEFT, PANEL_TOP, 0.0), aligned_edge=UP + LEFT)
        self.narrate(FadeOut(masses), FadeIn(ideal_rows[0]), FadeIn(ideal_rows[1]),
                     caption="For perfectly elastic balls the rise is ((3M − m)/(M + m))² h.",
                     spoken="For perfectly elastic balls the rise is the square of 3 M minus "
                            "m, over M plus m, times h.")
        self.narrate(FadeIn(ideal_rows[2]),
                     caption="The heavier the ball below, the closer it gets to 9h, never more.")
        high = float(self.real_steps[1].value)
        real_rows = VGroup(step_row([d.step("H")], width=PANEL_WIDTH, size=MATH_SIZE),
                           theme.lines([f"e = {fmt(self.es[1])}: {marked(real, 'm')}",
                                        f"e = {fmt(p.e_high)}: {marked(high, 'm')}"],
                                       theme.BODY, width=PANEL_WIDTH))
        for line in real_rows[1]:
            line.align_to(real_rows[1], LEFT)
        real_rows.arrange(DOWN, aligned_edge=LEFT, buff=ROW_GAP)
        real_rows.move_to((PANEL_LEFT, PANEL_TOP, 0.0), aligned_edge=UP + LEFT)
        self.narrate(FadeOut(ideal_rows), FadeIn(real_rows),
                     caption=f"Real balls have e from about {fmt(self.es[1])} to "
                             f"{fmt(p.e_high)}: a rise of {marked(real, 'm')} to "
                             f"{marked(high, 'm')} above the bounce, about 3 m.", hold=0.5)
        takeaway = theme.lines(["The light ball leaves",
                                "far faster than it fell.",
                                "Ideal balls: up to 9h;",
                                "real ones: about 3 m."], theme.SMALL, width=PANEL_WIDTH)
        takeaway.move_to((PANEL_LEFT + PANEL_WIDTH / 2, PANEL_TOP, 0.0), aligned_edge=UP)
        self.narrate(FadeOut(real_rows), FadeIn(takeaway),
                     caption="A light ball on a heavy one shoots up far higher than it was "
                             "dropped from.", hold=1.0)
