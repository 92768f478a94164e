"""A ball dropped from h onto a floor rebounds to h' = e^2 h, so e = sqrt(h'/h).

Up is positive. The floor is at rest before and after (u2 = v2 = 0); the ball arrives with
u1 = -sqrt(2 g h) and leaves with v1 = +sqrt(2 g h'). The lesson's numbers, 1.00 m and 0.60 m,
give e = sqrt(0.6) = 0.7746; :func:`rebound_height_substitution` writes that step for any
heights, so changed parameters change what a scene shows.
"""

from __future__ import annotations

from fractions import Fraction

import sympy

from ..bounce import restitution_from_heights
from ._model import (
    Condition,
    Derivation,
    Rule,
    Step,
    e,
    eq,
    frac,
    g,
    h_prime,
    m1,
    metre,
    mul,
    neg,
    power,
    root,
    sub,
    to_latex,
    u1,
    u2,
    v1,
    v2,
)
from ._model import h as h_symbol
from ._numeric import significant_figures, substitute, written_inputs

__all__ = [
    "DEFAULT_DIGITS",
    "DEFAULT_HEIGHT_DIGITS",
    "rebound_height",
    "rebound_height_substitution",
]

#: Significant figures of e in the substituted step, and of the heights written into it: the
#: scenes' one number rule (scenes/kit/numbers.py, three figures). The lesson quotes e = 0.7746:
#: ``digits=4`` gives that.
DEFAULT_DIGITS = 3
DEFAULT_HEIGHT_DIGITS = 3


def rebound_height() -> Derivation:
    """From e = (v2 - v1)/(u1 - u2) for a dropped ball to e = sqrt(h'/h) and h' = e^2 h."""
    half = sympy.S.Half
    fall_speed, rise_speed = root(mul(2, g, h_symbol)), root(mul(2, g, h_prime))
    steps = (
        Step.of(eq(e, frac(sub(v2, v1), sub(u1, u2))),
                "coefficient of restitution: speed of separation over speed of approach",
                key="e", rule=Rule.LAW),
        Step.of(eq(u2, 0), "the floor is at rest before the bounce", key="u2",
                rule=Rule.GIVEN),
        Step.of(eq(v2, 0), "... and after it (it is far heavier than the ball)", key="v2",
                rule=Rule.GIVEN),
        Step.of(eq(mul(half, m1, power(u1, 2)), mul(m1, g, h_symbol)),
                "falling from rest through h, potential energy becomes kinetic energy",
                key="fall", rule=Rule.LAW),
        Step.of(eq(u1, neg(root(mul(2, g, h_symbol)))),
                "the ball moves down, and up is positive", key="u1",
                uses=("fall",), eliminate=(u1,),
                conditions=(Condition(sympy.Lt(u1, 0), "falling: u1 points down"),)),
        Step.of(eq(mul(half, m1, power(v1, 2)), mul(m1, g, h_prime)),
                "rising to h', kinetic energy becomes potential energy", key="rise",
                rule=Rule.LAW),
        Step.of(eq(v1, root(mul(2, g, h_prime))), "the ball moves up after the bounce",
                key="v1", uses=("rise",), eliminate=(v1,),
                conditions=(Condition(sympy.Gt(v1, 0), "rising: v1 points up"),)),
        Step.of(eq(e, frac(sub(0, rise_speed), sub(neg(fall_speed), 0))),
                "put the four velocities into e", key="substituted",
                uses=("e", "u2", "v2", "u1", "v1"), eliminate=(e, u1, u2, v1, v2)),
        Step.of(eq(e, frac(rise_speed, fall_speed)),
                "the two minus signs cancel", key="roots",
                uses=("substituted",), eliminate=(e,)),
        Step.of(eq(e, root(frac(h_prime, h_symbol))), "2 g cancels: e does not depend on g",
                key="e from heights", uses=("roots",), eliminate=(e,)),
        Step.of(eq(h_prime, mul(power(e, 2), h_symbol)),
                "square and multiply by h: each rebound is e^2 times as high",
                key="h'", uses=("e from heights",), eliminate=(h_prime,)),
    )
    return Derivation(
        "rebound_height", "A dropped ball: restitution from the rebound height", steps,
        assumptions=(Condition(sympy.Ne(u1, u2), "the ball reaches the floor (u1 != u2)"),),
    )


def rebound_height_substitution(
    h: float | Fraction,
    h_rebound: float | Fraction,
    *,
    digits: int = DEFAULT_DIGITS,
    height_digits: int = DEFAULT_HEIGHT_DIGITS,
    derivation: Derivation | None = None,
) -> Step:
    """The step ``e = sqrt(h'/h)`` with the heights put in; for 1 m and 0.6 m and ``digits=4``,
    ``e = \\sqrt{\\frac{0.6 \\,\\mathrm{m}}{1 \\,\\mathrm{m}}} \\approx 0.7746``.

    Parameters
    ----------
    h : float or Fraction
        Height the ball is dropped from, m (> 0).
    h_rebound : float or Fraction
        Height it rebounds to, m (0 <= h_rebound <= h).
    digits : int
        Significant figures of e, computed from the exact heights.
    height_digits : int
        Significant figures of the heights written in, or more where the heights so rounded
        would not give e to ``digits`` figures (``sqrt(11.6/12.8)`` is 0.952, not the 0.949
        of 12.83 m and 11.55 m: those are written with four).
    derivation : Derivation, optional
        The ``rebound_height`` derivation (built when not given).

    Raises
    ------
    ValueError
        If h <= 0, or h_rebound is outside [0, h], or either is not a finite number
        (the checks and messages of :func:`collision_core.restitution_from_heights`).
    """
    # The core's own checks, so a bad height fails here with the core's message.
    restitution_from_heights(h, h_rebound)
    if isinstance(h, bool) or not isinstance(h, (int, float, Fraction)) \
            or isinstance(h_rebound, bool) or not isinstance(h_rebound, (int, float, Fraction)):
        raise TypeError(f"h and h_rebound must be numbers (float or Fraction), got "
                        f"{h!r} and {h_rebound!r}")
    if derivation is None:
        from . import derivation as cached  # the registry's copy: built once per process

        derivation = cached("rebound_height")
    d = derivation
    step, inputs = d.step("e from heights"), {h_prime: h_rebound, h_symbol: h}
    # The heights as substitute writes them: as given, or rounded with more figures where
    # height_digits would not give e.
    exact, numbers = written_inputs(step.expr.rhs, inputs, digits=digits,
                                    input_digits=height_digits)
    shown = ", ".join(f"{name} = {to_latex(numbers[s])} m"
                      for name, s in (("h", h_symbol), ("h'", h_prime)))
    # The figures the rounded heights were written with (already the fewest that give e):
    # substitute's own search then ends at its first try.
    rounded = [significant_figures(numbers[s]) for s in inputs
               if exact[s] != sympy.Rational(str(numbers[s]))]
    return substitute(
        step,
        inputs,
        digits=digits,
        input_digits=rounded[0] if rounded else height_digits,
        units={h_symbol: metre, h_prime: metre},
        reason=f"the numbers: {shown}",
        key="e with numbers",
    )
