"""The event loops behind :func:`collision_core.simulate`: exact collision times, no stepping.

Bodies ``0 .. N-1`` sit on a line in increasing ``x``; only neighbours can touch, so pair ``p``
is bodies ``(p, p + 1)`` and a collision of pair ``p`` changes the next contact time of pairs
``p - 1``, ``p`` and ``p + 1`` only (an O(1) update). Each body keeps the state of its last
breakpoint ``(t_k, x_k, v_k, h_k)`` and moves in closed form after it:
``x(t) = x_k + (v_k - h_k (t - t_k)) (t - t_k)``, with ``h_k = g/2`` for a free body and ``0``
for a fixed or resting one. The loops record per collision only its time, its pair and the
velocities after it; :mod:`collision_core._trajectory` rebuilds the rest, vectorised.

The next collision is the minimum of the pairs' scheduled times: two comparisons for one or
two pairs (the clacks problem), a plain ``min`` over a list for up to :data:`HEAP_MIN_PAIRS`
pairs (one C-level scan beats a heap for few pairs), a heap with lazy deletion beyond. Ties
go to the pair of lowest index (the comparisons keep pair 0 on a tie, ``list.index`` finds the
first minimum, heap entries are ``(time, pair)``): the rule that resolves contacts at one
instant, one pair at a time, until no touching pair approaches.

Two loops, because without gravity every gap closes linearly and a pair that has just collided
parts for good until a neighbour hits it: :func:`run_free` (the lean loop the clacks benchmark
measures) never solves a quadratic. :func:`run_gravity` handles floors, ceilings and rest.
The rare cases (bodies sticking, coming to rest) live in :mod:`collision_core._stick`.
"""

from __future__ import annotations

import math
from heapq import heapify, heappop, heappush
from typing import cast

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
    "MaxEventsExceeded",
    "RawRun",
    "run_free",
    "run_gravity",
]

HEAP_MIN_PAIRS = 20
"""Above this many pairs the next collision comes from a heap instead of a scan (measured on
elastic gases between walls: the two cost the same, ~1.1 us per collision, at about 20 pairs;
at 3 pairs the scan is ~10 % faster, at 50 the heap ~25 %)."""

_INF = math.inf


