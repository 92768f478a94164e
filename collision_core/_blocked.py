"""``collide`` on large arrays, evaluated in cache-sized blocks with the same float operations.

Why: the straightforward array path makes about fifty passes over memory (each numpy operation
reads its inputs and writes a fresh temporary) and the input checks add more, so on 10^6 cases
it ran at about 11 times the cost of just reading the five inputs and writing the two outputs.
Here the arrays are cut into slices of ``block`` elements; every operation on a slice writes
into scratch buffers that stay in the L2 cache, so main memory sees each input once and each
output once. The checks become min/max reductions on each slice while it is in cache.

The arithmetic is the centre-of-mass form of :func:`collision_core.collide`, operation for
operation (``s = m1 + m2``, ``w_i = m_i / s``, ``v_cm = w1 u1 + w2 u2``,
``v_i = (1 + e) v_cm - e u_i``), so every element has the bits the scalar path gives. A slice
that holds a wall (an infinite mass) or a mass above ``2**1022`` is handed to the general
array path, which treats those cases; a slice whose values fail a check makes the general
validation run on the whole inputs, so an error names the same parameter, value and index as
it would without blocking. (The impulse form ``v1 = u1 - m2 q`` would need fewer operations,
but at ``e = 0`` it gives the two bodies velocities that differ by a rounding, so bodies that
should stick drift apart: not adopted.)
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ._validate import HALVE_ABOVE, FloatArray

__all__ = ["BLOCK", "MIN_BLOCKED_SIZE", "collide_blocked"]

#: Elements per slice: 10 arrays of 16 Ki float64 elements (1.3 MiB) fit a 2-4 MiB L2 cache,
#: and slices this long keep numpy's per-call overhead (about 1 us per operation) small.
BLOCK = 16_384
#: Arrays shorter than this gain nothing from blocking and take the general array path.
MIN_BLOCKED_SIZE = 2 * BLOCK

#: The general array path for one block (no checks): ``(m1, m2, u1, u2, e) -> (v1, v2)``.
GeneralPath = Callable[[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray],
                       tuple[FloatArray, FloatArray]]


def _flat_operands(
    values: tuple[Any, ...], min_size: int
) -> tuple[tuple[int, ...], list[FloatArray]] | None:
    """The inputs as 1-D float64 views of one length, or None when blocking does not apply.

    Blocking applies to float64 arrays that are C-contiguous with the full broadcast shape;
    size-1 inputs (an ``e`` given as a number, say) are broadcast as zero-stride views. Other
    inputs (lists, ints, Fractions, strided or partly broadcast arrays) take the general path.
    """
    if not any(isinstance(v, np.ndarray) for v in values):
        return None
    arrays = []
    for v in values:
        if isinstance(v, float):
            v = np.float64(v)
        if not isinstance(v, np.ndarray | np.float64) or np.asarray(v).dtype != np.float64:
            return None
        arrays.append(np.asarray(v))
    try:
        shape = np.broadcast_shapes(*(a.shape for a in arrays))
    except ValueError:
        return None  # the general path words the error
    n = int(np.prod(shape))
    if n < min_size:
        return None
    flat = []
    for a in arrays:
        if a.size == 1:
            flat.append(np.broadcast_to(a.reshape(()), (n,)))
        elif a.shape == shape and a.flags.c_contiguous:
            flat.append(a.reshape(-1))
        else:
            return None
    return shape, flat


def collide_blocked(
    m1: Any, m2: Any, u1: Any, u2: Any, e: Any,
    *,
    general: GeneralPath,
    validate: Callable[[Any, Any, Any, Any, Any], None],
    block: int = BLOCK,
    min_size: int = MIN_BLOCKED_SIZE,
) -> tuple[FloatArray, FloatArray] | None:
    """``collide(m1, m2, u1, u2, e)`` evaluated block by block, or None if it does not apply.

    Parameters
    ----------
    m1, m2, u1, u2, e
        As for :func:`collision_core.collide` (kg, m/s, dimensionless), not yet checked.
    general
        The general array path for one block, used for blocks holding walls or huge masses.
    validate
        The full input checks of ``collide``, called (at most once) on the inputs as given
        when a block fails the cheap checks: it raises the error ``collide`` would raise, or
        returns when the inputs are valid after all (walls, huge masses, or results that
        overflow honestly).
    block, min_size
        Elements per block, and the smallest total size blocked (the tests use tiny values).

    Returns
    -------
    (v1, v2) or None
        Velocities after the collisions (m/s), float64 arrays of the broadcast shape, the
        scalar path's bits element by element; None when the inputs are not arrays this path
        takes (then the caller runs the general path).
    """
    if block < 1:
        raise ValueError(f"block must be >= 1, got {block}")
    operands = _flat_operands((m1, m2, u1, u2, e), min_size)
    if operands is None:
        return None
    shape, (a1, a2, b1, b2, ee) = operands
    n = a1.size
    v1 = np.empty(n)
    v2 = np.empty(n)
    s_buf, w_buf, t_buf = np.empty(block), np.empty(block), np.empty(block)
    validated = False
    # A subnormal or zero product is the correct rounding. NaN from valid inputs cannot arise
    # (v_cm is a weighted mean, and only (1 + e) v_cm can overflow, to inf minus a finite
    # number); it comes from a non-finite input, which the full checks then report.
    with np.errstate(under="ignore", invalid="ignore"):
        for lo in range(0, n, block):
            hi = min(lo + block, n)
            x1, x2, y1, y2, r = a1[lo:hi], a2[lo:hi], b1[lo:hi], b2[lo:hi], ee[lo:hi]
            o1, o2 = v1[lo:hi], v2[lo:hi]
            s, w, t = s_buf[: hi - lo], w_buf[: hi - lo], t_buf[: hi - lo]
            with np.errstate(over="ignore"):  # m1 + m2 = inf sends the block to the general path
                np.add(x1, x2, out=s)
            # Every comparison is false for NaN, so a NaN fails here as well.
            if not (x1.min() > 0.0 and x2.min() > 0.0 and s.max() <= HALVE_ABOVE
                    and r.min() >= 0.0 and r.max() <= 1.0):
                if not validated:
                    validate(m1, m2, u1, u2, e)
                    validated = True
                o1[:], o2[:] = general(x1, x2, y1, y2, r)
                continue
            np.divide(x1, s, out=w)
            np.multiply(w, y1, out=o1)  # w1 u1
            np.divide(x2, s, out=w)
            np.multiply(w, y2, out=t)  # w2 u2
            np.add(o1, t, out=o1)  # v_cm
            np.add(r, 1.0, out=s)
            np.multiply(s, o1, out=s)  # (1 + e) v_cm
            np.multiply(r, y1, out=o1)
            np.subtract(s, o1, out=o1)
            np.multiply(r, y2, out=o2)
            np.subtract(s, o2, out=o2)
            # A non-finite velocity in, and only then (or on overflow), makes a sum non-finite.
            if not validated and not np.isfinite(np.add.reduce(o1) + np.add.reduce(o2)):
                validate(m1, m2, u1, u2, e)
                validated = True
    return v1.reshape(shape), v2.reshape(shape)
