"""What the restitution lesson shows: three lanes, one per e; in each the speed of separation,
e read back from the lane's velocities, the kinetic energy kept and the share lost, and the
total momentum before and after (the same in every lane)."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from collision_core import collide, fractional_energy_loss, kinetic_energy, momentum
from oracles import Expected, percent_number
from scenes.kit.numbers import fmt

DEFAULTS = {"restitution-compared": {"m1": 0.01, "m2": 0.03, "u1": 5.0, "u2": -5.0,
                                     "e_top": 1.0, "e_middle": 0.5, "e_bottom": 0.0}}
CHANGED = {"m1": 1.0, "m2": 2.0, "u1": 2.0, "u2": 0.0, "e_top": 0.9, "e_middle": 0.4,
           "e_bottom": 0.1}
_OK = DEFAULTS["restitution-compared"]
BAD = [
    ({**_OK, "e_top": 1.5}, "e_top", "in [0, 1]"),
    ({**_OK, "e_middle": 1.0}, "e_middle", "less than e_top"),
    ({**_OK, "e_bottom": 0.5}, "e_bottom", "less than e_middle"),
    ({**_OK, "u1": -5.0, "u2": 5.0}, "u1", "never meet"),
    ({**_OK, "m2": 0.0}, "m2", "must be > 0 kg"),
]


def expected(exp: Expected, p: Any) -> None:
    from collision_core.derivations import check_with, derivation, substitute
    from collision_core.derivations import symbols as sym

    d = derivation("restitution_general")
    es = (p.e_top, p.e_middle, p.e_bottom)
    top = collide(p.m1, p.m2, p.u1, p.u2, es[0])
    s_top = max(abs(x) for x in (p.u1, p.u2, *top))
    exp.add(fmt(p.m1), fmt(p.m2), fmt(p.u1, signed=True, scale=s_top),
            fmt(p.u2, signed=True, scale=s_top), required=True)
    exp.add(fmt(p.u1 - p.u2, scale=s_top))  # the speed of approach, in a caption
    before = kinetic_energy(p.m1, p.u1) + kinetic_energy(p.m2, p.u2)
    exp.add(fmt(before), required=True)
    # Why the least elastic lane keeps some: the total momentum, its velocity after, the
    # kinetic energy it keeps.
    total = momentum(p.m1, p.u1) + momentum(p.m2, p.u2)
    low = collide(p.m1, p.m2, p.u1, p.u2, es[-1])
    exp.add(fmt(total, signed=True), fmt(low[1], signed=True,
                                         scale=max(abs(x) for x in (p.u1, p.u2, *low))),
            fmt(kinetic_energy(p.m1, low[0]) + kinetic_energy(p.m2, low[1])))  # a caption
    exp.tex = set()
    for e in es:
        v1, v2 = collide(p.m1, p.m2, p.u1, p.u2, e)
        s = max(abs(x) for x in (p.u1, p.u2, v1, v2))
        after = kinetic_energy(p.m1, v1) + kinetic_energy(p.m2, v2)
        exp.add(fmt(e), fmt(v2 - v1, scale=s), fmt(after, scale=before), required=True)
        lost = fractional_energy_loss(p.m1, p.m2, p.u1, p.u2, e)
        if fmt(lost, scale=1.0) != "0":
            exp.add(percent_number(lost), required=True)  # the share lost, beside its bar
        # The lane's total momentum before and after, each from the balls' own momenta.
        balls = [momentum(m, x) for m, x in ((p.m1, p.u1), (p.m2, p.u2), (p.m1, v1),
                                             (p.m2, v2))]
        sp = max(abs(x) for x in balls)
        exp.add(fmt(math.fsum(balls[:2]), signed=True, scale=sp),
                fmt(math.fsum(balls[2:]), signed=True, scale=sp), required=True)
        exact = collide(*(Fraction(repr(x)) for x in (p.m1, p.m2, p.u1, p.u2, e)))
        step = substitute(d.step("e"), {sym.u1: Fraction(repr(p.u1)),
                                        sym.u2: Fraction(repr(p.u2)), sym.v1: exact[0],
                                        sym.v2: exact[1]},
                          digits=3, key="e with numbers")
        check_with(d, step)
        exp.tex.add(step.latex)
