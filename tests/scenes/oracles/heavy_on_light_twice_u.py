"""What the heavy-on-light lesson shows: the exact v1, v2 beside the limits u1 and 2 u1."""

from __future__ import annotations

import math
from typing import Any

from collision_core import collide
from oracles import Expected, collision_readouts
from scenes.kit.numbers import fmt

DEFAULTS = {"heavy-on-light-twice-u": {"m1": 10.0, "m2": 0.1, "u1": 2.0}}
CHANGED = {"m1": 3.0, "m2": 0.2, "u1": 1.2}
BAD = [
    ({"m1": 0.1, "m2": 10.0, "u1": 2.0}, "m1", "greater than m2"),
    ({"m1": 10.0, "m2": 0.1, "u1": 0.0}, "u1", "never meet"),
]


def expected(exp: Expected, p: Any) -> None:
    v1, v2, s = collision_readouts(exp, p.m1, p.m2, p.u1, 0.0)
    exp.add(fmt(p.m1 / p.m2), fmt(v1 / p.u1, signed=True), fmt(v2 / p.u1, signed=True),
            required=True)
    exp.add(fmt(v2 / p.u1), fmt(p.u1))  # the answer: v2 as a multiple of the u1 given
    lim1, lim2 = collide(math.inf, p.m2, p.u1, 0.0)
    exp.add(fmt(lim1, signed=True, scale=s), fmt(lim2, signed=True, scale=s), required=True)
