"""Elastic collisions: equations (1)-(8) of the lesson, its special cases, and energy transfer.

The lesson's step before (7) reads ``v1 (m1 + m2) = u1 (m1 - m2) + 2 m1 m2``; the last term is
``2 m2 u2`` (the misprint does not even have units of momentum), and only the corrected step is
shown. Special cases 2 and 3 are limits of exact results, shown as limits.
"""

from __future__ import annotations

import sympy

from ._model import (
    K_1,
    Condition,
    Derivation,
    K_2_after,
    Rule,
    Step,
    a,
    add,
    b,
    eq,
    frac,
    m1,
    m2,
    mul,
    neg,
    power,
    ratio_12,
    ratio_21,
    sub,
    u1,
    u2,
    v1,
    v2,
)

__all__ = ["elastic_velocities", "energy_transfer", "special_cases"]

HALF = sympy.S.Half
RATIOS = ((ratio_21, m2 / m1), (ratio_12, m1 / m2))


def _kinetic(mass: sympy.Expr, speed: sympy.Expr) -> sympy.Expr:
    return mul(HALF, mass, power(speed, 2))


def _masses_over_sum(a: sympy.Expr, b: sympy.Expr) -> sympy.Expr:
    return frac(sub(a, b), add(a, b))


def _v1_of_7() -> sympy.Expr:
    return add(mul(u1, _masses_over_sum(m1, m2)), frac(mul(2, m2, u2), add(m1, m2)))


def _v2_of_8() -> sympy.Expr:
    return sub(frac(mul(2, m1, u1), add(m1, m2)), mul(u2, _masses_over_sum(m1, m2)))


def elastic_velocities() -> Derivation:
    """From momentum (1) and kinetic energy (2) to the velocities after the collision, (7)-(8)."""
    steps = (
        Step.of(
            eq(add(mul(m1, u1), mul(m2, u2)), add(mul(m1, v1), mul(m2, v2))),
            "momentum is conserved in every collision",
            label="(1)", rule=Rule.LAW,
        ),
        Step.of(
            eq(add(_kinetic(m1, u1), _kinetic(m2, u2)), add(_kinetic(m1, v1), _kinetic(m2, v2))),
            "the collision is elastic, so kinetic energy is conserved too",
            label="(2)", rule=Rule.LAW,
        ),
        Step.of(
            eq(mul(m1, sub(u1, v1)), mul(m2, sub(v2, u2))),
            "collect each body's terms of (1)",
            label="(3)", uses=("(1)",), eliminate=(v2,),
        ),
        Step.of(
            eq(mul(m1, sub(power(u1, 2), power(v1, 2))), mul(m2, sub(power(v2, 2), power(u2, 2)))),
            "multiply (2) by 2 and collect each body's terms",
            label="(4)", uses=("(2)",), eliminate=(v2,),
        ),
        Step.of(
            eq(sub(power(a, 2), power(b, 2)), mul(sub(a, b), add(a, b))),
            "a difference of two squares is a product: the algebra (4) needs",
            key="a^2 - b^2", uses=(),
        ),
        Step.of(
            eq(mul(m1, sub(u1, v1), add(u1, v1)), mul(m2, sub(v2, u2), add(v2, u2))),
            "(4) with each difference of squares written as a product (a^2 - b^2 above)",
            key="(4) factorised", uses=("(4)",), eliminate=(v2,),
        ),
        Step.of(
            eq(add(u1, v1), add(v2, u2)),
            "divide (4), factorised, by (3)",
            key="(4)/(3)", uses=("(3)", "(4) factorised"), eliminate=(v1, v2),
            conditions=(Condition(sympy.Ne(u1, v1), "the first body's velocity changes "
                                  "(u1 != v1), so we may divide by u1 - v1"),),
        ),
        Step.of(
            eq(sub(u1, u2), sub(v2, v1)),
            "rearrange",
            label="(5)", uses=("(4)/(3)",), eliminate=(v1,),
        ),
        Step.of(
            eq(sub(u1, u2), neg(sub(v1, v2))),
            "relative velocity after is equal and opposite to relative velocity before",
            label="(6)", uses=("(5)",), eliminate=(v1,),
        ),
        Step.of(
            eq(mul(v1, add(m1, m2)), add(mul(u1, sub(m1, m2)), mul(2, m2, u2))),
            "from (6), v2 = v1 + u1 - u2; put it into (3) and collect v1",
            key="before (7)", uses=("(3)", "(6)"), eliminate=(v1, v2),
        ),
        Step.of(
            eq(v1, _v1_of_7()),
            "divide by m1 + m2",
            label="(7)", uses=("before (7)",), eliminate=(v1,),
        ),
        Step.of(
            eq(v2, _v2_of_8()),
            "put (7) into v2 = v1 + u1 - u2, from (6)",
            label="(8)", uses=("(6)", "(7)"), eliminate=(v1, v2),
        ),
    )
    return Derivation(
        "elastic_velocities", "Velocities after an elastic collision in one dimension", steps
    )


