"""Collisions that lose kinetic energy: any restitution e, and the dart stuck in a block.

The lesson's dart-and-block example stops before its answer; the fraction of kinetic energy
lost when a dart sticks in a block at rest is M/(m + M). Its block hangs from a string: the
pair swings up to H = V^2/(2g), so the dart's speed follows from the height,
v = ((m + M)/m) sqrt(2 g H) (the ballistic pendulum).
"""

from __future__ import annotations

import sympy

from ._model import (
    Condition,
    Derivation,
    H,
    K_f,
    K_i,
    K_lost,
    M,
    Rule,
    Step,
    V,
    add,
    e,
    eq,
    frac,
    g,
    m,
    m1,
    m2,
    mu,
    mul,
    power,
    ratio_21,
    root,
    sub,
    u1,
    u2,
    v,
    v1,
    v2,
    v_cm,
)

__all__ = ["dart_and_block", "restitution_general"]

HALF = sympy.S.Half


def _kinetic(mass: sympy.Expr, speed: sympy.Expr) -> sympy.Expr:
    return mul(HALF, mass, power(speed, 2))


def restitution_general() -> Derivation:
    """Velocities after a collision with any restitution e, in the centre-of-mass form, the
    kinetic energy lost, (1/2) mu (1 - e^2) (u1 - u2)^2, and the wall as the limit m2/m1 -> oo."""
    one_plus_e = add(1, e)
    steps = (
        Step.of(eq(add(mul(m1, u1), mul(m2, u2)), add(mul(m1, v1), mul(m2, v2))),
                "momentum is conserved in every collision", label="(1)", rule=Rule.LAW),
        Step.of(eq(e, frac(sub(v2, v1), sub(u1, u2))),
                "coefficient of restitution: speed of separation over speed of approach",
                key="e", rule=Rule.LAW),
        Step.of(eq(v_cm, frac(add(mul(m1, u1), mul(m2, u2)), add(m1, m2))),
                "velocity of the centre of mass", key="v_cm", rule=Rule.DEFINITION),
        Step.of(eq(v1, sub(mul(one_plus_e, v_cm), mul(e, u1))),
                "solve (1) and e together for v1", key="v1",
                uses=("(1)", "e", "v_cm"), eliminate=(v1, v2, v_cm)),
        Step.of(eq(v2, sub(mul(one_plus_e, v_cm), mul(e, u2))),
                "... and for v2", key="v2",
                uses=("(1)", "e", "v_cm"), eliminate=(v1, v2, v_cm)),
        Step.of(eq(mu, frac(mul(m1, m2), add(m1, m2))), "the reduced mass", key="mu",
                rule=Rule.DEFINITION),
        Step.of(eq(K_lost, sub(add(_kinetic(m1, u1), _kinetic(m2, u2)),
                               add(_kinetic(m1, v1), _kinetic(m2, v2)))),
                "kinetic energy lost: before minus after", key="Delta K",
                rule=Rule.DEFINITION),
        Step.of(eq(K_lost, mul(HALF, mu, sub(1, power(e, 2)), power(sub(u1, u2), 2))),
                "put in v1 and v2; nothing is lost only when e = 1", key="loss",
                uses=("Delta K", "v1", "v2", "v_cm", "mu"),
                eliminate=(K_lost, v1, v2, v_cm, mu)),
        Step.of(eq(v_cm, frac(add(u1, mul(u2, ratio_21)), add(1, ratio_21))),
                "divide top and bottom of v_cm by m1", key="v_cm of ratio",
                uses=("v_cm",), eliminate=(v_cm,)),
        Step.of(eq(sympy.Limit(v1, ratio_21, sympy.oo), sub(mul(one_plus_e, u2), mul(e, u1))),
                "a fixed wall or floor is the limit of an infinitely heavy second body",
                key="wall", uses=("v1", "v_cm of ratio"), eliminate=(v1, v_cm)),
    )
    return Derivation(
        "restitution_general", "Collisions with any coefficient of restitution", steps,
        assumptions=(Condition(sympy.Ne(u1, u2), "the bodies approach each other "
                               "(u1 != u2), so there is a collision"),),
        notation=((ratio_21, m2 / m1),),
    )


def dart_and_block() -> Derivation:
    """A dart of mass m at speed v sticks in a block of mass M at rest: V = m v/(m + M), and
    the fraction of kinetic energy lost is M/(m + M). The block hangs from a string: in the
    swing the string does no work, so the pair rises to H = V^2/(2g), and the dart's speed
    follows from the height, v = ((m + M)/m) sqrt(2 g H)."""
    loss_fraction = frac(K_lost, K_i)
    steps = (
        Step.of(eq(mul(m, v), mul(add(m, M), V)),
                "momentum is conserved: the block is at rest before, and dart and block move "
                "together after", key="momentum", rule=Rule.LAW),
        Step.of(eq(V, frac(mul(m, v), add(m, M))), "divide by m + M", key="V",
                uses=("momentum",), eliminate=(V,)),
        Step.of(eq(K_i, _kinetic(m, v)), "kinetic energy before", key="K_i",
                rule=Rule.DEFINITION),
        Step.of(eq(K_f, _kinetic(add(m, M), V)), "kinetic energy after", key="K_f",
                rule=Rule.DEFINITION),
        Step.of(eq(K_f, mul(frac(m, add(m, M)), K_i)), "put in V", key="K_f of K_i",
                uses=("K_i", "K_f", "V"), eliminate=(K_i, K_f, V)),
        Step.of(eq(K_lost, sub(K_i, K_f)), "kinetic energy lost", key="Delta K",
                rule=Rule.DEFINITION),
        Step.of(eq(loss_fraction, sub(1, frac(m, add(m, M)))),
                "fractional loss: divide by the kinetic energy before", key="fraction",
                uses=("Delta K", "K_f of K_i"), eliminate=(K_lost, K_f)),
        Step.of(eq(loss_fraction, frac(M, add(m, M))),
                "the fraction of kinetic energy lost; a heavy block takes nearly all of it",
                key="answer", uses=("fraction",), eliminate=(K_lost,)),
        Step.of(eq(mul(HALF, add(m, M), power(V, 2)), mul(add(m, M), g, H)),
                "in the swing the string does no work: the kinetic energy after the sticking "
                "becomes potential energy at the top", key="swing", rule=Rule.LAW),
        Step.of(eq(H, frac(power(V, 2), mul(2, g))), "the height of the swing", key="H",
                uses=("swing",), eliminate=(H,)),
        Step.of(eq(v, mul(frac(add(m, M), m), root(mul(2, g, H)))),
                "the dart's speed from the height: V from the swing, then v from the momentum",
                key="v from H", uses=("momentum", "swing"), eliminate=(v, V),
                conditions=(Condition(sympy.Gt(V, 0), "the block swings off forwards, V > 0"),)),
    )
    return Derivation(
        "dart_and_block", "A dart sticks in a block at rest: the kinetic energy lost", steps,
        assumptions=(Condition(sympy.Ne(v, 0), "the dart moves (v != 0), so it has kinetic "
                               "energy to lose"),),
    )
