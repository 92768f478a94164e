"""ElasticCollisionFormulas: from momentum and kinetic energy to v1 and v2, then the module's
worked example played out.

The derivation is the core's verified ``elastic_velocities`` (the module's equations (1)-(8),
with the step before (7) corrected: its last term is 2 m2 u2, the module prints 2 m1 m2), shown
step by step from its LaTeX. Then the lesson's numbers (the module's 0.01 kg at +5 m/s against
0.03 kg at -5 m/s) are put into (7) and (8) (numeric steps the checker verifies), and the
collision is played with the velocities ``collision_core.simulate`` gives, momentum and kinetic
energy before and after as bars.

Render: ``manim -ql scenes/elastic_collision_formulas.py ElasticCollisionFormulas``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from manim import DOWN, FadeIn, FadeOut, VGroup

from collision_core.derivations import derivation, substitute
from collision_core.derivations import symbols as sym
from scenes.kit import theme
from scenes.kit.derive import WHOLE_PAGE, Beat, as_given, play_pages, step_row
from scenes.kit.numbers import SIG_FIGS, quantity, stated
from scenes.kit.params import HeadOnParams, motion_claims
from scenes.kit.two_ball import TwoBallScene, outcome, plan_collision

__all__ = ["ElasticCollisionFormulas", "ElasticCollisionFormulasParams", "numeric_steps"]


@dataclass(frozen=True)
class ElasticCollisionFormulasParams(HeadOnParams):
    """Two balls colliding elastically: ball 1 on the left, each with its own velocity."""

    collision: ClassVar[str] = "the worked example"

    def claims(self) -> dict[str, bool]:
        """What ball 2 does in the collision."""
        from collision_core import collide
        v1, v2 = collide(self.m1, self.m2, self.u1, self.u2)
        return motion_claims(self.u2, v2, max(abs(self.u1), abs(self.u2), abs(v1), abs(v2)))


#: The derivation as pages of beats (step keys of ``elastic_velocities``); a page starts with
#: the steps of the page before that it builds on, one step a row (two side by side would be
#: drawn under the smallest formula size).
PAGES = (
    (Beat((("(1)",), ("(2)",)),
          "Momentum is conserved: equation (1). The collision is elastic, so kinetic energy "
          "is conserved too: equation (2)."),
     Beat((("(3)",), ("(4)",)),
          "Put each ball's terms on its own side: equations (3) and (4).")),
    (Beat((("(4)",),)),
     Beat((("a^2 - b^2",), ("(4) factorised",)),
          "Equation (4) holds two differences of squares. Write each as a product: "
          "a² − b² = (a − b)(a + b).")),
    (Beat((("(3)",), ("(4) factorised",))),
     Beat((("(4)/(3)",),),
          "Divide equation (4) by equation (3): only the sums are left. We may divide, "
          "because u₁ ≠ v₁: the balls do collide.")),
    (Beat((("(4)/(3)",),)),
     Beat((("(5)",), ("(6)",)),
          "So the collision reverses the relative velocity: equations (5) and (6).")),
    (Beat((("(3)",), ("(5)",))),
     Beat((("before (7)",),), "From equation (5), v₂ = v₁ + u₁ − u₂. Put it into equation (3)."),
     Beat((("(7)",),), "Divide by m₁ + m₂ to get v₁: equation (7).")),
    (Beat((("(3)",), ("(5)",))),
     Beat((("(8)",),),
          "In the same way, put v₁ = v₂ − u₁ + u₂ into equation (3): equation (8) gives v₂.")),
)
#: Steps too wide for one line at the smallest formula size, written on two.
BROKEN = ("(4) factorised",)
#: The given values above the substituted (7) and (8), and the gaps between them.
GIVEN_GAP = 0.4
NUMBERS_GAP = 0.34


def numeric_steps(m1: float, m2: float, u1: float, u2: float) -> tuple[object, object]:
    """(7) and (8) with the lesson's numbers put in, as checked numeric steps."""
    d = derivation("elastic_velocities")
    inputs = {sym.m1: as_given(m1), sym.m2: as_given(m2), sym.u1: as_given(u1),
              sym.u2: as_given(u2)}
    return (substitute(d.step("(7)"), inputs, digits=SIG_FIGS, key="(7) with numbers"),
            substitute(d.step("(8)"), inputs, digits=SIG_FIGS, key="(8) with numbers"))


