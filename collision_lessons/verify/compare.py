"""What the video shows against what the track says: positions, collision frames, contact gaps.
Pure functions of the observations (:mod:`collision_lessons.verify.measure`) and the
track.

Positions
    Every body seen in a tracked frame (moving or held) counts, and every marker on a plot: the
    distance between its seen centre and the track's pixel centre, in px and, for bodies, in
    metres (px / (px per m)). Covered frames
    (the overlay rule of :mod:`collision_lessons.verify.detect`) are skipped and counted; a missing
    body is counted and fails the lesson.
Collision frames
    A frame shows one instant; frame ``k`` stands for the times nearer to it than to its
    neighbours, ``[t_k - dt/2, t_k + dt/2)`` in physical time, ``dt`` the physical time between
    frames. The contact is seen at the time where the fit of a body's seen positions before it
    meets the fit after it (straight lines, or parabolas under gravity, each over up to
    ``FIT_FRAMES`` frames between neighbouring collisions; the split between "before" and
    "after" is chosen by the seen positions themselves, as the one that fits best). The body
    used is the one whose seen velocity changes most. Two things make the seen time uncertain:

    * the noise of the seen positions: ``sigma = sqrt(var_before(t) + var_after(t)) /
      |change of slope|``, the variances of the two fits' predictions at the meeting time for
      seen positions of standard deviation ``s`` each, with ``s`` the larger of this fit's
      residual scatter, the scatter pooled over every collision of the same body in the lesson
      (``sqrt(sum SSE / sum dof)``: a fit through a dozen frames can show less than the
      encoder's noise by chance) and ``NOISE_FLOOR_PX``; but at least ``NOISE_CONTACT_PX`` for
      frames in which the body is within ``CONTACT_ZONE_PX`` of where it makes contact. There
      its edge mixes with the floor, the wall or the other ball: measured at 1080p on the bounce
      lesson, seen positions within 1 px of the floor are off by 0.18 px RMS (0.14 px bias),
      within 1-3 px by 0.13 px, farther by 0.055 px; the detector is specified to 0.2 px after
      H.264 (tests/verify/test_detect.py). Near the end of a bounce every frame is such a
      frame;
    * which frame belongs to which side: where the ball barely moves near the contact (the
      last bounces of a ball coming to rest) a neighbouring split of the frames fits the seen
      positions about as well (its sum of squares within ``SPLIT_CHI2 s^2`` of the best) and
      meets elsewhere. ``spread`` is the largest distance from the best split's meeting time
      to such a split's.

    The contact's seen time is known to ``3 sigma + spread``. A collision is **timed** when that
    is under ``MAX_UNCERTAINTY_FRAMES`` (half a frame: a one-frame shift is then seen for sure)
    and there are ``deg + MIN_FIT_FRAMES - 1`` seen frames on each side; otherwise it is counted
    as not timed, with its uncertainty. A timed collision is shown at the right frame when the
    seen contact is inside the interval of the frame that holds the exact contact, or within
    its uncertainty of it; a frame early or late never is.
Contact gap
    At the seen contact time, the gap between the seen edges: centre distance from the "before"
    fits minus the seen radii (median over the fitted frames), or, with a wall or floor, the
    distance from the seen face line to the ball's centre minus its radius. Negative is overlap.

Apex heights are read in :mod:`collision_lessons.verify.apex`.
"""

from __future__ import annotations

import math
from collections import defaultdict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from collision_lessons.track import Track
from collision_lessons.verify.measure import FaceSighting, Observation

__all__ = [
    "CONTACT_ZONE_PX",
    "FIT_FRAMES",
    "MAX_UNCERTAINTY_FRAMES",
    "MIN_FIT_FRAMES",
    "NOISE_CONTACT_PX",
    "NOISE_FLOOR_PX",
    "SPLIT_CHI2",
    "CollisionCheck",
    "PositionStats",
    "collision_checks",
    "position_stats",
    "series_of",
]

