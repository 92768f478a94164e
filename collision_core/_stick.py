"""The rare events of a run: bodies that stick, and the bookkeeping the event loops share.

Inelastic collapse: three or more bodies with ``e < 1`` can collide infinitely often in a
finite time (a light ball squeezed between two heavy ones), the gaps shrinking to nothing while
the relative speeds die away geometrically. Resolving contacts one pair at a time never ends
there, so a collision whose bodies would part slower than ``rest_speed`` makes them stick: they
form a cluster moving at its centre-of-mass velocity, and the cluster takes in each touching
neighbour that moves towards it so slowly that its own rebound would be slower than
``rest_speed`` too (with ``e = 0``: any approaching neighbour). A cluster that takes in a fixed
body is stopped by it; under gravity its members resting on a still body below them then rest
on it. Forming a cluster of bodies ``a .. b`` is recorded as the events of pairs
``(a, a+1) .. (b-1, b)`` at one instant, in order, each putting both its bodies at the cluster
velocity (momentum is conserved over the chain, not by each of its links).
"""

from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field

from ._roots import closes

__all__ = [
    "INSTANT_REPEATS",
    "ROUNDING_SPEED",
    "ContactBeyondFloatRange",
    "MaxEventsExceeded",
    "RawRun",
    "approaching_pair",
    "cycling_group",
    "stick",
    "stop_time",
]

INSTANT_REPEATS = 64
"""An inelastic pair colliding more often than this at one instant is taken to be caught in an
endless cycle of contacts (see :func:`cycling_group`)."""

ROUNDING_SPEED = 32.0 * sys.float_info.epsilon
"""A separation speed below this times ``|u_i| + |u_j|`` is rounding noise, treated as zero."""

_INF = math.inf
_NO_END = sys.float_info.max  # a stop time that every finite event time passes and inf does not


class MaxEventsExceeded(RuntimeError):
    """More collisions were due than ``max_events`` allows; nothing is returned half-done."""

    def __init__(self, max_events: int, time: float, next_time: float, pair: int) -> None:
        self.max_events = max_events
        self.time = time
        self.next_time = next_time
        self.pair = pair
        super().__init__(
            f"simulate stopped: max_events={max_events} collisions were processed by "
            f"t={time!r} s and more are due (the next between bodies {pair} and {pair + 1} "
            f"at t={next_time!r} s). Pass a larger max_events, or a t_end to stop earlier; "
            "a run with t_end=None ends only when no collision can happen any more, which "
            "elastic bouncing under gravity (e = 1) never reaches."
        )


class ContactBeyondFloatRange(ArithmeticError):
    """Two neighbours approach but touch only after the largest float time: a run without
    ``t_end`` cannot reach its end. Every float time comes before that contact, so the same
    bodies simulate exactly with any finite ``t_end``."""

    def __init__(self, pair: int, names: tuple[str, str], gap: float, closing_speed: float,
                 time: float) -> None:
        self.pair = pair
        self.gap = gap
        self.closing_speed = closing_speed
        self.time = time
        log_t = (math.log10(gap) - math.log10(closing_speed)
                 if gap > 0.0 and closing_speed > 0.0 else math.inf)
        who = " and ".join(f"{k} {name!r}" if name else str(k)
                           for k, name in zip((pair, pair + 1), names, strict=True))
        super().__init__(
            f"simulate cannot run until nothing collides: bodies {who} approach each other "
            f"(closing at {closing_speed!r} m/s across a gap of {gap!r} m, at t={time!r} s) but "
            f"would touch only about 10^{log_t:.1f} s later, beyond the largest float "
            f"({sys.float_info.max:.3g} s). Every representable time comes before that contact: "
            "pass a finite t_end (the run is then exact up to it), or express the problem in "
            "other units."
        )


@dataclass
class RawRun:
    """What a loop hands back: one entry per collision, in time order."""

    times: list[float] = field(default_factory=list)
    pairs: list[int] = field(default_factory=list)
    v_i: list[float] = field(default_factory=list)
    v_j: list[float] = field(default_factory=list)
    still: list[int] = field(default_factory=list)
    """Breakpoints after which a body rests (``h = 0``) although it is finite: ``2 n`` for body
    ``i`` of collision ``n``, ``2 n + 1`` for its body ``j``."""
    snaps: list[tuple[int, float]] = field(default_factory=list)
    """Breakpoints (coded as in ``still``) whose position is set, not integrated: a body coming
    to rest is put exactly in contact with its support."""
    rest_time: float = 0.0
    """Latest closed-form end of a summed bounce sequence (0 if none)."""
    beyond: tuple[int, float, float, float] | None = None
    """``(pair, gap, closing speed, time)`` of a pair left approaching when a run without a stop
    time ran out of float time (:class:`ContactBeyondFloatRange`), else None."""


def approaching_pair(cx: list[float], cv: list[float], ct: list[float], rs: list[float],
                     ch: list[float] | None) -> tuple[int, float, float, float] | None:
    """The first neighbour pair whose gap still closes, as ``(pair, gap, closing speed, time)``
    at the later of its two bodies' last breakpoints; None if no pair ever meets again.

    Called when a run without ``t_end`` has no finite contact time left: a pair that closes is
    then one whose contact time is beyond the float range.
    """
    for k in range(len(cx) - 1):
        j = k + 1
        t = max(ct[k], ct[j])
        hi = 0.0 if ch is None else ch[k]
        hj = 0.0 if ch is None else ch[j]
        dti, dtj = t - ct[k], t - ct[j]
        xi = cx[k] + (cv[k] - hi * dti) * dti
        xj = cx[j] + (cv[j] - hj * dtj) * dtj
        w = (cv[j] - 2.0 * hj * dtj) - (cv[k] - 2.0 * hi * dti)
        gap = xj - xi - rs[k]
        if closes(gap, w, hi - hj):
            return k, gap, -w, t
    return None


