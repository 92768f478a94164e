"""What the two-ball scenes share: a collision laid out on the track, velocity arrows and the
momentum / kinetic-energy bars under it (:mod:`scenes.kit.bars`).

Layout of a collision
---------------------
The scene chooses where the balls start so that they touch ``APPROACH_VIDEO_S`` seconds of video
after the start, then shows ``AFTER_VIDEO_S`` more; ``collision_core.simulate`` computes the
motion (and the contact time, which the scene checks against the one it planned). The video is
slowed by the smallest factor in ``SLOWDOWNS`` that keeps the fastest ball below
``MAX_SCREEN_SPEED`` scene units per video second, and says so on screen. If the motion would
leave the track, both phases are shortened until it fits.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, cast

import numpy as np
from manim import LEFT, RIGHT, UP, Arrow, FadeIn, FadeOut, Mobject, VGroup, VMobject

from collision_core import Body, collide, kinetic_energy, momentum, simulate
from scenes.kit import theme
from scenes.kit.bars import TotalsChart, TotalsRow, totals_chart
from scenes.kit.motion import DrawnBody, LessonScene, Region
from scenes.kit.numbers import fmt, quantity, stated

__all__ = [
    "AFTER_VIDEO_S",
    "APPROACH_VIDEO_S",
    "MAX_SCREEN_SPEED",
    "SCALE",
    "SLOWDOWNS",
    "Collision",
    "Shown",
    "Stage",
    "TwoBallScene",
    "choose_slowdown",
    "grid",
    "mass_label",
    "moving",
    "outcome",
    "plan_collision",
    "readout_charts",
    "slowed_text",
    "symbol_of",
]

#: Scene units per metre on the track.
SCALE = 2.5
APPROACH_VIDEO_S = 2.4
AFTER_VIDEO_S = 2.6
SLOWDOWNS = (1, 2, 4, 5, 10, 20, 50, 100, 1000)
MAX_SCREEN_SPEED = 2.6
#: Arrow length per m/s (shrunk for fast balls so the longest arrow is at most ARROW_MAX).
ARROW_PER_MPS = 0.5
ARROW_MAX = 2.0
#: Free track kept at each end (scene units).
RAIL_MARGIN = 0.3
#: Half the width of a velocity label such as "v₂ = +3.96 m/s" (at ``theme.LABEL``), and of
#: the usable frame.
LABEL_HALF_WIDTH = 2.4
FRAME_HALF_WIDTH = 7.0
#: Least gap between the velocity labels of two balls (scene units).
VELOCITY_LABEL_GAP = 0.2
#: Gaps between a ball and its arrow, and between its bottom and its mass label (scene units).
ARROW_GAP = 0.2
LABEL_GAP = 0.3
#: Between a velocity arrow and its label.
ARROW_LABEL_GAP = 0.08
#: The mass labels of two bodies stand in one row, each reaching this fraction of its body's
#: radius towards the other from its centre and away from it beyond: they ride with the bodies,
#: and balls never come closer than touching, so the labels never meet.
LABEL_REACH = 0.5
#: Between the rows of a table (:func:`grid`), glyph to glyph.
GRID_ROW_GAP = 0.14
#: The momentum and energy charts side by side under the track: their left edges.
CHART_LEFT = (-6.95, 0.25)
_FIT_ATTEMPTS = 8
_CONTACT_TIME_RTOL = 1e-9
_SUBSCRIPTS = "₁₂"


def symbol_of(letter: str, index: int) -> str:
    """``u₁``, ``v₂``, ``m₁``: the symbol of body ``index`` (0 or 1)."""
    return letter + _SUBSCRIPTS[index]


def moving(v: float, *, scale: float, as_given: bool = False) -> str:
    """A body's velocity in words: "is at rest", or "moves at +2 m/s" (``as_given``: a
    lesson's parameter, written as given)."""
    if fmt(v, scale=scale) == "0":
        return "is at rest"
    return f"moves at {quantity(v, 'm/s', signed=True, scale=scale, as_given=as_given)}"


