"""RestitutionCompared: the same two balls, the same approach, in three lanes at once with three
coefficients of restitution (the module's section 10).

Each lane is its own ``collision_core.simulate`` run (e = 1, 0.5, 0 by default) drawn in its own
region of the frame, so verify finds each lane's balls there; the three run at one pace and
touch at the same instant. Beside each lane: its e, then its speed of separation (e times the
speed of approach). Then the lanes give way to pages with a row per lane: the definition
e = (v2 - v1)/(u1 - u2) with that lane's velocities put in (a numeric step of the core's
``restitution_general`` that the checker verifies), the kinetic energy kept and the share lost,
and the total momentum before and after, the same in every lane: so even at e = 0, where the
balls stick together, they move on and keep some kinetic energy.

Render: ``manim -ql scenes/restitution_compared.py RestitutionCompared``.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, cast

from manim import DOWN, LEFT, RIGHT, UP, FadeIn, FadeOut, VGroup, VMobject

from collision_core import collide, fractional_energy_loss, kinetic_energy, momentum
from collision_core.derivations import derivation, substitute
from collision_core.derivations import symbols as sym
from scenes.kit import theme
from scenes.kit.bars import kept_bar
from scenes.kit.derive import as_given, step_row
from scenes.kit.numbers import SIG_FIGS, fmt, marked, percent, quantity, stated
from scenes.kit.params import ExpectedRun, HeadOnParams, param
from scenes.kit.two_ball import Collision, TwoBallScene, plan_collision, slowed_text

__all__ = ["RestitutionCompared", "RestitutionComparedParams", "restitution_step"]

#: The lanes drawn at once (they fill the stage), by their parameter, from the top.
LANE_KEYS = ("e_top", "e_middle", "e_bottom")
LANES = len(LANE_KEYS)


@dataclass(frozen=True)
class RestitutionComparedParams(HeadOnParams):
    """Two balls meeting head on, once for each coefficient of restitution."""

    e_top: float = param("", "coefficient of restitution in the top lane")
    e_middle: float = param("", "coefficient of restitution in the middle lane")
    e_bottom: float = param("", "coefficient of restitution in the bottom lane")

    def __post_init__(self) -> None:
        super().__post_init__()
        for name in LANE_KEYS:
            self.require_restitution(name)
        # The story reads from the most elastic lane down.
        for upper, lower in itertools.pairwise(LANE_KEYS):
            if not getattr(self, upper) > getattr(self, lower):
                raise self.fail(lower, f"less than {upper} = {getattr(self, upper)!r} (the "
                                       "lanes go from the most elastic, at the top, down)")

    @property
    def restitutions(self) -> tuple[float, ...]:
        """e of each lane, from the top."""
        return tuple(getattr(self, name) for name in LANE_KEYS)

    def claims(self) -> dict[str, bool]:
        """With which e the balls move apart fastest (the lanes' separation speeds)."""
        from collision_core import collide
        apart = []
        for e in self.restitutions:
            v1, v2 = collide(self.m1, self.m2, self.u1, self.u2, e)
            apart.append(v2 - v1)
        fastest = max(apart)
        same = max(apart) - min(apart) <= 1e-9 * max(abs(x) for x in apart)
        largest = self.restitutions.index(max(self.restitutions))
        smallest = self.restitutions.index(min(self.restitutions))
        return {"largest-e": not same and apart[largest] == fastest,
                "smallest-e": not same and apart[smallest] == fastest, "every-e": same}

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun(f"the lane with e = {e}", (self.m1, self.m2), (self.u1, self.u2),
                            e=e) for e in self.restitutions]


#: Lane centres, top to bottom, and each lane's half-height (its region); the lanes take the
#: left of the frame, their readouts the right. Once the balls have moved the lanes give way to
#: pages that use the whole width, a row per lane at the lane's height.
LANE_Y = (1.85, 0.3, -1.25)
LANE_HALF = 0.75
RAIL_X = (-6.95, 1.0)
COLUMN_X = 1.3
#: The heavier ball's drawn radius in a lane (the lighter by the cube root of the mass ratio).
LANE_BALL = 0.48
LEGEND_Y = 2.85
LEGEND_BALL = 0.15
LEGEND_GAP = 0.4
#: Vertical offsets in a lane's column: its e, and the readout under it.
E_DY = 0.32
READOUT_DY = -0.25
#: A row of a page: its e at the left edge, what it says from ROW_X on.
ROW_LABEL_X = theme.FRAME_LEFT + 0.1
ROW_X = -4.2
ROW_GAP = 0.3
BAR_WIDTH = 4.0
BAR_DY = 0.3
#: The momentum page's rows (two lines each): further apart than the lanes, so that each
#: lane's two lines read as one.
MOMENTUM_Y = (1.75, 0.05, -1.65)
#: The formulas' page: the three formulas stacked under the legend.
FORMULA_GAP = 0.1
FORMULA_TOP_GAP = 0.1


