"""The numerical stress runs of section 3, each returning its worst errors and its run time.

Errors are in units of the float64 unit roundoff ``u = 2**-53`` times a stated scale, computed
exactly (Fraction) or against 60-digit mpmath references, never in float arithmetic that could
hide them.
"""

from __future__ import annotations

import math
import time
from fractions import Fraction
from typing import Any

import numpy as np

__all__ = [
    "E_GRID",
    "RATIO_EXPONENTS",
    "bounce_underflow",
    "many_body_drift",
    "residual_grid",
    "zeno_ends",
]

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
