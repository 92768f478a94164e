"""DartAndBlock: a dart sticks in a block hanging at rest; V = m v/(m + M), the fraction of
kinetic energy lost is M/(m + M) (the module's section 11, which stops before this answer), and
the block swings up to H = V^2/(2g), so the dart's speed follows from the height (the ballistic
pendulum).

The block hangs from two parallel strings (it swings without turning). The collision is
``collision_core.simulate`` with e = 0 (the dart and the block move on together; the dart's
steel tip is drawn sunk in the block, under its face, the dart itself against the face, as
verify finds them: the block by its faces, the dart by its colour); momentum and kinetic energy
before and after as bars, the energy lost in grey; the core's verified derivation
``dart_and_block`` with the lesson's numbers put in V and into the fraction lost. With the
module's numbers the block rises only 4.41 mm (``swing_height``), so a second example swings it
visibly: a pellet into a heavier block, the collision slowed, then the pair's exact swing
(``collision_core.swing_run``: Jacobi elliptic functions, any amplitude) slowed less, to its
apex, which the frame track carries and verify reads against ``V^2/(2g)``; then the derivation
read backwards, ``v = ((m + M)/m) sqrt(2 g H)``, gives the pellet's speed back.

While the collision runs (a few hundredths of a second at most) the block is drawn on a level
line: in that time the strings would lift it by ``(V t)^2/(2 L)``, a small fraction of a pixel
at 1080p for both examples; the swing run that follows is exact. The stage's scale is at most
``SCALE``, less when long strings would reach above the title.

Render: ``manim -ql scenes/dart_and_block.py DartAndBlock``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from manim import DOWN, LEFT, UP, DashedLine, FadeIn, FadeOut, Line, Mobject, Polygon, VGroup

from collision_core import (
    Body,
    fractional_energy_loss,
    kinetic_energy,
    kinetic_energy_lost,
    perfectly_inelastic,
    simulate,
    swing_height,
    swing_run,
)
from collision_core.derivations import derivation, substitute
from collision_core.derivations import symbols as sym
from scenes.kit import theme
from scenes.kit.bars import TotalsChart
from scenes.kit.derive import WHOLE_PAGE, Area, Beat, as_given, play_pages, step_row
from scenes.kit.motion import DrawnBody
from scenes.kit.numbers import SIG_FIGS, fmt, marked, percent, quantity, relation, stated
from scenes.kit.params import ExpectedRun, LessonParams, SwingApex, param
from scenes.kit.two_ball import (
    APPROACH_VIDEO_S,
    LABEL_REACH,
    SLOWDOWNS,
    Collision,
    TwoBallScene,
    arrow_scale,
    choose_slowdown,
    mass_label,
    readout_charts,
    slowed_text,
)

__all__ = ["DartAndBlock", "DartAndBlockParams", "numeric_steps"]


@dataclass(frozen=True)
class DartAndBlockParams(LessonParams):
    """A dart of mass m at speed v sticks in a block of mass M hanging at rest from strings of
    length L; a pellet (pellet_m, pellet_v) into a block pellet_M swings visibly."""

    m: float = param("kg", "mass of the dart")
    v: float = param("m/s", "velocity of the dart before it hits the block")
    M: float = param("kg", "mass of the block, at rest")
    pellet_m: float = param("kg", "mass of the pellet of the second example")
    pellet_v: float = param("m/s", "velocity of the pellet before it hits its block")
    pellet_M: float = param("kg", "mass of the second example's block, at rest")
    L: float = param("m", "length of the strings the blocks hang from")
    g: float = param("m/s²", "gravitational acceleration")

    def __post_init__(self) -> None:
        for name in ("m", "M", "pellet_m", "pellet_M", "L", "g"):
            self.require_positive(name)
        self.require_meeting("v")
        self.require_meeting("pellet_v")

    def check_physics(self) -> None:
        from collision_core import perfectly_inelastic

        for dart, speed, block in (("m", "v", "M"), ("pellet_m", "pellet_v", "pellet_M")):
            V = perfectly_inelastic(getattr(self, dart), getattr(self, block),
                                    getattr(self, speed), 0.0)
            if 2.0 * self.g * self.L < V * V:
                raise self.fail(speed, f"small enough that the block swings no higher than its "
                                       f"strings' pivots (it would leave at {V!r} m/s, above "
                                       f"sqrt(2 g L) = {math.sqrt(2 * self.g * self.L)!r} m/s)")

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun("the dart sticking in the block", (self.m, self.M), (self.v, 0.0),
                            e=0.0),
                ExpectedRun("the pellet sticking in its block", (self.pellet_m, self.pellet_M),
                            (self.pellet_v, 0.0), e=0.0),
                ExpectedRun("the pellet's block swinging", (self.pellet_m, self.pellet_M),
                            (self.pellet_v, 0.0), e=0.0, gravity=self.g)]

    def swings(self) -> list[SwingApex]:
        return [SwingApex("the pellet's block", self.pellet_m, self.pellet_v, self.pellet_M,
                          self.g)]

    def claims(self) -> dict[str, bool]:
        """How much of the dart's kinetic energy the sticking loses."""
        from collision_core import fractional_energy_loss

        lost = float(fractional_energy_loss(self.m, self.M, self.v, 0.0, 0.0))
        return {"almost-all": lost >= 0.9, "about-half": 0.4 <= lost <= 0.6,
                "very-little": lost <= 0.1}


