"""Timing with repeats: medians, minima and maxima, never a single number.

Each measurement calls a function as many times per repeat as make the repeat long enough to
time, ``repeats`` times, after a warm-up call, with the garbage collector off during the timed
calls (as ``timeit`` does, so a collection triggered by earlier work is not charged to the
function under test).
"""

from __future__ import annotations

import gc
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

__all__ = ["Measured", "Timing", "measure", "measure_interleaved"]

T = TypeVar("T")


@dataclass(frozen=True)
class Timing:
    """Wall times of one measured function.

    Attributes
    ----------
    label : str
        What was measured.
    seconds : tuple of float
        Wall time of one call in each repeat (s).
    cases : int
        Cases solved by one call, so that ``per_case`` is the time of one case.
    """

    label: str
    seconds: tuple[float, ...]
    cases: int = 1

    def __post_init__(self) -> None:
        if not self.seconds:
            raise ValueError(f"seconds must hold at least one repeat, got {self.seconds!r}")
        if self.cases < 1:
            raise ValueError(f"cases must be >= 1, got {self.cases}")

    @property
    def repeats(self) -> int:
        return len(self.seconds)

    @property
    def median(self) -> float:
        return statistics.median(self.seconds)

    @property
    def minimum(self) -> float:
        return min(self.seconds)

    @property
    def maximum(self) -> float:
        return max(self.seconds)

    @property
    def per_case(self) -> float:
        """Median time of one case (s)."""
        return self.median / self.cases

    def as_dict(self) -> dict[str, Any]:
        return {
            "label": self.label,
            "seconds": list(self.seconds),
            "cases": self.cases,
            "median": self.median,
            "min": self.minimum,
            "max": self.maximum,
            "per_case": self.per_case,
        }


@dataclass(frozen=True)
class Measured(Generic[T]):
    """A timing together with the value the last timed call returned."""

    timing: Timing
    value: T = field(repr=False)


#: A first call shorter than this is discarded as a warm-up; a longer one is kept as the first
#: repeat (warming up a long run would only cost time).
WARMUP_BELOW = 0.2
#: Each repeat makes enough calls to last about this long (s), so microsecond functions are
#: not timed one call at a time.
REPEAT_AT_LEAST = 0.05
#: What :func:`_timed` collects before it times: generations 0 and 1.
YOUNG_GENERATIONS = 1


def measure(fn: Callable[[], T], *, label: str, repeats: int = 5, cases: int = 1
            ) -> Measured[T]:
    """Time ``fn`` (called with no arguments) over ``repeats`` repeats (>= 1).

    A first call is timed on its own: it is a warm-up if shorter than WARMUP_BELOW seconds and
    the first repeat otherwise, and it sets the calls per repeat, enough for a repeat to last
    REPEAT_AT_LEAST seconds. ``label`` names the measurement in the report, ``cases`` the
    cases one call solves (for the time per case). Returns the timing (seconds per call in each
    repeat) and the value of the last call.
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    value, first = _timed(fn, 1)
    number = _calls_per_repeat(first)
    seconds = [first] if first >= WARMUP_BELOW else []
    while len(seconds) < repeats:
        value, elapsed = _timed(fn, number)
        seconds.append(elapsed)
    return Measured(Timing(label, tuple(seconds), cases), value)


def _calls_per_repeat(first: float) -> int:
    """Calls for a repeat to last about REPEAT_AT_LEAST, from one call lasting ``first`` s."""
    return 1 if first >= REPEAT_AT_LEAST else math.ceil(REPEAT_AT_LEAST / max(first, 1e-9))


def _timed(fn: Callable[[], T], number: int) -> tuple[T, float]:
    """Seconds per call over ``number`` calls, with the garbage collector off meanwhile."""
    # The garbage of earlier calls is young (nothing is promoted while the collector is off):
    # collecting the young generations frees it at a cost that does not grow with the rest of
    # the heap, whereas a full collection would walk everything the process holds (the lessons
    # a section built before, say) before every timed repeat.
    gc.collect(YOUNG_GENERATIONS)
    was_enabled = gc.isenabled()
    gc.disable()
    try:
        start = time.perf_counter()
        for _ in range(number):
            value = fn()
        elapsed = (time.perf_counter() - start) / number
    finally:
        if was_enabled:
            gc.enable()
    return value, elapsed


def measure_interleaved(
    fns: dict[str, Callable[[], object]], *, repeats: int = 5, cases: int = 1
) -> dict[str, Timing]:
    """Time several functions in turn within each repeat (A B C, A B C, ...).

    On a shared machine the load changes from second to second; interleaving exposes every
    function to the same changes, so ratios between them (a function against its bound) stay
    meaningful even when the absolute times drift. Each function is called once untimed first,
    which sets its calls per repeat as in :func:`measure`.
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    numbers = {name: _calls_per_repeat(_timed(fn, 1)[1]) for name, fn in fns.items()}
    seconds: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(repeats):
        for name, fn in fns.items():
            seconds[name].append(_timed(fn, numbers[name])[1])
    return {name: Timing(name, tuple(s), cases) for name, s in seconds.items()}
