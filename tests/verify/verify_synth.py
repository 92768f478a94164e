"""Synthetic lesson-like videos with known ball tracks, for testing the checker itself.

Discs are drawn with exact area coverage (supersampled 8 x 8 per pixel, pixel ``(col, row)``
covering ``[col, col + 1] x [row, row + 1]`` as in Cairo) on the theme's background, then encoded
the way Manim encodes (H.264, yuv420p, crf 23) and decoded again by the checker.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from fractions import Fraction
from pathlib import Path

import av
import numpy as np

from collision_core import Body, simulate
from scenes.heavy_on_light_twice_u import HeavyOnLightTwiceUParams
from scenes.kit import theme
from scenes.kit.motion import DrawnBody
from scenes.rebound_height_derivation import ReboundHeightDerivationParams

SUPERSAMPLE = 8


@dataclass(frozen=True)
class Disc:
    x: float
    y: float
    r: float
    rgb: tuple[int, int, int]


@dataclass(frozen=True)
class Box:
    """A filled rectangle drawn over the discs (a label or an arrow)."""

    x0: float
    y0: float
    x1: float
    y1: float
    rgb: tuple[int, int, int]


def _coverage_disc(h: int, w: int, d: Disc) -> tuple[slice, slice, np.ndarray]:
    c0, c1 = max(int(d.x - d.r) - 1, 0), min(int(d.x + d.r) + 2, w)
    r0, r1 = max(int(d.y - d.r) - 1, 0), min(int(d.y + d.r) + 2, h)
    sub = (np.arange(SUPERSAMPLE) + 0.5) / SUPERSAMPLE
    xs = (np.arange(c0, c1)[:, None] + sub[None, :]).ravel()
    ys = (np.arange(r0, r1)[:, None] + sub[None, :]).ravel()
    inside = (xs[None, :] - d.x) ** 2 + (ys[:, None] - d.y) ** 2 <= d.r * d.r
    cov = inside.reshape(r1 - r0, SUPERSAMPLE, c1 - c0, SUPERSAMPLE).mean(axis=(1, 3))
    return slice(r0, r1), slice(c0, c1), cov


def _coverage_box(h: int, w: int, b: Box) -> tuple[slice, slice, np.ndarray]:
    c0, c1 = max(int(b.x0), 0), min(int(b.x1) + 1, w)
    r0, r1 = max(int(b.y0), 0), min(int(b.y1) + 1, h)
    cx = np.clip(np.minimum(np.arange(c0, c1) + 1, b.x1) - np.maximum(np.arange(c0, c1), b.x0),
                 0, 1)
    cy = np.clip(np.minimum(np.arange(r0, r1) + 1, b.y1) - np.maximum(np.arange(r0, r1), b.y0),
                 0, 1)
    return slice(r0, r1), slice(c0, c1), np.outer(cy, cx)


def draw(w: int, h: int, background: tuple[int, int, int], discs: Sequence[Disc],
         boxes: Sequence[Box] = (), under: Sequence[Box] = ()) -> np.ndarray:
    """One RGB frame: ``under`` boxes (e.g. the track line), then discs, then ``boxes``."""
    img = np.empty((h, w, 3), dtype=np.uint8)
    img[:] = background
    for item in [*under, *discs, *boxes]:
        rs, cs, cov = (_coverage_disc(h, w, item) if isinstance(item, Disc)
                       else _coverage_box(h, w, item))
        region = img[rs, cs].astype(float)
        region += cov[:, :, None] * (np.asarray(item.rgb, dtype=float) - region)
        img[rs, cs] = np.clip(np.rint(region), 0, 255).astype(np.uint8)
    return img


def write_mp4(path: Path, frames: Iterable[np.ndarray], fps: int, crf: int = 23) -> Path:
    """Encode RGB frames as Manim does (libx264, yuv420p, crf 23)."""
    with av.open(str(path), mode="w") as out:
        stream = None
        for img in frames:
            if stream is None:
                stream = out.add_stream("libx264", rate=Fraction(fps))
                stream.width, stream.height = img.shape[1], img.shape[0]
                stream.pix_fmt = "yuv420p"
                stream.options = {"crf": str(crf)}
            for packet in stream.encode(av.VideoFrame.from_ndarray(img, format="rgb24")):
                out.mux(packet)
        assert stream is not None, "no frames to write"
        for packet in stream.encode():
            out.mux(packet)
    return path


# -- a synthetic lesson: a real core run, drawn by numpy, tracked by the real track builder ----

W, H, FPS = 854, 480, 15
#: Manim's frame at 854 x 480: 8 units high, so 60 px per unit.
FRAME_HEIGHT = 8.0
FRAME_WIDTH = FRAME_HEIGHT * W / H
BACKGROUND = (17, 20, 24)
FLOOR_RGB = (139, 148, 158)


class FakeCamera:
    pixel_width, pixel_height = W, H
    frame_width, frame_height = FRAME_WIDTH, FRAME_HEIGHT
    frame_center = np.zeros(3)
    background_color = "#111418"


class FakeLesson:
    def __init__(self, name: str) -> None:
        self.name = name


class FakeScene:
    """What :func:`collision_lessons.track.build_track` reads from a ``LessonScene``, with the
    scene's own mapping functions (so the track maps exactly as a real scene does)."""

    from scenes.kit.motion import LessonScene as _LS

    world_to_scene = _LS.world_to_scene
    scene_to_pixel = _LS.scene_to_pixel
    world_to_pixel = _LS.world_to_pixel

    def __init__(self, name: str, runs: dict, bodies: dict, segments: list, holds: list,
                 n_frames: int) -> None:
        self.camera = FakeCamera()
        self.frame_rate = float(FPS)
        self.frames = n_frames
        self.lesson = FakeLesson(name)
        self.track_runs = runs
        self.track_bodies = bodies
        self.track_segments = segments
        self.track_holds = holds