def special_cases() -> Derivation:
    """Equal masses swap velocities; a light or heavy body on one at rest, as exact values
    for every mass ratio and as limits (case 2 needs m2 >> m1, not just m2 > m1)."""
    rest = "a light body on a heavy one at rest"
    steps = (
        Step.of(eq(v1, _v1_of_7()), "equation (7)", label="(7)",
                uses=("elastic_velocities:(7)",), eliminate=(v1,)),
        Step.of(eq(v2, _v2_of_8()), "equation (8)", label="(8)",
                uses=("elastic_velocities:(8)",), eliminate=(v2,)),
        Step.of(eq(m1, m2), "case 1: equal masses", key="case 1", rule=Rule.GIVEN),
        Step.of(eq(v1, u2), "put m2 = m1 into (7)", key="case 1 v1",
                uses=("(7)", "case 1"), eliminate=(v1, m2)),
        Step.of(eq(v2, u1), "put m2 = m1 into (8): equal masses swap velocities",
                key="case 1 v2", uses=("(8)", "case 1"), eliminate=(v2, m2)),
        Step.of(eq(u2, 0), "cases 2 and 3: the second body is at rest", key="at rest",
                rule=Rule.GIVEN),
        Step.of(eq(v1, mul(u1, _masses_over_sum(m1, m2))),
                "put u2 = 0 into (7): exact for every mass ratio", key="exact v1",
                uses=("(7)", "at rest"), eliminate=(v1, u2)),
        Step.of(eq(v2, frac(mul(2, m1, u1), add(m1, m2))),
                "put u2 = 0 into (8): exact for every mass ratio", key="exact v2",
                uses=("(8)", "at rest"), eliminate=(v2, u2)),
        Step.of(eq(v1, mul(u1, frac(sub(1, ratio_21), add(1, ratio_21)))),
                "divide top and bottom by m1", key="case 2 v1",
                uses=("exact v1",), eliminate=(v1,)),
        Step.of(eq(v2, frac(mul(2, u1), add(1, ratio_21))),
                "divide top and bottom by m1", key="case 2 v2",
                uses=("exact v2",), eliminate=(v2,)),
        Step.of(eq(sympy.Limit(v1, ratio_21, sympy.oo), neg(u1)),
                f"case 2, {rest}: as m2/m1 grows without bound it bounces back at the same "
                "speed; for a finite ratio v1 is only close to -u1", key="case 2 limit v1",
                uses=("case 2 v1",), eliminate=(v1,)),
        Step.of(eq(sympy.Limit(v2, ratio_21, sympy.oo), 0),
                "... and the heavy body stays (nearly) at rest", key="case 2 limit v2",
                uses=("case 2 v2",), eliminate=(v2,)),
        Step.of(eq(v1, mul(u1, frac(sub(ratio_12, 1), add(ratio_12, 1)))),
                "divide top and bottom by m2", key="case 3 v1",
                uses=("exact v1",), eliminate=(v1,)),
        Step.of(eq(v2, frac(mul(2, u1, ratio_12), add(ratio_12, 1))),
                "divide top and bottom by m2", key="case 3 v2",
                uses=("exact v2",), eliminate=(v2,)),
        Step.of(eq(sympy.Limit(v1, ratio_12, sympy.oo), u1),
                "case 3, a heavy body on a light one at rest: as m1/m2 grows without bound "
                "the heavy body keeps its velocity", key="case 3 limit v1",
                uses=("case 3 v1",), eliminate=(v1,)),
        Step.of(eq(sympy.Limit(v2, ratio_12, sympy.oo), mul(2, u1)),
                "... and the light one leaves at twice that velocity", key="case 3 limit v2",
                uses=("case 3 v2",), eliminate=(v2,)),
    )
    return Derivation(
        "special_cases", "Special cases: equal masses, and limits of very unequal masses",
        steps, notation=RATIOS,
    )


