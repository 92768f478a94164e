"""EnergyTransfer: the fraction of kinetic energy a moving ball hands to a ball at rest in an
elastic collision, against the mass ratio (the module's section 10, last example).

The fraction 4 m1 m2/(m1 + m2)^2 = 4 (m1/m2)/(1 + m1/m2)^2 is the core's verified
``energy_transfer`` derivation (shown from its LaTeX); the curve is drawn from the core's
``energy_transfer_fraction`` on a logarithmic axis of m1/m2 from ``ratio_min`` to
``ratio_max``, and a dot (a marker the frame track records) moves along it. Two ratios are
marked, a light ball on a heavy one and a heavy ball on a light one (the light-on-heavy and
heavy-on-light lessons' ratios by default); the voice says that only the ratio matters, so the
replays keep ball 2's mass. Over the plot the collision replays for the light-on-heavy ratio,
equal masses and the heavy-on-light ratio (each a ``collision_core.simulate`` run), its readouts
where the formulas were. The largest fraction, 1, is at equal masses; two ratios the same factor
apart from 1 hand over the same fraction.

Render: ``manim -ql scenes/energy_transfer.py EnergyTransfer``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from manim import (
    DOWN,
    LEFT,
    RIGHT,
    UP,
    Animation,
    Create,
    FadeIn,
    FadeOut,
    Line,
    Text,
    VGroup,
)

from collision_core import energy_transfer_fraction
from collision_core.derivations import derivation
from scenes.kit import theme
from scenes.kit.derive import step_row
from scenes.kit.markers import MARKER_RADIUS, MarkerScene
from scenes.kit.numbers import fmt, percent, quantity, stated
from scenes.kit.params import ExpectedRun, LessonParams, param
from scenes.kit.plot import AXIS_STROKE, TICK, PlotAxes, curve
from scenes.kit.two_ball import Collision, TwoBallScene, plan_collision, slowed_text

__all__ = ["EnergyTransfer", "EnergyTransferParams", "fraction_of_ratio"]


@dataclass(frozen=True)
class EnergyTransferParams(LessonParams):
    """Ball 1 of mass ratio × m2 hits ball 2 (m2, at rest) elastically, for several ratios."""

    m2: float = param("kg", "mass of the ball at rest")
    u1: float = param("m/s", "velocity of the moving ball")
    light_ratio: float = param("", "m1/m2 of the light-on-heavy lesson (marked on the curve)")
    heavy_ratio: float = param("", "m1/m2 of the heavy-on-light lesson (marked on the curve)")
    ratio_min: float = param("", "smallest m1/m2 on the axis")
    ratio_max: float = param("", "largest m1/m2 on the axis")

    def __post_init__(self) -> None:
        self.require_positive("m2")
        self.require_meeting("u1")
        for name in ("light_ratio", "heavy_ratio", "ratio_min", "ratio_max"):
            self.require_positive(name)
        if not self.ratio_max >= 100 * self.ratio_min:
            raise self.fail("ratio_max", f"at least 100 times ratio_min = {self.ratio_min!r} "
                                         "(the axis spans two decades or more)")
        if not self.ratio_min <= self.light_ratio < 1:
            raise self.fail("light_ratio", f"in [ratio_min, 1) = [{self.ratio_min!r}, 1) "
                                           "(a light ball on a heavy one, on the axis)")
        if not 1 < self.heavy_ratio <= self.ratio_max:
            raise self.fail("heavy_ratio", f"in (1, ratio_max] = (1, {self.ratio_max!r}] "
                                           "(a heavy ball on a light one, on the axis)")

    @property
    def ratios(self) -> tuple[float, float, float]:
        """The ratios the collision replays for: light on heavy, equal, heavy on light."""
        return (self.light_ratio, 1.0, self.heavy_ratio)

    def claims(self) -> dict[str, bool]:
        """Which of the three pairs hands over the largest share of the kinetic energy."""
        from collision_core import energy_transfer_fraction
        shares = [float(energy_transfer_fraction(r, 1.0)) for r in self.ratios]
        best = max(shares)
        return {key: share == best for key, share in
                zip(("light-on-heavy", "equal-masses", "heavy-on-light"), shares, strict=True)}

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun(f"the collision at m1/m2 = {r}", (r * self.m2, self.m2),
                            (self.u1, 0.0)) for r in self.ratios]


def fraction_of_ratio(ratio: float) -> float:
    """The core's fraction of kinetic energy handed over, as a function of m1/m2 alone."""
    return float(energy_transfer_fraction(ratio, 1.0))


