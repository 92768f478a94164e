"""A ball dropped onto a fixed floor: rebound heights, bounce times and their sums.

The ball is released from rest at height ``h`` (m) at ``t = 0`` under gravity ``g`` (m/s^2)
and meets a floor of infinite mass with coefficient of restitution ``e``. Each impact
multiplies the speed by ``e`` (the floor keeps its velocity, 0: see :func:`collide`), so with
``t0 = sqrt(2 h/g)`` and ``v0 = sqrt(2 g h)``:

- the k-th impact happens at ``T_k = t0 (1 + 2 e + 2 e^2 + ... + 2 e^(k-1))``,
- the ball leaves it at ``e^k v0`` and rises to ``h_k = e^(2k) h`` (module, section 10),
- all bounces together take ``t0 (1 + e)/(1 - e)`` and ``h (1 + e^2)/(1 - e^2)`` of path.

Powers ``e^k`` come from ``numpy.power`` (within one unit in the last place at any ``k``,
measured), and each quantity is one or two roundings from them, so every value is within a
few units in the last place of the exact one while it is a normal float, at any bounce
number; below the float range it goes quietly (no warning, no NaN) to 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction
from typing import Any, overload

import numpy as np

from ._scaled import ldexp, split
from ._validate import (
    FloatArray,
    RealOrArray,
    arithmetic_kind,
    as_exact,
    check_count,
    check_nonnegative,
    check_positive,
    check_restitution,
    first_index,
)

__all__ = [
    "BounceSchedule",
    "bounce_schedule",
    "bounce_totals",
    "landing_speed",
    "rebound_height",
    "restitution_from_heights",
]

_TINY = float(np.finfo(np.float64).tiny)  # smallest normal float: below it precision thins out
_LOG_TINY = math.log(_TINY)
_ZERO_BELOW_LOG = 1080 * math.log(2)  # e^k < 2**-1080 rounds to 0 (smallest float: 2**-1074)


def _check_drop(h: object, g: object) -> None:
    check_positive("h", h, what="a drop height in m")
    check_positive("g", g, what="a gravitational acceleration in m/s^2")


def _first_fall(h: float, g: float) -> tuple[float, float]:
    """``(t0, v0) = (sqrt(2 h/g), sqrt(2 g h))``: time and speed of the first fall."""
    t0 = math.sqrt(2 * h / g)
    v0 = math.sqrt(2 * g * h)
    if not (math.isfinite(t0) and math.isfinite(v0)):
        raise ValueError(
            "h and g must give a fall time sqrt(2 h/g) and a speed sqrt(2 g h) within the float "
            f"range, got h={h!r}, g={g!r} (t0={t0!r}, v0={v0!r})"
        )
    return t0, v0


def _require_scalar(name: str, value: Any) -> None:
    if np.ndim(value) != 0:
        raise TypeError(
            f"{name} must be a single number here, got an array of shape {np.shape(value)}"
        )


def _powers(e: Any, k: Any) -> FloatArray:
    """``e^k`` for ``0 <= e <= 1`` and exponents ``k >= 0``, going quietly to 0 on underflow."""
    with np.errstate(under="ignore"):
        return np.asarray(np.power(e, k), dtype=np.float64)


def _schedule_powers(e: float, k: FloatArray) -> FloatArray:
    """``e^k`` for the increasing bounce numbers ``k``, computed only where it is not yet 0.

    Beyond ``k = 1080 ln 2/|ln e|`` the exact power is below ``2**-1080``, which rounds to 0;
    skipping those entries avoids slow subnormal arithmetic in long schedules.
    """
    if not 0.0 < e < 1.0:
        return _powers(e, k)
    last = math.ceil(_ZERO_BELOW_LOG / -math.log(e))
    count = int(np.searchsorted(k, last, side="right"))
    power = np.zeros_like(k)
    power[:count] = _powers(e, k[:count])
    return power


def _height_after(h: Any, power: Any) -> FloatArray:
    """``h e^(2n)`` from ``power = e^n`` as ``(h e^n) e^n``.

    Multiplying by ``h`` first keeps the intermediate at least as large as the result, so
    nothing underflows while the result is a normal float; ``e = 1`` or ``n = 0`` give ``h``
    exactly.
    """
    with np.errstate(under="ignore"):
        return np.asarray((h * power) * power, dtype=np.float64)


def _speeds_after(v0: float, e: float, k: FloatArray, power: FloatArray) -> FloatArray:
    """``v0 e^k`` from ``power = e^k``, kept accurate where ``e^k`` has underflowed.

    Below the normal range ``e^k`` has lost significant bits although ``v0 e^k`` may still be
    a normal float (``v0 > 1``); there, and only there, it is formed as
    ``(sqrt(v0) e^(k/2))^2``, whose factors are normal.
    """
    with np.errstate(under="ignore"):
        speeds = v0 * power
        if v0 > 1.0 and 0.0 < e < 1.0:
            # log of the result against log of the smallest normal float, with a margin of 1.
            band = (power < _TINY) & (k * math.log(e) + math.log(v0) > _LOG_TINY - 1.0)
            if band.any():
                speeds[band] = (math.sqrt(v0) * np.power(e, k[band] / 2)) ** 2
    return np.asarray(speeds, dtype=np.float64)


@overload
def landing_speed(h: float, g: float) -> float: ...
@overload
def landing_speed(h: RealOrArray, g: RealOrArray) -> RealOrArray: ...
def landing_speed(h: Any, g: Any) -> Any:
    """Speed in m/s of a body dropped from rest through height ``h``: ``v0 = sqrt(2 g h)``.

    From energy conservation ``m g h = m v0^2 / 2``. The module's jumper: 5 m at g = 10 m/s^2
    gives 10 m/s. ``2 g h`` is formed on mantissas (:func:`_sqrt_scaled`), so it cannot
    overflow while the speed itself is a float.
    """
    _check_drop(h, g)
    kind = "array" if arithmetic_kind(h, g) == "array" else "float"
    if kind == "array":
        h, g = np.asarray(h, dtype=np.float64), np.asarray(g, dtype=np.float64)
    else:
        h, g = float(h), float(g)
    gm, kg = split(kind, g)
    hm, kh = split(kind, h)
    return _sqrt_scaled(kind, 2 * gm * hm, kg + kh)


@overload
def restitution_from_heights(h: float, h_rebound: float) -> float: ...
@overload
def restitution_from_heights(h: RealOrArray, h_rebound: RealOrArray) -> RealOrArray: ...
def restitution_from_heights(h: Any, h_rebound: Any) -> Any:
    """Coefficient of restitution of a ball dropped from ``h`` that rebounds to ``h_rebound``.

    ``e = sqrt(h_rebound/h)``: the speeds just before and after the impact are ``sqrt(2 g h)``
    and ``sqrt(2 g h_rebound)`` and the floor does not move (module, section 10). The module's
    100 cm to 60 cm gives ``e = sqrt(0.6) = 0.7746``. The ratio is formed on mantissas
    (:func:`_sqrt_scaled`): heights 1e-300 m and 1e100 m give 1e-200, not 0.

    Raises
    ------
    ValueError
        If ``h <= 0``, ``h_rebound < 0``, or ``h_rebound > h`` (a ball dropped onto a fixed floor
        cannot gain energy, so it cannot rise above where it started).
    """
    check_positive("h", h, what="a drop height in m")
    check_nonnegative("h_rebound", h_rebound, what="a rebound height in m")
    kind = arithmetic_kind(h, h_rebound)
    if kind == "array":
        h_array = np.asarray(h, dtype=np.float64)
        rebound_array = np.asarray(h_rebound, dtype=np.float64)
        above = rebound_array > h_array
        if np.any(above):
            index = np.unravel_index(int(np.flatnonzero(above)[0]), above.shape)
            raise ValueError(
                "h_rebound must be <= h (a ball cannot rebound above its drop height), got "
                f"h_rebound={float(np.broadcast_to(rebound_array, above.shape)[index])!r} with "
                f"h={float(np.broadcast_to(h_array, above.shape)[index])!r}{first_index(above)}"
            )
        rm, kr = split(kind, rebound_array)
        hm, kh = split(kind, h_array)
        return _sqrt_scaled(kind, rm / hm, kr - kh)
    if h_rebound > h:
        raise ValueError(
            "h_rebound must be <= h (a ball cannot rebound above its drop height), got "
            f"h_rebound={h_rebound} with h={h}"
        )
    if kind == "exact":
        ratio = as_exact(h_rebound) / as_exact(h)
        # A power of four out first, so that the float conversion cannot underflow.
        shift = (ratio.numerator.bit_length() - ratio.denominator.bit_length()) & ~1
        return _sqrt_scaled("float", float(ratio / Fraction(2) ** shift), shift)
    rm, kr = split("float", float(h_rebound))
    hm, kh = split("float", float(h))
    return _sqrt_scaled("float", rm / hm, kr - kh)


def _sqrt_scaled(kind: str, m: Any, k: Any) -> Any:
    """``sqrt(m 2^k)`` as ``sqrt(m') 2^(k'/2)`` with ``k'`` even: square roots commute exactly
    with powers of four, so this has the bits of ``sqrt`` of the product whenever that product
    is a normal float, and no overflow or underflow of it when it is not (:mod:`._scaled`)."""
    odd = k % 2
    return ldexp(kind, (np.sqrt if kind == "array" else math.sqrt)(m * (1 + odd)), (k - odd) // 2)


@overload
def rebound_height(h: float, e: float, n: int = ...) -> float: ...
@overload
def rebound_height(h: RealOrArray, e: RealOrArray, n: Any = ...) -> RealOrArray: ...
def rebound_height(h: Any, e: Any, n: Any = 1) -> Any:
    """Height in m of the n-th rebound of a ball dropped from ``h``: ``h_n = e^(2n) h``.

    Each rebound speed is ``e`` times the impact speed and heights go as speed squared, so each
    rebound reaches ``e^2`` of the one before. ``n = 0`` gives ``h``. Exact Fractions in give an
    exact Fraction; otherwise float64 to within two units in the last place while the result is a
    normal float, and 0 (not NaN, no warning) once it underflows.

    Parameters
    ----------
    h : drop height in m, > 0.
    e : coefficient of restitution with the floor, in [0, 1].
    n : number of the rebound, an integer >= 0 (or an integer array).
    """
    check_positive("h", h, what="a drop height in m")
    check_restitution("e", e)
    if isinstance(n, np.ndarray | list | tuple):
        n_array = np.asarray(n)
        if n_array.dtype.kind not in "iu":
            raise TypeError(f"n must be an integer or an integer array, got dtype {n_array.dtype}")
        if np.any(n_array < 0):
            index = first_index(n_array < 0)
            bad = int(n_array.flat[int(np.flatnonzero(n_array < 0)[0])])
            raise ValueError(f"n must be an integer >= 0, got {bad}{index}")
    else:
        check_count("n", n)
    kind = arithmetic_kind(h, e, n)
    if kind == "exact":
        return as_exact(e) ** (2 * int(n)) * as_exact(h)
    power = _powers(np.asarray(e, dtype=np.float64), np.asarray(n, dtype=np.float64))
    heights = _height_after(np.asarray(h, dtype=np.float64), power)
    return heights if kind == "array" else float(heights)


@dataclass(frozen=True)
class BounceSchedule:
    """Impacts and flights of the first ``n`` bounces of a ball dropped onto a fixed floor.

    Index ``i`` of every array describes bounce ``k = i + 1``: the k-th impact with the floor and
    the flight that follows it. Times in s from the release at rest (``t = 0``, height ``h``),
    speeds in m/s, heights in m above the floor.

    Attributes
    ----------
    h, e, g : drop height (m), coefficient of restitution, gravitational acceleration (m/s^2).
    impact_times : ``T_k = t0 (1 + 2 e (1 - e^(k-1))/(1 - e))``; ``t0 (2k - 1)`` for ``e = 1``.
    impact_speeds : speed just before impact k, ``e^(k-1) v0``.
    rebound_speeds : speed just after impact k, ``e^k v0``.
    apex_times : top of the flight after impact k, ``T_k + e^k t0``.
    apex_heights : height of that top, ``e^(2k) h``.

    With ``e = 0`` the ball stops at its first impact: every later entry is that rest state
    (time ``t0``, speed 0, height 0). The arrays are read-only.
    """

    h: float
    e: float
    g: float
    impact_times: FloatArray
    impact_speeds: FloatArray
    rebound_speeds: FloatArray
    apex_times: FloatArray
    apex_heights: FloatArray

    def __post_init__(self) -> None:
        _check_drop(self.h, self.g)
        check_restitution("e", self.e)
        shapes = {
            name: np.shape(getattr(self, name))
            for name in (
                "impact_times",
                "impact_speeds",
                "rebound_speeds",
                "apex_times",
                "apex_heights",
            )
        }
        if len(set(shapes.values())) != 1 or len(next(iter(shapes.values()))) != 1:
            raise ValueError(f"the schedule's arrays must be 1-D and of one length, got {shapes}")
        for name in shapes:
            array = getattr(self, name)
            if not isinstance(array, np.ndarray) or array.dtype != np.float64:
                raise TypeError(f"{name} must be a float64 numpy array, got {type(array).__name__}")
            array.flags.writeable = False

    @property
    def n(self) -> int:
        """Number of bounces listed."""
        return len(self.impact_times)

    @property
    def t0(self) -> float:
        """Time of the first fall, ``sqrt(2 h/g)`` in s."""
        return math.sqrt(2 * self.h / self.g)

    @property
    def v0(self) -> float:
        """Speed at the first impact, ``sqrt(2 g h)`` in m/s."""
        return math.sqrt(2 * self.g * self.h)


def _geometric_sum(e: float, m: FloatArray) -> FloatArray:
    """``1 + e + ... + e^(m-1) = (1 - e^m)/(1 - e)`` for ``0 < e < 1``, without cancellation.

    ``1 - e^m = -expm1(m log e)`` keeps full relative precision when ``e^m`` is close to 1
    (``e`` near 1 or few bounces), where ``1 - e**m`` would lose most of its digits.
    """
    return np.asarray(-np.expm1(m * math.log(e)) / (1.0 - e), dtype=np.float64)


def bounce_schedule(h: float, e: float, g: float, n: int) -> BounceSchedule:
    """The first ``n`` bounces of a ball dropped from rest at height ``h`` onto a fixed floor.

    Every entry is a closed form in the bounce number (no stepping, no loop), accurate to a few
    units in the last place for any ``n``: the returned arrays for ``n = 10**6`` stay within
    1e-12 relative of the exact values until they underflow to 0 (tested against an
    exact-arithmetic oracle). See :class:`BounceSchedule` for the indexing and the formulas.

    Parameters
    ----------
    h : drop height in m, > 0.
    e : coefficient of restitution with the floor, in [0, 1].
    g : gravitational acceleration in m/s^2, > 0 (the module uses 10 and 9.8).
    n : number of bounces, an integer >= 0.
    """
    for name, value in (("h", h), ("e", e), ("g", g)):
        _require_scalar(name, value)
    _check_drop(h, g)
    check_restitution("e", e)
    check_count("n", n)
    h, e, g = float(h), float(e), float(g)
    t0, v0 = _first_fall(h, g)
    k = np.arange(1, n + 1, dtype=np.float64)
    if e == 1.0:
        impact_times = t0 * (2 * k - 1)
    elif e == 0.0:
        impact_times = np.full(n, t0)
    else:
        impact_times = t0 * (1 + 2 * e * _geometric_sum(e, k - 1))
    power = _schedule_powers(e, k)
    rebound_speeds = _speeds_after(v0, e, k, power)
    # The flight between two impacts is symmetric: the ball meets the floor again at the speed
    # it left with.
    impact_speeds = np.concatenate(([v0], rebound_speeds[:-1])) if n else np.empty(0)
    with np.errstate(under="ignore"):
        apex_times = impact_times + t0 * power
    return BounceSchedule(
        h=h,
        e=e,
        g=g,
        impact_times=impact_times,
        impact_speeds=impact_speeds,
        rebound_speeds=rebound_speeds,
        apex_times=apex_times,
        apex_heights=_height_after(h, power),
    )


def bounce_totals(h: float, e: float, g: float) -> tuple[float, float]:
    """Time to come to rest (s) and total path (m) of a ball dropped from ``h`` onto a floor.

    .. math::

        T = t_0 \\frac{1 + e}{1 - e},\\qquad s = h \\frac{1 + e^2}{1 - e^2},\\qquad
        t_0 = \\sqrt{2 h / g}

    The sums of the geometric series of flight times ``2 e^k t0`` and paths ``2 e^(2k) h``:
    finite although there are infinitely many bounces. ``1 - e^2`` is formed as
    ``(1 - e)(1 + e)``. For ``e = 1`` the ball never stops and the result is ``(inf, inf)``;
    for ``e = 0`` it is ``(t0, h)``.
    """
    for name, value in (("h", h), ("e", e), ("g", g)):
        _require_scalar(name, value)
    _check_drop(h, g)
    check_restitution("e", e)
    h, e, g = float(h), float(e), float(g)
    t0, _ = _first_fall(h, g)
    if e == 1.0:
        return math.inf, math.inf
    return t0 * (1 + e) / (1 - e), h * (1 + e * e) / ((1 - e) * (1 + e))
