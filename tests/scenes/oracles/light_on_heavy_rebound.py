"""What the light-on-heavy lesson shows: the exact rebound beside the limit, then the wall."""

from __future__ import annotations

import math
from typing import Any

from collision_core import collide, impulse, kinetic_energy
from oracles import Expected, collision_readouts
from scenes.kit.numbers import fmt

DEFAULTS = {"light-on-heavy-rebound": {"m1": 0.1, "m2": 10.0, "u1": 2.0}}
CHANGED = {"m1": 0.5, "m2": 4.0, "u1": 1.5}
BAD = [
    ({"m1": 0.0, "m2": 10.0, "u1": 2.0}, "m1", "must be > 0 kg"),
    ({"m1": 0.1, "m2": -1.0, "u1": 2.0}, "m2", "must be > 0 kg"),
    ({"m1": 0.1, "m2": 10.0, "u1": -2.0}, "u1", "never meet"),
    ({"m1": 20.0, "m2": 10.0, "u1": 2.0}, "m1", "less than m2"),
    ({"m1": float("nan"), "m2": 10.0, "u1": 2.0}, "m1", "finite number"),
    ({"m1": float("inf"), "m2": 10.0, "u1": 2.0}, "m1", "finite number"),
    ({"m1": True, "m2": 10.0, "u1": 2.0}, "m1", "a number"),
]


def expected(exp: Expected, p: Any) -> None:
    v1, v2, s = collision_readouts(exp, p.m1, p.m2, p.u1, 0.0)
    exp.add(fmt(p.m2 / p.m1), fmt(v1 / p.u1, signed=True), fmt(v2 / p.u1, signed=True),
            required=True)
    lim1, lim2 = collide(p.m1, math.inf, p.u1, 0.0)
    exp.add(fmt(lim1, signed=True, scale=s), fmt(lim2, signed=True, scale=s), required=True)
    w1, _, _ = collision_readouts(exp, p.m1, math.inf, p.u1, 0.0, table=False)
    exp.add(fmt(w1, signed=True), fmt(kinetic_energy(p.m1, p.u1)),
            fmt(kinetic_energy(p.m1, w1)), required=True)
    # The wall gives v1 = -u1 exactly, written without a coefficient; the momentum it takes.
    assert fmt(w1 / p.u1) == "\u22121"
    exp.add(fmt(abs(impulse(p.m1, p.u1, w1))))  # in a caption