def run_free(
    x: list[float],
    v: list[float],
    mass: list[float],
    rs: list[float],
    fi: list[float],
    fj: list[float],
    e: list[float],
    *,
    tol: float,
    t_end: float | None,
    max_events: int,
    rest_speed: float,
) -> RawRun:
    """Run without gravity. ``rs[p]`` is the sum of the radii of pair ``p``; ``fi[p], fj[p]``
    the mass fractions ``m_i/(m_i + m_j)``, ``m_j/(m_i + m_j)`` (1 and 0 for a fixed ``i``)."""
    nb = len(x)
    npair = nb - 1
    ct = [0.0] * nb
    cx = list(x)
    cv = list(v)
    inelastic = [ek < 1.0 for ek in e]
    law = [(fi[p], fj[p], 1.0 + e[p], e[p]) for p in range(npair)]  # one lookup per collision
    # The sentinel pair ``npair`` is never due; it ends the scan and the heap alike.
    tp = [linear_contact_time(cx[p + 1] - cx[p] - rs[p], cv[p + 1] - cv[p], tol)
          for p in range(npair)] + [_INF]
    use_heap = npair > HEAP_MIN_PAIRS
    hq = [(tk, k) for k, tk in enumerate(tp) if tk < _INF] + [(_INF, npair)]
    heapify(hq)
    # With one or two pairs, tp[1] is a pair or the sentinel: two comparisons pick the same
    # pair as min and index (ties to pair 0; inf < t never holds) at a third of their cost.
    pick2 = 1 <= npair <= 2
    out = RawRun()
    # Collisions go to one flat list, (t, p, v_i, v_j) per collision, one extend each (four
    # appends cost ~30 ns more); it is moved into ``out`` before ``stick`` and at the end.
    rec: list[float] = []
    record = rec.extend
    t_stop = stop_time(t_end)
    inf = _INF  # a local: the loop stores it once or twice per collision
    last = npair - 1
    limit = max_events  # events still allowed = limit - iterations (a stick records several)
    # Collisions per pair at the current instant, kept only if some pair is inelastic (an
    # elastic cycle at one instant always ends by itself).
    track = any(inelastic)
    instant = -1.0
    collided: dict[int, int] = {}
    for n in range(max_events + 1):
        if pick2:
            t = tp[0]
            t1 = tp[1]
            if t1 < t:
                t = t1
                p = 1
            else:
                p = 0
        elif use_heap:
            while True:
                t, p = heappop(hq)
                if tp[p] == t:
                    break
        else:
            t = min(tp)
            p = tp.index(t)
        if t > t_stop:
            break
        if n >= limit:
            _flush(rec, out)
            raise MaxEventsExceeded(max_events, out.times[-1] if out.times else 0.0, t, p)
        j = p + 1
        ui = cv[p]
        uj = cv[j]
        # Centre-of-mass form: v = (1 + e) v_cm - e u, exact for a fixed wall (v_cm = 0).
        wi, wj, oe, ep = law[p]
        vc = wi * ui + wj * uj
        vi = oe * vc - ep * ui
        vj = oe * vc - ep * uj
        sep = vj - vi
        if track or sep <= 0.0:  # the rare paths; an elastic run skips them with one test
            first = -1
            if track:
                if t != instant:
                    instant = t
                    collided.clear()
                count = collided.get(p, 0) + 1
                collided[p] = count
                if inelastic[p] and count > INSTANT_REPEATS:
                    first, group_last = cycling_group(p, collided, nb)
            if first < 0 and (sep <= 0.0 or (inelastic[p] and (
                    sep <= rest_speed or sep <= ROUNDING_SPEED * (abs(ui) + abs(uj))))):
                # Too slow to part (or an elastic rebound lost to rounding): they stick.
                first, group_last = p, j
            if first >= 0:
                _flush(rec, out)
                a, b = stick(first, group_last, t, vc if group_last == first + 1 else None,
                             ct=ct, cx=cx, cv=cv, ch=None, hg=None, mass=mass,
                             rs=rs, e=e, tol=tol, rest_speed=rest_speed, out=out)
                limit -= b - a - 1
                if len(out.times) > max_events:
                    raise MaxEventsExceeded(max_events, t, t, p)
                for k in range(max(a - 1, 0), min(b, last) + 1):
                    tn = t + linear_contact_time(
                        (cx[k + 1] + cv[k + 1] * (t - ct[k + 1]))
                        - (cx[k] + cv[k] * (t - ct[k])) - rs[k], cv[k + 1] - cv[k], tol)
                    tp[k] = tn
                    if use_heap and tn < _INF:
                        heappush(hq, (tn, k))
                continue
        xi = cx[p] + ui * (t - ct[p])
        xj = cx[j] + uj * (t - ct[j])
        ct[p] = t
        ct[j] = t
        cx[p] = xi
        cx[j] = xj
        cv[p] = vi
        cv[j] = vj
        record((t, p, vi, vj))
        tp[p] = inf  # the pair parts, and only a neighbour's collision can bring it back
        if p:
            k = p - 1
            vk = cv[k]
            if vk > vi:
                d = xi - (cx[k] + vk * (t - ct[k])) - rs[k]
                tn = t + d / (vk - vi) if d > tol else t
                tp[k] = tn
                if use_heap:
                    heappush(hq, (tn, k))
            else:
                tp[k] = inf
        if p < last:
            k = j + 1
            vk = cv[k]
            if vj > vk:
                d = (cx[k] + vk * (t - ct[k])) - xj - rs[j]
                tn = t + d / (vj - vk) if d > tol else t
                tp[j] = tn
                if use_heap:
                    heappush(hq, (tn, j))
            else:
                tp[j] = inf
    _flush(rec, out)
    if t_end is None:
        out.beyond = approaching_pair(cx, cv, ct, rs, None)
    return out


def _flush(rec: list[float], out: RawRun) -> None:
    """Move the flat records ``(t, p, v_i, v_j), ...`` of :func:`run_free` into ``out``."""
    if rec:
        out.times.extend(rec[0::4])
        out.pairs.extend(cast("list[int]", rec[1::4]))  # the p of each record
        out.v_i.extend(rec[2::4])
        out.v_j.extend(rec[3::4])
        rec.clear()


