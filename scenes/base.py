"""``LessonScene``: the shared machinery of every lesson scene.

* The lesson: given explicitly (``Scene(lesson=...)``, as the pipeline does), else chosen by
  :func:`scenes.params.lesson_for_scene` (``$COLLISION_LESSON``, else the first lesson of this
  scene).
  Parameters are checked when the lesson is loaded and the scene's physics is computed in
  :meth:`LessonScene.prepare`, both before the first frame.
* Time: every ``play`` and ``wait`` lasts a whole number of frames, counted in ``self.frames``, so
  the video's length is known exactly from the scene's own timeline (``self.video_duration``).
* Motion: a ``ValueTracker`` holds physical time; during :meth:`LessonScene.advance` each ball's
  updater places it at ``Run.positions([t])`` through its :class:`TrackBody` mapping. The core's
  trajectory is closed-form, so nothing is stepped. Updaters exist only during ``advance``; a wait
  with an updater attached is refused, so every wait is one frozen frame (Manim's static shortcut).
* Narration: :meth:`LessonScene.say` adds a subcaption paced for reading and never lets two
  captions overlap; Manim writes them as an ``.srt`` beside the MP4.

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
from typing import Any, NamedTuple

import numpy as np
from manim import (
    Animation,
    FadeOut,
    Mobject,
    Scene,
    Text,
    ValueTracker,
    Wait,
    config,
    linear,
)
from manim.mobject.text.tex_mobject import SingleStringMathTex

from scenes import theme
from scenes.params import SCENES, Lesson, LessonError, lesson_for_scene

__all__ = [
    "READING_WORDS_PER_SECOND",
    "LessonScene",
    "TrackBody",
    "TrackHold",
    "TrackSegment",
]

#: Reading pace of the captions: Class XI learners, often in their second language.
READING_WORDS_PER_SECOND = 2.8
#: Time to find the caption before reading it.
CAPTION_LEAD_S = 0.5
#: A caption stays at least this long.
CAPTION_MIN_S = 2.0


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
        return np.asarray(self.origin) + np.multiply.outer(x, np.asarray(self.axis)) * self.scale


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
        self.mobject.set_value(value)


class LessonScene(Scene):
    """Base of the lesson scenes; subclasses implement :meth:`prepare` and :meth:`construct`."""

    def __init__(self, *args: Any, lesson: Lesson | None = None, **kwargs: Any) -> None:
        name = self.scene_name()
        self.lesson = lesson if lesson is not None else lesson_for_scene(name)
        if self.lesson.scene != name:
            raise LessonError(f"this lesson belongs to scene {self.lesson.scene}, not {name}",
                              lesson=self.lesson.name, scene=name)
        self.params = self.lesson.params
        self.frames = 0
        self.track_segments: list[TrackSegment] = []
        self.track_holds: list[TrackHold] = []
        self.track_runs: dict[str, Any] = {}
        self.track_bodies: dict[str, tuple[TrackBody, ...]] = {}
        self.shown_texts: list[Mobject] = []
        self.track_mobjects: dict[str, tuple[Mobject, ...]] = {}
        self._slowdown: dict[str, float] = {}
        self._phys_now: dict[str, float] = {}
        self._resting: str | None = None
        self._caption_end_frame = 0
        self._fps = float(config.frame_rate)
        #: Seconds into the video of a telling frame for the poster (read by the pipeline).
        self.poster_time: float | None = None
        super().__init__(*args, **kwargs)

    @classmethod
    def scene_name(cls) -> str:
        """The lesson scene this class is (itself or the registered scene it extends)."""
        for klass in cls.__mro__:
            if klass.__name__ in SCENES:
                return klass.__name__
        return cls.__name__

    # -- set-up ----------------------------------------------------------------------------

    def setup(self) -> None:
        self.camera.background_color = theme.BACKGROUND
        self.camera.init_background()
        try:
            self.prepare()
        except LessonError:
            raise
        except ValueError as error:
            # The core refused a value: say which lesson it came from.
            raise LessonError(str(error), lesson=self.lesson.name,
                              scene=self.scene_name()) from error

    def prepare(self) -> None:
        """Compute the scene's physics from ``self.params`` (no drawing)."""

    # -- time --------------------------------------------------------------------------------

    @property
    def frame_rate(self) -> float:
        """Frames per second of this render (read when the scene was created)."""
        return self._fps

    @property
    def video_duration(self) -> float:
        """Length of the video so far, from the scene's own frame count (seconds)."""
        return self.frames / self.frame_rate

    def _n_frames(self, seconds: float) -> int:
        if not (math.isfinite(seconds) and seconds > 0):
            raise ValueError(f"duration must be > 0 s, got {seconds!r}")
        return max(1, round(seconds * self.frame_rate))

    def play(self, *args: Any, run_time: float = 1.0, subcaption: str | None = None,
             **kwargs: Any) -> None:
        """``Scene.play`` lasting a whole number of frames (``run_time`` rounded to frames)."""
        if len(args) == 1 and isinstance(args[0], Wait):
            raise TypeError("use LessonScene.wait for waits")
        for anim in args:
            # FadeOut adds its mobject back for the fade, so fading out what is already gone
            # makes it flash back on screen for the length of the fade.
            if isinstance(anim, FadeOut) and not self.shows(anim.mobject):
                raise RuntimeError(f"FadeOut of {anim.mobject!r}, which is not on screen")
        n = self._n_frames(run_time)
        frame0 = self.frames
        super().play(*args, run_time=(n - 0.5) / self.frame_rate, **kwargs)
        self._after(frame0, n)
        if subcaption:
            self.say(subcaption, at_frame=frame0)

    def shows(self, mobject: Mobject) -> bool:
        """Whether any part of ``mobject`` is on screen (a group may be shown part by part)."""
        on_screen = set(self.get_mobject_family_members())
        return any(m in on_screen for m in mobject.get_family())

    def wait(self, duration: float = 1.0, stop_condition: Callable[[], bool] | None = None,
             frozen_frame: bool | None = None) -> None:
        """A frozen frame held ``duration`` seconds (rounded to frames); refuses updaters."""
        moving = [m for m in self.get_mobject_family_members() if m.updaters]
        if moving or self.updaters or stop_condition is not None:
            raise RuntimeError(
                f"wait with an updater attached ({moving[:3]}): remove updaters before waiting "
                "so the frame is frozen"
            )
        n = self._n_frames(duration)
        frame0 = self.frames
        # A frozen wait writes int(run_time * fps) frames: n + 1/2 frames gives exactly n.
        Scene.play(self, Wait(run_time=(n + 0.5) / self.frame_rate, frozen_frame=True))
        self._after(frame0, n)

    def _after(self, frame0: int, n: int) -> None:
        self.frames = frame0 + n
        key = self._resting
        if key is not None:
            t0, t1 = frame0 / self.frame_rate, self.frames / self.frame_rate
            phys = self._phys_now[key]
            last = self.track_holds[-1] if self.track_holds else None
            if last is not None and last.run_key == key and last.phys_t == phys and \
                    math.isclose(last.video_t1, t0):
                self.track_holds[-1] = last._replace(video_t1=t1)
            else:
                self.track_holds.append(TrackHold(t0, t1, phys, key))

    # -- what is shown ---------------------------------------------------------------------

    def add(self, *mobjects: Mobject) -> LessonScene:
        for mobject in mobjects:
            for member in mobject.get_family():
                if isinstance(member, Text | SingleStringMathTex) and \
                        not any(member is seen for seen in self.shown_texts):
                    self.shown_texts.append(member)
        super().add(*mobjects)
        return self

    def say(self, content: str, *, at_frame: int | None = None) -> float:
        """Add a caption starting now (after the previous one ends), sized for reading.

        Returns its duration in seconds. Waits first if the previous caption is still showing.
        """
        if at_frame is None:
            if self.frames < self._caption_end_frame:
                self.wait((self._caption_end_frame - self.frames) / self.frame_rate)
            at_frame = self.frames
        elif at_frame < self._caption_end_frame:
            raise RuntimeError(f"caption {content!r} would start while the previous one is "
                               "still showing; call finish_caption() first")
        words = len(content.split())
        duration = max(CAPTION_MIN_S, CAPTION_LEAD_S + words / READING_WORDS_PER_SECOND)
        n = self._n_frames(duration)
        offset = at_frame / self.frame_rate - self.time
        self.add_subcaption(content, duration=n / self.frame_rate, offset=offset)
        self._caption_end_frame = at_frame + n
        return n / self.frame_rate

    def mark_poster(self) -> None:
        """Make the frame shown now the poster (the first call wins)."""
        if self.poster_time is None:
            self.poster_time = self.video_duration

    def finish_caption(self, extra: float = 0.0) -> None:
        """Hold the frame until the current caption has been read (plus ``extra`` seconds)."""
        remaining = self._caption_end_frame - self.frames + round(extra * self.frame_rate)
        if remaining > 0:
            self.wait(remaining / self.frame_rate)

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

    def bodies_at_rest(self, key: str | None) -> None:
        """Say that from now on the bodies of ``key`` are fully drawn at rest (or, with None,
        that they are about to fade or go)."""
        self._resting = key

    def advance(
        self,
        key: str,
        phys_t1: float,
        *,
        followers: Iterable[tuple[Mobject, int, np.ndarray]] = (),
        subcaption: str | None = None,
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
        was_resting, self._resting = self._resting, None
        Scene.play(self, _AdvancePhysicalTime(tracker, t0, t1, n, fps))
        self.frames = frame0 + n
        for mobject in (*drawn, *(r[0] for r in riders)):
            mobject.clear_updaters()
        self.remove(tracker)
        self.place(key, t1)
        for mobject, index, offset in riders:
            mobject.move_to(drawn[index].get_center() + np.asarray(offset, dtype=float))
        self.track_segments.append(TrackSegment(frame0 / fps, self.frames / fps, t0, t1, key))
        self._resting = was_resting
        if subcaption:
            self.say(subcaption, at_frame=frame0)
        return t1

    # -- mappings ----------------------------------------------------------------------------

    def world_to_scene(self, key: str, index: int, x: float | np.ndarray) -> np.ndarray:
        """Scene point(s) of body ``index`` (position in ``track_bodies[key]``) at ``x`` metres."""
        return self.track_bodies[key][index].to_scene(x)

    def scene_to_pixel(self, points: np.ndarray) -> np.ndarray:
        """Continuous pixel coordinates ``(x right, y down)`` of scene points, as the Cairo
        camera draws them: pixel ``(i, j)`` covers ``[i, i+1) x [j, j+1)``, so a disc centred at
        ``(px, py)`` has its pixel-index centroid at ``(px - 0.5, py - 0.5)``."""
        cam = self.camera
        p = np.atleast_2d(np.asarray(points, dtype=float)) - np.asarray(cam.frame_center)
        px = p[:, 0] * cam.pixel_width / cam.frame_width + cam.pixel_width / 2
        py = -p[:, 1] * cam.pixel_height / cam.frame_height + cam.pixel_height / 2
        out = np.stack([px, py], axis=1)
        return out[0] if np.ndim(points) == 1 else out

    def world_to_pixel(self, key: str, index: int, x: float | np.ndarray) -> np.ndarray:
        return self.scene_to_pixel(self.world_to_scene(key, index, x))

    # -- small helpers shared by scenes ----------------------------------------------------

    def title_card(self, subtitle: str | None = None) -> Mobject:
        """The lesson title at the top (scaled down only if it would not fit)."""
        title = theme.text(self.lesson.title, theme.TITLE)
        if title.width > config.frame_width - 1.0:
            title.scale_to_fit_width(config.frame_width - 1.0)
        title.move_to([0, theme.TITLE_Y, 0])
        return title
