"""What the elastic-formulas lesson shows: the derivation of (7) and (8) from momentum and
kinetic energy, the module's example put into them, and that collision played out."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from collision_core import collide
from oracles import Expected, chart_totals, collision_readouts, equation_labels

DEFAULTS = {"elastic-collision-formulas": {"m1": 0.01, "m2": 0.03, "u1": 5.0, "u2": -5.0}}
CHANGED = {"m1": 0.5, "m2": 0.2, "u1": 3.0, "u2": -1.0}
BAD = [
    ({"m1": 0.01, "m2": 0.03, "u1": -5.0, "u2": 5.0}, "u1", "greater than u2"),
    ({"m1": 0.0, "m2": 0.03, "u1": 5.0, "u2": -5.0}, "m1", "must be > 0 kg"),
    ({"m1": 0.01, "m2": float("nan"), "u1": 5.0, "u2": -5.0}, "m2", "finite number"),
]


def expected(exp: Expected, p: Any) -> None:
    from collision_core.derivations import check_with, derivation, substitute
    from collision_core.derivations import symbols as sym

    collision_readouts(exp, p.m1, p.m2, p.u1, p.u2, table=False)
    chart_totals(exp, (p.m1, p.m2), (p.u1, p.u2), collide(p.m1, p.m2, p.u1, p.u2))
    d = derivation("elastic_velocities")
    equation_labels(exp, d)
    # The numbers as written in lessons.toml, put into (7) and (8); the checker proves each.
    given = {sym.m1: Fraction(repr(p.m1)), sym.m2: Fraction(repr(p.m2)),
             sym.u1: Fraction(repr(p.u1)), sym.u2: Fraction(repr(p.u2))}
    numeric = [substitute(d.step(k), given, digits=3, key=f"{k} with numbers")
               for k in ("(7)", "(8)")]
    check_with(d, *numeric)
    # The factorised (4) is too wide for one line at the smallest formula size: it is written
    # on two, its left side over the rest from its "=".
    broken = d.step("(4) factorised").latex
    left, _, right = broken.partition(" = ")
    exp.tex = ({s.latex for s in d} - {broken}) | {left, f"= {right}"} | \
        {s.latex for s in numeric}