#: The question and the readouts start this far under the masses' labels.
UNDER_MASSES = 0.12
#: Scene units per metre on the stage (the strings' length and the swing must show), at most:
#: less when the strings would reach higher than BEAM_TOP.
SCALE = 3.6
#: The block's half-height (scene units); its half-width is the heavier body's drawn radius.
BLOCK_HALF_HEIGHT = 0.3
#: Where the blocks hang at rest (their centres): high enough that the readouts fit under
#: the masses, low enough that the velocity labels stay under the pace; the pivots' beam, its
#: top at most BEAM_TOP.
HANG_Y = 1.0
BEAM_HALF = 1.0
BEAM_TOP = theme.TITLE_BOTTOM - 0.25
#: The givens (the strings, g) top right, in rows this far apart, starting right of where the
#: block's velocity label ends; the pace top left. The masses' labels are lifted this much
#: nearer the bodies than the kit puts them, for the readouts' room.
GIVEN_LEFT = 2.5
GIVEN_Y = theme.SLOWED_Y - 0.06
ROW_STEP = 0.64
MASS_LIFT = 0.15
#: The dart starts no further left than its mass label allows (its left end this far inside
#: the frame).
LABEL_MARGIN = 0.1
#: The dart's steel tip ahead of its body (scene units, and how much of it starts inside the
#: body's edge), and its tail behind.
TIP = 0.3
TIP_INSET = 0.06
TIP_HALF = 0.07
TAIL = 0.22
STRING_STROKE = 3
#: Video seconds after the contact (the collision's pieces), and the swing's slowdown: the
#: smallest of SLOWDOWNS that makes the rise to the apex last this long on screen.
AFTER_VIDEO_S = 1.6
RISE_VIDEO_S = 1.5
#: The stage: where the darts and blocks stay (verify looks for them there only).
STAGE = (theme.FRAME_LEFT, HANG_Y - 0.9, theme.FRAME_RIGHT, theme.TITLE_BOTTOM - 0.3)
PAGE_GAP = 0.25
#: Keys of the numeric steps (numeric_steps) in the pages.
SPEED, LOST, RISE, BACK = ("V with numbers", "answer with numbers", "H with numbers",
                           "v from H with numbers")
PAGES = (
    (Beat((("momentum", "V"),),
          "Momentum: m v before, (m + M) V after, as they move together."),),
    (Beat((("K_i", "K_f"), ("K_f of K_i",)),
          "Kinetic energy before and after: put in V, only m / (m + M) of it is left."),),
)
#: The swing's derivation: energy in the swing gives H; read backwards, the speed (a page
#: each).
SWING_ROWS = ((("swing", "H"),), (("v from H",), (BACK,)))
SWING_CAPTION = "The strings do no work, so energy is conserved in the swing: H = V²/2g."


