"""Comparison methods for problem (a), two bodies colliding on a line.

These are the methods the core is measured against; none of them belongs in the core. Each
takes a :class:`~benchmarks.problems.TwoBodyCases` and returns the velocities after the
collision, and those that step time also the time at which they saw the contact (s) and a
mask of the cases whose collision they never saw.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from benchmarks.problems import FloatArray, TwoBodyCases, exact_velocities

__all__ = [
    "SPRING_CONTACT_TIME",
    "Stepped",
    "closed_form_loop",
    "closed_form_numpy",
    "fraction_loop",
    "naive_numpy",
    "per_frame_euler",
    "pymunk_two_body",
    "spring_constants",
    "spring_two_body",
    "sympy_substitution",
]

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
    for m1, m2, u1, u2, e in zip(
        cases.m1.tolist(), cases.m2.tolist(), cases.u1.tolist(), cases.u2.tolist(),
        cases.e.tolist(), strict=True,
    ):
        vcm = (m1 * u1 + m2 * u2) / (m1 + m2)
        v1s.append((1.0 + e) * vcm - e * u1)
        v2s.append((1.0 + e) * vcm - e * u2)
    return np.array(v1s), np.array(v2s)


def closed_form_numpy(
    m1: FloatArray, m2: FloatArray, u1: FloatArray, u2: FloatArray, e: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """Centre-of-mass form on arrays, the formula as written (used by the stepping methods)."""
    vcm = (m1 * u1 + m2 * u2) / (m1 + m2)
    return (1.0 + e) * vcm - e * u1, (1.0 + e) * vcm - e * u2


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
    for values in zip(
        cases.m1.tolist(), cases.m2.tolist(), cases.u1.tolist(), cases.u2.tolist(),
        cases.e.tolist(), strict=True,
    ):
        subs = dict(zip(symbols, values, strict=True))
        v1s.append(float(ex1.subs(subs)))
        v2s.append(float(ex2.subs(subs)))
    return np.array(v1s), np.array(v2s)


def spring_two_body(cases: TwoBodyCases, dt: float) -> Stepped:
    """The contact as a stiff spring with a damper, semi-implicit Euler at a fixed step.

    Overlap ``s = x1 - x2`` (m) pushes the bodies apart with ``F = k s + c ds/dt`` while
    ``s > 0``. For a reduced mass mu the contact is a damped half-oscillation; choosing
    ``omega_d = pi / SPRING_CONTACT_TIME``, damping ratio ``zeta = -ln e / sqrt(pi^2 + ln^2 e)``
    (so that ``exp(-zeta pi / sqrt(1 - zeta^2)) = e``), ``k = mu omega0^2`` and
    ``c = 2 zeta mu omega0`` makes every contact last SPRING_CONTACT_TIME and rebound with e.
    e = 0 needs an infinitely stiff damper: those cases never separate and count as missed.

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
            w1, w2 = closed_form_numpy(
                cases.m1[hit], cases.m2[hit], v1[hit], v2[hit], cases.e[hit]
            )
            v1[hit], v2[hit] = w1, w2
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
