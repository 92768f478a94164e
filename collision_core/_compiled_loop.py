"""The compiled loop of :mod:`collision_core._compiled` (this module imports Numba)."""

from __future__ import annotations

import math
from typing import Any

import numba

from ._law import mass_fractions, rebound
from ._validate import HALVE_ABOVE

__all__ = ["collide_loop"]

_INF = math.inf
# error_model="numpy": a division by zero gives inf or nan as in numpy, no Python exception
# check in the loop (which would keep it from vectorising). No fastmath: IEEE semantics.
_jit = numba.njit(error_model="numpy", cache=True)
_law = _jit(rebound)
_fractions = _jit(mass_fractions)


@_jit
def collide_loop(m1: Any, m2: Any, u1: Any, u2: Any, e: Any, v1: Any, v2: Any) -> bool:
    """``v1, v2`` of every element by the law; True if every element was in the common case
    (positive masses of at most ``2**1022``, finite velocities, ``0 <= e <= 1``).
    """
    ok = True
    for k in range(m1.shape[0]):
        a, b, x, y, r = m1[k], m2[k], u1[k], u2[k], e[k]
        w1, w2 = _fractions(a, b)
        v1[k], v2[k] = _law(w1, w2, x, y, r, 1.0 + r)
        # Every comparison is false for NaN, so a NaN fails as well; & keeps it branch-free.
        ok &= ((a > 0.0) & (b > 0.0) & (a <= HALVE_ABOVE) & (b <= HALVE_ABOVE) & (r >= 0.0)
               & (r <= 1.0) & (abs(x) < _INF) & (abs(y) < _INF))
    return ok
