"""Stress tests at the edges of the float range: no intermediate may spoil a representable result.

The two-body stress tests keep speeds in [1e-100, 1e8] m/s, where every product is a normal
float. Here masses, speeds, times and heights take any positive float magnitude, subnormal to
the largest, so squares underflow and differences overflow on the way. The rule the core states
(:mod:`collision_core._scaled`): a result that is a normal float is within a few units in the last
place of the exact one; a result below the normal range is within a few subnormal steps
``2^-1074``; a result beyond the largest float is ``inf``; nothing raises or returns NaN.
Oracles: exact ``Fraction`` arithmetic on the very floats given, and ``Decimal`` square roots.
"""

from __future__ import annotations

import math
import warnings
from decimal import Decimal, localcontext
from fractions import Fraction

import numpy as np
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from collision_core import (
    average_force,
    fractional_energy_loss,
    impulse,
    kinetic_energy,
    kinetic_energy_lost,
    landing_speed,
    restitution,
    restitution_from_heights,
)

STRESS = settings.get_profile("collision_core.stress")

U = Fraction(1, 2**53)
FLOAT_MAX = Fraction(1.7976931348623157e308)
#: The exact values that round to the largest float rather than to inf.
ROUNDS_TO_INF = FLOAT_MAX + FLOAT_MAX * U
SUBNORMAL_STEP = Fraction(2.0**-1074)
#: Roundings of each formula on the mantissas: as the plain formula's (the two-body stress
#: tests derive them), plus one for the final rescaling when the result is subnormal.
KE_ULPS = 3
KE_LOST_ULPS = 12
LOSS_FRACTION_ULPS = 16
IMPULSE_ULPS = 3
FORCE_ULPS = 4
RESTITUTION_ULPS = 4
SQRT_ULPS = 3

magnitudes = st.floats(min_value=5e-324, max_value=1.7976931348623157e308)
signed = st.builds(lambda negative, x: -x if negative else x, st.booleans(), magnitudes)
speeds = st.one_of(st.just(0.0), signed)
restitutions = st.one_of(st.sampled_from([0.0, 0.5, 1.0]), st.floats(0.0, 1.0))


def shown(x: Fraction) -> str:
    """A Fraction of any size as a short decimal (float() would overflow)."""
    if x == 0:
        return "0"
    exponent = math.floor(math.log10(abs(x.numerator)) - math.log10(x.denominator))
    return f"{float(x / Fraction(10) ** exponent):.6g}e{exponent}"


def check(got: float, exact: Fraction, ulps: int, *, subnormal_steps: int = 2) -> None:
    """``got`` is the exact value within ``ulps`` relative roundings and a few subnormal steps;
    ``inf`` (of the right sign) exactly when the exact value rounds beyond the largest float."""
    assert not math.isnan(got), f"NaN for exact {shown(exact)}"
    if abs(exact) >= ROUNDS_TO_INF:
        assert got == (math.inf if exact > 0 else -math.inf), f"{got!r} for exact {shown(exact)}"
        return
    assert math.isfinite(got), f"{got!r} for the representable exact {shown(exact)}"
    error = abs(Fraction(got) - exact)
    assert error <= ulps * U * abs(exact) + subnormal_steps * SUBNORMAL_STEP, (
        f"{got!r} vs exact {shown(exact)}: error {shown(error)}")


def exact_sqrt(x: Fraction) -> Fraction:
    with localcontext() as ctx:
        ctx.prec = 60
        ctx.Emin, ctx.Emax = -999999, 999999
        return Fraction((Decimal(x.numerator) / Decimal(x.denominator)).sqrt())


def quietly(f, *args):  # type: ignore[no-untyped-def]
    """``f(*args)`` as a float and on one-element arrays (same bits), refusing any warning."""
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        scalar = f(*args)
        array = f(*(np.array([a]) for a in args))
    assert float(array[0]).hex() == float(scalar).hex()
    return scalar


@STRESS
@given(m=magnitudes, v=speeds)
@example(m=1.0e308, v=1.5)  # m v^2 overflows, K = 1.125e308 does not
@example(m=1.0e300, v=1e-170)  # v^2 underflows, K = 5e-41 does not
@example(m=5e-324, v=1e200)
def test_kinetic_energy_is_exact_to_a_few_ulp_over_the_whole_float_range(m: float, v: float
                                                                          ) -> None:
    check(quietly(kinetic_energy, m, v), Fraction(m) * Fraction(v) ** 2 / 2, KE_ULPS)


