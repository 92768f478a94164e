"""Stress tests of the bouncing ball: a million bounces against an exact-arithmetic oracle.

The oracle raises the very float ``e`` given to the code to integer powers in exact integer
arithmetic, keeping ``ORACLE_BITS`` leading bits of every product (a relative error below
2**-150 after the ~40 products of a power up to 2**21), and takes square roots with
``math.isqrt`` to the same precision. Values that would need million-bit Fractions are kept as
(mantissa, exponent) pairs, so a million-bounce check costs milliseconds.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

from collision_core import (
    bounce_schedule,
    bounce_totals,
    rebound_height,
    restitution_from_heights,
)

STRESS = settings.get_profile("collision_core.stress")

U = 2.0**-53  # float64 unit roundoff
TINY = 2.0**-1022  # smallest normal float
SUBNORMAL_STEP = 2.0**-1074
ORACLE_BITS = 160

# --- Bounds --------------------------------------------------------------------------------
# The requirement for 10**6 bounces. The closed forms are a few roundings away from
# numpy.power, so the measured errors (recorded below) are a few u, far inside it.
LONG_RUN_REL_TOL = 1e-12
# The bound our own analysis gives, far tighter: numpy's power and expm1 are faithful (< 2 u),
# and each schedule entry is at most ~10 further roundings from them (t0 or v0: 1-2 u; the
# geometric sum: log, product, expm1, quotient; then 1 + 2 e S and the product with t0).
SCHEDULE_ULPS = 16


# Below the normal range a float has fewer significant bits: there each rounding may cost half
# a subnormal step, scaled by the factor (h, v0 or t0) that multiplies the power afterwards.
def underflow_slack(factor: float) -> float:
    return 2 * (1 + factor) * SUBNORMAL_STEP


# numpy.power is faithful (error < 1 ulp, i.e. < 2 u relative; measured worst 1.01 u).
# rebound_height = (h e^n) e^n: the power twice (4 u) and two products (2 u).
REBOUND_HEIGHT_ULPS = 6
# restitution_from_heights = sqrt(h'/h): the quotient (u) halved by the root, plus the root (u).
RESTITUTION_ULPS = 2
# bounce_totals: t0 = sqrt(2h/g) (1.5 u), 1 + e, 1 - e, the product and the quotient (1 u each).
TIME_TO_REST_ULPS = 6
# h (1 + e^2)/((1 - e)(1 + e)): e^2, 1 + e^2, 1 - e, 1 + e, two products, the quotient.
TOTAL_PATH_ULPS = 8

N_LONG = 10**6


# --- The oracle ----------------------------------------------------------------------------
Big = tuple[int, int]  # (mantissa, exponent): the value mantissa * 2**exponent


def _trim(mantissa: int, exponent: int) -> Big:
    extra = mantissa.bit_length() - ORACLE_BITS
    return (mantissa >> extra, exponent + extra) if extra > 0 else (mantissa, exponent)


def big_float(x: float) -> Big:
    mantissa, exponent = math.frexp(x)
    return int(math.ldexp(mantissa, 53)), exponent - 53


def big_fraction(q: Fraction) -> Big:
    shift = ORACLE_BITS + q.denominator.bit_length() - q.numerator.bit_length()
    if shift >= 0:
        return _trim((q.numerator << shift) // q.denominator, -shift)
    return _trim(q.numerator // (q.denominator << -shift), -shift)


def big_mul(a: Big, b: Big) -> Big:
    return _trim(a[0] * b[0], a[1] + b[1])


def big_power(x: float, n: int) -> Big:
    result: Big = (1, 0)
    base = big_float(x)
    while n:
        if n & 1:
            result = big_mul(result, base)
        n >>= 1
        if n:
            base = big_mul(base, base)
    return result


def big_log2(a: Big) -> int:
    return a[0].bit_length() + a[1] if a[0] else -(10**18)


def to_fraction(a: Big) -> Fraction:
    return Fraction(a[0]) * Fraction(2) ** a[1]


def sqrt_fraction(q: Fraction) -> Fraction:
    """sqrt(q) to a relative error below 2**-ORACLE_BITS."""
    scale = 2 * ORACLE_BITS + q.denominator.bit_length()
    root = math.isqrt((q.numerator << (2 * scale)) // q.denominator)
    return Fraction(root, 2**scale)


def check_value(got: float, exact: Big, factor: float) -> float | None:
    """Assert ``got`` matches ``exact``; return the relative error in u where it is normal."""
    assert math.isfinite(got) and got >= 0.0
    if big_log2(exact) < -1080:  # far below the smallest subnormal: must round to (almost) 0
        assert got <= underflow_slack(factor)
        return None
    exact_value = to_fraction(exact)
    error = abs(Fraction(got) - exact_value)
    if exact_value >= TINY:
        assert error <= LONG_RUN_REL_TOL * exact_value, (got, float(exact_value))
        assert error <= SCHEDULE_ULPS * U * exact_value, (got, float(exact_value))
        return float(error / exact_value) / U
    assert error <= LONG_RUN_REL_TOL * exact_value + underflow_slack(factor)
    return None


def sample_bounces(n: int, *crossings: float) -> list[int]:
    """Bounce numbers to check: the first ones, a geometric spread, the last, and +-40 around
    each point where a quantity leaves the normal float range."""
    picks = set(range(1, min(n, 60) + 1)) | {n}
    picks |= {int(k) for k in np.geomspace(1, n, 250)}
    for k in crossings:
        if math.isfinite(k):
            picks |= {j for j in range(int(k) - 40, int(k) + 41) if 1 <= j <= n}
    return sorted(picks)


LONG_CASES = [
    (1.0, math.sqrt(0.6), 10.0),  # the module's ball: 100 cm to 60 cm
    (1.0, 0.7746, 9.8),
    (0.5, 0.5, 9.8),
    (2.0, 0.9, 9.81),
    (1.0, 0.999, 9.8),
    (1.0, 1.0 - 2.0**-30, 9.8),  # e^(2n) is still 0.998 after a million bounces
    (1e-3, 0.99999, 9.8),
    (1e3, 0.1, 1.62),  # underflows within 160 bounces, with h > 1
    (1e6, 0.3, 9.8),
    (1e100, 0.5, 9.8),  # v0 ~ 4e50: the speeds' underflow rescue is exercised
    (3.0, 1.0, 9.8),  # elastic: never comes to rest
    (1.0, 0.0, 9.8),  # stops at the first impact
]


@STRESS
@given(x=st.floats(0.0, 1.0), n=st.integers(0, 300))
@example(x=1.0 - 2.0**-53, n=300)
@example(x=math.sqrt(0.6), n=2)
def test_the_oracle_agrees_with_exact_fractions(x: float, n: int) -> None:
    """The oracle's power is checked once against plain (slow) exact Fraction powers."""
    exact = Fraction(x) ** n
    assert abs(to_fraction(big_power(x, n)) - exact) <= exact * Fraction(1, 2**150)
    q = Fraction(x) + 1
    assert abs(sqrt_fraction(q) ** 2 - q) <= q * Fraction(1, 2**150)


