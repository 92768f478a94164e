"""Section 3: numerical stress at larger sizes than CI, worst errors found and run times.

Errors are in units of the float64 unit roundoff ``u = 2**-53`` times a stated scale, computed
exactly (Fraction) or against 60-digit mpmath references, never in float arithmetic that could
hide them. The stress suite (tests/stress) runs too, with more hypothesis examples than CI.
"""

from __future__ import annotations

import json
import math
import os
import subprocess
import sys
import tempfile
import time
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

from benchmarks.clacks import clacks_bodies, clacks_count, energy_drift
from benchmarks.config import BenchConfig
from benchmarks.render_runs import ROOT
from benchmarks.report import Section, Table, fmt_err, fmt_time

__all__ = [
    "CI_STRESS_EXAMPLES",
    "E_GRID",
    "RATIO_EXPONENTS",
    "bounce_underflow",
    "many_body_drift",
    "residual_grid",
    "run_stress_section",
    "run_stress_suite",
    "zeno_ends",
]

#: Hypothesis examples per stress test in CI (tests/stress/conftest.py's default).
CI_STRESS_EXAMPLES = 200

U = Fraction(1, 2**53)
#: Mass ratios m2/m1 = 10**k for these k, and the restitutions of the grid.
RATIO_EXPONENTS = tuple(range(-15, 16, 3))
E_GRID = (0.0, 0.5, 0.77, 1.0)


def _cell_cases(k: int, e: float, n: int, rng: np.random.Generator) -> tuple[np.ndarray, ...]:
    m1 = 10.0 ** rng.uniform(-3.0, 3.0, n)
    m2 = m1 * 10.0**k * rng.uniform(1.0, 2.0, n)
    u1 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-3.0, 3.0, n)
    u2 = rng.choice([-1.0, 1.0], n) * 10.0 ** rng.uniform(-3.0, 3.0, n)
    return m1, m2, u1, u2, np.full(n, e)


def residual_grid(cases_per_cell: int, *, seed: int = 7) -> dict[str, Any]:
    """Momentum, energy, restitution and velocity residuals of `collide` (array path) on a grid
    of mass ratios 1e-15..1e15 and e, each checked exactly.

    Scales: momentum against sum |m u|; energy against K before (at e = 1 the change itself,
    at e < 1 the difference from the exact K after); v2 - v1 + e (u2 - u1) and the velocities
    against max(|u1|, |u2|).
    """
    from collision_core import collide

    rng = np.random.default_rng(seed)
    cells = []
    start = time.perf_counter()
    for k in RATIO_EXPONENTS:
        for e in E_GRID:
            m1, m2, u1, u2, ee = _cell_cases(k, e, cases_per_cell, rng)
            t0 = time.perf_counter()
            v1, v2 = collide(m1, m2, u1, u2, ee)
            seconds = time.perf_counter() - t0
            worst = {"momentum": 0.0, "energy": 0.0, "restitution": 0.0, "velocity": 0.0}
            energy_rise = False
            fe = Fraction(e)
            for a, b, c, d, x, y in zip(m1.tolist(), m2.tolist(), u1.tolist(), u2.tolist(),
                                        np.asarray(v1).tolist(), np.asarray(v2).tolist(),
                                        strict=True):
                fa, fb, fc, fd, fx, fy = map(Fraction, (a, b, c, d, x, y))
                p_scale = abs(fa * fc) + abs(fb * fd)
                worst["momentum"] = max(worst["momentum"], float(
                    abs(fa * fx + fb * fy - fa * fc - fb * fd) / (U * p_scale)))
                vcm = (fa * fc + fb * fd) / (fa + fb)
                ex1, ex2 = (1 + fe) * vcm - fe * fc, (1 + fe) * vcm - fe * fd
                k_before = (fa * fc * fc + fb * fd * fd) / 2
                k_after = (fa * fx * fx + fb * fy * fy) / 2
                k_exact = (fa * ex1 * ex1 + fb * ex2 * ex2) / 2
                energy_rise |= k_after > k_before * (1 + 64 * U)
                worst["energy"] = max(worst["energy"],
                                      float(abs(k_after - k_exact) / (U * k_before)))
                v_scale = max(abs(fc), abs(fd))
                worst["restitution"] = max(worst["restitution"], float(
                    abs(fy - fx + fe * (fd - fc)) / (U * v_scale)))
                worst["velocity"] = max(worst["velocity"], float(
                    max(abs(fx - ex1), abs(fy - ex2)) / (U * v_scale)))
            cells.append({"ratio_exponent": k, "e": e, "worst_ulps": worst, "seconds": seconds,
                          "energy_rises": energy_rise})
    return {"cells": cells, "cases_per_cell": cases_per_cell,
            "seconds": time.perf_counter() - start}


