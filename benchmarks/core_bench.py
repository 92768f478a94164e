"""Section 1: run time against error for every method on both problems, the plots, and the
core's targets (:mod:`benchmarks.core_targets`)."""

from __future__ import annotations

import math
from pathlib import Path

from benchmarks.config import BenchConfig
from benchmarks.core_targets import add_targets
from benchmarks.plots import Point, pareto_plot
from benchmarks.problem_a import MethodResult, run_problem_a
from benchmarks.problem_b import run_problem_b
from benchmarks.report import Section, Table, fmt_err, fmt_time

__all__ = ["run_core_section"]


def _timing_cell(r: MethodResult) -> str:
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
            r.timing.cases,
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
    through = [f"{r.method}: {r.note}" for r in results_b if r.note and r.note != "ok"]
    if through:
        notes.append("Problem (b), what went wrong: " + "; ".join(through) + ".")
    return notes


def _short(r: MethodResult) -> str:
    """The method and the first words of what went wrong, as a plot's legend names it."""
    return r.method + ("" if r.note in ("", "ok") else
                       " (" + r.note.split(";")[0].split(" (")[0] + ")")


def run_core_section(cfg: BenchConfig, figures: Path) -> Section:
    section = Section("core", "1. Core methods: run time against error")
    results_a = run_problem_a(cfg)
    results_b = run_problem_b(cfg)
    section.tables += [_table_a(results_a), _table_b(results_b)]
    section.notes += _failures(results_a, results_b)
    section.data["problem_a"] = [r.as_dict() for r in results_a]
    section.data["problem_b"] = [r.as_dict() for r in results_b]
    pa = [Point(r.method + (f" (misses {100 * r.counts['missed'] / r.counts['run']:.0f}%)"
                            if r.counts.get("missed") else ""),
                r.family, r.timing.per_case, r.errors.get("velocity_max", math.inf))
          for r in results_a]
    pb = [Point(_short(r), r.family, r.timing.per_case, r.errors.get("apex_rel_max", math.inf))
          for r in results_b]
    pt = [Point(_short(r), r.family, r.timing.per_case, r.errors.get("time_max", math.inf))
          for r in results_b]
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
    add_targets(cfg, section)
    return section
