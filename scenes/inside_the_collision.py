"""InsideTheCollision: what happens during a collision (the module's sections 5-7), slowed down.

A collision is a short-time event in which bodies interact and change each other's motion.
Two trolleys meet, the first with a spring bumper; the contact (``collision_core.contact_run``:
free flight, a spring and dashpot between the surfaces in closed form, free flight again) is
slowed down until it lasts seconds, and the screen says by how much. While the bumper squeezes
and springs back, three readouts follow the same physical time frame by frame: the forces on
the two trolleys against time, mirror images whose shaded areas are the equal and opposite
impulses; each trolley's momentum and their sum, which stays flat; and the energy, kinetic,
stored in the spring and turned into heat. Three kinds of collision, as the module names them:
perfectly elastic (e = 1: all the kinetic energy comes back), inelastic (0 < e < 1: part of
it, the rest heat and sound; the bumper still holds a little when they part, which it gives up
as heat as it springs back), and perfectly inelastic (the trolleys stick: ``simulate`` with
e = 0, a latch that a dashpot cannot be).

Every number comes from ``contact``, ``contact_run``, ``collide`` and ``simulate``; the
trolleys' motion during the contact is in the frame track, so ``collision-lessons verify``
checks the squeeze against the pixels.

Render: ``manim -ql scenes/inside_the_collision.py InsideTheCollision``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from manim import DOWN, LEFT, RIGHT, UP, FadeIn, FadeOut, Line, Mobject, Rectangle, VGroup, VMobject

from collision_core import (
    Body,
    ContactRun,
    collide,
    contact_run,
    kinetic_energy,
    momentum,
    simulate,
)
from scenes.kit import theme
from scenes.kit.motion import DrawnBody
from scenes.kit.numbers import fmt, given, marked, quantity, stated
from scenes.kit.params import ExpectedRun, HeadOnParams, param
from scenes.kit.plot import PlotAxes
from scenes.kit.two_ball import SLOWDOWNS, Collision, TwoBallScene, slowed_text

__all__ = ["InsideTheCollision", "InsideTheCollisionParams"]


@dataclass(frozen=True)
class InsideTheCollisionParams(HeadOnParams):
    """Trolley 1 (with the spring bumper) catches up trolley 2; the bumper's spring constant k,
    and the coefficient of restitution e of the second, inelastic, bumper."""

    collision = "the elastic contact"

    k: float = param("N/m", "spring constant of the bumper")
    e: float = param("", "coefficient of restitution of the inelastic bumper")

    def __post_init__(self) -> None:
        super().__post_init__()
        self.require_positive("k")
        self.require_number("e")

    def check_physics(self) -> None:
        from collision_core.spring_dashpot import RESTITUTION_MIN

        e = self.e
        if not RESTITUTION_MIN <= e < 1.0:
            raise self.fail("e", f"in [{RESTITUTION_MIN:.4f}, 1) (an inelastic bumper: a spring "
                                 "and dashpot give no e below exp(-2), and e = 1 is the first "
                                 "contact)")

    def claims(self) -> dict[str, bool]:
        """Which trolley pushes the other harder during the contact: the impulses, each the
        change of a trolley's momentum."""
        from collision_core import collide, impulse

        v1, v2 = collide(self.m1, self.m2, self.u1, self.u2)
        on_1, on_2 = abs(impulse(self.m1, self.u1, v1)), abs(impulse(self.m2, self.u2, v2))
        same = abs(on_1 - on_2) <= 1e-9 * max(on_1, on_2)
        return {"trolley-1": on_2 > on_1 and not same, "trolley-2": on_1 > on_2 and not same,
                "equally": same}

    def expected_runs(self) -> list[ExpectedRun]:
        masses, velocities = (self.m1, self.m2), (self.u1, self.u2)
        return [ExpectedRun(self.collision, masses, velocities, e=1.0, stiffness=self.k),
                ExpectedRun("the inelastic contact", masses, velocities, e=self.e,
                            stiffness=self.k),
                ExpectedRun("the trolleys sticking", masses, velocities, e=0.0)]


