"""Section 1, problem (a): 10^6 random two-body collisions, every method against the exact one."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from functools import partial
from typing import Any

import numpy as np

from benchmarks import methods as M
from benchmarks.config import BenchConfig
from benchmarks.harness import Measured, Timing, measure
from benchmarks.problems import (
    FloatArray,
    TwoBodyCases,
    exact_velocities,
    two_body_cases,
    velocity_errors,
)

__all__ = ["MethodResult", "run_problem_a"]


@dataclass
class MethodResult:
    """One method on one problem: its time per case and its errors against the exact answer."""

    method: str
    family: str
    timing: Timing | None
    errors: dict[str, float] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    note: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "family": self.family,
            "timing": self.timing.as_dict() if self.timing else None,
            "errors": self.errors,
            "counts": self.counts,
            "note": self.note,
        }


def _core_collide_scalar(cases: TwoBodyCases) -> tuple[FloatArray, FloatArray]:
    from collision_core import collide

    pairs = [
        collide(m1, m2, u1, u2, e)
        for m1, m2, u1, u2, e in zip(
            cases.m1.tolist(), cases.m2.tolist(), cases.u1.tolist(), cases.u2.tolist(),
            cases.e.tolist(), strict=True,
        )
    ]
    v = np.array(pairs, dtype=float).reshape(-1, 2)
    return v[:, 0], v[:, 1]


def _core_collide_arrays(cases: TwoBodyCases) -> tuple[FloatArray, FloatArray]:
    from collision_core import collide

    v1, v2 = collide(cases.m1, cases.m2, cases.u1, cases.u2, cases.e)
    return np.asarray(v1), np.asarray(v2)


def _core_simulate(cases: TwoBodyCases) -> M.Stepped:
    """One `simulate` run per case: two point bodies a gap apart; the first event is the answer."""
    from collision_core import Body, simulate

    n = len(cases)
    v1, v2, t_seen = np.full(n, np.nan), np.full(n, np.nan), np.full(n, np.nan)
    for k in range(n):
        run = simulate(
            [Body(float(cases.m1[k]), 0.0, float(cases.u1[k])),
             Body(float(cases.m2[k]), float(cases.gap[k]), float(cases.u2[k]))],
            restitution=float(cases.e[k]),
            t_end=1.0,
        )
        if run.n_events:
            first = run.events[0]
            v1[k], v2[k], t_seen[k] = first.v_i, first.v_j, first.time
    return M.Stepped(v1, v2, t_seen, np.isnan(t_seen))


def _errors(
    cases: TwoBodyCases,
    exact: tuple[list[Any], list[Any]],
    v1: FloatArray,
    v2: FloatArray,
    stepped: M.Stepped | None = None,
) -> tuple[dict[str, float], dict[str, int]]:
    n = min(len(v1), len(exact[0]))
    sub = cases.take(n)
    err = velocity_errors(sub, v1[:n], v2[:n], (exact[0][:n], exact[1][:n]))
    counts = {"checked": n}
    seen = np.ones(n, dtype=bool)
    errors: dict[str, float] = {}
    if stepped is not None:
        seen = ~stepped.missed[:n]
        counts["missed"] = int(stepped.missed.sum())
        counts["run"] = len(stepped.missed)
        dt = np.abs(stepped.t_seen - cases.t_contact[: len(stepped.t_seen)])
        errors["time_max"] = float(np.nanmax(dt)) if np.isfinite(dt).any() else math.inf
    errors["velocity_max"] = float(err[seen].max()) if seen.any() else math.inf
    errors["velocity_median"] = float(np.median(err[seen])) if seen.any() else math.inf
    return errors, counts


def run_problem_a(cfg: BenchConfig) -> list[MethodResult]:
    """Every method of section 1 on problem (a); slow methods on the first cases only."""
    cases = two_body_cases(cfg.n_cases)
    exact = exact_velocities(cases.take(cfg.n_exact))
    results: list[MethodResult] = []

    def timed(label: str, fn: Callable[[TwoBodyCases], Any], n: int) -> Measured[Any]:
        sub = cases if n == len(cases) else cases.take(n)
        return measure(lambda: fn(sub), label=label, repeats=cfg.repeats, cases=n)

    def closed(method: str, family: str, fn: Callable[[TwoBodyCases], Any], n: int,
               note: str = "") -> None:
        try:
            got = timed(method, fn, n)
        except ImportError as exc:
            results.append(MethodResult(method, family, None, note=f"not available: {exc}"))
            return
        errors, counts = _errors(cases, exact, *got.value)
        results.append(MethodResult(method, family, got.timing, errors, counts, note))

    def stepped(method: str, family: str, fn: Callable[[TwoBodyCases], M.Stepped], n: int,
                note: str = "") -> None:
        try:
            got = timed(method, fn, n)
        except ImportError as exc:
            results.append(MethodResult(method, family, None, note=f"not available: {exc}"))
            return
        value: M.Stepped = got.value
        errors, counts = _errors(cases, exact, value.v1, value.v2, value)
        results.append(MethodResult(method, family, got.timing, errors, counts, note))

    closed("closed form (CM), Python loop", "closed form", M.closed_form_loop, cfg.n_cases)
    closed("collision_core.collide, scalar calls", "core", _core_collide_scalar, cfg.n_scalar)
    closed("naive numpy, eqs. (7)-(8) with temporaries", "closed form", M.naive_numpy,
           cfg.n_cases)
    closed("collision_core.collide, arrays", "core", _core_collide_arrays, cfg.n_cases)
    from benchmarks.proposals import collide_blocked_cases

    closed("impulse form, blocked (alternative, not adopted)", "proposal",
           collide_blocked_cases, cfg.n_cases,
           "not adopted: at e = 0 it gives v1 != v2 by a rounding, see the target")
    closed("exact Fraction", "exact", M.fraction_loop, cfg.n_exact)
    try:
        solution = M.sympy_solution()
        closed("sympy substitution", "exact",
               lambda c: M.sympy_substitution(c, solution), cfg.n_sympy,
               "solve() once (not timed), then subs() per case")
    except ImportError as exc:
        results.append(MethodResult("sympy substitution", "exact", None, note=str(exc)))
    stepped("collision_core.simulate, one run per case", "core", _core_simulate, cfg.n_simulate)
    for dt in cfg.spring_dts_two_body:
        stepped(f"stiff spring, dt = {dt:g} s", "spring",
                partial(M.spring_two_body, dt=dt), cfg.n_exact,
                f"contact lasts {M.SPRING_CONTACT_TIME:g} s; numpy over cases")
    for rate in cfg.frame_rates:
        stepped(f"per-frame Euler, {rate:g} steps/s", "per-frame",
                partial(M.per_frame_euler, rate=rate), cfg.n_cases,
                "closed form on overlap; numpy over cases")
    for rate in cfg.frame_rates:
        stepped(f"pymunk, {rate:g} steps/s", "pymunk",
                partial(M.pymunk_two_body, rate=rate), cfg.n_pymunk,
                f"discs of radius {M.PYMUNK_RADIUS:g} m")
    return results
