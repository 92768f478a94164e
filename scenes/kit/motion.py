"""``LessonScene``: a lesson scene whose bodies move as ``collision_core`` says, with its frame
track.

* Motion: a ``ValueTracker`` holds physical time; during :meth:`LessonScene.advance` each
  ball's updater places it at ``Run.positions([t])`` through its :class:`DrawnBody` mapping
  (any run with ``Run``'s interface: ``simulate``'s, a contact that lasts, a swing), and each
  watcher redraws what follows the same physical time (a graph, a squeezed spring, strings).
  The core's trajectory is closed-form, so nothing is stepped. Updaters exist only during
  ``advance``; a wait with an updater attached is refused, so every wait is one frozen frame.
  :meth:`LessonScene.advance_together` moves several runs in one play (lanes side by side),
  each at its own pace.
* Rest holds are recorded by the kit: after every ``play``, ``wait`` or ``advance``, each run
  whose drawn bodies were all on screen and none of them animated (faded, moved, advanced) is
  recorded as held at rest at its current physical time.
* Regions: a run drawn beside others (a lane, a column) names the rectangle of the frame its
  bodies stay in (``add_run(..., region=...)``), so that verify looks for its balls there and
  lanes may reuse the ball colours.
* Timeline and captions: :class:`scenes.kit.timeline.TimelineScene`.
* Collision clicks (narrated renders): :meth:`LessonScene.collision_clicks` finds, for every
  collision of a run while its bodies move on screen, the frame that shows it and the impulse
  (:mod:`scenes.speech.soundtrack` makes the sound).

The frame track (read by the pipeline to write ``<lesson>.track.json``)
------------------------------------------------------------------------
After ``construct`` (or during it) a scene exposes:

``track_segments``
    list of :class:`TrackSegment` ``(video_t0, video_t1, phys_t0, phys_t1, run_key)``: pieces of
    video during which bodies move. Video frame ``k`` (time ``k / frame_rate``) with
    ``video_t0 <= k / frame_rate <= video_t1`` shows physical time
    ``phys_t0 + (k / frame_rate - video_t0) * (phys_t1 - phys_t0) / (video_t1 - video_t0)``.
``track_holds``
    list of :class:`TrackHold` ``(video_t0, video_t1, phys_t, run_key)``: the bodies of a run drawn
    fully opaque and at rest at physical time ``phys_t`` (the before/after views).
``track_runs``
    ``run_key -> Run`` (the very ``Run`` the scene sampled).
``track_bodies``
    ``run_key -> tuple[DrawnBody, ...]``, every finite-mass body drawn: name, mass, radius (the
    physics radius in metres, equal to the drawn radius / scale), colour, shape (a disc, or a
    block with its half-size across the line, and the spring bumpers beyond its faces), its
    column in ``Run.positions`` and its world-to-scene mapping (a line, or the circle of a body
    hanging from strings).
``track_regions``
    ``run_key -> (x0, y0, x1, y1)`` in scene units, or None for the whole frame: where the
    run's bodies are drawn.
``track_mobjects``
    ``run_key -> tuple[Mobject, ...]``, the mobject drawing each of ``track_bodies[run_key]``.
``world_to_scene(run_key, index, x)``, ``scene_to_pixel(points)``, ``world_to_pixel(...)``
    the mappings from metres to scene units to pixels of the rendered frame.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple, cast

import numpy as np
from manim import Animation, Mobject, Scene, ValueTracker, linear
from manim.camera.camera import Camera

from scenes.kit.timeline import TimelineScene
from scenes.speech.soundtrack import Click, clicks_from_contacts

__all__ = [
    "SHAPES",
    "DrawnBody",
    "LessonScene",
    "Region",
    "TrackHold",
    "TrackSegment",
]

#: The shapes verify can find: a flat-coloured disc, or an axis-aligned block.
SHAPES = ("disc", "block")
#: A rectangle of the frame in scene units: (x0, y0, x1, y1).
Region = tuple[float, float, float, float]


class TrackSegment(NamedTuple):
    """A piece of video during which the bodies of ``run_key`` move (times in seconds)."""

    video_t0: float
    video_t1: float
    phys_t0: float
    phys_t1: float
    run_key: str


class TrackHold(NamedTuple):
    """A piece of video during which the bodies of ``run_key`` are drawn at rest at ``phys_t``."""

    video_t0: float
    video_t1: float
    phys_t: float
    run_key: str


@dataclass(frozen=True)
class DrawnBody:
    """One drawn body of a run and where the scene draws it.

    ``to_scene(x) = origin + axis * scale * x``: ``origin`` is the scene point of world position
    0, ``axis`` the unit scene vector of the world's +x direction (right for a track, up for a
    vertical drop) and ``scale`` the scene units per metre. ``shape`` is ``"disc"`` (a ball of
    radius ``radius``) or ``"block"`` (half-length ``radius`` along the line, half-size
    ``across`` metres across it; 0 means ``radius``).

    Two additions, both 0 for a plain body:

    * ``bumper``: metres of spring bumper on each end of a block along its line, drawn beside
      the coloured block and included in ``radius`` (the physics surface is the bumper's tip);
      the coloured block's own half-length is ``radius - bumper`` (:attr:`face`).
    * ``hang``: a body hanging from strings of this length (m) swings on a circle: world
      position ``x`` (its horizontal position) is drawn ``hang - sqrt(hang^2 - (x - rest)^2)``
      above the line, on the circle of radius ``hang`` below its pivot, ``rest`` the world
      position of the bottom of the swing.
    """

    name: str
    mass: float
    radius: float
    colour: str
    index: int
    origin: tuple[float, float, float]
    axis: tuple[float, float, float]
    scale: float
    shape: str = "disc"
    across: float = 0.0
    bumper: float = 0.0
    hang: float = 0.0
    rest: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"mass must be finite and > 0 kg, got {self.mass!r}")
        if not self.scale > 0:
            raise ValueError(f"scale must be > 0 scene units per metre, got {self.scale!r}")
        if not math.isclose(float(np.linalg.norm(self.axis)), 1.0, rel_tol=1e-12):
            raise ValueError(f"axis must be a unit vector, got {self.axis!r}")
        if self.shape not in SHAPES:
            raise ValueError(f"shape must be one of {SHAPES}, got {self.shape!r}")
        if self.shape == "disc" and self.across not in (0.0, self.radius):
            raise ValueError("a disc is as wide across the line as along it: leave across 0")
        if not (math.isfinite(self.across) and self.across >= 0):
            raise ValueError(f"across must be >= 0 m, got {self.across!r}")
        if not (0.0 <= self.bumper < self.radius) or (self.bumper and self.shape != "block"):
            raise ValueError(f"bumper must be >= 0 m and less than the radius, on a block only, "
                             f"got {self.bumper!r} on a {self.shape} of radius {self.radius!r}")
        if not (math.isfinite(self.hang) and self.hang >= 0 and math.isfinite(self.rest)):
            raise ValueError(f"hang must be >= 0 m and rest finite, got {self.hang!r}, "
                             f"{self.rest!r}")

    @property
    def half_across(self) -> float:
        """Half the body's size across its line, m."""
        return self.across or self.radius

    @property
    def face(self) -> float:
        """Half the coloured block's length along the line, m: the radius less the bumper."""
        return self.radius - self.bumper

    @property
    def radius_scene(self) -> float:
        """Drawn radius in scene units."""
        return self.radius * self.scale

    def to_scene(self, x: float | np.ndarray) -> np.ndarray:
        """Scene point(s) of world position(s) ``x`` (metres): shape ``(3,)`` or ``(n, 3)``."""
        x = np.asarray(x, dtype=float)
        axis = np.asarray(self.axis)
        out: np.ndarray = np.asarray(self.origin) + np.multiply.outer(x, axis) * self.scale
        if self.hang:
            side = x - self.rest
            if np.any(np.abs(side) > self.hang):
                raise ValueError(f"{self.name}: x = {x!r} m is farther than the strings' length "
                                 f"{self.hang!r} m from the bottom of the swing at {self.rest!r}")
            # sqrt(L^2 - s^2) written so as not to cancel near the bottom.
            rise = side * side / (self.hang + np.sqrt((self.hang - side) * (self.hang + side)))
            normal = np.array([-axis[1], axis[0], 0.0])
            out = out + np.multiply.outer(rise, normal) * self.scale
        return out


class _AdvancePhysicalTime(Animation):
    """Moves a ValueTracker through physical time so that video frame k of the play shows
    ``t0 + k * (t1 - t0) / n_frames`` and the state after the play is exactly ``t1``.

    Manim renders the frames ``t in arange(0, run_time, 1 / fps)``; ``run_time`` is
    ``(n - 1/2) / fps`` so that exactly ``n`` frames are drawn whatever the float rounding.
    """

    def __init__(self, tracker: ValueTracker, t0: float, t1: float, n_frames: int,
                 fps: float) -> None:
        self.t0, self.t1, self.n_frames, self.fps = t0, t1, n_frames, fps
        super().__init__(tracker, run_time=(n_frames - 0.5) / fps, rate_func=linear)

    def interpolate_mobject(self, alpha: float) -> None:
        if alpha >= 1.0:
            value = self.t1
        else:
            k = round(alpha * self.run_time * self.fps)
            value = self.t0 + (self.t1 - self.t0) * k / self.n_frames
        tracker = cast(ValueTracker, self.mobject)
        tracker.set_value(value)


class LessonScene(TimelineScene):
    """A lesson scene with bodies that move: runs, ``advance`` and the frame track."""

    def setup(self) -> None:
        self.track_segments: list[TrackSegment] = []
        self.track_holds: list[TrackHold] = []
        self.track_runs: dict[str, Any] = {}
        self.track_bodies: dict[str, tuple[DrawnBody, ...]] = {}
        self.track_mobjects: dict[str, tuple[Mobject, ...]] = {}
        self.track_regions: dict[str, Region | None] = {}
        self._slowdown: dict[str, float] = {}
        self._phys_now: dict[str, float] = {}
        super().setup()

    def after_frames(self, frame0: int, animations: Sequence[Animation]) -> None:
        """Record a rest hold for every run whose bodies were all on screen, untouched by the
        play (a fade changes their opacity, a move their place)."""
        self._record_holds(frame0, {id(m) for a in animations for m in a.mobject.get_family()})

    def _record_holds(self, frame0: int, animated: set[int], moved: Iterable[str] = ()) -> None:
        """Holds for frames ``frame0 ..`` of every run on screen that was neither animated
        (mobject ids in ``animated``) nor advanced (``moved``)."""
        on_screen = set(self.get_mobject_family_members())
        skip = set(moved)
        t0, t1 = frame0 / self.frame_rate, self.frames / self.frame_rate
        for key, drawn in self.track_mobjects.items():
            family = [m for d in drawn for m in d.get_family()]
            if key in skip or not all(d in on_screen for d in drawn) \
                    or any(id(m) in animated for m in family):
                continue
            phys = self._phys_now[key]
            last = next((h for h in reversed(self.track_holds) if h.run_key == key), None)
            if last is not None and last.phys_t == phys and math.isclose(last.video_t1, t0):
                self.track_holds[self.track_holds.index(last)] = last._replace(video_t1=t1)
            else:
                self.track_holds.append(TrackHold(t0, t1, phys, key))

    def layout_bodies(self) -> list[Mobject]:
        """Every drawn body of every run: no text may cover one (the layout check)."""
        return [m for drawn in self.track_mobjects.values() for m in drawn]

    # -- runs and motion -------------------------------------------------------------------

    def add_run(self, key: str, run: Any, bodies: Sequence[DrawnBody],
                drawn: Sequence[Mobject], *, slowdown: float, phys_t: float = 0.0,
                region: Region | None = None) -> None:
        """Register ``run`` and the mobjects that draw its bodies (placed at ``phys_t``).

        ``region`` is the rectangle of the frame (scene units) its bodies stay in, when the run
        is drawn beside others; None is the whole frame."""
        if key in self.track_runs:
            raise ValueError(f"run key {key!r} is already used")
        if len(bodies) != len(drawn):
            raise ValueError("one drawn mobject per tracked body")
        if not slowdown > 0:
            raise ValueError(f"slowdown must be > 0, got {slowdown!r}")
        if region is not None and not (region[0] < region[2] and region[1] < region[3]):
            raise ValueError(f"region must be (x0, y0, x1, y1) with x0 < x1 and y0 < y1, "
                             f"got {region!r}")
        self.track_runs[key] = run
        self.track_bodies[key] = tuple(bodies)
        self.track_mobjects[key] = tuple(drawn)
        self.track_regions[key] = region
        self._slowdown[key] = slowdown
        self.place(key, phys_t)

    def positions(self, key: str, t: float) -> np.ndarray:
        """Scene points of the tracked bodies of ``key`` at physical time ``t``."""
        row = self.track_runs[key].positions(np.array([t], dtype=float))[0]
        return np.array([b.to_scene(row[b.index]) for b in self.track_bodies[key]])

    def place(self, key: str, t: float) -> None:
        for mobject, point in zip(self.track_mobjects[key], self.positions(key, t), strict=True):
            mobject.move_to(point)
        self._phys_now[key] = t

    def advance(
        self,
        key: str,
        phys_t1: float,
        *,
        followers: Iterable[tuple[Mobject, int, np.ndarray]] = (),
        watchers: Iterable[tuple[Mobject, Callable[[Mobject, float], None]]] = (),
        subcaption: str | None = None,
        spoken: str | None = None,
    ) -> float:
        """Move the bodies of ``key`` from the current physical time to about ``phys_t1``.

        The play lasts ``(phys_t1 - t0) * slowdown`` of video, rounded to whole frames; the end
        time is moved onto the frame lattice so consecutive advances keep one steady pace.
        ``followers`` are ``(mobject, body position, offset)``: labels that ride with a body.
        ``watchers`` are ``(mobject, draw)``: ``draw(mobject, t)`` redraws the mobject (already
        on screen) for the physical time ``t`` each frame shows (a graph growing with the
        motion, a spring squeezed between the bodies), and once more at the end.
        Returns the physical time reached.
        """
        return self.advance_together(
            [key], phys_t1, followers=[(m, key, i, off) for m, i, off in followers],
            watchers=watchers, subcaption=subcaption, spoken=spoken)

    def advance_together(
        self,
        keys: Sequence[str],
        phys_t1: float,
        *,
        followers: Iterable[tuple[Mobject, str, int, np.ndarray]] = (),
        watchers: Iterable[tuple[Mobject, Callable[[Mobject, float], None]]] = (),
        subcaption: str | None = None,
        spoken: str | None = None,
    ) -> float:
        """Move the bodies of every run in ``keys`` in one play, from their common physical
        time to about ``phys_t1`` (lanes side by side; they must share a pace).

        As :meth:`advance`; ``followers`` are ``(mobject, run key, body position, offset)``,
        ``watchers`` ``(mobject, draw)`` called with the physical time of the first run.
        Returns the physical time reached.
        """
        if not keys or len(set(keys)) != len(keys):
            raise ValueError(f"advance_together needs distinct run keys, got {list(keys)!r}")
        t0 = self._phys_now[keys[0]]
        slowdown = self._slowdown[keys[0]]
        for key in keys[1:]:
            if self._phys_now[key] != t0 or self._slowdown[key] != slowdown:
                raise ValueError(f"runs {keys[0]!r} and {key!r} are at different times or "
                                 "paces; advance them apart")
        fps = self.frame_rate
        n = round((phys_t1 - t0) * slowdown * fps)
        if n < 1:
            raise ValueError(f"advance of run {keys[0]!r} from t = {t0} s to {phys_t1} s is "
                             "shorter than one frame")
        t1 = t0 + n / (fps * slowdown)
        # A run stopped at t_end knows nothing later: never step past it.
        limit = min(self.track_runs[k].t_final if self.track_runs[k].t_end is not None
                    else math.inf for k in keys)
        if t1 > limit:
            if t1 - limit <= 1e-9 * max(1.0, limit):
                t1 = limit
            else:
                n -= 1
                t1 = t0 + n / (fps * slowdown)
                if n < 1:
                    raise ValueError(f"run {keys[0]!r} ends at t = {limit} s, less than a "
                                     f"frame after t = {t0} s")
        tracker = ValueTracker(t0)

        def follow(key: str, index: int) -> Callable[[Mobject], None]:
            run, body = self.track_runs[key], self.track_bodies[key][index]
            def updater(mobject: Mobject) -> None:
                row = run.positions(np.array([tracker.get_value()]))[0]
                mobject.move_to(body.to_scene(row[body.index]))
            return updater

        def ride(key: str, index: int, offset: np.ndarray) -> Callable[[Mobject], None]:
            def updater(mobject: Mobject) -> None:
                mobject.move_to(self.track_mobjects[key][index].get_center() + offset)
            return updater

        for key in keys:
            for i, mobject in enumerate(self.track_mobjects[key]):
                mobject.add_updater(follow(key, i))
        riders = [(m, k, i, np.asarray(off, dtype=float)) for m, k, i, off in followers]
        for mobject, key, index, offset in riders:
            mobject.add_updater(ride(key, index, offset))
        watched = list(watchers)

        def watch(draw: Callable[[Mobject, float], None]) -> Callable[[Mobject], None]:
            def updater(mobject: Mobject) -> None:
                draw(mobject, tracker.get_value())
            return updater

        for mobject, draw in watched:
            mobject.add_updater(watch(draw))
        frame0 = self.frames
        # Scene.play itself: the frames of an advance are counted here, and they are a
        # segment of the track, not a hold.
        Scene.play(self, _AdvancePhysicalTime(tracker, t0, t1, n, fps))
        self.frames = frame0 + n
        for key in keys:
            for mobject in self.track_mobjects[key]:
                mobject.clear_updaters()
        for mobject, *_ in riders:
            mobject.clear_updaters()
        for mobject, _ in watched:
            mobject.clear_updaters()
        self.remove(tracker)
        for key in keys:
            self.place(key, t1)
        for mobject, key, index, offset in riders:
            mobject.move_to(self.track_mobjects[key][index].get_center() + offset)
        for mobject, draw in watched:
            draw(mobject, t1)
        for key in keys:
            self.track_segments.append(
                TrackSegment(frame0 / fps, self.frames / fps, t0, t1, key))
        # The runs on screen that did not move were held at rest meanwhile.
        self._record_holds(frame0, set(), moved=keys)
        self.check_layout()
        if subcaption:
            self.say(subcaption, at_frame=frame0, spoken=spoken)
        return t1

    def contact_frames(self) -> list[tuple[int, float, str, int]]:
        """Every collision shown in a segment: ``(frame, impulse N s, run key, event index)``.

        The frame is the one whose physical interval ``[t_k - dt/2, t_k + dt/2)`` holds the
        collision (as ``collision-lessons verify`` times it); the impulse is ``|m (v - u)|`` of
        the finite-mass body."""
        fps = self.frame_rate
        found: dict[tuple[str, int], tuple[int, float, str, int]] = {}
        for seg in self.track_segments:
            k0, k1 = round(seg.video_t0 * fps), round(seg.video_t1 * fps)
            if k1 <= k0 or seg.phys_t1 <= seg.phys_t0:
                continue
            dt = (seg.phys_t1 - seg.phys_t0) / (k1 - k0)
            run = self.track_runs[seg.run_key]
            bodies = run.bodies
            for index, event in enumerate(run.events):
                if (seg.run_key, index) in found or not \
                        seg.phys_t0 - dt / 2 <= event.time < seg.phys_t1 + dt / 2:
                    continue
                frame = k0 + math.floor((event.time - seg.phys_t0) / dt + 0.5)
                if not k0 <= frame <= k1:
                    continue
                i_mass = bodies[event.i].mass
                impulse = abs(i_mass * (event.v_i - event.u_i)) if math.isfinite(i_mass) \
                    else abs(bodies[event.j].mass * (event.v_j - event.u_j))
                found[(seg.run_key, index)] = (frame, impulse, seg.run_key, index)
        return sorted(found.values())

    def collision_clicks(self) -> list[Click]:
        return clicks_from_contacts([(frame, impulse) for frame, impulse, _, _ in
                                     self.contact_frames()], self.frame_rate)

    # -- mappings ----------------------------------------------------------------------------

    def world_to_scene(self, key: str, index: int, x: float | np.ndarray) -> np.ndarray:
        """Scene point(s) of body ``index`` (position in ``track_bodies[key]``) at ``x`` metres."""
        return self.track_bodies[key][index].to_scene(x)

    def scene_to_pixel(self, points: np.ndarray) -> np.ndarray:
        """Continuous pixel coordinates ``(x right, y down)`` of scene points, as the Cairo
        camera draws them: pixel ``(i, j)`` covers ``[i, i+1) x [j, j+1)``, so a disc centred at
        ``(px, py)`` has its pixel-index centroid at ``(px - 0.5, py - 0.5)``."""
        cam = cast(Camera, self.camera)  # the Cairo camera: the renderer this kit uses
        p = np.atleast_2d(np.asarray(points, dtype=float)) - np.asarray(cam.frame_center)
        px = p[:, 0] * cam.pixel_width / cam.frame_width + cam.pixel_width / 2
        py = -p[:, 1] * cam.pixel_height / cam.frame_height + cam.pixel_height / 2
        out = np.stack([px, py], axis=1)
        return out[0] if np.ndim(points) == 1 else out

    def world_to_pixel(self, key: str, index: int, x: float | np.ndarray) -> np.ndarray:
        return self.scene_to_pixel(self.world_to_scene(key, index, x))
