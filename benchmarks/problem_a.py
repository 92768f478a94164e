"""Section 1, problem (a): random two-body collisions, every method against the exact answer.

The cases: mass ratios m2/m1 from 1e-6 to 1e6 (log-uniform), any restitution e in [0, 1] (with
e = 0 and e = 1 exactly in a few cases each), bodies approaching with u1 > u2. Each case also
has a gap, so that the methods that step time have a collision to find: the bodies touch at
``t_contact`` (s).

The exact answer uses :class:`fractions.Fraction` on the float inputs (every float is a rational
number, so the reference has no rounding at all). The comparison methods are the ones the core
is measured against; none of them belongs in the core. Each takes a :class:`TwoBodyCases` and
returns the velocities after the collision, and those that step time also the time at which
they saw the contact (s) and a mask of the cases whose collision they never saw.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from fractions import Fraction
from functools import partial
from typing import Any

import numpy as np
from numpy.typing import NDArray

from benchmarks.config import BenchConfig
from benchmarks.harness import Timing, measure

__all__ = [
    "PYMUNK_SLOP",
    "SPRING_CONTACT_TIME",
    "FloatArray",
    "MethodResult",
    "Stepped",
    "TwoBodyCases",
    "closed_form_loop",
    "exact_velocities",
    "fraction_loop",
    "naive_numpy",
    "per_frame_euler",
    "pymunk_two_body",
    "run_problem_a",
    "spring_constants",
    "spring_two_body",
    "sympy_substitution",
    "two_body_cases",
    "velocity_errors",
]

FloatArray = NDArray[np.float64]

#: log10 of the mass ratio range, speeds (m/s) and the contact-time window (s).
MASS_RATIO_DECADES = 6.0
SPEED_MAX = 10.0
CONTACT_TIME_RANGE = (0.05, 0.95)
#: Fraction of cases set to exactly e = 0 and to exactly e = 1 (the ends of the range).
END_RESTITUTION_SHARE = 0.01
#: Duration of a contact in the stiff-spring model (s): k and the damper are chosen per case
#: so that every contact lasts this long and rebounds with the case's e.
SPRING_CONTACT_TIME = 1e-3
#: The spring gives up on a contact after this many contact times (e = 0 never separates).
SPRING_MAX_CONTACTS = 4.0
#: Radius (m) of each body in the pymunk runs (pymunk needs shapes; the other methods use points).
PYMUNK_RADIUS = 0.05
#: Overlap (m) pymunk tolerates before pushing bodies apart; its default (0.1) assumes pixels.
PYMUNK_SLOP = 1e-4


@dataclass(frozen=True)
class TwoBodyCases:
    """Arrays of one length, body 1 on the left, approaching body 2."""

    m1: FloatArray
    m2: FloatArray
    u1: FloatArray
    u2: FloatArray
    e: FloatArray
    t_contact: FloatArray
    gap: FloatArray

    def __post_init__(self) -> None:
        n = len(self.m1)
        for name in ("m2", "u1", "u2", "e", "t_contact", "gap"):
            if len(getattr(self, name)) != n:
                raise ValueError(f"{name} must have length {n}, got {len(getattr(self, name))}")
        if not np.all(self.u1 > self.u2):
            raise ValueError("u1 must exceed u2 in every case (the bodies must approach)")

    def __len__(self) -> int:
        return len(self.m1)

    def take(self, n: int) -> TwoBodyCases:
        """The first ``n`` cases (the subsample on which the slow methods run)."""
        return TwoBodyCases(*(getattr(self, f)[:n].copy() for f in self.__dataclass_fields__))


def two_body_cases(n: int, *, seed: int = 20240607) -> TwoBodyCases:
    """Draw ``n`` cases with a fixed seed (the same cases on every run)."""
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    rng = np.random.default_rng(seed)
    m1 = 10.0 ** rng.uniform(-1.0, 1.0, n)
    m2 = m1 * 10.0 ** rng.uniform(-MASS_RATIO_DECADES, MASS_RATIO_DECADES, n)
    a, b = rng.uniform(-SPEED_MAX, SPEED_MAX, (2, n))
    a = np.where(a == b, a + 1.0, a)
    u1, u2 = np.maximum(a, b), np.minimum(a, b)
    e = rng.uniform(0.0, 1.0, n)
    ends = rng.uniform(0.0, 1.0, n)
    e[ends < END_RESTITUTION_SHARE] = 0.0
    e[ends > 1.0 - END_RESTITUTION_SHARE] = 1.0
    t_contact = rng.uniform(*CONTACT_TIME_RANGE, n)
    gap = (u1 - u2) * t_contact
    # The contact time the methods must find is the one implied by the float gap.
    t_contact = gap / (u1 - u2)
    return TwoBodyCases(m1, m2, u1, u2, e, t_contact, gap)


def _rows(cases: TwoBodyCases) -> zip[tuple[float, float, float, float, float]]:
    """The cases one at a time, as Python floats (m1, m2, u1, u2, e)."""
    return zip(cases.m1.tolist(), cases.m2.tolist(), cases.u1.tolist(), cases.u2.tolist(),
               cases.e.tolist(), strict=True)


def exact_velocities(cases: TwoBodyCases) -> tuple[list[Fraction], list[Fraction]]:
    """Exact velocities after each collision, from the float inputs taken as rationals.

    v_cm = (m1 u1 + m2 u2) / (m1 + m2), v1 = (1 + e) v_cm - e u1, v2 = (1 + e) v_cm - e u2
    (momentum conservation and Newton's restitution law, docs/PHYSICS.md).
    """
    v1s: list[Fraction] = []
    v2s: list[Fraction] = []
    for row in _rows(cases):
        fm1, fm2, fu1, fu2, fe = map(Fraction, row)
        vcm = (fm1 * fu1 + fm2 * fu2) / (fm1 + fm2)
        v1s.append((1 + fe) * vcm - fe * fu1)
        v2s.append((1 + fe) * vcm - fe * fu2)
    return v1s, v2s


def velocity_errors(
    cases: TwoBodyCases,
    v1: FloatArray,
    v2: FloatArray,
    exact: tuple[list[Fraction], list[Fraction]],
) -> FloatArray:
    """Error of each case: max(|v1 - v1*|, |v2 - v2*|) / (|u1| + |u2|), computed exactly.

    The velocity scale |u1| + |u2| is the size of the inputs, so an error of a few 1e-16 is a
    few units in the last place of the velocities; a missing answer (NaN) counts as error inf.
    """
    n = len(exact[0])
    out = np.empty(n)
    for k in range(n):
        a, b = float(v1[k]), float(v2[k])
        if not (math.isfinite(a) and math.isfinite(b)):
            out[k] = math.inf
            continue
        scale = Fraction(abs(float(cases.u1[k]))) + Fraction(abs(float(cases.u2[k])))
        err = max(abs(Fraction(a) - exact[0][k]), abs(Fraction(b) - exact[1][k]))
        out[k] = float(err / scale)
    return out


@dataclass(frozen=True)
class Stepped:
    """Result of a method that steps time."""

    v1: FloatArray
    v2: FloatArray
    t_seen: FloatArray
    missed: np.ndarray[Any, np.dtype[np.bool_]]


def closed_form_loop(cases: TwoBodyCases) -> tuple[FloatArray, FloatArray]:
    """Centre-of-mass form, one case at a time in a Python loop over floats."""
    v1s: list[float] = []
    v2s: list[float] = []
    for m1, m2, u1, u2, e in _rows(cases):
        vcm = (m1 * u1 + m2 * u2) / (m1 + m2)
        v1s.append((1.0 + e) * vcm - e * u1)
        v2s.append((1.0 + e) * vcm - e * u2)
    return np.array(v1s), np.array(v2s)


def naive_numpy(cases: TwoBodyCases) -> tuple[FloatArray, FloatArray]:
    """The module's equations (7) and (8) for any e, in numpy, one temporary per operation.

    v1 = ((m1 - e m2) u1 + (1 + e) m2 u2) / (m1 + m2), v2 likewise: how the formula is
    usually typed in. It allocates a fresh 8-byte-per-case array for every operation.
    """
    m1, m2, u1, u2, e = cases.m1, cases.m2, cases.u1, cases.u2, cases.e
    v1 = ((m1 - e * m2) * u1 + (1.0 + e) * m2 * u2) / (m1 + m2)
    v2 = ((m2 - e * m1) * u2 + (1.0 + e) * m1 * u1) / (m1 + m2)
    return v1, v2


def fraction_loop(cases: TwoBodyCases) -> tuple[FloatArray, FloatArray]:
    """Exact rational arithmetic on the float inputs, rounded to float64 once at the end."""
    v1s, v2s = exact_velocities(cases)
    return np.array([float(v) for v in v1s]), np.array([float(v) for v in v2s])


def sympy_solution() -> tuple[Any, Any, tuple[Any, ...]]:
    """v1 and v2 solved by sympy from momentum conservation and e = (v2 - v1)/(u1 - u2)."""
    import sympy as sp

    m1, m2, u1, u2, e, v1, v2 = sp.symbols("m1 m2 u1 u2 e v1 v2")
    solution = sp.solve(
        [sp.Eq(m1 * u1 + m2 * u2, m1 * v1 + m2 * v2), sp.Eq(v2 - v1, e * (u1 - u2))],
        [v1, v2],
        dict=True,
    )[0]
    return solution[v1], solution[v2], (m1, m2, u1, u2, e)


def sympy_substitution(
    cases: TwoBodyCases, solution: tuple[Any, Any, tuple[Any, ...]] | None = None
) -> tuple[FloatArray, FloatArray]:
    """Substitute each case's floats into sympy's solution and evaluate (53-bit Floats)."""
    ex1, ex2, symbols = solution if solution is not None else sympy_solution()
    v1s: list[float] = []
    v2s: list[float] = []
    for values in _rows(cases):
        subs = dict(zip(symbols, values, strict=True))
        v1s.append(float(ex1.subs(subs)))
        v2s.append(float(ex2.subs(subs)))
    return np.array(v1s), np.array(v2s)


def spring_constants(e: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Damping ratio and undamped frequency (rad/s) of a contact lasting SPRING_CONTACT_TIME.

    A linear spring-damper contact rebounds with e = exp(-zeta pi / sqrt(1 - zeta^2)), so
    zeta = -ln e / sqrt(pi^2 + ln^2 e); its half-period pi / omega_d is the contact time, and
    omega0 = omega_d / sqrt(1 - zeta^2). Needs 0 < e <= 1.
    """
    log_e = np.log(e)
    zeta = -log_e / np.sqrt(np.pi**2 + log_e**2)
    omega0 = (np.pi / SPRING_CONTACT_TIME) / np.sqrt(1.0 - zeta**2)
    return zeta, omega0


def spring_two_body(cases: TwoBodyCases, dt: float) -> Stepped:
    """The contact as a stiff spring with a damper, semi-implicit Euler at a fixed step.

    Overlap ``s = x1 - x2`` (m) pushes the bodies apart with ``F = k s + c ds/dt`` while
    ``s > 0``, with the constants of :func:`spring_constants` (``k = mu omega0^2`` and
    ``c = 2 zeta mu omega0`` for the reduced mass mu), so that every contact lasts
    SPRING_CONTACT_TIME and rebounds with e. e = 0 needs an infinitely stiff damper: those
    cases never separate and count as missed.

    Free flight is exact for this integrator (no force), so each case starts on the step grid
    at the last step before contact; only the contact is integrated (vectorised over cases).
    """
    if not dt > 0:
        raise ValueError(f"dt must be > 0, got {dt}")
    m1, m2, u1, u2, e = cases.m1, cases.m2, cases.u1, cases.u2, cases.e
    mu = m1 * m2 / (m1 + m2)
    representable = e > 0
    zeta, omega0 = spring_constants(np.where(representable, e, 1.0))
    k = np.where(representable, mu * omega0**2, 0.0)
    c = np.where(representable, 2.0 * zeta * mu * omega0, 0.0)
    t_start = np.floor(cases.t_contact / dt) * dt
    s = (u1 - u2) * t_start - cases.gap  # overlap at the start: <= 0
    v1, v2 = u1.copy(), u2.copy()
    t_seen = np.full(len(cases), np.nan)
    active = np.ones(len(cases), dtype=bool)
    touched = np.zeros(len(cases), dtype=bool)
    n_steps = math.ceil((SPRING_MAX_CONTACTS * SPRING_CONTACT_TIME) / dt) + 2
    for step in range(1, n_steps + 1):
        force = np.where(s > 0.0, k * s + c * (v1 - v2), 0.0)
        v1 = np.where(active, v1 - force / m1 * dt, v1)
        v2 = np.where(active, v2 + force / m2 * dt, v2)
        s = np.where(active, s + (v1 - v2) * dt, s)
        newly = active & ~touched & (s > 0.0)
        t_seen[newly] = t_start[newly] + step * dt
        touched |= s > 0.0
        active &= ~(touched & (s <= 0.0))
        if not active.any():
            break
    missed = active | ~touched | ~representable
    v1 = np.where(missed, np.nan, v1)
    v2 = np.where(missed, np.nan, v2)
    return Stepped(v1, v2, t_seen, missed)


def per_frame_euler(cases: TwoBodyCases, rate: float, *, t_end: float = 1.0) -> Stepped:
    """What a scene updater that steps physics does: move, and on overlap apply the formula.

    Each frame of ``1/rate`` s moves the bodies (semi-implicit Euler; without forces it is
    exact) and, where body 1 has reached body 2, applies the closed form once. The velocities
    are therefore the closed form's; the contact is seen at the end of the frame in which it
    happened, up to a frame late. Vectorised over cases.
    """
    if not rate > 0:
        raise ValueError(f"rate must be > 0 steps per second, got {rate}")
    dt = 1.0 / rate
    x1 = np.zeros(len(cases))
    x2 = cases.gap.copy()
    v1, v2 = cases.u1.copy(), cases.u2.copy()
    t_seen = np.full(len(cases), np.nan)
    done = np.zeros(len(cases), dtype=bool)
    for step in range(1, math.ceil(t_end * rate) + 1):
        x1 += v1 * dt
        x2 += v2 * dt
        hit = ~done & (x2 - x1 <= 0.0)
        if hit.any():
            m1, m2, e, w1, w2 = cases.m1[hit], cases.m2[hit], cases.e[hit], v1[hit], v2[hit]
            vcm = (m1 * w1 + m2 * w2) / (m1 + m2)
            v1[hit], v2[hit] = (1.0 + e) * vcm - e * w1, (1.0 + e) * vcm - e * w2
            t_seen[hit] = step * dt
            done |= hit
    return Stepped(v1, v2, t_seen, ~done)


def pymunk_two_body(cases: TwoBodyCases, rate: float, *, t_end: float = 1.5) -> Stepped:
    """Chipmunk2D (pymunk) at ``rate`` steps per second: two discs on a line, no gravity.

    Restitution: Chipmunk multiplies the two shapes' elasticities, so body 1 carries e and
    body 2 carries 1. Discs of radius PYMUNK_RADIUS start ``gap`` apart (surface to surface);
    a collision is seen at the first step after which a velocity changed. A pair that passes
    through each other within one step is never seen (Chipmunk has no continuous detection).
    """
    import pymunk

    if not rate > 0:
        raise ValueError(f"rate must be > 0 steps per second, got {rate}")
    dt = 1.0 / rate
    n = len(cases)
    out_v1, out_v2 = np.empty(n), np.empty(n)
    t_seen = np.full(n, np.nan)
    missed = np.zeros(n, dtype=bool)
    steps = math.ceil(t_end * rate)
    for k in range(n):
        space = pymunk.Space()
        space.collision_slop = PYMUNK_SLOP
        bodies = []
        for mass, x, u, elasticity in (
            (cases.m1[k], 0.0, cases.u1[k], cases.e[k]),
            (cases.m2[k], cases.gap[k] + 2 * PYMUNK_RADIUS, cases.u2[k], 1.0),
        ):
            body = pymunk.Body(float(mass), math.inf)
            body.position = (float(x), 0.0)
            body.velocity = (float(u), 0.0)
            shape = pymunk.Circle(body, PYMUNK_RADIUS)
            shape.elasticity = float(elasticity)
            shape.friction = 0.0
            space.add(body, shape)
            bodies.append(body)
        b1, b2 = bodies
        u1 = float(cases.u1[k])
        for step in range(1, steps + 1):
            space.step(dt)
            if b1.velocity.x != u1 and math.isnan(t_seen[k]):
                t_seen[k] = step * dt
        out_v1[k], out_v2[k] = b1.velocity.x, b2.velocity.x
        missed[k] = math.isnan(t_seen[k])
    return Stepped(out_v1, out_v2, t_seen, missed)


def _core_collide_scalar(cases: TwoBodyCases) -> tuple[FloatArray, FloatArray]:
    from collision_core import collide

    pairs = [collide(m1, m2, u1, u2, e) for m1, m2, u1, u2, e in _rows(cases)]
    v = np.array(pairs, dtype=float).reshape(-1, 2)
    return v[:, 0], v[:, 1]


def _core_collide_arrays(cases: TwoBodyCases) -> tuple[FloatArray, FloatArray]:
    from collision_core import collide

    v1, v2 = collide(cases.m1, cases.m2, cases.u1, cases.u2, cases.e)
    return np.asarray(v1), np.asarray(v2)


def _core_simulate(cases: TwoBodyCases) -> Stepped:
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
    return Stepped(v1, v2, t_seen, np.isnan(t_seen))


@dataclass
class MethodResult:
    """One method on one problem: its time per case and its errors against the exact answer."""

    method: str
    family: str
    timing: Timing
    errors: dict[str, float] = field(default_factory=dict)
    counts: dict[str, int] = field(default_factory=dict)
    note: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {
            "method": self.method,
            "family": self.family,
            "timing": self.timing.as_dict(),
            "errors": self.errors,
            "counts": self.counts,
            "note": self.note,
        }


def _errors(
    cases: TwoBodyCases,
    exact: tuple[list[Fraction], list[Fraction]],
    got: tuple[FloatArray, FloatArray] | Stepped,
) -> tuple[dict[str, float], dict[str, int]]:
    v1, v2 = (got.v1, got.v2) if isinstance(got, Stepped) else got
    n = min(len(v1), len(exact[0]))
    sub = cases.take(n)
    err = velocity_errors(sub, v1[:n], v2[:n], (exact[0][:n], exact[1][:n]))
    counts = {"checked": n}
    seen = np.ones(n, dtype=bool)
    errors: dict[str, float] = {}
    if isinstance(got, Stepped):
        seen = ~got.missed[:n]
        counts["missed"] = int(got.missed.sum())
        counts["run"] = len(got.missed)
        dt = np.abs(got.t_seen - cases.t_contact[: len(got.t_seen)])
        errors["time_max"] = float(np.nanmax(dt)) if np.isfinite(dt).any() else math.inf
    errors["velocity_max"] = float(err[seen].max()) if seen.any() else math.inf
    errors["velocity_median"] = float(np.median(err[seen])) if seen.any() else math.inf
    return errors, counts


def run_problem_a(cfg: BenchConfig) -> list[MethodResult]:
    """Every method of section 1 on problem (a); slow methods on the first cases only."""
    cases = two_body_cases(cfg.n_cases)
    exact = exact_velocities(cases.take(cfg.n_exact))
    results: list[MethodResult] = []

    def add(method: str, family: str,
            fn: Callable[[TwoBodyCases], tuple[FloatArray, FloatArray] | Stepped], n: int,
            note: str = "") -> None:
        sub = cases if n == len(cases) else cases.take(n)
        got = measure(lambda: fn(sub), label=method, repeats=cfg.repeats, cases=n)
        errors, counts = _errors(cases, exact, got.value)
        results.append(MethodResult(method, family, got.timing, errors, counts, note))

    add("closed form (CM), Python loop", "closed form", closed_form_loop, cfg.n_cases)
    add("collision_core.collide, scalar calls", "core", _core_collide_scalar, cfg.n_scalar)
    add("naive numpy, eqs. (7)-(8) with temporaries", "closed form", naive_numpy, cfg.n_cases)
    add("collision_core.collide, arrays", "core", _core_collide_arrays, cfg.n_cases)
    add("exact Fraction", "exact", fraction_loop, cfg.n_exact)
    solution = sympy_solution()
    add("sympy substitution", "exact", lambda c: sympy_substitution(c, solution), cfg.n_sympy,
        "solve() once (not timed), then subs() per case")
    add("collision_core.simulate, one run per case", "core", _core_simulate, cfg.n_simulate)
    for dt in cfg.spring_dts_two_body:
        add(f"stiff spring, dt = {dt:g} s", "spring", partial(spring_two_body, dt=dt),
            cfg.n_exact, f"contact lasts {SPRING_CONTACT_TIME:g} s; numpy over cases")
    for rate in cfg.frame_rates:
        add(f"per-frame Euler, {rate:g} steps/s", "per-frame", partial(per_frame_euler, rate=rate),
            cfg.n_cases, "closed form on overlap; numpy over cases")
    for rate in cfg.frame_rates:
        add(f"pymunk, {rate:g} steps/s", "pymunk", partial(pymunk_two_body, rate=rate),
            cfg.n_pymunk, f"discs of radius {PYMUNK_RADIUS:g} m")
    return results