def bounce_underflow(n: int, es: tuple[float, ...] = (0.5, 0.77, 0.99, 0.999),
                     *, samples: int = 400) -> list[dict[str, Any]]:
    """`bounce_schedule` for ``n`` bounces from h = 1 m (g = 9.8) at each e: worst relative
    error of apex heights and impact times against 60-digit references at ``samples``
    log-spaced bounce numbers while the height is a normal float; where it underflows; NaNs."""
    import mpmath

    from collision_core import bounce_schedule

    mpmath.mp.dps = 60
    tiny = float(np.finfo(np.float64).tiny)
    out = []
    for e in es:
        t0 = time.perf_counter()
        s = bounce_schedule(1.0, e, 9.8, n)
        seconds = time.perf_counter() - t0
        heights = np.asarray(s.apex_heights)
        times = np.asarray(s.impact_times)
        normal = np.flatnonzero(heights >= tiny)
        last_normal = int(normal[-1]) + 1 if len(normal) else 0
        idx = np.unique(np.geomspace(1, max(last_normal, 1), samples).astype(int))
        me = mpmath.mpf(e)
        mt0 = mpmath.sqrt(mpmath.mpf(2) / mpmath.mpf(9.8))
        worst_h = worst_t = 0.0
        for k in idx.tolist():
            ref_h = me ** (2 * k)
            ref_t = mt0 * (1 + 2 * me * (1 - me ** (k - 1)) / (1 - me))
            worst_h = max(worst_h, float(abs(mpmath.mpf(float(heights[k - 1])) - ref_h) / ref_h))
            worst_t = max(worst_t, float(abs(mpmath.mpf(float(times[k - 1])) - ref_t) / ref_t))
        first_zero = np.flatnonzero(heights == 0.0)
        out.append({
            "e": e, "n": n, "seconds": seconds,
            "apex_rel_worst": worst_h, "time_rel_worst": worst_t,
            "last_normal_bounce": last_normal,
            "first_zero_bounce": int(first_zero[0]) + 1 if len(first_zero) else None,
            "nan_count": int(np.isnan(heights).sum() + np.isnan(times).sum()),
            # Only once the heights have underflowed is the last impact the time to rest.
            "time_to_rest_rel_error": (abs(float(times[-1]) - float(mt0 * (1 + me) / (1 - me)))
                                       / float(mt0 * (1 + me) / (1 - me))
                                       if len(first_zero) else None),
        })
    return out


def many_body_drift(bodies: int, events: int, *, seed: int = 11) -> dict[str, Any]:
    """``bodies`` point bodies between two walls at e = 1, run for about ``events`` collisions:
    relative kinetic-energy drift |K - K0| / K0 after 1e2, 1e3, ... collisions, time per event.
    """
    from collision_core import Body, simulate

    rng = np.random.default_rng(seed)
    masses = 10.0 ** rng.uniform(-1.0, 1.0, bodies)
    xs = np.sort(rng.uniform(0.0, 1.0, bodies))
    vs = rng.uniform(-1.0, 1.0, bodies)
    chain = [Body(math.inf, -0.01, 0.0, name="left wall")]
    chain += [Body(float(m), float(x), float(v)) for m, x, v in zip(masses, xs, vs, strict=True)]
    chain.append(Body(math.inf, 1.01, 0.0, name="right wall"))
    k0 = 0.5 * float(np.sum(masses * vs**2))
    probe = simulate(chain, t_end=0.05, max_events=events * 10 + 1000)
    rate = max(probe.n_events, 1) / 0.05
    t_end = events / rate
    t_start = time.perf_counter()
    run = simulate(chain, t_end=t_end, max_events=events * 3 + 1000)
    seconds = time.perf_counter() - t_start
    marks = [10**p for p in range(2, 10) if 10**p <= run.n_events] + [run.n_events]
    event_t = np.asarray(run.event_times)
    drift = []
    for mark in marks:
        if mark == 0:
            continue
        t_mark = float(event_t[mark - 1])
        v = run.velocities([t_mark])[0][1:-1]
        k = 0.5 * float(np.sum(masses * v**2))
        drift.append({"events": mark, "energy_drift": abs(k - k0) / k0})
    return {"bodies": bodies, "events": run.n_events, "t_end": t_end, "seconds": seconds,
            "per_event": seconds / max(run.n_events, 1), "drift": drift}