def restitution_step(m1: float, m2: float, u1: float, u2: float, e: float) -> Any:
    """e = (v2 - v1)/(u1 - u2) with one lane's velocities put in: the given ones as written,
    the core's results exactly (``collide`` on the given values as exact fractions; a checked
    numeric step of ``restitution_general``)."""
    d = derivation("restitution_general")
    given = [as_given(x) for x in (m1, m2, u1, u2, e)]
    v1, v2 = (cast(Fraction, v) for v in collide(*given))  # exact: the inputs are Fractions
    return substitute(d.step("e"), {sym.u1: given[2], sym.u2: given[3], sym.v1: v1,
                                    sym.v2: v2}, digits=SIG_FIGS, key="e with numbers")


class RestitutionCompared(TwoBallScene):
    """Two balls meeting head on in three lanes, one e each (lessons.toml)."""

    Params = RestitutionComparedParams

    def prepare(self) -> None:
        p = self.params
        self.es = list(p.restitutions)
        radii = theme.ball_radii(p.m1, p.m2, big=LANE_BALL)
        # The lane with the fastest motion is laid out first; the others keep its pace,
        # contact point and timing, so that the three touch at the same instant.
        order = sorted(range(LANES), key=lambda k: self.es[k], reverse=True)
        planned: dict[int, Collision] = {}
        first = None
        for k in order:
            common: dict[str, Any] = {}
            if first is not None:
                common = {"slowdown": first.slowdown, "contact_x": first.origin_x,
                          "approach_s": first.t_contact * first.slowdown,
                          "after_s": (first.t_end - first.t_contact) * first.slowdown,
                          "fit": False}
            planned[k] = plan_collision(
                f"lane {k + 1}", p.m1, p.m2, p.u1, p.u2, e=self.es[k],
                radii=(radii[0], radii[1]), rail_y=LANE_Y[k], rail_x=RAIL_X, arrows=False,
                region=(theme.FRAME_LEFT, LANE_Y[k] - LANE_HALF, RAIL_X[1] + 0.1,
                        LANE_Y[k] + LANE_HALF),
                **common)
            first = first or planned[k]
        self.lanes = [planned[k] for k in range(LANES)]
        # The widest lane's pace holds for all: a slower lane would have chosen its own.
        self.slowdown = self.lanes[order[0]].slowdown
        self.steps = [restitution_step(p.m1, p.m2, p.u1, p.u2, c.e) for c in self.lanes]

    # -- pieces --------------------------------------------------------------------------------

    def _legend(self) -> VGroup:
        p = self.params
        parts: list[VMobject] = []
        for i, (m, u) in enumerate(((p.m1, p.u1), (p.m2, p.u2))):
            dot = theme.ball(LEGEND_BALL, theme.BALL_COLOURS[i])
            words = theme.text(f"{quantity(m, 'kg', as_given=True)}, "
                               f"{quantity(u, 'm/s', signed=True, as_given=True)}", theme.SMALL)
            parts.append(VGroup(dot, words).arrange(RIGHT, buff=0.15))
        legend = VGroup(*parts).arrange(RIGHT, buff=LEGEND_GAP)
        # Left, clear of the pace in the top right corner.
        legend.move_to((theme.FRAME_LEFT, LEGEND_Y, 0.0), aligned_edge=LEFT)
        return legend

    def _column(self, k: int, *lines: VMobject) -> VGroup:
        """The readouts beside lane ``k``: its e on top, ``lines`` under it."""
        e_label = theme.text(f"e = {fmt(self.es[k])}", theme.BODY, theme.HIGHLIGHT)
        e_label.move_to((COLUMN_X, LANE_Y[k] + E_DY, 0.0), aligned_edge=LEFT)
        group = VGroup(e_label)
        for line in lines:
            line.move_to((COLUMN_X, LANE_Y[k] + READOUT_DY, 0.0), aligned_edge=LEFT)
            group.add(line)
        return group

    def _separations(self) -> list[VGroup]:
        out = []
        for k, c in enumerate(self.lanes):
            sep = c.v[1] - c.v[0]
            line = theme.text(stated("v₂ − v₁", sep, "m/s", scale=c.closing_scale),
                              theme.SMALL)
            out.append(self._column(k, line))
        return out

    def _formulas(self, legend: VMobject) -> VGroup:
        """The three lanes' formulas, stacked under the legend at the formulas' size."""
        rows = VGroup(*[step_row([step], width=theme.FRAME_RIGHT - theme.FRAME_LEFT,
                                 size=theme.MATH_SMALLEST) for step in self.steps])
        rows.arrange(DOWN, aligned_edge=LEFT, buff=FORMULA_GAP)
        rows.next_to(legend, DOWN, buff=FORMULA_TOP_GAP)
        rows.set_x(0.0)
        return rows

    def _row_label(self, k: int, y: float) -> VMobject:
        label = theme.text(f"e = {fmt(self.es[k])}", theme.BODY, theme.HIGHLIGHT)
        label.move_to((ROW_LABEL_X, y, 0.0), aligned_edge=LEFT)
        return label

    def _lane_totals(self, k: int) -> tuple[float, float, list[float], list[float]]:
        """Lane ``k``'s total kinetic energy before and after, and each ball's momentum before
        and after (from the core)."""
        p, c = self.params, self.lanes[k]
        return (kinetic_energy(p.m1, p.u1) + kinetic_energy(p.m2, p.u2),
                kinetic_energy(p.m1, c.v[0]) + kinetic_energy(p.m2, c.v[1]),
                [momentum(p.m1, p.u1), momentum(p.m2, p.u2)],
                [momentum(p.m1, c.v[0]), momentum(p.m2, c.v[1])])

    def _energies(self) -> list[VGroup]:
        """A row per lane: the kinetic energy kept (a bar) and the share lost."""
        p = self.params
        out = []
        for k in range(LANES):
            before, after, _, _ = self._lane_totals(k)
            bar = kept_bar(before, after, "energy", width=BAR_WIDTH)
            bar.move_to((ROW_X, LANE_Y[k] + BAR_DY, 0.0), aligned_edge=LEFT + UP)
            lost = fractional_energy_loss(p.m1, p.m2, p.u1, p.u2, self.es[k])
            words = "nothing lost" if fmt(lost, scale=1.0) == "0" else f"{percent(lost)} lost"
            share = theme.text(words, theme.SMALL, theme.MUTED)
            kept_words = bar[-1]
            share.next_to(kept_words, RIGHT, buff=ROW_GAP).align_to(kept_words, UP)
            out.append(VGroup(self._row_label(k, LANE_Y[k]), bar, share))
        return out

    def _momenta(self) -> list[VGroup]:
        """A row per lane: the total momentum before and after the collision."""
        out = []
        for k in range(LANES):
            _, _, before, after = self._lane_totals(k)
            # Rounded on the scale of the balls' own momenta: a total that is 0 reads 0.
            s = max(abs(x) for x in (*before, *after))
            rows = VGroup(*[theme.text(f"momentum {when}: "
                                       f"{marked(math.fsum(x), 'kg·m/s', signed=True, scale=s)}",
                                       theme.SMALL)
                            for when, x in (("before", before), ("after", after))])
            rows.arrange(DOWN, aligned_edge=LEFT, buff=0.18)
            rows.move_to((ROW_X, MOMENTUM_Y[k], 0.0), aligned_edge=LEFT)
            out.append(VGroup(self._row_label(k, MOMENTUM_Y[k]), rows))
        return out

    def _energy_caption(self) -> str:
        p = self.params
        parts = []
        for e in self.es:
            lost = fractional_energy_loss(p.m1, p.m2, p.u1, p.u2, e)
            how = "all of it is kept" if fmt(lost, scale=1.0) == "0" else \
                f"{percent(lost)} of it is lost"
            stuck = " the balls stick together and" if e == 0 else ","
            parts.append(f"at e = {fmt(e)}{stuck} {how}")
        return "Kinetic energy: " + "; ".join(parts[:-1]) + "; and " + parts[-1] + "."

    def _momentum_caption(self) -> str:
        p = self.params
        total = momentum(p.m1, p.u1) + momentum(p.m2, p.u2)
        return (f"In every lane the total momentum is {marked(total, 'kg·m/s', signed=True)}, "
                "before the collision and after it.")

    def _kept_caption(self) -> str | None:
        """Why the least elastic lane cannot lose all its kinetic energy: the momentum stays,
        so the pair moves on (None when its balls come to rest: then they do lose it all)."""
        p = self.params
        c = self.lanes[-1]
        total = momentum(p.m1, p.u1) + momentum(p.m2, p.u2)
        s = c.closing_scale
        kept = kinetic_energy(p.m1, c.v[0]) + kinetic_energy(p.m2, c.v[1])
        if fmt(total, scale=s * (p.m1 + p.m2)) == "0":
            return None
        together = "together " if self.es[-1] == 0 else ""
        return (f"Even at e = {fmt(self.es[-1])} not all of it is lost: the total momentum, "
                f"{marked(total, 'kg·m/s', signed=True)}, is the same after the collision, so "
                f"the balls move on {together}at {marked(c.v[1], 'm/s', signed=True, scale=s)}"
                f" and keep {marked(kept, 'J')}.")

    # -- the lesson ----------------------------------------------------------------------------

    def construct(self) -> None:
        lanes = self.lanes
        s = lanes[0].closing_scale
        approach = self.params.u1 - self.params.u2
        title = self.title_card()
        legend = self._legend()
        slowed = theme.slowed_label(slowed_text(self.slowdown))
        self.play(FadeIn(title), FadeIn(legend), run_time=0.8)
        self.finish_caption()
        self.ask(top=LEGEND_Y - 0.6)
        self.say("The same two balls, with the same velocities, collide in three lanes at once. "
                 "Only e is different.")
        rails = [theme.rail(LANE_Y[k], RAIL_X[0], RAIL_X[1]) for k in range(LANES)]
        balls = [self.balls_for(c) for c in lanes]
        columns = [self._column(k) for k in range(LANES)]
        self.play(*[FadeIn(m) for m in (*rails, *(b for pair in balls for b in pair),
                                        *columns, slowed)], run_time=1.0)
        self.finish_caption()
        self.narrate(caption=f"In every lane they approach each other at "
                             f"{stated('u₁ − u₂', approach, 'm/s', scale=s)}.")
        self.advance_together([c.key for c in lanes], lanes[0].t_end,
                              subcaption="Watch how fast they separate after the collision.")
        self.finish_caption()
        self.mark_poster()

        separations = self._separations()
        seps = [marked(c.v[1] - c.v[0], "m/s", scale=c.closing_scale) for c in lanes]
        self.narrate(*[FadeOut(col) for col in columns], *[FadeIn(col) for col in separations],
                     caption=f"They separate at {', '.join(seps[:-1])} and {seps[-1]}: e times "
                             "the speed of approach.")
        self.reveal("The speed of separation is e times the speed of approach, so the largest e "
                    "separates them fastest.")

        # The balls have moved: the lanes give way to pages a row per lane, the whole width.
        self.play(*[FadeOut(m) for m in (*separations, *rails, *(b for pair in balls
                                                                for b in pair), slowed)],
                  run_time=0.6)
        formulas = self._formulas(legend)
        self.narrate(FadeIn(formulas),
                     caption="Put each lane's velocities into e = (v₂ − v₁)/(u₁ − u₂): it "
                             "gives back that lane's e.", hold=1.0)
        self.play(FadeOut(formulas), run_time=0.6)

        energies = self._energies()
        self.narrate(*[FadeIn(m) for m in energies],
                     caption=self._energy_caption(), hold=1.0)
        self.play(*[FadeOut(e) for e in energies], run_time=0.6)
        momenta = self._momenta()
        self.narrate(*[FadeIn(m) for m in momenta], caption=self._momentum_caption())
        kept = self._kept_caption()
        if kept is not None:
            self.narrate(caption=kept, hold=1.0)

        self.play(*[FadeOut(m) for m in momenta], run_time=0.6)
        takeaway = theme.lines(["e = separation speed / approach speed.",
                                "Smaller e: more kinetic energy is lost.",
                                "Momentum: the same before and after."])
        takeaway.move_to((0.0, LANE_Y[1], 0.0))
        self.narrate(FadeIn(takeaway),
                     caption="The smaller e is, the slower they separate and the more kinetic "
                             "energy is lost. Momentum is kept in every lane.", hold=1.0)
