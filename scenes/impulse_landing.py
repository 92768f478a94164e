"""ImpulseLanding: a person jumps down from a height; the same impulse stops him whether his
legs are stiff or his knees bend, with very different forces (the module's section 7 example).

The fall is ``collision_core.simulate`` with gravity g (the module takes 10 m/s^2: the scene
says so) onto a floor with e = 0: he lands at ``landing_speed(h, g)`` and stays. The stop is the
module's model: a constant force over the time of the stop, F = change of momentum / time
(``average_force``), the *net* force. Two force-time graphs with the same scales show it for the
stiff-legged and the bent-knee stop; their shaded areas, the impulse (``impulse``), are equal.
The floor pushes with F plus the weight; the scene says which one the graphs show. Every
formula is a step (or numbers put into a step) of the core's verified ``landing`` derivation.

Render: ``manim -ql scenes/impulse_landing.py ImpulseLanding``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from manim import DOWN, LEFT, RIGHT, UP, FadeIn, FadeOut, Line, Rectangle, VGroup

from collision_core import Body, average_force, impulse, landing_speed, simulate
from collision_core.derivations import derivation, substitute
from collision_core.derivations import symbols as sym
from scenes.kit import theme
from scenes.kit.derive import as_given, step_row
from scenes.kit.motion import DrawnBody, LessonScene
from scenes.kit.numbers import SIG_FIGS, quantity, relation, times
from scenes.kit.params import ExpectedRun, LessonParams, param
from scenes.kit.plot import PlotAxes
from scenes.kit.two_ball import slowed_text

__all__ = ["ImpulseLanding", "ImpulseLandingParams"]


@dataclass(frozen=True)
class ImpulseLandingParams(LessonParams):
    """A person of mass m jumps down through h and is stopped in one of two times."""

    m: float = param("kg", "mass of the person")
    h: float = param("m", "height he jumps down from")
    g: float = param("m/s²", "gravitational acceleration (the module takes 10 m/s²)")
    stiff_stop: float = param("s", "time of the stop with stiff legs")
    bent_stop: float = param("s", "time of the stop with bent knees")

    def __post_init__(self) -> None:
        for name in ("m", "h", "g", "stiff_stop", "bent_stop"):
            self.require_positive(name)
        if not self.stiff_stop < self.bent_stop:
            raise self.fail("stiff_stop", f"less than bent_stop = {self.bent_stop!r} s "
                                          "(bending the knees makes the stop longer)")

    def claims(self) -> dict[str, bool]:
        """Which stop needs the larger net force: the same change of momentum in each."""
        from collision_core import average_force, landing_speed
        v = landing_speed(self.h, self.g)
        stiff, bent = (average_force(self.m, -v, 0.0, dt) for dt in (self.stiff_stop,
                                                                    self.bent_stop))
        same = abs(stiff - bent) <= 1e-9 * max(stiff, bent)
        return {"stiff-legs": stiff > bent and not same, "bent-knees": bent > stiff and not same,
                "the-same": same}

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun("the jump down onto the floor", (math.inf, self.m), (0.0, 0.0),
                            e=0.0, gravity=self.g, drop_height=self.h)]


SLOWDOWN = 4.0
#: The fall: the height axis on the left, the person drawn as a block.
FLOOR_Y = -2.35
AXIS_X = -5.3
PERSON_X = -4.55
#: The drop height's scene height: the person's top, at the start, stays under the title.
AXIS_HEIGHT = 4.0
PERSON_HALF_WIDTH = 0.34
PERSON_HALF_HEIGHT = 0.55
#: The person's mass, written beside him.
LABEL_GAP = 0.15
FALL_REGION = (theme.FRAME_LEFT, FLOOR_Y - 0.3, -3.6, theme.STAGE_TOP)
#: Physical seconds shown after he lands (he stays on the floor).
AFTER_LANDING_S = 0.5
#: The right of the frame, clear of the person's mass label: the derivations, the question.
RIGHT_LEFT = -2.5
RIGHT_WIDTH = theme.FRAME_RIGHT - RIGHT_LEFT
RIGHT_TOP = theme.SLOWED_Y - 0.35
ROW_GAP = 0.35
#: The fall's derivation starts clear of the person's mass label.
PAGE_INDENT = 0.6
#: The two graphs, side by side: their time axes' names above the bottom sixth (the player's
#: band), their force axes' names clear of each other and of the frame's right edge, their
#: titles under the pace label. The first graph's numbers stand over the landed person.
GRAPH_WIDTH = 3.2
GRAPH_HEIGHT = 2.5
GRAPH_BOTTOM = -1.33
GRAPH_LEFTS = (-2.15, -2.15 + GRAPH_WIDTH + 1.85)
#: A graph's title, over its axes, this far above their top; the second kept off the frame's
#: edge, the first kept clear of the second.
TITLE_DY = 1.03
TITLE_EDGE_GAP = 0.05
TITLES_GAP = 0.3
LEVEL_GAP = 0.08
#: The net forces, then the floor's pushes, each a page of its own once the graphs have gone;
#: the floor's pushes take the width right of the height axis, above the landed person.
FLOOR_PAGE_LEFT = -5.0
FLOOR_PAGE_WIDTH = theme.FRAME_RIGHT - FLOOR_PAGE_LEFT
#: The two stops' names (over their graphs and their steps); under a name, its step.
STOP_NAMES = ("stiff legs", "bent knees")
NAME_GAP = 0.1
#: The takeaway's place at the end.
TAKEAWAY_Y = 0.6
#: The time axis runs a little past the longer stop; the force axis well past the
#: larger force, with room above the larger force for its value.
AXIS_ROOM = 1.7
SHADE_OPACITY = 0.45
TICK_STEPS = 2


def numeric(d: Any, key: str, inputs: dict[Any, Any], name: str) -> Any:
    """Step ``key`` of ``d`` with numbers put in (a checked numeric step)."""
    return substitute(d.step(key), inputs, digits=SIG_FIGS, key=name)


class ImpulseLanding(LessonScene):
    """A person lands from a jump and is stopped in one of two times (lessons.toml)."""

    Params = ImpulseLandingParams

    def prepare(self) -> None:
        p = self.params
        self.stops = (p.stiff_stop, p.bent_stop)
        self.v = landing_speed(p.h, p.g)
        # Momentum goes from m v (down) to 0: the impulse up, and the net force over each stop.
        self.J = impulse(p.m, -self.v, 0.0)
        self.forces = tuple(average_force(p.m, -self.v, 0.0, dt) for dt in self.stops)
        self.scale = AXIS_HEIGHT / p.h
        radius = PERSON_HALF_HEIGHT / self.scale
        floor = Body(math.inf, 0.0, 0.0, radius=0.0, name="floor")
        person = Body(p.m, p.h + radius, 0.0, radius=radius, name="person")
        self.run = simulate([floor, person], restitution=0.0, gravity=p.g)
        self.t_land = float(self.run.events[0].time)
        self.body = DrawnBody(name="person", mass=p.m, radius=radius,
                              colour=theme.BALL_COLOURS[0], index=1,
                              origin=(PERSON_X, FLOOR_Y, 0.0), axis=(0.0, 1.0, 0.0),
                              scale=self.scale, shape="block",
                              across=PERSON_HALF_WIDTH / self.scale)
        d = self.derivation = derivation("landing")
        given = {sym.g: as_given(p.g), sym.h: as_given(p.h)}
        self.v_step = numeric(d, "v", given, "v with numbers")
        self.J_step = numeric(d, "impulse", {sym.m: as_given(p.m), sym.v: self.v},
                              "impulse with numbers")
        self.W_step = numeric(d, "weight", {sym.m: as_given(p.m), sym.g: as_given(p.g)},
                              "weight with numbers")
        self.F_steps = [numeric(d, "force", {sym.J: self.J, sym.dt: as_given(dt)},
                                f"force with numbers {n}") for n, dt in enumerate(self.stops)]
        self.ratio_steps = [numeric(d, "in weights", {**given, sym.dt: as_given(dt)},
                                    f"in weights with numbers {n}")
                            for n, dt in enumerate(self.stops)]
        weight = float(self.W_step.value)
        self.floor_steps = [numeric(d, "floor", {sym.F: f, sym.W: weight},
                                    f"floor with numbers {n}") for n, f in enumerate(self.forces)]
        top_t = AXIS_ROOM * max(self.stops)
        top_f = AXIS_ROOM * max(self.forces)
        #: The shaded impulse of each stop, as drawn (its area through the axes is J).
        self.shades: list[Rectangle] = []
        self.graphs = [PlotAxes(0.0, top_t, 0.0, top_f, left, GRAPH_BOTTOM, GRAPH_WIDTH,
                                GRAPH_HEIGHT) for left in GRAPH_LEFTS]

    # -- the fall --------------------------------------------------------------------------------

    def _height_axis(self) -> VGroup:
        axis = Line((AXIS_X, FLOOR_Y, 0.0), (AXIS_X, FLOOR_Y + AXIS_HEIGHT, 0.0),
                    color=theme.MUTED, stroke_width=3)
        group = VGroup(axis)
        for y_m in (0.0, self.params.h):
            y = FLOOR_Y + self.scale * y_m
            tick = Line((AXIS_X - 0.1, y, 0.0), (AXIS_X, y, 0.0), color=theme.MUTED,
                        stroke_width=3)
            label = theme.text(quantity(y_m, "m", as_given=True) if y_m else "0", theme.SMALL,
                               theme.MUTED)
            label.next_to(tick, LEFT, buff=0.08)
            group.add(tick, label)
        return group

    def _fall(self) -> None:
        person = theme.block(PERSON_HALF_WIDTH, 2 * PERSON_HALF_HEIGHT, self.body.colour)
        self.add_run("jump", self.run, [self.body], [person], slowdown=SLOWDOWN,
                     region=FALL_REGION)
        p = self.params
        floor = theme.floor(FLOOR_Y, AXIS_X, FALL_REGION[2] - 0.2)
        mass = theme.text(quantity(p.m, "kg", as_given=True), theme.SMALL)
        offset = np.array([PERSON_HALF_WIDTH + LABEL_GAP + mass.width / 2, 0.0, 0.0])
        mass.move_to(person.get_center() + offset)
        given = theme.slowed_label(f"g = {quantity(p.g, 'acceleration', as_given=True)}    "
                                   f"{slowed_text(SLOWDOWN)}")
        self.play(FadeIn(self._height_axis()), FadeIn(floor), FadeIn(person), FadeIn(mass),
                  FadeIn(given), run_time=1.0)
        self.say(f"A person of mass {quantity(p.m, 'kg', as_given=True)} jumps down from a "
                 f"height of {quantity(p.h, 'm', as_given=True)}. Here we take "
                 f"g = {quantity(p.g, 'acceleration', as_given=True)}.")
        width = RIGHT_WIDTH - PAGE_INDENT
        rows = [step_row([self.derivation.step("fall"), self.derivation.step("v")], width=width),
                step_row([self.v_step], width=width),
                step_row([self.derivation.step("impulse")], width=width),
                step_row([self.J_step], width=width)]
        page = VGroup(*rows).arrange(DOWN, aligned_edge=LEFT, buff=ROW_GAP)
        page.move_to((RIGHT_LEFT + PAGE_INDENT, RIGHT_TOP, 0.0), aligned_edge=UP + LEFT)
        self.play(FadeIn(rows[0]), run_time=0.8)
        self.finish_caption()
        self.advance("jump", self.t_land + AFTER_LANDING_S,
                     followers=[(mass, 0, offset)],
                     subcaption=f"He falls for {quantity(self.t_land, 's')} and lands at "
                                f"{quantity(self.v, 'm/s')}.")
        self.finish_caption()
        self.narrate(FadeIn(rows[1]), caption=f"v = √(2gh) {relation(self.v)} "
                                              f"{quantity(self.v, 'm/s')}.")
        self.narrate(FadeIn(rows[2]), FadeIn(rows[3]),
                     caption=f"To stop him, the net force on him must take away his downward "
                             f"momentum of {quantity(self.J, 'momentum')}. That change of "
                             "momentum is the impulse, and it acts upwards on him.", hold=0.5)
        self.play(FadeOut(page), run_time=0.6)

    # -- the stops -------------------------------------------------------------------------------

    def _graph(self, n: int) -> tuple[VGroup, VGroup]:
        """Axes and title of stop ``n``; its shaded impulse with its force and its area."""
        plot = self.graphs[n]
        dt, force = self.stops[n], self.forces[n]
        t_ticks = [k * max(self.stops) / TICK_STEPS for k in range(TICK_STEPS + 1)]
        f_ticks = [k * max(self.forces) / TICK_STEPS for k in range(TICK_STEPS + 1)]
        axes = plot.axes(x_ticks=t_ticks, y_ticks=f_ticks, x_label="time / s",
                         y_label="net force F / N")
        title = theme.text(STOP_NAMES[n]
                           + f": {quantity(dt, 's', as_given=True)}", theme.BODY)
        # Both titles on one line, whatever their letters' descenders, each over its axes.
        title.move_to((plot.left + plot.width / 2, plot.bottom + plot.height + TITLE_DY, 0.0))
        corner, far = plot.point(0.0, 0.0), plot.point(dt, force)
        shade = Rectangle(width=far[0] - corner[0], height=far[1] - corner[1],
                          fill_color=theme.HIGHLIGHT, fill_opacity=SHADE_OPACITY,
                          stroke_color=theme.HIGHLIGHT, stroke_width=3)
        shade.move_to((corner + far) / 2)
        self.shades.append(shade)
        level = theme.text(quantity(force, "N"), theme.SMALL, theme.HIGHLIGHT)
        area = theme.text(f"{quantity(self.J, 'N·s')}", theme.SMALL)
        if shade.height > shade.width:
            # A tall, narrow stop: the force at its top and the impulse at its middle, both
            # to its right (left of it are the force axis's numbers).
            level.next_to(shade.get_corner(UP + RIGHT), RIGHT, buff=LEVEL_GAP)
            level.align_to(shade, UP)
            area.next_to(shade, RIGHT, buff=LEVEL_GAP)
        else:
            # A long, low one: the force off its top right corner, the impulse above its
            # middle, over the force's height (the two are too wide to stand side by side).
            level.next_to(shade.get_corner(UP + RIGHT), UP + RIGHT, buff=LEVEL_GAP)
            area.next_to(shade, UP, buff=LEVEL_GAP)
            area.shift((level.get_top()[1] + LEVEL_GAP - area.get_bottom()[1]) * UP)
        return VGroup(axes, title), VGroup(shade, level, area)

    def _page(self, steps: list[Any], left: float, width: float) -> VGroup:
        """``steps``, one for each stop, one under another, each under the stop's name, from
        the top of the area given."""
        page = VGroup(*[VGroup(theme.text(name, theme.SMALL, theme.MUTED),
                               step_row([step], width=width)).arrange(DOWN, aligned_edge=LEFT,
                                                                      buff=NAME_GAP)
                        for name, step in zip(STOP_NAMES, steps, strict=True)])
        page.arrange(DOWN, aligned_edge=LEFT, buff=ROW_GAP)
        page.move_to((left + (width - page.width) / 2, RIGHT_TOP, 0.0), aligned_edge=UP + LEFT)
        return page

    def construct(self) -> None:
        title = self.title_card()
        self.play(FadeIn(title), run_time=0.8)
        self._fall()
        # Asked on the right, where the graphs will be.
        self.ask(top=RIGHT_TOP, x=RIGHT_LEFT + RIGHT_WIDTH / 2,
                 width=RIGHT_WIDTH)
        stiff, bent = self._graph(0), self._graph(1)
        first, second = stiff[0][1], bent[0][1]
        if second.get_right()[0] > theme.FRAME_RIGHT - TITLE_EDGE_GAP:
            second.shift((theme.FRAME_RIGHT - TITLE_EDGE_GAP - second.get_right()[0]) * RIGHT)
        if first.get_right()[0] > second.get_left()[0] - TITLES_GAP:
            first.shift((second.get_left()[0] - TITLES_GAP - first.get_right()[0]) * RIGHT)
        f_stiff, f_bent = self.forces
        self.narrate(FadeIn(stiff[0]), FadeIn(bent[0]),
                     caption="Two ways to stop him, each with the same change of momentum. The "
                             "graphs show the net force on him against time.")
        weights = [times(float(step.value), "his weight") for step in self.ratio_steps]
        stops = [quantity(dt, "s", as_given=True) for dt in self.stops]
        self.narrate(FadeIn(stiff[1]),
                     caption=f"Suppose stiff legs stop him in {stops[0]}. Then "
                             f"F {relation(f_stiff)} {quantity(f_stiff, 'N')}, {weights[0]}.")
        self.narrate(FadeIn(bent[1]),
                     caption=f"Suppose bending his knees makes the stop last {stops[1]}. Then "
                             f"F {relation(f_bent)} {quantity(f_bent, 'N')}, {weights[1]}.",
                     poster=True)
        self.reveal("The same change of momentum in a tenth of the time needs ten times the "
                    "force." if math.isclose(self.stops[1] / self.stops[0], 10) else
                    "The same change of momentum in less time needs a larger force.")
        self.narrate(caption=f"The shaded areas are equal: force times time, "
                             f"{quantity(self.J, 'N·s')}, the impulse.")
        self.play(*[FadeOut(m) for m in (*stiff, *bent)], run_time=0.6)
        # The force of each stop from the impulse, one under the other.
        forces = self._page(self.F_steps, RIGHT_LEFT, RIGHT_WIDTH)
        self.narrate(FadeIn(forces),
                     caption="F is the net force, taken as constant during the stop: the "
                             "change of momentum divided by the time.")
        self.play(FadeOut(forces), run_time=0.6)
        floor = self._page(self.floor_steps, FLOOR_PAGE_LEFT, FLOOR_PAGE_WIDTH)
        pushes = [float(step.value) for step in self.floor_steps]
        self.narrate(FadeIn(floor),
                     caption="The floor pushes up with F plus his weight: "
                             f"{quantity(pushes[0], 'N')} and {quantity(pushes[1], 'N')}.")
        self.play(FadeOut(floor), run_time=0.6)
        takeaway = theme.lines(["Bent knees: a longer stop,", "so a smaller force."],
                               width=RIGHT_WIDTH - 0.6)
        takeaway.move_to((RIGHT_LEFT + RIGHT_WIDTH / 2, TAKEAWAY_Y, 0.0))
        self.narrate(FadeIn(takeaway),
                     caption="Bending the knees makes the stop longer, so the force is "
                             "smaller for the same change of momentum.", hold=1.0)
