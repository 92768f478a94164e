"""Stress tests of the two-body collision law over extreme masses, speeds and restitutions.

The oracle is the textbook form of the law (the module's equations (7) and (8) for any ``e``)
evaluated in exact ``Fraction`` arithmetic on the very floats given to ``collide``, so every
difference measured here is the float implementation's own rounding. Errors are measured in
units of the float64 unit roundoff ``u = 2**-53`` times a scale named in each test.

Domain. Masses span the whole positive float range, subnormal to the largest float, at mass
ratios from 1e-12 to 1e12 (and one test at any ratio at all); one mass may be ``math.inf``.
Speeds are 0 or between ``MIN_SPEED`` and ``MAX_SPEED`` m/s of either sign, ``0 <= e <= 1``.
"""

from __future__ import annotations

import math
import warnings
from fractions import Fraction

import numpy as np
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from collision_core import (
    collide,
    energy_transfer_fraction,
    fractional_energy_loss,
    kinetic_energy_lost,
    perfectly_inelastic,
)
from collision_core._compiled import collide_compiled

STRESS = settings.get_profile("collision_core.stress")

U = Fraction(1, 2**53)  # float64 unit roundoff: the relative error of one correct rounding
MAX_SPEED = 1e8  # m/s, the range
# Products w u of a weight (>= ~1e-12 at ratio 1e12) and a speed stay normal floats above this,
# so each rounding is relative; below it the absolute subnormal rounding (2**-1075) would
# not be bounded by u times the scales the bounds use.
MIN_SPEED = 1e-100
MAX_RATIO_EXPONENT = 12  # mass ratios 10**-12 .. 10**12

# --- Bounds (first order in u, from the error analysis in collide's docstring) ---------------
# The O(u**2) terms the analysis drops are below 1e-15 of the bound: 1 % of slack covers them.
SLACK = Fraction(101, 100)
# Each velocity is within u (VCM_TERMS c + |u_i| + |v_i|) of the exact one, c = w1|u1| + w2|u2|:
# the weights carry 2 roundings, v_cm 2 more (4 u c), (1 + e) v_cm 2 more (12 u c in all since
# 1 + e <= 2), then e u_i and the final subtraction one each.
VCM_TERMS = 12
# Momentum: sum of m_i times those errors; sum m_i c = P and sum m_i |v_i| <= 3 P give 16 u P.
MOMENTUM_ULPS = 16
# v2 - v1: the rounded (1 + e) v_cm is shared and cancels, leaving u (e|u1| + e|u2| + |v1| + |v2|).
# With e itself tiny (down to subnormal), e u_i and the final differences may round below the
# normal range, where a rounding is off by up to half a subnormal step instead of u relative:
# 2 such roundings per body. (Weights times speeds stay normal: see MIN_SPEED.)
SUBNORMAL_ROUNDINGS_PER_BODY = 2
# Kinetic energy: sum m_i |v_i| delta_i with |v_i| <= 2c + |u_i| and (m1 + m2) c**2 <= 2 K
# (Jensen) gives (28*2 + 18*2 + 2*2) u K = 96 u K.
KINETIC_ENERGY_ULPS = 96
# A change of frame: two collisions each within 16 u of the largest speed S, plus the rounding
# of the shifted inputs (u S/2 each) carried through a map whose rows sum to at most 1 + 2e <= 3.
FRAME_ULPS = 34
# Products and quotients only (no cancellation beyond the one rounding of u1 - u2):
KE_LOST_ULPS = 12  # mu: 3 roundings, (1 - e)(1 + e): 3, d**2: 3, two products and /2: 2, + 1
TRANSFER_ULPS = 6  # two weights of 2 roundings each and one product; 4x is exact
COMMON_VELOCITY_TERMS = 4  # v_cm within 4 u c (see above)
LOSS_FRACTION_ULPS = 16  # the loss (11) over m1 u1**2 + m2 u2**2 (3) and the division (1), + 1
# Energies scale with the masses, which span the whole float range: a relative bound holds while
# the result is a normal float; below that each rounding may also cost half a subnormal step.
FLOAT_TINY = Fraction(2.0**-1022)
FLOAT_MAX = Fraction(1.7976931348623157e308)
SUBNORMAL_STEP = Fraction(2.0**-1074)
HALF_SUBNORMAL_STEP = SUBNORMAL_STEP / 2


