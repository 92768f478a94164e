"""EnergyTransfer: the fraction of kinetic energy a moving ball hands to a ball at rest in an
elastic collision, against the mass ratio (the module's section 10, last example).

The fraction 4 m1 m2/(m1 + m2)^2 = 4 (m1/m2)/(1 + m1/m2)^2 is the core's verified
``energy_transfer`` derivation (shown from its LaTeX); the curve is drawn from the core's
``energy_transfer_fraction`` on a logarithmic axis of m1/m2 from ``ratio_min`` to
``ratio_max``, and a dot (a marker the frame track records) moves along it. Above the plot the
collision replays for the light-on-heavy ratio, equal masses and the heavy-on-light ratio (each a
``collision_core.simulate`` run); those two lessons are marked on the curve at their ratios.
The largest fraction, 1, is at equal masses; the light-on-heavy and heavy-on-light ratios (the
same factor apart from 1) hand over the same small fraction.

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
    MoveToTarget,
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
from scenes.kit.plot import PlotAxes, curve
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
PLOT_LEFT = -5.4
#: The plot: its x axis's name stays above the bottom sixth (the player's band), its top
#: under the collision's region.
PLOT_BOTTOM = -1.6
PLOT_WIDTH = 5.6
PLOT_HEIGHT = 2.4
#: The plot's region of the frame: the axes and a margin for the dot.
PLOT_REGION = (PLOT_LEFT - 0.3, PLOT_BOTTOM - 0.3, PLOT_LEFT + PLOT_WIDTH + 0.3,
               PLOT_BOTTOM + PLOT_HEIGHT + 0.3)
CURVE_POINTS = 241
#: The formula and the readouts, right of the plot.
FORMULA_LEFT = PLOT_LEFT + PLOT_WIDTH + 0.8
FORMULA_WIDTH = theme.FRAME_RIGHT - FORMULA_LEFT
FORMULA_SIZE = 40
#: The readouts' gap under the formula (the fraction of m1/m2 alone, once the replays
#: start).
READOUT_GAP = 0.35
MARK_SIZE = theme.SMALL
MARK_GAP = 0.08
#: A lesson's mark: a tick up from the curve, long enough that its name (two lines) clears
#: the curve where it rises towards equal masses.
MARK_TICK = 0.55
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

    def _ticks(self) -> list[float]:
        """Every power of ten on the axis."""
        k0, k1 = math.ceil(math.log10(self.lo) - 1e-9), math.floor(math.log10(self.hi) + 1e-9)
        return [10.0 ** k for k in range(k0, k1 + 1)]

    def _formula(self) -> VGroup:
        rows = VGroup(*[step_row([self.derivation.step(k)], width=FORMULA_WIDTH,
                                 size=FORMULA_SIZE) for k in ("fraction of masses",
                                                              "fraction of ratio")])
        rows.arrange(DOWN, aligned_edge=LEFT, buff=0.3)
        rows.move_to((FORMULA_LEFT, PLOT_BOTTOM + PLOT_HEIGHT + 0.3, 0.0),
                     aligned_edge=UP + LEFT)
        return rows

    def _mark(self, ratio: float, words: tuple[str, str]) -> VGroup:
        """A lesson marked on the curve at its ratio: a tick and its name."""
        point = self.plot.point(ratio, fraction_of_ratio(ratio))
        # Clear of the dot when it sits there.
        start = MARKER_RADIUS + MARK_GAP
        tick = Line(point + np.array([0.0, start, 0.0]),
                    point + np.array([0.0, start + MARK_TICK, 0.0]), color=theme.MUTED,
                    stroke_width=3)
        label = theme.lines(words, MARK_SIZE, theme.MUTED)
        label.next_to(tick, UP, buff=0.08)
        # Keep the name inside the plot's width.
        if label.get_left()[0] < PLOT_LEFT:
            label.align_to(tick, LEFT)
        if label.get_right()[0] > PLOT_LEFT + PLOT_WIDTH:
            label.align_to(tick, RIGHT)
        return VGroup(tick, label)

    def _readout(self, c: Collision, ratio: float) -> VGroup:
        f = fraction_of_ratio(ratio)
        lines = theme.lines([f"{stated('m₁', c.masses[0], 'kg')},  "
                             f"{stated('m₂', c.masses[1], 'kg')}",
                             f"u₁ = {quantity(self.params.u1, 'm/s', signed=True, as_given=True)}"
                             ",  u₂ = 0",
                             stated("m₁/m₂", ratio), stated("K₂′/K₁", f)], theme.SMALL,
                            width=FORMULA_WIDTH)
        for line in lines:
            line.align_to(lines, LEFT)
        lines.next_to(self.formula_top, DOWN, buff=READOUT_GAP, aligned_edge=LEFT)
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
            fades += [FadeOut(slowed)] if slowed is not None else []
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
        axes = self.plot.axes(x_ticks=self._ticks(), y_ticks=[0.0, 0.5, 1.0],
                              x_label="m₁/m₂ (logarithmic)", y_label="K₂′/K₁")
        formula = self.formula = self._formula()
        self.formula_top = formula[0]
        self.play(FadeIn(title), FadeIn(axes), run_time=0.8)
        self.narrate(FadeIn(formula), caption="Ball 1 hits ball 2, which is at rest, "
                                              "elastically. Ball 2 gets this fraction of ball "
                                              "1's kinetic energy.")
        line = curve(self.plot, self.curve_x, self.curve_y)
        dot = self.add_marker(KEY, self.plot, fraction_of_ratio, "energy_transfer_fraction",
                              self.lo, PLOT_REGION)
        # Asked before the curve shows it, where the replays will play.
        self.ask(top=STAGE_REGION[3])
        self.play(FadeIn(dot), run_time=0.5)
        self.move_marker(KEY, self.hi, SWEEP_S, also=[Create(line)],
                         subcaption=f"It depends only on m₁/m₂: here from {fmt(self.lo)} to "
                                    f"{fmt(self.hi)}, on a logarithmic axis.")
        self.finish_caption()
        self.reveal(f"The curve is highest at m₁/m₂ = 1: equal masses hand over "
                    f"{percent(fraction_of_ratio(1.0))} of it.")
        marks = [self._mark(light, ("light on", "heavy")),
                 self._mark(heavy, ("heavy on", "light"))]
        self.narrate(*[FadeIn(m) for m in marks],
                     caption=f"The light-on-heavy and heavy-on-light lessons had the mass "
                             f"ratios m₁/m₂ = {fmt(light)} and {fmt(heavy)}. Only the ratio "
                             f"matters, so here ball 2 is always "
                             f"{quantity(p.m2, 'kg', as_given=True)}.")

        # The replays need the room under the formula: the fraction of m1/m2 alone stays.
        formula[1].generate_target()
        formula[1].target.move_to(formula[0], aligned_edge=UP + LEFT)
        self.play(FadeOut(formula[0]), MoveToTarget(formula[1]), run_time=0.6)
        self.formula_top = formula[1]
        f_light, f_equal, f_heavy = (fraction_of_ratio(r) for r in p.ratios)
        slowed = self._replay(
            0, self.replays[0], light, None,
            f"A light ball on a heavy one: ball 2 gets only {percent(f_light)} of the energy.",
            "The light ball bounces back and keeps almost all of it.")
        slowed = self._replay(
            1, self.replays[1], equal, slowed,
            f"Equal masses: ball 2 gets all of it, {percent(f_equal)}, the highest point of the "
            "curve.",
            "Ball 1 stops; ball 2 leaves with its velocity.")
        slowed = self._replay(
            2, self.replays[2], heavy, slowed,
            f"A heavy ball on a light one: again only {percent(f_heavy)}.",
            "The light ball shoots off fast, but it is light, so it carries little energy.")
        takeaway = theme.lines(["Energy handed over: all of it only for equal masses;",
                                "very unequal masses hand over little, either way round."])
        takeaway.move_to((0.0, RAIL_Y, 0.0))
        self.narrate(FadeOut(slowed), FadeIn(takeaway),
                     caption="Only equal masses hand over all the kinetic energy. The more "
                             "unequal, the less, whichever ball is heavier.", hold=1.0)
