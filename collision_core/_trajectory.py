"""Piecewise closed-form trajectories rebuilt from a run's collisions, and sampled vectorised.

Each body moves in closed form between breakpoints (its start, and every collision it takes
part in): after a breakpoint ``(t_k, x_k, v_k, h_k)``

    x(t) = x_k + (v_k - h_k (t - t_k)) (t - t_k),    v(t) = v_k - 2 h_k (t - t_k),

with ``h_k = g/2`` for a free body and 0 for a fixed or resting one. The event loop records only
each collision's time, pair and velocities after it; the position and the velocities just
before a collision follow from the body's previous breakpoint by the formula above. Positions
are accumulated per body with ``numpy.cumsum``, which adds strictly left to right, so they are
bit for bit the numbers the loop computed (the same operations in the same order).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._engine import RawRun
from ._validate import FloatArray

__all__ = ["Trajectory", "build_trajectory"]

IntArray = npt.NDArray[np.intp]


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Breakpoints sorted by body then time (body ``k`` owns ``start[k]:start[k + 1]``), and
    the collisions as parallel arrays."""

    t: FloatArray
    x: FloatArray
    v: FloatArray
    h: FloatArray
    start: IntArray
    event_t: FloatArray
    event_pair: IntArray
    event_u_i: FloatArray
    event_u_j: FloatArray
    event_v_i: FloatArray
    event_v_j: FloatArray

    def sample(self, times: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Positions and velocities at ``times`` (1-D, already checked), each ``(len, N)``.

        At a collision instant a body is at the collision point and has the velocity after it
        (after the last of several collisions at one instant).
        """
        n_bodies = len(self.start) - 1
        positions = np.empty((len(times), n_bodies))
        velocities = np.empty((len(times), n_bodies))
        for k in range(n_bodies):
            lo = int(self.start[k])
            hi = int(self.start[k + 1])
            idx = np.searchsorted(self.t[lo:hi], times, side="right") + (lo - 1)
            dt = times - self.t[idx]
            h = self.h[idx]
            v = self.v[idx]
            positions[:, k] = self.x[idx] + (v - h * dt) * dt
            velocities[:, k] = v - 2.0 * h * dt
        return positions, velocities


def build_trajectory(
    raw: RawRun,
    x0: list[float],
    v0: list[float],
    h0: list[float],
    hg: list[float],
) -> Trajectory:
    """Turn a loop's records into breakpoints (vectorised but for a loop over bodies)."""
    n_bodies = len(x0)
    n = len(raw.times)
    # fromiter reads a list of floats about twice as fast as np.array does.
    event_t = np.fromiter(raw.times, dtype=np.float64, count=n)
    pair = np.fromiter(raw.pairs, dtype=np.intp, count=n)
    v_i = np.fromiter(raw.v_i, dtype=np.float64, count=n)
    v_j = np.fromiter(raw.v_j, dtype=np.float64, count=n)
    h_free = np.array(hg, dtype=np.float64)

    # Breakpoints in the order the loop made them: the starts, then each collision's i and j.
    body = np.concatenate([np.arange(n_bodies), np.column_stack([pair, pair + 1]).ravel()])
    t = np.concatenate([np.zeros(n_bodies), np.repeat(event_t, 2)])
    v = np.concatenate([np.asarray(v0, dtype=np.float64), np.column_stack([v_i, v_j]).ravel()])
    h_after = h_free[np.column_stack([pair, pair + 1]).ravel()] if n else np.zeros(0)
    h_after[np.array(raw.still, dtype=np.intp)] = 0.0  # finite bodies that came to rest
    h = np.concatenate([np.asarray(h0, dtype=np.float64), h_after])
    # By body, and in time order within each body; small integer keys get numpy's radix sort.
    key = body.astype(np.uint16) if n_bodies <= np.iinfo(np.uint16).max else body
    order = np.argsort(key, kind="stable")
    t = t[order]
    v = v[order]
    h = h[order]
    start = np.zeros(n_bodies + 1, dtype=np.intp)
    np.cumsum(np.bincount(body, minlength=n_bodies), out=start[1:])

    # Step from each breakpoint to the next of the same body (the first of a body has none).
    dt = np.zeros_like(t)
    dt[1:] = t[1:] - t[:-1]
    v_prev = np.empty_like(v)
    v_prev[1:] = v[:-1]
    h_prev = np.empty_like(h)
    h_prev[1:] = h[:-1]
    firsts = start[:-1]
    dt[firsts] = 0.0
    v_prev[firsts] = 0.0
    h_prev[firsts] = 0.0
    step = (v_prev - h_prev * dt) * dt
    # Positions are integrated from each body's start, and restart where the loop set one.
    where = np.empty_like(order)
    where[order] = np.arange(len(order))
    restarts = np.zeros(len(t), dtype=bool)
    restarts[firsts] = True
    step[firsts] = np.asarray(x0, dtype=np.float64)
    if raw.snaps:
        codes = np.array([code for code, _ in raw.snaps], dtype=np.intp)
        snapped = where[n_bodies + codes]
        step[snapped] = [x_set for _, x_set in raw.snaps]
        restarts[snapped] = True
    x = np.empty_like(t)
    bounds = np.append(np.flatnonzero(restarts), len(t))
    for lo, hi in zip(bounds[:-1].tolist(), bounds[1:].tolist(), strict=True):
        np.cumsum(step[lo:hi], out=x[lo:hi])
    u_before = v_prev - 2.0 * h_prev * dt
    u_i = u_before[where[n_bodies::2]] if n else np.zeros(0)
    u_j = u_before[where[n_bodies + 1::2]] if n else np.zeros(0)
    return Trajectory(t=t, x=x, v=v, h=h, start=start, event_t=event_t, event_pair=pair,
                      event_u_i=u_i, event_u_j=u_j, event_v_i=v_i, event_v_j=v_j)
