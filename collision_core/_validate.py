"""Input checks shared by the core.

Every check raises :class:`ValueError` whose message names the parameter, the value received
and what is allowed ("e must be in [0, 1], got 1.2"). Nothing is clamped.

The checks accept Python numbers, :class:`fractions.Fraction`, numpy scalars and numpy arrays
(or anything :func:`numpy.asarray` turns into a numeric array). For arrays every element is
checked and the message shows the first offending element and its index
("m1 must be > 0 (...), got -1.0 at index 2"). Each condition is written as a comparison that
is false for NaN, so NaN is rejected everywhere without a separate test, and Fractions are
compared exactly (they are never converted to float).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, TypeAlias

import numpy as np
import numpy.typing as npt

__all__ = [
    "FloatArray",
    "Real",
    "RealOrArray",
    "arithmetic_kind",
    "as_exact",
    "check_count",
    "check_mass",
    "check_masses_pair",
    "check_nonnegative",
    "check_positive",
    "check_restitution",
    "check_velocity",
    "first_index",
]

Real: TypeAlias = float | Fraction
"""A real scalar: a float (ints are accepted wherever floats are) or an exact Fraction."""
FloatArray: TypeAlias = npt.NDArray[np.float64]
RealOrArray: TypeAlias = float | Fraction | npt.NDArray[np.float64]

_INF = math.inf
#: Two masses up to this add without overflow; above it the weights halve them first (exact).
HALVE_ABOVE = 2.0**1022


def _format(value: object) -> str:
    # numpy 2 reprs scalars as "np.float64(-1.0)"; the message should read "-1.0".
    if isinstance(value, np.generic):
        value = value.item()
    return str(value) if isinstance(value, Fraction) else repr(value)


def _first(mask: Any) -> tuple[int, ...] | None:
    """Index of the first true element of a boolean array, or None."""
    mask_array = np.asarray(mask, dtype=bool)
    if not mask_array.any():
        return None
    flat = int(np.flatnonzero(mask_array)[0])
    return tuple(int(i) for i in np.unravel_index(flat, mask_array.shape))


def _index_text(index: tuple[int, ...]) -> str:
    return f" at index {index[0]}" if len(index) == 1 else f" at index {index}"


def first_index(mask: Any) -> str:
    """' at index i' for the first true element of an array mask; '' for a scalar or none."""
    if np.ndim(mask) == 0:
        return ""
    index = _first(mask)
    return "" if index is None else _index_text(index)


def _first_failure(value: object, ok: Any) -> str | None:
    """Return "got <value>[ at index i]" for the first element where ``ok`` is false, else None.

    ``ok`` is the result of the comparisons on ``value``: a Python bool for scalars, a boolean
    array (possibly broadcast) for arrays.
    """
    if isinstance(ok, bool | np.bool_):
        return None if ok else f"got {_format(value)}"
    index = _first(~np.asarray(ok, dtype=bool))
    if index is None:
        return None
    shown = np.broadcast_to(np.asarray(value), np.shape(ok))[index]
    return f"got {_format(shown)}{_index_text(index)}"


def _as_checkable(name: str, value: object) -> Any:
    """Scalars are compared as they are (exactly for Fractions); sequences become arrays."""
    if isinstance(value, bool):
        raise TypeError(f"{name} must be a real number, got the bool {value!r}")
    if isinstance(value, int | float | Fraction | np.integer | np.floating):
        return value
    if isinstance(value, np.ndarray | list | tuple):
        array = np.asarray(value)
        if array.dtype.kind not in "iuf" and not (
            array.dtype == object and all(isinstance(v, int | float | Fraction) for v in array.flat)
        ):
            raise TypeError(
                f"{name} must be a real number or an array of real numbers, "
                f"got an array of dtype {array.dtype}"
            )
        return array
    raise TypeError(
        f"{name} must be a real number or an array of real numbers, got {type(value).__name__} "
        f"{value!r}"
    )


def _require(name: str, value: object, ok: Any, allowed: str) -> None:
    got = _first_failure(value, ok)
    if got is not None:
        raise ValueError(f"{name} must be {allowed}, {got}")


def check_mass(name: str, m: object, *, allow_inf: bool = True) -> None:
    """Check a mass in kg: ``m > 0`` and not NaN; ``math.inf`` (a fixed wall) only if allowed.

    Raises
    ------
    ValueError
        "m1 must be > 0 (a mass in kg; use math.inf for a fixed wall), got -1.0".
    """
    x = _as_checkable(name, m)
    if allow_inf:
        _require(name, m, x > 0, "> 0 (a mass in kg; use math.inf for a fixed wall)")
    else:
        _require(name, m, (x > 0) & (x < _INF), "finite and > 0 (a mass in kg)")


def check_masses_pair(m1: object, m2: object) -> None:
    """Check that ``m1`` and ``m2`` are not both infinite (elementwise, with broadcasting).

    Two fixed walls never move, so a collision between them has no defined outcome.
    """
    both = (_as_checkable("m1", m1) == _INF) & (_as_checkable("m2", m2) == _INF)
    if np.any(both):
        raise ValueError(
            "m1 and m2 cannot both be infinite (two fixed walls have no collision; "
            f"make one of them finite), got m1=inf, m2=inf{first_index(both)}"
        )


def check_velocity(name: str, u: object) -> None:
    """Check a velocity in m/s: finite (not NaN, not +-inf)."""
    x = _as_checkable(name, u)
    _require(name, u, (x > -_INF) & (x < _INF), "finite (a velocity in m/s)")


def check_restitution(name: str, e: object) -> None:
    """Check a coefficient of restitution: ``0 <= e <= 1`` (0 sticks, 1 is elastic)."""
    x = _as_checkable(name, e)
    _require(name, e, (x >= 0) & (x <= 1), "in [0, 1]")


def check_positive(name: str, x: object, *, what: str = "", allow_inf: bool = False) -> None:
    """Check ``x > 0`` (and finite unless ``allow_inf``); ``what`` describes it ("a height in m").

    "h must be > 0 (a height in m), got 0.0".
    """
    value = _as_checkable(name, x)
    ok = value > 0 if allow_inf else (value > 0) & (value < _INF)
    bound = "> 0" if allow_inf else "finite and > 0"
    _require(name, x, ok, f"{bound} ({what})" if what else bound)


def check_nonnegative(name: str, x: object, *, what: str = "") -> None:
    """Check ``0 <= x < inf``; ``what`` describes it ("a time in s")."""
    value = _as_checkable(name, x)
    ok = (value >= 0) & (value < _INF)
    _require(name, x, ok, f"finite and >= 0 ({what})" if what else "finite and >= 0")


def check_count(name: str, n: object, *, minimum: int = 0) -> None:
    """Check an integer count ``n >= minimum`` (bools and floats such as 3.0 are refused)."""
    if isinstance(n, bool) or not isinstance(n, int | np.integer):
        raise TypeError(f"{name} must be an integer >= {minimum}, got {type(n).__name__} {n!r}")
    if n < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {n}")


def arithmetic_kind(*values: object) -> str:
    """How a core function computes on these inputs: ``"array"``, ``"exact"`` or ``"float"``.

    Any numpy array, list or tuple makes the computation vectorised in float64 ("array");
    otherwise any :class:`~fractions.Fraction` makes it exact ("exact": every float input is
    converted exactly, since a float is a binary rational); otherwise it is plain float
    arithmetic ("float"). The three paths perform the same operations in the same order, so the
    array path returns, element by element, the same bits as the float path.
    """
    if any(isinstance(v, np.ndarray | list | tuple) for v in values):
        return "array"
    if any(isinstance(v, Fraction) for v in values):
        return "exact"
    return "float"


def as_exact(value: object) -> Fraction:
    """The exact rational value of a finite real scalar (a float is a binary rational)."""
    if isinstance(value, Fraction):
        return value
    if isinstance(value, int | np.integer):
        return Fraction(int(value))
    if isinstance(value, float | np.floating):
        return Fraction(float(value))
    raise TypeError(f"expected a real number, got {type(value).__name__} {value!r}")
