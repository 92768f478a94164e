"""Section 3: numerical stress at larger sizes than CI, worst errors found and run times."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

from benchmarks import stress_checks as S
from benchmarks.clacks import clacks_count
from benchmarks.config import BenchConfig
from benchmarks.render_runs import ROOT
from benchmarks.report_model import Section, Table, fmt_err, fmt_time

__all__ = ["CI_STRESS_EXAMPLES", "run_stress_section", "run_stress_suite"]

#: Hypothesis examples per stress test in CI (tests/stress/conftest.py's default).
CI_STRESS_EXAMPLES = 200


def run_stress_suite(examples: int) -> dict[str, Any]:
    """``pytest tests/stress`` with ``examples`` hypothesis examples per test; its worst errors."""
    with tempfile.TemporaryDirectory(prefix="stress-") as folder:
        report = Path(folder) / "worst.json"
        env = dict(os.environ, COLLISION_STRESS_EXAMPLES=str(examples),
                   COLLISION_STRESS_REPORT=str(report))
        start = time.perf_counter()
        proc = subprocess.run([sys.executable, "-m", "pytest", "-q", "tests/stress"], cwd=ROOT,
                              env=env, capture_output=True, text=True, check=False)
        seconds = time.perf_counter() - start
        worst = json.loads(report.read_text()) if report.is_file() else {}
    summary = proc.stdout.strip().splitlines()[-1] if proc.stdout.strip() else proc.stderr[-300:]
    return {"examples": examples, "seconds": seconds, "returncode": proc.returncode,
            "summary": summary, "worst": worst}


def _grid_tables(grid: dict[str, Any]) -> list[Table]:
    metrics = (("momentum", "momentum (u·Σ|m u|)"), ("energy", "kinetic energy (u·K before)"),
               ("restitution", "v2 − v1 + e (u2 − u1) (u·max|u|)"),
               ("velocity", "velocities vs exact (u·max|u|)"))
    by_ratio = Table(
        f"collide, worst residuals against mass ratio (worst over e in {S.E_GRID}; "
        f"{grid['cases_per_cell']} cases per cell, each checked exactly)",
        ["m2/m1", *[label for _, label in metrics], "energy ever rose", "collide time (cell)"])
    for k in S.RATIO_EXPONENTS:
        cells = [c for c in grid["cells"] if c["ratio_exponent"] == k]
        by_ratio.add(f"1e{k:+d}", *[f"{max(c['worst_ulps'][m] for c in cells):.3g}"
                                    for m, _ in metrics],
                     "yes" if any(c["energy_rises"] for c in cells) else "no",
                     fmt_time(sum(c["seconds"] for c in cells)))
    by_e = Table("collide, worst residuals against e (worst over all mass ratios)",
                 ["e", *[label for _, label in metrics]])
    for e in S.E_GRID:
        cells = [c for c in grid["cells"] if c["e"] == e]
        by_e.add(f"{e:g}", *[f"{max(c['worst_ulps'][m] for c in cells):.3g}" for m, _ in metrics])
    by_ratio.notes.append(
        "u = 2^-53, the unit roundoff. Energy: at e = 1 the change of kinetic energy, at e < 1 "
        "the difference from the exact kinetic energy after. 'Energy ever rose': K after "
        "exceeded K before by more than 64 u K in some case. Masses m1 from 1e-3 to 1e3 kg, "
        "speeds of either sign from 1e-3 to 1e3 m/s (log-uniform).")
    return [by_ratio, by_e]


def run_stress_section(cfg: BenchConfig, figures: Path) -> Section:
    start = time.perf_counter()
    section = Section("stress", "3. Numerical stress")
    grid = S.residual_grid(cfg.stress_cases_per_cell)
    section.tables += _grid_tables(grid)
    bounce = S.bounce_underflow(cfg.stress_bounce_n)
    t = Table(f"bounce_schedule to underflow: {cfg.stress_bounce_n:,} bounces from h = 1 m "
              "(g = 9.8), against 60-digit references",
              ["e", "run time", "worst apex error (relative)", "worst impact-time error "
               "(relative)", "last normal-float apex", "first apex = 0", "NaNs",
               "last impact vs time to rest (relative)"])
    for b in bounce:
        t.add(f"{b['e']:g}", fmt_time(b["seconds"]), fmt_err(b["apex_rel_worst"]),
              fmt_err(b["time_rel_worst"]), f"{b['last_normal_bounce']:,}",
              f"{b['first_zero_bounce']:,}" if b["first_zero_bounce"] else "none",
              b["nan_count"], fmt_err(b["time_to_rest_rel_error"])
              if b["time_to_rest_rel_error"] is not None else "n/a (not at rest yet)")
    t.notes.append("Errors are sampled at 400 bounce numbers spread log-evenly up to the last "
                   "apex that is a normal float; NaNs are counted over every bounce.")
    section.tables.append(t)
    drift_table = Table(f"simulate, {cfg.stress_bodies} bodies between two walls at e = 1: "
                        "kinetic-energy drift against collisions",
                        ["collisions asked", "collisions run", "run time", "per collision",
                         "relative energy drift after 1e2, 1e3, ... collisions"])
    drifts = []
    for events in cfg.stress_events:
        d = S.many_body_drift(cfg.stress_bodies, events)
        drifts.append(d)
        drift_table.add(f"{events:,}", f"{d['events']:,}", fmt_time(d["seconds"]),
                        fmt_time(d["per_event"]),
                        ", ".join(f"{x['events']:,}: {fmt_err(x['energy_drift'])}"
                                  for x in d["drift"]))
    section.tables.append(drift_table)
    zeno = S.zeno_ends()
    z = Table("simulate with t_end = None: a ball dropped from 1 m ends at t0 (1 + e)/(1 - e)",
              ["e", "collisions", "t_final (s)", "relative error", "run time"])
    for r in zeno:
        z.add(f"{r['e']:g}", r["events"], f"{r['t_final']:.12g}", fmt_err(r["rel_error"]),
              fmt_time(r["seconds"]))
    section.tables.append(z)
    clacks = _clacks_stress(cfg.clacks_stress_digits)
    section.tables.append(clacks[0])
    section.data = {"grid": grid, "bounce": bounce, "many_body": drifts, "zeno": zeno,
                    "clacks": clacks[1]}
    if cfg.stress_examples:
        suite = run_stress_suite(cfg.stress_examples)
        section.data["suite"] = suite
        s = Table(f"The stress suite (tests/stress) with {cfg.stress_examples:,} hypothesis "
                  f"examples per test (CI: {CI_STRESS_EXAMPLES}): worst errors found",
                  ["quantity", "worst", "bound", "unit", "inputs of the worst case"])
        for name, rec in sorted(suite["worst"].items()):
            s.add(name, f"{rec['error']:.4g}", f"{rec['bound']:.4g}", rec["unit"],
                  f"`{rec['inputs']}`")
        s.notes.append(f"Run time {fmt_time(suite['seconds'])}; pytest: {suite['summary']} "
                       f"(exit code {suite['returncode']}).")
        section.tables.append(s)
    else:
        section.notes.append("The stress suite at larger sizes: not measured in this run: the "
                             f"{cfg.name} preset skips it.")
    section.seconds = time.perf_counter() - start
    return section


def _clacks_stress(digits: int) -> tuple[Table, dict[str, Any]]:
    import math

    from collision_core import Body, simulate

    ratio = 100.0**digits
    expected = clacks_count(ratio)
    start = time.perf_counter()
    run = simulate([Body(math.inf, 0.0, 0.0), Body(1.0, 1.0, 0.0), Body(ratio, 2.0, -1.0)],
                   max_events=expected + 10)
    seconds = time.perf_counter() - start
    v = run.velocities([run.t_final])[0]
    drift = abs(0.5 * v[1] ** 2 + 0.5 * ratio * v[2] ** 2 - 0.5 * ratio) / (0.5 * ratio)
    t = Table(f"simulate on the clacks problem at heavy/light = {ratio:.0e}",
              ["collisions expected", "collisions", "run time", "per collision",
               "relative energy drift"])
    t.add(f"{expected:,}", f"{run.n_events:,}", fmt_time(seconds),
          fmt_time(seconds / max(run.n_events, 1)), fmt_err(drift))
    return t, {"ratio": ratio, "expected": expected, "events": run.n_events,
               "seconds": seconds, "drift": drift}
