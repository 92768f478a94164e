"""The free event loop records every collision bit for bit as a plain event loop would.

Oracle: a loop written for clarity, not speed, in this file: it keeps each body's last
breakpoint, schedules a pair's contact when one of its bodies changes, takes the earliest pair
(lowest index on a tie) with ``min`` and ``index``, and applies :func:`collision_core.collide`.
It does the same floating-point operations in the same order as the engine, so the two must
agree to the last bit (compared as ``float.hex``, which tells ``-0.0`` from ``0.0``), whatever
the engine does to go fast (two-pair comparisons, flat records, a heap for many pairs). Scenes
stay away from sticking (the reference checks that), which :mod:`collision_core._stick` owns.
"""

from __future__ import annotations

import dataclasses
import math
import sys

import numpy as np
import pytest

from collision_core import Body, Event, MaxEventsExceeded, _engine, collide, simulate
from collision_core._stick import ROUNDING_SPEED
from collision_core.simulate import REST_SPEED_FRACTION

INF = math.inf
TOUCH = 8.0 * sys.float_info.epsilon  # simulate's contact tolerance, per unit of |x| + radius

Record = tuple[float, int, int, float, float, float, float]


def reference_events(
    bodies: list[Body], e: float, *, t_end: float | None = None, max_events: int = 10**6
) -> tuple[list[Record], Record | None]:
    """Every collision up to ``t_end`` as ``(time, i, j, u_i, u_j, v_i, v_j)``, and the first
    one beyond ``max_events`` (``None`` if the run ends first)."""
    n = len(bodies)
    t0 = [0.0] * n  # each body's last breakpoint: time, position, velocity after it
    x0 = [b.x for b in bodies]
    v0 = [b.v for b in bodies]
    tol = TOUCH * max(abs(b.x) + b.radius for b in bodies)
    rest_speed = REST_SPEED_FRACTION * max(abs(b.v) for b in bodies)

    def contact(k: int, t: float) -> float:
        closing = v0[k] - v0[k + 1]
        if closing <= 0.0:
            return INF
        gap = ((x0[k + 1] + v0[k + 1] * (t - t0[k + 1])) - (x0[k] + v0[k] * (t - t0[k]))
               - (bodies[k].radius + bodies[k + 1].radius))
        return t + gap / closing if gap > tol else t

    due = [contact(k, 0.0) for k in range(n - 1)]
    events: list[Record] = []
    while due:
        t = min(due)
        p = due.index(t)
        if t == INF or (t_end is not None and t > t_end):
            return events, None
        i, j = p, p + 1
        u_i, u_j = v0[i], v0[j]
        v_i, v_j = collide(bodies[i].mass, bodies[j].mass, u_i, u_j, e)
        sep = v_j - v_i
        assert sep > 0.0 and (e == 1.0 or sep > max(
            rest_speed, ROUNDING_SPEED * (abs(u_i) + abs(u_j)))), "scene reaches sticking"
        record = (t, i, j, u_i, u_j, v_i, v_j)
        if len(events) == max_events:
            return events, record
        events.append(record)
        for k in (i, j):
            x0[k] += v0[k] * (t - t0[k])
            t0[k] = t
        v0[i], v0[j] = v_i, v_j
        for k in range(max(p - 1, 0), min(p + 1, n - 2) + 1):
            due[k] = contact(k, t)
    return events, None


def bits(record: Record) -> tuple[object, ...]:
    return tuple(value.hex() if isinstance(value, float) else value for value in record)


def fields_of(event: Event) -> Record:
    return dataclasses.astuple(event)  # type: ignore[return-value]


def wall(x: float) -> Body:
    return Body(INF, x, 0.0)


def clacks(ratio: float) -> list[Body]:
    return [wall(0.0), Body(1.0, 1.0, 0.0), Body(ratio, 2.0, -1.0)]


def gas(n: int, seed: int) -> list[Body]:
    """``n`` bodies of radius 1/8 between two walls, some starting in contact (a step of 1/4:
    ties at one instant)."""
    rng = np.random.default_rng(seed)
    x = np.cumsum(rng.choice([0.25, 0.5, 1.0, 1.5], n)) + 1.0
    return [wall(0.0),
            *(Body(float(rng.uniform(0.5, 2.0)), float(x[k]), float(rng.choice([-1.5, 0.0, 1.0])),
                   radius=0.125) for k in range(n)),
            wall(float(x[-1]) + 1.0)]