#: The collision above the plot, and the plot (scene units).
RAIL_Y = 2.05
STAGE_REGION = (theme.FRAME_LEFT, 1.3, theme.FRAME_RIGHT, 3.0)
BIG_BALL = 0.5
#: The plot, in the left of the frame: its y axis's numbers and name left of it, its x axis's
#: name above the bottom sixth (the player's band), its top under the row of the marks' names.
PLOT_LEFT = -4.6
PLOT_BOTTOM = -1.25
PLOT_WIDTH = 4.6
PLOT_HEIGHT = 2.0
PLOT_RIGHT = PLOT_LEFT + PLOT_WIDTH
PLOT_TOP = PLOT_BOTTOM + PLOT_HEIGHT
#: The plot's region of the frame: the axes and a margin for the dot.
PLOT_REGION = (PLOT_LEFT - 0.3, PLOT_BOTTOM - 0.3, PLOT_RIGHT + 0.3, PLOT_TOP + 0.3)
CURVE_POINTS = 241
#: The smallest room between two numbers of the x axis (scene units): fewer powers of ten
#: are written when the axis spans more of them than its width holds.
TICK_ROOM = 0.3
#: The y axis's name: left of the frame, above its numbers.
Y_LABEL_GAP = 0.25
#: The formulas and the readouts, right of the plot.
FORMULA_LEFT = PLOT_RIGHT + 0.8
FORMULA_WIDTH = theme.FRAME_RIGHT - FORMULA_LEFT
COLUMN_TOP = 1.3
FORMULA_GAP = 0.3
#: The marks' names: a row over the plot (while no collision plays there), each over its
#: tick, inside the plot's width and clear of the other.
MARK_SIZE = theme.SMALL
MARK_GAP = 0.08
MARK_ROW_BOTTOM = PLOT_TOP + 0.15
MARK_ROOM = 0.3
#: The takeaway: under the title, its lines over the plot's top, centred right of the y axis's
#: name.
TAKEAWAY_TOP = 2.9
TAKEAWAY_X = 1.3
#: Video seconds for the dot's sweep along the whole curve, and for a move to a ratio.
SWEEP_S = 4.0
MOVE_S = 1.5
KEY = "fraction"


