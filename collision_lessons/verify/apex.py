"""Apex heights of a bouncing ball, read from the video against the lesson's parameters.

Under gravity, each flight between two floor contacts (and the drop before the first) is a
parabola in time; the apex read from the video is the vertex of the parabola fitted to the seen
centres of that flight (so it does not depend on a frame falling on the apex). The expected apex
is ``e^(2n) h``, from the lesson's ``h`` and ``e``, not from the run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from collision_lessons.track import Track
from collision_lessons.verify.compare import MIN_FIT_FRAMES, series_of
from collision_lessons.verify.measure import FaceSighting, Observation

__all__ = ["ApexCheck", "apex_checks"]


@dataclass(frozen=True)
class ApexCheck:
    """One apex of a bouncing ball: read from the video against ``e^(2n) h``."""

    n: int
    expected_m: float
    seen_m: float | None
    diff_px: float | None
    note: str


def apex_checks(track: Track, obs: Sequence[Observation], faces: Sequence[FaceSighting],
                run: str, ball: str, h: float, e2: float) -> list[ApexCheck]:
    """Apex ``n = 0, 1, ...`` of ``ball`` in ``run``: the drop height ``h`` then ``e2^n h``.

    ``h`` and ``e2 = e^2`` come from the lesson's parameters, not from the run. The expected
    apex in pixels is the contact centre plus ``e2^n h`` mapped with the body's scale; the seen
    apex height in metres is (seen vertex - seen contact centre) / (px per m).
    """
    record = track.data["runs"][run]
    series = series_of(obs, run).get(ball, [])
    body = next(b for b in track.data["bodies"][run] if b["name"] == ball)
    col = int(body["index"])
    bounces = [float(e["time"]) for e in record["events"] if col in (e["i"], e["j"])]
    if not series or not bounces:
        return []
    px_per_m = series[0].px_per_m
    # Contact centre (pixels along the axis) where the track puts the ball at the first bounce,
    # and where the video puts it: the seen face plus the seen radius.
    track_contact = _track_along_at(track, run, ball, bounces[0])
    fixed = [f for f in faces if f.run == run and f.along is not None]
    seen_r = float(np.median([o.seen.radius for o in series]))
    seen_contact = (float(np.median([f.along for f in fixed])) + seen_r) if fixed else None
    out = []
    edges = [-math.inf, *bounces]
    for n in range(len(edges)):
        lo, hi = edges[n], edges[n + 1] if n + 1 < len(edges) else math.inf
        flight = [o for o in series if lo < o.t_phys < hi]
        expected = e2**n * h
        if track_contact is None:
            out.append(ApexCheck(n, expected, None, None, "no track position at contact"))
            continue
        if len(flight) < MIN_FIT_FRAMES + 1:
            out.append(ApexCheck(n, expected, None, None,
                                 f"not read: {len(flight)} seen frames in this flight"))
            continue
        t = np.array([o.t_phys for o in flight])
        y = np.array([o.seen_along for o in flight])
        t0 = t.mean()
        a, b, c = np.polyfit(t - t0, y, 2)
        if not a < 0:
            out.append(ApexCheck(n, expected, None, None, "not read: no vertex"))
            continue
        tv = -b / (2 * a)
        step = float(np.median(np.diff(t))) if len(t) > 1 else 0.0
        if not (t[0] - t0 - step <= tv <= t[-1] - t0 + step):
            out.append(ApexCheck(n, expected, None, None,
                                 "not read: the apex is outside the frames shown"))
            continue
        vertex = float(c - b * b / (4 * a))
        diff = vertex - (track_contact + expected * px_per_m)
        seen_m = None if seen_contact is None else (vertex - seen_contact) / px_per_m
        out.append(ApexCheck(n, expected, seen_m, diff, ""))
        if hi == math.inf:
            break
    return out


def _track_along_at(track: Track, run: str, ball: str, t: float) -> float | None:
    """The ball's track centre at physical time ``t`` along its axis (pixels), by the track's
    own mapping: linear in the world position, so two tracked frames fix it."""
    pts = [(entry["t_phys"], b) for _, entry in track.shown(run)
           for b in entry["bodies"] if b["name"] == ball]
    if len(pts) < 2:
        return None
    body = next(b for b in track.data["bodies"][run] if b["name"] == ball)
    ax, ay = float(body["axis"][0]), -float(body["axis"][1])
    xs = np.array([b["x"] for _, b in pts])
    along = np.array([b["px"] * ax + b["py"] * ay for _, b in pts])
    i, j = int(np.argmin(xs)), int(np.argmax(xs))
    if xs[j] == xs[i]:
        return None
    slope = (along[j] - along[i]) / (xs[j] - xs[i])
    # World position at contact: the position recorded at the tracked frame nearest t would
    # be off by the motion within a frame, so use the run's own contact geometry instead.
    record = track.data["runs"][run]
    col = int(body["index"])
    event = next(e for e in record["events"] if col in (e["i"], e["j"]) and
                 math.isclose(float(e["time"]), t, rel_tol=0, abs_tol=1e-15))
    other = event["j"] if event["i"] == col else event["i"]
    fixed = record["bodies"][other]
    me = record["bodies"][col]
    side = 1.0 if other < col else -1.0
    x_contact = float(fixed["x"]) + side * (float(fixed["radius"]) + float(me["radius"]))
    return float(along[i] + slope * (x_contact - xs[i]))
