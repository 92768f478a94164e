"""Section 1, problem (b): a ball dropped from 1 m, e = 0.77, its first 20 bounces."""

from __future__ import annotations

import math
from collections.abc import Callable
from fractions import Fraction
from functools import partial

import numpy as np

from benchmarks import bounce_methods as B
from benchmarks.config import BenchConfig
from benchmarks.core_problem_a import MethodResult
from benchmarks.harness import measure
from benchmarks.problems import BOUNCE_N, BounceExact, bounce_exact

__all__ = ["INSIDE_FLOOR", "THROUGH_FLOOR", "run_problem_b", "verdict"]

#: A ball that ends the run more than this far below the floor (m) has gone through it (the
#: pymunk ball's radius: its centre is below the floor's surface).
THROUGH_FLOOR = 0.05
#: Below this (m) at the end, it rests inside the floor.
INSIDE_FLOOR = 1e-3
#: Bounce times within this (s) of the exact ones count as exact for the closed forms.
EXACT_TIME = 1e-9


def _core_schedule() -> B.BounceRun:
    from collision_core import bounce_schedule

    s = bounce_schedule(B.H, B.E, B.G, BOUNCE_N)
    heights = np.asarray(s.apex_heights, dtype=float)
    return B.BounceRun(np.asarray(s.impact_times, dtype=float), heights, BOUNCE_N, 0.0, 0.0,
                       float(heights[0]))


def _core_simulate(t_end: float) -> B.BounceRun:
    """`simulate` with a floor and the ball, to midway between impacts 20 and 21; apexes from
    `Run.positions` at ``T_k + v_k / g`` (the top of each flight)."""
    from collision_core import Body, simulate

    run = simulate(
        [Body(math.inf, 0.0, 0.0, name="floor"), Body(1.0, B.H, 0.0, name="ball")],
        restitution=B.E,
        gravity=B.G,
        t_end=t_end,
    )
    events = run.events[:BOUNCE_N]
    times = np.array([ev.time for ev in events])
    rebound = np.array([ev.v_j for ev in events])
    heights = run.positions(times + rebound / B.G)[:, 1] if len(times) else np.array([])
    lowest = float(run.positions(np.linspace(0.0, t_end, 2001))[:, 1].min())
    return B.BounceRun(times, heights, run.n_events, lowest, float(run.positions([t_end])[0, 1]),
                       float(heights.max()) if len(heights) else math.nan)


def _score(run: B.BounceRun, exact: BounceExact, step: float) -> tuple[dict[str, float],
                                                                       dict[str, int]]:
    """Errors of the first 20 impacts and apexes, matched in order, and what went wrong."""
    m = min(len(run.impact_times), exact.n)
    t_err = [abs(Fraction(float(run.impact_times[k])) - exact.impact_times[k]) for k in range(m)]
    h_err = [abs(Fraction(float(run.apex_heights[k])) - exact.apex_heights[k]) for k in range(m)]
    rel = [float(err / exact.apex_heights[k]) for k, err in enumerate(h_err)]
    in_step = 0
    for err in t_err:
        if float(err) > max(step, EXACT_TIME):
            break
        in_step += 1
    errors = {
        "time_max": float(max(t_err)) if t_err else math.inf,
        "apex_abs_max": float(max(h_err)) if h_err else math.inf,
        "apex_rel_max": max(rel) if rel else math.inf,
        "apex_rel_first10": max(rel[:10]) if rel else math.inf,
        "lowest": run.lowest,
        "final_height": run.final_height,
        "highest_after_first": run.highest_after_first,
    }
    if m < exact.n:
        errors["apex_rel_max"] = errors["time_max"] = math.inf
    counts = {"impacts_seen": run.impacts_seen, "bounces_in_step": in_step,
              "matched": m, "missed": max(0, exact.n - run.impacts_seen)}
    return errors, counts


def verdict(errors: dict[str, float], counts: dict[str, int]) -> str:
    """What went wrong, in words: unstable, through the floor, missed bounces."""
    words = []
    if errors.get("highest_after_first", 0.0) > float(B.H) * (1 + 1e-9):
        words.append("gains energy (unstable)")
    final = errors.get("final_height", 0.0)
    if final < -THROUGH_FLOOR:
        words.append(f"ball through the floor (ends {-final:.3g} m below it)")
    elif final < -INSIDE_FLOOR:
        words.append(f"rests {-100 * final:.2g} cm inside the floor")
    if counts.get("missed", 0):
        words.append(f"misses bounces ({counts['impacts_seen']} of {BOUNCE_N} seen)")
    return "; ".join(words) or "ok"


def run_problem_b(cfg: BenchConfig) -> list[MethodResult]:
    exact = bounce_exact(BOUNCE_N)
    t_mid = float((exact.impact_times[-1] + exact.next_impact()) / 2)
    results: list[MethodResult] = []

    def add(method: str, family: str, fn: Callable[[], B.BounceRun], step: float,
            note: str = "") -> None:
        try:
            got = measure(fn, label=method, repeats=cfg.repeats)
        except ImportError as exc:
            results.append(MethodResult(method, family, None, note=f"not available: {exc}"))
            return
        errors, counts = _score(got.value, exact, step)
        results.append(MethodResult(method, family, got.timing, errors, counts,
                                    note or verdict(errors, counts)))

    add("closed form, Python loop", "closed form", B.bounce_loop, 0.0)
    add("closed form, numpy", "closed form", B.bounce_numpy, 0.0)
    add("collision_core.bounce_schedule", "core", _core_schedule, 0.0)
    add("exact Fraction (sqrt to 40 digits)", "exact", B.bounce_fraction, 0.0)
    add("sympy substitution", "exact", B.bounce_sympy, 0.0)
    add("collision_core.simulate (gravity, floor)", "core", lambda: _core_simulate(t_mid), 0.0)
    for dt in cfg.spring_dts_bounce:
        add(f"stiff spring floor, dt = {dt:g} s", "spring", partial(B.spring_bounce, dt), dt)
    for rate in cfg.frame_rates:
        add(f"per-frame Euler, {rate:g} steps/s", "per-frame",
            partial(B.euler_bounce, rate), 1.0 / rate)
    for floor in B.FLOOR_KINDS:
        for rate in cfg.frame_rates:
            add(f"pymunk, {floor} floor, {rate:g} steps/s", "pymunk",
                partial(B.pymunk_bounce, rate, floor), 1.0 / rate)
    return results