class ElasticCollisionFormulas(TwoBallScene):
    """Ball 1 meets ball 2 head on (lessons.toml): the derivation, then the example."""

    Params = ElasticCollisionFormulasParams

    def prepare(self) -> None:
        p = self.params
        self.derivation = derivation("elastic_velocities")
        self.numbers = numeric_steps(p.m1, p.m2, p.u1, p.u2)
        self.hit = plan_collision("example", p.m1, p.m2, p.u1, p.u2)

    def _given(self) -> VGroup:
        p = self.params
        u1 = quantity(p.u1, "m/s", signed=True, as_given=True)
        u2 = quantity(p.u2, "m/s", signed=True, as_given=True)
        return theme.lines([f"m₁ = {quantity(p.m1, 'kg', as_given=True)} at u₁ = {u1}",
                            f"m₂ = {quantity(p.m2, 'kg', as_given=True)} at u₂ = {u2}"])

    def _example(self) -> None:
        p = self.params
        given = self._given()
        rows = VGroup(*[step_row([step], width=WHOLE_PAGE.width) for step in self.numbers])
        rows.arrange(DOWN, buff=NUMBERS_GAP)
        page = VGroup(given, rows).arrange(DOWN, buff=GIVEN_GAP)
        page.move_to(WHOLE_PAGE.centre)
        self.narrate(FadeIn(given),
                     caption=f"An example: a {quantity(p.m1, 'kg', as_given=True)} ball at "
                             f"{quantity(p.u1, 'm/s', signed=True, as_given=True)} meets a "
                             f"{quantity(p.m2, 'kg', as_given=True)} ball at "
                             f"{quantity(p.u2, 'm/s', signed=True, as_given=True)}.")
        # Asked where the numbers will go, before they are put in.
        self.ask(top=given.get_bottom()[1] - GIVEN_GAP)
        self.narrate(FadeIn(rows[0]), run_time=1.0,
                     caption=f"Put the numbers into equation (7): {self._velocity(0)}.")
        self.narrate(FadeIn(rows[1]), run_time=1.0,
                     caption=f"And into equation (8): {self._velocity(1)}.")
        self.reveal(f"Equation (8) gives {self._velocity(1)}.")
        self.finish_caption(extra=0.5)
        self.play(FadeOut(page), run_time=0.6)

    def _velocity(self, i: int) -> str:
        """v₁ or v₂ after the collision, "=" or "≈" as the value is."""
        hit = self.hit
        return stated(("v₁", "v₂")[i], hit.v[i], "m/s", signed=True, scale=hit.closing_scale)

    def _does(self, i: int) -> str:
        """What ball ``i`` does, in words: "Ball 2 stops", "Ball 1 bounces back"."""
        hit = self.hit
        return f"Ball {i + 1} {outcome(hit.u[i], hit.v[i], scale=hit.closing_scale)}"

    def construct(self) -> None:
        hit = self.hit
        title = self.title_card()
        self.play(FadeIn(title), run_time=0.8)
        play_pages(self, self.derivation, PAGES, keep_last=False, broken=BROKEN)
        self._example()

        self.open_stage(hit, title=False, run_time=0.6)
        shown = self.collision_part(
            hit,
            intro="Now watch them collide.",
            motion=f"{self._does(0)}, and {self._does(1).replace('Ball', 'ball')}.",
            after=f"{self._velocity(0)} and {self._velocity(1)}, as equations (7) and (8) "
                  "said.",
            agree="The total momentum and the total kinetic energy are the same before and "
                  "after.",
        )
        takeaway = theme.lines(["Elastic collision: conserving momentum and kinetic energy "
                                "gives v₁ and v₂."])
        takeaway.move_to((0.0, theme.TAKEAWAY_Y, 0.0))
        assert shown.readouts is not None
        # The bars gone before the takeaway comes where they were.
        self.play(FadeOut(shown.readouts), run_time=0.5)
        self.narrate(FadeIn(takeaway),
                     caption="Conserving momentum and kinetic energy gives both velocities "
                             "after an elastic collision.", hold=1.0)