def outcome(u: float, v: float, *, scale: float) -> str:
    """What a body does in a collision, from its velocity before (``u``) and after (``v``), as
    a teacher says it: "stops", "bounces back", "slows down", "speeds up", "keeps its
    velocity"; for a body at rest, "stays at rest" or "moves off". ``scale`` is the size of
    the collision's velocities (a residue below it is zero, as on screen)."""
    before, after = fmt(u, scale=scale), fmt(v, scale=scale)
    if before == "0":
        return "stays at rest" if after == "0" else "moves off"
    if after == "0":
        return "stops"
    if (u > 0) != (v > 0):
        return "bounces back"
    if fmt(abs(v), scale=scale) == fmt(abs(u), scale=scale):
        return "keeps its velocity"
    return "slows down" if abs(v) < abs(u) else "speeds up"


def slowed_text(slowdown: float) -> str:
    """What the screen says about the video's pace: "real time" or "slowed 4×"."""
    if slowdown == 1:
        return "real time"
    return f"slowed {fmt(slowdown) if slowdown % 1 else int(slowdown)}×"


@dataclass(frozen=True)
class Collision:
    """One planned collision: its run, its layout and the core's before/after values."""

    key: str
    run: Any
    e: float
    masses: tuple[float, float]
    u: tuple[float, float]
    v: tuple[float, float]
    t_contact: float
    t_end: float
    slowdown: float
    origin_x: float
    bodies: tuple[DrawnBody, ...]
    wall_x: float | None
    region: Region | None = None
    #: The names written with the bodies' masses under them (m₁, m₂ unless the lesson's own).
    mass_names: tuple[str, ...] = ("m₁", "m₂")

    @property
    def closing_scale(self) -> float:
        """Size of the velocities, the reference for showing a rounding residue as zero."""
        return max(abs(x) for x in (*self.u, *self.v))


def arrow_scale(*speeds: float) -> float:
    """Arrow length (scene units) per m/s: ``ARROW_PER_MPS``, less if the fastest would be
    longer than ``ARROW_MAX``."""
    fastest = max(abs(s) for s in speeds)
    return min(ARROW_PER_MPS, ARROW_MAX / fastest) if fastest > 0 else ARROW_PER_MPS


def choose_slowdown(speed: float, *, scale: float = SCALE) -> float:
    """The smallest slowdown of ``SLOWDOWNS`` that shows ``speed`` (m/s) drawn at ``scale``
    scene units per metre at most ``MAX_SCREEN_SPEED``."""
    for s in SLOWDOWNS:
        if speed * scale / s <= MAX_SCREEN_SPEED:
            return float(s)
    raise ValueError(f"a speed of {speed} m/s is too fast to show; it must be at most "
                     f"{MAX_SCREEN_SPEED * SLOWDOWNS[-1] / scale} m/s")