class EnergyTransfer(MarkerScene, TwoBallScene):
    """The fraction against m1/m2 on a logarithmic axis, with replays at the light-on-heavy
    ratio, equal masses and the heavy-on-light ratio (lessons.toml)."""

    Params = EnergyTransferParams

    def prepare(self) -> None:
        p = self.params
        self.lo, self.hi = p.ratio_min, p.ratio_max
        self.plot = PlotAxes(self.lo, self.hi, 0.0, 1.0, PLOT_LEFT, PLOT_BOTTOM, PLOT_WIDTH,
                             PLOT_HEIGHT, x_log=True)
        xs = np.geomspace(self.lo, self.hi, CURVE_POINTS)
        # The curve is the core's function, evaluated on the whole axis at once.
        self.curve_y = np.asarray(energy_transfer_fraction(xs, np.ones_like(xs)), dtype=float)
        self.curve_x = xs
        self.replays: list[Collision] = []
        for n, r in enumerate(p.ratios):
            m1 = r * p.m2
            radii = theme.ball_radii(m1, p.m2, big=BIG_BALL)
            self.replays.append(plan_collision(
                f"ratio {n + 1}", m1, p.m2, p.u1, 0.0, radii=(radii[0], radii[1]),
                rail_y=RAIL_Y, region=STAGE_REGION, arrows=False))
        self.derivation = derivation("energy_transfer")

    # -- pieces --------------------------------------------------------------------------------

    def _decades(self) -> list[float]:
        """Every power of ten on the axis."""
        k0, k1 = math.ceil(math.log10(self.lo) - 1e-9), math.floor(math.log10(self.hi) + 1e-9)
        return [10.0 ** k for k in range(k0, k1 + 1)]

    def _ticks(self) -> list[float]:
        """The powers of ten written on the axis: the first and the last, 1, and every one in
        between if their numbers fit the axis's width, else every second, every third, ... (the
        first step that fits; at least the first, 1 and the last)."""
        k0, k1 = math.ceil(math.log10(self.lo) - 1e-9), math.floor(math.log10(self.hi) + 1e-9)
        for step in range(1, k1 - k0 + 1):
            ticks = [10.0 ** k for k in range(k0, k1 + 1) if k % step == 0 or k in (k0, k1)]
            if self._fit(ticks):
                return ticks
        return [10.0 ** k0, 1.0, 10.0 ** k1]

    def _fit(self, ticks: list[float]) -> bool:
        """Whether the numbers of ``ticks`` stand apart on the axis."""
        xs = [self.plot.point(t, 0.0)[0] for t in ticks]
        widths = [theme.text(fmt(t), theme.SMALL).width for t in ticks]
        return all(b - a >= (wa + wb) / 2 + TICK_ROOM for a, b, wa, wb in
                   zip(xs, xs[1:], widths, widths[1:], strict=False))

    def _formula(self) -> VGroup:
        rows = VGroup(*[step_row([self.derivation.step(k)], width=FORMULA_WIDTH,
                                 size=theme.MATH_SMALLEST) for k in ("fraction of masses",
                                                                     "fraction of ratio")])
        rows.arrange(DOWN, aligned_edge=LEFT, buff=FORMULA_GAP)
        rows.move_to((FORMULA_LEFT, COLUMN_TOP, 0.0), aligned_edge=UP + LEFT)
        return rows

    def _marks(self, ratios: tuple[float, float]) -> tuple[list[Line], list[VGroup]]:
        """The two ratios marked on the curve: a tick up from each point to the row of names
        over the plot, and each name over its tick, inside the plot's width; the lighter
        ratio's name leans left, the heavier's right, so that the two stay apart."""
        ticks: list[Line] = []
        names: list[VGroup] = []
        for ratio, words, lean in zip(ratios, (("light on", "heavy"), ("heavy", "on light")),
                                      (RIGHT, LEFT), strict=True):
            point = self.plot.point(ratio, fraction_of_ratio(ratio))
            name = theme.lines(words, MARK_SIZE, theme.MUTED)
            name.move_to((point[0], MARK_ROW_BOTTOM, 0.0), aligned_edge=DOWN + lean)
            if name.get_left()[0] < PLOT_LEFT:
                name.shift((PLOT_LEFT - name.get_left()[0], 0.0, 0.0))
            if name.get_right()[0] > PLOT_RIGHT:
                name.shift((PLOT_RIGHT - name.get_right()[0], 0.0, 0.0))
            # Clear of the dot when it sits there.
            start = MARKER_RADIUS + MARK_GAP
            ticks.append(Line(point + np.array([0.0, start, 0.0]),
                              (point[0], MARK_ROW_BOTTOM - MARK_GAP, 0.0), color=theme.MUTED,
                              stroke_width=3))
            names.append(name)
        if names[1].get_left()[0] - names[0].get_right()[0] < MARK_ROOM:
            raise ValueError(f"the marks at m1/m2 = {ratios[0]!r} and {ratios[1]!r} are too "
                             "close for their names: set light_ratio and heavy_ratio further "
                             "apart, or ratio_min and ratio_max closer")
        return ticks, names

    def _readout(self, c: Collision, ratio: float) -> VGroup:
        f = fraction_of_ratio(ratio)
        lines = theme.lines([stated("m₁", c.masses[0], "kg"), stated("m₂", c.masses[1], "kg"),
                             f"u₁ = {quantity(self.params.u1, 'm/s', signed=True, as_given=True)}"
                             ",  u₂ = 0",
                             stated("m₁/m₂", ratio), stated("K₂′/K₁", f)], theme.SMALL,
                            width=FORMULA_WIDTH)
        for line in lines:
            line.align_to(lines, LEFT)
        lines.move_to((FORMULA_LEFT, COLUMN_TOP, 0.0), aligned_edge=UP + LEFT)
        return lines

    def _replay(self, n: int, c: Collision, ratio: float, slowed: Text | None, caption: str,
                after: str) -> Text:
        """Move the dot to ``ratio`` and play the collision there; returns the new pace
        label."""
        new_slowed = theme.slowed_label(slowed_text(c.slowdown))
        self.move_marker(KEY, ratio, MOVE_S, subcaption=caption)
        readout = self._readout(c, ratio)
        balls = self.balls_for(c)
        rail = theme.rail(RAIL_Y)
        fades: list[Animation] = [FadeIn(rail), *[FadeIn(b) for b in balls], FadeIn(readout)]
        if slowed is None or new_slowed.original_text != slowed.original_text:
            if slowed is not None:
                # The old pace goes before the new one comes, in the same corner.
                self.play(FadeOut(slowed), run_time=0.4)
            fades.append(FadeIn(new_slowed))
            slowed = new_slowed
        self.play(*fades, run_time=0.8)
        self.finish_caption()
        self.advance(c.key, c.t_end, subcaption=after)
        self.finish_caption()
        if n == 1:
            self.mark_poster()
        self.play(*[FadeOut(m) for m in (rail, *balls, readout)], run_time=0.6)
        return slowed

    # -- the lesson ----------------------------------------------------------------------------

    def construct(self) -> None:
        p = self.params
        light, equal, heavy = p.ratios
        title = self.title_card()
        self.play(FadeIn(title), run_time=0.8)
        # Asked on the empty stage, before the curve shows the answer.
        self.ask(top=STAGE_REGION[3])
        axes = self.plot.axes(x_ticks=self._ticks(), y_ticks=[0.0, 0.5, 1.0],
                              x_label="m₁/m₂ (logarithmic)", y_label="K₂′/K₁")
        # The y axis's name beside its top number: over the plot is the marks' row.
        axes[-1].next_to(axes[-3], LEFT, buff=Y_LABEL_GAP)
        # The powers of ten left without a number keep their tick.
        labelled = self._ticks()
        for x in self._decades():
            if x not in labelled:
                px = self.plot.point(x, 0.0)[0]
                axes.add(Line((px, PLOT_BOTTOM, 0.0), (px, PLOT_BOTTOM - TICK, 0.0),
                              color=theme.MUTED, stroke_width=AXIS_STROKE))
        formula = self._formula()
        self.narrate(FadeIn(axes), FadeIn(formula),
                     caption="Ball 1 hits ball 2, which is at rest, elastically. Ball 2 gets "
                             "this fraction of ball 1's kinetic energy.")
        line = curve(self.plot, self.curve_x, self.curve_y)
        dot = self.add_marker(KEY, self.plot, fraction_of_ratio, "energy_transfer_fraction",
                              self.lo, PLOT_REGION)
        self.play(FadeIn(dot), run_time=0.5)
        self.move_marker(KEY, self.hi, SWEEP_S, also=[Create(line)],
                         subcaption=f"It depends only on m₁/m₂: here from {fmt(self.lo)} to "
                                    f"{fmt(self.hi)}, on a logarithmic axis.")
        self.finish_caption()
        self.reveal(f"The curve is highest at m₁/m₂ = 1: equal masses hand over "
                    f"{percent(fraction_of_ratio(1.0))} of it.")
        ticks, names = self._marks((light, heavy))
        self.narrate(*[FadeIn(m) for m in (*ticks, *names)],
                     caption=f"Two ratios are marked: a light ball on a heavy one, m₁/m₂ = "
                             f"{fmt(light)}, and a heavy ball on a light one, m₁/m₂ = "
                             f"{fmt(heavy)}. Only the ratio matters, so here ball 2 is always "
                             f"{quantity(p.m2, 'kg', as_given=True)}.")

        # The collisions play over the plot and their readouts take the formulas' place: the
        # marks keep their ticks.
        self.play(*[FadeOut(m) for m in (*names, formula)], run_time=0.6)
        f_light, f_equal, f_heavy = (fraction_of_ratio(r) for r in p.ratios)
        slowed = self._replay(
            0, self.replays[0], light, None,
            f"A light ball on a heavy one: ball 2 gets only {percent(f_light)} of the energy.",
            "The light ball bounces back and keeps most of it.")
        slowed = self._replay(
            1, self.replays[1], equal, slowed,
            f"Equal masses: ball 2 gets all of it, {percent(f_equal)}, the highest point of the "
            "curve.",
            "Ball 1 stops; ball 2 leaves with its velocity.")
        slowed = self._replay(
            2, self.replays[2], heavy, slowed,
            f"A heavy ball on a light one: again only {percent(f_heavy)}.",
            "The light ball moves off faster, but it is light, so it carries only part of the "
            "energy.")
        self.play(FadeOut(slowed), run_time=0.4)
        # Where the collisions played, right of the y axis's name.
        takeaway = theme.lines(["Energy handed to a ball at rest:", "equal masses: all of it;",
                                "unequal masses: less, either way."])
        takeaway.move_to((TAKEAWAY_X, TAKEAWAY_TOP, 0.0), aligned_edge=UP)
        self.narrate(FadeIn(takeaway),
                     caption="Only equal masses hand over all the kinetic energy. The more "
                             "unequal, the less, whichever ball is heavier.", hold=1.0)