@dataclass(frozen=True)
class Breakage:
    """How a synthetic render departs from its track (all zero: a faithful render)."""

    offset_px: tuple[float, float] = (0.0, 0.0)
    delay_frames: int = 0
    radius_px: float = 0.0
    label_frames: tuple[int, ...] = ()


FAITHFUL = Breakage()


def render_synthetic(folder: Path, name: str, run, bodies, *, slowdown: float = 1.0,
                     hold_frames: int = 4, face=None, breakage: Breakage = FAITHFUL
                     ) -> tuple[Path, Path, FakeScene]:
    """Draw ``run`` frame by frame as a lesson scene would and write ``<name>.mp4`` and
    ``<name>.track.json``: ``hold_frames`` at rest, one segment of motion over the whole run,
    ``hold_frames`` at rest again. ``face`` = ``(x0, y0, x1, y1)`` scene units of a wall or floor
    line drawn in the floor colour. The track is always the faithful one; ``breakage`` only
    changes the pixels."""
    from collision_lessons.track import frame_times, write_track
    from scenes.kit.motion import TrackHold, TrackSegment

    n_move = round(run.t_final * slowdown * FPS)
    k0, k1 = hold_frames, hold_frames + n_move
    segments = [TrackSegment(k0 / FPS, k1 / FPS, 0.0, n_move / (FPS * slowdown), "r")]
    holds = [TrackHold(0.0, k0 / FPS, 0.0, "r"),
             TrackHold(k1 / FPS, (k1 + hold_frames) / FPS, segments[0].phys_t1, "r")]
    n_frames = k1 + hold_frames
    scene = FakeScene(name, {"r": run}, {"r": tuple(bodies)}, segments, holds, n_frames)
    t_of = {}
    for seg, is_hold in ((holds[0], True), (segments[0], False), (holds[1], True)):
        frames, times = frame_times(seg, is_hold, FPS, n_frames)
        for k, t in zip(frames, times, strict=True):
            t_of.setdefault(int(k), float(t))
    ppu = W / FRAME_WIDTH

    def frame(k: int) -> np.ndarray:
        shown = t_of[max(k - breakage.delay_frames, 0)]
        row = run.positions(np.array([shown]))[0]
        discs = []
        for pos, b in enumerate(bodies):
            px, py = scene.world_to_pixel("r", pos, row[b.index])
            r = b.radius_scene * ppu + breakage.radius_px
            discs.append(Disc(px + breakage.offset_px[0], py + breakage.offset_px[1], r,
                              _rgb(b.colour)))
        under = []
        if face is not None:
            (x0, y0), (x1, y1) = (scene.scene_to_pixel(np.array([face[0], face[1], 0.0])),
                                  scene.scene_to_pixel(np.array([face[2], face[3], 0.0])))
            half = 0.04 * ppu / 2  # Manim's stroke_width 4 is 0.04 units wide
            under.append(Box(min(x0, x1) - half, min(y0, y1) - half, max(x0, x1) + half,
                             max(y0, y1) + half, FLOOR_RGB))
        boxes = []
        if k in breakage.label_frames:
            d = discs[0]
            boxes.append(Box(d.x - 1.2 * d.r, d.y - 1.2 * d.r, d.x + 1.2 * d.r, d.y + 0.5 * d.r,
                             (242, 242, 242)))
        return draw(W, H, BACKGROUND, discs, boxes, under)

    video = write_mp4(folder / f"{name}.mp4", (frame(k) for k in range(n_frames)), FPS)
    track = write_track(scene, folder / f"{name}.track.json")
    return video, track, scene