def energy_transfer() -> Derivation:
    """The fraction of kinetic energy an elastic collision hands to a body at rest,
    4 m1 m2 / (m1 + m2)^2, which is largest (all of it) for equal masses."""
    fraction = frac(K_2_after, K_1)
    steps = (
        Step.of(eq(u2, 0), "the second body is at rest", key="at rest", rule=Rule.GIVEN),
        Step.of(eq(v2, _v2_of_8()), "equation (8)", label="(8)",
                uses=("elastic_velocities:(8)",), eliminate=(v2,)),
        Step.of(eq(v2, frac(mul(2, m1, u1), add(m1, m2))), "put u2 = 0 into (8)", key="v2",
                uses=("(8)", "at rest"), eliminate=(v2, u2)),
        Step.of(eq(K_1, _kinetic(m1, u1)), "kinetic energy of the first body before",
                key="K_1", rule=Rule.DEFINITION),
        Step.of(eq(K_2_after, _kinetic(m2, v2)), "kinetic energy of the second body after",
                key="K_2'", rule=Rule.DEFINITION),
        Step.of(eq(fraction, frac(_kinetic(m2, v2), _kinetic(m1, u1))),
                "the fraction of kinetic energy handed over", key="fraction",
                uses=("K_1", "K_2'"), eliminate=(K_1, K_2_after)),
        Step.of(eq(fraction, frac(mul(4, m1, m2), power(add(m1, m2), 2))),
                "put in v2", key="fraction of masses",
                uses=("fraction", "v2"), eliminate=(K_2_after, v2)),
        Step.of(eq(fraction, frac(mul(4, ratio_12), power(add(1, ratio_12), 2))),
                "divide top and bottom by m2^2", key="fraction of ratio",
                uses=("fraction of masses",), eliminate=(K_2_after,)),
        Step.of(eq(sub(1, fraction), frac(power(sub(m1, m2), 2), power(add(m1, m2), 2))),
                "subtract from 1: (m1 + m2)^2 - 4 m1 m2 = (m1 - m2)^2", key="shortfall",
                uses=("fraction of masses",), eliminate=(K_2_after,)),
        Step.of(sympy.Le(fraction, 1, evaluate=False),
                "a square is never negative, so at most all the energy is handed over; "
                "the shortfall (m1 - m2)^2 is zero only for m1 = m2", key="at most 1",
                uses=("shortfall",), eliminate=(K_2_after,)),
        Step.of(eq(m1, m2), "equal masses", key="equal masses", rule=Rule.GIVEN),
        Step.of(eq(fraction, 1), "equal masses hand over all the kinetic energy",
                key="all of it", uses=("fraction of masses", "equal masses"),
                eliminate=(K_2_after, m2)),
    )
    return Derivation(
        "energy_transfer", "Kinetic energy handed to a body at rest", steps,
        assumptions=(Condition(sympy.Ne(u1, 0), "the first body moves (u1 != 0), so it has "
                               "kinetic energy to hand over"),),
        notation=RATIOS,
    )