def numeric_steps(p: DartAndBlockParams) -> dict[str, Any]:
    """The lesson's numbers put into the derivation: V and the fraction lost (the dart), the
    rise of both blocks, and the pellet's speed back from its block's rise (checked steps)."""
    d = derivation("dart_and_block")
    given = {sym.m: as_given(p.m), sym.M: as_given(p.M)}
    g = as_given(p.g)
    V = perfectly_inelastic(p.m, p.M, p.v, 0.0)
    H_2 = swing_height(perfectly_inelastic(p.pellet_m, p.pellet_M, p.pellet_v, 0.0), p.g)
    return {
        SPEED: substitute(d.step("V"), {**given, sym.v: as_given(p.v)}, digits=SIG_FIGS,
                          key=SPEED),
        LOST: substitute(d.step("answer"), given, digits=SIG_FIGS, key=LOST),
        RISE: substitute(d.step("H"), {sym.V: V, sym.g: g}, digits=SIG_FIGS, key=RISE),
        BACK: substitute(d.step("v from H"), {sym.m: as_given(p.pellet_m),
                                              sym.M: as_given(p.pellet_M), sym.g: g,
                                              sym.H: H_2}, digits=SIG_FIGS, key=BACK),
    }


@dataclass(frozen=True)
class Hanging:
    """One example: its collision run (drawn on a level line), its swing run (from the end of
    the collision on), its drawing and pace."""

    collision: Collision
    swing: Any
    t_swing: float
    slowdown: float
    swing_slowdown: float
    rest_x: float
    bodies: tuple[DrawnBody, ...]
    hanging: tuple[DrawnBody, ...]