def _speed(negative: bool, magnitude: float) -> float:
    return -magnitude if negative else magnitude


speeds = st.one_of(
    st.just(0.0),
    st.builds(_speed, st.booleans(), st.floats(MIN_SPEED, MAX_SPEED)),
    st.sampled_from([1.0, -1.0, 5.0, -5.0, MAX_SPEED, -MAX_SPEED]),
)
restitutions = st.one_of(st.sampled_from([0.0, 1.0, 0.5]), st.floats(0.0, 1.0))
ratios = st.one_of(
    st.sampled_from([1.0, 2.0, 0.5, 3.0, 1e12, 1e-12]),
    st.floats(-MAX_RATIO_EXPONENT, MAX_RATIO_EXPONENT).map(lambda x: 10.0**x),
)
masses = st.floats(min_value=5e-324, max_value=1.7976931348623157e308)


@st.composite
def collisions(draw: st.DrawFn, *, walls: bool = False) -> tuple[float, float, float, float, float]:
    """(m1, m2, u1, u2, e) with finite masses at a bounded ratio, or one wall if ``walls``."""
    m1 = draw(masses)
    m2 = m1 * draw(ratios)
    assume(0.0 < m2 < math.inf)
    if walls:
        if draw(st.booleans()):
            m1 = math.inf
        else:
            m2 = math.inf
    u1 = draw(speeds)
    kind = draw(st.sampled_from(["independent", "head-on", "zero momentum"]))
    if kind == "independent":
        u2 = draw(speeds)
    elif kind == "head-on":
        u2 = -u1
    else:
        u2 = -u1 * m1 / m2 if math.isfinite(m1 / m2) else 0.0
        assume(u2 == 0.0 or MIN_SPEED <= abs(u2) <= MAX_SPEED)
    return m1, m2, u1, u2, draw(restitutions)


def exact_collision(
    m1: float, m2: float, u1: float, u2: float, e: float
) -> tuple[Fraction, Fraction]:
    """The module's equations (7), (8) for any e, exactly: an oracle independent of collide."""
    u1_, u2_, e_ = Fraction(u1), Fraction(u2), Fraction(e)
    if m2 == math.inf:
        return (1 + e_) * u2_ - e_ * u1_, u2_
    if m1 == math.inf:
        return u1_, (1 + e_) * u1_ - e_ * u2_
    m1_, m2_ = Fraction(m1), Fraction(m2)
    total = m1_ + m2_
    return (
        ((m1_ - e_ * m2_) * u1_ + (1 + e_) * m2_ * u2_) / total,
        ((m2_ - e_ * m1_) * u2_ + (1 + e_) * m1_ * u1_) / total,
    )


def exact_weights(m1: float, m2: float) -> tuple[Fraction, Fraction]:
    if m1 == math.inf:
        return Fraction(1), Fraction(0)
    if m2 == math.inf:
        return Fraction(0), Fraction(1)
    return Fraction(m1) / (Fraction(m1) + Fraction(m2)), Fraction(m2) / (
        Fraction(m1) + Fraction(m2)
    )


def velocity_bounds(
    m1: float, m2: float, u1: float, u2: float, exact: tuple[Fraction, Fraction]
) -> tuple[Fraction, Fraction]:
    """collide's a-priori error bound for each body (see VCM_TERMS)."""
    w1, w2 = exact_weights(m1, m2)
    c = w1 * abs(Fraction(u1)) + w2 * abs(Fraction(u2))
    return tuple(  # type: ignore[return-value]
        U * SLACK * (VCM_TERMS * c + abs(Fraction(u)) + abs(v))
        + SUBNORMAL_ROUNDINGS_PER_BODY * HALF_SUBNORMAL_STEP
        for u, v in zip((u1, u2), exact, strict=True)
    )


def velocity_scale(*speeds_: float) -> Fraction:
    return max(abs(Fraction(s)) for s in speeds_)


