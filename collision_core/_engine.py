"""The event loops behind :func:`collision_core.simulate`: exact collision times, no stepping.

Bodies ``0 .. N-1`` sit on a line in increasing ``x``; only neighbours can touch, so pair ``p``
is bodies ``(p, p + 1)`` and a collision of pair ``p`` changes the next contact time of pairs
``p - 1``, ``p`` and ``p + 1`` only (an O(1) update). Each body keeps its state at its last
breakpoint, ``(t_last, x_last, v_last)`` and its half-acceleration ``h_now`` (``g/2`` for a free
body under gravity, 0 for a fixed or resting one or without gravity), and moves in closed form
after it: ``x(t) = x_last + (v_last - h_now (t - t_last)) (t - t_last)``. The loops record per
collision only its time, its pair and the velocities after it;
:mod:`collision_core._trajectory` rebuilds the rest, vectorised. Every collision is resolved
with the one collision law, :func:`collision_core._law.rebound`.

The next collision is the minimum of the pairs' scheduled times ``next_t``: two comparisons
for one or two pairs (the clacks problem), a plain ``min`` over the list for up to
:data:`HEAP_MIN_PAIRS` pairs (one C-level scan beats a heap for few pairs), a heap with lazy
deletion beyond. Ties go to the pair of lowest index (the comparisons keep pair 0 on a tie,
``list.index`` finds the first minimum, heap entries are ``(time, pair)``): the rule that
resolves contacts at one instant, one pair at a time, until no touching pair approaches.

Two loops, because without gravity every gap closes linearly and a pair that has just collided
parts for good until a neighbour hits it: :func:`run_free` (the lean loop the clacks benchmark
measures) never solves a quadratic and updates its neighbours inline. :func:`run_gravity`
handles floors, ceilings and bodies coming to rest. What they share is written once here: the
state (:class:`LoopState`), choosing the next pair (:func:`next_pair`), the rare paths
(:class:`InstantCycles`, :func:`stick_and_reschedule` around :mod:`collision_core._stick`),
the records and the end of a run without a stop time.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from heapq import heapify, heappop, heappush
from typing import cast

from ._law import rebound
from ._roots import contact_time, linear_contact_time
from ._stick import (
    INSTANT_REPEATS,
    ROUNDING_SPEED,
    ContactBeyondFloatRange,
    MaxEventsExceeded,
    RawRun,
    approaching_pair,
    cycling_group,
    stick,
    stop_time,
)

__all__ = [
    "HEAP_MIN_PAIRS",
    "ContactBeyondFloatRange",
    "InstantCycles",
    "LoopState",
    "MaxEventsExceeded",
    "RawRun",
    "next_pair",
    "run_free",
    "run_gravity",
]

HEAP_MIN_PAIRS = 20
"""Above this many pairs the next collision comes from a heap instead of a scan (measured on
elastic gases between walls: the two cost the same, ~1.1 us per collision, at about 20 pairs;
at 3 pairs the scan is ~10 % faster, at 50 the heap ~25 %)."""

_INF = math.inf


@dataclass
class LoopState:
    """The bodies of a run as the event loops keep them (lists: one entry per body, or per
    pair for ``reach``, ``w_left``, ``w_right``, ``e``)."""

    t_last: list[float]
    x_last: list[float]
    v_last: list[float]
    h_now: list[float]
    """Half-acceleration after the last breakpoint: ``g/2`` (free, under gravity) or 0."""
    h_free: list[float]
    """``g/2`` for a finite body, 0 for a fixed one: what ``h_now`` returns to after a bounce."""
    mass: list[float]
    reach: list[float]
    """Distance between the centres of pair ``p`` when they touch: the sum of their radii."""
    w_left: list[float]
    w_right: list[float]
    """Mass fractions of pair ``p``: ``m_p/(m_p + m_p+1)`` and ``m_p+1/(m_p + m_p+1)``."""
    e: list[float]
    tol: float
    rest_speed: float
    out: RawRun = field(default_factory=RawRun)

    @classmethod
    def start(cls, x: list[float], v: list[float], mass: list[float], h0: list[float],
              h_free: list[float], reach: list[float], w_left: list[float],
              w_right: list[float], e: list[float], *, tol: float, rest_speed: float
              ) -> LoopState:
        return cls([0.0] * len(x), list(x), list(v), list(h0), list(h_free), mass, reach,
                   w_left, w_right, e, tol, rest_speed)


def next_pair(next_t: list[float], heap: list[tuple[float, int]], use_heap: bool
              ) -> tuple[float, int]:
    """The earliest scheduled contact ``(t, pair)``, lowest pair on a tie (module docstring);
    ``next_t`` ends with a sentinel pair that is never due."""
    if use_heap:
        while True:
            t, p = heappop(heap)
            if next_t[p] == t:
                return t, p
    t = min(next_t)
    return t, next_t.index(t)


class InstantCycles:
    """Collisions per pair at the current instant, counted only in runs with an inelastic
    pair (an elastic cycle at one instant always ends by itself): a pair colliding more than
    :data:`INSTANT_REPEATS` times at one instant is caught in an endless cycle of contacts."""

    def __init__(self, n_bodies: int) -> None:
        self.n_bodies = n_bodies
        self.instant = -1.0
        self.collided: dict[int, int] = {}

    def count(self, t: float, p: int) -> int:
        """Note a collision of pair ``p`` at ``t``; how many it has had at this instant."""
        if t != self.instant:
            self.instant = t
            self.collided.clear()
        n = self.collided.get(p, 0) + 1
        self.collided[p] = n
        return n

    def group(self, p: int) -> tuple[int, int]:
        """The bodies of the touching run of pairs around ``p`` that collided at this instant:
        the group to stick (:func:`collision_core._stick.cycling_group`)."""
        return cycling_group(p, self.collided, self.n_bodies)


def stick_and_reschedule(state: LoopState, first: int, last: int, t: float, vc: float | None,
                         *, limit: int, max_events: int, pair: int, gravity: bool,
                         reschedule: Callable[[int, float], None]) -> int:
    """Stick bodies ``first .. last`` at ``t`` (:func:`collision_core._stick.stick`), schedule
    again every pair whose bodies changed, and return the events still allowed: a cluster of
    ``k`` bodies is recorded as ``k - 1`` collisions at one instant."""
    a, b = stick(first, last, t, vc, ct=state.t_last, cx=state.x_last, cv=state.v_last,
                 ch=state.h_now if gravity else None, hg=state.h_free if gravity else None,
                 mass=state.mass, rs=state.reach, e=state.e, tol=state.tol,
                 rest_speed=state.rest_speed, out=state.out)
    limit -= b - a - 1
    if len(state.out.times) > max_events:
        raise MaxEventsExceeded(max_events, t, t, pair)
    for k in range(max(a - 1, 0), min(b, len(state.x_last) - 2) + 1):
        reschedule(k, t)
    return limit


def _flush(records: list[float], out: RawRun) -> None:
    """Move flat records ``(t, p, v_i, v_j), ...`` into ``out`` (one ``extend`` per collision in
    the loop costs ~30 ns less than four appends)."""
    if records:
        out.times.extend(records[0::4])
        out.pairs.extend(cast("list[int]", records[1::4]))  # the p of each record
        out.v_i.extend(records[2::4])
        out.v_j.extend(records[3::4])
        records.clear()


def _finish(state: LoopState, records: list[float], t_end: float | None, gravity: bool
            ) -> RawRun:
    """The loop's records, and for a run without ``t_end`` a pair still closing when no
    contact time is left: one whose contact time is beyond the float range."""
    _flush(records, state.out)
    if t_end is None:
        state.out.beyond = approaching_pair(state.x_last, state.v_last, state.t_last,
                                            state.reach, state.h_now if gravity else None)
    return state.out


def run_free(state: LoopState, *, t_end: float | None, max_events: int) -> RawRun:
    """Run without gravity (every ``h_now`` is 0)."""
    t_last, x_last, v_last = state.t_last, state.x_last, state.v_last
    reach, tol, rest_speed, e = state.reach, state.tol, state.rest_speed, state.e
    n_bodies = len(x_last)
    n_pairs = n_bodies - 1
    last_pair = n_pairs - 1
    inelastic = [ek < 1.0 for ek in e]
    # The law's constants of each pair, one lookup per collision.
    law = [(state.w_left[p], state.w_right[p], 1.0 + e[p], e[p]) for p in range(n_pairs)]
    # The sentinel pair ``n_pairs`` is never due; it ends the scan and the heap alike.
    next_t = [linear_contact_time(x_last[p + 1] - x_last[p] - reach[p],
                                  v_last[p + 1] - v_last[p], tol)
              for p in range(n_pairs)] + [_INF]
    use_heap = n_pairs > HEAP_MIN_PAIRS
    heap = [(tk, k) for k, tk in enumerate(next_t) if tk < _INF] + [(_INF, n_pairs)]
    heapify(heap)
    # With one or two pairs, next_t[1] is a pair or the sentinel: two comparisons pick the
    # same pair as next_pair (ties to pair 0; inf < t never holds) at a third of its cost.
    two_pairs_at_most = 1 <= n_pairs <= 2
    records: list[float] = []
    record = records.extend
    t_stop = stop_time(t_end)
    inf = _INF  # a local: the loop stores it once or twice per collision
    limit = max_events  # events still allowed = limit - iterations (a stick records several)
    cycles = InstantCycles(n_bodies) if any(inelastic) else None

    def reschedule(k: int, t: float) -> None:
        tn = t + linear_contact_time(
            (x_last[k + 1] + v_last[k + 1] * (t - t_last[k + 1]))
            - (x_last[k] + v_last[k] * (t - t_last[k])) - reach[k], v_last[k + 1] - v_last[k], tol)
        next_t[k] = tn
        if use_heap and tn < inf:
            heappush(heap, (tn, k))

    for n in range(max_events + 1):
        if two_pairs_at_most:
            t = next_t[0]
            t1 = next_t[1]
            if t1 < t:
                t = t1
                p = 1
            else:
                p = 0
        else:
            t, p = next_pair(next_t, heap, use_heap)
        if t > t_stop:
            break
        if n >= limit:
            _flush(records, state.out)
            times = state.out.times
            raise MaxEventsExceeded(max_events, times[-1] if times else 0.0, t, p)
        j = p + 1
        ui = v_last[p]
        uj = v_last[j]
        wi, wj, one_plus_e, ep = law[p]
        vi, vj = rebound(wi, wj, ui, uj, ep, one_plus_e)
        separation = vj - vi
        if cycles is not None or separation <= 0.0:  # rare; an elastic run skips it in one test
            first = -1
            if cycles is not None:
                repeats = cycles.count(t, p)
                if inelastic[p] and repeats > INSTANT_REPEATS:
                    first, group_last = cycles.group(p)
            if first < 0 and (separation <= 0.0 or (inelastic[p] and (
                    separation <= rest_speed
                    or separation <= ROUNDING_SPEED * (abs(ui) + abs(uj))))):
                # Too slow to part (or an elastic rebound lost to rounding): they stick.
                first, group_last = p, j
            if first >= 0:
                _flush(records, state.out)
                pair_vc = wi * ui + wj * uj if group_last == first + 1 else None
                limit = stick_and_reschedule(state, first, group_last, t, pair_vc, limit=limit,
                                             max_events=max_events, pair=p, gravity=False,
                                             reschedule=reschedule)
                continue
        xi = x_last[p] + ui * (t - t_last[p])
        xj = x_last[j] + uj * (t - t_last[j])
        t_last[p] = t
        t_last[j] = t
        x_last[p] = xi
        x_last[j] = xj
        v_last[p] = vi
        v_last[j] = vj
        record((t, p, vi, vj))
        next_t[p] = inf  # the pair parts, and only a neighbour's collision can bring it back
        if p:
            k = p - 1
            vk = v_last[k]
            if vk > vi:
                gap = xi - (x_last[k] + vk * (t - t_last[k])) - reach[k]
                tn = t + gap / (vk - vi) if gap > tol else t
                next_t[k] = tn
                if use_heap:
                    heappush(heap, (tn, k))
            else:
                next_t[k] = inf
        if p < last_pair:
            k = j + 1
            vk = v_last[k]
            if vj > vk:
                gap = (x_last[k] + vk * (t - t_last[k])) - xj - reach[j]
                tn = t + gap / (vj - vk) if gap > tol else t
                next_t[j] = tn
                if use_heap:
                    heappush(heap, (tn, j))
            else:
                next_t[j] = inf
    return _finish(state, records, t_end, gravity=False)


def run_gravity(state: LoopState, *, g: float, t_end: float | None, max_events: int
                ) -> RawRun:
    """Run under gravity ``g > 0`` along ``-x``.

    A collision in which body ``j`` lands on a still support ``i`` (a fixed body, or one at
    rest on a support) too slowly to leave it again puts ``j`` at rest on ``i``: for a fixed
    ``i`` when the rebound speed ``e s`` is at most ``rest_speed`` (``s`` the landing speed),
    for a resting finite ``i`` when ``s`` itself is (a real impact still goes down the stack).
    The bounces it skips, of heights below ``rest_speed**2 / (2 g)``, last in closed form
    ``sum_n 2 e^n w / g = 2 w / (g (1 - e))`` with ``w = e s`` (exact for a fixed floor); their
    end is kept in ``rest_time``. Any other pair that parts slower than ``rest_speed`` (for
    ``e < 1``) sticks, as in :func:`run_free`.
    """
    t_last, x_last, v_last, h_now = state.t_last, state.x_last, state.v_last, state.h_now
    h_free, reach, tol, e = state.h_free, state.reach, state.tol, state.e
    w_left, w_right, rest_speed, out = state.w_left, state.w_right, state.rest_speed, state.out
    n_bodies = len(x_last)
    n_pairs = n_bodies - 1
    last_pair = n_pairs - 1
    one_plus_e = [1.0 + ek for ek in e]
    next_t = [_INF] * (n_pairs + 1)
    use_heap = n_pairs > HEAP_MIN_PAIRS
    heap: list[tuple[float, int]] = [(_INF, n_pairs)]

    def reschedule(k: int, t: float) -> None:
        j = k + 1
        dti = t - t_last[k]
        dtj = t - t_last[j]
        hi = h_now[k]
        hj = h_now[j]
        vi = v_last[k]
        vj = v_last[j]
        xi = x_last[k] + (vi - hi * dti) * dti
        xj = x_last[j] + (vj - hj * dtj) * dtj
        tn = t + contact_time(xj - xi - reach[k], (vj - 2.0 * hj * dtj) - (vi - 2.0 * hi * dti),
                              hi - hj, tol)
        next_t[k] = tn
        if use_heap and tn < _INF:
            heappush(heap, (tn, k))

    for k in range(n_pairs):
        reschedule(k, 0.0)
    heapify(heap)
    records: list[float] = []
    record = records.extend
    t_stop = stop_time(t_end)
    limit = max_events
    cycles = InstantCycles(n_bodies) if any(ek < 1.0 for ek in e) else None
    for n in range(max_events + 1):
        t, p = next_pair(next_t, heap, use_heap)
        if t > t_stop:
            break
        if n >= limit:
            _flush(records, out)
            raise MaxEventsExceeded(max_events, out.times[-1] if out.times else 0.0, t, p)
        j = p + 1
        hi = h_now[p]
        hj = h_now[j]
        dti = t - t_last[p]
        dtj = t - t_last[j]
        ui = v_last[p] - 2.0 * hi * dti
        uj = v_last[j] - 2.0 * hj * dtj
        xi = x_last[p] + (v_last[p] - hi * dti) * dti
        xj = x_last[j] + (v_last[j] - hj * dtj) * dtj
        ep = e[p]
        vi, vj = rebound(w_left[p], w_right[p], ui, uj, ep, one_plus_e[p])
        separation = vj - vi
        cycling = cycles is not None and cycles.count(t, p) > INSTANT_REPEATS and ep < 1.0
        rounding = ROUNDING_SPEED * (abs(ui) + abs(uj))
        if cycling or separation <= rest_speed or separation <= rounding:
            landing = ui - uj
            slow = max(rest_speed, rounding)
            if (separation <= slow and hi == 0.0 and h_free[j] != 0.0
                    and (h_free[p] == 0.0 or landing <= slow)):
                # j comes to rest on the still support i, which stays still; j is put in
                # contact (it may sit an ulp or two off after many bounces).
                _flush(records, out)
                k = len(out.times)
                out.still.append(2 * k)
                out.still.append(2 * k + 1)
                xj = xi + reach[p]
                out.snaps.append((2 * k + 1, xj))
                h_now[j] = 0.0
                vi = vj = ui
                if ep < 1.0:
                    out.rest_time = max(out.rest_time, t + 2.0 * ep * landing / (g * (1.0 - ep)))
            elif ep < 1.0 or separation <= 0.0:
                _flush(records, out)
                first, group_last = cycles.group(p) if cycling and cycles else (p, j)
                pair_vc = (w_left[p] * ui + w_right[p] * uj
                           if group_last == first + 1 else None)
                limit = stick_and_reschedule(state, first, group_last, t, pair_vc, limit=limit,
                                             max_events=max_events, pair=p, gravity=True,
                                             reschedule=reschedule)
                continue
            else:
                h_now[p] = h_free[p]
                h_now[j] = h_free[j]
        else:
            h_now[p] = h_free[p]
            h_now[j] = h_free[j]
        x_last[p] = xi
        x_last[j] = xj
        t_last[p] = t
        t_last[j] = t
        v_last[p] = vi
        v_last[j] = vj
        record((t, p, vi, vj))
        if p:
            reschedule(p - 1, t)
        reschedule(p, t)
        if p < last_pair:
            reschedule(j, t)
    return _finish(state, records, t_end, gravity=True)
