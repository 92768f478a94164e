"""Two bodies colliding on a line: closed forms for any coefficient of restitution.

Conventions (SI units): masses in kg, velocities in m/s along the line, energies in J,
impulses in N s, forces in N. ``u`` is a velocity before the collision, ``v`` after it.
One mass may be ``math.inf``: a fixed wall or floor, which keeps its velocity exactly.

Every function computes on

- floats (ints are accepted) and returns floats,
- :class:`fractions.Fraction` inputs (mixed with floats or ints) and returns exact Fractions,
- numpy arrays or sequences, with broadcasting and without Python loops, in float64.

Every path computes the collision law with :func:`collision_core._law.rebound`: the array path
performs the same float operations in the same order as the scalar path, so it returns the same
bits element by element (the stress tests check this). ``collide`` on large float64 arrays runs
as one compiled pass of that same function (:mod:`collision_core._compiled`), with the same
bits; a scalar call on plain floats takes a fast path that checks in a few comparisons and falls
back to the full checks, with their messages, on anything unusual.
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any, overload

import numpy as np

from ._compiled import collide_compiled
from ._law import mass_fractions, rebound
from ._scaled import ldexp, split, split_common
from ._validate import (
    HALVE_ABOVE,
    RealOrArray,
    arithmetic_kind,
    as_exact,
    check_mass,
    check_masses_pair,
    check_positive,
    check_restitution,
    check_velocity,
    first_index,
)

__all__ = [
    "average_force",
    "collide",
    "energy_transfer_fraction",
    "fractional_energy_loss",
    "impulse",
    "kinetic_energy",
    "kinetic_energy_lost",
    "momentum",
    "perfectly_inelastic",
    "restitution",
]

_INF = math.inf
_INT_OR_FLOAT = frozenset({int, float})


def _gradual_underflow() -> np.errstate:
    """Rounding a tiny product to a subnormal or 0 is its correct result, not an error."""
    return np.errstate(under="ignore")


def _energy_range() -> np.errstate:
    """An energy beyond the float range is inf, the honest float answer (documented)."""
    return np.errstate(under="ignore", over="ignore")


def _prepare(kind: str, *values: object) -> list[Any]:
    """Convert inputs for one arithmetic path (infinite masses stay ``math.inf``)."""
    if kind == "array":
        return [np.asarray(v, dtype=np.float64) for v in values]
    if kind == "exact":
        return [v if v == _INF else as_exact(v) for v in values]
    return [float(v) for v in values]  # type: ignore[arg-type]


def _weights(kind: str, m1: Any, m2: Any) -> tuple[Any, Any]:
    """Mass fractions ``w1 = m1/(m1 + m2)`` and ``w2 = m2/(m1 + m2)``, safe at every scale.

    Masses above ``2**1022`` are halved first (exact) so that ``m1 + m2`` cannot overflow; below
    that nothing is scaled, so subnormal masses keep their bits and the weights are the plain
    formula's. An infinite mass has weight 1 and the other weight 0 (the m -> inf limit, with
    no inf/inf).
    """
    if kind == "array":
        inf1 = m1 == _INF
        inf2 = m2 == _INF
        scale = np.where(np.maximum(m1, m2) > HALVE_ABOVE, 0.5, 1.0)
        a1 = np.where(inf1, 1.0, np.where(inf2, 0.0, m1 * scale))
        a2 = np.where(inf2, 1.0, np.where(inf1, 0.0, m2 * scale))
        return mass_fractions(a1, a2)
    if kind == "exact":
        if m1 == _INF:
            return Fraction(1), Fraction(0)
        if m2 == _INF:
            return Fraction(0), Fraction(1)
        return mass_fractions(m1, m2)
    if m1 == _INF:
        return 1.0, 0.0
    if m2 == _INF:
        return 0.0, 1.0
    if max(m1, m2) > HALVE_ABOVE:
        return mass_fractions(m1 * 0.5, m2 * 0.5)
    return mass_fractions(m1, m2)


def _keep_wall(kind: str, m: Any, u: Any, v: Any) -> Any:
    """A body of infinite mass leaves the collision with exactly the velocity it came with."""
    if kind == "array":
        return np.where(m == _INF, u, v)
    return u if m == _INF else v


def _check_pair(m1: object, m2: object, u1: object, u2: object) -> None:
    check_mass("m1", m1)
    check_mass("m2", m2)
    check_masses_pair(m1, m2)
    check_velocity("u1", u1)
    check_velocity("u2", u2)


@overload
def collide(m1: float, m2: float, u1: float, u2: float, e: float = ...) -> tuple[float, float]: ...
@overload
def collide(
    m1: RealOrArray, m2: RealOrArray, u1: RealOrArray, u2: RealOrArray, e: RealOrArray = ...
) -> tuple[RealOrArray, RealOrArray]: ...
def collide(m1: Any, m2: Any, u1: Any, u2: Any, e: Any = 1.0) -> Any:
    r"""Velocities after a collision on a line with coefficient of restitution ``e``.

    .. math::

        v_{cm} = w_1 u_1 + w_2 u_2,\quad w_i = \frac{m_i}{m_1 + m_2},\qquad
        v_1 = (1 + e)\,v_{cm} - e\,u_1,\quad v_2 = (1 + e)\,v_{cm} - e\,u_2.

    This is the centre-of-mass form of the module's equations (7) and (8), generalised to any
    ``e`` (momentum conservation plus Newton's rule ``v2 - v1 = -e (u2 - u1)``). In the centre-of-
    mass frame each velocity is reversed and scaled by ``e``; adding ``v_cm`` back gives the above.

    Parameters
    ----------
    m1, m2 : float, Fraction or array_like
        Masses in kg, ``> 0``. One of them may be ``math.inf``: a fixed wall or floor, which
        keeps its velocity exactly, while the other gets the limit ``v = (1 + e) u_wall - e u``.
    u1, u2 : float, Fraction or array_like
        Velocities before the collision in m/s, finite.
    e : float, Fraction or array_like, default 1.0
        Coefficient of restitution, ``0 <= e <= 1`` (1 elastic, 0 the bodies move together).

    Returns
    -------
    (v1, v2)
        Velocities after the collision in m/s: floats, exact Fractions if any input is a
        Fraction, float64 arrays of the broadcast shape if any input is an array.

    Notes
    -----
    Why this form is stable. It uses the masses only through the weights ``w1, w2``, which lie
    in [0, 1] and carry a relative error of at most 2 rounding units ``u = 2**-53`` at any mass
    ratio, so nothing is subtracted from a much larger number and no product ``m u`` (which can
    overflow) is formed. ``v_cm`` is a weighted mean of ``u1, u2`` with relative error within
    4u of ``c = w1 |u1| + w2 |u2|``, and each velocity is then one multiply and one subtraction
    away. Counting every rounding gives, for each body,

        |v_i - v_i(exact)| <= u (12 c + |u_i| + |v_i|)   (to first order in u),

    so momentum is kept within 16 u of ``m1 |u1| + m2 |u2|`` and, because both velocities share
    the rounded ``(1 + e) v_cm``, the relative velocity ``v2 - v1`` is within
    ``u (e |u1| + e |u2| + |v1| + |v2|)`` of ``-e (u2 - u1)``. Swapping the bodies gives
    bit-identical results. Measured on 20 000 random collisions (ratios 1e-12 to 1e12, speeds
    1e-3 to 1e8 m/s), the worst errors in units of ``u max(|u1|, |u2|)`` were, for this form,
    6.6 (velocities) and 2.6 (``v2 - v1``); for the classic form
    ``((m1 - e m2) u1 + (1 + e) m2 u2)/(m1 + m2)``, 7.2 and 7.3; for ``u1 - (1 + e) w2 (u1 - u2)``,
    8.3 and 8.7. The classic form also overflows in ``m u`` and gives inf * 0 for a wall.
    """
    # The scalar fast path: plain floats in the common case, checked in a few comparisons
    # (every one false for NaN; masses <= 2**1022 keep m1 + m2 finite). Anything else (an
    # int, a wall, an array, a bad value) goes on to the full checks, which word the error.
    if (type(m1) is type(m2) is type(u1) is type(u2) is type(e) is float
            and 0.0 < m1 <= HALVE_ABOVE and 0.0 < m2 <= HALVE_ABOVE
            and -_INF < u1 < _INF and -_INF < u2 < _INF and 0.0 <= e <= 1.0):
        total = m1 + m2  # mass_fractions, inline: its call would cost an eighth of this path
        return rebound(m1 / total, m2 / total, u1, u2, e, 1 + e)
    types = {type(m1), type(m2), type(u1), type(u2), type(e)}
    if int in types and types <= _INT_OR_FLOAT:
        # Ints (never bools: type(True) is bool) are floats to the law; outside the common
        # case the full checks below word the error with the ints as given.
        floats = (float(m1), float(m2), float(u1), float(u2), float(e))
        if _common_case(*floats):
            return collide(*floats)
    compiled = collide_compiled(m1, m2, u1, u2, e)
    if compiled is not None:
        return compiled
    _check_collide(m1, m2, u1, u2, e)
    kind = arithmetic_kind(m1, m2, u1, u2, e)
    return _collide(kind, *_prepare(kind, m1, m2, u1, u2, e))


def _common_case(m1: float, m2: float, u1: float, u2: float, e: float) -> bool:
    """The test of collide's fast path (which has it inline, for speed)."""
    return (0.0 < m1 <= HALVE_ABOVE and 0.0 < m2 <= HALVE_ABOVE and -_INF < u1 < _INF
            and -_INF < u2 < _INF and 0.0 <= e <= 1.0)


def _check_collide(m1: object, m2: object, u1: object, u2: object, e: object) -> None:
    _check_pair(m1, m2, u1, u2)
    check_restitution("e", e)


def _collide(kind: str, m1: Any, m2: Any, u1: Any, u2: Any, e: Any) -> tuple[Any, Any]:
    """The centre-of-mass form on checked, prepared inputs of one arithmetic kind."""
    with _gradual_underflow():
        w1, w2 = _weights(kind, m1, m2)
        v1, v2 = rebound(w1, w2, u1, u2, e, 1 + e)
        v1 = _keep_wall(kind, m1, u1, v1)
        v2 = _keep_wall(kind, m2, u2, v2)
    return v1, v2


@overload
def perfectly_inelastic(m1: float, m2: float, u1: float, u2: float) -> float: ...
@overload
def perfectly_inelastic(
    m1: RealOrArray, m2: RealOrArray, u1: RealOrArray, u2: RealOrArray
) -> RealOrArray: ...
def perfectly_inelastic(m1: Any, m2: Any, u1: Any, u2: Any) -> Any:
    """Common velocity (m/s) of two bodies that stick together: ``(m1 u1 + m2 u2)/(m1 + m2)``.

    The centre-of-mass velocity, computed as ``w1 u1 + w2 u2`` exactly as in :func:`collide`,
    whose two results at ``e = 0`` are this same value bit for bit. Against a wall (one mass
    ``math.inf``) it is the wall's velocity.
    """
    _check_pair(m1, m2, u1, u2)
    kind = arithmetic_kind(m1, m2, u1, u2)
    m1, m2, u1, u2 = _prepare(kind, m1, m2, u1, u2)
    with _gradual_underflow():
        w1, w2 = _weights(kind, m1, m2)
        return w1 * u1 + w2 * u2


@overload
def restitution(u1: float, u2: float, v1: float, v2: float) -> float: ...
@overload
def restitution(
    u1: RealOrArray, u2: RealOrArray, v1: RealOrArray, v2: RealOrArray
) -> RealOrArray: ...
def restitution(u1: Any, u2: Any, v1: Any, v2: Any) -> Any:
    """Coefficient of restitution from measured velocities: ``e = (v2 - v1)/(u1 - u2)``.

    Speed of separation over speed of approach (module, section 10). The formula is unchanged
    when the two bodies swap labels. Each difference is formed from its pair of velocities
    scaled by a power of two (exactly), so that neither overflows nor underflows. The result is
    returned as computed: a value outside [0, 1] means the velocities do not describe a
    physical collision, and it is not clamped.

    Raises
    ------
    ValueError
        If a velocity is not finite, or ``u1 == u2`` (the bodies do not approach each other).
    """
    for name, value in (("u1", u1), ("u2", u2), ("v1", v1), ("v2", v2)):
        check_velocity(name, value)
    kind = arithmetic_kind(u1, u2, v1, v2)
    u1, u2, v1, v2 = _prepare(kind, u1, u2, v1, v2)
    if kind == "exact":
        approach, k_approach = u1 - u2, 0
        separation, k_separation = v2 - v1, 0
    else:
        # Each difference formed from its pair scaled by one power of two, so that neither
        # overflows (inf / inf) nor loses its digits below the normal range.
        (s1, s2), k_approach = split_common(kind, u1, u2)
        (r1, r2), k_separation = split_common(kind, v1, v2)
        approach, separation = s1 - s2, r2 - r1
    if np.any(approach == 0):
        raise ValueError(
            "u1 - u2 must be non-zero (the bodies must approach each other for e to be "
            f"defined), got u1 == u2{first_index(approach == 0)}"
        )
    if kind == "exact":
        return separation / approach
    return ldexp(kind, separation / approach, k_separation - k_approach)


@overload
def momentum(m: float, v: float) -> float: ...
@overload
def momentum(m: RealOrArray, v: RealOrArray) -> RealOrArray: ...
def momentum(m: Any, v: Any) -> Any:
    """Linear momentum ``p = m v`` in kg m/s (a finite mass: a wall's momentum is undefined)."""
    check_mass("m", m, allow_inf=False)
    check_velocity("v", v)
    kind = arithmetic_kind(m, v)
    m, v = _prepare(kind, m, v)
    return m * v


@overload
def kinetic_energy(m: float, v: float) -> float: ...
@overload
def kinetic_energy(m: RealOrArray, v: RealOrArray) -> RealOrArray: ...
def kinetic_energy(m: Any, v: Any) -> Any:
    """Kinetic energy ``K = m v^2 / 2`` in J (a finite mass).

    Computed as ``((m v) v) / 2`` on the mantissas of ``m`` and ``v`` (:mod:`._scaled`): the
    plain formula's bits wherever its intermediates are normal, and no spurious ``inf`` when
    ``m v^2`` overflows although ``K`` does not. ``inf`` beyond the float range; below the
    normal range accurate to the subnormal spacing ``2^-1074`` J (a speed so small that
    ``K < 2^-1075`` J gives 0).
    """
    check_mass("m", m, allow_inf=False)
    check_velocity("v", v)
    kind = arithmetic_kind(m, v)
    m, v = _prepare(kind, m, v)
    if kind == "exact":
        return m * v * v / 2
    mm, km = split(kind, m)
    vm, kv = split(kind, v)
    return ldexp(kind, mm * vm * vm / 2, km + 2 * kv)


def _reduced_mass_factors(kind: str, m1: Any, m2: Any) -> tuple[Any, Any]:
    """``(m_light, w_heavy)`` with ``mu = m1 m2/(m1 + m2) = m_light w_heavy``.

    The lighter mass is finite even against a wall (where ``w_heavy = 1``, so ``mu`` is the
    finite mass), and ``w_heavy >= 1/2``, so ``mu`` is formed without overflow.
    """
    w1, w2 = _weights(kind, m1, m2)
    if kind == "array":
        return np.minimum(m1, m2), np.where(m1 <= m2, w2, w1)
    return (m1, w2) if m1 <= m2 else (m2, w1)


@overload
def kinetic_energy_lost(m1: float, m2: float, u1: float, u2: float, e: float) -> float: ...
@overload
def kinetic_energy_lost(
    m1: RealOrArray, m2: RealOrArray, u1: RealOrArray, u2: RealOrArray, e: RealOrArray
) -> RealOrArray: ...
def kinetic_energy_lost(m1: Any, m2: Any, u1: Any, u2: Any, e: Any) -> Any:
    r"""Kinetic energy turned into heat, sound and deformation, in J.

    .. math::

        \Delta K = \tfrac12\,\mu\,(1 - e^2)\,(u_1 - u_2)^2,\qquad
        \mu = \frac{m_1 m_2}{m_1 + m_2}

    (kinetic energy in the centre-of-mass frame is ``mu (u1 - u2)^2 / 2``, and that frame's
    velocities are scaled by ``e``). Against a wall ``mu`` is the finite mass. ``1 - e^2`` is
    computed as ``(1 - e)(1 + e)``, accurate for ``e`` near 1. The speeds are scaled by a common
    power of two and the light mass split into mantissa and exponent (:mod:`._scaled`), so that
    ``u1 - u2`` cannot overflow nor its square underflow while the loss itself is a normal float
    (same bits as the plain formula otherwise). A loss beyond the float range (huge masses at
    high speed) is ``inf``, without a warning.
    """
    _check_pair(m1, m2, u1, u2)
    check_restitution("e", e)
    kind = arithmetic_kind(m1, m2, u1, u2, e)
    m1, m2, u1, u2, e = _prepare(kind, m1, m2, u1, u2, e)
    with _energy_range():
        m_light, w_heavy = _reduced_mass_factors(kind, m1, m2)
        if kind == "exact":
            d = u1 - u2
            return m_light * (((1 - e) * (1 + e)) * (d * d) / 2) * w_heavy
        (s1, s2), k = split_common(kind, u1, u2)
        d = s1 - s2
        mm, km = split(kind, m_light)
        return ldexp(kind, mm * (((1 - e) * (1 + e)) * (d * d) / 2) * w_heavy, km + 2 * k)


@overload
def energy_transfer_fraction(m1: float, m2: float) -> float: ...
@overload
def energy_transfer_fraction(m1: RealOrArray, m2: RealOrArray) -> RealOrArray: ...
def energy_transfer_fraction(m1: Any, m2: Any) -> Any:
    """Fraction of body 1's kinetic energy handed to body 2 at rest in an elastic collision.

    ``4 m1 m2/(m1 + m2)^2 = 4 w1 w2`` (from ``v2 = 2 m1 u1/(m1 + m2)``), largest, exactly 1, for
    equal masses, and 0 against a wall. Rounding can lift it above 1 by at most a few units
    in the last place for nearly equal masses; it is not clamped.
    """
    check_mass("m1", m1)
    check_mass("m2", m2)
    check_masses_pair(m1, m2)
    kind = arithmetic_kind(m1, m2)
    m1, m2 = _prepare(kind, m1, m2)
    with _gradual_underflow():
        w1, w2 = _weights(kind, m1, m2)
        return 4 * (w1 * w2)


@overload
def fractional_energy_loss(m1: float, m2: float, u1: float, u2: float, e: float = ...) -> float: ...
@overload
def fractional_energy_loss(
    m1: RealOrArray, m2: RealOrArray, u1: RealOrArray, u2: RealOrArray, e: RealOrArray = ...
) -> RealOrArray: ...
def fractional_energy_loss(m1: Any, m2: Any, u1: Any, u2: Any, e: Any = 0.0) -> Any:
    r"""Fraction of the kinetic energy before the collision that is lost.

    .. math::

        \frac{\Delta K}{K} = \frac{\mu (1 - e^2)(u_1 - u_2)^2}{m_1 u_1^2 + m_2 u_2^2}
        = \frac{(1 - e^2)\, w_L\, (u_1 - u_2)^2}{u_S^2 + R\, u_L^2}

    with ``S`` the lighter body, ``L`` the heavier, ``R = m_L/m_S >= 1`` and
    ``w_L = m_L/(m1 + m2)``. The second form (numerator and denominator divided by ``m_S``) has
    only positive terms of bounded size, so it neither overflows nor cancels, and it takes the
    wall limits directly: a wall at rest (``R u_L^2 = 0``) gives ``1 - e^2``; a moving wall
    (``R u_L^2 = inf``) has infinite energy, so the fraction is 0.

    The module's dart (mass ``m1 = m``, speed ``u1 = v``) sticking in a block at rest
    (``m2 = M``, ``u2 = 0``, ``e = 0``) loses ``M/(m + M)``.

    Raises
    ------
    ValueError
        If both bodies are at rest (no kinetic energy: the fraction is undefined).
    """
    _check_pair(m1, m2, u1, u2)
    check_restitution("e", e)
    kind = arithmetic_kind(m1, m2, u1, u2, e)
    m1, m2, u1, u2, e = _prepare(kind, m1, m2, u1, u2, e)
    at_rest = (u1 == 0) & (u2 == 0)
    if np.any(at_rest):
        raise ValueError(
            "u1 and u2 must not both be 0 (no kinetic energy before the collision, so the "
            f"fractional loss is undefined), got u1 = u2 = 0{first_index(at_rest)}"
        )
    k = 0
    u1_given, u2_given = u1, u2
    if kind != "exact":
        # The fraction does not change when every speed is scaled by one power of two: scaled
        # so that the larger is in [0.5, 1), no difference overflows and no square underflows.
        (u1, u2), k = split_common(kind, u1, u2)
    d = u1 - u2
    with _energy_range():
        w1, w2 = _weights(kind, m1, m2)
        if kind == "array":
            light_is_1 = m1 <= m2
            m_light, m_heavy = np.where(light_is_1, m1, m2), np.where(light_is_1, m2, m1)
            u_light, u_heavy = np.where(light_is_1, u1, u2), np.where(light_is_1, u2, u1)
            w_heavy = np.where(light_is_1, w2, w1)
            u_heavy_given = np.where(light_is_1, u2_given, u1_given)
        else:
            m_light, m_heavy, u_light, u_heavy, w_heavy, u_heavy_given = (
                (m1, m2, u1, u2, w2, u2_given) if m1 <= m2 else (m2, m1, u2, u1, w1, u1_given)
            )
        lost = ((1 - e) * (1 + e)) * w_heavy * (d * d)
        if kind == "exact":
            if u_heavy == 0:
                return lost / (u_light * u_light)
            if m_heavy == _INF:
                return Fraction(0)  # a moving wall; Fraction / inf would give a float
            return lost / (u_light * u_light + (m_heavy / m_light) * (u_heavy * u_heavy))
        # The heavy body's speed as given (scaled, a speed far below the other would have lost
        # its digits, and the mass ratio may be large enough to make them count).
        return _over_energy(kind, lost, u_light, m_heavy, m_light, u_heavy_given, k)


#: Exponent of ``R u_L^2`` above which ``u_S^2 < 1`` no longer changes the sum (and the sum
#: itself may lie beyond the float range).
_SHARE_DOMINATES = 1000


def _over_energy(kind: str, lost: Any, u_light: Any, m_heavy: Any, m_light: Any, u_heavy: Any,
                 k: Any) -> Any:
    """``lost / (u_S^2 + R (u_L 2^-k)^2)`` with the second term formed on mantissas
    (:mod:`._scaled`).

    ``u_S`` is already scaled by ``2^-k`` (so ``u_S^2 < 1``), ``u_L`` is not; a mass ratio
    beyond the float range times a tiny speed squared is still their product, and a
    denominator beyond the float range still gives the (then subnormal) quotient. A wall
    (``m_heavy = inf``) that moves has infinite energy: the fraction is 0; one at rest
    contributes nothing.
    """
    mh, kh = split(kind, m_heavy)
    ml, kl = split(kind, m_light)
    uh, ku = split(kind, u_heavy)
    with np.errstate(invalid="ignore"):  # inf * 0 for a wall at rest, replaced below
        share_m, share_k = mh / ml * (uh * uh), kh - kl + 2 * (ku - k)
    if kind == "array":
        at_rest = u_heavy == 0
        share_m = np.where(at_rest, 0.0, share_m)
        dominant = (share_k > _SHARE_DOMINATES) & ~at_rest
        total = u_light * u_light + ldexp(kind, share_m, np.where(dominant, 0, share_k))
        total_m, total_k = split(kind, total)
        total_m = np.where(dominant, share_m, total_m)
        total_k = np.where(dominant, share_k, total_k)
    elif u_heavy == 0 or share_k <= _SHARE_DOMINATES:
        total = u_light * u_light + (0.0 if u_heavy == 0 else ldexp(kind, share_m, share_k))
        total_m, total_k = split(kind, total)
    else:
        total_m, total_k = share_m, share_k
    return ldexp(kind, lost / total_m, -total_k)


@overload
def impulse(m: float, u: float, v: float) -> float: ...
@overload
def impulse(m: RealOrArray, u: RealOrArray, v: RealOrArray) -> RealOrArray: ...
def impulse(m: Any, u: Any, v: Any) -> Any:
    """Impulse on a body, in N s: its change of momentum ``J = m (v - u)`` (module, section 7).

    Formed on mantissas (:mod:`._scaled`): ``v - u`` near the top of the float range does not
    overflow when ``m`` brings the impulse back into range."""
    check_mass("m", m, allow_inf=False)
    check_velocity("u", u)
    check_velocity("v", v)
    kind = arithmetic_kind(m, u, v)
    m, u, v = _prepare(kind, m, u, v)
    if kind == "exact":
        return m * (v - u)
    return _scaled_change(kind, m, u, v)


def _scaled_change(kind: str, m: Any, u: Any, v: Any, dt: Any = None) -> Any:
    """``m (v - u)`` (divided by ``dt`` if given) on mantissas: the plain formula's bits while
    its intermediates are normal; no overflow of ``v - u`` or ``m (v - u)`` while the result
    is in range."""
    (sv, su), k = split_common(kind, v, u)
    mm, km = split(kind, m)
    if dt is None:
        return ldexp(kind, mm * (sv - su), km + k)
    dm, kd = split(kind, dt)
    return ldexp(kind, mm * (sv - su) / dm, km + k - kd)


@overload
def average_force(m: float, u: float, v: float, dt: float) -> float: ...
@overload
def average_force(
    m: RealOrArray, u: RealOrArray, v: RealOrArray, dt: RealOrArray
) -> RealOrArray: ...
def average_force(m: Any, u: Any, v: Any, dt: Any) -> Any:
    """Average force in N over a contact lasting ``dt`` seconds: ``F = m (v - u)/dt``.

    Newton's second law as rate of change of momentum. The module's jumper: 50 kg landing at
    ``u = -10`` m/s (``landing_speed(5, 10)``, downward) and stopped in 0.1 s feels
    ``+5000`` N (upward), about ten times his weight. Formed on mantissas like
    :func:`impulse`, so a large ``m (v - u)`` over a long ``dt`` does not overflow on the way.
    """
    check_mass("m", m, allow_inf=False)
    check_velocity("u", u)
    check_velocity("v", v)
    check_positive("dt", dt, what="a contact time in s")
    kind = arithmetic_kind(m, u, v, dt)
    m, u, v, dt = _prepare(kind, m, u, v, dt)
    if kind == "exact":
        return m * (v - u) / dt
    return _scaled_change(kind, m, u, v, dt)