def plan_collision(
    key: str,
    m1: float,
    m2: float,
    u1: float,
    u2: float,
    *,
    e: float = 1.0,
    wall: bool = False,
    contact_x: float | None = None,
    slowdown: float | None = None,
    radii: tuple[float, float] | None = None,
    rail_y: float = theme.RAIL_Y,
    region: Region | None = None,
    approach_s: float = APPROACH_VIDEO_S,
    after_s: float = AFTER_VIDEO_S,
    shapes: tuple[str, str] = ("disc", "disc"),
    across: float = 0.0,
    rail_x: tuple[float, float] = (-theme.RAIL_HALF_WIDTH, theme.RAIL_HALF_WIDTH),
    arrows: bool = True,
    fit: bool = True,
    mass_names: tuple[str, str] | None = None,
) -> Collision:
    """Lay out a collision of ball 1 (left) with ball 2 or, with ``wall``, a fixed wall, with
    coefficient of restitution ``e`` (1 elastic, 0 the balls move on together).

    ``contact_x`` is the scene x of the contact point (default: centre the motion on the track).
    ``radii`` are the drawn radii in scene units (default :func:`scenes.kit.theme.ball_radii`
    of the two masses; a lesson that shows the same ball twice passes them). ``rail_y``,
    ``region`` place the track (a lane) and ``rail_x`` its ends; ``approach_s`` and
    ``after_s`` are the video seconds before and after the contact, shortened until the motion
    fits the track unless ``fit`` is False (lanes that must keep one another's timing: then a
    motion that does not fit is an error); ``arrows`` says whether velocity arrows and labels
    are drawn (they must fit in the frame too, as must the masses written under the bodies,
    named ``mass_names``, m₁ and m₂ by default); ``shapes`` and ``across`` draw body 2 as a
    block (half-size ``across`` scene units across the track).
    """
    drawn = radii if radii is not None else (
        (theme.ball_radius(m1), 0.0) if wall else theme.ball_radii(m1, m2))
    r1 = drawn[0] / SCALE
    r2 = 0.0 if wall else drawn[1] / SCALE
    m2_eff = math.inf if wall else m2
    v1, v2 = collide(m1, m2_eff, u1, u2, e)
    if slowdown is None:
        slowdown = choose_slowdown(max(abs(u1), abs(u2), abs(v1), abs(v2)))
    t_c, t_after = approach_s / slowdown, after_s / slowdown
    per_mps = arrow_scale(u1, u2, v1, v2)
    names = mass_names if mass_names is not None else (symbol_of("m", 0), symbol_of("m", 1))
    masses_w = [mass_label(names[i], m).width for i, m in enumerate((m1, m2)[:1 if wall else 2])]
    centre = (rail_x[0] + rail_x[1]) / 2
    half = (rail_x[1] - rail_x[0]) / 2 - RAIL_MARGIN
    finite = 1 if wall else 2
    for _ in range(_FIT_ATTEMPTS if fit else 1):
        # World x = 0 is the contact point; the balls start where they reach it at t_c.
        bodies = [Body(m1, -r1 - u1 * t_c, u1, radius=r1, name="ball 1"),
                  Body(m2_eff, r2 - u2 * t_c, u2, radius=r2, name="wall" if wall else "ball 2")]
        run = simulate(bodies, restitution=e, t_end=t_c + t_after)
        times = np.linspace(0.0, t_c + t_after, 241)
        x = run.positions(times)
        extent = np.array([r1, r2])
        lo = float(np.min(x - extent))
        hi = float(np.max(x + extent)) + (theme.WALL_THICKNESS / SCALE if wall else 0.0)
        # The arrows and their labels at the start and the end must stay in the frame too.
        ends = run.positions(np.array([0.0, t_c + t_after]))[:, :finite]
        vel = np.array([[u1, u2][:finite], [v1, v2][:finite]])
        tips = ends + vel * per_mps / SCALE
        mids = (ends + tips) / 2
        label_lo = float(min(tips.min(), (mids - LABEL_HALF_WIDTH / SCALE).min()))
        label_hi = float(max(tips.max(), (mids + LABEL_HALF_WIDTH / SCALE).max()))
        # The mass labels too, where mass_labels puts them, over the whole motion.
        left, right = x[:, 0], x[:, finite - 1]
        if finite == 2:
            label_lo = min(label_lo, float(left.min()) + (LABEL_REACH * r1
                                                          - masses_w[0] / SCALE))
            label_hi = max(label_hi, float(right.max()) - (LABEL_REACH * r2
                                                           - masses_w[1] / SCALE))
        else:
            label_lo = min(label_lo, float(left.min()) - masses_w[0] / SCALE / 2)
            label_hi = max(label_hi, float(left.max()) + masses_w[0] / SCALE / 2)
        origin_x = centre - SCALE * (lo + hi) / 2 if contact_x is None else contact_x
        on_track = (SCALE * lo + origin_x >= centre - half
                    and SCALE * hi + origin_x <= centre + half)
        labels_fit = not arrows or (SCALE * label_lo + origin_x >= -FRAME_HALF_WIDTH
                                    and SCALE * label_hi + origin_x <= FRAME_HALF_WIDTH)
        if on_track and labels_fit:
            break
        t_c, t_after = t_c * 0.8, t_after * 0.8
    else:
        raise ValueError(f"collision {key!r} does not fit on the track from x = "
                         f"{rail_x[0]} to {rail_x[1]}" + ("" if fit else
                                                           " in the time it was given"))
    events = run.events
    if not events or not math.isclose(events[0].time, t_c, rel_tol=_CONTACT_TIME_RTOL):
        raise RuntimeError(f"collision {key!r}: the core's contact time "
                           f"{events[0].time if events else None} is not the planned {t_c}")
    tracked = [DrawnBody(name="ball 1", mass=m1, radius=r1, colour=theme.BALL_COLOURS[0],
                         index=0, origin=(origin_x, rail_y, 0.0), axis=(1.0, 0.0, 0.0),
                         scale=SCALE, shape=shapes[0])]
    if not wall:
        tracked.append(DrawnBody(name="ball 2", mass=m2, radius=r2,
                                 colour=theme.BALL_COLOURS[1], index=1,
                                 origin=(origin_x, rail_y, 0.0), axis=(1.0, 0.0, 0.0),
                                 scale=SCALE, shape=shapes[1],
                                 across=across / SCALE if shapes[1] == "block" else 0.0))
    after = run.velocities(np.array([t_c + t_after]))[0]
    return Collision(
        key=key, run=run, e=e, masses=(m1, m2_eff), u=(u1, u2),
        v=(float(after[0]), float(after[1])), t_contact=float(events[0].time),
        t_end=t_c + t_after, slowdown=slowdown, origin_x=origin_x, bodies=tuple(tracked),
        wall_x=origin_x if wall else None, region=region, mass_names=tuple(names),
    )