FIT_FRAMES = 8
MIN_FIT_FRAMES = 3
#: Smallest scatter of seen positions assumed, px (encoding noise; a fit through few points can
#: show less by chance).
NOISE_FLOOR_PX = 0.03
#: Smallest scatter assumed for a body seen within ``CONTACT_ZONE_PX`` of its contact position,
#: px (see the module docstring for the measurements).
NOISE_CONTACT_PX = 0.2
CONTACT_ZONE_PX = 3.0
#: A collision is timed when the uncertainty of its seen time (3 sigma + split spread) is under
#: this, in frames.
MAX_UNCERTAINTY_FRAMES = 0.5
#: A split of the frames into "before" and "after" whose sum of squared residuals is within this
#: many times the squared scatter of the best one fits the seen positions as well (2 sigma).
SPLIT_CHI2 = 4.0


@dataclass(frozen=True)
class PositionStats:
    """Seen against tracked centres over every counted frame of a lesson."""

    n_tracked: int
    n_seen: int
    n_covered: int
    n_missing: int
    max_px: float
    rms_px: float
    max_m: float
    rms_m: float
    max_frame: int | None
    max_body: str | None


def position_stats(obs: Sequence[Observation]) -> PositionStats:
    seen = [o for o in obs if o.seen.status == "seen"]
    covered = sum(o.seen.status == "covered" for o in obs)
    missing = sum(o.seen.status == "missing" for o in obs)
    if not seen:
        return PositionStats(len(obs), 0, covered, missing, math.nan, math.nan, math.nan,
                             math.nan, None, None)
    px = np.array([o.error_px for o in seen])
    # A marker on a plot has no metres: the metres are the bodies' alone.
    per_m = np.array([o.px_per_m for o in seen])
    m = px[np.isfinite(per_m)] / per_m[np.isfinite(per_m)]
    k = int(np.argmax(px))
    return PositionStats(len(obs), len(seen), covered, missing, float(px[k]),
                         float(np.sqrt(np.mean(px**2))), float(m.max()) if len(m) else math.nan,
                         float(np.sqrt(np.mean(m**2))) if len(m) else math.nan, seen[k].frame,
                         seen[k].name)


@dataclass(frozen=True)
class CollisionCheck:
    """One collision of the physics, as the video shows it."""

    run: str
    event: int
    bodies: tuple[str, str]
    t_exact: float
    frame_expected: int | None
    t_seen: float | None
    frame_seen: int | None
    offset_frames: float | None
    sigma_frames: float | None
    gap_px: float | None
    note: str

    @property
    def timed(self) -> bool:
        return self.frame_seen is not None

    @property
    def uncertainty_frames(self) -> float | None:
        """How far the seen contact time may be off, frames: ``3 sigma + spread``."""
        if self.sigma_frames is None:
            return None
        return 3 * self.sigma_frames + (self.spread_frames or 0.0)

    @property
    def right_frame(self) -> bool:
        """The seen contact is in the interval of the exact contact's frame, or within its
        uncertainty of it (see the module docstring)."""
        if self.frame_seen is None or self.frame_expected is None:
            return False
        if self.frame_seen == self.frame_expected:
            return True
        uncertainty = self.uncertainty_frames
        if self.offset_frames is None or uncertainty is None or self.edge_frames is None:
            return False
        # How far the seen contact lies outside the expected frame's interval, in frames.
        outside = abs(self.offset_frames) - self.edge_frames
        return outside <= uncertainty

    edge_frames: float | None = None
    """Distance from the exact contact to its frame interval's edge on the seen side, frames."""
    spread_frames: float | None = None
    """Largest distance to the meeting time of an equally good split of the frames, frames."""


def _polyfit(t: np.ndarray, y: np.ndarray, deg: int) -> tuple[np.ndarray, float]:
    coef = np.polyfit(t, y, deg)
    return coef, float(np.sum((np.polyval(coef, t) - y) ** 2))