@pytest.mark.parametrize(("h", "e", "g"), LONG_CASES)
def test_a_million_bounces_stay_within_1e_12_of_the_exact_values_until_underflow(
    worst_case, h: float, e: float, g: float
) -> None:
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        schedule = bounce_schedule(h, e, g, N_LONG)
    arrays = {
        name: getattr(schedule, name)
        for name in (
            "impact_times",
            "impact_speeds",
            "rebound_speeds",
            "apex_times",
            "apex_heights",
        )
    }
    for name, values in arrays.items():
        assert values.shape == (N_LONG,), name
        assert np.all(np.isfinite(values)) and np.all(values >= 0), name
    assert np.all(np.diff(schedule.apex_heights) <= 0)
    assert np.all(np.diff(schedule.impact_times) >= 0)
    assert np.all(schedule.apex_times >= schedule.impact_times)

    e_ = Fraction(e)
    t0 = sqrt_fraction(2 * Fraction(h) / Fraction(g))
    v0 = sqrt_fraction(2 * Fraction(g) * Fraction(h))
    big_h, big_t0, big_v0 = big_float(h), big_fraction(t0), big_fraction(v0)
    log_e = math.log(e) if 0 < e < 1 else -math.inf if e == 0 else 0.0
    crossings = (
        (
            (math.log(TINY) - math.log(h)) / (2 * log_e),
            (math.log(TINY) - math.log(float(v0))) / log_e,
        )
        if 0 < e < 1
        else ()
    )
    for k in sample_bounces(N_LONG, *crossings):
        i = k - 1
        power_k = big_power(e, k)
        power_before = big_power(e, k - 1)
        if e == 1.0:
            impact = t0 * (2 * k - 1)
        elif big_log2(power_before) < -1200:  # 1 - e^(k-1) is 1 to far below 2**-1000
            impact = t0 * (1 + 2 * e_ / (1 - e_))
        else:
            impact = t0 * (1 + 2 * e_ * (1 - to_fraction(power_before)) / (1 - e_))
        tail = to_fraction(big_mul(big_t0, power_k)) if big_log2(power_k) > -1200 else 0
        expected = {
            "impact_times": (big_fraction(impact), 1.0),
            "apex_times": (big_fraction(impact + tail), 1.0),
            "impact_speeds": (big_mul(big_v0, power_before), float(v0)),
            "rebound_speeds": (big_mul(big_v0, power_k), float(v0)),
            "apex_heights": (big_mul(big_h, big_power(e, 2 * k)), h),
        }
        for name, (exact, factor) in expected.items():
            error = check_value(float(arrays[name][i]), exact, factor)
            if error is not None:
                worst_case.record(
                    f"bounce_schedule: {name}",
                    error,
                    bound=SCHEDULE_ULPS,
                    unit="u*relative",
                    inputs=(h, e, g, k),
                )


