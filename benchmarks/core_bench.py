"""Section 1: run time against error for every method, and the two core targets."""

from __future__ import annotations

import math
import time
from pathlib import Path
from typing import Any

from benchmarks.config import BenchConfig
from benchmarks.core_problem_a import MethodResult, run_problem_a
from benchmarks.core_problem_b import run_problem_b
from benchmarks.plots import Point, pareto_plot
from benchmarks.report_model import (
    Section,
    Table,
    Target,
    fmt_bytes,
    fmt_err,
    fmt_ratio,
    fmt_time,
)

__all__ = ["COLLIDE_LIMIT", "SCALAR_LIMIT", "SIMULATE_LIMIT", "run_core_section"]

COLLIDE_LIMIT = 2.0
SIMULATE_LIMIT = 3.0
SCALAR_LIMIT = 2.0


def _timing_cell(r: MethodResult) -> str:
    if r.timing is None:
        return "not measured"
    t = r.timing
    return (f"{fmt_time(t.per_case)} [{fmt_time(t.minimum / t.cases)} – "
            f"{fmt_time(t.maximum / t.cases)}]")


def _table_a(results: list[MethodResult]) -> Table:
    table = Table(
        "Problem (a): two-body collisions, time per case and error against exact Fractions",
        ["method", "cases timed", "time per case, median [min – max]", "max velocity error",
         "median velocity error", "max collision-time error (s)", "missed collisions", "note"],
    )
    for r in results:
        missed = r.counts.get("missed")
        table.add(
            r.method,
            r.timing.cases if r.timing else "–",
            _timing_cell(r),
            fmt_err(r.errors.get("velocity_max", math.nan)),
            fmt_err(r.errors.get("velocity_median", math.nan)),
            fmt_err(r.errors["time_max"]) if "time_max" in r.errors else "exact (no stepping)",
            f"{missed} of {r.counts['run']}" if missed is not None else "0",
            r.note,
        )
    table.notes.append(
        "Velocity error: max(|v1 - v1*|, |v2 - v2*|) / (|u1| + |u2|) against the exact rational "
        "answer for the float inputs, on the first cases of the timed set (exact Fraction, "
        "rounded once to float64, is at most half a unit in the last place). Missed collisions "
        "are excluded from the velocity errors and counted on their own."
    )
    return table


def _table_b(results: list[MethodResult]) -> Table:
    table = Table(
        "Problem (b): ball dropped from 1 m, e = 0.77, g = 9.8 m/s², first 20 bounces",
        ["method", "time per run, median [min – max]", "impacts seen", "bounces in their step",
         "max apex error (relative, 20 / first 10)", "max apex error (m)",
         "max impact-time error (s)", "lowest point (m)", "height at end (m)", "verdict"],
    )
    for r in results:
        e = r.errors
        table.add(
            r.method,
            _timing_cell(r),
            r.counts.get("impacts_seen", "–"),
            r.counts.get("bounces_in_step", "–"),
            f"{fmt_err(e.get('apex_rel_max', math.nan))} / "
            f"{fmt_err(e.get('apex_rel_first10', math.nan))}",
            fmt_err(e.get("apex_abs_max", math.nan)),
            fmt_err(e.get("time_max", math.nan)),
            f"{e.get('lowest', math.nan):.3g}",
            f"{e.get('final_height', math.nan):.3g}",
            r.note,
        )
    table.notes.append(
        "Impacts and apexes are matched in order with the exact ones (T_1 = sqrt(2h/g), "
        "T_(k+1) = T_k + 2 e^k T_1, apex e^(2k) h, computed exactly); 'inf' means fewer than "
        "20 impacts were seen. 'Bounces in their step': how many of the first bounces are "
        "seen within one step of the exact impact. The stepping methods run to 4.5 s, past the "
        "exact time to rest (3.48 s), to show where the ball ends; the exact ball rests at 0."
    )
    return table


def _failures(results_a: list[MethodResult], results_b: list[MethodResult]) -> list[str]:
    notes = []
    missed_a = [f"{r.method} ({r.counts['missed']} of {r.counts['run']})"
                for r in results_a if r.counts.get("missed")]
    if missed_a:
        notes.append("Problem (a), collisions never seen or never finished: "
                     + "; ".join(missed_a) + ".")
    through = [f"{r.method}: {r.note}" for r in results_b if r.note and r.note != "ok"
               and r.timing is not None]
    if through:
        notes.append("Problem (b), what went wrong: " + "; ".join(through) + ".")
    return notes


