"""Contact times of two neighbours on a line, in closed form and without cancellation.

Between neighbours ``i < j`` (body ``j`` above or to the right of body ``i``) the gap, the
distance between their facing surfaces, evolves between collisions as

    d(tau) = d + w tau + q tau**2,    w = v_j - v_i,    q = (a_j - a_i) / 2,

where ``tau`` is the time from now (s), ``d >= 0`` the gap now (m), ``w`` the rate at which it
opens (m/s) and ``a`` the accelerations (m/s^2). Under a uniform gravity ``g`` along ``-x``
every free body has ``a = -g`` and a fixed or resting body ``a = 0``, so ``q`` is ``0`` (two free
bodies, or two still ones: the gap changes linearly), ``-g/2`` (a free body above a still one:
a ball over a floor) or ``+g/2`` (a free body below a still one: a ball under a ceiling).

The contact time is the smallest root ``tau >= 0`` of ``d(tau) = 0``. The textbook formula
``(-w - sqrt(w**2 - 4 q d)) / (2 q)`` subtracts two nearly equal numbers whenever ``q d`` is small
beside ``w**2`` (a fast ball close to the floor) and loses every digit as ``q -> 0``. Each branch
below instead uses whichever of the two equivalent forms

    tau = (-w - s) / (2 q) = 2 d / (-w + s),    s = sqrt(w**2 - 4 q d),

adds numbers of the same sign (Numerical Recipes, section 5.6), so the root is as accurate as
its inputs. The one ill-conditioned case left is inherent to the physics: a ball that only
grazes a ceiling (``w**2 ~ 4 q d``), where a change of ``w`` in the last digit decides whether
it touches at all.
"""

from __future__ import annotations

import math

__all__ = ["closes", "contact_time", "linear_contact_time"]

_INF = math.inf


def linear_contact_time(d: float, w: float, tol: float = 0.0) -> float:
    """Time (s) until a gap ``d`` (m) closing at ``-w`` (m/s) reaches 0; ``inf`` if it never does.

    Two bodies with equal accelerations approach at the constant speed ``-w``, so
    ``tau = d / (-w)``: one division, no cancellation. A gap at most ``tol`` (rounding of the
    positions) counts as contact now, so that touching bodies collide at the same instant.
    """
    if w >= 0.0:
        return _INF
    if d <= tol:
        return 0.0
    return d / -w


def contact_time(d: float, w: float, q: float, tol: float = 0.0) -> float:
    """Smallest ``tau >= 0`` (s) at which ``d + w tau + q tau**2`` closes; ``inf`` if it never does.

    Parameters
    ----------
    d : float
        Gap now, m. A gap at most ``tol`` counts as contact (0); a slightly negative gap left by
        rounding is contact too.
    w : float
        Rate at which the gap opens, m/s (negative: the bodies approach).
    q : float
        Half the relative acceleration, m/s^2 (see the module docstring).
    tol : float
        Gap treated as zero, m (the rounding scale of the positions).

    Returns
    -------
    float
        The contact time, exact to a few ulp, or ``math.inf``. A touching pair that approaches
        (``w < 0``), or that does not separate while being pushed together (``w = 0``, ``q < 0``:
        a ball at rest on a floor), gives ``0.0``.
    """
    if d <= tol:
        d = 0.0
    if q == 0.0:
        if w >= 0.0:
            return _INF
        return d / -w
    if q < 0.0:
        # The gap is pulled shut (a ball above a floor): it always closes. Both terms under the
        # root are >= 0, so the root itself is accurate.
        s = math.sqrt(w * w - 4.0 * q * d)
        if w >= 0.0:
            return (w + s) / (-2.0 * q)
        return 2.0 * d / (s - w)
    # q > 0: the gap is pulled open (a ball under a ceiling); it closes only when approaching
    # fast enough. The factored discriminant (|w| - r)(|w| + r), r = 2 sqrt(q d), keeps the
    # difference w**2 - 4 q d accurate to an ulp of |w| rather than of w**2.
    if w >= 0.0:
        return _INF
    r = 2.0 * math.sqrt(q * d)
    speed = -w
    if speed < r:
        return _INF
    s = math.sqrt((speed - r) * (speed + r))
    return 2.0 * d / (speed + s)


def closes(d: float, w: float, q: float) -> bool:
    """Whether the gap ``d + w tau + q tau**2`` (as for :func:`contact_time`) closes at some
    ``tau >= 0`` in exact arithmetic, whether or not that time is a float.

    The event loops use it once, at the end of a run, to tell a pair that never meets from one
    whose contact time overflowed (both have an infinite scheduled time).
    """
    if q < 0.0:
        return True
    if w >= 0.0:
        return False
    return q == 0.0 or -w >= 2.0 * math.sqrt(q * max(d, 0.0))
