"""The collision law, written once: every path of the core computes velocities with it.

Two bodies of mass fractions ``w1 = m1/(m1 + m2)`` and ``w2 = m2/(m1 + m2)`` meeting at ``u1``,
``u2`` with coefficient of restitution ``e`` leave at

    v_cm = w1 u1 + w2 u2,    v1 = (1 + e) v_cm - e u1,    v2 = (1 + e) v_cm - e u2

(momentum conservation and Newton's rule ``v2 - v1 = -e (u2 - u1)``, in the centre-of-mass form
that ``PHYSICS_NOTES.md`` calls numerically the better one; the error analysis is in
:func:`collision_core.collide`). :func:`rebound` is that formula and nothing else: its operands
may be floats (the scalar path and the event loops of :func:`collision_core.simulate`),
Fractions (the exact path), float64 arrays (the general array path) or, compiled by Numba, the
elements of a large array (:mod:`collision_core._compiled`). Each performs the same
floating-point operations in the same order, so every path returns the same bits.
"""

from __future__ import annotations

from typing import Any

__all__ = ["mass_fractions", "rebound"]


def rebound(w1: Any, w2: Any, u1: Any, u2: Any, e: Any, one_plus_e: Any) -> tuple[Any, Any]:
    """``(v1, v2)``: velocities (m/s) after the collision, from the mass fractions ``w1, w2``,
    the velocities before ``u1, u2`` (m/s), ``e`` and ``one_plus_e = 1 + e`` (passed in, so
    that an event loop forms it once per pair)."""
    vcm = w1 * u1 + w2 * u2
    common = one_plus_e * vcm
    return common - e * u1, common - e * u2


def mass_fractions(m1: Any, m2: Any) -> tuple[Any, Any]:
    """``(m1/(m1 + m2), m2/(m1 + m2))`` for masses whose sum is a finite float (walls and
    masses above ``2**1022`` take :func:`collision_core.two_body._weights`)."""
    total = m1 + m2
    return m1 / total, m2 / total