# (bodies, e, t_end): the two-pair comparisons, one pair, the scan, the heap, and e < 1.
SCENES = {
    "clacks 1e6": (clacks(1e6), 1.0, None),
    "clacks 1e6 to t_end": (clacks(1e6), 1.0, 2.0),
    "one pair approaching": ([Body(2.0, -1.0, 3.0), Body(3.0, 1.0, -0.5, radius=0.1)], 1.0, None),
    "one pair apart": ([Body(2.0, -1.0, -3.0), Body(3.0, 1.0, 0.5)], 1.0, None),
    "two pairs, wall on the right": ([Body(5.0, 0.0, 1.0), Body(1.0, 1.0, 0.0), wall(2.0)],
                                     1.0, None),
    "two pairs due at one instant": ([Body(1.0, -1.0, 1.0), Body(2.0, 0.0, 0.0),
                                      Body(1.0, 1.0, -1.0)], 1.0, None),
    "cradle": ([Body(1.0, -1.0, 1.0, radius=0.5), *(Body(1.0, float(k), 0.0, radius=0.5)
                                                     for k in range(1, 5))], 1.0, None),
    "scan, elastic": (gas(8, 1), 1.0, 20.0),
    "scan, e = 0.9": (gas(8, 2), 0.9, 3.0),
    "heap, elastic": (gas(2 * _engine.HEAP_MIN_PAIRS, 3), 1.0, 6.0),
}


@pytest.mark.parametrize("scene", SCENES)
def test_free_runs_record_every_collision_bit_for_bit_as_a_plain_event_loop(scene: str) -> None:
    bodies, e, t_end = SCENES[scene]
    expected, _ = reference_events(bodies, e, t_end=t_end)
    run = simulate(bodies, restitution=e, t_end=t_end)
    got = [fields_of(ev) for ev in run.events]
    assert [bits(r) for r in got] == [bits(r) for r in expected]
    assert all(type(value) is type(ref) for r, rr in zip(got, expected, strict=True)
               for value, ref in zip(r, rr, strict=True))
    assert run.n_events == len(expected)
    if t_end is None:
        assert run.t_final == (expected[-1][0] if expected else 0.0)
    if scene != "one pair apart":
        assert len(expected) > 0


@pytest.mark.parametrize(
    "scene", ["clacks 1e6", "two pairs due at one instant", "scan, e = 0.9", "heap, elastic"]
)
@pytest.mark.parametrize("fraction", [0.0, 0.5, 1.0])
def test_max_events_stops_at_the_collision_the_plain_loop_reaches(
    scene: str, fraction: float
) -> None:
    bodies, e, t_end = SCENES[scene]
    everything, _ = reference_events(bodies, e, t_end=t_end)
    allowed = int(fraction * (len(everything) - 1))
    done, due = reference_events(bodies, e, t_end=t_end, max_events=allowed)
    assert due is not None
    with pytest.raises(MaxEventsExceeded) as caught:
        simulate(bodies, restitution=e, t_end=t_end, max_events=allowed)
    error = caught.value
    assert error.max_events == allowed
    assert error.time == (done[-1][0] if done else 0.0)
    assert (error.next_time, error.pair) == (due[0], due[1])
    assert simulate(bodies, restitution=e, t_end=t_end, max_events=len(everything)).n_events == (
        len(everything))


def test_run_events_are_the_events_that_event_itself_builds() -> None:
    run = simulate(gas(8, 4), restitution=0.9, t_end=30.0)
    assert run.n_events > 20
    rebuilt = tuple(Event(*fields_of(ev)) for ev in run.events)
    assert run.events == rebuilt
    assert [hash(ev) for ev in run.events] == [hash(ev) for ev in rebuilt]
    assert [repr(ev) for ev in run.events] == [repr(ev) for ev in rebuilt]
    assert all(type(ev) is Event for ev in run.events)
    with pytest.raises(dataclasses.FrozenInstanceError):
        run.events[0].time = 0.0  # type: ignore[misc]