@dataclass(frozen=True)
class Stage:
    """What a lesson on the rail opens with: its title (None if it was shown before), the
    rail, and the pace in the top right corner."""

    title: Mobject | None
    rail: Mobject
    slowed: Mobject


@dataclass
class Shown:
    """The mobjects of one collision on screen (so a scene can fade them out)."""

    balls: list[Mobject]
    masses: list[tuple[Mobject, np.ndarray]]
    arrows: VGroup
    readouts: VGroup | None

    def all(self) -> list[Mobject]:
        out: list[Mobject] = [*self.balls, *(m for m, _ in self.masses), self.arrows]
        if self.readouts is not None:
            out.append(self.readouts)
        return out


def readout_charts(c: Collision, *, lost: float | None = None) -> VGroup:
    """Momentum and kinetic energy before and after ``c`` as two charts side by side, under
    the track (each body's share from the core's ``momentum`` and ``kinetic_energy``); ``lost``
    is the kinetic energy the collision loses, when the bars are to show it (the scene asks the
    core for it: only the scenes that show it reach that function)."""
    rows_p, rows_k = [], []
    for name, vel in (("before", c.u), ("after", c.v)):
        finite = [(m, x) for m, x in zip(c.masses, vel, strict=True) if math.isfinite(m)]
        rows_p.append(TotalsRow(name, tuple(momentum(m, x) for m, x in finite)))
        rows_k.append(TotalsRow(name, tuple(kinetic_energy(m, x) for m, x in finite)))
    # The quantity's name only: each total is written with its unit, and the energy lost
    # needs the room beside the name.
    p = totals_chart("momentum", rows_p, "momentum", signed=True)
    k = totals_chart("kinetic energy", rows_k, "energy", signed=False, lost=lost)
    for chart, left in zip((p, k), CHART_LEFT, strict=True):
        chart.move_to((left, theme.READOUT_TOP, 0.0), aligned_edge=UP + LEFT)
    return VGroup(p, k)


