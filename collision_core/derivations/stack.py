"""Two balls dropped together, a light one (m) resting on a heavy one (M): how high the light
ball rises (the module's "interesting activity" in section 9).

Both fall through h and reach the floor at u0 = sqrt(2 g h). Contacts at one instant are
resolved one pair at a time, lowest first (as ``collision_core.simulate`` does): the floor sends
the heavy ball back up at e u0, and it meets the light ball, still coming down at u0, with the
same e. The light ball leaves at u0 (e (2 + e) M - m)/(M + m) and rises
H = ((e (2 + e) M - m)/(M + m))^2 h above where it was at the bounce: for e = 1,
((3M - m)/(M + m))^2 h, which tends to 9 h as M/m grows, not the module's "about 3 m" from 1 m
(that is what real balls, e about 0.7-0.75, give).
"""

from __future__ import annotations

import sympy

from ._model import (
    Condition,
    Derivation,
    H,
    M,
    Rule,
    Step,
    add,
    e,
    eq,
    frac,
    g,
    h,
    m,
    m1,
    m2,
    mul,
    neg,
    power,
    ratio_Mm,
    sub,
    u0,
    u1,
    u2,
    v2,
    v_cm,
)

__all__ = ["ball_stack"]


def _lift(coefficient: sympy.Expr) -> sympy.Expr:
    """``(coefficient (...))`` as the fraction of the drop height the light ball rises."""
    return mul(power(coefficient, 2), h)


def ball_stack() -> Derivation:
    """The light ball's rise above where it was at the bounce, for any e and for e = 1."""
    half = sympy.S.Half
    leaves = frac(sub(mul(e, add(2, e), M), m), add(M, m))
    ideal = frac(sub(mul(3, M), m), add(M, m))
    steps = (
        Step.of(eq(mul(half, m, power(u0, 2)), mul(m, g, h)),
                "both balls fall through h together: potential energy becomes kinetic energy",
                key="fall", rule=Rule.LAW),
        Step.of(eq(m1, M), "in the second contact, body 1 is the heavy ball, below",
                key="body 1", rule=Rule.GIVEN),
        Step.of(eq(m2, m), "... and body 2 the light ball, on top", key="body 2",
                rule=Rule.GIVEN),
        Step.of(eq(u1, mul(e, u0)),
                "the floor has just sent the heavy ball back up at e u0 (up is positive)",
                key="heavy up", rule=Rule.GIVEN),
        Step.of(eq(u2, neg(u0)), "the light ball is still coming down at u0", key="light down",
                rule=Rule.GIVEN),
        Step.of(eq(v2, sub(mul(add(1, e), frac(add(mul(M, e, u0), neg(mul(m, u0))), add(M, m))),
                           mul(e, neg(u0)))),
                "the collision law for any e, v2 = (1 + e) v_cm - e u2, with these bodies",
                key="v2", uses=("restitution_general:v2", "restitution_general:v_cm", "body 1",
                                "body 2", "heavy up", "light down"),
                eliminate=(v2, v_cm, m1, m2, u1, u2)),
        Step.of(eq(v2, mul(u0, leaves)), "collect the terms: the light ball's speed up",
                key="leaves", uses=("v2",), eliminate=(v2,)),
        Step.of(eq(mul(half, m, power(v2, 2)), mul(m, g, H)),
                "rising through H, kinetic energy becomes potential energy", key="rise",
                rule=Rule.LAW),
        Step.of(eq(H, _lift(leaves)),
                "the light ball rises H above where it was at the bounce", key="H",
                uses=("fall", "leaves", "rise"), eliminate=(H, u0, v2)),
        Step.of(eq(e, 1), "perfectly elastic balls", key="elastic", rule=Rule.GIVEN),
        Step.of(eq(H, _lift(ideal)), "for e = 1", key="H elastic", uses=("H", "elastic"),
                eliminate=(H, e)),
        Step.of(eq(H, _lift(frac(sub(mul(3, ratio_Mm), 1), add(ratio_Mm, 1)))),
                "divide top and bottom by m", key="H of ratio", uses=("H elastic",),
                eliminate=(H,)),
        Step.of(eq(sympy.Limit(H, ratio_Mm, sympy.oo), mul(9, h)),
                "as M/m grows without bound the light ball rises to 9 h: a limit, for "
                "perfectly elastic balls", key="limit", uses=("H of ratio",), eliminate=(H,)),
    )
    return Derivation(
        "ball_stack", "A light ball on a heavy one, dropped together", steps,
        assumptions=(Condition(sympy.Ne(M, m), "two different balls"),),
        notation=((ratio_Mm, M / m),),
    )
