"""Section 1 targets: `collide` against the memory-bandwidth bound, `simulate` against the
specialised clacks loop, with profiles that say where the time goes."""

from __future__ import annotations

import cProfile
import math
import pstats
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.clacks import clacks_count, clacks_loop
from benchmarks.harness import measure, measure_interleaved
from benchmarks.methods import naive_numpy
from benchmarks.problems import two_body_cases
from benchmarks.proposals import collide_blocked_cases

__all__ = ["bandwidth_target", "clacks_target", "peak_temporaries", "profile_top",
           "scalar_target"]

#: The checkout's root as profiles print it ("collision_core/..." reads the same in any clone).
_ROOT = str(Path(__file__).resolve().parents[1]) + "/"
#: Arrays read (m1, m2, u1, u2, e) and written (v1, v2) by collide, 8 bytes per element each.
READ_ARRAYS, WRITTEN_ARRAYS = 5, 2


def profile_top(fn: Callable[[], object], *, top: int = 8) -> list[dict[str, Any]]:
    """The functions with the largest self time in one call of ``fn`` (cProfile)."""
    profiler = cProfile.Profile()
    profiler.enable()
    fn()
    profiler.disable()
    stats = pstats.Stats(profiler)
    total = sum(row[2] for row in stats.stats.values())  # type: ignore[attr-defined]
    rows = []
    for (filename, line, name), (_, calls, tottime, cumtime, _) in stats.stats.items():  # type: ignore[attr-defined]
        short = filename.split("site-packages/")[-1].removeprefix(_ROOT)
        rows.append({"function": f"{short}:{line}({name})", "calls": calls, "self": tottime,
                     "cumulative": cumtime, "share": tottime / total if total else math.nan})
    rows.sort(key=lambda r: r["self"], reverse=True)
    return rows[:top]


def peak_temporaries(fn: Callable[[], object]) -> int:
    """Peak bytes allocated while ``fn`` runs (numpy reports its buffers to tracemalloc)."""
    tracemalloc.start()
    try:
        tracemalloc.reset_peak()
        base = tracemalloc.get_traced_memory()[0]
        fn()
        return tracemalloc.get_traced_memory()[1] - base
    finally:
        tracemalloc.stop()


def _collide_general(*cases: Any) -> object:
    """`collide`'s general array path: full checks, then the law on whole numpy arrays (what
    arrays too small for the compiled pass, or outside its common case, take)."""
    from collision_core import two_body

    two_body._check_collide(*cases)
    return two_body._collide("array", *two_body._prepare("array", *cases))


def bandwidth_target(n: int, repeats: int) -> dict[str, Any]:
    """Time `collide`, naive numpy and the proposal on ``n`` cases against numpy moving the
    same bytes (each of the 5 inputs read once, 2 fresh outputs written), interleaved."""
    from collision_core import collide

    cases = two_body_cases(n)
    m1, m2, u1, u2, e = cases.m1, cases.m2, cases.u1, cases.u2, cases.e
    o1, o2 = np.empty(n), np.empty(n)
    fns: dict[str, Callable[[], object]] = {
        "collide": lambda: collide(m1, m2, u1, u2, e),
        "naive": lambda: naive_numpy(cases),
        "general": lambda: _collide_general(m1, m2, u1, u2, e),
        "proposal": lambda: collide_blocked_cases(cases),
        "same_bytes": lambda: (np.add(m1, m2), np.add(u1, u2), float(np.add.reduce(e))),
        "same_bytes_preallocated": lambda: (np.add(m1, m2, out=o1), np.add(u1, u2, out=o2),
                                            float(np.add.reduce(e))),
        "copy": lambda: np.copyto(o1, m1),
        "add": lambda: np.add(m1, m2, out=o1),
    }
    timings = measure_interleaved(fns, repeats=max(repeats, 5), cases=n)
    bytes_moved = 8 * n * (READ_ARRAYS + WRITTEN_ARRAYS)
    bound = timings["same_bytes"]
    codes = ("collide", "naive", "general", "proposal")
    return {
        "n": n,
        "bytes": bytes_moved,
        "bound_seconds": bound.median,
        "bound_min_seconds": bound.minimum,
        "bandwidth_GBps": {
            "same_bytes": bytes_moved / bound.minimum / 1e9,
            "copy": 16 * n / timings["copy"].minimum / 1e9,
            "add": 24 * n / timings["add"].minimum / 1e9,
        },
        "kernels": {k: t.as_dict() for k, t in timings.items() if k not in codes},
        "timings": {k: timings[k].as_dict() for k in codes},
        # Ratios of medians, and of minima (the least disturbed repeat of each).
        "ratios": {k: timings[k].median / bound.median for k in codes},
        "ratios_min": {k: timings[k].minimum / bound.minimum for k in codes},
        "peak_temporaries": {k: peak_temporaries(fns[k]) for k in codes},
        "profile": profile_top(fns["collide"]),
    }