class TwoBallScene(LessonScene):
    """Helpers for scenes that collide two balls (or a ball and a wall) on the rail."""

    def open_stage(self, c: Collision, *, title: bool = True, run_time: float = 1.0) -> Stage:
        """Fade in the lesson's title (unless ``title`` is False: it is on screen already), the
        rail and the pace of collision ``c``, in one play."""
        card = self.title_card() if title else None
        slowed = theme.slowed_label(slowed_text(c.slowdown))
        rail = theme.rail()
        self.play(*[FadeIn(m) for m in (card, rail, slowed) if m is not None],
                  run_time=run_time)
        return Stage(card, rail, slowed)

    def collision_part(
        self,
        c: Collision,
        *,
        intro: str,
        motion: str,
        after: str,
        agree: str | None,
        readouts: bool = True,
        lost: float | None = None,
        extra: Sequence[Mobject] = (),
        mass_names: Sequence[str] | None = None,
        before_names: Sequence[str | None] | None = None,
        after_names: Sequence[str | None] | None = None,
        answer: str | None = None,
    ) -> Shown:
        """The standard sequence: balls, 'before' arrows and the 'before' bars; the motion
        through the collision; 'after' arrows and bars. Captions: ``intro`` (before),
        ``motion`` (during), ``after`` (velocities after), ``agree`` (bars after).
        ``lost`` is the kinetic energy lost, for the energy bars to show it;
        ``mass_names`` replace the collision's (``plan_collision(mass_names=...)``, which
        makes room for them) under the bodies; ``before_names`` and ``after_names``
        replace u₁, u₂ and v₁, v₂ on the arrows (None: no arrow for that body, as for a dart
        stuck in a block, which moves with it). With ``answer``, the lesson's question is
        asked before the motion (:meth:`TimelineScene.ask`) and answered after it, ``answer``
        saying why (:meth:`TimelineScene.reveal`)."""
        balls = self.balls_for(c)
        masses = self.mass_labels(c, balls, names=mass_names or c.mass_names)
        per_mps = arrow_scale(*c.u, *c.v)
        finite = [v for m, v in zip(c.masses, c.u, strict=True) if math.isfinite(m)]
        arrows = self.velocity_arrows(c, balls, finite, "u", per_mps, names=before_names)
        # Extras (a wall) first, so that labels riding with a ball stay on top of them.
        self.play(*[FadeIn(m) for m in (*extra, *balls, *(m for m, _ in masses))], run_time=1.0)
        self.say(intro)
        self.play(FadeIn(arrows), run_time=0.8)
        if answer is not None:
            # Asked where the bars will be: they come once the learner has chosen.
            self.finish_caption()
            self.ask()
        charts = readout_charts(c, lost=lost) if readouts else None
        if charts is not None:
            self.play(*[FadeIn(m) for chart in charts for m in cast(TotalsChart, chart).first()],
                      run_time=0.8)
        self.finish_caption()
        self.play(FadeOut(arrows), run_time=0.5)
        self.advance(c.key, c.t_end,
                     followers=[(m, i, off) for i, (m, off) in enumerate(masses)],
                     subcaption=motion)
        self.finish_caption()
        finite_v = [v for m, v in zip(c.masses, c.v, strict=True) if math.isfinite(m)]
        arrows = self.velocity_arrows(c, balls, finite_v, "v", per_mps, names=after_names)
        self.narrate(FadeIn(arrows), caption=after)
        if answer is not None:
            self.reveal(answer)
        if charts is not None:
            totals = [cast(TotalsChart, chart) for chart in charts]
            after_parts = [m for chart in totals for m in chart.rows[1:]]
            after_parts += [chart.lost for chart in totals if chart.lost is not None]
            if agree is None:
                raise ValueError("a collision shown with its bars needs an 'agree' caption")
            self.narrate(*[FadeIn(m) for m in after_parts], caption=agree, hold=0.5,
                         poster=True)
        return Shown(balls, masses, arrows, charts)

    def clear_part(self, shown: Shown, *extra: Mobject) -> None:
        # FadeOut adds its mobject back for the fade: a part already faded out (the bars a
        # scene replaced by its limit panel) would flash back on screen.
        on_screen = [m for m in (*shown.all(), *extra) if self.shows(m)]
        self.play(*[FadeOut(m) for m in on_screen], run_time=0.8)

    def balls_for(self, c: Collision) -> list[Mobject]:
        drawn: list[Mobject] = [
            theme.block(b.radius_scene, 2 * b.half_across * b.scale, b.colour)
            if b.shape == "block" else theme.ball(b.radius_scene, b.colour)
            for b in c.bodies]
        self.add_run(c.key, c.run, c.bodies, drawn, slowdown=c.slowdown, region=c.region)
        return drawn

    def mass_labels(self, c: Collision, balls: Sequence[Mobject], *,
                    names: Sequence[str] | None = None,
                    size: int = theme.SMALL) -> list[tuple[Mobject, np.ndarray]]:
        """Mass under each body, in one row: a lone body's centred under it, two bodies' each
        on its outer side (``LABEL_REACH``), so that they never meet; returns ``(label, offset
        from the body centre)``. ``names`` replace ``m₁``, ``m₂``."""
        lowest = c.bodies[0].to_scene(0.0)[1] - max(b.half_across * b.scale for b in c.bodies)
        labels = [mass_label(names[i] if names is not None else symbol_of("m", i), b.mass,
                             size) for i, b in enumerate(c.bodies)]
        out: list[tuple[Mobject, np.ndarray]] = []
        for i, (label, body, ball) in enumerate(zip(labels, c.bodies, balls, strict=True)):
            # Outwards from the body's centre: left of ball 1, right of ball 2.
            side = 0.0 if len(labels) == 1 else (-1.0, 1.0)[i]
            dx = side * (label.width / 2 - LABEL_REACH * body.radius_scene)
            label.move_to((ball.get_center()[0] + dx, lowest - LABEL_GAP, 0.0), aligned_edge=UP)
            out.append((label, label.get_center() - ball.get_center()))
        return out

    def velocity_arrows(self, c: Collision, balls: Sequence[Mobject], velocities: Sequence[float],
                        letter: str, per_mps: float, *, size: int = theme.LABEL,
                        names: Sequence[str | None] | None = None) -> VGroup:
        """An arrow (length per_mps × v) and a signed label above each ball (``names``
        replace u₁, u₂ or v₁, v₂; a None name draws no arrow for that body)."""
        top = c.bodies[0].to_scene(0.0)[1] + max(b.half_across * b.scale for b in c.bodies)
        y_arrow = top + ARROW_GAP
        groups = []
        for i, (ball, v) in enumerate(zip(balls, velocities, strict=True)):
            x = ball.get_center()[0]
            given = names[i] if names is not None else symbol_of(letter, i)
            if given is None:
                continue
            label = theme.text(stated(given, v, "velocity", signed=True, scale=c.closing_scale),
                               size)
            if fmt(v, scale=c.closing_scale) == "0":
                label.move_to((x, y_arrow + 0.1, 0.0))
                groups.append(VGroup(label))
                continue
            length = per_mps * v
            arrow = Arrow((x, y_arrow, 0.0), (x + length, y_arrow, 0.0), buff=0, color=theme.ARROW,
                          stroke_width=theme.ARROW_STROKE, max_tip_length_to_length_ratio=0.35,
                          max_stroke_width_to_length_ratio=12)
            label.next_to(arrow, UP, buff=ARROW_LABEL_GAP)
            groups.append(VGroup(arrow, label))
        if len(groups) == 2:
            self._part_labels(groups[0][-1], groups[1][-1])
        return VGroup(*groups)

    @staticmethod
    def _part_labels(a: Mobject, b: Mobject) -> None:
        """Two velocity labels that would meet: moved apart along the rail, as far as the
        usable frame allows, each still over its own side; if that is not enough, the second
        over the first."""
        need = a.get_right()[0] + VELOCITY_LABEL_GAP - b.get_left()[0]
        if need <= 0:
            return
        room_a = a.get_left()[0] - theme.FRAME_LEFT
        room_b = theme.FRAME_RIGHT - b.get_right()[0]
        if room_a + room_b >= need:
            left = min(room_a, max(need / 2, need - room_b))
            a.shift(LEFT * left)
            b.shift(RIGHT * (need - left))
        else:
            b.shift(UP * (a.get_top()[1] - b.get_bottom()[1] + VELOCITY_LABEL_GAP / 2))


