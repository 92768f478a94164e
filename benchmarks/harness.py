"""Timing with repeats: medians, minima and maxima, never a single number.

Each measurement calls a function ``number`` times per repeat, ``repeats`` times, after
``warmup`` untimed calls, with the garbage collector off during the timed calls (as ``timeit``
does, so a collection triggered by earlier work is not charged to the function under test).
"""

from __future__ import annotations

import gc
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

__all__ = [
    "Measured",
    "NotMeasured",
    "Timing",
    "measure",
    "measure_interleaved",
    "time_once",
]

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


@dataclass(frozen=True)
class NotMeasured:
    """Why something was not measured in this run; the report prints the reason verbatim."""

    reason: str

    def __str__(self) -> str:
        return f"not measured in this run: {self.reason}"


#: With automatic warm-up, a first call shorter than this is discarded as a warm-up; a longer
#: one is kept as the first repeat (warming up a 2 s run would only cost time).
WARMUP_BELOW = 0.2
#: With automatic ``number``, each repeat makes enough calls to last about this long (s), so
#: microsecond functions are not timed one call at a time.
REPEAT_AT_LEAST = 0.05
#: What :func:`_timed` collects before it times: generations 0 and 1.
YOUNG_GENERATIONS = 1


def measure(
    fn: Callable[[], T],
    *,
    label: str,
    repeats: int = 5,
    number: int | None = None,
    warmup: int | None = None,
    cases: int = 1,
) -> Measured[T]:
    """Time ``fn`` over ``repeats`` repeats of ``number`` calls each.

    Parameters
    ----------
    fn : callable
        Called with no arguments.
    label : str
        Name of the measurement in the report.
    repeats : int
        Timed repeats (>= 1).
    number : int or None
        Calls per repeat (>= 1). None: enough calls for a repeat to last REPEAT_AT_LEAST
        seconds, judged from the first call.
    warmup : int or None
        Untimed calls before the repeats (>= 0). None: one call is timed first; it is a
        warm-up if shorter than WARMUP_BELOW seconds and the first repeat otherwise.
    cases : int
        Cases solved by one call, for the time per case.

    Returns
    -------
    Measured
        The timing (seconds per call in each repeat) and the value of the last call.
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    if number is not None and number < 1:
        raise ValueError(f"number must be >= 1, got {number}")
    if warmup is not None and warmup < 0:
        raise ValueError(f"warmup must be >= 0 or None, got {warmup}")
    value: Any = None
    seconds: list[float] = []
    first = math.nan
    if warmup is None:
        value, first = _timed(fn, 1)
        if first >= WARMUP_BELOW:
            seconds.append(first)
    else:
        for _ in range(warmup):
            value = fn()
    if number is None:
        if math.isnan(first):
            value, first = _timed(fn, 1)
        number = 1 if first >= REPEAT_AT_LEAST else math.ceil(REPEAT_AT_LEAST / max(first, 1e-9))
        if number > 1 and seconds:
            seconds.clear()
    while len(seconds) < repeats:
        value, elapsed = _timed(fn, number)
        seconds.append(elapsed)
    return Measured(Timing(label, tuple(seconds), cases), value)


def _timed(fn: Callable[[], T], number: int) -> tuple[T, float]:
    """Seconds per call over ``number`` calls, with the garbage collector off meanwhile."""
    # The garbage of earlier calls is young (nothing is promoted while the collector is off):
    # collecting the young generations frees it at a cost that does not grow with the rest of
    # the heap (a full collection is 0.2 s in a process that has built the ten lessons, and
    # the core section times 101 calls).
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


def time_once(fn: Callable[[], T], *, label: str, cases: int = 1) -> Measured[T]:
    """One timed call and no warm-up: for runs too long to repeat (renders, long stress runs)."""
    return measure(fn, label=label, repeats=1, number=1, warmup=0, cases=cases)


def measure_interleaved(
    fns: dict[str, Callable[[], object]], *, repeats: int = 5, cases: int = 1
) -> dict[str, Timing]:
    """Time several functions in turn within each repeat (A B C, A B C, ...).

    On a shared machine the load changes from second to second; interleaving exposes every
    function to the same changes, so ratios between them (a function against its bound) stay
    meaningful even when the absolute times drift. Each function is called once untimed first
    and ``number`` is chosen per function as in :func:`measure`.
    """
    if repeats < 1:
        raise ValueError(f"repeats must be >= 1, got {repeats}")
    numbers = {}
    for name, fn in fns.items():
        _, first = _timed(fn, 1)
        numbers[name] = 1 if first >= REPEAT_AT_LEAST else math.ceil(
            REPEAT_AT_LEAST / max(first, 1e-9))
    seconds: dict[str, list[float]] = {name: [] for name in fns}
    for _ in range(repeats):
        for name, fn in fns.items():
            seconds[name].append(_timed(fn, numbers[name])[1])
    return {name: Timing(name, tuple(s), cases) for name, s in seconds.items()}