@STRESS
@given(m1=magnitudes, m2=magnitudes, u1=speeds, u2=speeds, e=restitutions)
@example(m1=1e300, m2=1e300, u1=1e-170, u2=0.0, e=0.5)  # (u1 - u2)^2 underflowed to a loss of 0
@example(m1=1e-300, m2=1e-300, u1=1.7e308, u2=-1.7e308, e=0.0)  # u1 - u2 overflows
def test_kinetic_energy_lost_is_exact_to_a_few_ulp_over_the_whole_float_range(
    m1: float, m2: float, u1: float, u2: float, e: float
) -> None:
    m1_, m2_ = Fraction(m1), Fraction(m2)
    mu = m1_ * m2_ / (m1_ + m2_)
    exact = mu * (1 - Fraction(e) ** 2) * (Fraction(u1) - Fraction(u2)) ** 2 / 2
    check(quietly(kinetic_energy_lost, m1, m2, u1, u2, e), exact, KE_LOST_ULPS)


@STRESS
@given(m1=magnitudes, m2=magnitudes, u1=speeds, u2=speeds, e=restitutions)
@example(m1=1.0, m2=1.0, u1=1e-170, u2=0.0, e=0.5)  # was a ZeroDivisionError (0/0)
@example(m1=1.0, m2=2.0, u1=1e-170, u2=-1e-170, e=0.5)
@example(m1=1e-200, m2=1e200, u1=1.0, u2=1e-250, e=0.5)  # a mass ratio beyond the float range
@example(m1=1.0, m2=1.0, u1=1.7e308, u2=-1.7e308, e=0.0)
def test_the_fractional_loss_is_exact_to_a_few_ulp_for_any_speeds(
    m1: float, m2: float, u1: float, u2: float, e: float
) -> None:
    assume(not u1 == u2 == 0.0)
    m1_, m2_, u1_, u2_ = Fraction(m1), Fraction(m2), Fraction(u1), Fraction(u2)
    lost = m1_ * m2_ / (m1_ + m2_) * (1 - Fraction(e) ** 2) * (u1_ - u2_) ** 2
    exact = lost / (m1_ * u1_**2 + m2_ * u2_**2)
    check(quietly(fractional_energy_loss, m1, m2, u1, u2, e), exact, LOSS_FRACTION_ULPS)


@STRESS
@given(m=magnitudes, u=speeds, v=speeds, dt=magnitudes)
@example(m=0.1, u=-1e308, v=1e308, dt=1.0)  # v - u overflows; the impulse is 2e307
@example(m=1e300, u=-1e10, v=1e10, dt=1e10)  # m (v - u) overflows before the division
def test_impulse_and_average_force_are_exact_to_a_few_ulp_over_the_whole_float_range(
    m: float, u: float, v: float, dt: float
) -> None:
    change = Fraction(m) * (Fraction(v) - Fraction(u))
    check(quietly(impulse, m, u, v), change, IMPULSE_ULPS)
    check(quietly(average_force, m, u, v, dt), change / Fraction(dt), FORCE_ULPS)


@STRESS
@given(u1=speeds, u2=speeds, v1=speeds, v2=speeds)
@example(u1=1e308, u2=-1e308, v1=-1e308, v2=1e308)  # inf / inf was NaN
@example(u1=1e-320, u2=0.0, v1=0.0, v2=5e-321)
def test_restitution_is_exact_to_a_few_ulp_for_any_velocities(
    u1: float, u2: float, v1: float, v2: float
) -> None:
    assume(u1 != u2)
    exact = (Fraction(v2) - Fraction(v1)) / (Fraction(u1) - Fraction(u2))
    check(quietly(restitution, u1, u2, v1, v2), exact, RESTITUTION_ULPS)


@STRESS
@given(h=magnitudes, g=magnitudes, ratio=st.floats(0.0, 1.0))
@example(h=1e200, g=1e200, ratio=0.6)  # 2 g h overflows, the speed is 1.4e200 m/s
@example(h=1e100, g=9.8, ratio=1e-300)  # h'/h = 1e-400 underflows, e = 1e-200 does not
def test_square_roots_of_heights_are_exact_to_a_few_ulp_over_the_whole_float_range(
    h: float, g: float, ratio: float
) -> None:
    check(quietly(landing_speed, h, g), exact_sqrt(2 * Fraction(g) * Fraction(h)), SQRT_ULPS)
    h_rebound = h * ratio
    assume(h_rebound <= h)
    exact_e = exact_sqrt(Fraction(h_rebound) / Fraction(h))
    check(quietly(restitution_from_heights, h, h_rebound), exact_e, SQRT_ULPS)
