"""The paper estimate of section 4: wall time of many renders on a cluster of two-core workers.

From measured per-lesson costs (seconds of one render on a two-core machine that renders two at
once, so the sharing of its cores is in the figure) the model schedules the tasks as the
cluster engine submits them, longest first, each to the slot that frees first (Dask gives a
free thread the highest-priority task it has), with ``2 * workers`` slots (``dask worker
--nthreads 2`` on each two-core machine). A task's time on its slot is its render cost plus
the measured overhead per task plus its files' transfer at the assumed bandwidth. The client
publishes one lesson at a time while the others render; its commit is in the overhead.

The lower bound beside it is what no schedule can beat: the total work over the slots, and
the longest task.
"""

from __future__ import annotations

import heapq
from collections.abc import Sequence
from dataclasses import dataclass

__all__ = ["Estimate", "TaskCost", "estimate", "longest_first"]


@dataclass(frozen=True)
class TaskCost:
    """One render: its name, its seconds on a slot, and the bytes it sends back."""

    name: str
    seconds: float
    bytes: int

    def __post_init__(self) -> None:
        if not (self.seconds >= 0 and self.bytes >= 0):
            raise ValueError(f"TaskCost {self.name!r}: seconds and bytes must be >= 0, got "
                             f"{self.seconds!r} s and {self.bytes!r} bytes")


@dataclass(frozen=True)
class Estimate:
    """The estimate for one cluster size."""

    workers: int
    slots: int
    tasks: int
    wall_s: float
    lower_bound_s: float
    busy: float  # the slots' busy time over slots x wall: 1.0 is a perfect packing

    def __post_init__(self) -> None:
        if self.workers < 1 or self.slots < self.workers:
            raise ValueError(f"Estimate: {self.workers} workers and {self.slots} slots")
        if self.wall_s + 1e-9 < self.lower_bound_s:
            raise ValueError(f"Estimate: wall {self.wall_s} s below its bound "
                             f"{self.lower_bound_s} s")


def longest_first(times: Sequence[float], slots: int) -> float:
    """Makespan of greedy list scheduling, longest task first, on ``slots`` identical slots."""
    if slots < 1:
        raise ValueError(f"slots must be >= 1, got {slots}")
    free = [0.0] * slots
    for t in sorted(times, reverse=True):
        start = heapq.heappop(free)
        heapq.heappush(free, start + t)
    return max(free)


def estimate(costs: Sequence[TaskCost], workers: int, *, cores_per_worker: int = 2,
             overhead_s: float, bandwidth_bytes_s: float) -> Estimate:
    """The wall time of rendering ``costs`` on ``workers`` machines of ``cores_per_worker``."""
    if bandwidth_bytes_s <= 0 or overhead_s < 0:
        raise ValueError(f"bandwidth must be > 0 and overhead >= 0, got {bandwidth_bytes_s} "
                         f"B/s and {overhead_s} s")
    slots = workers * cores_per_worker
    times = [c.seconds + overhead_s + c.bytes / bandwidth_bytes_s for c in costs]
    wall = longest_first(times, slots)
    bound = max(sum(times) / slots, max(times, default=0.0))
    busy = sum(times) / (slots * wall) if wall > 0 else 1.0
    return Estimate(workers, slots, len(costs), wall, bound, busy)
