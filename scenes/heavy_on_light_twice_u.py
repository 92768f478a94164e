"""HeavyOnLightTwiceU: a heavy ball hits a light ball at rest; v1 stays near u1, v2 near 2 u1.

Physics notes, correction 2: "v1 = u1, v2 = 2 u1" is the limit m1/m2 -> infinity. The scene shows
the exact values (``collision_core.collide``) beside the limits (``collide`` with m1 = inf).

Render: ``manim -ql scenes/heavy_on_light_twice_u.py HeavyOnLightTwiceU``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from manim import UP, FadeIn, FadeOut, Mobject, VGroup

from collision_core import collide
from scenes.kit import theme
from scenes.kit.numbers import marked, multiple, quantity, stated
from scenes.kit.params import OneBallOnAnotherParams
from scenes.kit.two_ball import TwoBallScene, grid, plan_collision

__all__ = ["HeavyOnLightTwiceU", "HeavyOnLightTwiceUParams"]


@dataclass(frozen=True)
class HeavyOnLightTwiceUParams(OneBallOnAnotherParams):
    """A heavy ball on a light one at rest."""

    def claims(self) -> dict[str, bool]:
        """How fast the light ball moves off, against the speed the heavy ball came in with."""
        from collision_core import collide
        _, v2 = collide(self.m1, self.m2, self.u1, 0.0)
        k = v2 / self.u1
        return {"slower": k < 0.95, "as-fast": 0.95 <= k <= 1.05,
                "almost-twice": 1.5 <= k < 2.0, "more-than-twice": k >= 2.0}

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.m1 > self.m2:
            raise self.fail("m1", f"greater than m2 = {self.m2!r} kg (a heavy ball on a "
                                  "light one)")


class HeavyOnLightTwiceU(TwoBallScene):
    """A heavy ball on a light one at rest (lessons.toml): exact v1, v2 beside the limits u1
    and 2 u1."""

    Params = HeavyOnLightTwiceUParams

    def prepare(self) -> None:
        p = self.params
        self.hit = plan_collision("balls", p.m1, p.m2, p.u1, 0.0)
        self.limit = collide(math.inf, p.m2, p.u1, 0.0)

    def construct(self) -> None:
        p, hit, u1 = self.params, self.hit, self.params.u1
        v1, v2 = hit.v
        s = hit.closing_scale
        self.open_stage(hit)
        shown = self.collision_part(
            hit,
            intro=f"A heavy ball of {quantity(p.m1, 'kg', as_given=True)} moves at "
                  f"{quantity(u1, 'm/s', signed=True, as_given=True)} towards a light ball of "
                  f"{quantity(p.m2, 'kg', as_given=True)}, which is at rest. The collision is "
                  "elastic.",
            motion="Watch both balls after they touch.",
            answer=f"It moves off at {marked(v2, 'm/s', signed=True, scale=s)}: "
                   f"{marked(v2 / u1)} times the {quantity(u1, 'm/s', as_given=True)} the heavy "
                   "ball came in with.",
            after=f"The heavy ball hardly slows down: {marked(v1, 'm/s', signed=True, scale=s)}. "
                  f"The light ball shoots off at {marked(v2, 'm/s', signed=True, scale=s)}.",
            agree="The total momentum and the total kinetic energy are the same before and "
                  "after.",
        )

        lim1, lim2 = self.limit
        t = theme.text
        # The exact velocities in m/s are on the arrows above; here as multiples of u₁, a
        # column of them beside a column of their limits. The grid's header row is left
        # empty, so that the column titles size their columns like the values; an empty
        # middle column sets the two columns further apart than the cells of one row.
        exact = VGroup(t(f"exact, {stated('m₁/m₂', p.m1 / p.m2)}", theme.SMALL, theme.HIGHLIGHT),
                       t(multiple("v₁", v1 / u1, "u₁"), theme.SMALL),
                       t(multiple("v₂", v2 / u1, "u₁"), theme.SMALL))
        limit = VGroup(t("limit m₁/m₂ → ∞", theme.SMALL, theme.LIMIT),
                       t(f"v₁ → u₁ = {quantity(lim1, 'm/s', signed=True, scale=s)}", theme.SMALL),
                       t(f"v₂ → 2u₁ = {quantity(lim2, 'm/s', signed=True, scale=s)}",
                         theme.SMALL))
        rows: list[list[Mobject]] = [[VGroup(), VGroup(), VGroup()]]
        rows += [[e, VGroup(), lim] for e, lim in zip(exact, limit, strict=True)]
        panel = grid(rows, equations=False)[1:]
        panel.move_to((0, theme.READOUT_TOP, 0.0), aligned_edge=UP)
        assert shown.readouts is not None  # collision_part drew the readouts
        self.play(FadeOut(shown.readouts), run_time=0.6)
        self.narrate(FadeIn(exact),
                     caption=f"So {multiple('v₁', v1 / u1, 'u₁')} and "
                             f"{multiple('v₂', v2 / u1, 'u₁')}: close to u₁ and 2u₁, but not "
                             "equal.")
        self.narrate(FadeIn(limit), caption="Only an infinitely heavy ball 1 would keep "
                                            "exactly u₁ and send ball 2 off at exactly 2u₁.",
                     hold=0.5)
        self.play(FadeOut(panel), run_time=0.5)

        takeaway = theme.lines(["Heavy on light: the heavy ball keeps",
                                "almost u₁, the light one gets almost 2u₁."])
        takeaway.move_to((0, theme.TAKEAWAY_Y, 0.0))
        self.narrate(FadeIn(takeaway),
                     caption="The heavy ball hardly notices the light one, which leaves at "
                             "almost twice the speed the heavy ball came in with.", hold=1.0)