def mass_label(name: str, mass: float, size: int = theme.SMALL) -> Mobject:
    """A body's mass as written under it: "m₁ = 0.1 kg"."""
    return theme.text(stated(name, mass, "mass"), size)


def grid(rows: list[list[Mobject]], row_gap: float = GRID_ROW_GAP, col_gap: float = 0.22,
         *, equations: bool = True) -> VGroup:
    """Rows of cells, ``row_gap`` between the tallest cells of neighbouring rows; the first
    row is a header whose cells start where their column starts.

    With ``equations``, odd columns (terms ending in '=') are right-aligned so the '=' signs
    line up and even columns (totals) left-aligned after them; otherwise every column is
    left-aligned."""
    n_cols = len(rows[0])
    widths = [max(r[c].width for r in rows[1:]) for c in range(n_cols)]
    xs = [0.0]
    for c in range(1, n_cols):
        gap = col_gap if equations and c % 2 == 0 else 0.55
        xs.append(xs[-1] + widths[c - 1] + gap)
    heights = [max((cell.height for cell in row), default=0.0) for row in rows]
    y = 0.0
    for r, row in enumerate(rows):
        if r:
            y -= heights[r - 1] / 2 + row_gap + heights[r] / 2
        for c, cell in enumerate(row):
            if r == 0 or not equations:
                cell.move_to((xs[c], y, 0.0), aligned_edge=LEFT)
            elif c % 2 == 1:
                cell.move_to((xs[c] + widths[c], y, 0.0), aligned_edge=RIGHT)
            else:
                cell.move_to((xs[c], y, 0.0), aligned_edge=LEFT)
    return VGroup(*[VGroup(*cast(list[VMobject], row)) for row in rows])
