"""What the rebound lesson shows: the apexes e^(2n) h, and the derivation of e = sqrt(h'/h)."""

from __future__ import annotations

from typing import Any

from collision_core import bounce_schedule, restitution_from_heights
from oracles import Expected
from scenes.kit.numbers import fmt

DEFAULTS = {"rebound-height-derivation": {"h": 1.0, "h_rebound": 0.6, "g": 9.8, "bounces": 4}}
CHANGED = {"h": 2.0, "h_rebound": 0.9, "g": 10.0, "bounces": 3}
BAD = [
    ({"h": 0.0, "h_rebound": 0.6, "g": 9.8, "bounces": 4}, "h", "must be > 0 m"),
    ({"h": 1.0, "h_rebound": 1.2, "g": 9.8, "bounces": 4}, "h_rebound", "in (0, h]"),
    ({"h": 1.0, "h_rebound": 0.0, "g": 9.8, "bounces": 4}, "h_rebound",
     "e = √(h_rebound/h) is in (0, 1]"),
    ({"h": 1.0, "h_rebound": 0.6, "g": 0.0, "bounces": 4}, "g", "must be > 0"),
    ({"h": 1.0, "h_rebound": 0.6, "g": 9.8, "bounces": 0}, "bounces", "whole number from 1"),
    ({"h": 1.0, "h_rebound": 0.6, "g": 9.8, "bounces": 2.5}, "bounces", "whole number from 1"),
]


def expected(exp: Expected, p: Any) -> None:
    from collision_core.derivations import derivation, rebound_height_substitution
    from scenes.rebound_height_derivation import nice_step

    e = restitution_from_heights(p.h, p.h_rebound)
    apexes = bounce_schedule(p.h, e, p.g, p.bounces).apex_heights
    exp.add(fmt(p.h), fmt(p.g), *(fmt(float(x)) for x in apexes), required=True)
    exp.add(fmt(e))  # in the captions
    step = nice_step(p.h)
    exp.add(*(fmt(k * step) for k in range(int(p.h / step + 1e-9) + 1)))
    exp.tex = {s.latex for s in derivation("rebound_height")}
    exp.tex.add(rebound_height_substitution(p.h, p.h_rebound, digits=3, height_digits=3).latex)
