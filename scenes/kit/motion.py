"""``LessonScene``: a lesson scene whose bodies move as ``collision_core`` says, with its frame
track.

* Motion: a ``ValueTracker`` holds physical time; during :meth:`LessonScene.advance` each
  ball's updater places it at ``Run.positions([t])`` through its :class:`TrackBody` mapping.
  The core's trajectory is closed-form, so nothing is stepped. Updaters exist only during
  ``advance``; a wait with an updater attached is refused, so every wait is one frozen frame.
* Rest holds are recorded by the kit: after every ``play`` or ``wait``, each run whose drawn
  bodies were all on screen and none of them animated (faded, moved) is recorded as held at
  rest at its current physical time.
* Timeline and captions: :class:`scenes.kit.timeline.TimelineScene`.
* Collision clicks (narrated renders): :meth:`LessonScene.collision_clicks` finds, for every
  collision of a run while its bodies move on screen, the frame that shows it and the impulse
  (:mod:`scenes.kit.soundtrack` makes the sound).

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
    ``run_key -> tuple[TrackBody, ...]``, every finite-mass body drawn: name, mass, radius (the
    physics radius in metres, equal to the drawn radius / scale), colour, its column in
    ``Run.positions`` and its world-to-scene mapping.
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

from scenes.kit.soundtrack import Click, clicks_from_contacts
from scenes.kit.timeline import TimelineScene

__all__ = [
    "LessonScene",
    "TrackBody",
    "TrackHold",
    "TrackSegment",
]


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
class TrackBody:
    """One drawn body of a run and where the scene draws it.

    ``to_scene(x) = origin + axis * scale * x``: ``origin`` is the scene point of world position
    0, ``axis`` the unit scene vector of the world's +x direction (right for a track, up for a
    vertical drop) and ``scale`` the scene units per metre.
    """

    name: str
    mass: float
    radius: float
    colour: str
    index: int
    origin: tuple[float, float, float]
    axis: tuple[float, float, float]
    scale: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.mass) and self.mass > 0):
            raise ValueError(f"mass must be finite and > 0 kg, got {self.mass!r}")
        if not self.scale > 0:
            raise ValueError(f"scale must be > 0 scene units per metre, got {self.scale!r}")
        if not math.isclose(float(np.linalg.norm(self.axis)), 1.0, rel_tol=1e-12):
            raise ValueError(f"axis must be a unit vector, got {self.axis!r}")

    @property
    def radius_scene(self) -> float:
        """Drawn radius in scene units."""
        return self.radius * self.scale

    def to_scene(self, x: float | np.ndarray) -> np.ndarray:
        """Scene point(s) of world position(s) ``x`` (metres): shape ``(3,)`` or ``(n, 3)``."""
        x = np.asarray(x, dtype=float)
        out: np.ndarray = np.asarray(self.origin) + np.multiply.outer(
            x, np.asarray(self.axis)) * self.scale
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

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.track_segments: list[TrackSegment] = []
        self.track_holds: list[TrackHold] = []
        self.track_runs: dict[str, Any] = {}
        self.track_bodies: dict[str, tuple[TrackBody, ...]] = {}
        self.track_mobjects: dict[str, tuple[Mobject, ...]] = {}
        self._slowdown: dict[str, float] = {}
        self._phys_now: dict[str, float] = {}
        super().__init__(*args, **kwargs)

    def after_frames(self, frame0: int, animations: Sequence[Animation]) -> None:
        """Record a rest hold for every run whose bodies were all on screen, untouched by the
        play (a fade changes their opacity, a move their place)."""
        on_screen = set(self.get_mobject_family_members())
        animated = {id(m) for a in animations for m in a.mobject.get_family()}
        t0, t1 = frame0 / self.frame_rate, self.frames / self.frame_rate
        for key, drawn in self.track_mobjects.items():
            family = [m for d in drawn for m in d.get_family()]
            if not all(d in on_screen for d in drawn) or any(id(m) in animated for m in family):
                continue
            phys = self._phys_now[key]
            last = next((h for h in reversed(self.track_holds) if h.run_key == key), None)
            if last is not None and last.phys_t == phys and math.isclose(last.video_t1, t0):
                self.track_holds[self.track_holds.index(last)] = last._replace(video_t1=t1)
            else:
                self.track_holds.append(TrackHold(t0, t1, phys, key))

    # -- runs and motion -------------------------------------------------------------------

    def add_run(self, key: str, run: Any, bodies: Sequence[TrackBody],
                drawn: Sequence[Mobject], *, slowdown: float, phys_t: float = 0.0) -> None:
        """Register ``run`` and the mobjects that draw its bodies (placed at ``phys_t``)."""
        if key in self.track_runs:
            raise ValueError(f"run key {key!r} is already used")
        if len(bodies) != len(drawn):
            raise ValueError("one drawn mobject per tracked body")
        if not slowdown > 0:
            raise ValueError(f"slowdown must be > 0, got {slowdown!r}")
        self.track_runs[key] = run
        self.track_bodies[key] = tuple(bodies)
        self.track_mobjects[key] = tuple(drawn)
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
        subcaption: str | None = None,
        spoken: str | None = None,
    ) -> float:
        """Move the bodies of ``key`` from the current physical time to about ``phys_t1``.

        The play lasts ``(phys_t1 - t0) * slowdown`` of video, rounded to whole frames; the end
        time is moved onto the frame lattice so consecutive advances keep one steady pace.
        ``followers`` are ``(mobject, body position, offset)``: labels that ride with a body.
        Returns the physical time reached.
        """
        t0 = self._phys_now[key]
        slowdown = self._slowdown[key]
        fps = self.frame_rate
        n = round((phys_t1 - t0) * slowdown * fps)
        if n < 1:
            raise ValueError(f"advance of run {key!r} from t = {t0} s to {phys_t1} s is "
                             "shorter than one frame")
        t1 = t0 + n / (fps * slowdown)
        run = self.track_runs[key]
        # A run stopped at t_end knows nothing later: never step past it.
        limit = run.t_final if run.t_end is not None else math.inf
        if t1 > limit:
            if t1 - limit <= 1e-9 * max(1.0, limit):
                t1 = limit
            else:
                n -= 1
                t1 = t0 + n / (fps * slowdown)
                if n < 1:
                    raise ValueError(f"run {key!r} ends at t = {limit} s, less than a frame "
                                     f"after t = {t0} s")
        tracker = ValueTracker(t0)
        drawn = self.track_mobjects[key]
        bodies = self.track_bodies[key]

        def follow(index: int) -> Callable[[Mobject], None]:
            body = bodies[index]
            def updater(mobject: Mobject) -> None:
                row = run.positions(np.array([tracker.get_value()]))[0]
                mobject.move_to(body.to_scene(row[body.index]))
            return updater

        def ride(index: int, offset: np.ndarray) -> Callable[[Mobject], None]:
            def updater(mobject: Mobject) -> None:
                mobject.move_to(drawn[index].get_center() + offset)
            return updater

        for i, mobject in enumerate(drawn):
            mobject.add_updater(follow(i))
        riders = list(followers)
        for mobject, index, offset in riders:
            mobject.add_updater(ride(index, np.asarray(offset, dtype=float)))
        frame0 = self.frames
        # Scene.play itself: the frames of an advance are counted here, and they are a
        # segment of the track, not a hold.
        Scene.play(self, _AdvancePhysicalTime(tracker, t0, t1, n, fps))
        self.frames = frame0 + n
        for mobject in (*drawn, *(r[0] for r in riders)):
            mobject.clear_updaters()
        self.remove(tracker)
        self.place(key, t1)
        for mobject, index, offset in riders:
            mobject.move_to(drawn[index].get_center() + np.asarray(offset, dtype=float))
        self.track_segments.append(TrackSegment(frame0 / fps, self.frames / fps, t0, t1, key))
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
