"""What the landing lesson shows: the speed at the floor, the impulse, the net force of each
stop (F = change of momentum / time), how many weights it is, the floor's push (F plus the
weight), the graphs' ticks; every formula a step of the core's ``landing`` derivation, the
numeric ones proved by ``check_with``."""

from __future__ import annotations

from fractions import Fraction
from typing import Any

from collision_core import Body, average_force, impulse, landing_speed, momentum, simulate
from oracles import Expected
from scenes.kit.numbers import fmt

DEFAULTS = {"impulse-landing": {"m": 50.0, "h": 5.0, "g": 10.0, "stiff_stop": 0.1,
                                "bent_stop": 1.0}}
CHANGED = {"m": 60.0, "h": 3.2, "g": 9.8, "stiff_stop": 0.05, "bent_stop": 0.4}
_OK = DEFAULTS["impulse-landing"]
BAD = [
    ({**_OK, "m": 0.0}, "m", "must be > 0 kg"),
    ({**_OK, "h": -5.0}, "h", "must be > 0 m"),
    ({**_OK, "g": 0.0}, "g", "must be > 0"),
    ({**_OK, "stiff_stop": 1.0}, "stiff_stop", "less than bent_stop"),
    ({**_OK, "bent_stop": "long"}, "bent_stop", "a number"),
]


def expected(exp: Expected, p: Any) -> None:
    from collision_core.derivations import check_with, derivation, substitute
    from collision_core.derivations import symbols as sym

    v = landing_speed(p.h, p.g)
    # The fall is the core's run: it lands at that speed, after sqrt(2h/g).
    run = simulate([Body(float("inf"), 0.0, 0.0, radius=0.0), Body(p.m, p.h + 0.1, 0.0,
                                                                   radius=0.1)],
                   restitution=0.0, gravity=p.g)
    t_land = float(run.events[0].time)
    assert fmt(-float(run.events[0].u_j)) == fmt(v)
    J = impulse(p.m, -v, 0.0)
    assert fmt(J) == fmt(momentum(p.m, v))  # the change of momentum, m v to 0
    weight = p.m * p.g
    forces = [average_force(p.m, -v, 0.0, dt) for dt in (p.stiff_stop, p.bent_stop)]
    exp.add(fmt(p.m), fmt(p.h), fmt(p.g), fmt(J), fmt(p.stiff_stop), fmt(p.bent_stop),
            *(fmt(f) for f in forces), required=True)
    # In the formulas (whose numbers the tex check below pins) and the captions: the speed,
    # the floor's push, the weight, the force in weights, the time of the fall.
    exp.add(fmt(v), *(fmt(f + weight) for f in forces), fmt(weight),
            *(fmt(f / weight) for f in forces), fmt(t_land))
    top_t, top_f = max(p.stiff_stop, p.bent_stop), max(forces)
    exp.add(*(fmt(k * top_t / 2) for k in range(3)), *(fmt(k * top_f / 2) for k in range(3)),
            required=True)  # the graphs' ticks
    d = derivation("landing")
    q = {s: Fraction(repr(float(x))) for s, x in ((sym.m, p.m), (sym.h, p.h), (sym.g, p.g))}
    numeric = [substitute(d.step("v"), {sym.g: q[sym.g], sym.h: q[sym.h]}, digits=3,
                          key="v with numbers"),
               substitute(d.step("impulse"), {sym.m: q[sym.m], sym.v: v}, digits=3,
                          key="impulse with numbers")]
    for n, (dt, f) in enumerate(zip((p.stiff_stop, p.bent_stop), forces, strict=True)):
        numeric.append(substitute(d.step("force"), {sym.J: J, sym.dt: Fraction(repr(dt))},
                                  digits=3, key=f"force with numbers {n}"))
        numeric.append(substitute(d.step("floor"), {sym.F: f, sym.W: weight}, digits=3,
                                  key=f"floor with numbers {n}"))
    check_with(d, *numeric)
    exp.add("2")  # the 2 of sqrt(2 g h) in the formula with numbers
    exp.tex = {d.step(k).latex for k in ("fall", "v", "impulse")}
    exp.tex |= {s.latex for s in numeric}
