"""Section 1's targets: `collide` against the memory-bandwidth bound and against the closed form
in plain Python, `simulate` against the specialised clacks loop; with the profiles that say
where the time goes, and their tables."""

from __future__ import annotations

import cProfile
import math
import pstats
import tracemalloc
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.clacks import clacks_bodies, clacks_count, clacks_loop, energy_drift
from benchmarks.config import BenchConfig
from benchmarks.harness import measure, measure_interleaved
from benchmarks.problem_a import naive_numpy, two_body_cases
from benchmarks.report import Section, Table, Target, fmt_bytes, fmt_err, fmt_ratio, fmt_time

__all__ = ["COLLIDE_LIMIT", "SCALAR_LIMIT", "SIMULATE_LIMIT", "add_targets", "bandwidth_target",
           "clacks_target", "peak_temporaries", "profile_top", "scalar_target"]

COLLIDE_LIMIT = 2.0
SIMULATE_LIMIT = 3.0
SCALAR_LIMIT = 2.0
#: The checkout's root as profiles print it ("collision_core/..." reads the same in any clone).
_ROOT = str(Path(__file__).resolve().parents[1]) + "/"
#: Arrays read (m1, m2, u1, u2, e) and written (v1, v2) by collide, 8 bytes per element each.
READ_ARRAYS, WRITTEN_ARRAYS = 5, 2
#: The codes timed against the bound (the other rows of its table are numpy kernels).
_CODES = {"collide": "collision_core.collide", "naive": "naive numpy (eqs. 7-8)",
          "general": "collide's general array path (checks, then the law on numpy arrays)"}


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
    """Time `collide`, naive numpy and collide's general path on ``n`` cases against numpy
    moving the same bytes (each of the 5 inputs read once, 2 fresh outputs written),
    interleaved."""
    from collision_core import collide

    cases = two_body_cases(n)
    m1, m2, u1, u2, e = cases.m1, cases.m2, cases.u1, cases.u2, cases.e
    o1, o2 = np.empty(n), np.empty(n)
    fns: dict[str, Callable[[], object]] = {
        "collide": lambda: collide(m1, m2, u1, u2, e),
        "naive": lambda: naive_numpy(cases),
        "general": lambda: _collide_general(m1, m2, u1, u2, e),
        "same_bytes": lambda: (np.add(m1, m2), np.add(u1, u2), float(np.add.reduce(e))),
        "same_bytes_preallocated": lambda: (np.add(m1, m2, out=o1), np.add(u1, u2, out=o2),
                                            float(np.add.reduce(e))),
        "copy": lambda: np.copyto(o1, m1),
        "add": lambda: np.add(m1, m2, out=o1),
    }
    timings = measure_interleaved(fns, repeats=max(repeats, 5), cases=n)
    bytes_moved = 8 * n * (READ_ARRAYS + WRITTEN_ARRAYS)
    bound = timings["same_bytes"]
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
        "kernels": {k: t.as_dict() for k, t in timings.items() if k not in _CODES},
        "timings": {k: timings[k].as_dict() for k in _CODES},
        # Ratios of medians, and of minima (the least disturbed repeat of each).
        "ratios": {k: timings[k].median / bound.median for k in _CODES},
        "ratios_min": {k: timings[k].minimum / bound.minimum for k in _CODES},
        "peak_temporaries": {k: peak_temporaries(fns[k]) for k in _CODES},
        "profile": profile_top(fns["collide"]),
    }