def in_ulps(error: Fraction, scale: Fraction) -> float:
    return float(error / (U * scale)) if scale else (0.0 if error == 0 else math.inf)


MODULE_EXAMPLE = (0.01, 0.03, 5.0, -5.0, 1.0)
EDGE_CASES = [
    MODULE_EXAMPLE,
    (1.0, 1.0, 1.0, 0.0, 1.0),  # equal masses exchange velocities
    (1.7976931348623157e308, 1.7976931348623157e308, 1.0, -1.0, 1.0),  # m1 + m2 overflows
    (5e-324, 1e-312, 1.0, 0.0, 1.0),  # subnormal masses
    (1.0, 1e12, MAX_SPEED, -MAX_SPEED, 1.0),  # the largest ratio and speeds
    (1e12, 1.0, MAX_SPEED, 0.0, 0.3),
    (1.0, 3.0, 3.0, -1.0, 0.5),  # zero total momentum
    (1.0, 2.0, 1.0, -1.0, 5e-324),  # e far below one rounding unit
    (1.0, 2.0, 1.0, -0.5, 5e-324),  # ... with v_cm = 0: e u_i are subnormal (found by hypothesis)
    (0.1, 0.7, 0.3, 0.2, 0.1),  # decimal inputs, none exact in binary
]
WALL_CASES = [
    (1.0, math.inf, 3.0, 0.0, 1.0),  # a ball on a floor
    (math.inf, 2.0, 0.5, -3.0, 0.5),  # a wall on the left
    (1.0, math.inf, 3.0, -2.0, 0.7),  # a moving wall
]

Case = tuple[float, float, float, float, float]


def edge_cases(*, walls: bool = False):  # type: ignore[no-untyped-def]
    """Pin the edge cases (and the wall cases if ``walls``) as @example(case=...)."""

    def decorate(test):  # type: ignore[no-untyped-def]
        for case in EDGE_CASES + (WALL_CASES if walls else []):
            test = example(case=case)(test)
        return test

    return decorate


def has_wall(case: Case) -> bool:
    return math.isinf(case[0]) or math.isinf(case[1])


@STRESS
@given(case=collisions(walls=True) | collisions())
@edge_cases(walls=True)
def test_float_velocities_agree_with_exact_fractions_within_the_a_priori_bound(
    worst_case, case: Case
) -> None:
    m1, m2, u1, u2, _ = case
    v = collide(*case)
    exact = exact_collision(*case)
    for got, want, bound in zip(v, exact, velocity_bounds(m1, m2, u1, u2, exact), strict=True):
        error = abs(Fraction(got) - want)
        assert error <= bound, (got, float(want), float(error), float(bound))
        worst_case.record(
            "collide: velocity vs exact",
            in_ulps(error, velocity_scale(u1, u2)),
            bound=16 * SLACK,
            unit="u*max|u|",
            inputs=case,
        )


@STRESS
@given(case=collisions())
@edge_cases()
def test_momentum_is_kept_within_a_few_ulp_of_the_momentum_scale(worst_case, case: Case) -> None:
    m1, m2, u1, u2, _ = case
    v1, v2 = collide(*case)
    m1_, m2_, u1_, u2_ = map(Fraction, (m1, m2, u1, u2))
    error = abs(m1_ * Fraction(v1) + m2_ * Fraction(v2) - (m1_ * u1_ + m2_ * u2_))
    scale = m1_ * abs(u1_) + m2_ * abs(u2_)
    assert error <= MOMENTUM_ULPS * U * scale
    worst_case.record(
        "collide: momentum",
        in_ulps(error, scale),
        bound=MOMENTUM_ULPS,
        unit="u*sum|m u|",
        inputs=case,
    )