def _meet(pre: np.ndarray, post: np.ndarray, t_lo: float, t_hi: float) -> float | None:
    """Where two fitted polynomials meet, the root nearest the interval ``[t_lo, t_hi]``."""
    diff = np.polysub(pre, post)
    roots = np.roots(diff) if np.any(diff[:-1] != 0) else np.array([])
    roots = roots[np.isreal(roots)].real
    if len(roots) == 0:
        return None
    mid, half = (t_lo + t_hi) / 2, (t_hi - t_lo) / 2
    best = roots[np.argmin(np.abs(roots - mid))]
    return float(best) if abs(best - mid) <= half + (t_hi - t_lo) else None


def series_of(obs: Sequence[Observation], run: str) -> dict[str, list[Observation]]:
    """Seen, moving observations of a run per body, in time order, one per physical time."""
    out: dict[str, dict[float, Observation]] = defaultdict(dict)
    for o in obs:
        if o.run == run and o.kind == "moving" and o.seen.status == "seen":
            out[o.name].setdefault(o.t_phys, o)
    return {name: sorted(d.values(), key=lambda o: o.t_phys) for name, d in out.items()}


def _frame_of(frames: Sequence[tuple[float, int]], t: float
              ) -> tuple[int | None, float, float]:
    """The moving frame nearest physical time ``t``, the signed distance from it in frames
    (``t - t_k`` over the frame step) and the frame step ``dt`` there."""
    if not frames:
        return None, math.nan, math.nan
    times = np.array([f[0] for f in frames])
    k = int(np.argmin(np.abs(times - t)))
    steps = [abs(times[j] - times[k]) for j in (k - 1, k + 1) if 0 <= j < len(times)]
    steps = [d for d in steps if d > 0]
    dt = min(steps) if steps else math.nan
    return frames[k][1], (t - times[k]) / dt, dt


def _untimed(base: tuple[str, int, tuple[str, str], float, int | None], note: str
             ) -> CollisionCheck:
    return CollisionCheck(*base, None, None, None, None, None, f"not timed: {note}")


