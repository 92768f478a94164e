"""Read a rendered MP4 against its frame track: where each tracked body is seen in each frame.

Only the frames the track lists with bodies are measured. A frame may show several runs (lanes
side by side); each run's bodies are looked for inside the run's region of the frame only, by
their drawn colour: a ball with :func:`collision_lessons.verify.detect.detect_discs`, a block with
:func:`collision_lessons.verify.blocks.detect_blocks`; the fixed faces (a wall, the floor) by their
colour with :func:`find_face`. Nothing of the track's pixel positions is used to find a body: the
track only says which colours to look for, how big the bodies are and in which rectangle of the
frame their run is drawn. Runs shown in one frame must have regions that do not overlap
(:func:`region_conflicts`), so that no ball can be taken for another lane's. A marker (a dot on
a plot) is found the same way, as a disc of its colour inside its plot's region; its
observation has ``kind`` "marker", its plot's key as ``run`` and no metres (``px_per_m`` NaN).
A block with spring bumpers (``bumper_px``) is looked for by its coloured faces, and its seen
radius is the faces' half-length plus the bumper: the physics surface, the bumper's tip.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from collision_lessons.track import Track
from collision_lessons.verify.blocks import BlockSpec, detect_blocks
from collision_lessons.verify.detect import (
    DiscSpec,
    Sighting,
    detect_discs,
    hex_to_rgb,
    iter_frames,
    sample_rgb,
)

__all__ = ["FACE_SEARCH_PX", "FaceSighting", "Observation", "find_face", "observe",
           "region_conflicts"]

#: How far from the track's face position the drawn face line is looked for, in pixels.
FACE_SEARCH_PX = 12.0
#: A sample within this RGB distance of the face colour belongs to the face line.
FACE_TOLERANCE = 45.0
#: How far beyond each edge of the face stroke its neighbour's colour is read, in pixels.
FACE_OUTER_PX = 2.5
FACE_MIN_CONTRAST = 40.0


@dataclass(frozen=True)
class Observation:
    """One tracked body in one frame: what the track says and what the video shows."""

    frame: int
    run: str
    kind: str
    t_phys: float
    name: str
    x: float
    v: float
    track_px: float
    track_py: float
    seen: Sighting
    #: Unit vector of the body's world +x direction in pixel coordinates (y down).
    axis_px: tuple[float, float]
    #: Pixels per metre along the track.
    px_per_m: float

    @property
    def error_px(self) -> float:
        return math.hypot(self.seen.x - self.track_px, self.seen.y - self.track_py)

    @property
    def seen_along(self) -> float:
        """Seen centre projected on the motion axis (pixels, from the frame origin)."""
        return self.seen.x * self.axis_px[0] + self.seen.y * self.axis_px[1]


def _axis_px(body: dict[str, Any]) -> tuple[float, float]:
    ax, ay = float(body["axis"][0]), float(body["axis"][1])
    return ax, -ay  # scene y is up, pixel y is down


@dataclass(frozen=True)
class FaceSighting:
    """Where a fixed face (wall, floor) is seen in one frame: ``along`` is the face's position
    on its neighbour's motion axis (pixels, as :attr:`Observation.seen_along`), None if not
    found."""

    frame: int
    run: str
    index: int
    along: float | None
    track_along: float


def region_conflicts(track: Track) -> list[str]:
    """Frames that show two runs whose regions overlap (their balls could be confused), one
    message per pair of runs."""
    regions = track.data["regions"]
    found: dict[tuple[str, str], int] = {}
    for f in track.tracked_frames():
        runs = [entry["run"] for entry in f["shown"]] + [m["marker"] for m in f["markers"]]
        for i, a in enumerate(runs):
            for b in runs[i + 1:]:
                ra, rb = regions[a], regions[b]
                if ra[0] < rb[2] and rb[0] < ra[2] and ra[1] < rb[3] and rb[1] < ra[3]:
                    found.setdefault((a, b), f["frame"])
    return [f"runs {a} and {b} are shown together (first in frame {k}) in overlapping "
            "regions of the frame: draw them apart" for (a, b), k in found.items()]


def _observe_markers(index: int, img: np.ndarray, track: Track, entries: list[dict[str, Any]]
                     ) -> list[Observation]:
    """Every marker of one frame, found as a disc of its colour in its plot's region."""
    out = []
    for m in entries:
        plot = track.data["plots"][m["marker"]]
        crop, dx, dy = _crop(img, track.data["regions"][m["marker"]])
        (seen,) = detect_discs(crop, [DiscSpec(m["marker"], hex_to_rgb(plot["colour"]),
                                               float(plot["radius_px"]))])
        if seen.status == "seen":
            seen = Sighting(seen.name, seen.status, seen.x + dx, seen.y + dy, seen.radius,
                            seen.edge_fraction, seen.rms_px)
        out.append(Observation(
            frame=index, run=m["marker"], kind="marker", t_phys=math.nan, name=m["marker"],
            x=float(m["x"]), v=math.nan, track_px=float(m["px"]), track_py=float(m["py"]),
            seen=seen, axis_px=(1.0, 0.0), px_per_m=math.nan))
    return out