class DartAndBlock(TwoBallScene):
    """A dart into a block hanging at rest, and a pellet whose block swings up (lessons.toml)."""

    Params = DartAndBlockParams
    #: The pace shown, top left (it changes with each example's pace).
    _pace: Mobject

    def prepare(self) -> None:
        p = self.params
        self.scale = min(SCALE, (BEAM_TOP - HANG_Y - BLOCK_HALF_HEIGHT) / p.L)
        self.dart = self._example("dart", p.m, p.v, p.M)
        self.pellet = self._example("pellet", p.pellet_m, p.pellet_v, p.pellet_M)
        self.derivation = derivation("dart_and_block")
        self.numbers = numeric_steps(p)
        # As the bars add them: each body's kinetic energy.
        hit = self.dart.collision
        self.k_before = kinetic_energy(p.m, p.v)
        self.k_after = math.fsum(kinetic_energy(m, x) for m, x in zip((p.m, p.M), hit.v,
                                                                     strict=True))
        self.k_lost = kinetic_energy_lost(p.m, p.M, p.v, 0.0, 0.0)
        self.lost = fractional_energy_loss(p.m, p.M, p.v, 0.0, 0.0)
        self.rise = swing_height(hit.v[1], p.g)

    def _example(self, key: str, m: float, v: float, M: float) -> Hanging:
        """The collision of dart ``m`` at ``v`` with block ``M`` hanging at rest under the
        middle of the pivots' beam, and the swing after it."""
        p = self.params
        dart_r, block_r = theme.ball_radii(m, M)
        scale = self.scale
        r1, r2 = dart_r / scale, block_r / scale
        slowdown = choose_slowdown(v, scale=scale)
        # The dart starts APPROACH_VIDEO_S before the touch, or nearer if its mass label (left
        # of it) would leave the frame.
        touch_x = -(dart_r + block_r)
        reach = touch_x - (theme.FRAME_LEFT + LABEL_MARGIN
                           + mass_label("m", m).width - LABEL_REACH * dart_r)
        t_c = min(APPROACH_VIDEO_S / slowdown, reach / (v * scale))
        t_after = AFTER_VIDEO_S / slowdown
        # World x = 0 is the block's centre at rest, under the beam.
        bodies = [Body(m, -r2 - r1 - v * t_c, v, radius=r1, name="dart"),
                  Body(M, 0.0, 0.0, radius=r2, name="block")]
        run = simulate(bodies, restitution=0.0, t_end=t_c + t_after)
        origin = (0.0, HANG_Y, 0.0)
        drawn = (DrawnBody(name="dart", mass=m, radius=r1, colour=theme.BALL_COLOURS[0],
                           index=0, origin=origin, axis=(1.0, 0.0, 0.0), scale=scale),
                 DrawnBody(name="block", mass=M, radius=r2, colour=theme.BALL_COLOURS[1],
                           index=1, origin=origin, axis=(1.0, 0.0, 0.0), scale=scale,
                           shape="block", across=BLOCK_HALF_HEIGHT / scale))
        after = run.velocities([t_c + t_after])[0]
        collision = Collision(key=key, run=run, e=0.0, masses=(m, M), u=(v, 0.0),
                              v=(float(after[0]), float(after[1])),
                              t_contact=float(run.events[0].time), t_end=t_c + t_after,
                              slowdown=slowdown, origin_x=0.0, bodies=drawn, wall_x=None,
                              region=STAGE)
        # The swing starts at the sticking, at the bottom; it is shown from the end of the
        # collision on (the same instant), up to the apex and back to the bottom.
        at_touch = [Body(m, -r2 - r1, v, radius=r1, name="dart"),
                    Body(M, 0.0, 0.0, radius=r2, name="block")]
        probe = swing_run(at_touch, length=p.L, gravity=p.g)
        swing = swing_run(at_touch, length=p.L, gravity=p.g, t_end=probe.swing.period / 2)
        swing_slowdown = next((float(s) for s in SLOWDOWNS
                               if probe.swing.t_apex * s >= RISE_VIDEO_S), float(SLOWDOWNS[-1]))
        hanging = tuple(DrawnBody(name=b.name, mass=b.mass, radius=b.radius, colour=b.colour,
                                  index=b.index, origin=origin, axis=b.axis, scale=scale,
                                  shape=b.shape, across=b.across, hang=p.L,
                                  rest=float(at_touch[b.index].x))
                        for b in drawn)
        return Hanging(collision, swing, t_after, slowdown, swing_slowdown, 0.0, drawn, hanging)

    # -- drawing -----------------------------------------------------------------------------

    def _pivots(self, ex: Hanging) -> list[np.ndarray]:
        """Where the strings hang from: a string's length above the block's top corners at
        rest."""
        block = ex.bodies[1]
        half = block.radius_scene
        top = HANG_Y + BLOCK_HALF_HEIGHT + self.params.L * self.scale
        return [np.array([side * half, top, 0.0]) for side in (-1.0, 1.0)]

    def beam(self, ex: Hanging) -> VGroup:
        """The beam the strings hang from, hatched above."""
        top = self._pivots(ex)[0][1]
        beam = theme.floor(top, -BEAM_HALF, BEAM_HALF)
        beam.rotate(math.pi, axis=np.array([1.0, 0.0, 0.0]), about_point=np.array([0.0, top, 0.0]))
        return beam

    def strings(self, ex: Hanging, block: Mobject
                ) -> tuple[VGroup, Callable[[Mobject, float], None]]:
        """The two strings from the pivots to the block's top corners, redrawn as it moves."""
        pivots = self._pivots(ex)

        def draw(group: Mobject, _t: float) -> None:
            corner_y = block.get_top()[1]
            for line, pivot, x in zip(group, pivots, (block.get_left()[0], block.get_right()[0]),
                                      strict=True):
                line.put_start_and_end_on(pivot, np.array([x, corner_y, 0.0]))

        group = VGroup(*[Line(p, p + DOWN, color=theme.MUTED, stroke_width=STRING_STROKE)
                         for p in pivots])
        draw(group, 0.0)
        return group, draw

    def dart_parts(self, dart: Mobject, radius: float) -> list[tuple[Mobject, np.ndarray]]:
        """The dart's steel tip ahead of it (under the block it sinks into) and its tail
        behind, riding with it: ``(mobject, offset from the dart's centre)``."""
        tip = Polygon((0.0, TIP_HALF, 0.0), (0.0, -TIP_HALF, 0.0), (TIP, 0.0, 0.0),
                      stroke_width=0, fill_color=theme.MUTED, fill_opacity=1.0)
        tip_offset = np.array([radius - TIP_INSET + TIP / 2, 0.0, 0.0])
        tail = VGroup(*[Line((0.0, 0.0, 0.0), (-TAIL, side * TAIL * 0.7, 0.0), color=theme.MUTED,
                             stroke_width=STRING_STROKE) for side in (-1.0, 1.0)])
        tail_offset = np.array([-radius - TAIL / 2 + 0.02, 0.0, 0.0])
        out: list[tuple[Mobject, np.ndarray]] = [(tip, tip_offset), (tail, tail_offset)]
        for part, offset in out:
            part.move_to(dart.get_center() + offset)
        return out

    def drawn(self, ex: Hanging, bodies: Sequence[DrawnBody]) -> list[Mobject]:
        dart, block = bodies
        disc = theme.ball(dart.radius_scene, dart.colour)
        box = theme.block(block.radius_scene, 2 * BLOCK_HALF_HEIGHT, block.colour)
        # The block in front: the dart's tip sinks into it, under its face.
        box.set_z_index(1)
        return [disc, box]

    # -- the story ----------------------------------------------------------------------------

    def collide_part(self, ex: Hanging, *, intro: str, motion: str, after: str,
                     agree: str | None, names: tuple[str, str],
                     why: str | None = None) -> tuple[list[Mobject], Any]:
        """An example's collision: the hanging block and the dart, arrows and bars before, the
        sticking slowed, the velocity after (and the bars after, with ``agree``). With ``why``
        the lesson's question is asked before the sticking and answered after the bars."""
        c = ex.collision
        shown = self.drawn(ex, c.bodies)
        self.add_run(c.key, c.run, c.bodies, shown, slowdown=c.slowdown, region=c.region)
        parts = self.dart_parts(shown[0], c.bodies[0].radius_scene)
        strings, draw_strings = self.strings(ex, shown[1])
        masses = [(label.shift(UP * MASS_LIFT), offset + UP * MASS_LIFT)
                  for label, offset in self.mass_labels(c, shown, names=names)]
        per_mps = arrow_scale(*c.u, *c.v)
        before = self.velocity_arrows(c, shown, c.u, "u", per_mps, size=theme.SMALL,
                                      names=("v", None))
        everything = [strings, *shown, *(m for m, _ in parts), *(m for m, _ in masses)]
        self.play(*[FadeIn(m) for m in everything], run_time=1.0)
        self.say(intro)
        self.play(FadeIn(before), run_time=0.8)
        under = min(m.get_bottom()[1] for m, _ in masses) - UNDER_MASSES
        self.finish_caption()
        if why is not None:
            # Asked before the readouts come: it takes the band under the masses.
            self.ask(top=under)
        charts = readout_charts(c, lost=self.k_lost) if agree is not None else None
        if charts is not None:
            charts.shift(UP * (under - charts.get_top()[1]))
            self.play(*[FadeIn(m) for chart in charts for m in cast(TotalsChart, chart).first()],
                      run_time=0.8)
        self.play(FadeOut(before), run_time=0.5)
        riders = [(m, 0, off) for m, off in parts] + [(m, i, off) for i, (m, off)
                                                    in enumerate(masses)]
        self.advance(c.key, c.t_end, followers=riders, watchers=[(strings, draw_strings)],
                     subcaption=motion)
        self.finish_caption()
        arrows = self.velocity_arrows(c, shown, c.v, "v", per_mps, size=theme.SMALL,
                                      names=(None, "V"))
        self.narrate(FadeIn(arrows), caption=after)
        if charts is not None and agree is not None:
            totals = [cast(TotalsChart, chart) for chart in charts]
            after_parts: list[Mobject] = [m for chart in totals for m in chart.rows[1:]]
            after_parts += [chart.lost for chart in totals if chart.lost is not None]
            self.narrate(*[FadeIn(m) for m in after_parts], caption=agree, hold=0.5,
                         poster=True)
        if why is not None:
            self.reveal(why)
        out = [*everything, arrows, *([charts] if charts is not None else [])]
        return out, (shown, parts, masses, strings)

    def swing_part(self, ex: Hanging, drawn: Any, *, caption: str) -> list[Mobject]:
        """The pair swings: the collision's drawing handed over to the swing run (the same
        instant, the same place), then its exact swing up to the apex and back."""
        shown, parts, masses, strings = drawn
        c = ex.collision
        hanging = [m.copy() for m in shown]
        self.remove(*shown)
        self.add(*hanging)
        self.add_run(f"{c.key} swing", ex.swing, ex.hanging, hanging,
                     slowdown=ex.swing_slowdown, phys_t=ex.t_swing, region=STAGE)
        strings_2, draw = self.strings(ex, hanging[1])
        self.remove(strings)
        self.add(strings_2)
        pace = self.pace(ex.swing_slowdown)
        # The new pace once the old has gone: they are written in the same place.
        self.play(FadeOut(self._pace), run_time=0.3)
        self.play(FadeIn(pace), run_time=0.3)
        self._pace = pace
        riders = [(m, 0, off) for m, off in parts] + [(m, i, off) for i, (m, off)
                                                    in enumerate(masses)]
        self.advance(f"{c.key} swing", ex.swing.t_final, followers=riders,
                     watchers=[(strings_2, draw)], subcaption=caption)
        self.finish_caption()
        return [*hanging, strings_2]

    def apex_mark(self, ex: Hanging) -> VGroup:
        """Dashed lines at the block's top at rest and at the apex, and the height between."""
        block = ex.hanging[1]
        sw = ex.swing.swing
        apex = block.to_scene(block.rest + float(sw.displacement(sw.t_apex)))
        top, low = apex[1] + BLOCK_HALF_HEIGHT, HANG_Y + BLOCK_HALF_HEIGHT
        left, right = -block.radius_scene - 0.3, apex[0] + block.radius_scene + 0.3
        line = DashedLine((left, top, 0.0), (right, top, 0.0), color=theme.HIGHLIGHT,
                          stroke_width=3)
        rest = DashedLine((left, low, 0.0), (right, low, 0.0), color=theme.MUTED, stroke_width=2)
        label = theme.text(stated("H", sw.height, "length"), theme.SMALL, theme.HIGHLIGHT)
        # Left of the lines: the block swings right, the givens are top right.
        label.next_to(line, LEFT, buff=0.15)
        return VGroup(rest, line, label)

    def pace(self, slowdown: float) -> Mobject:
        """The pace, top left (the givens are right of the beam)."""
        pace = theme.slowed_label(slowed_text(slowdown))
        pace.move_to((theme.FRAME_LEFT, theme.SLOWED_Y, 0.0), aligned_edge=LEFT)
        return pace

    def given_labels(self, beam: Mobject) -> VGroup:
        """The strings' length and g, top right, in the pace's row and the next."""
        p = self.params
        labels = VGroup(theme.text(f"strings: {quantity(p.L, 'm', as_given=True)}",
                                   theme.SMALL, theme.MUTED),
                        theme.text(f"g = {quantity(p.g, 'acceleration', as_given=True)}",
                                   theme.SMALL, theme.MUTED))
        for n, label in enumerate(labels):
            label.move_to((GIVEN_LEFT, GIVEN_Y - n * ROW_STEP, 0.0), aligned_edge=LEFT)
        return labels

    def construct(self) -> None:
        p = self.params
        dart, pellet = self.dart, self.pellet
        hit = dart.collision
        s = hit.closing_scale
        V = hit.v[1]
        title = self.title_card()
        self._pace = self.pace(dart.slowdown)
        beam = self.beam(dart)
        strings_label = self.given_labels(beam)
        self.play(FadeIn(title), FadeIn(self._pace), FadeIn(beam), FadeIn(strings_label),
                  run_time=1.0)
        shown, drawn = self.collide_part(
            dart,
            intro=f"A {quantity(p.m, 'kg', as_given=True)} dart flies at "
                  f"{quantity(p.v, 'm/s', signed=True, as_given=True)} into a "
                  f"{quantity(p.M, 'kg', as_given=True)} block hanging from strings.",
            motion="The dart sticks in the block.",
            after=f"Together they move off slowly: {stated('V', V, 'm/s', signed=True, scale=s)}.",
            agree="Momentum is the same as before: look at the bars.",
            names=("m", "M"),
            why=f"The grey bar is the kinetic energy lost: {percent(self.lost)} of it.")
        self.play(*[FadeOut(m) for m in (*shown, beam, strings_label, self._pace)
                    if self.shows(m)], run_time=0.8)
        play_pages(self, self.derivation, PAGES, keep_last=False)
        # The answer with the numbers, checked against the collision's readouts.
        answer = step_row([self.derivation.step("answer")], width=WHOLE_PAGE.width)
        numbers = step_row([self.numbers[LOST]], width=WHOLE_PAGE.width)
        check = theme.lines([
            f"{stated('K before', self.k_before, 'J')},   "
            f"{stated('K after', self.k_after, 'J', scale=self.k_before)}:",
            f"{percent(self.lost)} of it lost"], theme.BODY)
        rise = step_row([self.derivation.step("H"), self.numbers[RISE]],
                        width=WHOLE_PAGE.width)
        page = VGroup(answer, numbers, check)
        page.arrange(DOWN, buff=PAGE_GAP)
        page.move_to(WHOLE_PAGE.centre)
        self.play(FadeIn(answer), run_time=0.6)
        self.narrate(FadeIn(numbers), FadeIn(check),
                     caption=f"So the fraction lost is M / (m + M): {percent(self.lost)} "
                             "here.")
        self.play(FadeOut(page), run_time=0.6)
        rise.move_to(WHOLE_PAGE.centre)
        self.narrate(FadeIn(rise), caption=f"It then swings up only "
                     f"{marked(self.rise * 1000, 'mm')}: too little to see.")
        self.play(FadeOut(rise), run_time=0.6)
        # The second example: a pellet swings its block up visibly.
        pace = self.pace(pellet.slowdown)
        self.play(FadeIn(pace), FadeIn(beam), FadeIn(strings_label), run_time=0.5)
        self._pace = pace
        V_2, s_2 = pellet.collision.v[1], pellet.collision.closing_scale
        shown, drawn = self.collide_part(
            pellet,
            intro=f"A {quantity(p.pellet_m, 'kg', as_given=True)} pellet fired at "
                  f"{quantity(p.pellet_v, 'm/s', signed=True, as_given=True)} into a "
                  f"{quantity(p.pellet_M, 'kg', as_given=True)} block swings it higher.",
            motion="It sticks.",
            after=f"Together: {stated('V', V_2, 'm/s', signed=True, scale=s_2)}.",
            agree=None, names=("m", "M"))
        arrows = shown[-1]
        self.play(FadeOut(arrows), run_time=0.4)
        sw = pellet.swing.swing
        swinging = self.swing_part(
            pellet, drawn,
            caption=f"It swings up, the strings reaching {relation(math.degrees(sw.amplitude))} "
                    f"{fmt(math.degrees(sw.amplitude))}° from the vertical.")
        mark = self.apex_mark(pellet)
        self.narrate(FadeIn(mark), caption=f"The height it rises to: "
                                           f"{stated('H', sw.height, 'm')}.")
        self.play(*[FadeOut(m) for m in (*swinging, *(m for m, _ in drawn[1]),
                                         *(m for m, _ in drawn[2]), mark, beam, strings_label,
                                         self._pace)],
                  run_time=0.6)
        area = Area(left=WHOLE_PAGE.left, top=WHOLE_PAGE.top, bottom=WHOLE_PAGE.bottom,
                    width=WHOLE_PAGE.width)
        speed = marked(float(self.numbers[BACK].value), "m/s")
        pages = ((Beat(SWING_ROWS[0], SWING_CAPTION),),
                 (Beat(SWING_ROWS[1], f"Read backwards, the height gives the pellet's speed: "
                                      f"{speed}."),))
        play_pages(self, self.derivation, pages, area=area, extra=self.numbers, keep_last=False)
        takeaway = theme.lines(["A ballistic pendulum: momentum is",
                                "conserved in the sticking, energy in",
                                "the swing: the height gives the speed."])
        takeaway.move_to(WHOLE_PAGE.centre)
        self.narrate(FadeIn(takeaway),
                     caption="A ballistic pendulum: momentum is conserved in the sticking, "
                             "energy in the swing.",
                     hold=1.0)