@pytest.mark.parametrize(("h", "e", "g"), [c for c in LONG_CASES if 0 < c[1] < 0.9999])
def test_the_schedule_sums_to_bounce_totals(worst_case, h: float, e: float, g: float) -> None:
    """The last listed impact plus the closed-form rest of the series is the time to rest, and
    the path summed bounce by bounce (plus its tail) is the total path."""
    n = 20_000
    schedule = bounce_schedule(h, e, g, n)
    time_to_rest, total_path = bounce_totals(h, e, g)
    # After impact n the ball still flies 2 e^n t0 (1 + e + e^2 + ...) = 2 e^n t0/(1 - e).
    remaining = 2 * schedule.rebound_speeds[-1] / g / (1 - e)
    time_error = abs(schedule.impact_times[-1] + remaining - time_to_rest) / time_to_rest
    heights = schedule.apex_heights
    path = math.fsum([h, *(2 * heights)]) + 2 * heights[-1] * e * e / (1 - e * e)
    path_error = abs(path - total_path) / total_path
    assert time_error <= LONG_RUN_REL_TOL
    assert path_error <= LONG_RUN_REL_TOL
    worst_case.record(
        "schedule vs bounce_totals: time",
        time_error / U,
        bound=LONG_RUN_REL_TOL / U,
        unit="u*relative",
        inputs=(h, e, g, n),
    )
    worst_case.record(
        "schedule vs bounce_totals: path",
        path_error / U,
        bound=LONG_RUN_REL_TOL / U,
        unit="u*relative",
        inputs=(h, e, g, n),
    )


heights_ = st.floats(1e-300, 1e300)
restitutions = st.one_of(st.sampled_from([0.0, 1.0, 0.5, math.sqrt(0.6)]), st.floats(0.0, 1.0))


@STRESS
@given(h=heights_, e=restitutions, n=st.integers(0, 2 * N_LONG))
@example(h=1.0, e=math.sqrt(0.6), n=1)
@example(h=1e300, e=0.5, n=1000)  # the intermediate h e^n keeps the result normal
@example(h=1e-300, e=0.999, n=10**5)
@example(h=1.0, e=1.0 - 2.0**-53, n=2 * N_LONG)
@example(h=2.0, e=0.0, n=0)
def test_rebound_height_matches_the_exact_power(worst_case, h: float, e: float, n: int) -> None:
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        got = rebound_height(h, e, n)
    exact = big_mul(big_float(h), big_power(e, 2 * n))
    assert math.isfinite(got) and got >= 0
    if big_log2(exact) < -1080:
        assert got <= underflow_slack(h)
        return
    exact_value = to_fraction(exact)
    error = abs(Fraction(got) - exact_value)
    if exact_value < TINY:
        assert error <= underflow_slack(h)
        return
    assert error <= REBOUND_HEIGHT_ULPS * U * exact_value
    worst_case.record(
        "rebound_height",
        float(error / exact_value) / U,
        bound=REBOUND_HEIGHT_ULPS,
        unit="u*relative",
        inputs=(h, e, n),
    )