@STRESS
@given(case=collisions(walls=True) | collisions())
@edge_cases(walls=True)
# Momentum cancels exactly (v_cm = 0) but the computed v_cm does not, so each v_i carries a
# rounding of that residue: the bound must use the computed |v_i|, not the exact ones.
@example(case=(1.0, 10.0, 1e8, -1e7, 1.5501346226275983e-18))
def test_relative_velocity_is_reversed_and_scaled_by_e(worst_case, case: Case) -> None:
    m1, m2, u1, u2, e = case
    v1, v2 = collide(*case)
    exact = exact_collision(*case)
    u1_, u2_, e_ = Fraction(u1), Fraction(u2), Fraction(e)
    error = abs((Fraction(v2) - Fraction(v1)) - e_ * (u1_ - u2_))
    if has_wall(case):
        # The wall's velocity is exact, so only the finite body's error remains.
        bounds = velocity_bounds(m1, m2, u1, u2, exact)
        bound = bounds[0] if math.isinf(m2) else bounds[1]
    else:
        # v2 - v1 = (B1 - B2) + (A - B2) d2 - (A - B1) d1 with A = fl((1 + e) v_cm) shared and
        # B_i = fl(e u_i): the final roundings d_i act on the computed |v_i| = |A - B_i|.
        shown = [max(abs(x), abs(Fraction(v))) for x, v in zip(exact, (v1, v2), strict=True)]
        bound = (
            U * SLACK * (e_ * abs(u1_) + e_ * abs(u2_) + shown[0] + shown[1])
            + 2 * SUBNORMAL_ROUNDINGS_PER_BODY * HALF_SUBNORMAL_STEP
        )
    assert error <= bound
    worst_case.record(
        "collide: v2 - v1 + e (u2 - u1)",
        in_ulps(error, velocity_scale(u1, u2)),
        bound=16 * SLACK,
        unit="u*max|u|",
        inputs=case,
    )


@STRESS
@given(case=collisions())
@edge_cases()
def test_kinetic_energy_never_rises_and_is_kept_when_elastic(worst_case, case: Case) -> None:
    m1, m2, u1, u2, e = case
    v1, v2 = collide(*case)
    m1_, m2_ = Fraction(m1), Fraction(m2)
    before = (m1_ * Fraction(u1) ** 2 + m2_ * Fraction(u2) ** 2) / 2
    after = (m1_ * Fraction(v1) ** 2 + m2_ * Fraction(v2) ** 2) / 2
    exact_v1, exact_v2 = exact_collision(*case)
    exact_after = (m1_ * exact_v1**2 + m2_ * exact_v2**2) / 2
    tolerance = KINETIC_ENERGY_ULPS * SLACK * U * before
    assert abs(after - exact_after) <= tolerance
    assert after <= before + tolerance
    if e == 1.0:
        assert abs(after - before) <= tolerance
    worst_case.record(
        "collide: kinetic energy after",
        in_ulps(abs(after - exact_after), before),
        bound=KINETIC_ENERGY_ULPS,
        unit="u*K_before",
        inputs=case,
    )


@STRESS
@given(case=collisions(walls=True) | collisions())
@edge_cases(walls=True)
def test_swapping_the_bodies_swaps_the_results_bit_for_bit(case: Case) -> None:
    m1, m2, u1, u2, e = case
    v1, v2 = collide(*case)
    w2, w1 = collide(m2, m1, u2, u1, e)
    assert (v1.hex(), v2.hex()) == (w1.hex(), w2.hex())


@STRESS
@given(case=collisions(walls=True) | collisions(), frame=speeds)
@example(case=MODULE_EXAMPLE, frame=5.0)  # the frame in which body 2 is at rest
@example(case=(1.0, math.inf, 3.0, 0.0, 0.5), frame=-MAX_SPEED)
def test_changing_the_inertial_frame_changes_nothing(worst_case, case: Case, frame: float) -> None:
    m1, m2, u1, u2, e = case
    shifted = collide(m1, m2, u1 + frame, u2 + frame, e)
    plain = collide(*case)
    scale = max(abs(Fraction(x)) for x in (u1, u2, u1 + frame, u2 + frame))
    for a, b in zip(shifted, plain, strict=True):
        error = abs(Fraction(a) - Fraction(frame) - Fraction(b))
        assert error <= FRAME_ULPS * U * scale
        worst_case.record(
            "collide: change of frame",
            in_ulps(error, scale),
            bound=FRAME_ULPS,
            unit="u*max|u|",
            inputs=(*case, frame),
        )