def collision_checks(track: Track, obs: Sequence[Observation],
                     faces: Sequence[FaceSighting]) -> list[CollisionCheck]:
    out = []
    for run, record in track.data["runs"].items():
        events = record["events"]
        # A contact that lasts has no instant to time (verify/squeeze.py checks it frame by
        # frame); a swing's one event, the sticking, starts its run before its first frame.
        if not events or record.get("model", "simulate") != "simulate":
            continue
        tracked = {b["index"]: b["name"] for b in track.data["bodies"].get(run, [])}
        deg = 2 if float(record.get("gravity", 0.0)) > 0 else 1
        series = series_of(obs, run)
        frames = sorted({(o.t_phys, o.frame) for o in obs if o.run == run and o.kind == "moving"})
        frames = [f for i, f in enumerate(frames) if i == 0 or f[0] != frames[i - 1][0]]
        if not frames:
            continue
        t_first, t_last = frames[0][0], frames[-1][0]
        times = [float(e["time"]) for e in events]
        need = MIN_FIT_FRAMES + deg - 1
        # First every fit of the run, so that each body's scatter can be pooled over them all.
        shown: list[tuple[int, dict[str, Any], dict[str, _Fit]]] = []
        for n, e in enumerate(events):
            t_c = times[n]
            if not (t_first < t_c < t_last):
                continue  # not within the shown motion
            # Contacts at the same instant (a stack landing: the floor, then the ball on it)
            # share their windows: the motion before the first and after the last of them.
            lo = max((t for t in times if t < t_c), default=-math.inf)
            hi = min((t for t in times if t > t_c), default=math.inf)
            fits = {}
            for col in (e["i"], e["j"]):
                name = tracked.get(col)
                if name is None or name not in series:
                    continue
                win = [o for o in series[name] if lo < o.t_phys < hi]
                pre = [o for o in win if o.t_phys <= t_c][-FIT_FRAMES:]
                post = [o for o in win if o.t_phys > t_c][:FIT_FRAMES]
                if len(pre) < need or len(post) < need:
                    continue
                fits[name] = _split_fit([*pre, *post], deg, need)
            shown.append((n, e, fits))
        pooled = _pooled_scatter([fits for _, _, fits in shown])
        for n, e, fits in shown:
            t_c = times[n]
            names = (tracked.get(e["i"], f"fixed body {e['i']}"),
                     tracked.get(e["j"], f"fixed body {e['j']}"))
            k_exp, frac, dt = _frame_of(frames, t_c)
            base = (run, n, names, t_c, k_exp)
            if not fits:
                out.append(_untimed(base, f"fewer than {need} seen frames on a side"))
                continue
            name = max(fits, key=lambda k: fits[k].slope_change)
            fit = fits[name]
            if fit.t_meet is None:
                out.append(_untimed(base, "the fits before and after do not meet"))
                continue
            scatter = max(fit.scatter, pooled.get(name, 0.0), NOISE_FLOOR_PX)
            sigma = fit.sigma_t(scatter) / dt
            spread = fit.spread(scatter) / dt
            if not 3 * sigma + spread < MAX_UNCERTAINTY_FRAMES:
                out.append(_untimed(base, "too little motion to time (3 sigma + split spread = "
                                          f"{3 * sigma:.2f} + {spread:.2f} frames)"))
                continue
            k_seen, _, _ = _frame_of(frames, fit.t_meet)
            offset = (fit.t_meet - t_c) / dt
            edge = 0.5 - frac if offset >= 0 else 0.5 + frac
            gap = _contact_gap(run, e, tracked, fits, fit.t_meet, faces)
            out.append(CollisionCheck(run, n, names, t_c, k_exp, fit.t_meet, k_seen, offset,
                                      sigma, gap, "", edge, spread))
    return out


def _pooled_scatter(all_fits: Sequence[dict[str, _Fit]]) -> dict[str, float]:
    """Per body, ``sqrt(sum SSE / sum dof)`` of its best splits over every collision."""
    sse: dict[str, float] = defaultdict(float)
    dof: dict[str, int] = defaultdict(int)
    for fits in all_fits:
        for name, fit in fits.items():
            if fit.dof > 0:
                sse[name] += fit.sse
                dof[name] += fit.dof
    return {name: math.sqrt(sse[name] / dof[name]) for name in sse if dof[name] > 0}