def _crop(img: np.ndarray, region: list[float]) -> tuple[np.ndarray, int, int]:
    """The part of ``img`` inside ``region`` (pixels, whole pixels that touch it) and the
    offset of its top-left pixel."""
    h, w = img.shape[:2]
    c0, r0 = max(math.floor(region[0]), 0), max(math.floor(region[1]), 0)
    c1, r1 = min(math.ceil(region[2]), w), min(math.ceil(region[3]), h)
    return img[r0:r1, c0:c1], c0, r0


def _against_fixed(run: dict[str, Any], meta: dict[str, dict[str, Any]],
                   faces: list[dict[str, Any]]) -> dict[str, tuple[float, float]]:
    """For each block that touches a fixed body (a floor, a wall), the outward pixel normal of
    the face it touches it with."""
    out = {}
    for face in faces:
        m = meta[face["neighbour"]]
        if m["shape"] != "block":
            continue
        ax, ay = _axis_px(m)
        # The fixed body lies before the block along the line (below, left) or after it.
        before = int(face["index"]) < int(m["index"])
        out[face["neighbour"]] = (-ax, -ay) if before else (ax, ay)
    return out


def _detect(img: np.ndarray, bodies: list[dict[str, Any]], meta: dict[str, dict[str, Any]],
            region: list[float], skip: dict[str, tuple[float, float]] | None = None
            ) -> list[Sighting]:
    """Every body of one run in ``img``, looked for inside ``region``, in device coordinates
    of the whole frame; a block's ``radius`` is its half-size along its line; ``skip`` names
    the face of a block not to measure (the one against the floor)."""
    crop, dx, dy = _crop(img, region)
    discs = [b for b in bodies if meta[b["name"]]["shape"] == "disc"]
    blocks = [b for b in bodies if meta[b["name"]]["shape"] == "block"]
    found: dict[str, Sighting] = {}
    if discs:
        specs = [DiscSpec(b["name"], hex_to_rgb(b["colour"]), meta[b["name"]]["radius_px"])
                 for b in discs]
        for seen in detect_discs(crop, specs):
            found[seen.name] = seen
    if blocks:
        specs_b = []
        for b in blocks:
            m = meta[b["name"]]
            along_x = abs(float(m["axis"][0])) >= abs(float(m["axis"][1]))
            # The coloured block's own half-length: its bumpers, if any, lie beyond its faces.
            face = float(m["radius_px"]) - float(m["bumper_px"])
            half = (face, m["across_px"]) if along_x else (m["across_px"], face)
            specs_b.append(BlockSpec(b["name"], hex_to_rgb(b["colour"]), float(half[0]),
                                     float(half[1]), along_x=along_x,
                                     skip=(skip or {}).get(b["name"])))
        for seen in detect_blocks(crop, specs_b):
            found[seen.name] = seen
    out = []
    for b in bodies:
        seen = found[b["name"]]
        if seen.status == "seen":
            # A block's radius is its physics surface: the seen faces plus its bumper.
            bumper = float(meta[b["name"]]["bumper_px"])
            seen = Sighting(seen.name, seen.status, seen.x + dx, seen.y + dy,
                            seen.radius + bumper, seen.edge_fraction, seen.rms_px)
        out.append(seen)
    return out


def observe(video: Path, track: Track, *, frames: Iterable[int] | None = None
            ) -> tuple[list[Observation], list[FaceSighting]]:
    """Every tracked body (and fixed face) of every run in every tracked frame (or in
    ``frames`` only)."""
    by_frame = {f["frame"]: f for f in track.tracked_frames()}
    wanted = set(by_frame) if frames is None else set(frames) & set(by_frame)
    meta = {key: {b["name"]: b for b in bodies} for key, bodies in track.data["bodies"].items()}
    regions = track.data["regions"]
    faces = track.data.get("faces", {})
    ppu = float(track.data["pixels_per_unit"])
    out: list[Observation] = []
    seen_faces: list[FaceSighting] = []
    if not wanted:
        return out, seen_faces
    # Per run, the last frame measured: a held frame decodes to the same pixels as the one
    # before it, so it gives the same measurement.
    last: dict[str, tuple[np.ndarray, list[Sighting]]] = {}
    for index, _pts, img in iter_frames(video, wanted, fps=track.fps):
        out.extend(_observe_markers(index, img, track, by_frame[index]["markers"]))
        for entry in by_frame[index]["shown"]:
            run = entry["run"]
            part = _crop(img, regions[run])[0]
            previous = last.get(run)
            if previous is not None and np.array_equal(previous[0], part):
                sightings = previous[1]
            else:
                sightings = _detect(img, entry["bodies"], meta[run], regions[run],
                                    _against_fixed(track.data["runs"][run], meta[run],
                                                   faces.get(run, [])))
                last[run] = (part, sightings)
            for b, seen in zip(entry["bodies"], sightings, strict=True):
                m = meta[run][b["name"]]
                out.append(Observation(
                    frame=index, run=run, kind=entry["kind"], t_phys=float(entry["t_phys"]),
                    name=b["name"], x=float(b["x"]), v=float(b["v"]), track_px=float(b["px"]),
                    track_py=float(b["py"]), seen=seen, axis_px=_axis_px(m),
                    px_per_m=float(m["scale"]) * ppu,
                ))
            for face in faces.get(run, ()):
                m = meta[run][face["neighbour"]]
                axis = _axis_px(m)
                r = float(m["across_px"])
                offsets = [sign * (r + 3.0 + 3.0 * k) for k in range(4) for sign in (-1.0, 1.0)]
                point = (float(face["px"]), float(face["py"]))
                shift = find_face(img, face["colour"], point, axis, offsets)
                track_along = point[0] * axis[0] + point[1] * axis[1]
                seen_faces.append(FaceSighting(index, run, int(face["index"]),
                                               None if shift is None else track_along + shift,
                                               track_along))
    return out, seen_faces


