"""ReboundHeightDerivation: a dropped ball bounces lower each time; why h' = e^2 h.

The ball is simulated by ``collision_core.simulate`` (gravity ``g`` from lessons.toml, a fixed
floor of infinite mass, ``e = restitution_from_heights(h, h')``) and drawn against a scaled height
axis; each apex is marked with the core's ``bounce_schedule`` heights ``e^(2n) h``. Then the
core's verified derivation ``rebound_height`` is shown step by step (its LaTeX, never retyped),
ending with the module's numbers put in by ``rebound_height_substitution``.

The ball's mass cancels (the derivation shows it); the simulation uses ``BALL_MASS``.

Render: ``manim -ql scenes/rebound_height_derivation.py ReboundHeightDerivation``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from manim import (
    DOWN,
    LEFT,
    RIGHT,
    UP,
    DashedLine,
    FadeIn,
    FadeOut,
    Line,
    VGroup,
    Write,
)

from collision_core import Body, bounce_schedule, bounce_totals, restitution_from_heights, simulate
from collision_core.derivations import derivation, rebound_height_substitution
from scenes.kit import theme
from scenes.kit.motion import DrawnBody, LessonScene
from scenes.kit.numbers import SIG_FIGS, fmt, marked, quantity, stated
from scenes.kit.params import Apexes, ExpectedRun, LessonParams, param
from scenes.kit.two_ball import slowed_text

__all__ = ["ReboundHeightDerivation", "ReboundHeightDerivationParams"]

#: Most bounces a lesson may mark (their labels must fit beside the axis).
MAX_BOUNCES = 6


@dataclass(frozen=True)
class ReboundHeightDerivationParams(LessonParams):
    """A ball dropped from h onto a floor rebounds to h_rebound; e = sqrt(h_rebound / h)."""

    h: float = param("m", "height the ball is dropped from")
    h_rebound: float = param("m", "height of the first rebound")
    g: float = param("m/s²", "gravitational acceleration")
    bounces: int = param("", "number of bounces shown")

    def __post_init__(self) -> None:
        self.require_positive("h")
        self.require_positive("g")
        h_rebound = self.require_number("h_rebound")
        if not 0 < h_rebound <= self.h:
            raise self.fail("h_rebound", f"in (0, h] = (0, {self.h!r}] m, so that "
                                         "e = √(h_rebound/h) is in (0, 1] (a ball cannot "
                                         "rebound higher than it fell)")
        self.require_count("bounces", 1, MAX_BOUNCES)

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun("the ball dropped on the floor", (math.inf, None), (0.0, 0.0),
                            e=math.sqrt(self.h_rebound / self.h), gravity=self.g,
                            drop_height=self.h)]

    def claims(self) -> dict[str, bool]:
        """How high the second bounce goes, against the first."""
        from collision_core import bounce_schedule, restitution_from_heights
        e = restitution_from_heights(self.h, self.h_rebound)
        first, second = (float(x) for x in bounce_schedule(self.h, e, self.g, 2).apex_heights)
        same = abs(second - first) <= 1e-9 * first
        return {"lower": second < first and not same, "as-high": same,
                "higher": second > first and not same}

    def apexes(self) -> Apexes:
        return Apexes(self.h, self.h_rebound / self.h, self.bounces)

BALL_MASS = 0.057  # kg, a tennis ball; e and h' do not depend on it
SLOWDOWN = 2.0
#: The height axis fills the stage from the floor (just above the captions' band) up to where
#: the ball, dropped from its top, stays under the axis's name; the derivation fills the right,
#: clear of the marks' names.
FLOOR_Y = -2.4
AXIS_X = -5.9
BALL_X = -4.95
#: Drawn radius of the ball (scene units): large enough to see at 480p.
BALL_RADIUS = 0.3
#: Scene height of the drop height h (the top of the axis).
AXIS_HEIGHT = 4.25
#: The axis's name stands this far above the ball at its highest.
UNIT_GAP = 0.08
PANEL_LEFT = 0.75
PANEL_TOP = 2.45
#: The question's left edge, clear of the marks' heights before they are named.
ASK_LEFT = -0.9
#: Kept clear of the frame's right edge.
PANEL_WIDTH = theme.FRAME_RIGHT - PANEL_LEFT - 0.05
ROW_GAP = 0.32
#: At the end: the result's bottom, over the captions' band, and the takeaway's left edge,
#: right of the name of h (the height's mark at the axis's top).
KEPT_BOTTOM = theme.CAPTION_SAFE_Y + 0.1
TAKEAWAY_LEFT = -1.7
MATH_SIZE = theme.MATH
#: Between the centres of two marks' names: their height and the gap a phone needs.
LABEL_GAP = 0.55
#: A mark's name pushed down this close to the floor is left out (its dashed line stays).
LOWEST_LABEL_Y = FLOOR_Y + 0.3
#: Show the bounces until the ball rests if that comes soon after the last marked apex.
REST_SHOWN_WITHIN_T0 = 4.0
_SUPERSCRIPT = str.maketrans("0123456789", "⁰¹²³⁴⁵⁶⁷⁸⁹")
#: The step the module's numbers are put into (rebound_height_substitution's step).
NUMBERS_INTO = "e from heights"
# The derivation as pages of beats; a beat is shown at once with one caption, and is a list of
# rows, each row the core's step keys shown side by side. A page is as much as the right of
# the frame holds at formula size.
PAGES = (
    (
        ((("e",), ("u2", "v2")),
         "Start from e, with up as positive. The floor is at rest before and after the bounce."),
    ),
    (
        ((("fall",), ("u1",)),
         "Energy gives the speeds: down at √(2gh) before the bounce,"),
    ),
    (
        ((("rise",), ("v1",)), "and up at √(2gh′) after it."),
    ),
    (
        ((("substituted",), ("roots",)), "Put them into e. The two minus signs cancel."),
    ),
    (
        ((("e from heights", "h'"),),
         "2g cancels, so e = √(h′/h). Squared: each bounce reaches e² of the height before."),
    ),
)


def nice_step(top: float) -> float:
    """A tick step of 1, 2, 2.5 or 5 times a power of ten giving at most 5 intervals."""
    base = 10 ** math.floor(math.log10(top / 5))
    for k in (1, 2, 2.5, 5, 10):
        if top / (k * base) <= 5:
            return float(k * base)
    return float(10 * base)

class ReboundHeightDerivation(LessonScene):
    """A ball dropped from h rebounding to h′ (lessons.toml): e = √(h′/h)."""

    Params = ReboundHeightDerivationParams

    def prepare(self) -> None:
        p = self.params
        self.n = p.bounces
        self.e = restitution_from_heights(p.h, p.h_rebound)
        self.schedule = bounce_schedule(p.h, self.e, p.g, self.n + 1)
        t_rest, _ = bounce_totals(p.h, self.e, p.g)
        last_apex = float(self.schedule.apex_times[self.n - 1])
        if t_rest <= last_apex + REST_SHOWN_WITHIN_T0 * self.schedule.t0:
            self.t_show = t_rest
        else:
            # Nearly elastic: stop when the ball lands after the last marked bounce.
            self.t_show = float(self.schedule.impact_times[self.n])
        self.scale = AXIS_HEIGHT / p.h
        self.radius = BALL_RADIUS / self.scale
        floor = Body(math.inf, 0.0, 0.0, radius=0.0, name="floor")
        ball = Body(BALL_MASS, p.h + self.radius, 0.0, radius=self.radius, name="ball")
        # e < 1: the run ends by itself when the ball comes to rest (exact at any later time).
        t_end = None if self.e < 1 else self.t_show
        self.run = simulate([floor, ball], restitution=self.e, gravity=p.g, t_end=t_end)
        self.body = DrawnBody(name="ball", mass=BALL_MASS, radius=self.radius,
                              colour=theme.BALL_COLOURS[0], index=1,
                              origin=(BALL_X, FLOOR_Y, 0.0), axis=(0.0, 1.0, 0.0),
                              scale=self.scale)
        self.derivation = derivation("rebound_height")
        self.numbers = rebound_height_substitution(p.h, p.h_rebound, digits=SIG_FIGS,
                                                   height_digits=SIG_FIGS)

    # -- the bounce --------------------------------------------------------------------------

    def _axis(self) -> VGroup:
        h = self.params.h
        top = FLOOR_Y + AXIS_HEIGHT + 0.25
        axis = Line((AXIS_X, FLOOR_Y, 0.0), (AXIS_X, top, 0.0), color=theme.MUTED, stroke_width=3)
        step = nice_step(h)
        ticks = VGroup()
        k = 0
        while k * step <= h * (1 + 1e-9):
            y = FLOOR_Y + self.scale * k * step
            tick = Line((AXIS_X - 0.1, y, 0.0), (AXIS_X, y, 0.0), color=theme.MUTED, stroke_width=3)
            label = theme.text(fmt(k * step), theme.SMALL, theme.MUTED)
            label.next_to(tick, LEFT, buff=0.08)
            ticks.add(tick, label)
            k += 1
        unit = theme.text("height / m", theme.SMALL, theme.MUTED)
        # Over the ball at its highest (it is dropped from the axis's top), at the frame's left.
        highest = FLOOR_Y + AXIS_HEIGHT + 2 * BALL_RADIUS
        unit.move_to((theme.FRAME_LEFT + 0.1, highest + UNIT_GAP, 0.0), aligned_edge=DOWN + LEFT)
        return VGroup(axis, ticks, unit)

    def _apex_marks(self, *, named: bool) -> list[VGroup]:
        """Mark n = 0 (the drop height h) and the apexes, n = 1 .. bounces: with their names
        e^(2n) h once the derivation has shown why (``named``), their heights alone before."""
        heights = [self.params.h, *self.schedule.apex_heights[: self.n]]
        marks = []
        label_y = math.inf
        for n, height in enumerate(heights):
            y = FLOOR_Y + self.scale * float(height)
            power = "" if n == 0 else ("e²" if n == 1 else f"e{str(2 * n).translate(_SUPERSCRIPT)}")
            name = "h" if n == 0 else f"{power}h"
            if n == 1:
                name = f"h′ = {name}"
            shown = stated(name, float(height), "m") if named or n == 0 else \
                ("h′ = " if n == 1 else "") + marked(float(height), "m")
            label_y = min(y, label_y - LABEL_GAP)
            x0 = BALL_X + self.body.radius_scene + 0.15
            line = DashedLine((AXIS_X, y, 0.0), (x0 + 0.3, y, 0.0), color=theme.MUTED,
                              stroke_width=2, dash_length=0.08)
            if label_y < LOWEST_LABEL_Y:
                # No room for its name beside the marks above it: the mark alone (an empty
                # name keeps every mark's parts in the same places).
                marks.append(VGroup(line, VGroup(), VGroup()))
                continue
            label = theme.text(shown, theme.SMALL)
            label.move_to((x0 + 0.45, label_y, 0.0), aligned_edge=LEFT)
            leader = Line((x0 + 0.3, y, 0.0), (x0 + 0.4, label_y, 0.0), color=theme.MUTED,
                          stroke_width=2)
            marks.append(VGroup(line, leader, label))
        return marks

    def _bounce(self) -> None:
        p = self.params
        ball = theme.ball(self.body.radius_scene, self.body.colour)
        self.add_run("bounce", self.run, [self.body], [ball], slowdown=SLOWDOWN)
        floor = theme.floor(FLOOR_Y, AXIS_X, PANEL_LEFT - 1.0)
        given = theme.slowed_label(f"g = {quantity(p.g, 'acceleration', as_given=True)}    "
                                   f"{slowed_text(SLOWDOWN)}")
        marks = self.marks = self._apex_marks(named=False)
        # Marks go behind the ball: a dashed line never covers it.
        self.play(FadeIn(self._axis()), FadeIn(floor), FadeIn(marks[0]), FadeIn(ball),
                  FadeIn(given), run_time=1.0)
        self.narrate(caption=f"A ball dropped from h = {quantity(p.h, 'm', as_given=True)} "
                             f"bounces back up to h′ = {quantity(p.h_rebound, 'm', as_given=True)}"
                             ".")
        # Asked on the right, where the derivation will go, as wide as the marks' heights
        # (named later, and wider then) leave it.
        self.ask(top=PANEL_TOP, x=(ASK_LEFT + theme.FRAME_RIGHT) / 2,
                 width=theme.FRAME_RIGHT - ASK_LEFT - 0.05)
        apex_times = self.schedule.apex_times[: self.n]
        for n, t_apex in enumerate(apex_times, start=1):
            self.advance("bounce", float(t_apex),
                         subcaption="Watch the tops of the bounces: the marks show them."
                         if n == 1 else None)
            self.add(marks[n])
            self.bring_to_back(marks[n])
        self.advance("bounce", self.t_show)
        self.finish_caption()
        ratios = ", ".join(marked(x, "m") for x in self.schedule.apex_heights[: min(self.n, 3)])
        first, second = (float(x) for x in self.schedule.apex_heights[:2])
        self.reveal(f"The second top, {marked(second, 'm')}, is lower than the first, "
                    f"{marked(first, 'm')}.")
        self.narrate(caption=f"The tops: {ratios}. Each is the same fraction of the one before. "
                             "Why?")

    # -- the derivation ----------------------------------------------------------------------

    def _row(self, keys: tuple[str, ...]) -> VGroup:
        parts = [theme.formula(self.derivation.step(k).latex, size=MATH_SIZE)
                 for k in keys]
        row = VGroup(*parts).arrange(RIGHT, buff=0.8)
        theme.fit_width(row, PANEL_WIDTH)
        return row

    def _page(self, rows: list[VGroup]) -> VGroup:
        page = VGroup(*rows).arrange(DOWN, aligned_edge=LEFT, buff=ROW_GAP)
        page.move_to((PANEL_LEFT, PANEL_TOP, 0.0), aligned_edge=UP + LEFT)
        return page

    def _derive(self) -> VGroup:
        """The derivation page by page; returns what stays on screen of the last page (its
        last beat and the numbers)."""
        kept = VGroup()
        for p, page_beats in enumerate(PAGES):
            beats = [[self._row(keys) for keys in rows] for rows, _ in page_beats]
            last = p == len(PAGES) - 1
            page = self._page([row for beat in beats for row in beat])
            for (_, caption), rows in zip(page_beats, beats, strict=True):
                self.narrate(*[Write(row) for row in rows], run_time=1.5, caption=caption)
            if last:
                target = next(row for (rows, _), beat in zip(page_beats, beats, strict=True)
                              for keys, row in zip(rows, beat, strict=True)
                              if NUMBERS_INTO in keys)
                # The numbers go into e = sqrt(h'/h), under it.
                numbers = theme.formula(self.numbers.latex, theme.HIGHLIGHT, MATH_SIZE)
                theme.fit_width(numbers, PANEL_WIDTH)
                numbers.next_to(target, DOWN, buff=ROW_GAP).align_to(target, LEFT)
                self.narrate(FadeIn(numbers),
                             caption=f"With h = {quantity(self.params.h, 'm', as_given=True)} "
                                     "and h′ = "
                                     f"{quantity(self.params.h_rebound, 'm', as_given=True)}: "
                                     f"{stated('e', self.e)}.", poster=True)
                # The result stays; the numbers make room for the marks' names (wider now)
                # and the takeaway.
                kept = VGroup(*beats[-1])
                self.play(FadeOut(numbers), run_time=0.6)
                # Now that the derivation says why, each top is named as a power of e.
                named = self._apex_marks(named=True)
                self.play(*[FadeOut(old[2]) for old in self.marks], run_time=0.5)
                self.narrate(*[FadeIn(new[2]) for new in named],
                             caption="So the tops are h′ = e²h, then e⁴h, e⁶h and so on.")
                for old, new in zip(self.marks, named, strict=True):
                    old.remove(old[2])
                    old.add(new[2])
            else:
                self.play(FadeOut(page), run_time=0.6)
        return kept

    def construct(self) -> None:
        title = self.title_card()
        self.play(FadeIn(title), run_time=0.8)
        self._bounce()
        kept = self._derive()
        # The result moves to the bottom right, under the names of the lower marks' ends; the
        # takeaway takes the wider band over it, between the names of h and of h′.
        self.play(kept.animate.move_to((PANEL_LEFT, KEPT_BOTTOM, 0.0), aligned_edge=DOWN + LEFT),
                  run_time=0.8)
        takeaway = theme.lines(["Each bounce rises to e² of", "the height before: h′ = e²h."],
                               theme.LABEL, width=theme.FRAME_RIGHT - TAKEAWAY_LEFT)
        takeaway.move_to(((TAKEAWAY_LEFT + theme.FRAME_RIGHT) / 2, PANEL_TOP, 0.0), aligned_edge=UP)
        self.narrate(FadeIn(takeaway), caption="So a rebound height tells us e, and e tells us "
                                               "every rebound.", hold=1.0)
