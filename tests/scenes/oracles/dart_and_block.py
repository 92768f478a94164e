"""What the dart-and-block lesson shows: the dart sticking (one velocity after), the energy
lost, the derivation of M/(m + M) with the numbers put in, checked against the readouts."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from collision_core import collide, fractional_energy_loss, kinetic_energy, kinetic_energy_lost
from oracles import Expected, chart_totals, percent_number
from scenes.kit.numbers import fmt

DEFAULTS = {"dart-and-block": {"m": 0.02, "v": 15.0, "M": 1.0}}
CHANGED = {"m": 0.05, "v": 8.0, "M": 0.45}
BAD = [
    ({"m": 0.02, "v": 0.0, "M": 1.0}, "v", "never meet"),
    ({"m": 0.02, "v": 15.0, "M": 0.0}, "M", "must be > 0 kg"),
    ({"m": -0.02, "v": 15.0, "M": 1.0}, "m", "must be > 0 kg"),
    ({"m": 0.02, "v": "fast", "M": 1.0}, "v", "a number"),
]


def expected(exp: Expected, p: Any) -> None:
    from collision_core.derivations import check_with, derivation, substitute
    from collision_core.derivations import symbols as sym

    v1, v2 = collide(p.m, p.M, p.v, 0.0, 0.0)
    assert v1 == v2  # stuck together: one velocity, V
    scale = max(abs(p.v), abs(v1))
    exp.add(fmt(p.m), fmt(p.M), fmt(p.v, signed=True, scale=scale),
            fmt(v2, signed=True, scale=scale), required=True)
    exp.add(fmt(p.v), fmt(v2, scale=scale))  # unsigned in the captions
    lost = kinetic_energy_lost(p.m, p.M, p.v, 0.0, 0.0)
    chart_totals(exp, (p.m, p.M), (p.v, 0.0), (v1, v2), lost=lost)
    k_before = kinetic_energy(p.m, p.v)
    k_after = kinetic_energy(p.m, v1) + kinetic_energy(p.M, v2)
    exp.add(fmt(k_before), fmt(k_after, scale=k_before), fmt(lost, scale=k_before),
            percent_number(fractional_energy_loss(p.m, p.M, p.v, 0.0, 0.0)), required=True)
    d = derivation("dart_and_block")
    given = {sym.m: Fraction(repr(p.m)), sym.M: Fraction(repr(p.M))}
    numeric = [substitute(d.step("V"), {**given, sym.v: Fraction(repr(p.v))}, digits=3,
                          key="V with numbers"),
               substitute(d.step("answer"), given, digits=3, key="answer with numbers")]
    check_with(d, *numeric)
    exp.tex = {s.latex for s in d} | {s.latex for s in numeric}