def run_gravity(
    x: list[float],
    v: list[float],
    mass: list[float],
    h0: list[float],
    hg: list[float],
    rs: list[float],
    fi: list[float],
    fj: list[float],
    e: list[float],
    *,
    g: float,
    tol: float,
    t_end: float | None,
    max_events: int,
    rest_speed: float,
) -> RawRun:
    """Run under gravity ``g > 0`` along ``-x``.

    ``hg[k]`` is ``g/2`` for a finite body and ``0`` for a fixed one; ``h0[k]`` the same at the
    start, with ``0`` also for the bodies that start at rest on a support.

    A collision in which body ``j`` lands on a still support ``i`` (a fixed body, or one at
    rest on a support) too slowly to leave it again puts ``j`` at rest on ``i``: for a fixed
    ``i`` when the rebound speed ``e s`` is at most ``rest_speed`` (``s`` the landing speed),
    for a resting finite ``i`` when ``s`` itself is (a real impact still goes down the stack).
    The bounces it skips, of heights below ``rest_speed**2 / (2 g)``, last in closed form
    ``sum_n 2 e^n w / g = 2 w / (g (1 - e))`` with ``w = e s`` (exact for a fixed floor); their
    end is kept in ``rest_time``. Any other pair that parts slower than ``rest_speed`` (for
    ``e < 1``) sticks, as in :func:`run_free`.
    """
    nb = len(x)
    npair = nb - 1
    ct = [0.0] * nb
    cx = list(x)
    cv = list(v)
    ch = list(h0)
    ope = [1.0 + ek for ek in e]
    tp = [_INF] * (npair + 1)
    use_heap = npair > HEAP_MIN_PAIRS
    hq: list[tuple[float, int]] = [(_INF, npair)]

    def schedule(k: int, t: float) -> None:
        j = k + 1
        dti = t - ct[k]
        dtj = t - ct[j]
        hi = ch[k]
        hj = ch[j]
        vi = cv[k]
        vj = cv[j]
        xi = cx[k] + (vi - hi * dti) * dti
        xj = cx[j] + (vj - hj * dtj) * dtj
        tn = t + contact_time(xj - xi - rs[k], (vj - 2.0 * hj * dtj) - (vi - 2.0 * hi * dti),
                              hi - hj, tol)
        tp[k] = tn
        if use_heap and tn < _INF:
            heappush(hq, (tn, k))

    for k in range(npair):
        schedule(k, 0.0)
    heapify(hq)
    out = RawRun()
    t_app = out.times.append
    p_app = out.pairs.append
    vi_app = out.v_i.append
    vj_app = out.v_j.append
    t_stop = stop_time(t_end)
    last = npair - 1
    limit = max_events
    track = any(ek < 1.0 for ek in e)
    instant = -1.0
    collided: dict[int, int] = {}
    for n in range(max_events + 1):
        if use_heap:
            while True:
                t, p = heappop(hq)
                if tp[p] == t:
                    break
        else:
            t = min(tp)
            p = tp.index(t)
        if t > t_stop:
            break
        if n >= limit:
            raise MaxEventsExceeded(max_events, out.times[-1] if out.times else 0.0, t, p)
        j = p + 1
        hi = ch[p]
        hj = ch[j]
        dti = t - ct[p]
        dtj = t - ct[j]
        ui = cv[p] - 2.0 * hi * dti
        uj = cv[j] - 2.0 * hj * dtj
        xi = cx[p] + (cv[p] - hi * dti) * dti
        xj = cx[j] + (cv[j] - hj * dtj) * dtj
        ep = e[p]
        vc = fi[p] * ui + fj[p] * uj
        vi = ope[p] * vc - ep * ui
        vj = ope[p] * vc - ep * uj
        sep = vj - vi
        cycling = False
        if track:
            if t != instant:
                instant = t
                collided.clear()
            count = collided.get(p, 0) + 1
            collided[p] = count
            cycling = ep < 1.0 and count > INSTANT_REPEATS
        if cycling or sep <= rest_speed or sep <= ROUNDING_SPEED * (abs(ui) + abs(uj)):
            s = ui - uj
            slow = max(rest_speed, ROUNDING_SPEED * (abs(ui) + abs(uj)))
            if sep <= slow and hi == 0.0 and hg[j] != 0.0 and (hg[p] == 0.0 or s <= slow):
                # j comes to rest on the still support i, which stays still; j is put in
                # contact (it may sit an ulp or two off after many bounces).
                k = len(out.times)
                out.still.append(2 * k)
                out.still.append(2 * k + 1)
                xj = xi + rs[p]
                out.snaps.append((2 * k + 1, xj))
                ch[j] = 0.0
                vi = vj = ui
                if ep < 1.0:
                    out.rest_time = max(out.rest_time, t + 2.0 * ep * s / (g * (1.0 - ep)))
            elif ep < 1.0 or sep <= 0.0:
                first, group_last = cycling_group(p, collided, nb) if cycling else (p, j)
                a, b = stick(first, group_last, t, vc if group_last == first + 1 else None,
                             ct=ct, cx=cx, cv=cv, ch=ch, hg=hg, mass=mass,
                             rs=rs, e=e, tol=tol, rest_speed=rest_speed, out=out)
                limit -= b - a - 1
                if len(out.times) > max_events:
                    raise MaxEventsExceeded(max_events, t, t, p)
                for k in range(max(a - 1, 0), min(b, last) + 1):
                    schedule(k, t)
                continue
            else:
                ch[p] = hg[p]
                ch[j] = hg[j]
        else:
            ch[p] = hg[p]
            ch[j] = hg[j]
        cx[p] = xi
        cx[j] = xj
        ct[p] = t
        ct[j] = t
        cv[p] = vi
        cv[j] = vj
        t_app(t)
        p_app(p)
        vi_app(vi)
        vj_app(vj)
        if p:
            schedule(p - 1, t)
        schedule(p, t)
        if p < last:
            schedule(j, t)
    if t_end is None:
        out.beyond = approaching_pair(cx, cv, ct, rs, ch)
    return out