#: The contact is slowed by the smallest factor of SLOWDOWNS that makes it last this long.
CONTACT_VIDEO_S = 2.0
#: Video seconds of motion before the touch and after the parting.
APPROACH_VIDEO_S = 2.0
AFTER_VIDEO_S = 2.0
#: The bumper's length drawn (scene units), and the share of it the elastic contact squeezes
#: (it sets the scene's metres: the squeeze must be seen).
BUMPER = 0.75
SQUEEZE_SHARE = 0.55
#: The trolleys: half their height, and the rail through their centres (low enough that the
#: velocity labels stay under the row of the bumper and the pace, high enough that the masses
#: stay over the readouts).
HALF_HEIGHT = 0.35
RAIL_Y = 1.2
#: The longest velocity arrow (scene units), and the gap between a trolley and its mass.
ARROW_LONGEST = 1.6
MASS_GAP = 0.1
#: The rectangle the trolleys stay in (verify looks for them there only).
STAGE = (theme.FRAME_LEFT, RAIL_Y - 1.0, theme.FRAME_RIGHT, RAIL_Y + 0.75)
#: The bumper's coils: how many, and how far they reach across its line (of HALF_HEIGHT).
COILS = 6
COIL_REACH = 0.6
SPRING_STROKE = 4
#: The readouts under the stage: their top, their bottom (above the player's band), and the
#: height of a row of small text in them (headers, the curves' names, the totals).
PANEL_TOP = 0.12
PANEL_BOTTOM = theme.CAPTION_SAFE_Y + 0.05
ROW = 0.6
#: The force graph (left: its force labels left of it, the contact's time right of its end),
#: the momentum bars (middle: the total's bar apart, for its longer name), the energy column
#: (right, its parts named right of it).
GRAPH_LEFT, GRAPH_WIDTH = -5.1, 2.75
BAR_XS, BAR_WIDTH = (0.95, 1.6, 2.85), 0.45
ENERGY_LEFT, ENERGY_WIDTH = 4.0, 0.6
FILL_OPACITY = 0.45
CURVE_STROKE = 5
CURVE_SAMPLES = 90
LABEL_GAP = 0.08
#: Between the energy parts' names, stacked.
NAME_GAP = 0.06
#: The impulses written in the force areas: at this share of the elastic peak force, and
#: ending at least this far left of the axis' end.
IMPULSE_HEIGHT = 0.36
IMPULSE_MARGIN = 0.15
#: The bumper's row, top left (the pace is top right): between its k and what it does.
BUMPER_WORDS_GAP = 0.4
#: The largest squeeze is written where the velocity labels were, centred over the rail.
SQUEEZE_Y = RAIL_Y + HALF_HEIGHT + 0.65


def _spring(x0: float, x1: float, y: float) -> VMobject:
    """A bumper's spring from ``x0`` (the trolley's face) to ``x1`` (its tip) at height ``y``:
    straight ends and ``COILS`` zigzags between (it squeezes as x1 comes nearer)."""
    length = x1 - x0
    lead = 0.12 * length
    xs = np.linspace(x0 + lead, x1 - lead, 2 * COILS + 1)
    reach = COIL_REACH * HALF_HEIGHT
    ys = [y] + [y + (reach if k % 2 else -reach) for k in range(1, 2 * COILS)] + [y]
    points = [(x0, y, 0.0), *[(x, yy, 0.0) for x, yy in zip(xs, ys, strict=True)], (x1, y, 0.0)]
    spring = VMobject(stroke_color=theme.MUTED, stroke_width=SPRING_STROKE)
    spring.set_points_as_corners(np.array(points))
    return spring


@dataclass(frozen=True)
class Energy:
    """The energy of a run at one time: kinetic, stored in the bumper's spring, heat (J)."""

    kinetic: float
    stored: float
    heat: float


