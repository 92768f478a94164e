"""What the energy-transfer lesson shows: the fraction of kinetic energy handed to a ball at
rest, read from the core's elastic collision (not from the formula the plot is drawn from),
at the three ratios it replays; the axes' ticks; the derivation's two forms of the fraction."""

from __future__ import annotations

import math
from typing import Any

from collision_core import collide, energy_transfer_fraction, kinetic_energy
from oracles import Expected, percent_number
from scenes.kit.numbers import fmt

DEFAULTS = {"energy-transfer": {"m2": 1.0, "u1": 2.0, "light_ratio": 0.01, "heavy_ratio": 100.0,
                                "ratio_min": 0.01, "ratio_max": 100.0}}
CHANGED = {"m2": 2.0, "u1": 1.5, "light_ratio": 0.1, "heavy_ratio": 10.0, "ratio_min": 0.001,
           "ratio_max": 1000.0}
_OK = DEFAULTS["energy-transfer"]
BAD = [
    ({**_OK, "u1": 0.0}, "u1", "never meet"),
    ({**_OK, "m2": -1.0}, "m2", "must be > 0 kg"),
    ({**_OK, "ratio_min": 0.5, "ratio_max": 10.0}, "ratio_max", "at least 100 times ratio_min"),
    ({**_OK, "light_ratio": 1.0}, "light_ratio", "in [ratio_min, 1)"),
    ({**_OK, "light_ratio": 0.001}, "light_ratio", "in [ratio_min, 1)"),
    ({**_OK, "heavy_ratio": 0.5}, "heavy_ratio", "in (1, ratio_max]"),
    ({**_OK, "ratio_min": 0.0}, "ratio_min", "must be > 0"),
]


def handed_over(m1: float, m2: float, u1: float) -> float:
    """K2'/K1 from the core's collision itself: ball 2's kinetic energy after over ball 1's
    before."""
    _, v2 = collide(m1, m2, u1, 0.0)
    return kinetic_energy(m2, v2) / kinetic_energy(m1, u1)


def expected(exp: Expected, p: Any) -> None:
    from collision_core.derivations import derivation

    k0 = math.ceil(math.log10(p.ratio_min) - 1e-9)
    k1 = math.floor(math.log10(p.ratio_max) + 1e-9)
    # The log axis: powers of ten, the first, 1 and the last always written (those between
    # every second or third one only, when the axis spans more than its width holds).
    exp.add(*(fmt(10.0**k) for k in range(k0, k1 + 1)))
    exp.add(fmt(10.0**k0), fmt(1.0), fmt(10.0**k1), required=True)
    exp.add(fmt(0.0), fmt(0.5), fmt(1.0), required=True)  # the fraction's axis
    exp.add(fmt(p.ratio_min), fmt(p.ratio_max))  # in a caption
    for ratio in (p.light_ratio, 1.0, p.heavy_ratio):
        m1 = ratio * p.m2
        fraction = handed_over(m1, p.m2, p.u1)
        # The plot's function and the collision agree to the number rule.
        assert fmt(fraction) == fmt(float(energy_transfer_fraction(m1, p.m2)))
        exp.add(fmt(m1), fmt(p.m2), fmt(ratio), fmt(fraction), required=True)
        exp.add(percent_number(fraction))  # in a caption
    exp.add(fmt(p.u1, signed=True), required=True)
    exp.tex = {derivation("energy_transfer").step(k).latex
               for k in ("fraction of masses", "fraction of ratio")}