def _rgb(colour: str) -> tuple[int, int, int]:
    s = colour.lstrip("#")
    return (int(s[0:2], 16), int(s[2:4], 16), int(s[4:6], 16))


# -- the synthetic lessons: the layouts of the real scenes --------------------------------

#: Scene units per metre on the track, and the track's height, as the two-ball scenes use.
SCALE = 2.5
RAIL_Y = -0.55
#: The bounce: floor height, ball column and scale as the rebound scene uses.
FLOOR_Y, BALL_X, BOUNCE_SCALE = -2.3, -5.0, 4.3


def two_ball_lesson(m1: float = 1.0, m2: float = 0.5, u1: float = 1.0, t_c: float = 0.97,
                    t_end: float = 2.0):
    r1, r2 = theme.ball_radius(m1) / SCALE, theme.ball_radius(m2) / SCALE
    bodies = [Body(m1, -r1 - u1 * t_c, u1, radius=r1, name="ball 1"),
              Body(m2, r2, 0.0, radius=r2, name="ball 2")]
    run = simulate(bodies, t_end=t_end)
    tracked = [DrawnBody("ball 1", m1, r1, theme.BALL_COLOURS[0], 0, (0.0, RAIL_Y, 0.0),
                         (1.0, 0.0, 0.0), SCALE),
               DrawnBody("ball 2", m2, r2, theme.BALL_COLOURS[1], 1, (0.0, RAIL_Y, 0.0),
                         (1.0, 0.0, 0.0), SCALE)]
    params = HeavyOnLightTwiceUParams(m1=m1, m2=m2, u1=u1)
    return run, tracked, params


def wall_lesson(m1: float = 0.1, u1: float = 1.5, t_c: float = 0.93, t_end: float = 1.8):
    r1 = theme.ball_radius(m1) / SCALE
    bodies = [Body(m1, -r1 - u1 * t_c, u1, radius=r1, name="ball 1"),
              Body(math.inf, 0.0, 0.0, radius=0.0, name="wall")]
    run = simulate(bodies, t_end=t_end)
    tracked = [DrawnBody("ball 1", m1, r1, theme.BALL_COLOURS[0], 0, (0.0, RAIL_Y, 0.0),
                         (1.0, 0.0, 0.0), SCALE)]
    face = (0.0, RAIL_Y - 1.1, 0.0, RAIL_Y + 1.1)
    return run, tracked, face


def bounce_lesson(h: float = 1.0, h_rebound: float = 0.6, g: float = 9.8, t_end: float = 2.3):
    e = math.sqrt(h_rebound / h)
    r = theme.ball_radius(0.057) / BOUNCE_SCALE
    bodies = [Body(math.inf, 0.0, 0.0, radius=0.0, name="floor"),
              Body(0.057, h + r, 0.0, radius=r, name="ball")]
    run = simulate(bodies, restitution=e, gravity=g, t_end=t_end)
    tracked = [DrawnBody("ball", 0.057, r, theme.BALL_COLOURS[0], 1, (BALL_X, FLOOR_Y, 0.0),
                         (0.0, 1.0, 0.0), BOUNCE_SCALE)]
    face = (BALL_X - 0.8, FLOOR_Y, BALL_X + 0.8, FLOOR_Y)
    params = ReboundHeightDerivationParams(h=h, h_rebound=h_rebound, g=g, bounces=3)
    return run, tracked, face, params




# -- several runs at once (lanes), and blocks ---------------------------------------------------