@STRESS
@given(h=heights_, fraction=st.floats(0.0, 1.0))
@example(h=1.0, fraction=0.6)  # the module's 100 cm -> 60 cm
@example(h=1e300, fraction=1e-300)
def test_restitution_from_heights_is_the_exact_root(worst_case, h: float, fraction: float) -> None:
    h_rebound = h * fraction
    got = restitution_from_heights(h, h_rebound)
    ratio = Fraction(h_rebound) / Fraction(h)
    exact = sqrt_fraction(ratio)
    error = abs(Fraction(got) - exact)
    if ratio < TINY:  # the quotient itself is subnormal
        assert error <= math.sqrt(SUBNORMAL_STEP) + RESTITUTION_ULPS * U * exact
        return
    assert error <= RESTITUTION_ULPS * U * exact
    worst_case.record(
        "restitution_from_heights",
        float(error / exact) / U if exact else 0.0,
        bound=RESTITUTION_ULPS,
        unit="u*relative",
        inputs=(h, h_rebound),
    )


@STRESS
@given(h=st.floats(1e-100, 1e100), e=st.floats(0.0, 1.0, exclude_max=True), g=st.floats(1e-3, 1e3))
@example(h=1.0, e=math.sqrt(0.6), g=10.0)
@example(h=1.0, e=1.0 - 2.0**-53, g=9.8)  # the largest e below 1
@example(h=1.0, e=0.0, g=9.8)
def test_bounce_totals_match_the_exact_series(worst_case, h: float, e: float, g: float) -> None:
    time_to_rest, total_path = bounce_totals(h, e, g)
    e_ = Fraction(e)
    t0 = sqrt_fraction(2 * Fraction(h) / Fraction(g))
    exact_time = t0 * (1 + e_) / (1 - e_)
    exact_path = Fraction(h) * (1 + e_ * e_) / (1 - e_ * e_)
    time_error = abs(Fraction(time_to_rest) - exact_time) / exact_time
    path_error = abs(Fraction(total_path) - exact_path) / exact_path
    assert time_error <= TIME_TO_REST_ULPS * U
    assert path_error <= TOTAL_PATH_ULPS * U
    worst_case.record(
        "bounce_totals: time to rest",
        float(time_error) / U,
        bound=TIME_TO_REST_ULPS,
        unit="u*relative",
        inputs=(h, e, g),
    )
    worst_case.record(
        "bounce_totals: total path",
        float(path_error) / U,
        bound=TOTAL_PATH_ULPS,
        unit="u*relative",
        inputs=(h, e, g),
    )


@STRESS
@given(
    h=heights_,
    e=restitutions,
    g=st.floats(1e-300, 1e300),
    n=st.integers(0, 3000),
)
@example(h=1e300, e=0.5, g=1e300, n=3000)
@example(h=1e-300, e=1.0, g=1e-300, n=3000)
def test_any_schedule_is_finite_without_warnings(h: float, e: float, g: float, n: int) -> None:
    """Over the whole float range: either a clear error (a fall time or speed beyond the float
    range) or a schedule of finite, non-negative numbers, with no floating-point warning."""
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        try:
            schedule = bounce_schedule(h, e, g, n)
        except ValueError as error:
            assert "float range" in str(error)
            assert not (math.isfinite(math.sqrt(2 * h / g)) and math.isfinite(math.sqrt(2 * g * h)))
            return
    for name in ("impact_times", "impact_speeds", "rebound_speeds", "apex_times", "apex_heights"):
        values = getattr(schedule, name)
        assert values.shape == (n,)
        assert np.all(np.isfinite(values)) and np.all(values >= 0), name
