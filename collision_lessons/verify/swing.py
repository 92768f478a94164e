"""A hanging block's swing, as the video shows it: the apex against the lesson's numbers.

A swing run (``model`` "swing": :func:`collision_core.swing_run`) is a dart stuck in a block
hanging from strings, swinging up. Its apex is read from the video alone: the seen heights of
the block (its centre, along the perpendicular of its line, upwards) in the moving frames within
``WINDOW`` of the apex time are fitted with a polynomial of degree ``DEGREE`` in time, and the
seen apex is that polynomial's largest value in the window (so it does not depend on a frame
falling on the apex; for a swing of up to 90 degrees the quartic's own error over the window is
under 1e-3 of the rise). It is compared with where the lesson's own numbers put it, worked out
by the core from ``lessons.toml`` alone (:meth:`scenes.kit.params.LessonParams.swings`): the
rest position of the block drawn, plus ``H = V^2/(2 g)`` with ``V = m v/(m + M)``
(:func:`collision_core.perfectly_inelastic`, :func:`collision_core.swing_height`), in pixels.
The bound is the apex bound (1 px at 1080p).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from collision_lessons.track import Track
from collision_lessons.verify.compare import series_of
from collision_lessons.verify.measure import Observation

__all__ = ["DEGREE", "MIN_FRAMES", "WINDOW", "SwingCheck", "swing_checks"]

#: The frames within this fraction of the apex time from it are fitted.
WINDOW = 0.5
DEGREE = 4
MIN_FRAMES = 9


@dataclass(frozen=True)
class SwingCheck:
    """One ballistic pendulum of the lesson: its apex seen against ``V^2/(2 g)``."""

    what: str
    run: str | None
    expected_m: float
    seen_m: float | None
    diff_px: float | None
    angle_deg: float | None
    n_frames: int
    note: str = ""


def _up_px(body: dict[str, Any]) -> tuple[float, float]:
    """The unit pixel vector (y down) of "up" for a body hanging below its pivots: its line's
    axis turned a quarter turn counter-clockwise in the scene."""
    ax, ay = float(body["axis"][0]), float(body["axis"][1])
    return -ay, -ax


def _rest_px(track: Track, body: dict[str, Any]) -> tuple[float, float]:
    """Where the track's mapping draws the body at the bottom of its swing (pixels)."""
    ppu = float(track.data["pixels_per_unit"])
    centre = track.data["frame_center"]
    rest = float(body["rest"])
    x = float(body["origin"][0]) + float(body["axis"][0]) * float(body["scale"]) * rest
    y = float(body["origin"][1]) + float(body["axis"][1]) * float(body["scale"]) * rest
    return ((x - float(centre[0])) * ppu + track.width / 2,
            -(y - float(centre[1])) * ppu + track.height / 2)


def swing_checks(track: Track, obs: Sequence[Observation], swings: Sequence[Any]
                 ) -> list[SwingCheck]:
    """One :class:`SwingCheck` per swing the lesson describes (``params.swings()``)."""
    from collision_core import perfectly_inelastic, swing_height

    out = []
    for want in swings:
        expected = swing_height(perfectly_inelastic(want.m, want.M, want.v, 0.0), want.g)
        found = None
        for run, record in track.data["runs"].items():
            masses = [float(b["mass"]) for b in record["bodies"]]
            if record.get("model") == "swing" and masses == [want.m, want.M] and \
                    float(record["bodies"][0]["v"]) == want.v and \
                    math.isclose(float(record["gravity"]), want.g, rel_tol=1e-12):
                found = run
        if found is None:
            out.append(SwingCheck(want.what, None, expected, None, None, None, 0,
                                  "no swing run of the track is this dart and block"))
            continue
        record = track.data["runs"][found]
        block = next(b for b in track.data["bodies"][found] if int(b["index"]) == 1)
        t_apex = float(record["swing"]["t_apex"])
        up = _up_px(block)
        px_per_m = float(block["scale"]) * float(track.data["pixels_per_unit"])
        series = [o for o in series_of(obs, found).get(block["name"], [])
                  if abs(o.t_phys - t_apex) <= WINDOW * t_apex]
        if len(series) < MIN_FRAMES:
            out.append(SwingCheck(want.what, found, expected, None, None, None, len(series),
                                  f"not read: {len(series)} seen frames near the apex, fewer "
                                  f"than {MIN_FRAMES}"))
            continue
        t = np.array([o.t_phys for o in series]) - t_apex
        height = np.array([o.seen.x * up[0] + o.seen.y * up[1] for o in series])
        coefficients = np.polyfit(t, height, DEGREE)
        grid = np.linspace(t.min(), t.max(), 4001)
        values = np.polyval(coefficients, grid)
        k = int(np.argmax(values))
        if k in (0, len(grid) - 1):
            out.append(SwingCheck(want.what, found, expected, None, None, None, len(series),
                                  "not read: the apex is outside the frames shown"))
            continue
        rest = _rest_px(track, block)
        bottom = rest[0] * up[0] + rest[1] * up[1]
        seen_m = (float(values[k]) - bottom) / px_per_m
        diff = float(values[k]) - (bottom + expected * px_per_m)
        length = float(record["swing"]["length"])
        angle = math.degrees(math.acos(1.0 - seen_m / length)) if 0 <= seen_m <= length \
            else None
        out.append(SwingCheck(want.what, found, expected, seen_m, diff, angle, len(series)))
    return out
