"""``collide`` on large arrays in one compiled pass: the law of :mod:`collision_core._law`,
compiled by Numba.

Why: numpy evaluates the law one operation at a time, each a pass over memory (or over cache
blocks) with a temporary, plus the reductions the input checks need: on 10^6 cases that is
about four times the cost of just reading the five inputs and writing the two outputs. Numba
compiles :func:`collision_core._law.rebound` and :func:`collision_core._law.mass_fractions`
themselves into one loop that reads each input once, writes each output once and folds the
checks into the same pass, branch-free so that it vectorises. Without ``fastmath`` Numba
keeps IEEE semantics (no reassociation, no fused multiply-add), so every element has the bits
the scalar path gives (tested).

The loop takes the common case, as the scalar fast path does: positive masses of at most
``2**1022`` (so that their sum is a float), finite velocities, ``0 <= e <= 1``. An array with
anything else (a wall, a huge mass, a bad value) makes the caller run the full checks, which raise
the error ``collide`` would raise (same parameter, value and index), or return when the inputs are
valid after all; the general array path then computes the whole array.

Numba is imported, and the loop compiled (about half a second, then cached on disk), the first
time an array of at least :data:`MIN_COMPILED_SIZE` elements is given; if Numba cannot be
imported the general array path is used, with the same results.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from ._validate import FloatArray

__all__ = ["MIN_COMPILED_SIZE", "collide_compiled", "flat_operands"]

#: Arrays shorter than this take the general array path (compiling would cost more).
MIN_COMPILED_SIZE = 32_768

_INF = math.inf
_kernel: Any = None  # the compiled loop, once built; False if Numba is not available


def _loop() -> Any:
    global _kernel
    if _kernel is None:
        try:
            from ._compiled_loop import collide_loop
        except ImportError:  # no Numba: the general path gives the same results, slower
            _kernel = False
        else:
            _kernel = collide_loop
    return _kernel


def flat_operands(values: tuple[Any, ...], min_size: int
                  ) -> tuple[tuple[int, ...], list[FloatArray]] | None:
    """The inputs as 1-D float64 arrays of one length, or None when the compiled path does not
    apply: it takes float64 arrays that are C-contiguous with the full broadcast shape, and
    floats (an ``e`` given as a number, say), which are broadcast as zero-stride views. Other
    inputs (lists, ints, Fractions, strided or partly broadcast arrays) take the general path."""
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
    n = math.prod(shape)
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


def collide_compiled(m1: Any, m2: Any, u1: Any, u2: Any, e: Any, *,
                     min_size: int = MIN_COMPILED_SIZE
                     ) -> tuple[FloatArray, FloatArray] | None:
    """``collide(m1, m2, u1, u2, e)`` in one compiled pass, or None if that does not apply
    (inputs it does not take, an element outside the common case, or no Numba): the caller
    then checks the inputs and runs the general array path.

    Returns velocities after the collisions (m/s), float64 arrays of the broadcast shape, the
    scalar path's bits element by element.
    """
    operands = flat_operands((m1, m2, u1, u2, e), min_size)
    if operands is None:
        return None
    loop = _loop()
    if loop is False:
        return None
    shape, flat = operands
    v1 = np.empty(flat[0].shape[0])
    v2 = np.empty(flat[0].shape[0])
    if not loop(*flat, v1, v2):
        return None
    return v1.reshape(shape), v2.reshape(shape)
