"""A contact that lasts, as the video shows it: the squeeze of the surfaces, frame by frame.

A contact run (``model`` "contact": :func:`collision_core.contact_run`) has no instant to time:
its bodies press on each other through a spring for the contact's ``duration``, which the
lesson slows down until it lasts seconds. In every moving frame during the contact (between
the touch and the parting) where both bodies are seen, the seen squeeze is how far the two
bodies' surfaces overlap along the line, from the pixels alone:

    seen squeeze = (seen centre 1 + seen radius 1) - (seen centre 2 - seen radius 2),

with the seen radius of a block with spring bumpers its coloured faces' half-length plus the
bumper (the physics surface is the bumper's tip; the bumper itself is drawn squeezed between
the faces, and its coils are not what is measured). The track's squeeze is the same expression
of the track's positions and radii, which the physics check ties to
:meth:`collision_core.Contact.overlap`. Each frame's seen squeeze must be within the contact
bound (1 px at 1080p) of the track's, and so must the largest seen squeeze of the largest the
track shows in those frames (reported beside the core's ``max_overlap``, which falls between
frames): a render one frame late is off by the approach speed times a frame's physical time
(2.4 px at preview for the opening lesson). At least ``MIN_FRAMES`` seen frames are needed.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from collision_lessons.track import Track
from collision_lessons.verify.measure import Observation

__all__ = ["MIN_FRAMES", "SqueezeCheck", "squeeze_checks"]

#: Seen frames during a contact below which its squeeze is not checked (and the lesson fails).
MIN_FRAMES = 5


@dataclass(frozen=True)
class SqueezeCheck:
    """One contact run's squeeze, seen against the track and the core."""

    run: str
    bodies: tuple[str, str]
    n_frames: int
    worst_px: float | None
    worst_frame: int | None
    max_seen_px: float | None
    max_track_px: float | None
    max_core_px: float
    px_per_m: float
    note: str = ""

    @property
    def max_offset_px(self) -> float | None:
        """The largest seen squeeze less the largest the track shows in the same frames, px."""
        if self.max_seen_px is None or self.max_track_px is None:
            return None
        return self.max_seen_px - self.max_track_px


def squeeze_checks(track: Track, obs: Sequence[Observation]) -> list[SqueezeCheck]:
    """One :class:`SqueezeCheck` per contact run of the track (see the module docstring)."""
    out = []
    for run, record in track.data["runs"].items():
        if record.get("model") != "contact":
            continue
        spring = record["contact"]
        t0, t1 = float(spring["t_touch"]), float(spring["t_part"])
        meta = {b["index"]: b for b in track.data["bodies"][run]}
        names = (meta[0]["name"], meta[1]["name"]) if 0 in meta and 1 in meta else ("", "")
        radii = [float(b["radius"]) for b in record["bodies"]]
        px_per_m = float(meta[0]["scale"]) * float(track.data["pixels_per_unit"]) if meta \
            else math.nan
        core_px = float(spring["max_overlap"]) * px_per_m
        frames: dict[int, dict[str, Observation]] = {}
        for o in obs:
            if o.run == run and o.kind == "moving" and t0 < o.t_phys < t1 \
                    and o.seen.status == "seen":
                frames.setdefault(o.frame, {})[o.name] = o
        worst, worst_frame, largest, largest_track, n = 0.0, None, -math.inf, -math.inf, 0
        for frame, seen in sorted(frames.items()):
            if set(seen) != set(names):
                continue
            a, b = seen[names[0]], seen[names[1]]
            squeeze_seen = (a.seen_along + a.seen.radius) - (b.seen_along - b.seen.radius)
            squeeze_track = ((a.x + radii[0]) - (b.x - radii[1])) * px_per_m
            off = squeeze_seen - squeeze_track
            n += 1
            largest = max(largest, squeeze_seen)
            largest_track = max(largest_track, squeeze_track)
            if abs(off) >= abs(worst):
                worst, worst_frame = off, frame
        if n < MIN_FRAMES:
            out.append(SqueezeCheck(run, names, n, None, None, None, None, core_px, px_per_m,
                                    f"the contact is seen in {n} frames, fewer than "
                                    f"{MIN_FRAMES}"))
            continue
        out.append(SqueezeCheck(run, names, n, worst, worst_frame, largest, largest_track,
                                core_px, px_per_m))
    return out