@STRESS
@given(case=collisions(walls=True))
@edge_cases(walls=True)
def test_a_wall_keeps_its_velocity_exactly(case: Case) -> None:
    m1, m2, u1, u2, _ = case
    v1, v2 = collide(*case)
    if math.isinf(m1):
        assert v1 == u1
    if math.isinf(m2):
        assert v2 == u2


def _all_paths(m1, m2, u1, u2, e):  # type: ignore[no-untyped-def]
    return {
        "collide": collide(m1, m2, u1, u2, e),
        "perfectly_inelastic": (perfectly_inelastic(m1, m2, u1, u2),),
        "kinetic_energy_lost": (kinetic_energy_lost(m1, m2, u1, u2, e),),
        "energy_transfer_fraction": (energy_transfer_fraction(m1, m2),),
    }


@STRESS
@given(cases=st.lists(collisions(walls=True) | collisions(), min_size=1, max_size=30))
@example(cases=EDGE_CASES + WALL_CASES)
def test_the_array_path_returns_the_scalar_path_bits(cases: list[Case]) -> None:
    columns = [np.array(column) for column in zip(*cases, strict=True)]
    arrays = _all_paths(*columns)
    for i, case in enumerate(cases):
        for name, values in _all_paths(*case).items():
            got = [float(column[i]).hex() for column in arrays[name]]
            assert got == [value.hex() for value in values], (name, case)


@STRESS
@given(cases=st.lists(collisions(), min_size=1, max_size=30))
@example(cases=EDGE_CASES)
def test_the_compiled_array_path_returns_the_scalar_path_bits(cases: list[Case]) -> None:
    """The compiled loop (run on arrays of any size here) changes no bit; an array it does not
    take (a wall, a huge mass) is left to the general path."""
    columns = [np.array(column) for column in zip(*cases, strict=True)]
    compiled = collide_compiled(*columns, min_size=1)
    if compiled is None:  # a case outside the compiled loop's common case
        assert any(max(c[0], c[1]) > 2.0**1022 for c in cases), cases
        return
    for i, case in enumerate(cases):
        got = [float(column[i]).hex() for column in compiled]
        assert got == [value.hex() for value in collide(*case)], case


@STRESS
@given(
    m1=masses,
    m2=masses,
    u1=speeds,
    u2=speeds,
    e=restitutions,
    wall=st.sampled_from([None, "m1", "m2"]),
)
@example(m1=5e-324, m2=1.7976931348623157e308, u1=MAX_SPEED, u2=0.0, e=1.0, wall=None)
@example(m1=1e-300, m2=1e300, u1=1.0, u2=0.0, e=1.0, wall=None)
@example(m1=1.7976931348623157e308, m2=5e-324, u1=-1.0, u2=MAX_SPEED, e=0.5, wall=None)
@example(m1=5e-324, m2=5e-324, u1=1.0, u2=-1.0, e=1.0, wall=None)
def test_any_mass_ratio_gives_finite_results_near_the_exact_ones_without_warnings(
    worst_case, m1: float, m2: float, u1: float, u2: float, e: float, wall: str | None
) -> None:
    """Beyond ratio 1e12, up to ~1e632: velocities stay within 16 u of max|u| of the exact ones.

    Momentum is not asserted here: when the light body's weight underflows (ratio beyond
    ~1e308) the heavy body's exact change of velocity is below the float range, so no float
    result can keep momentum to within u of the (then tiny) momentum scale.
    """
    if wall == "m1":
        m1 = math.inf
    elif wall == "m2":
        m2 = math.inf
    with warnings.catch_warnings(), np.errstate(all="raise"):
        warnings.simplefilter("error")
        v = collide(m1, m2, u1, u2, e)
        v_array = collide(np.array([m1]), np.array([m2]), np.array([u1]), np.array([u2]), e)
    assert all(math.isfinite(x) for x in v)
    assert [float(x[0]).hex() for x in v_array] == [x.hex() for x in v]
    scale = velocity_scale(u1, u2)
    for got, want in zip(v, exact_collision(m1, m2, u1, u2, e), strict=True):
        error = abs(Fraction(got) - want)
        assert error <= 16 * SLACK * U * scale
        worst_case.record(
            "collide: any ratio, velocity vs exact",
            in_ulps(error, scale),
            bound=16 * SLACK,
            unit="u*max|u|",
            inputs=(m1, m2, u1, u2, e),
        )


