"""DartAndBlock: a dart sticks in a block at rest; V = m v/(m + M), and the fraction of kinetic
energy lost is M/(m + M) (the module's section 11, which stops before this answer).

The collision is ``collision_core.simulate`` with e = 0 (the dart and the block move on
together), the block drawn as a block (verify finds it by its faces); momentum and kinetic
energy before and after as bars, the energy lost in grey. Then the core's verified derivation
``dart_and_block``, step by step, with the lesson's numbers put into V and into the fraction
lost, and that fraction checked against the readouts (``fractional_energy_loss``).

Render: ``manim -ql scenes/dart_and_block.py DartAndBlock``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from manim import DOWN, RIGHT, FadeIn, VGroup

from collision_core import fractional_energy_loss, kinetic_energy, kinetic_energy_lost
from collision_core.derivations import derivation, substitute
from collision_core.derivations import symbols as sym
from scenes.kit import theme
from scenes.kit.derive import WHOLE_PAGE, Beat, as_given, play_pages, step_row
from scenes.kit.numbers import SIG_FIGS, percent, quantity, stated
from scenes.kit.params import ExpectedRun, LessonParams, param
from scenes.kit.two_ball import TwoBallScene, plan_collision

__all__ = ["DartAndBlock", "DartAndBlockParams", "numeric_steps"]


@dataclass(frozen=True)
class DartAndBlockParams(LessonParams):
    """A dart of mass m at speed v sticks in a block of mass M at rest."""

    m: float = param("kg", "mass of the dart")
    v: float = param("m/s", "velocity of the dart before it hits the block")
    M: float = param("kg", "mass of the block, at rest")

    def __post_init__(self) -> None:
        self.require_positive("m")
        self.require_positive("M")
        self.require_meeting("v")

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun("the dart sticking in the block", (self.m, self.M), (self.v, 0.0),
                            e=0.0)]


#: The block is drawn as tall as it is wide.
BLOCK_ASPECT = 1.0
TAKEAWAY_GAP = 0.6
#: Keys of the numeric steps (numeric_steps) in the pages.
SPEED, LOST = "V with numbers", "answer with numbers"
PAGES = (
    (Beat((("momentum", "V"),),
          "Momentum: m v before, (m + M) V after, as they move together."),
     Beat(((SPEED,),), "With the numbers: the speed the collision showed.")),
    (Beat((("K_i", "K_f"),), "Kinetic energy before, and after."),
     Beat((("K_f of K_i",),), "Put in V: only m / (m + M) of it is left."),
     Beat((("Delta K", "fraction"), ("answer",)), "So the fraction lost is M / (m + M).")),
)


def numeric_steps(m: float, v: float, M: float) -> tuple[Any, Any]:
    """V and the fraction lost with the lesson's numbers put in, as checked numeric steps."""
    d = derivation("dart_and_block")
    given = {sym.m: as_given(m), sym.M: as_given(M)}
    speed = substitute(d.step("V"), {**given, sym.v: as_given(v)}, digits=SIG_FIGS, key=SPEED)
    lost = substitute(d.step("answer"), given, digits=SIG_FIGS, key=LOST)
    return speed, lost


class DartAndBlock(TwoBallScene):
    """A dart into a block at rest (lessons.toml)."""

    Params = DartAndBlockParams

    def prepare(self) -> None:
        p = self.params
        radii = theme.ball_radii(p.m, p.M)
        self.hit = plan_collision("dart", p.m, p.M, p.v, 0.0, e=0.0,
                                  radii=(radii[0], radii[1]), shapes=("disc", "block"),
                                  across=BLOCK_ASPECT * radii[1])
        self.derivation = derivation("dart_and_block")
        self.numbers = numeric_steps(p.m, p.v, p.M)
        # As the bars add them: each body's kinetic energy.
        self.k_before = kinetic_energy(p.m, p.v)
        self.k_after = math.fsum(kinetic_energy(m, x) for m, x in zip((p.m, p.M), self.hit.v,
                                                                     strict=True))
        self.k_lost = kinetic_energy_lost(p.m, p.M, p.v, 0.0, 0.0)
        self.lost = fractional_energy_loss(p.m, p.M, p.v, 0.0, 0.0)

    def _check(self) -> VGroup:
        """The fraction lost read off the collision's own numbers."""
        s = self.k_before
        return theme.lines([
            f"{stated('K before', self.k_before, 'J')},   "
            f"{stated('K after', self.k_after, 'J', scale=s)}",
            f"{stated('lost', self.k_lost, 'J', scale=s)}: {percent(self.lost)} of it",
        ], theme.BODY)

    def construct(self) -> None:
        p, hit = self.params, self.hit
        s = hit.closing_scale
        V = hit.v[1]
        stage = self.open_stage(hit)
        shown = self.collision_part(
            hit,
            intro=f"A {quantity(p.m, 'kg', as_given=True)} dart flies at "
                  f"{quantity(p.v, 'm/s', signed=True, as_given=True)} into a "
                  f"{quantity(p.M, 'kg', as_given=True)} block at rest.",
            motion="The dart sticks in the block.",
            after=f"Together they move on slowly: {stated('V', V, 'm/s', signed=True, scale=s)}.",
            agree="Momentum is the same as before, but almost all the kinetic energy is lost: "
                  "the grey bar.",
            lost=self.k_lost,
            mass_names=("dart m", "block M"),
            before_names=("v", None),
            after_names=(None, "V"),
        )
        self.clear_part(shown, stage.rail, stage.slowed)
        play_pages(self, self.derivation, PAGES, keep_last=False,
                   extra={SPEED: self.numbers[0]})
        # The answer with the numbers, checked against the collision's readouts.
        answer = step_row([self.derivation.step("answer")], width=WHOLE_PAGE.width)
        numbers = step_row([self.numbers[1]], width=WHOLE_PAGE.width)
        check = self._check()
        takeaway = theme.lines(["A heavy block (M ≫ m) slows the dart almost to rest:",
                                "almost all its kinetic energy, M/(m + M) of it, is lost."])
        page = VGroup(VGroup(answer, numbers).arrange(RIGHT, buff=0.9), check, takeaway)
        page.arrange(DOWN, buff=TAKEAWAY_GAP)
        page.move_to(WHOLE_PAGE.centre)
        self.play(FadeIn(answer), run_time=0.6)
        self.narrate(FadeIn(numbers), caption=f"With the numbers, {percent(self.lost)} of the "
                                              "kinetic energy is lost.")
        self.narrate(FadeIn(check), caption="The energies before and after the collision give "
                                            "the same share.", poster=True)
        self.narrate(FadeIn(takeaway), caption="A much heavier block turns almost all the dart's "
                                               "kinetic energy into heat and sound.", hold=1.0)