def _crossing(prof: np.ndarray, s: np.ndarray, inner: np.ndarray, outer: np.ndarray
              ) -> float | None:
    """Where the coverage of ``inner`` against ``outer`` crosses 1/2 along ``prof`` (which runs
    from outer to inner)."""
    d = inner - outer
    dd = float(d @ d)
    if dd < FACE_MIN_CONTRAST**2:
        return None
    alpha = (prof - outer) @ d / dd
    above = np.nonzero(alpha >= 0.5)[0]
    if len(above) == 0 or above[0] == 0:
        return None
    i = int(above[0])
    a0, a1 = alpha[i - 1], alpha[i]
    return float(s[i - 1] + (s[i] - s[i - 1]) * (0.5 - a0) / (a1 - a0))


def _runs(masks: np.ndarray) -> list[list[tuple[int, int]]]:
    """Per row of the 2-D boolean ``masks``, its runs of True: (first index, last index) of
    each, in order."""
    padded = np.zeros((masks.shape[0], masks.shape[1] + 2), dtype=np.int8)
    padded[:, 1:-1] = masks
    edges = np.diff(padded, axis=1)
    rows, starts = np.nonzero(edges == 1)
    _, ends = np.nonzero(edges == -1)
    found: list[list[tuple[int, int]]] = [[] for _ in range(masks.shape[0])]
    for row, a, b in zip(rows, starts, ends - 1, strict=True):
        found[int(row)].append((int(a), int(b)))
    return found


def find_face(img: np.ndarray, colour: str, point: tuple[float, float],
              normal: tuple[float, float], offsets: Iterable[float]) -> float | None:
    """Where a straight face line (a wall's face, the floor's surface) is drawn, from pixels.

    The face is expected near ``point`` (pixels) and perpendicular to ``normal``; it is sampled
    along ``normal`` on lines shifted by each of ``offsets`` pixels along the face (beside the
    ball, which may cover the face where it touches). On each line the stroke of the face colour
    nearest ``point`` is found, each of its two edges located where the coverage crosses 1/2
    (against whatever lies beyond that edge, as for the balls), and the face is the midpoint of
    the two edges: the centre line of the stroke, which is where Manim puts the line. Returns
    the median signed shift of the face from ``point`` along ``normal`` in pixels, or None when
    no line shows the face.
    """
    c = np.asarray(hex_to_rgb(colour), dtype=float)
    nx, ny = normal
    tx, ty = -ny, nx
    step = 0.25
    s = np.arange(-FACE_SEARCH_PX, FACE_SEARCH_PX + 1e-9, step)
    beyond = round(FACE_OUTER_PX / step)
    shifts = []
    h, w = img.shape[:2]
    shift = np.asarray(list(offsets), dtype=float)[:, None]
    xs = point[0] + tx * shift + nx * s
    ys = point[1] + ty * shift + ny * s
    inside_frame = ((xs.min(axis=1) >= 0) & (ys.min(axis=1) >= 0) & (xs.max(axis=1) <= w)
                    & (ys.max(axis=1) <= h))
    # Every line in one call: the samples are computed element by element, as line by line.
    profiles = sample_rgb(img, xs[inside_frame], ys[inside_frame])
    strokes = np.sqrt(np.sum((profiles - c) ** 2, axis=2)) < FACE_TOLERANCE
    for prof, runs in zip(profiles, _runs(strokes), strict=True):
        if not runs:
            continue
        centres = [float(s[a:b + 1].mean()) for a, b in runs]
        a, b = runs[int(np.argmin(np.abs(centres)))]
        if a - beyond < 0 or b + beyond >= len(s):
            continue
        inner = prof[(a + b) // 2]
        left = _crossing(prof[a - beyond: a + 1], s[a - beyond: a + 1], inner, prof[a - beyond])
        right = _crossing(prof[b: b + beyond + 1][::-1], s[b: b + beyond + 1][::-1], inner,
                          prof[b + beyond])
        if left is None or right is None:
            continue
        shifts.append((left + right) / 2)
    return float(np.median(shifts)) if shifts else None