@dataclass(frozen=True)
class _Fit:
    """Fits of one body's seen positions ``y`` (px along its axis) at times ``t`` before and
    after a collision: polynomials in ``t - t0`` (physical time, centred for conditioning) for
    the best split of the frames (the first ``split`` before); ``splits`` holds every split's
    ``(sum of squares, meeting time or None)``."""

    pre: np.ndarray
    post: np.ndarray
    t0: float
    t_meet: float | None
    slope_change: float
    sse: float
    dof: int
    t: np.ndarray
    y: np.ndarray
    split: int
    splits: tuple[tuple[float, float | None], ...]
    pre_obs: list[Observation]

    def before(self, t: float) -> float:
        return float(np.polyval(self.pre, t - self.t0))

    @property
    def deg(self) -> int:
        return len(self.pre) - 1

    @property
    def scatter(self) -> float:
        """This fit's own residual scatter, px (inf without degrees of freedom)."""
        return math.sqrt(self.sse / self.dof) if self.dof > 0 else math.inf

    def sigma_t(self, scatter: float) -> float:
        """Standard deviation of the meeting time (s) for seen positions of scatter ``scatter``
        px, and at least ``NOISE_CONTACT_PX`` within ``CONTACT_ZONE_PX`` of the contact."""
        if self.t_meet is None or not self.slope_change > 0:
            return math.inf
        at = self.t_meet - self.t0
        y_contact = self.before(self.t_meet)
        sd = np.where(np.abs(self.y - y_contact) < CONTACT_ZONE_PX,
                      max(scatter, NOISE_CONTACT_PX), scatter)
        x = _design(np.array([at]), self.deg)[0]
        variance = 0.0
        for part in (slice(0, self.split), slice(self.split, None)):
            design = _design(self.t[part] - self.t0, self.deg)
            # Least squares maps the seen positions to coefficients by this matrix; with
            # independent errors of standard deviation sd the prediction's variance follows.
            gain = x @ np.linalg.pinv(design)
            variance += float(np.sum((gain * sd[part]) ** 2))
        return math.sqrt(variance) / self.slope_change

    def spread(self, scatter: float) -> float:
        """Largest distance from the meeting time to that of a split that fits about as well
        (within ``SPLIT_CHI2 scatter^2``), s; inf if such a split's fits do not meet."""
        if self.t_meet is None:
            return math.inf
        worst = 0.0
        for sse, meet in self.splits:
            if sse - self.sse <= SPLIT_CHI2 * scatter**2:
                worst = max(worst, math.inf if meet is None else abs(meet - self.t_meet))
        return worst


def _design(t: np.ndarray, deg: int) -> np.ndarray:
    return np.vander(t, deg + 1)


def _split_fit(win: list[Observation], deg: int, need: int) -> _Fit:
    """Every split of ``win`` into before and after; the one that the seen positions fit best,
    where its fits meet, and what the uncertainty of that time is made of (module docstring)."""
    t = np.array([o.t_phys for o in win])
    y = np.array([o.seen_along for o in win])
    t0 = float(t.mean())
    tc = t - t0
    best = None
    splits = []
    for s in range(need, len(win) - need + 1):
        a, sa = _polyfit(tc[:s], y[:s], deg)
        b, sb = _polyfit(tc[s:], y[s:], deg)
        meet_s = _meet(a, b, tc[s - 1], tc[s])
        splits.append((sa + sb, None if meet_s is None else meet_s + t0))
        if best is None or sa + sb < best[0]:
            best = (sa + sb, s, a, b, meet_s)
    assert best is not None
    sse, s, a, b, meet = best
    at = meet if meet is not None else tc[s - 1]
    slope_change = abs(np.polyval(np.polyder(a), at) - np.polyval(np.polyder(b), at))
    return _Fit(a, b, t0, None if meet is None else meet + t0, float(slope_change), float(sse),
                len(win) - 2 * (deg + 1), t, y, s, tuple(splits), win[:s])


def _contact_gap(run: str, event: dict[str, object], tracked: dict[int, str],
                 fits: dict[str, _Fit], t_seen: float,
                 faces: Sequence[FaceSighting]) -> float | None:
    """Seen gap (px, negative = overlap) between the two surfaces at the seen contact time."""
    def radius(name: str) -> float:
        return float(np.median([o.seen.radius for o in fits[name].pre_obs]))

    i, j = int(event["i"]), int(event["j"])  # type: ignore[call-overload]
    ni, nj = tracked.get(i), tracked.get(j)
    if ni in fits and nj in fits:
        pi, pj = fits[ni].before(t_seen), fits[nj].before(t_seen)
        return abs(pj - pi) - radius(ni) - radius(nj)
    ball, fixed = (ni, j) if ni is not None else (nj, i)
    if ball is None or ball not in fits:
        return None
    pre = fits[ball].pre_obs
    near = {o.frame for o in pre[-MIN_FIT_FRAMES:]}
    along = [f.along for f in faces if f.run == run and f.index == fixed and f.frame in near
             and f.along is not None]
    if not along:
        return None
    return abs(fits[ball].before(t_seen) - float(np.median(along))) - radius(ball)
