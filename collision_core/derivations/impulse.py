"""Landing from a jump: the speed at the floor, the impulse that stops the body, the average
force over the stop and the push of the floor (the module's section 7 example).

The module computes F = change of momentum / time: the *net* force, taken constant over the
stop. The floor pushes with that plus the weight, F_floor = F + W (the module's 5000 N is the
net force; the floor pushes with 5500 N).
"""

from __future__ import annotations

import sympy

from ._model import (
    Condition,
    Derivation,
    F,
    F_floor,
    J,
    Rule,
    Step,
    W,
    add,
    dt,
    eq,
    frac,
    g,
    h,
    m,
    mul,
    power,
    root,
    sub,
    v,
)

__all__ = ["landing"]


def landing() -> Derivation:
    """A body of mass m dropped through h lands at v = sqrt(2 g h); stopped in dt, the net
    force is F = m v/dt, F/W = sqrt(2 g h)/(g dt) times its weight, and the floor pushes with
    F + W."""
    half = sympy.S.Half
    steps = (
        Step.of(eq(mul(half, m, power(v, 2)), mul(m, g, h)),
                "falling from rest through h, potential energy becomes kinetic energy",
                key="fall", rule=Rule.LAW),
        Step.of(eq(v, root(mul(2, g, h))), "the speed at the floor", key="v",
                uses=("fall",), eliminate=(v,),
                conditions=(Condition(sympy.Gt(v, 0), "v is the speed at the floor, > 0"),)),
        Step.of(eq(J, mul(m, v)),
                "the impulse that stops the body is its change of momentum, from m v to 0",
                key="impulse", rule=Rule.LAW),
        Step.of(eq(F, frac(J, dt)),
                "change of momentum over the time of the stop: a constant net force",
                key="force", rule=Rule.LAW),
        Step.of(eq(W, mul(m, g)), "the weight", key="weight", rule=Rule.DEFINITION),
        Step.of(eq(sub(F_floor, W), F),
                "the net force is the floor's push up less the weight", key="net",
                rule=Rule.LAW),
        Step.of(eq(F_floor, add(F, W)), "so the floor pushes with the net force plus the weight",
                key="floor", uses=("net",), eliminate=(F_floor,)),
        Step.of(eq(frac(F, W), frac(root(mul(2, g, h)), mul(g, dt))),
                "the net force in weights: m cancels", key="in weights",
                uses=("v", "impulse", "force", "weight"), eliminate=(F, J, v, W)),
    )
    return Derivation("landing", "Landing from a jump: impulse and force", steps)