def _bandwidth_tables(b: dict[str, Any]) -> list[Table]:
    t = Table(f"collide on {b['n']:,} cases against numpy moving the same bytes "
              f"({fmt_bytes(b['bytes'])}: 5 arrays read, 2 written)",
              ["code", "median [min – max]", "over the bound (medians / minima)",
               "peak temporaries"])
    names = {"collide": "collision_core.collide", "naive": "naive numpy (eqs. 7-8)",
             "general": "collide's general array path (checks, then the law on numpy arrays)",
             "proposal": "impulse form, blocked (alternative, not adopted)"}
    for key, label in names.items():
        tm = b["timings"][key]
        peak = b["peak_temporaries"][key]
        t.add(label, f"{fmt_time(tm['median'])} [{fmt_time(tm['min'])} – {fmt_time(tm['max'])}]",
              f"{fmt_ratio(b['ratios'][key])} / {fmt_ratio(b['ratios_min'][key])}",
              f"{fmt_bytes(peak)} ({peak / (8 * b['n']):.1f} arrays)")
    for key, label in (("same_bytes", "bound: 2 adds into fresh arrays + 1 sum (same bytes)"),
                       ("same_bytes_preallocated", "same, into preallocated outputs"),
                       ("copy", "np.copyto of one array"), ("add", "np.add into one array")):
        k = b["kernels"][key]
        t.add(label, f"{fmt_time(k['median'])} [{fmt_time(k['min'])} – {fmt_time(k['max'])}]",
              f"{fmt_ratio(k['median'] / b['bound_seconds'])} / "
              f"{fmt_ratio(k['min'] / b['bound_min_seconds'])}", "–")
    bw = b["bandwidth_GBps"]
    t.notes.append(f"Bandwidth: {bw['same_bytes']:.1f} GB/s for the bound kernel, "
                   f"{bw['copy']:.1f} GB/s for a copy, {bw['add']:.1f} GB/s for an add "
                   "(counting bytes read and written). The bound allocates its two outputs, "
                   "as collide must (fresh pages cost page faults: compare the preallocated row). "
                   "All rows were timed interleaved (each repeat runs every row once), so a "
                   "change of load on the shared machine hits them alike.")
    p = Table("Where collide's time goes (cProfile, self time; numpy work is charged to the "
              "Python function that calls it)", ["function", "calls", "self time", "share"])
    for row in b["profile"]:
        p.add(row["function"], row["calls"], fmt_time(row["self"]), f"{100 * row['share']:.0f}%")
    return [t, p]


def _clacks_tables(c: dict[str, Any]) -> list[Table]:
    t = Table(f"The clacks problem: heavy/light = {c['ratio']:.0e}, "
              f"{c['expected_events']:,} collisions expected",
              ["code", "collisions", "run, median [min – max]", "per collision",
               "energy residual"])
    for key, label, events in (
        ("loop", "specialised loop (benchmarks.clacks)", c["loop_events"]),
        ("simulate", "collision_core.simulate", c["simulate_events"]),
        ("simulate_with_events", "simulate, then Run.events built", c["simulate_events"]),
    ):
        tm = c[key]
        t.add(label, f"{events:,}",
              f"{fmt_time(tm['median'])} [{fmt_time(tm['min'])} – {fmt_time(tm['max'])}]",
              fmt_time(c["per_event"][key]),
              fmt_err(c["energy_residual"].get("simulate" if "simulate" in key else "loop",
                                               math.nan)))
    p = Table("Where simulate's time goes (cProfile, self time)",
              ["function", "calls", "self time", "share"])
    for row in c["profile"]:
        p.add(row["function"], row["calls"], fmt_time(row["self"]), f"{100 * row['share']:.0f}%")
    return [t, p]


def run_core_section(cfg: BenchConfig, figures: Path) -> Section:
    start = time.perf_counter()
    section = Section("core", "1. Core methods: run time against error")
    try:
        import collision_core  # noqa: F401
    except ImportError as exc:  # pragma: no cover - the core is part of the project
        section.not_measured = f"collision_core cannot be imported ({exc})"
        return section
    results_a = run_problem_a(cfg)
    results_b = run_problem_b(cfg)
    section.tables += [_table_a(results_a), _table_b(results_b)]
    section.notes += _failures(results_a, results_b)
    section.data["problem_a"] = [r.as_dict() for r in results_a]
    section.data["problem_b"] = [r.as_dict() for r in results_b]
    pa = [Point(r.method + (f" (misses {100 * r.counts['missed'] / r.counts['run']:.0f}%)"
                            if r.counts.get("missed") else ""),
                r.family, r.timing.per_case, r.errors.get("velocity_max", math.inf))
          for r in results_a if r.timing]
    def short(r: MethodResult) -> str:
        return r.method + ("" if r.note in ("", "ok") else " (" + r.note.split(";")[0].split(
            " (")[0] + ")")

    pb = [Point(short(r), r.family, r.timing.per_case, r.errors.get("apex_rel_max", math.inf))
          for r in results_b if r.timing]
    pt = [Point(short(r), r.family, r.timing.per_case, r.errors.get("time_max", math.inf))
          for r in results_b if r.timing]
    try:
        section.figures += [
            ("Problem (a): time per case against max velocity error",
             str(pareto_plot(pa, figures / "pareto_two_body.png",
                             title=f"Two-body collisions ({cfg.n_cases:,} random cases)",
                             error_label="max velocity error / (|u1| + |u2|)"))),
            ("Problem (b): time per run against max relative apex-height error",
             str(pareto_plot(pb, figures / "pareto_bounce_apex.png",
                             title="Ball dropped from 1 m, e = 0.77: 20 apex heights",
                             error_label="max relative apex error"))),
            ("Problem (b): time per run against max impact-time error",
             str(pareto_plot(pt, figures / "pareto_bounce_time.png",
                             title="Ball dropped from 1 m, e = 0.77: 20 impact times",
                             error_label="max impact-time error (s)"))),
        ]
    except ImportError as exc:
        section.notes.append(f"Plots not drawn in this run: matplotlib missing ({exc}).")
    _targets(cfg, section)
    section.seconds = time.perf_counter() - start
    return section


def _targets(cfg: BenchConfig, section: Section) -> None:
    from benchmarks.core_targets import bandwidth_target, clacks_target, scalar_target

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
        f"{fmt_ratio(b['ratios']['general'])}; the blocked impulse form (not adopted): "
        f"{fmt_ratio(b['ratios']['proposal'])} (minima {fmt_ratio(b['ratios_min']['proposal'])}).",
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
