"""Products and quotients formed on mantissas, rescaled once: no intermediate leaves the range.

Why: a formula such as ``m (u1 - u2)^2 / 2`` can have an intermediate outside the float range
while its result is an ordinary number: the square of a speed of 1e-170 m/s underflows to 0
although a mass of 1e300 kg brings the product back to 1e-40 J, and ``u1 - u2`` overflows for
speeds near 1.8e308 m/s although a tiny mass makes the impulse small. Computed naively such
inputs give 0, ``inf``, ``inf/inf = nan`` or a ``ZeroDivisionError``.

How: every factor is split as ``x = m 2^k`` with ``m`` in [0.5, 1) (``frexp``), the formula is
evaluated on the mantissas, whose products and quotients stay within a few powers of two of 1,
and the result is rescaled once by ``2^(sum of k)`` (``ldexp``). Multiplying by a power of two
is exact, and rounding commutes with it while numbers are normal: ``x * y`` and
``(x 2^-a) * (y 2^-b)`` have the same significand. So the scaled evaluation returns *the same
bits* as the plain formula whenever the plain formula's intermediates are all normal floats,
and the correctly scaled answer when they are not. Only the final ``ldexp`` can then over- or
underflow, and only when the result itself lies outside the normal range: it is ``+-inf`` beyond
the largest float and gradual underflow below the smallest normal one (accurate to the
subnormal spacing ``2^-1074``, not relatively).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["ldexp", "split", "split_common"]


def split(kind: str, x: Any) -> tuple[Any, Any]:
    """``(m, k)`` with ``x = m 2^k`` and ``0.5 <= |m| < 1`` (``(0, 0)`` for 0), for floats or
    float64 arrays (``kind`` as :func:`collision_core._validate.arithmetic_kind`)."""
    if kind == "array":
        return np.frexp(x)
    return math.frexp(x)


def split_common(kind: str, *values: Any) -> tuple[list[Any], Any]:
    """``values`` divided by one power of two ``2^k`` (exactly), with ``k`` the exponent of the
    largest ``|value|``, so that the largest lies in [0.5, 1); returns the scaled values and ``k``.

    Used for quantities that enter a formula together (velocities that are subtracted): their
    difference is then formed without overflow, with the bits of the unscaled difference. A
    value more than ``2^1022`` times smaller than the largest becomes subnormal, losing bits
    that are below the rounding of anything it is added to.
    """
    if kind == "array":
        largest = np.abs(values[0])
        for v in values[1:]:
            largest = np.maximum(largest, np.abs(v))
        _, k = np.frexp(largest)
        with np.errstate(under="ignore"):
            return [np.ldexp(v, -k) for v in values], k
    k = math.frexp(max(abs(v) for v in values))[1]
    return [math.ldexp(v, -k) for v in values], k


def ldexp(kind: str, m: Any, k: Any) -> Any:
    """``m 2^k``: ``+-inf`` beyond the float range (no exception, no warning), gradual underflow
    below it."""
    if kind == "array":
        with np.errstate(over="ignore", under="ignore"):
            return np.ldexp(m, k)
    try:
        return math.ldexp(m, k)
    except OverflowError:
        return math.copysign(math.inf, m)
