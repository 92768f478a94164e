"""Section 1, problem (b): a ball dropped on a floor, its first 20 bounces, every method
against the exact answer.

The ball falls from h = 1 m on a floor with e = 0.77 and g = 9.8 m/s^2 (the module's value).
The exact answer uses :class:`fractions.Fraction` and the square root ``t0 = sqrt(2 h / g)``
to 40 digits by integer square root.

The closed forms give impact times and apex heights directly; the stepping methods (a stiff
spring floor, per-frame semi-implicit Euler, pymunk) produce a sampled trajectory from which
impacts and apexes are read the way a video would show them: an impact at the step where the
ball reaches the floor (spring, Euler) or where its velocity turns upward (pymunk), an apex as
the highest sampled height between two impacts.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from fractions import Fraction
from functools import partial
from typing import Any

import numpy as np

from benchmarks.config import BenchConfig
from benchmarks.harness import measure
from benchmarks.problem_a import PYMUNK_SLOP, FloatArray, MethodResult, spring_constants

__all__ = [
    "BOUNCE_N",
    "FLOOR_KINDS",
    "BounceExact",
    "BounceRun",
    "bounce_exact",
    "bounce_fraction",
    "bounce_loop",
    "bounce_numpy",
    "bounce_sympy",
    "euler_bounce",
    "pymunk_bounce",
    "run_problem_b",
    "spring_bounce",
    "verdict",
]

#: The problem, as exact decimals: the float inputs are the nearest doubles to these.
BOUNCE_H = Fraction(1)
BOUNCE_E = Fraction(77, 100)
BOUNCE_G = Fraction(98, 10)
BOUNCE_N = 20
H, E, G = float(BOUNCE_H), float(BOUNCE_E), float(BOUNCE_G)
#: Ball radius (m) for pymunk, which needs a shape; heights are of the ball's bottom.
PYMUNK_BALL_RADIUS = 0.05
#: pymunk floors: a thin static segment, or the top of a 1 m thick static box.
FLOOR_KINDS = ("segment", "box")
#: How long the stepping methods run (s): past the exact time to rest (3.48 s), to show
#: where the ball ends up.
STEP_T_END = 4.5
#: A ball that ends the run more than this far below the floor (m) has gone through it (the
#: pymunk ball's radius: its centre is below the floor's surface).
THROUGH_FLOOR = 0.05
#: Below this (m) at the end, it rests inside the floor.
INSIDE_FLOOR = 1e-3
#: Bounce times within this (s) of the exact ones count as exact for the closed forms.
EXACT_TIME = 1e-9


def _sqrt_fraction(x: Fraction, digits: int = 40) -> Fraction:
    """sqrt(x) to ``digits`` decimal digits (rounded down), as an exact rational."""
    scale = 10 ** (2 * digits)
    return Fraction(math.isqrt(x.numerator * scale // x.denominator), 10**digits)


@dataclass(frozen=True)
class BounceExact:
    """The exact answer: impact times T_1..T_n (s) and apex heights after them (m).

    T_1 = t0 = sqrt(2 h / g) and T_(k+1) = T_k + 2 e^k t0 (each flight after bounce k lasts
    2 e^k t0); the apex after bounce k is e^(2k) h (docs/PHYSICS.md).
    """

    impact_times: tuple[Fraction, ...]
    apex_heights: tuple[Fraction, ...]
    t0: Fraction

    @property
    def n(self) -> int:
        return len(self.impact_times)

    def next_impact(self) -> Fraction:
        """T_(n+1): the first impact after the ones listed."""
        return self.impact_times[-1] + 2 * BOUNCE_E**self.n * self.t0


def bounce_exact(n: int = BOUNCE_N) -> BounceExact:
    """The exact answer for the first ``n`` bounces."""
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    t0 = _sqrt_fraction(2 * BOUNCE_H / BOUNCE_G)
    times = [t0]
    for k in range(1, n):
        times.append(times[-1] + 2 * BOUNCE_E**k * t0)
    heights = tuple(BOUNCE_E ** (2 * k) * BOUNCE_H for k in range(1, n + 1))
    return BounceExact(tuple(times), heights, t0)


@dataclass(frozen=True)
class BounceRun:
    """Impacts a method saw, with the apex after each, and where the ball went.

    Attributes
    ----------
    impact_times : ndarray
        Times of the impacts seen (s), in order, at most ``max_impacts``.
    apex_heights : ndarray
        Highest height after each impact and before the next one (m).
    impacts_seen : int
        All impacts seen until the end of the run (may exceed the listed ones).
    lowest : float
        Lowest height of the ball's bottom during the run (m); < 0 is inside the floor.
    final_height : float
        Height at the end of the run (m); the exact ball is at rest at 0.
    highest_after_first : float
        Highest height after the first impact (m): above h means energy was created.
    """

    impact_times: FloatArray
    apex_heights: FloatArray
    impacts_seen: int
    lowest: float = 0.0
    final_height: float = 0.0
    highest_after_first: float = 0.0


def bounce_loop(n: int = BOUNCE_N) -> BounceRun:
    """Closed form in a Python loop: T_1 = sqrt(2h/g), T_(k+1) = T_k + 2 e^k T_1, h_k = e^2k h."""
    t0 = math.sqrt(2.0 * H / G)
    times, heights = [], []
    t, ek = t0, 1.0
    for _ in range(n):
        times.append(t)
        ek *= E
        heights.append(ek * ek * H)
        t += 2.0 * ek * t0
    return BounceRun(np.array(times), np.array(heights), n, 0.0, 0.0, heights[0])


def bounce_numpy(n: int = BOUNCE_N) -> BounceRun:
    """Closed form on arrays: T_k = t0 (1 + 2 e (1 - e^(k-1)) / (1 - e)), h_k = e^2k h."""
    k = np.arange(1, n + 1, dtype=float)
    t0 = np.sqrt(2.0 * H / G)
    times = t0 * (1.0 + 2.0 * E * (1.0 - E ** (k - 1.0)) / (1.0 - E))
    heights = H * E ** (2.0 * k)
    return BounceRun(times, heights, n, 0.0, 0.0, float(heights[0]))


def bounce_fraction(n: int = BOUNCE_N, digits: int = 40) -> BounceRun:
    """Exact rationals on the float inputs h, e, g; sqrt(2h/g) to ``digits`` digits."""
    h, e, g = Fraction(H), Fraction(E), Fraction(G)
    t0 = _sqrt_fraction(2 * h / g, digits)
    times, heights = [], []
    t, ek = t0, Fraction(1)
    for _ in range(n):
        times.append(float(t))
        ek *= e
        heights.append(float(ek * ek * h))
        t += 2 * ek * t0
    return BounceRun(np.array(times), np.array(heights), n, 0.0, 0.0, heights[0])


def bounce_sympy(n: int = BOUNCE_N) -> BounceRun:
    """Symbolic T_k and h_k, each evaluated by substituting the float h, e, g (53-bit)."""
    import sympy as sp

    h, e, g, k = sp.symbols("h e g k", positive=True)
    t0 = sp.sqrt(2 * h / g)
    t_k = t0 * (1 + 2 * sp.Sum(e**k, (k, 1, sp.Symbol("j") - 1)).doit())
    j = sp.Symbol("j")
    values = {h: sp.Float(H), e: sp.Float(E), g: sp.Float(G)}
    times = [float(t_k.subs(j, m).subs(values).evalf()) for m in range(1, n + 1)]
    heights = [float((h * e ** (2 * m)).subs(values).evalf()) for m in range(1, n + 1)]
    return BounceRun(np.array(times), np.array(heights), n, 0.0, 0.0, heights[0])


class _Reader:
    """Reads impacts and apexes from a trajectory sampled step by step."""

    def __init__(self, max_impacts: int) -> None:
        self.max_impacts = max_impacts
        self.times: list[float] = []
        self.apexes: list[float] = []
        self.seen = 0
        self.lowest = math.inf
        self.highest_after_first = -math.inf

    def sample(self, y: float) -> None:
        self.lowest = min(self.lowest, y)
        if self.seen:
            self.highest_after_first = max(self.highest_after_first, y)
            if self.seen <= self.max_impacts:
                self.apexes[-1] = max(self.apexes[-1], y)

    def impact(self, t: float, y: float) -> None:
        self.seen += 1
        if self.seen <= self.max_impacts:
            self.times.append(t)
            self.apexes.append(y)

    def run(self, final_height: float) -> BounceRun:
        return BounceRun(
            np.array(self.times),
            np.array(self.apexes),
            self.seen,
            self.lowest,
            final_height,
            self.highest_after_first if self.seen else math.nan,
        )


def spring_bounce(dt: float, *, n: int = BOUNCE_N, t_end: float = STEP_T_END) -> BounceRun:
    """The floor as a stiff spring-damper, semi-implicit Euler at a fixed step ``dt`` (s).

    Below the floor (y < 0) the ball feels -k y - c v per unit mass, with the constants of
    :func:`~benchmarks.problem_a.spring_constants` (contact time SPRING_CONTACT_TIME,
    rebound e for a contact without gravity). An impact is the step at which y becomes < 0.
    A step larger than 2 / omega0 makes the scheme unstable: the ball gains energy.
    """
    if not dt > 0:
        raise ValueError(f"dt must be > 0, got {dt}")
    zeta_a, omega_a = spring_constants(np.array([E]))
    k_over_m = float(omega_a[0]) ** 2
    c_over_m = 2.0 * float(zeta_a[0]) * float(omega_a[0])
    reader = _Reader(n)
    y, v = H, 0.0
    steps = math.ceil(t_end / dt)
    below = False
    for step in range(1, steps + 1):
        a = -G - (k_over_m * y + c_over_m * v if y < 0.0 else 0.0)
        v += a * dt
        y += v * dt
        if not math.isfinite(y):
            break
        if y < 0.0 and not below:
            reader.impact(step * dt, y)
        below = y < 0.0
        reader.sample(y)
    return reader.run(y)


def euler_bounce(rate: float, *, n: int = BOUNCE_N, t_end: float = STEP_T_END) -> BounceRun:
    """Per-frame semi-implicit Euler at ``rate`` steps per second with a floor check.

    Each frame: v -= g dt; y += v dt; if y <= 0 while moving down, v = -e v. The position is
    not corrected, as in a scene updater that only flips the velocity.
    """
    if not rate > 0:
        raise ValueError(f"rate must be > 0 steps per second, got {rate}")
    dt = 1.0 / rate
    reader = _Reader(n)
    y, v = H, 0.0
    for step in range(1, math.ceil(t_end * rate) + 1):
        v -= G * dt
        y += v * dt
        if y <= 0.0 and v < 0.0:
            v = -E * v
            reader.impact(step * dt, y)
        reader.sample(y)
    return reader.run(y)


def pymunk_bounce(
    rate: float,
    floor: str = "segment",
    *,
    n: int = BOUNCE_N,
    t_end: float = STEP_T_END,
) -> BounceRun:
    """Chipmunk2D (pymunk) at ``rate`` steps per second, ball of radius PYMUNK_BALL_RADIUS.

    ``floor`` is "segment" (a thin static segment at y = 0) or "box" (a static box 1 m thick
    whose top is y = 0). Ball elasticity e, floor 1 (Chipmunk multiplies them). Heights are of
    the ball's bottom; an impact is a step after which the vertical velocity turned upward.
    """
    import pymunk

    if not rate > 0:
        raise ValueError(f"rate must be > 0 steps per second, got {rate}")
    if floor not in FLOOR_KINDS:
        raise ValueError(f"floor must be one of {FLOOR_KINDS}, got {floor!r}")
    r = PYMUNK_BALL_RADIUS
    space = pymunk.Space()
    space.gravity = (0.0, -G)
    space.collision_slop = PYMUNK_SLOP
    ball = pymunk.Body(1.0, math.inf)
    ball.position = (0.0, H + r)
    disc = pymunk.Circle(ball, r)
    disc.elasticity, disc.friction = E, 0.0
    ground: Any
    if floor == "segment":
        ground = pymunk.Segment(space.static_body, (-10.0, 0.0), (10.0, 0.0), 0.0)
    else:
        ground = pymunk.Poly(space.static_body, [(-10, -1), (10, -1), (10, 0), (-10, 0)])
    ground.elasticity, ground.friction = 1.0, 0.0
    space.add(ball, disc, ground)
    dt = 1.0 / rate
    reader = _Reader(n)
    v_before = 0.0
    for step in range(1, math.ceil(t_end * rate) + 1):
        space.step(dt)
        y, v = ball.position.y - r, ball.velocity.y
        if v_before < 0.0 and v > 0.0:
            reader.impact(step * dt, y)
        v_before = v
        reader.sample(y)
    return reader.run(ball.position.y - r)


def _core_schedule() -> BounceRun:
    from collision_core import bounce_schedule

    s = bounce_schedule(H, E, G, BOUNCE_N)
    heights = np.asarray(s.apex_heights, dtype=float)
    return BounceRun(np.asarray(s.impact_times, dtype=float), heights, BOUNCE_N, 0.0, 0.0,
                     float(heights[0]))


def _core_simulate(t_end: float) -> BounceRun:
    """`simulate` with a floor and the ball, to midway between impacts 20 and 21; apexes from
    `Run.positions` at ``T_k + v_k / g`` (the top of each flight)."""
    from collision_core import Body, simulate

    run = simulate(
        [Body(math.inf, 0.0, 0.0, name="floor"), Body(1.0, H, 0.0, name="ball")],
        restitution=E,
        gravity=G,
        t_end=t_end,
    )
    events = run.events[:BOUNCE_N]
    times = np.array([ev.time for ev in events])
    rebound = np.array([ev.v_j for ev in events])
    heights = run.positions(times + rebound / G)[:, 1] if len(times) else np.array([])
    lowest = float(run.positions(np.linspace(0.0, t_end, 2001))[:, 1].min())
    return BounceRun(times, heights, run.n_events, lowest, float(run.positions([t_end])[0, 1]),
                     float(heights.max()) if len(heights) else math.nan)


def _score(run: BounceRun, exact: BounceExact, step: float) -> tuple[dict[str, float],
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
    if errors.get("highest_after_first", 0.0) > H * (1 + 1e-9):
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

    def add(method: str, family: str, fn: Callable[[], BounceRun], step: float) -> None:
        got = measure(fn, label=method, repeats=cfg.repeats)
        errors, counts = _score(got.value, exact, step)
        results.append(MethodResult(method, family, got.timing, errors, counts,
                                    verdict(errors, counts)))

    add("closed form, Python loop", "closed form", bounce_loop, 0.0)
    add("closed form, numpy", "closed form", bounce_numpy, 0.0)
    add("collision_core.bounce_schedule", "core", _core_schedule, 0.0)
    add("exact Fraction (sqrt to 40 digits)", "exact", bounce_fraction, 0.0)
    add("sympy substitution", "exact", bounce_sympy, 0.0)
    add("collision_core.simulate (gravity, floor)", "core", lambda: _core_simulate(t_mid), 0.0)
    for dt in cfg.spring_dts_bounce:
        add(f"stiff spring floor, dt = {dt:g} s", "spring", partial(spring_bounce, dt), dt)
    for rate in cfg.frame_rates:
        add(f"per-frame Euler, {rate:g} steps/s", "per-frame", partial(euler_bounce, rate),
            1.0 / rate)
    for floor in FLOOR_KINDS:
        for rate in cfg.frame_rates:
            add(f"pymunk, {floor} floor, {rate:g} steps/s", "pymunk",
                partial(pymunk_bounce, rate, floor), 1.0 / rate)
    return results