def _clacks_bodies(ratio: float) -> list[Any]:
    from collision_core import Body

    return [Body(math.inf, 0.0, 0.0, name="wall"), Body(1.0, 1.0, 0.0, name="light"),
            Body(ratio, 2.0, -1.0, name="heavy")]


def clacks_target(digits: int, repeats: int) -> dict[str, Any]:
    """`simulate` against :func:`clacks_loop` for heavy/light = 100**digits."""
    from collision_core import simulate

    ratio = 100.0**digits
    expected = clacks_count(ratio)
    max_events = expected + 10
    bodies = _clacks_bodies(ratio)
    timings = measure_interleaved({
        "loop": lambda: clacks_loop(1.0, ratio),
        "simulate": lambda: simulate(bodies, max_events=max_events),
    }, repeats=repeats)
    sim_events = measure(lambda: simulate(bodies, max_events=max_events).events,
                         label="simulate+events", repeats=max(1, repeats // 2))
    loop_run = clacks_loop(1.0, ratio)
    run = simulate(bodies, max_events=max_events)
    energy0 = 0.5 * ratio * 1.0
    v_end = run.velocities([run.t_final])[0]
    energy_sim = 0.5 * v_end[1] ** 2 + 0.5 * ratio * v_end[2] ** 2
    lr = loop_run
    energy_loop = 0.5 * lr.v_light**2 + 0.5 * ratio * lr.v_heavy**2
    per_loop = timings["loop"].median / lr.count
    per_sim = timings["simulate"].median / run.n_events
    return {
        "ratio": ratio,
        "expected_events": expected,
        "loop_events": lr.count,
        "simulate_events": run.n_events,
        "loop": timings["loop"].as_dict(),
        "simulate": timings["simulate"].as_dict(),
        "simulate_with_events": sim_events.timing.as_dict(),
        "per_event": {"loop": per_loop, "simulate": per_sim,
                      "simulate_with_events": sim_events.timing.median / run.n_events},
        "ratio_to_loop": per_sim / per_loop,
        "ratio_to_loop_min": (timings["simulate"].minimum / run.n_events)
                             / (timings["loop"].minimum / lr.count),
        "energy_residual": {"loop": abs(energy_loop - energy0) / energy0,
                            "simulate": abs(energy_sim - energy0) / energy0},
        "profile": profile_top(lambda: simulate(bodies, max_events=max_events)),
    }


def closed_form(m1: float, m2: float, u1: float, u2: float, e: float) -> tuple[float, float]:
    """The centre-of-mass form in plain Python, no checks: what a scalar collide call is
    compared with."""
    vcm = (m1 * u1 + m2 * u2) / (m1 + m2)
    return (1 + e) * vcm - e * u1, (1 + e) * vcm - e * u2


def scalar_target(repeats: int, calls: int = 20_000) -> dict[str, Any]:
    """A scalar `collide(m1, m2, u1, u2, e)` call against :func:`closed_form`, per call, on the
    same 64 cases, interleaved; and the same call with ints (the full checks)."""
    from collision_core import collide

    cases = two_body_cases(64)
    rows = [tuple(float(a[k]) for a in (cases.m1, cases.m2, cases.u1, cases.u2, cases.e))
            for k in range(64)]
    loops = max(1, calls // len(rows))

    def run(fn: Callable[..., object], args: list[tuple[Any, ...]]) -> Callable[[], object]:
        def timed() -> object:
            for _ in range(loops):
                for a in args:
                    fn(*a)
            return None
        return timed

    ints = [(1, 2, 3, -1, 0.5)] * len(rows)
    timings = measure_interleaved({"collide": run(collide, rows),
                                   "closed_form": run(closed_form, rows),
                                   "collide_full_checks": run(collide, ints)},
                                  repeats=max(repeats, 5))
    per = {k: t.median / (loops * len(rows)) for k, t in timings.items()}
    return {"per_call": per, "ratio": per["collide"] / per["closed_form"],
            "ratio_min": timings["collide"].minimum / timings["closed_form"].minimum,
            "full_checks_ratio": per["collide_full_checks"] / per["closed_form"],
            "timings": {k: t.as_dict() for k, t in timings.items()}}
