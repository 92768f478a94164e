"""What the inside-the-collision lesson shows: the contact's duration and how long it lasts on
screen, the largest squeeze, the force at it, the impulses, the momentum that stays the same,
the energy stored and kept, and the velocities after each of the three collisions; all from
``collision_core.contact`` and ``collide``, not from the scene."""

from __future__ import annotations

from typing import Any

from collision_core import collide, contact, kinetic_energy, momentum
from oracles import Expected
from scenes.inside_the_collision import CONTACT_VIDEO_S
from scenes.kit.numbers import fmt
from scenes.kit.two_ball import SLOWDOWNS

DEFAULTS = {"inside-the-collision": {"m1": 0.5, "m2": 1.0, "u1": 0.6, "u2": 0.0, "k": 200.0,
                                     "e": 0.5}}
CHANGED = {"m1": 1.2, "m2": 0.8, "u1": 0.9, "u2": -0.3, "k": 650.0, "e": 0.7}
BAD = [
    ({**DEFAULTS["inside-the-collision"], "k": 0.0}, "k", "must be > 0 N/m"),
    ({**DEFAULTS["inside-the-collision"], "e": 0.05}, "e", "a spring and dashpot give no e"),
    ({**DEFAULTS["inside-the-collision"], "e": 1.0}, "e", "in [0.1353, 1)"),
    ({**DEFAULTS["inside-the-collision"], "u1": 0.0}, "u1", "never meet"),
    ({**DEFAULTS["inside-the-collision"], "m2": -1.0}, "m2", "must be > 0 kg"),
]


def expected(exp: Expected, p: Any) -> None:
    elastic = contact(p.m1, p.m2, p.u1, p.u2, stiffness=p.k, restitution=1.0)
    inelastic = contact(p.m1, p.m2, p.u1, p.u2, stiffness=p.k, restitution=p.e)
    # The lesson's pace: the smallest slowdown that makes the (longer) elastic contact last
    # CONTACT_VIDEO_S on screen.
    slowdown = next(float(s) for s in SLOWDOWNS if elastic.duration * s >= CONTACT_VIDEO_S)
    # The trolleys are named "trolley 1" and "trolley 2"; the force and energy axes start at 0.
    # The bumper's e is not shown (the kinds are named in words: e is a later lesson's), only
    # what it does: the energies and velocities below.
    exp.add("1", "2", "0")
    exp.add(fmt(p.m1), fmt(p.m2), fmt(p.k), fmt(p.u1, signed=True), required=True)
    exp.add(fmt(p.u2, signed=True, scale=max(abs(p.u1), abs(p.u2))), required=True)
    for c in (elastic, inelastic):
        scale = max(abs(x) for x in (p.u1, p.u2, c.v1, c.v2))
        exp.add(fmt(c.v1, signed=True, scale=scale), fmt(c.v2, signed=True, scale=scale),
                required=True)
        exp.add(fmt(c.impulse, signed=True, scale=c.impulse),
                fmt(-c.impulse, signed=True, scale=c.impulse), required=True)
    V = collide(p.m1, p.m2, p.u1, p.u2, 0.0)[1]
    exp.add(fmt(V, signed=True, scale=max(abs(p.u1), abs(p.u2), abs(V))), required=True)
    # The contact's time, and how long it lasts on screen; the largest squeeze (in cm), the
    # force there (the graph's scale), the energy in the spring there.
    exp.add(fmt(elastic.duration), fmt(elastic.max_overlap * 100), required=True)
    exp.add(fmt(elastic.duration * slowdown))  # said: how long it lasts on screen
    force = float(elastic.force(elastic.t_max_overlap))
    exp.add(fmt(force), fmt(-force), required=True)
    stored = float(elastic.energies(elastic.t_max_overlap)[1])
    # Momentum and energy: the total the bars keep, the energy kept by the inelastic bumper
    # and what its spring still holds when the trolleys part.
    total = momentum(p.m1, p.u1) + momentum(p.m2, p.u2)
    energy = kinetic_energy(p.m1, p.u1) + kinetic_energy(p.m2, p.u2)
    kept = kinetic_energy(p.m1, inelastic.v1) + kinetic_energy(p.m2, inelastic.v2)
    left = float(inelastic.energies(inelastic.duration)[1])
    exp.add(fmt(total, signed=True), fmt(energy), required=True)
    exp.add(fmt(total), fmt(stored), fmt(kept), fmt(left))  # said
