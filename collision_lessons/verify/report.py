"""One lesson's result against the bounds (:mod:`collision_lessons.verify.bounds`), and its
text."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

from collision_lessons.verify.bounds import POSITION_TOL_M, Bounds

if TYPE_CHECKING:  # importing the measuring modules costs NumPy, SciPy and PyAV
    from collision_lessons.verify.apex import ApexCheck
    from collision_lessons.verify.compare import CollisionCheck, PositionStats
    from collision_lessons.verify.physics import PhysicsCheck
    from collision_lessons.verify.squeeze import SqueezeCheck
    from collision_lessons.verify.swing import SwingCheck

__all__ = ["LessonResult", "format_result"]


@dataclass
class LessonResult:
    """Everything ``verify`` measured for one lesson at one quality, and what failed."""

    lesson: str
    quality: str
    width: int = 0
    height: int = 0
    fps: float = 0.0
    n_frames: int = 0
    bounds: Bounds | None = None
    positions: PositionStats | None = None
    collisions: list[CollisionCheck] = field(default_factory=list)
    apexes: list[ApexCheck] = field(default_factory=list)
    squeezes: list[SqueezeCheck] = field(default_factory=list)
    swings: list[SwingCheck] = field(default_factory=list)
    physics: PhysicsCheck | None = None
    failures: list[str] = field(default_factory=list)
    seconds: float = 0.0
    #: Apexes ``0 .. marked_apexes`` are marked in the lesson: each must be read.
    marked_apexes: int = -1

    @property
    def ok(self) -> bool:
        return not self.failures

    def judge(self) -> None:
        """Fill ``failures`` from the measurements and the bounds."""
        b, p = self.bounds, self.positions
        assert b is not None
        fail = self.failures.append
        if p is not None:
            if p.n_seen == 0:
                fail("no tracked body was seen in any frame")
            elif p.max_px > b.position_px:
                fail(f"seen {p.max_px:.3f} px from the track at frame {p.max_frame} "
                     f"({p.max_body}); allowed {b.position_px:.3f} px")
            if p.n_missing:
                fail(f"{p.n_missing} body-frames where a tracked ball is not found")
            if p.n_tracked and p.n_covered / p.n_tracked > b.max_covered_fraction:
                fail(f"{p.n_covered} of {p.n_tracked} body-frames covered by overlays "
                     f"(allowed {b.max_covered_fraction:.0%})")
        timed = [c for c in self.collisions if c.timed]
        # A contact that lasts is timed by its squeeze, frame by frame (a render a frame late
        # misses it by the approach speed times a frame): it too shows the video keeps time.
        squeezed = [q for q in self.squeezes if q.worst_px is not None]
        if self.collisions and not timed and not squeezed:
            fail("no collision could be timed from the video, and no lasting contact was seen "
                 "squeezing")
        for c in timed:
            if not c.right_frame:
                fail(f"collision {c.run}/{c.event} ({c.bodies[0]}-{c.bodies[1]}) shown at "
                     f"frame {c.frame_seen}, its contact is in frame {c.frame_expected}")
            if c.gap_px is None:
                fail(f"collision {c.run}/{c.event}: the gap at contact could not be measured")
            elif abs(c.gap_px) > b.contact_px:
                kind = "overlap" if c.gap_px < 0 else "gap"
                fail(f"collision {c.run}/{c.event}: {kind} of {abs(c.gap_px):.3f} px at contact; "
                     f"allowed {b.contact_px:.3f} px")
        read = [a for a in self.apexes if a.diff_px is not None]
        if self.apexes and not read:
            fail("no apex could be read from the video")
        for a in self.apexes:
            if a.diff_px is None and a.n <= self.marked_apexes:
                fail(f"apex {a.n}, marked in the lesson, could not be read: {a.note}")
        for a in read:
            assert a.diff_px is not None
            if abs(a.diff_px) > b.apex_px:
                fail(f"apex {a.n} is {a.diff_px:+.3f} px from e^(2n) h = {a.expected_m:.4g} m; "
                     f"allowed {b.apex_px:.3f} px")
        for q in self.squeezes:
            if q.worst_px is None or q.max_offset_px is None:
                fail(f"contact {q.run}: the squeeze could not be measured: {q.note}")
                continue
            if abs(q.worst_px) > b.contact_px:
                fail(f"contact {q.run}: the squeeze seen in frame {q.worst_frame} is "
                     f"{q.worst_px:+.3f} px from the track's; allowed {b.contact_px:.3f} px")
            if abs(q.max_offset_px) > b.contact_px:
                fail(f"contact {q.run}: the largest squeeze seen is {q.max_offset_px:+.3f} px "
                     f"from the track's {q.max_track_px:.3f} px; allowed {b.contact_px:.3f} px")
        for w in self.swings:
            if w.diff_px is None:
                fail(f"swing of {w.what}: its apex could not be read: {w.note}")
            elif abs(w.diff_px) > b.apex_px:
                fail(f"swing of {w.what}: its apex is {w.diff_px:+.3f} px from V^2/(2g) = "
                     f"{w.expected_m:.4g} m; allowed {b.apex_px:.3f} px")
        if self.physics is not None:
            self.failures.extend(self.physics.problems)

    def to_dict(self) -> dict[str, Any]:
        d = asdict(self)
        d["ok"] = self.ok
        # The derived verdicts of each collision too (properties: asdict leaves them out).
        for c, out in zip(self.collisions, d["collisions"], strict=True):
            out.update(timed=c.timed, right_frame=c.right_frame,
                       uncertainty_frames=c.uncertainty_frames)
        return d


def _f(x: float | None, spec: str) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else format(x, spec)


def format_result(r: LessonResult) -> str:
    """A few readable lines per lesson, the verdict first."""
    head = (f"{r.lesson} ({r.quality}, {r.width}x{r.height} at {r.fps:g} fps, {r.n_frames} "
            f"frames, {r.seconds:.1f} s): {'PASS' if r.ok else 'FAIL'}")
    lines = [head]
    b, p = r.bounds, r.positions
    if p is not None and b is not None:
        lines.append(
            f"  seen vs track: max {_f(p.max_px, '.3f')} px ({_f(p.max_m, '.2e')} m) at frame "
            f"{p.max_frame} ({p.max_body}), RMS {_f(p.rms_px, '.3f')} px ({_f(p.rms_m, '.2e')} m)"
            f" [bound {b.position_px:.3f} px]; {p.n_seen} of {p.n_tracked} body-frames counted, "
            f"{p.n_covered} covered by overlays (skipped), {p.n_missing} missing")
    untimed = [c for c in r.collisions if not c.timed]
    for c in r.collisions:
        if c.timed:
            lines.append(
                f"  collision {c.run}/{c.event} {c.bodies[0]}-{c.bodies[1]}: exact t = "
                f"{c.t_exact:.6f} s in frame {c.frame_expected}; seen in frame "
                f"{c.frame_seen} (offset {_f(c.offset_frames, '+.3f')} ± "
                f"{_f(c.sigma_frames, '.3f')} frames, split spread "
                f"{_f(c.spread_frames, '.3f')}); "
                f"{'gap' if (c.gap_px or 0) >= 0 else 'overlap'} at contact "
                f"{_f(None if c.gap_px is None else abs(c.gap_px), '.3f')} px"
                + (f" [bound {b.contact_px:.3f} px]" if b else ""))
    if untimed:
        notes = sorted({c.note.split(" (")[0] for c in untimed})
        lines.append(f"  {len(untimed)} collision(s) not timed from the video "
                     f"({', '.join(f'{c.run}/{c.event}' for c in untimed[:3])}"
                     f"{', ...' if len(untimed) > 3 else ''}): {'; '.join(notes)}")
    unread = [a for a in r.apexes if a.diff_px is None]
    for a in r.apexes:
        if a.diff_px is None:
            continue
        else:
            lines.append(f"  apex {a.n}: e^(2n) h = {a.expected_m:.4f} m, seen "
                         f"{_f(a.seen_m, '.4f')} m, off by {a.diff_px:+.3f} px"
                         + (f" [bound {b.apex_px:.3f} px]" if b else ""))
    if unread:
        why = "; ".join(sorted({a.note for a in unread if "seen frames" not in a.note}))
        lines.append(f"  {len(unread)} apex(es) not read, from apex {unread[0].n} on: too few "
                     f"seen frames in the flight to fit{'; ' + why if why else ''}")
    for q in r.squeezes:
        if q.worst_px is not None and q.max_seen_px is not None:
            lines.append(
                f"  contact {q.run} {q.bodies[0]}-{q.bodies[1]}: squeeze seen in {q.n_frames} "
                f"frames, at most {_f(abs(q.worst_px), '.3f')} px from the track's (frame "
                f"{q.worst_frame}); largest {q.max_seen_px:.3f} px "
                f"({q.max_seen_px / q.px_per_m * 100:.3f} cm) against the track's "
                f"{q.max_track_px:.3f} px in those frames, the core's {q.max_core_px:.3f} px"
                + (f" [bound {b.contact_px:.3f} px]" if b else ""))
    for w in r.swings:
        if w.diff_px is not None:
            lines.append(f"  swing of {w.what}: V^2/(2g) = {w.expected_m:.4f} m, seen "
                         f"{_f(w.seen_m, '.4f')} m ({_f(w.angle_deg, '.2f')} degrees) from "
                         f"{w.n_frames} frames, off by {w.diff_px:+.3f} px"
                         + (f" [bound {b.apex_px:.3f} px]" if b else ""))
    if r.physics is not None:
        lines.append(f"  physics: track positions = collision_core's to {r.physics.max_dx_m:.2e} m"
                     f" over {r.physics.n_compared} body-frames [bound {POSITION_TOL_M:g} m]")
    for f in r.failures:
        lines.append(f"  FAIL: {f}")
    return "\n".join(lines)
