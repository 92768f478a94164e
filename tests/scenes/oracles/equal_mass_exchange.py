"""What the equal-mass lesson shows: two collisions of equal balls, velocities swapped."""

from __future__ import annotations

from typing import Any

from oracles import Expected, collision_readouts

#: The lesson module's numbers (lessons.toml must hold them).
DEFAULTS = {"equal-mass-exchange": {"m": 1.0, "u1": 2.0, "u2": 0.0, "second_u1": 2.0,
                                    "second_u2": -1.0}}
CHANGED = {"m": 2.5, "u1": 3.0, "u2": 0.5, "second_u1": 1.5, "second_u2": -2.5}
BAD = [
    ({"m": 1.0, "u1": 1.0, "u2": 2.0, "second_u1": 2.0, "second_u2": -1.0}, "u1",
     "greater than u2"),
    ({"m": 1.0, "u1": 2.0, "u2": 0.0, "second_u1": -1.0, "second_u2": -1.0}, "second_u1",
     "never meet"),
    ({"m": -1.0, "u1": 2.0, "u2": 0.0, "second_u1": 2.0, "second_u2": -1.0}, "m",
     "must be > 0 kg"),
]


def expected(exp: Expected, p: Any) -> None:
    collision_readouts(exp, p.m, p.m, p.u1, p.u2)
    collision_readouts(exp, p.m, p.m, p.second_u1, p.second_u2)