def exact_energy_lost(case: Case) -> Fraction:
    """Kinetic energy before minus after the exact collision (the wall's own energy excluded,
    in the wall's frame, where it does no work)."""
    m1, m2, u1, u2, e = case
    if has_wall(case):
        m, u, wall_u = (m2, u2, u1) if math.isinf(m1) else (m1, u1, u2)
        v = (1 + Fraction(e)) * Fraction(wall_u) - Fraction(e) * Fraction(u)
        return (
            Fraction(m) * ((Fraction(u) - Fraction(wall_u)) ** 2 - (v - Fraction(wall_u)) ** 2) / 2
        )
    v1, v2 = exact_collision(*case)
    m1_, m2_ = Fraction(m1), Fraction(m2)
    return (m1_ * (Fraction(u1) ** 2 - v1**2) + m2_ * (Fraction(u2) ** 2 - v2**2)) / 2


@STRESS
@given(case=collisions(walls=True) | collisions())
@edge_cases(walls=True)
def test_energy_functions_agree_with_exact_fractions(worst_case, case: Case) -> None:
    m1, m2, u1, u2, _ = case
    exact_lost = exact_energy_lost(case)
    lost = kinetic_energy_lost(*case)
    if exact_lost > FLOAT_MAX / 2:
        # Within a factor 2 of the top of the float range the result may overflow (documented).
        assert lost == math.inf or abs(Fraction(lost) - exact_lost) <= KE_LOST_ULPS * U * exact_lost
        return
    error = abs(Fraction(lost) - exact_lost)
    assert error <= KE_LOST_ULPS * U * exact_lost + SUBNORMAL_STEP
    if exact_lost >= FLOAT_TINY:
        worst_case.record(
            "kinetic_energy_lost",
            in_ulps(error, exact_lost),
            bound=KE_LOST_ULPS,
            unit="u*relative",
            inputs=case,
        )

    w1, w2 = exact_weights(m1, m2)
    exact_transfer = 4 * w1 * w2
    transfer = energy_transfer_fraction(m1, m2)
    error = abs(Fraction(transfer) - exact_transfer)
    assert error <= TRANSFER_ULPS * U * exact_transfer
    assert transfer <= 1 + TRANSFER_ULPS * float(U)
    worst_case.record(
        "energy_transfer_fraction",
        in_ulps(error, exact_transfer),
        bound=TRANSFER_ULPS,
        unit="u*relative",
        inputs=(m1, m2),
    )

    c = w1 * abs(Fraction(u1)) + w2 * abs(Fraction(u2))
    exact_common = w1 * Fraction(u1) + w2 * Fraction(u2)
    error = abs(Fraction(perfectly_inelastic(m1, m2, u1, u2)) - exact_common)
    assert error <= COMMON_VELOCITY_TERMS * SLACK * U * c
    worst_case.record(
        "perfectly_inelastic",
        in_ulps(error, c),
        bound=COMMON_VELOCITY_TERMS,
        unit="u*c",
        inputs=(m1, m2, u1, u2),
    )

    if has_wall(case) or u1 == u2 == 0.0:
        return  # walls and bodies at rest: exact special cases, in tests/core
    m1_, m2_ = Fraction(m1), Fraction(m2)
    exact_fraction = exact_lost / ((m1_ * Fraction(u1) ** 2 + m2_ * Fraction(u2) ** 2) / 2)
    error = abs(Fraction(fractional_energy_loss(*case)) - exact_fraction)
    assert error <= LOSS_FRACTION_ULPS * U * exact_fraction
    worst_case.record(
        "fractional_energy_loss",
        in_ulps(error, exact_fraction),
        bound=LOSS_FRACTION_ULPS,
        unit="u*relative",
        inputs=case,
    )
