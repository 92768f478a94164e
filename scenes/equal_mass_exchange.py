"""EqualMassExchange: two identical balls collide elastically and swap velocities.

First ball 2 is at rest (ball 1 stops dead, ball 2 takes its velocity); then both move, to show
that the swap is general: v1 = u2 and v2 = u1 (module, special case 1). Every velocity comes from
``collision_core.simulate`` / ``collide``.

Render: ``manim -ql scenes/equal_mass_exchange.py EqualMassExchange``.
"""

from __future__ import annotations

from dataclasses import dataclass

from manim import FadeIn, FadeOut

from scenes.kit import theme
from scenes.kit.numbers import quantity
from scenes.kit.params import ExpectedRun, LessonParams, motion_claims, param
from scenes.kit.two_ball import TwoBallScene, moving, plan_collision, slowed_text

__all__ = ["EqualMassExchange", "EqualMassExchangeParams"]


@dataclass(frozen=True)
class EqualMassExchangeParams(LessonParams):
    """Two identical balls, elastic: first with ball 2 at rest, then with both moving."""

    m: float = param("kg", "mass of each ball")
    u1: float = param("m/s", "velocity of ball 1 before the first collision")
    u2: float = param("m/s", "velocity of ball 2 before the first collision")
    second_u1: float = param("m/s", "velocity of ball 1 before the second collision")
    second_u2: float = param("m/s", "velocity of ball 2 before the second collision")

    def __post_init__(self) -> None:
        self.require_positive("m")
        self.require_meeting("u1", "u2")
        self.require_meeting("second_u1", "second_u2")

    def claims(self) -> dict[str, bool]:
        """What ball 1 does in the first collision."""
        from collision_core import collide
        v1, _ = collide(self.m, self.m, self.u1, self.u2)
        return motion_claims(self.u1, v1, max(abs(self.u1), abs(self.u2), abs(v1)))

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun("the first collision", (self.m, self.m), (self.u1, self.u2)),
                ExpectedRun("the second collision", (self.m, self.m),
                            (self.second_u1, self.second_u2))]


class EqualMassExchange(TwoBallScene):
    """Two identical balls (lessons.toml): first with ball 2 at rest, then both moving."""

    Params = EqualMassExchangeParams

    def prepare(self) -> None:
        p = self.params
        self.first = plan_collision("first", p.m, p.m, p.u1, p.u2)
        self.second = plan_collision("second", p.m, p.m, p.second_u1, p.second_u2)

    def _swap(self, key: str) -> str:
        c = self.first if key == "first" else self.second
        s = c.closing_scale
        u1, u2 = (quantity(x, "m/s", signed=True, scale=s) for x in c.u)
        v1, v2 = (quantity(x, "m/s", signed=True, scale=s) for x in c.v)
        return f"v₁ = {v1} = u₂     v₂ = {v2} = u₁" if (v1, v2) == (u2, u1) else \
            f"v₁ = {v1}, v₂ = {v2}"

    def construct(self) -> None:
        first, second = self.first, self.second
        s1, s2 = first.closing_scale, second.closing_scale
        slowed = self.open_stage(first).slowed
        self.say(f"Two identical balls, each of mass {quantity(self.params.m, 'kg', as_given=True)}"
                 ", collide elastically.")

        shown = self.collision_part(
            first,
            intro=f"Ball 1 {moving(first.u[0], scale=s1, as_given=True)}. "
                  f"Ball 2 {moving(first.u[1], scale=s1, as_given=True)}.",
            motion="Watch what each ball does when they touch.",
            after=f"Now ball 1 {moving(first.v[0], scale=s1)}, and ball 2 "
                  f"{moving(first.v[1], scale=s1)}. They have swapped velocities.",
            answer="With equal masses, ball 1 takes ball 2's velocity.",
            agree="The total momentum and the total kinetic energy are the same before and "
                  "after.",
        )
        # The swap, said in symbols, where the bars were: the balls stay in view above.
        swap1 = theme.text(self._swap("first"), theme.BODY, theme.HIGHLIGHT)
        swap1.move_to((0, theme.TAKEAWAY_Y, 0.0))
        assert shown.readouts is not None
        # The bars gone before the swap is written where they were.
        self.play(FadeOut(shown.readouts), run_time=0.4)
        self.play(FadeIn(swap1), run_time=0.4)
        self.wait(1.5)

        if second.slowdown != first.slowdown:
            new_slowed = theme.slowed_label(slowed_text(second.slowdown))
            self.clear_part(shown, swap1, slowed)
            self.play(FadeIn(new_slowed), run_time=0.5)
        else:
            self.clear_part(shown, swap1)
        shown = self.collision_part(
            second,
            intro=f"Is it only because ball 2 was at rest? Now ball 1 "
                  f"{moving(second.u[0], scale=s2, as_given=True)}, and ball 2 "
                  f"{moving(second.u[1], scale=s2, as_given=True)}.",
            motion="Watch again.",
            after=f"Now ball 1 {moving(second.v[0], scale=s2)}, and ball 2 "
                  f"{moving(second.v[1], scale=s2)}: swapped again.",
            agree="Again the total momentum and the total kinetic energy are the same before "
                  "and after.",
        )
        swap2 = theme.text(self._swap("second"), theme.BODY, theme.HIGHLIGHT)
        swap2.move_to((0, theme.TAKEAWAY_Y, 0.0))
        # The band under the stage holds the swap or the takeaway's two lines, one at a time.
        takeaway = theme.lines(["Equal masses, elastic collision: v₁ = u₂ and v₂ = u₁. "
                                "They swap velocities."])
        takeaway.move_to((0, theme.TAKEAWAY_Y, 0.0))
        assert shown.readouts is not None
        self.play(FadeOut(shown.readouts), run_time=0.4)
        self.play(FadeIn(swap2), run_time=0.4)
        self.wait(1.5)
        self.play(FadeOut(swap2), run_time=0.4)
        self.narrate(FadeIn(takeaway), caption="Whatever their velocities, two equal balls in an "
                                               "elastic collision swap velocities.", hold=1.0)
