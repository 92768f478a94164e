"""What the dart-and-block lesson shows: the dart sticking (one velocity after), the energy
lost, the derivation of M/(m + M) with the numbers put in, checked against the readouts; the
block's rise; the pellet's collision and its block's swing to H = V^2/(2g), at the angle the
height gives; and the derivation read backwards, v = ((m + M)/m) sqrt(2 g H)."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

from collision_core import (
    collide,
    fractional_energy_loss,
    kinetic_energy,
    kinetic_energy_lost,
    swing_height,
)
from oracles import Expected, chart_totals, percent_number
from scenes.kit.numbers import fmt

DEFAULTS = {"dart-and-block": {"m": 0.02, "v": 15.0, "M": 1.0, "pellet_m": 0.01,
                               "pellet_v": 300.0, "pellet_M": 2.0, "L": 0.5, "g": 9.8}}
CHANGED = {"m": 0.05, "v": 8.0, "M": 0.45, "pellet_m": 0.004, "pellet_v": 450.0,
           "pellet_M": 1.5, "L": 0.8, "g": 9.81}
_GOOD = DEFAULTS["dart-and-block"]
BAD = [
    ({**_GOOD, "v": 0.0}, "v", "never meet"),
    ({**_GOOD, "M": 0.0}, "M", "must be > 0 kg"),
    ({**_GOOD, "m": -0.02}, "m", "must be > 0 kg"),
    ({**_GOOD, "v": "fast"}, "v", "a number"),
    ({**_GOOD, "L": 0.0}, "L", "must be > 0 m"),
    ({**_GOOD, "pellet_v": 900.0}, "pellet_v", "no higher than its strings' pivots"),
]


def expected(exp: Expected, p: Any) -> None:
    from collision_core.derivations import check_with, derivation, substitute
    from collision_core.derivations import symbols as sym

    v1, v2 = collide(p.m, p.M, p.v, 0.0, 0.0)
    assert v1 == v2  # stuck together: one velocity, V
    scale = max(abs(p.v), abs(v1))
    exp.add(fmt(p.m), fmt(p.M), fmt(p.v, signed=True, scale=scale),
            fmt(v2, signed=True, scale=scale), fmt(p.L), fmt(p.g), required=True)
    exp.add(fmt(p.v), fmt(v2, scale=scale))  # unsigned in the captions
    lost = kinetic_energy_lost(p.m, p.M, p.v, 0.0, 0.0)
    chart_totals(exp, (p.m, p.M), (p.v, 0.0), (v1, v2), lost=lost)
    k_before = kinetic_energy(p.m, p.v)
    k_after = kinetic_energy(p.m, v1) + kinetic_energy(p.M, v2)
    exp.add(fmt(k_before), fmt(k_after, scale=k_before), fmt(lost, scale=k_before),
            percent_number(fractional_energy_loss(p.m, p.M, p.v, 0.0, 0.0)), required=True)
    # The module's block rises V^2/(2g), said in mm.
    exp.add(fmt(swing_height(v2, p.g) * 1000))
    # The pellet: its collision, its block's swing (the height, and the angle it gives).
    w1, w2 = collide(p.pellet_m, p.pellet_M, p.pellet_v, 0.0, 0.0)
    assert w1 == w2
    scale_2 = max(abs(p.pellet_v), abs(w2))
    exp.add(fmt(p.pellet_m), fmt(p.pellet_M), fmt(p.pellet_v, signed=True, scale=scale_2),
            fmt(w2, signed=True, scale=scale_2), required=True)
    H = swing_height(w2, p.g)
    exp.add(fmt(H), required=True)
    exp.add(fmt(math.degrees(math.acos(1.0 - H / p.L))))  # said
    d = derivation("dart_and_block")
    given = {sym.m: Fraction(repr(p.m)), sym.M: Fraction(repr(p.M))}
    g = Fraction(repr(p.g))
    numeric = [
        substitute(d.step("answer"), given, digits=3, key="answer with numbers"),
        substitute(d.step("H"), {sym.V: v2, sym.g: g}, digits=3, key="H with numbers"),
        substitute(d.step("v from H"), {sym.m: Fraction(repr(p.pellet_m)),
                                        sym.M: Fraction(repr(p.pellet_M)), sym.g: g,
                                        sym.H: H}, digits=3, key="v from H with numbers"),
    ]
    check_with(d, *numeric)
    exp.add(fmt(float(numeric[2].value)))  # said: the speed the height gives back
    exp.tex = {s.latex for s in d if s.key not in ("Delta K", "fraction")} | \
        {s.latex for s in numeric}
