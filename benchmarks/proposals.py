"""The alternative considered for ``collision_core.collide`` on large arrays, kept for comparison.

Not used by the lessons. ``collide`` adopted the second idea below (blocking, in
:mod:`collision_core._blocked`) but not the first: at ``e = 0`` the impulse form gives the two
bodies velocities that differ by a rounding (in about half of 10^5 random cases), so bodies that
must move on together drift apart, while the centre-of-mass form gives both the same bits. The
benchmark shows what the impulse form would still buy. The two ideas:

1. The impulse form: with ``d = u1 - u2``, ``s = m1 + m2`` and ``q = (1 + e) d / s``,
   ``v1 = u1 - m2 q`` and ``v2 = u2 + m1 q`` (the impulse ``J = mu (1 + e) d`` shared out).
   Nine array operations instead of about twenty; the error stays within a few units in the
   last place of ``|u1| + |u2|`` (checked against Fraction in tests/benchmarks).
2. Blocking: the arrays are processed in slices of BLOCK elements, with scratch buffers reused,
   so the temporaries live in the L2 cache instead of making round trips to memory, and the
   input checks become min/max reductions on each slice while it is in cache.

Infinite masses (walls), masses near the top of the float range and invalid inputs take the
core's own path, which handles them (and words the errors).
"""

from __future__ import annotations

import numpy as np

from benchmarks.problems import FloatArray, TwoBodyCases

__all__ = ["BLOCK", "collide_blocked", "collide_blocked_cases"]

#: Elements per slice: 10 arrays of 8 KiB-element slices (640 KiB) fit the 2 MiB L2 cache.
BLOCK = 8192
#: Masses below this cannot overflow m1 + m2 (the largest float is about 1.8e308).
_MASS_SAFE = 2.0**1020


def collide_blocked(
    m1: FloatArray, m2: FloatArray, u1: FloatArray, u2: FloatArray, e: FloatArray,
    *, block: int = BLOCK,
) -> tuple[FloatArray, FloatArray]:
    """Velocities after collisions (m/s), the contract of ``collision_core.collide`` on 1-D
    float64 arrays of one length: ``v1 = u1 - m2 q``, ``v2 = u2 + m1 q`` with
    ``q = (1 + e)(u1 - u2)/(m1 + m2)``.
    """
    arrays = [np.ascontiguousarray(a, dtype=np.float64) for a in (m1, m2, u1, u2, e)]
    n = arrays[0].size
    if any(a.shape != (n,) for a in arrays):
        return _core(*arrays)
    a1, a2, b1, b2, ee = arrays
    v1, v2 = np.empty(n), np.empty(n)
    s_buf, q_buf, d_buf = np.empty(block), np.empty(block), np.empty(block)
    for lo in range(0, n, block):
        hi = min(lo + block, n)
        k = hi - lo
        x1, x2, y1, y2, r = a1[lo:hi], a2[lo:hi], b1[lo:hi], b2[lo:hi], ee[lo:hi]
        s, q, d = s_buf[:k], q_buf[:k], d_buf[:k]
        o1, o2 = v1[lo:hi], v2[lo:hi]
        np.add(x1, x2, out=s)
        np.subtract(y1, y2, out=d)
        # Comparisons false for NaN, so NaN inputs fail here too; then the core decides.
        if not (
            x1.min() > 0.0 and x2.min() > 0.0 and s.max() < _MASS_SAFE
            and -np.inf < d.min() and d.max() < np.inf
            and r.min() >= 0.0 and r.max() <= 1.0
        ):
            o1[:], o2[:] = _core(x1, x2, y1, y2, r)
            continue
        np.add(r, 1.0, out=q)
        np.multiply(q, d, out=q)
        np.divide(q, s, out=q)
        np.multiply(x2, q, out=o1)
        np.subtract(y1, o1, out=o1)
        np.multiply(x1, q, out=o2)
        np.add(y2, o2, out=o2)
    return v1, v2


def _core(*arrays: FloatArray) -> tuple[FloatArray, FloatArray]:
    from collision_core import collide

    v1, v2 = collide(*arrays)
    return np.asarray(v1), np.asarray(v2)


def collide_blocked_cases(cases: TwoBodyCases) -> tuple[FloatArray, FloatArray]:
    return collide_blocked(cases.m1, cases.m2, cases.u1, cases.u2, cases.e)