class InsideTheCollision(TwoBallScene):
    """Two trolleys meet through a spring bumper, slowed down (lessons.toml)."""

    Params = InsideTheCollisionParams

    def prepare(self) -> None:
        p = self.params
        self.radii = theme.ball_radii(p.m1, p.m2)
        runs: dict[str, Any] = {}
        # The scene's metres: the elastic contact squeezes SQUEEZE_SHARE of the drawn bumper.
        probe = contact_run(self._bodies(1.0, 0.0, 0.0), stiffness=p.k)
        self.scale = SQUEEZE_SHARE * BUMPER / probe.contact.max_overlap
        self.slowdown = next((float(s) for s in SLOWDOWNS
                              if probe.contact.duration * s >= CONTACT_VIDEO_S),
                             float(SLOWDOWNS[-1]))
        self.t_touch = APPROACH_VIDEO_S / self.slowdown
        after = AFTER_VIDEO_S / self.slowdown
        # World x = 0 is where the bumper first touches trolley 2.
        bodies = self._bodies(self.scale, -p.u1 * self.t_touch, -p.u2 * self.t_touch)
        for key, e in (("elastic", 1.0), ("inelastic", p.e)):
            probe = contact_run(bodies, stiffness=p.k, restitution=e)
            runs[key] = contact_run(bodies, stiffness=p.k, restitution=e,
                                    t_end=probe.t_part + after)
        runs["stick"] = simulate(bodies, restitution=0.0, t_end=self.t_touch + after)
        self.runs: dict[str, Any] = runs
        self.contacts = {k: runs[k].contact for k in ("elastic", "inelastic")}
        self.E0 = kinetic_energy(p.m1, p.u1) + kinetic_energy(p.m2, p.u2)
        self.P0 = momentum(p.m1, p.u1) + momentum(p.m2, p.u2)
        # Where the contact point is drawn: the motion of the elastic run centred on the rail.
        x = runs["elastic"].positions(np.linspace(0.0, runs["elastic"].t_final, 61))
        r = [b.radius for b in bodies]
        lo, hi = float(np.min(x[:, 0] - r[0])), float(np.max(x[:, 1] + r[1]))
        self.origin_x = -self.scale * (lo + hi) / 2
        self.collisions = {key: self._collision(key, run) for key, run in runs.items()}
        c = self.contacts["elastic"]
        self.f_top = float(c.force(c.t_max_overlap))
        # The force axis reaches the larger peak of the two contacts (a dashpot's push can
        # peak above the spring's); a row for each curve's name above and below it.
        peak = max(float(np.max(k.force(np.linspace(0.0, k.duration, CURVE_SAMPLES))))
                   for k in self.contacts.values())
        peak = max(peak, self.f_top)
        bottom = PANEL_BOTTOM + ROW
        self.graph = PlotAxes(0.0, c.duration, -peak, peak, GRAPH_LEFT, bottom, GRAPH_WIDTH,
                              PANEL_TOP - ROW - bottom)
        # Momentum bars: the axis covers every share and total of every run.
        shares = [self.P0, 0.0]
        for run in runs.values():
            v = run.velocities(np.linspace(0.0, run.t_final, 61))
            shares += [*(p.m1 * v[:, 0]), *(p.m2 * v[:, 1])]
        self.p_lo, self.p_hi = min(shares), max(shares)

    def _bodies(self, scale: float, x1: float, x2: float) -> list[Body]:
        """The trolleys at scene scale ``scale``: trolley 1's radius reaches its bumper's tip.
        ``x1, x2`` shift them (world x = 0 is where the bumper touches trolley 2)."""
        p = self.params
        r1 = (self.radii[0] + BUMPER) / scale
        r2 = self.radii[1] / scale
        return [Body(p.m1, -r1 + x1, p.u1, radius=r1, name="trolley 1"),
                Body(p.m2, r2 + x2, p.u2, radius=r2, name="trolley 2")]

    def _collision(self, key: str, run: Any) -> Collision:
        p, s = self.params, self.scale
        e = 1.0 if key == "elastic" else p.e if key == "inelastic" else 0.0
        origin = (self.origin_x, RAIL_Y, 0.0)
        tracked = tuple(
            DrawnBody(name=f"trolley {i + 1}", mass=m, radius=run.bodies[i].radius,
                      colour=theme.BALL_COLOURS[i], index=i, origin=origin,
                      axis=(1.0, 0.0, 0.0), scale=s, shape="block", across=HALF_HEIGHT / s,
                      bumper=BUMPER / s if i == 0 else 0.0)
            for i, m in enumerate((p.m1, p.m2)))
        v = run.velocities([run.t_final])[0]
        return Collision(key=key, run=run, e=e, masses=(p.m1, p.m2), u=(p.u1, p.u2),
                         v=(float(v[0]), float(v[1])), t_contact=float(run.events[0].time),
                         t_end=run.t_final, slowdown=self.slowdown, origin_x=self.origin_x,
                         bodies=tracked, wall_x=None, region=STAGE)

    # -- what the readouts show at time t -----------------------------------------------------

    def energy(self, key: str, t: float) -> Energy:
        """Kinetic energy, energy stored in the bumper's spring and heat so far, at ``t``."""
        run = self.runs[key]
        p = self.params
        if not isinstance(run, ContactRun):  # the trolleys that stick: a loss in an instant
            v = run.velocities([t])[0]
            kinetic = kinetic_energy(p.m1, float(v[0])) + kinetic_energy(p.m2, float(v[1]))
            return Energy(kinetic, 0.0, max(self.E0 - kinetic, 0.0))
        c = run.contact
        if t <= run.t_part:
            kinetic, stored, heat = (float(x) for x in c.energies(run.contact_time([t])[0]))
            return Energy(kinetic, stored, heat)
        # Parted: the bumper gives up what it still holds through its own dashpot.
        squeeze = float(run.squeeze([t])[0])
        stored = 0.5 * c.stiffness * squeeze * squeeze
        kinetic = kinetic_energy(p.m1, c.v1) + kinetic_energy(p.m2, c.v2)
        return Energy(kinetic, stored, max(self.E0 - kinetic - stored, 0.0))

    # -- drawing ----------------------------------------------------------------------------

    def trolleys(self, c: Collision) -> list[Mobject]:
        """Trolley 1 (block, a bumper at each end, and an invisible frame as long as its
        physics, so that it is placed by its centre) and trolley 2; registered as the run."""
        first, second = c.bodies
        half = first.face * first.scale
        block = theme.block(half, 2 * HALF_HEIGHT, first.colour)
        reach = first.radius_scene
        frame = Rectangle(width=2 * reach, height=2 * HALF_HEIGHT, stroke_width=0,
                          fill_opacity=0.0)
        left = _spring(-half, -reach, 0.0)
        right = _spring(half, reach, 0.0)
        one = VGroup(frame, left, right, block)
        two = theme.block(second.radius_scene, 2 * HALF_HEIGHT, second.colour)
        drawn: list[Mobject] = [one, two]
        self.add_run(c.key, c.run, c.bodies, drawn, slowdown=c.slowdown, region=c.region)
        self._bumper = right
        return drawn

    def masses_of(self, c: Collision, drawn: Sequence[Mobject]
                  ) -> list[tuple[Mobject, np.ndarray]]:
        """Each trolley's mass under it, in one row: trolley 1's ending under its front face,
        trolley 2's starting under its back face, so they never overlap (the faces never
        meet: the bumper is between them)."""
        out: list[tuple[Mobject, np.ndarray]] = []
        for i, (body, trolley) in enumerate(zip(c.bodies, drawn, strict=True)):
            label = theme.text(stated(f"m{'₁₂'[i]}", body.mass, "mass"), theme.SMALL)
            side = (1.0 if i == 0 else -1.0) * (body.face * body.scale - label.width / 2)
            offset = np.array([side, -HALF_HEIGHT - MASS_GAP - label.height / 2, 0.0])
            label.move_to(trolley.get_center() + offset)
            out.append((label, offset))
        return out

    def arrows(self, c: Collision, drawn: Sequence[Mobject], velocities: Sequence[float],
               letter: str, names: Sequence[str | None] | None = None) -> VGroup:
        """Velocity arrows above the trolleys, the fastest of the lesson ``ARROW_LONGEST``."""
        fastest = max(abs(x) for run in self.collisions.values() for x in (*run.u, *run.v))
        return self.velocity_arrows(c, drawn, velocities, letter, ARROW_LONGEST / fastest,
                                    size=theme.SMALL, names=names)

    def squeezed(self, c: Collision) -> Callable[[Mobject, float], None]:
        """Redraw trolley 1's front bumper for time ``t``: from its face to its tip, the tip
        ``squeeze(t)`` short of its length (touching trolley 2 during the contact)."""
        run, first = c.run, c.bodies[0]

        def draw(spring: Mobject, t: float) -> None:
            squeeze = float(run.squeeze([t])[0]) if isinstance(run, ContactRun) else 0.0
            centre = first.to_scene(float(run.positions([t])[0][0]))
            face = centre[0] + first.face * first.scale
            tip = centre[0] + first.radius_scene - squeeze * first.scale
            spring.become(_spring(face, tip, centre[1]))
        return draw

    def force_graph(self) -> VGroup:
        """The axes of the force graph: time along the middle, force up and down."""
        g = self.graph
        c = self.contacts["elastic"]
        zero_left, zero_right = g.point(0.0, 0.0), g.point(g.x_max, 0.0)
        axis = Line(zero_left, zero_right, color=theme.MUTED, stroke_width=3)
        vertical = Line(g.point(0.0, g.y_min), g.point(0.0, g.y_max), color=theme.MUTED,
                        stroke_width=3)
        parts = VGroup(axis, vertical)
        for f in (self.f_top, -self.f_top):
            y = g.point(0.0, f)
            tick = Line(y, y + LEFT * 0.1, color=theme.MUTED, stroke_width=3)
            label = theme.text(fmt(f), theme.SMALL, theme.MUTED)
            label.next_to(tick, LEFT, buff=0.08)
            parts.add(tick, label)
        # The time axis ends where the elastic contact does: its time written there.
        end = g.point(c.duration, 0.0)
        tick = Line(end + DOWN * 0.06, end + UP * 0.06, color=theme.MUTED, stroke_width=3)
        label = theme.text(marked(c.duration, "s"), theme.SMALL, theme.MUTED)
        label.next_to(tick, RIGHT, buff=0.1)
        parts.add(tick, label)
        return parts

    def force_curves(self, key: str) -> tuple[VGroup, Callable[[Mobject, float], None]]:
        """F₂₁ (on trolley 2, forwards) and F₁₂ (on trolley 1, backwards), and the areas under
        them, drawn up to the time each frame shows."""
        run, g = self.runs[key], self.graph
        colours = theme.BALL_SHARE_COLOURS
        group = VGroup(*[VMobject(stroke_width=0, fill_color=colours[k], fill_opacity=FILL_OPACITY)
                         for k in (1, 0)],
                       *[VMobject(stroke_color=colours[k], stroke_width=CURVE_STROKE)
                         for k in (1, 0)])

        def draw(curves: Mobject, t: float) -> None:
            tc = float(run.contact_time([t])[0])
            tau = np.linspace(0.0, tc, CURVE_SAMPLES) if tc > 0 else np.zeros(2)
            force = run.contact.force(tau)
            for k, sign in enumerate((1.0, -1.0)):
                line = g.point(tau, sign * force)
                base = g.point(tau[::-1], np.zeros_like(tau))
                curves[k].set_points_as_corners(np.vstack([line, base, line[:1]]))
                curves[k + 2].set_points_as_corners(line)

        draw(group, 0.0)
        return group, draw

    def momentum_bars(self, key: str) -> tuple[VGroup, VGroup, Callable[[Mobject, float], None]]:
        """p₁, p₂ and their total as bars from zero; their names under them."""
        p, run = self.params, self.runs[key]
        # A row for the header, one for the total over the bars, one for the names under them.
        top, bottom = PANEL_TOP - 2 * ROW - LABEL_GAP, PANEL_BOTTOM + ROW
        per = (top - bottom) / (self.p_hi - self.p_lo)
        zero_y = bottom - self.p_lo * per
        xs = BAR_XS
        colours = (*theme.BALL_SHARE_COLOURS, theme.HIGHLIGHT)
        bars = VGroup(*[Rectangle(width=BAR_WIDTH, height=0.01, stroke_width=0, fill_color=col,
                                  fill_opacity=1.0) for col in colours])

        def draw(group: Mobject, t: float) -> None:
            v = run.velocities([t])[0]
            values = (momentum(p.m1, float(v[0])), momentum(p.m2, float(v[1])))
            for bar, x, value in zip(group, xs, (*values, math.fsum(values)), strict=True):
                height = max(abs(value) * per, 1e-3)
                bar.stretch_to_fit_height(height)
                bar.move_to((x + BAR_WIDTH / 2, zero_y + math.copysign(height / 2, value), 0.0))

        zero = Line((xs[0] - 0.1, zero_y, 0.0), (xs[-1] + BAR_WIDTH + 0.1, zero_y, 0.0),
                    color=theme.MUTED, stroke_width=2)
        names = VGroup(*[theme.text(n, theme.SMALL, theme.MUTED) for n in ("p₁", "p₂", "total")])
        for name, x in zip(names, xs, strict=True):
            name.move_to((x + BAR_WIDTH / 2, PANEL_BOTTOM, 0.0), aligned_edge=DOWN)
        right = xs[2] + BAR_WIDTH
        header = theme.text("momentum", theme.SMALL, theme.MUTED)
        header.move_to((right, PANEL_TOP, 0.0), aligned_edge=UP + RIGHT)
        # The total is the same at every instant: written once, over the bars, ending over its
        # own bar.
        total = theme.text(marked(self.P0, "momentum", signed=True), theme.SMALL,
                           theme.HIGHLIGHT)
        total.move_to((right, zero_y + self.p_hi * per + LABEL_GAP, 0.0),
                      aligned_edge=DOWN + RIGHT)
        draw(bars, 0.0)
        return bars, VGroup(zero, names, header, total), draw

    def energy_column(self, key: str) -> tuple[VGroup, VGroup, Callable[[Mobject, float], None]]:
        """The energy at the start as one column: kinetic at the bottom, stored in the spring
        over it, heat on top; their names beside it."""
        # The parts' names stacked beside the column, as tall as it; the energy in all over it,
        # under the header.
        names = VGroup(*[theme.text(word, theme.SMALL, colour)
                         for word, colour in (("kinetic", theme.HIGHLIGHT),
                                              ("spring", theme.LIMIT), ("heat", theme.MUTED))])
        names.arrange(UP, buff=NAME_GAP, aligned_edge=LEFT)
        names.move_to((ENERGY_LEFT + ENERGY_WIDTH + 0.15, PANEL_BOTTOM, 0.0),
                      aligned_edge=DOWN + LEFT)
        top, bottom = names.get_top()[1], PANEL_BOTTOM
        per = (top - bottom) / self.E0
        colours = (theme.HIGHLIGHT, theme.LIMIT, theme.LOST)
        parts = VGroup(*[Rectangle(width=ENERGY_WIDTH, height=0.01, stroke_width=0,
                                   fill_color=col, fill_opacity=1.0) for col in colours])
        x = ENERGY_LEFT + ENERGY_WIDTH / 2

        def draw(group: Mobject, t: float) -> None:
            e = self.energy(key, t)
            y = bottom
            for part, value in zip(group, (e.kinetic, e.stored, e.heat), strict=True):
                height = max(value * per, 1e-3)
                part.stretch_to_fit_height(height)
                part.move_to((x, y + height / 2, 0.0))
                y += value * per

        header = theme.text("energy", theme.SMALL, theme.MUTED)
        header.move_to((ENERGY_LEFT, PANEL_TOP, 0.0), aligned_edge=UP + LEFT)
        total = theme.text(marked(self.E0, "J"), theme.SMALL, theme.MUTED)
        total.move_to((ENERGY_LEFT, top + NAME_GAP, 0.0), aligned_edge=DOWN + LEFT)
        draw(parts, 0.0)
        return parts, VGroup(names, header, total), draw

    # -- the story ----------------------------------------------------------------------------

    def contact_part(self, key: str, *, motion: str, readouts: Sequence[tuple[Mobject, Any]],
                     graph: bool, names: Sequence[str | None] | None = None) -> list[Mobject]:
        """One run: the trolleys (and velocity arrows before), the slowed motion with the
        readouts following it, the velocities after. Returns what it put on the stage."""
        c = self.collisions[key]
        shown = self.trolleys(c)
        masses = self.masses_of(c, shown)
        self.play(*[FadeIn(m) for m in (*shown, *(m for m, _ in masses))], run_time=0.8)
        watchers = [(self._bumper, self.squeezed(c)), *readouts]
        curves = None
        if graph:
            curves, draw = self.force_curves(key)
            self.add(curves)
            watchers.append((curves, draw))
        self.advance(key, c.t_end, followers=[(m, i, off) for i, (m, off) in enumerate(masses)],
                     watchers=watchers, subcaption=motion)
        self.finish_caption()
        arrows = self.arrows(c, shown, c.v, "v", names)
        self.play(FadeIn(arrows), run_time=0.6)
        extra = [curves] if curves is not None else []
        return [*shown, *(m for m, _ in masses), arrows, *extra]

    def construct(self) -> None:
        p = self.params
        first = self.collisions["elastic"]
        elastic = self.contacts["elastic"]
        bumper = self.bumper_text(1.0)
        self.play(FadeIn(self.title_card()), FadeIn(theme.slowed_label(slowed_text(
            self.slowdown))), FadeIn(bumper), run_time=1.0)
        # The elastic contact, with the trolleys at the start and their velocities before.
        c = first
        drawn = self.trolleys(c)
        masses = self.masses_of(c, drawn)
        before = self.arrows(c, drawn, c.u, "u")
        axes = self.force_graph()
        bars, bar_parts, draw_bars = self.momentum_bars("elastic")
        column, column_parts, draw_column = self.energy_column("elastic")
        self._panels = (bar_parts, column_parts)
        self.narrate(*[FadeIn(m) for m in (theme.rail(RAIL_Y), *drawn, *(m for m, _ in masses))],
                     run_time=1.0,
                     caption="A collision is a short event in which bodies push on each other "
                             "and change each other's motion.")
        self.narrate(FadeIn(before), caption=f"A {quantity(p.m1, 'kg', as_given=True)} trolley "
                     f"with a spring bumper moves at "
                     f"{quantity(p.u1, 'm/s', signed=True, as_given=True)} towards a "
                     f"{quantity(p.m2, 'kg', as_given=True)} trolley {self._second()}.")
        self.ask(top=PANEL_TOP)
        self.play(FadeOut(before), *[FadeIn(m) for m in (axes, bars, bar_parts, column,
                                                          column_parts)], run_time=0.8)
        curves, draw_curves = self.force_curves("elastic")
        self.add(curves)
        video_s = elastic.duration * self.slowdown
        self.advance("elastic", c.t_end,
                     followers=[(m, i, off) for i, (m, off) in enumerate(masses)],
                     watchers=[(self._bumper, self.squeezed(c)), (curves, draw_curves),
                               (bars, draw_bars), (column, draw_column)],
                     subcaption=f"The contact lasts only {marked(elastic.duration, 's')}. "
                                f"Slowed {given(self.slowdown)} times, it lasts "
                                f"{marked(video_s, 's')} here.")
        self.finish_caption()
        after = self.arrows(c, drawn, c.v, "v")
        squeeze = theme.text(f"largest squeeze {marked(elastic.max_overlap * 100, 'cm')}",
                             theme.SMALL, theme.MUTED)
        squeeze.move_to((0.0, SQUEEZE_Y, 0.0))
        names = self._force_names()
        self.narrate(FadeIn(after), FadeIn(names),
                     caption="Look at the two force curves: they are mirror images.")
        self.reveal("At every instant the trolleys push each other equally and oppositely, "
                    "F₁₂ = −F₂₁, whichever is heavier or moving.")
        areas = self._impulses("elastic")
        self.narrate(FadeIn(areas), caption="The areas under them, the impulses, are equal and "
                     "opposite, so the total momentum stays "
                     f"{marked(self.P0, 'momentum')} all through.", poster=True)
        stored = self.energy("elastic", self.runs["elastic"].t_touch
                             + elastic.t_max_overlap).stored
        # The squeeze is written where the velocities after were: they go first.
        self.play(FadeOut(after), run_time=0.4)
        self.narrate(FadeIn(squeeze),
                     caption=f"The kinetic energy dips: at the largest squeeze "
                             f"{marked(stored, 'J')} is in the spring. It all comes back: "
                             "a perfectly elastic collision.")
        # The inelastic bumper: what the bumper does changes once the old words have gone
        # (its k stays).
        inelastic_bumper = self.bumper_text(p.e)
        self.play(*[FadeOut(m) for m in (*drawn, *(m for m, _ in masses), squeeze, curves,
                                         areas, bars, column, bumper[1])], run_time=0.6)
        self.remove(bumper[0])
        self.add(inelastic_bumper[0])
        self.play(FadeIn(inelastic_bumper[1]), run_time=0.4)
        c = self.collisions["inelastic"]
        bars, _, draw_bars = self.momentum_bars("inelastic")
        column, _, draw_column = self.energy_column("inelastic")
        self.add(bars, column)
        shown = self.contact_part(
            "inelastic", graph=True, readouts=[(bars, draw_bars), (column, draw_column)],
            motion="Now a bumper that loses energy. The total momentum still "
                   f"stays {marked(self.P0, 'momentum')}.")
        kept = self.energy("inelastic", c.t_end).kinetic
        self.narrate(FadeIn(self._impulses("inelastic")),
                     caption=f"Only {marked(kept, 'J')} of the {marked(self.E0, 'J')} comes "
                             "back as kinetic energy: an inelastic collision. The rest becomes "
                             "heat and sound.")
        left = self.energy("inelastic", self.runs["inelastic"].t_part).stored
        self.narrate(caption=f"As they part, the bumper still holds {marked(left, 'J')}. "
                             "Springing back, it loses that as heat too.")
        # Sticking: a latch, not a spring.
        latch = self.bumper_text(0.0)
        self.play(*[FadeOut(m) for m in (*shown, bars, column, axes, names, self._last_areas,
                                         inelastic_bumper[1])], run_time=0.6)
        self.remove(inelastic_bumper[0])
        self.add(latch[0])
        self.play(FadeIn(latch[1]), run_time=0.4)
        bars, _, draw_bars = self.momentum_bars("stick")
        column, _, draw_column = self.energy_column("stick")
        self.add(bars, column)
        c = self.collisions["stick"]
        V = collide(p.m1, p.m2, p.u1, p.u2, 0.0)[1]
        shown = self.contact_part(
            "stick", graph=False, readouts=[(bars, draw_bars), (column, draw_column)],
            names=(None, "V"),
            motion=f"With a latch they stick, and move on together at "
                   f"{marked(V, 'm/s', signed=True, scale=c.closing_scale)}: a perfectly "
                   "inelastic collision.")
        takeaway = theme.lines(["The forces are equal and opposite:",
                                "momentum is always conserved.",
                                "Kinetic energy: only if perfectly elastic."], theme.BODY)
        takeaway.move_to((0.0, PANEL_TOP, 0.0), aligned_edge=UP)
        self.play(*[FadeOut(m) for m in (bars, column, *self._panels)], run_time=0.6)
        self.narrate(FadeIn(takeaway),
                     caption="In every collision the total momentum is conserved. Kinetic "
                             "energy is conserved only in a perfectly elastic one.", hold=1.0)

    def _second(self) -> str:
        """How trolley 2 moves before, in words: "at rest" or "moving at −0.2 m/s"."""
        p = self.params
        if p.u2 == 0:
            return "at rest"
        return f"moving at {quantity(p.u2, 'm/s', signed=True, as_given=True)}"

    def bumper_text(self, e: float) -> VGroup:
        """The bumper, top left: its spring constant and, in words, what it gives back (the
        coefficient of restitution is a later lesson's: this one names the kinds)."""
        p = self.params
        words = "a latch" if e == 0 else "springs back fully" if e == 1 else "loses energy"
        row = VGroup(theme.text(f"k = {quantity(p.k, 'N/m', as_given=True)}", theme.SMALL,
                                theme.MUTED),
                     theme.text(words, theme.SMALL, theme.MUTED))
        row.arrange(RIGHT, buff=BUMPER_WORDS_GAP, aligned_edge=DOWN)
        row.move_to((theme.FRAME_LEFT, theme.SLOWED_Y, 0.0), aligned_edge=LEFT)
        return row

    def _force_names(self) -> VGroup:
        """Which curve is which: F₂₁ on trolley 2 above, F₁₂ on trolley 1 below."""
        g = self.graph
        upper = theme.text("F₂₁ on trolley 2", theme.SMALL)
        lower = theme.text("F₁₂ on trolley 1", theme.SMALL)
        # In the rows kept over and under the graph, right of the force labels.
        upper.move_to((g.left, PANEL_TOP, 0.0), aligned_edge=UP + LEFT)
        lower.move_to((g.left, PANEL_BOTTOM, 0.0), aligned_edge=DOWN + LEFT)
        return VGroup(upper, lower)

    def _impulses(self, key: str) -> VGroup:
        """The impulse on each trolley, written in its area: +J on 2, −J on 1."""
        g = self.graph
        c = self.contacts[key]
        scale = c.impulse
        upper = theme.text(marked(c.impulse, "N·s", signed=True, scale=scale), theme.SMALL)
        lower = theme.text(marked(-c.impulse, "N·s", signed=True, scale=scale), theme.SMALL)
        # Centred in the areas, unless that reaches the contact's time written right of the
        # axis: then ending short of it.
        right = g.left + g.width - IMPULSE_MARGIN
        for label, sign in ((upper, 1.0), (lower, -1.0)):
            label.move_to(g.point(c.duration / 2, sign * IMPULSE_HEIGHT * self.f_top))
            if label.get_right()[0] > right:
                label.shift(LEFT * (label.get_right()[0] - right))
        self._last_areas = VGroup(upper, lower)
        return self._last_areas

