"""The two benchmark problems and their exact answers.

(a) Random two-body collisions: mass ratios m2/m1 from 1e-6 to 1e6 (log-uniform), any
    restitution e in [0, 1] (with e = 0 and e = 1 exactly in a few cases each), bodies
    approaching with u1 > u2. Each case also has a gap, so that the methods that step time
    have a collision to find: the bodies touch at ``t_contact`` (s).
(b) A ball dropped from h = 1 m on a floor with e = 0.77 and g = 9.8 m/s^2 (the module's
    value): the times of its first 20 impacts and the apex heights after them.

The exact answers use :class:`fractions.Fraction` on the float inputs (every float is a
rational number, so the reference has no rounding at all) and, for the bounce times, the
square root ``t0 = sqrt(2 h / g)`` to 40 digits by integer square root. Every float result is
compared with these.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "BOUNCE_E",
    "BOUNCE_G",
    "BOUNCE_H",
    "BOUNCE_N",
    "BounceExact",
    "TwoBodyCases",
    "bounce_exact",
    "exact_velocities",
    "two_body_cases",
    "velocity_errors",
]

#: Problem (b), as exact decimals: the float inputs are the nearest doubles to these.
BOUNCE_H = Fraction(1)
BOUNCE_E = Fraction(77, 100)
BOUNCE_G = Fraction(98, 10)
BOUNCE_N = 20

#: Problem (a): log10 of the mass ratio range, speeds (m/s) and the contact-time window (s).
MASS_RATIO_DECADES = 6.0
SPEED_MAX = 10.0
CONTACT_TIME_RANGE = (0.05, 0.95)
#: Fraction of cases set to exactly e = 0 and to exactly e = 1 (the ends of the range).
END_RESTITUTION_SHARE = 0.01

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class TwoBodyCases:
    """Problem (a): arrays of one length, body 1 on the left, approaching body 2."""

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
    """Draw ``n`` cases of problem (a) with a fixed seed (the same cases on every run)."""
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


def exact_velocities(cases: TwoBodyCases) -> tuple[list[Fraction], list[Fraction]]:
    """Exact velocities after each collision, from the float inputs taken as rationals.

    v_cm = (m1 u1 + m2 u2) / (m1 + m2), v1 = (1 + e) v_cm - e u1, v2 = (1 + e) v_cm - e u2
    (momentum conservation and Newton's restitution law, PHYSICS_NOTES.md).
    """
    v1s: list[Fraction] = []
    v2s: list[Fraction] = []
    for m1, m2, u1, u2, e in zip(
        cases.m1.tolist(), cases.m2.tolist(), cases.u1.tolist(), cases.u2.tolist(),
        cases.e.tolist(), strict=True,
    ):
        fm1, fm2, fu1, fu2, fe = map(Fraction, (m1, m2, u1, u2, e))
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


def _sqrt_fraction(x: Fraction, digits: int = 40) -> Fraction:
    """sqrt(x) to ``digits`` decimal digits (rounded down), as an exact rational."""
    scale = 10 ** (2 * digits)
    return Fraction(math.isqrt(x.numerator * scale // x.denominator), 10**digits)


@dataclass(frozen=True)
class BounceExact:
    """Problem (b), exact: impact times T_1..T_n (s) and apex heights after them (m).

    T_1 = t0 = sqrt(2 h / g) and T_(k+1) = T_k + 2 e^k t0 (each flight after bounce k lasts
    2 e^k t0); the apex after bounce k is e^(2k) h. ``t_rest`` = t0 (1 + e) / (1 - e) is when
    the infinitely many bounces end (PHYSICS_NOTES.md).
    """

    impact_times: tuple[Fraction, ...]
    apex_heights: tuple[Fraction, ...]
    t0: Fraction
    t_rest: Fraction

    @property
    def n(self) -> int:
        return len(self.impact_times)

    def next_impact(self) -> Fraction:
        """T_(n+1): the first impact after the ones listed."""
        return self.impact_times[-1] + 2 * BOUNCE_E**self.n * self.t0


def bounce_exact(n: int = BOUNCE_N) -> BounceExact:
    """The exact answer of problem (b) for its first ``n`` bounces."""
    if n < 1:
        raise ValueError(f"n must be >= 1, got {n}")
    t0 = _sqrt_fraction(2 * BOUNCE_H / BOUNCE_G)
    times = [t0]
    for k in range(1, n):
        times.append(times[-1] + 2 * BOUNCE_E**k * t0)
    heights = tuple(BOUNCE_E ** (2 * k) * BOUNCE_H for k in range(1, n + 1))
    return BounceExact(tuple(times), heights, t0, t0 * (1 + BOUNCE_E) / (1 - BOUNCE_E))