def clacks_target(digits: int, repeats: int) -> dict[str, Any]:
    """`simulate` against :func:`~benchmarks.clacks.clacks_loop` for heavy/light =
    100**digits."""
    from collision_core import simulate

    ratio = 100.0**digits
    expected = clacks_count(ratio)
    max_events = expected + 10
    bodies = clacks_bodies(ratio)
    timings = measure_interleaved({
        "loop": lambda: clacks_loop(1.0, ratio),
        "simulate": lambda: simulate(bodies, max_events=max_events),
    }, repeats=repeats)
    sim_events = measure(lambda: simulate(bodies, max_events=max_events).events,
                         label="simulate+events", repeats=max(1, repeats // 2))
    lr = clacks_loop(1.0, ratio)
    run = simulate(bodies, max_events=max_events)
    v_end = run.velocities([run.t_final])[0]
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
        "energy_residual": {"loop": energy_drift(lr.v_light, lr.v_heavy, ratio),
                            "simulate": energy_drift(v_end[1], v_end[2], ratio)},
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


def _span(t: dict[str, Any]) -> str:
    return f"{fmt_time(t['median'])} [{fmt_time(t['min'])} – {fmt_time(t['max'])}]"


def _profile_table(title: str, profile: list[dict[str, Any]]) -> Table:
    p = Table(title, ["function", "calls", "self time", "share"])
    for row in profile:
        p.add(row["function"], row["calls"], fmt_time(row["self"]), f"{100 * row['share']:.0f}%")
    return p


def _bandwidth_tables(b: dict[str, Any]) -> list[Table]:
    t = Table(f"collide on {b['n']:,} cases against numpy moving the same bytes "
              f"({fmt_bytes(b['bytes'])}: 5 arrays read, 2 written)",
              ["code", "median [min – max]", "over the bound (medians / minima)",
               "peak temporaries"])
    for key, label in _CODES.items():
        peak = b["peak_temporaries"][key]
        t.add(label, _span(b["timings"][key]),
              f"{fmt_ratio(b['ratios'][key])} / {fmt_ratio(b['ratios_min'][key])}",
              f"{fmt_bytes(peak)} ({peak / (8 * b['n']):.1f} arrays)")
    for key, label in (("same_bytes", "bound: 2 adds into fresh arrays + 1 sum (same bytes)"),
                       ("same_bytes_preallocated", "same, into preallocated outputs"),
                       ("copy", "np.copyto of one array"), ("add", "np.add into one array")):
        k = b["kernels"][key]
        t.add(label, _span(k), f"{fmt_ratio(k['median'] / b['bound_seconds'])} / "
                               f"{fmt_ratio(k['min'] / b['bound_min_seconds'])}", "–")
    bw = b["bandwidth_GBps"]
    t.notes.append(f"Bandwidth: {bw['same_bytes']:.1f} GB/s for the bound kernel, "
                   f"{bw['copy']:.1f} GB/s for a copy, {bw['add']:.1f} GB/s for an add "
                   "(counting bytes read and written). The bound allocates its two outputs, "
                   "as collide must (fresh pages cost page faults: compare the preallocated row). "
                   "All rows were timed interleaved (each repeat runs every row once), so a "
                   "change of load on the shared machine hits them alike.")
    return [t, _profile_table("Where collide's time goes (cProfile, self time; numpy work is "
                              "charged to the Python function that calls it)", b["profile"])]


def _clacks_tables(c: dict[str, Any]) -> list[Table]:
    t = Table(f"The clacks problem: heavy/light = {c['ratio']:.0e}, "
              f"{c['expected_events']:,} collisions expected",
              ["code", "collisions", "run, median [min – max]", "per collision",
               "energy residual"])
    for key, label, events, energy in (
        ("loop", "specialised loop (benchmarks.clacks)", c["loop_events"], "loop"),
        ("simulate", "collision_core.simulate", c["simulate_events"], "simulate"),
        ("simulate_with_events", "simulate, then Run.events built", c["simulate_events"],
         "simulate"),
    ):
        t.add(label, f"{events:,}", _span(c[key]), fmt_time(c["per_event"][key]),
              fmt_err(c["energy_residual"][energy]))
    return [t, _profile_table("Where simulate's time goes (cProfile, self time)", c["profile"])]


def add_targets(cfg: BenchConfig, section: Section) -> None:
    """Measure the three targets and add them, their tables and their data to ``section``."""
    b = bandwidth_target(cfg.n_cases, cfg.repeats)
    section.data["bandwidth"] = b
    section.tables += _bandwidth_tables(b)
    if cfg.n_beyond_cache:
        far = bandwidth_target(cfg.n_beyond_cache, max(1, cfg.repeats // 2))
        section.data["bandwidth_beyond_cache"] = far
        section.tables.append(_bandwidth_tables(far)[0])
    section.targets.append(Target(
        f"vectorised collide on {cfg.n_cases:,} cases within {COLLIDE_LIMIT:g}x of the "
        "memory-bandwidth bound",
        fmt_time(b["timings"]["collide"]["median"]), fmt_time(b["bound_seconds"]),
        b["ratios"]["collide"], COLLIDE_LIMIT,
        f"ratio of minima {fmt_ratio(b['ratios_min']['collide'])}; naive numpy: "
        f"{fmt_ratio(b['ratios']['naive'])}; the general array path: "
        f"{fmt_ratio(b['ratios']['general'])}.",
    ))
    sc = scalar_target(cfg.repeats)
    section.data["scalar"] = sc
    per = sc["per_call"]
    section.targets.append(Target(
        f"scalar collide(m1, m2, u1, u2, e) within {SCALAR_LIMIT:g}x of the same closed form "
        "in plain Python, per call",
        fmt_time(per["collide"]), fmt_time(per["closed_form"]), sc["ratio"], SCALAR_LIMIT,
        f"ratio of minima {fmt_ratio(sc['ratio_min'])}; with ints (the full checks, then the "
        f"same law): {fmt_time(per['collide_full_checks'])} per call, "
        f"{fmt_ratio(sc['full_checks_ratio'])}.",
    ))
    c = clacks_target(cfg.clacks_digits, cfg.repeats)
    section.data["clacks"] = c
    section.tables += _clacks_tables(c)
    counts_ok = c["loop_events"] == c["simulate_events"] == c["expected_events"]
    section.targets.append(Target(
        f"simulate on the clacks problem ({c['expected_events']:,} collisions) within "
        f"{SIMULATE_LIMIT:g}x of the specialised loop",
        f"{fmt_time(c['per_event']['simulate'])} per collision",
        f"{fmt_time(c['per_event']['loop'])} per collision",
        c["ratio_to_loop"], SIMULATE_LIMIT,
        ("collision counts agree with floor(pi / atan(sqrt(m/M)))" if counts_ok else
         f"COLLISION COUNTS DIFFER: expected {c['expected_events']}, loop "
         f"{c['loop_events']}, simulate {c['simulate_events']}")
        + f"; ratio of minima {fmt_ratio(c['ratio_to_loop_min'])}; with Run.events built: "
          f"{fmt_time(c['per_event']['simulate_with_events'])} per collision.",
    ))
