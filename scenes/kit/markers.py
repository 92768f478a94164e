"""``MarkerScene``: a lesson scene with dots that move along plots, recorded in the frame track.

A marker is a dot of the reserved colour ``theme.MARKER`` on a :class:`scenes.kit.plot.PlotAxes`
plot, always at ``(x, f(x))`` where ``f`` is the core function the plot draws (its name is
written into the track, so that verify computes ``f`` again from the core). The scene only moves
``x``: :meth:`MarkerScene.move_marker` plays a move in whole frames, frame ``k`` of ``n`` showing
``plot.x_between(x0, x1, k / n)``; after every play, wait, advance or move, each marker on screen
and not animated is recorded as held at its ``x``.

What the frame track reads (besides :class:`scenes.kit.motion.LessonScene`'s runs)
--------------------------------------------------------------------------------
``track_markers``
    ``key -> Marker``: its name, colour, drawn radius, plot and function.
``track_marker_moves``
    list of :class:`MarkerMove` ``(video_t0, video_t1, x0, x1, key)``.
``track_marker_holds``
    list of :class:`MarkerHold` ``(video_t0, video_t1, x, key)``.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any, NamedTuple

from manim import Animation, Mobject, Scene

from scenes.kit import theme
from scenes.kit.motion import LessonScene, Region
from scenes.kit.plot import PlotAxes

__all__ = ["MARKER_RADIUS", "Marker", "MarkerHold", "MarkerMove", "MarkerScene"]

#: Drawn radius of a marker (scene units): big enough to be found to a fraction of a pixel.
MARKER_RADIUS = 0.17


@dataclass(frozen=True)
class Marker:
    """A dot on a plot at ``(x, function(x))``; ``name`` is the core function's name (verify
    computes it again), ``region`` the rectangle of the frame the plot takes."""

    name: str
    colour: str
    radius: float
    plot: PlotAxes
    function: str
    f: Callable[[float], float]
    region: Region

    def point(self, x: float) -> Any:
        return self.plot.point(x, self.f(x))


class MarkerMove(NamedTuple):
    """A piece of video during which marker ``key`` moves from ``x0`` to ``x1``."""

    video_t0: float
    video_t1: float
    x0: float
    x1: float
    key: str


class MarkerHold(NamedTuple):
    """A piece of video during which marker ``key`` stays at ``x``."""

    video_t0: float
    video_t1: float
    x: float
    key: str


class _MoveMarker(Animation):
    """Moves a marker's dot so that frame ``k`` of the play shows ``x_between(x0, x1, k/n)``
    and the state after the play is exactly ``x1`` (as the motion kit's time tracker)."""

    def __init__(self, dot: Mobject, marker: Marker, x0: float, x1: float, n_frames: int,
                 fps: float) -> None:
        self.marker, self.x0, self.x1, self.n_frames, self.fps = marker, x0, x1, n_frames, fps
        super().__init__(dot, run_time=(n_frames - 0.5) / fps)

    def interpolate_mobject(self, alpha: float) -> None:
        if alpha >= 1.0:
            x = self.x1
        else:
            k = round(alpha * self.run_time * self.fps)
            x = self.marker.plot.x_between(self.x0, self.x1, k / self.n_frames)
        self.mobject.move_to(self.marker.point(x))


class MarkerScene(LessonScene):
    """A lesson scene with markers on plots (see the module docstring)."""

    def setup(self) -> None:
        self.track_markers: dict[str, Marker] = {}
        self.track_marker_moves: list[MarkerMove] = []
        self.track_marker_holds: list[MarkerHold] = []
        self._marker_dots: dict[str, Mobject] = {}
        self._marker_x: dict[str, float] = {}
        super().setup()

    def add_marker(self, key: str, plot: PlotAxes, f: Callable[[float], float],
                   function: str, x: float, region: Region, *,
                   radius: float = MARKER_RADIUS) -> Mobject:
        """Register a marker on ``plot`` at ``x`` and return its dot (not yet shown)."""
        if key in self.track_markers or key in self.track_runs:
            raise ValueError(f"marker key {key!r} is already used")
        marker = Marker(key, theme.MARKER, radius, plot, function, f, region)
        dot = theme.ball(radius, theme.MARKER)
        dot.move_to(marker.point(x))
        self.track_markers[key] = marker
        self._marker_dots[key] = dot
        self._marker_x[key] = x
        return dot

    def layout_bodies(self) -> list[Mobject]:
        """The runs' bodies and the markers' dots: no text may cover one."""
        return [*super().layout_bodies(), *self._marker_dots.values()]

    def marker_x(self, key: str) -> float:
        """Where marker ``key`` is now (its x)."""
        return self._marker_x[key]

    def move_marker(self, key: str, x1: float, run_time: float, *,
                    also: Sequence[Animation] = (), subcaption: str | None = None) -> None:
        """Move marker ``key`` along its plot to ``x1`` in ``run_time`` seconds (whole frames),
        playing ``also`` (drawing the curve it runs along) in the same frames."""
        marker, dot = self.track_markers[key], self._marker_dots[key]
        if not self.shows(dot):
            raise RuntimeError(f"marker {key!r} must be on screen to move")
        x0 = self._marker_x[key]
        fps = self.frame_rate
        n = self._n_frames(run_time)
        frame0 = self.frames
        move = _MoveMarker(dot, marker, x0, x1, n, fps)
        for animation in also:
            animation.run_time = move.run_time
        Scene.play(self, move, *also)
        self.frames = frame0 + n
        self._marker_x[key] = x1
        dot.move_to(marker.point(x1))
        self.track_marker_moves.append(MarkerMove(frame0 / fps, self.frames / fps, x0, x1, key))
        # The runs and the other markers on screen rest meanwhile.
        self._record_holds(frame0, {id(m) for a in (move, *also) for m in a.mobject.get_family()})
        self.check_layout()
        if subcaption:
            self.say(subcaption, at_frame=frame0)

    def _record_holds(self, frame0: int, animated: set[int], moved: Iterable[str] = ()) -> None:
        """The runs' holds (the motion kit), then the markers': every play, wait, advance and
        marker move ends here."""
        super()._record_holds(frame0, animated, moved)
        on_screen = set(self.get_mobject_family_members())
        t0, t1 = frame0 / self.frame_rate, self.frames / self.frame_rate
        for key, dot in self._marker_dots.items():
            if dot not in on_screen or any(id(m) in animated for m in dot.get_family()):
                continue
            x = self._marker_x[key]
            last = next((h for h in reversed(self.track_marker_holds) if h.key == key), None)
            if last is not None and last.x == x and math.isclose(last.video_t1, t0):
                self.track_marker_holds[self.track_marker_holds.index(last)] = \
                    last._replace(video_t1=t1)
            else:
                self.track_marker_holds.append(MarkerHold(t0, t1, x, key))