def stop_time(t_end: float | None) -> float:
    """The loops' stop test is ``t > stop``: ``None`` stops only at ``t = inf``."""
    return _NO_END if t_end is None else t_end


def cycling_group(p: int, collided: dict[int, int], n_bodies: int) -> tuple[int, int]:
    """The bodies of the touching run of pairs around pair ``p`` that have collided at this
    instant (``collided`` counts each pair's collisions at it): the group to stick.

    Contacts resolved one at a time can cycle forever at one instant: a light ball squeezed
    between a floor and a heavy ball goes back and forth between them, the heavy ball giving
    up a fraction ``~ m/M`` of its speed per cycle. With ``e < 1`` somewhere in the cycle the
    velocities converge, and since every pair that keeps colliding must then close in ever
    more slowly, the limit is the whole group at one velocity (its centre-of-mass velocity, 0
    with a fixed body in it). Sticking the group after :data:`INSTANT_REPEATS` collisions of an
    inelastic pair jumps to that limit; a cycle that would have ended by itself later is cut
    short by at most its remaining relative speeds.
    """
    a, b = p, p + 1
    while a > 0 and collided.get(a - 1):
        a -= 1
    while b < n_bodies - 1 and collided.get(b):
        b += 1
    return a, b


def _cluster_velocity(a: int, b: int, u: dict[int, float], mass: list[float]) -> float:
    if any(mass[k] == _INF for k in range(a, b + 1)):
        return 0.0
    top = max(mass[a:b + 1])  # scaled masses keep the sums finite at any scale
    weights = [mass[k] / top for k in range(a, b + 1)]
    return sum(w * u[k] for w, k in zip(weights, range(a, b + 1), strict=True)) / sum(weights)


def stick(
    first: int,
    last: int,
    t: float,
    vc: float | None,
    *,
    ct: list[float],
    cx: list[float],
    cv: list[float],
    ch: list[float] | None,
    hg: list[float] | None,
    mass: list[float],
    rs: list[float],
    e: list[float],
    tol: float,
    rest_speed: float,
    out: RawRun,
) -> tuple[int, int]:
    """Make bodies ``first .. last`` stick at ``t``, grow their cluster, update the bodies'
    states and record the events; return the cluster's first and last body.

    ``vc`` is the centre-of-mass velocity of a pair (``last = first + 1``) as the loop computed
    it (so that a sticking pair matches ``perfectly_inelastic`` bit for bit), ``None`` to
    compute it. ``ch, hg`` are the loop's half-accelerations (``None`` without gravity).
    """
    nb = len(cx)

    def velocity(k: int) -> float:
        return cv[k] if ch is None else cv[k] - 2.0 * ch[k] * (t - ct[k])

    def position(k: int) -> float:
        dt = t - ct[k]
        return cx[k] + (cv[k] - (0.0 if ch is None else ch[k]) * dt) * dt

    def joins(rel: float, e_k: float, gap: float, uk: float, vcl: float) -> bool:
        # A touching neighbour closing in at ``rel`` would itself rebound at ``e_k rel``.
        slow = max(rest_speed, ROUNDING_SPEED * (abs(uk) + abs(vcl)))
        return rel >= 0.0 and e_k * rel <= slow and gap <= tol

    a, b = first, last
    u = {k: velocity(k) for k in range(a, b + 1)}
    vcl = _cluster_velocity(a, b, u, mass) if vc is None else vc
    while True:
        grew = False
        if a > 0:
            k = a - 1
            uk = velocity(k)
            if joins(uk - vcl, e[k], position(a) - position(k) - rs[k], uk, vcl):
                a = k
                u[k] = uk
                grew = True
        if b < nb - 1:
            k = b + 1
            uk = velocity(k)
            if joins(vcl - uk, e[b], position(k) - position(b) - rs[b], uk, vcl):
                b = k
                u[k] = uk
                grew = True
        if not grew:
            break
        vcl = _cluster_velocity(a, b, u, mass)

    xs = [position(k) for k in range(a, b + 1)]
    rests = [False] * (b - a + 1)
    if ch is not None and hg is not None and vcl == 0.0:
        below_still = a > 0 and ch[a - 1] == 0.0 and velocity(a - 1) == 0.0 and (
            xs[0] - position(a - 1) - rs[a - 1] <= tol)
        for m in range(b - a + 1):
            k = a + m
            on_still = (rests[m - 1] or mass[k - 1] == _INF) if m else below_still
            rests[m] = hg[k] != 0.0 and on_still
            if rests[m]:  # in contact with what it rests on
                xs[m] = (xs[m - 1] if m else position(a - 1)) + rs[k - 1]
    for m, x in enumerate(xs):
        k = a + m
        ct[k] = t
        cx[k] = x
        cv[k] = vcl
        if ch is not None and hg is not None:
            ch[k] = 0.0 if rests[m] else hg[k]
    for k in range(a, b):
        n = len(out.times)
        out.times.append(t)
        out.pairs.append(k)
        out.v_i.append(vcl)
        out.v_j.append(vcl)
        if rests[k - a]:
            out.still.append(2 * n)
            out.snaps.append((2 * n, xs[k - a]))
        if rests[k + 1 - a]:
            out.still.append(2 * n + 1)
            out.snaps.append((2 * n + 1, xs[k + 1 - a]))
    return a, b
