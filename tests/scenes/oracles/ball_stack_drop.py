"""What the ball-stack lesson shows: the light ball's rise above where it was at the bounce,
read from the core's simulation with gravity and the floor (the speed it leaves the stack
with), for e = 1 and for real balls; the ball_stack derivation's rise, its limit 9 h and the
formulas with the numbers put in (proved by ``check_with``)."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from collision_core import Body, simulate
from oracles import Expected
from scenes.kit.numbers import fmt

DEFAULTS = {"ball-stack-drop": {"M": 0.6, "m": 0.057, "h": 1.0, "g": 9.8, "e": 0.7,
                                "e_high": 0.75}}
CHANGED = {"M": 0.45, "m": 0.05, "h": 0.8, "g": 9.81, "e": 0.75, "e_high": 0.8}
_OK = DEFAULTS["ball-stack-drop"]
BAD = [
    ({**_OK, "m": 0.6}, "m", "less than M"),
    ({**_OK, "e": 1.0}, "e", "less than 1"),
    ({**_OK, "e": 1.2}, "e", "in [0, 1]"),
    ({**_OK, "e_high": 0.6}, "e_high", "in [e, 1]"),
    ({**_OK, "h": 0.0}, "h", "must be > 0 m"),
]


def rise(p: Any, e: float) -> float:
    """How high the light ball rises above where it was at the bounce, from the core's run:
    the speed it leaves the stack with, v, and v^2/(2 g). The balls' sizes do not matter."""
    R, r = 0.12, 0.033
    run = simulate([Body(math.inf, 0.0, 0.0, radius=0.0), Body(p.M, p.h + R, 0.0, radius=R),
                    Body(p.m, p.h + 2 * R + r, 0.0, radius=r)], restitution=e, gravity=p.g,
                   t_end=2.0)
    first, second = run.events[:2]
    assert (first.i, first.j, second.i, second.j) == (0, 1, 1, 2)
    assert first.time == second.time  # the two contacts at one instant
    return float(second.v_j) ** 2 / (2 * p.g)


def expected(exp: Expected, p: Any) -> None:
    from collision_core.derivations import check_with, derivation, substitute
    from collision_core.derivations import symbols as sym

    ideal, real, high = rise(p, 1.0), rise(p, p.e), rise(p, p.e_high)
    exp.add(fmt(p.M), fmt(p.m), fmt(p.h), fmt(p.g), fmt(p.e), fmt(p.e_high), fmt(ideal),
            fmt(real), fmt(high), required=True)
    exp.add("1", "3", "9")  # "e = 1", "about 3 m" (the module's figure), "9h"
    # The height axis: whole metres (or every 2 m), up to the top of the column, which holds
    # the ideal ball's flight (its rise and the drop) and the balls drawn larger than life.
    exp.add(*(fmt(float(k)) for k in range(2 * math.ceil(ideal + p.h) + 1)))
    d = derivation("ball_stack")
    q = {sym.M: Fraction(repr(p.M)), sym.m: Fraction(repr(p.m)), sym.h: Fraction(repr(p.h))}
    numeric = [substitute(d.step("H elastic"), q, digits=3, key="H elastic with numbers"),
               *(substitute(d.step("H"), {**q, sym.e: Fraction(repr(e))}, digits=3,
                            key=f"H with numbers {n}") for n, e in enumerate((p.e, p.e_high)))]
    check_with(d, *numeric)
    # The derivation's rises are the simulation's.
    for step, value in zip(numeric, (ideal, real, high), strict=True):
        assert fmt(float(step.value)) == fmt(value)
    exp.tex = {d.step(k).latex for k in ("H elastic", "limit", "H")} | {numeric[0].latex}
