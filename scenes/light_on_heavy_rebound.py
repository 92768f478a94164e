"""LightOnHeavyRebound: a light ball hits a heavy ball at rest and comes back at almost -u1.

Physics notes, corrections 2 and 3: v1 = -u1 is the limit m2/m1 -> infinity, not an equality,
so the scene shows the exact v1, v2 (``collision_core.collide`` through ``simulate``) beside the
limit (the core's ``collide`` with m2 = inf), then a fixed wall, where the limit is reached.

Render: ``manim -ql scenes/light_on_heavy_rebound.py LightOnHeavyRebound``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from manim import UP, FadeIn, FadeOut, VGroup, VMobject

from collision_core import collide, impulse, kinetic_energy
from scenes.kit import theme
from scenes.kit.numbers import marked, multiple, quantity, stated
from scenes.kit.params import ExpectedRun, OneBallOnAnotherParams, motion_claims
from scenes.kit.two_ball import TwoBallScene, grid, plan_collision

__all__ = ["WALL_HALF_HEIGHT", "WALL_PANEL_GAP", "LightOnHeavyRebound", "LightOnHeavyReboundParams"]

#: How far the wall reaches above and below the rail: clear of the texts under the stage.
WALL_HALF_HEIGHT = 1.1
#: Between the wall's foot and the panels under it.
WALL_PANEL_GAP = 0.25


@dataclass(frozen=True)
class LightOnHeavyReboundParams(OneBallOnAnotherParams):
    """A light ball on a heavy one at rest; then a wall, the limit of infinite mass."""

    def __post_init__(self) -> None:
        super().__post_init__()
        if not self.m1 < self.m2:
            raise self.fail("m1", f"less than m2 = {self.m2!r} kg (a light ball on a heavy one)")

    def claims(self) -> dict[str, bool]:
        """What the light ball does when it hits the heavy one."""
        from collision_core import collide
        v1, v2 = collide(self.m1, self.m2, self.u1, 0.0)
        return motion_claims(self.u1, v1, max(abs(self.u1), abs(v1), abs(v2)))

    def expected_runs(self) -> list[ExpectedRun]:
        return [*super().expected_runs(),
                ExpectedRun("the ball against the wall", (self.m1, math.inf), (self.u1, 0.0))]


class LightOnHeavyRebound(TwoBallScene):
    """A light ball on a heavy one at rest (lessons.toml): exact values beside the limit, then
    the wall."""

    Params = LightOnHeavyReboundParams

    def prepare(self) -> None:
        p = self.params
        self.hit = plan_collision("balls", p.m1, p.m2, p.u1, 0.0)
        self.limit = collide(p.m1, math.inf, p.u1, 0.0)
        # The same ball as in the first part: the same drawn size.
        self.wall_hit = plan_collision("wall", p.m1, math.inf, p.u1, 0.0, wall=True,
                                       contact_x=self.hit.origin_x, slowdown=self.hit.slowdown,
                                       radii=(self.hit.bodies[0].radius_scene, 0.0))

    def _limit_panel(self) -> VMobject:
        """The exact velocities (a column) beside their limit (a column), one row per ball.
        The exact velocities in m/s are on the arrows above; here they are written as
        multiples of u₁."""
        p, hit, s = self.params, self.hit, self.hit.closing_scale
        u1 = p.u1
        v1, v2 = hit.v
        lim1, lim2 = self.limit
        t = theme.text
        # The grid's header row is left empty, so that the column titles size their columns
        # like the values; an empty middle column sets the two columns further apart than the
        # cells of one row.
        return grid([
            [VGroup(), VGroup(), VGroup()],
            [t(f"exact, {stated('m₂/m₁', p.m2 / p.m1)}", theme.SMALL, theme.HIGHLIGHT),
             VGroup(), t("limit m₂/m₁ → ∞", theme.SMALL, theme.LIMIT)],
            [t(multiple("v₁", v1 / u1, "u₁"), theme.SMALL), VGroup(),
             t(f"v₁ → −u₁ = {quantity(lim1, 'm/s', signed=True, scale=s)}", theme.SMALL)],
            [t(multiple("v₂", v2 / u1, "u₁"), theme.SMALL), VGroup(),
             t(f"v₂ → {quantity(lim2, 'm/s', signed=True, scale=s)}", theme.SMALL)],
        ], equations=False)[1:]

    def _wall_panels(self) -> tuple[VMobject, VMobject]:
        """What the wall does to the ball (its velocity, its kinetic energy), then where the
        ball's momentum goes: two panels, shown one after the other."""
        p = self.params
        w1 = self.wall_hit.v[0]
        change = impulse(p.m1, p.u1, w1)
        t = theme.text
        ball = grid([
            [VGroup(), VGroup()],  # no header: both rows size the columns
            [t("wall, m₂ = ∞:", theme.SMALL, theme.LIMIT),
             t(f"{multiple('v₁', w1 / p.u1, 'u₁')} = {quantity(w1, 'm/s', signed=True)}",
               theme.SMALL)],
            [t("kinetic energy:", theme.SMALL),
             t(f"{marked(kinetic_energy(p.m1, p.u1), 'J')} → "
               f"{marked(kinetic_energy(p.m1, w1), 'J')}", theme.SMALL)],
        ], equations=False)[1:]
        earth = grid([
            [VGroup(), VGroup()],  # no header: every row sizes the columns
            [t("momentum change:", theme.SMALL),
             t(f"2m₁u₁ = {marked(abs(change), 'kg·m/s')}", theme.SMALL)],
            [t("taken by:", theme.SMALL), t("the wall and the Earth", theme.SMALL)],
            [t("their kinetic energy:", theme.SMALL), t("almost none", theme.SMALL)],
        ], equations=False)[1:]
        return ball, earth

    def construct(self) -> None:
        p, hit, wall_hit, u1 = self.params, self.hit, self.wall_hit, self.params.u1
        v1, v2 = hit.v
        s = hit.closing_scale
        stage = self.open_stage(hit)

        shown = self.collision_part(
            hit,
            intro=f"A light ball of {quantity(p.m1, 'kg', as_given=True)} moves at "
                  f"{quantity(u1, 'm/s', signed=True, as_given=True)} towards a heavy ball of "
                  f"{quantity(p.m2, 'kg', as_given=True)}, which is at rest. The collision is "
                  "elastic.",
            motion="Watch the light ball.",
            answer="The heavy ball hardly moves, so the light ball comes back with almost its "
                   f"own speed: {marked(v1, 'm/s', signed=True, scale=s)}.",
            after=f"It comes back at {marked(v1, 'm/s', signed=True, scale=s)}. The heavy "
                  f"ball moves off slowly, at {marked(v2, 'm/s', signed=True, scale=s)}.",
            agree="The total momentum and the total kinetic energy are the same before and "
                  "after.",
        )

        limits = self._limit_panel()
        limits.move_to((0, theme.READOUT_TOP, 0.0), aligned_edge=UP)
        assert shown.readouts is not None  # collision_part drew the readouts
        self.play(FadeOut(shown.readouts), run_time=0.5)
        self.narrate(FadeIn(limits),
                     caption=f"So {multiple('v₁', v1 / u1, 'u₁')}: close to −u₁, but not equal. "
                             "Only an infinitely heavy ball would give exactly −u₁.", hold=0.5)

        self.clear_part(shown, stage.rail, limits)
        wall = theme.wall(wall_hit.origin_x, theme.RAIL_Y - WALL_HALF_HEIGHT,
                          theme.RAIL_Y + WALL_HALF_HEIGHT)
        short_rail = theme.rail(x1=wall_hit.origin_x)
        self.collision_part(
            wall_hit,
            intro="A wall fixed to the ground is that limit: a body of infinite mass.",
            motion="The ball hits the wall.",
            after=f"It comes back at {marked(wall_hit.v[0], 'm/s', signed=True)}: exactly "
                  "−u₁, with all its kinetic energy.",
            agree=None,
            readouts=False,
            extra=[short_rail, wall],
        )
        ball, earth = self._wall_panels()
        # Only the light ball is on the stage now, above the wall's foot: the panels start
        # under the wall, where the masses of the first part were.
        for panel in (ball, earth):
            panel.move_to((0, wall.get_bottom()[1] - WALL_PANEL_GAP, 0.0), aligned_edge=UP)
        change = impulse(p.m1, p.u1, wall_hit.v[0])
        self.narrate(FadeIn(ball), caption="The wall sends the ball back with all its kinetic "
                                           "energy.")
        self.play(FadeOut(ball), run_time=0.5)
        self.narrate(FadeIn(earth),
                     caption=f"But the ball's momentum changes by 2m₁u₁ = "
                             f"{marked(abs(change), 'kg·m/s')}: the wall, and the Earth it is "
                             "fixed to, take that momentum, with almost no kinetic energy.",
                     hold=0.5)
        self.play(FadeOut(earth), run_time=0.5)
        takeaway = theme.lines(["Light on heavy: back at almost −u₁;",
                                "off a wall (m₂ → ∞), at exactly −u₁."])
        takeaway.move_to((0, theme.TAKEAWAY_Y, 0.0))
        self.narrate(FadeIn(takeaway),
                     caption="A light ball hitting a much heavier one bounces back with almost "
                             "its own speed.", hold=1.0)