@dataclass(frozen=True)
class Lane:
    """One run of a synthetic render: drawn in ``region`` (scene units, None: the whole
    frame) with its bodies mapped as ``bodies`` say."""

    key: str
    run: object
    bodies: tuple
    region: tuple[float, float, float, float] | None


class FakeLaneScene(FakeScene):
    def __init__(self, name: str, lanes: Sequence[Lane], segments: list, holds: list,
                 n_frames: int) -> None:
        super().__init__(name, {lane.key: lane.run for lane in lanes},
                         {lane.key: lane.bodies for lane in lanes}, segments, holds, n_frames)
        self.track_regions = {lane.key: lane.region for lane in lanes}


def render_lanes(folder: Path, name: str, lanes: Sequence[Lane], *, t_end: float,
                 hold_frames: int = 4) -> tuple[Path, Path]:
    """Draw every lane's run at once (one segment each over ``[0, t_end]``, real time, held
    ``hold_frames`` before and after) and write ``<name>.mp4`` and its track. A body with
    shape "block" is drawn as a rectangle."""
    from collision_lessons.track import frame_times, write_track
    from scenes.kit.motion import TrackHold, TrackSegment

    n_move = round(t_end * FPS)
    k0, k1 = hold_frames, hold_frames + n_move
    t1 = n_move / FPS
    segments = [TrackSegment(k0 / FPS, k1 / FPS, 0.0, t1, lane.key) for lane in lanes]
    holds = [h for lane in lanes for h in (TrackHold(0.0, k0 / FPS, 0.0, lane.key),
                                           TrackHold(k1 / FPS, (k1 + hold_frames) / FPS, t1,
                                                     lane.key))]
    n_frames = k1 + hold_frames
    scene = FakeLaneScene(name, lanes, segments, holds, n_frames)
    t_of: dict[int, float] = {}
    for seg, is_hold in ((holds[0], True), (segments[0], False), (holds[1], True)):
        frames, times = frame_times(seg, is_hold, FPS, n_frames)
        for k, t in zip(frames, times, strict=True):
            t_of.setdefault(int(k), float(t))
    ppu = W / FRAME_WIDTH

    def frame(k: int) -> np.ndarray:
        discs, boxes = [], []
        for lane in lanes:
            row = lane.run.positions(np.array([t_of[k]]))[0]
            for pos, b in enumerate(lane.bodies):
                px, py = scene.world_to_pixel(lane.key, pos, row[b.index])
                if b.shape == "block":
                    hw, hh = b.radius * b.scale * ppu, b.half_across * b.scale * ppu
                    boxes.append(Box(px - hw, py - hh, px + hw, py + hh, _rgb(b.colour)))
                else:
                    discs.append(Disc(px, py, b.radius_scene * ppu, _rgb(b.colour)))
        return draw(W, H, BACKGROUND, discs, under=boxes)

    video = write_mp4(folder / f"{name}.mp4", (frame(k) for k in range(n_frames)), FPS)
    track = write_track(scene, folder / f"{name}.track.json")
    return video, track


def lane_of(key: str, y: float, m1: float, m2: float, u1: float, u2: float, e: float,
            *, t_c: float = 0.9, t_end: float = 1.8, block: bool = False) -> Lane:
    """A two-body collision drawn on a track at scene height ``y``, in the lane
    ``y -+ 1.15``; with ``block`` body 2 is a block (half-size across 1.5 times its half-width)."""
    r1, r2 = theme.ball_radius(m1) / SCALE, theme.ball_radius(m2) / SCALE
    bodies = [Body(m1, -r1 - u1 * t_c, u1, radius=r1, name="ball 1"),
              Body(m2, r2 - u2 * t_c, u2, radius=r2, name="ball 2")]
    run = simulate(bodies, restitution=e, t_end=t_end)
    shape = {"shape": "block", "across": 1.5 * r2} if block else {}
    tracked = (DrawnBody("ball 1", m1, r1, theme.BALL_COLOURS[0], 0, (0.0, y, 0.0),
                         (1.0, 0.0, 0.0), SCALE),
               DrawnBody("ball 2", m2, r2, theme.BALL_COLOURS[1], 1, (0.0, y, 0.0),
                         (1.0, 0.0, 0.0), SCALE, **shape))
    return Lane(key, run, tracked, (-7.0, y - 1.15, 7.0, y + 1.15))