def zeno_ends(es: tuple[float, ...] = (0.3, 0.5, 0.77, 0.9, 0.99)) -> list[dict[str, Any]]:
    """A ball dropped from 1 m (g = 9.8) on a floor with t_end = None: `simulate` must end, at
    the closed-form time t0 (1 + e)/(1 - e)."""
    from collision_core import Body, simulate

    out = []
    for e in es:
        start = time.perf_counter()
        run = simulate([Body(math.inf, 0.0, 0.0), Body(1.0, 1.0, 0.0)], restitution=e,
                       gravity=9.8, max_events=10_000_000)
        seconds = time.perf_counter() - start
        exact = math.sqrt(2.0 / 9.8) * (1 + e) / (1 - e)
        out.append({"e": e, "events": run.n_events, "t_final": run.t_final,
                    "rel_error": abs(run.t_final - exact) / exact, "seconds": seconds})
    return out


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
        f"collide, worst residuals against mass ratio (worst over e in {E_GRID}; "
        f"{grid['cases_per_cell']} cases per cell, each checked exactly)",
        ["m2/m1", *[label for _, label in metrics], "energy ever rose", "collide time (cell)"])
    for k in RATIO_EXPONENTS:
        cells = [c for c in grid["cells"] if c["ratio_exponent"] == k]
        by_ratio.add(f"1e{k:+d}", *[f"{max(c['worst_ulps'][m] for c in cells):.3g}"
                                    for m, _ in metrics],
                     "yes" if any(c["energy_rises"] for c in cells) else "no",
                     fmt_time(sum(c["seconds"] for c in cells)))
    by_e = Table("collide, worst residuals against e (worst over all mass ratios)",
                 ["e", *[label for _, label in metrics]])
    for e in E_GRID:
        cells = [c for c in grid["cells"] if c["e"] == e]
        by_e.add(f"{e:g}", *[f"{max(c['worst_ulps'][m] for c in cells):.3g}" for m, _ in metrics])
    by_ratio.notes.append(
        "u = 2^-53, the unit roundoff. Energy: at e = 1 the change of kinetic energy, at e < 1 "
        "the difference from the exact kinetic energy after. 'Energy ever rose': K after "
        "exceeded K before by more than 64 u K in some case. Masses m1 from 1e-3 to 1e3 kg, "
        "speeds of either sign from 1e-3 to 1e3 m/s (log-uniform).")
    return [by_ratio, by_e]


def run_stress_section(cfg: BenchConfig, figures: Path) -> Section:
    section = Section("stress", "3. Numerical stress")
    grid = residual_grid(cfg.stress_cases_per_cell)
    section.tables += _grid_tables(grid)
    bounce = bounce_underflow(cfg.stress_bounce_n)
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
        d = many_body_drift(cfg.stress_bodies, events)
        drifts.append(d)
        drift_table.add(f"{events:,}", f"{d['events']:,}", fmt_time(d["seconds"]),
                        fmt_time(d["per_event"]),
                        ", ".join(f"{x['events']:,}: {fmt_err(x['energy_drift'])}"
                                  for x in d["drift"]))
    section.tables.append(drift_table)
    zeno = zeno_ends()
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
    return section


def _clacks_stress(digits: int) -> tuple[Table, dict[str, Any]]:
    from collision_core import simulate

    ratio = 100.0**digits
    expected = clacks_count(ratio)
    start = time.perf_counter()
    run = simulate(clacks_bodies(ratio), max_events=expected + 10)
    seconds = time.perf_counter() - start
    v = run.velocities([run.t_final])[0]
    drift = energy_drift(v[1], v[2], ratio)
    t = Table(f"simulate on the clacks problem at heavy/light = {ratio:.0e}",
              ["collisions expected", "collisions", "run time", "per collision",
               "relative energy drift"])
    t.add(f"{expected:,}", f"{run.n_events:,}", fmt_time(seconds),
          fmt_time(seconds / max(run.n_events, 1)), fmt_err(drift))
    return t, {"ratio": ratio, "expected": expected, "events": run.n_events,
               "seconds": seconds, "drift": drift}
