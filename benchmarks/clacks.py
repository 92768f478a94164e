"""A loop specialised to the clacks problem: the reference that `simulate` is measured against.

A light block (mass m, at x1) sits between a fixed wall at x = 0 and a heavy block (mass M,
at x2 > x1) that slides towards it. Every collision is elastic; the light block shuttles
between wall and heavy block until the heavy block leaves faster than the light one can follow.
The number of collisions is floor(pi / arctan(sqrt(m / M))): for M / m = 100^N the first
N + 1 digits of pi (3.14159... collisions), the well-known 3Blue1Brown puzzle.

The loop knows the geometry (only two kinds of event, wall and block) and keeps the state in
local floats, so it is about as fast as event-driven Python can be; it still records every
event's time and velocities, as `collision_core.simulate` does, so the two do the same work.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from collision_core import Body

__all__ = ["ClacksRun", "clacks_bodies", "clacks_count", "clacks_loop", "energy_drift"]

#: Upper bound on events, so that a wrong input cannot loop for ever.
MAX_EVENTS = 10_000_000
#: Body indices as `simulate` numbers them: the wall, the light block, the heavy block.
WALL, LIGHT, HEAVY = 0, 1, 2


@dataclass(frozen=True)
class ClacksRun:
    """Every collision as (time, i, j, u_i, u_j, v_i, v_j), the fields of `simulate`'s Event,
    and the final velocities of the light and the heavy block (m/s)."""

    events: list[tuple[float, int, int, float, float, float, float]]
    v_light: float
    v_heavy: float

    @property
    def count(self) -> int:
        return len(self.events)


def clacks_bodies(mass_ratio: float) -> list[Body]:
    """The problem as `simulate` takes it: the wall at 0, the light block (1 kg) at rest at
    1 m, the heavy one (``mass_ratio`` kg) at 2 m moving towards them at 1 m/s."""
    return [Body(math.inf, 0.0, 0.0, name="wall"), Body(1.0, 1.0, 0.0, name="light"),
            Body(mass_ratio, 2.0, -1.0, name="heavy")]


def energy_drift(v_light: float, v_heavy: float, mass_ratio: float) -> float:
    """|K - K0| / K0 for the bodies of :func:`clacks_bodies` moving at ``v_light`` and
    ``v_heavy`` (every collision is elastic, so K should stay K0)."""
    k0 = 0.5 * mass_ratio
    return abs(0.5 * v_light**2 + 0.5 * mass_ratio * v_heavy**2 - k0) / k0


def clacks_count(mass_ratio: float) -> int:
    """Exact number of collisions for heavy/light mass ratio M/m: floor(pi / atan(sqrt(m/M)))."""
    if not mass_ratio >= 1.0:
        raise ValueError(f"mass_ratio must be >= 1 (M/m), got {mass_ratio}")
    return math.floor(math.pi / math.atan(math.sqrt(1.0 / mass_ratio)))


def clacks_loop(
    m: float,
    big_m: float,
    *,
    x1: float = 1.0,
    x2: float = 2.0,
    v_heavy: float = -1.0,
    max_events: int = MAX_EVENTS,
) -> ClacksRun:
    """Run the clacks problem to its last collision.

    Parameters
    ----------
    m, big_m : float
        Light and heavy masses (kg), > 0.
    x1, x2 : float
        Start positions (m), 0 < x1 < x2 (point blocks; the wall is at 0).
    v_heavy : float
        Heavy block's start velocity (m/s), < 0 (towards the wall); the light one is at rest.
    max_events : int
        Bound on the loop; exceeding it raises RuntimeError rather than truncating.
    """
    if not (m > 0 and big_m > 0):
        raise ValueError(f"m and big_m must be > 0, got m={m}, big_m={big_m}")
    if not 0.0 < x1 < x2:
        raise ValueError(f"positions must satisfy 0 < x1 < x2, got x1={x1}, x2={x2}")
    if not v_heavy < 0:
        raise ValueError(f"v_heavy must be < 0 (moving towards the wall), got {v_heavy}")
    w_light = m / (m + big_m)
    w_heavy = big_m / (m + big_m)
    t, v1, v2 = 0.0, 0.0, v_heavy
    events: list[tuple[float, int, int, float, float, float, float]] = []
    record = events.append
    for _ in range(max_events):
        wall_first = v1 < 0.0 and (v2 >= v1 or -x1 / v1 < (x2 - x1) / (v1 - v2))
        if wall_first:
            dt = -x1 / v1
            x1, x2, t = 0.0, x2 + v2 * dt, t + dt
            record((t, WALL, LIGHT, 0.0, v1, 0.0, -v1))
            v1 = -v1
        elif v2 < v1:
            dt = (x2 - x1) / (v1 - v2)
            x1, t = x1 + v1 * dt, t + dt
            x2 = x1
            vcm = w_light * v1 + w_heavy * v2
            u1, u2 = v1, v2
            v1, v2 = 2.0 * vcm - u1, 2.0 * vcm - u2
            record((t, LIGHT, HEAVY, u1, u2, v1, v2))
        else:
            return ClacksRun(events, v1, v2)
    raise RuntimeError(
        f"clacks_loop reached max_events={max_events} before the last collision; raise it"
    )
