"""The core's numeric functions equal the symbolic results, and so do the numbers a scene shows.

Each function of ``collision_core`` named in docs/ARCHITECTURE.md is evaluated at random exact
Fractions and compared, exactly, with the result its derivation ends at
(``collision_core.derivations``); ``restitution_from_heights`` returns a float and is held to
one ulp (exactly, where the root is exact). The substituted step ``e = sqrt(h'/h)`` shows the
core's e under the scenes' number rule and fails the checker when a number is wrong.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from fractions import Fraction

import pytest
import sympy
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples

import collision_core as core
from collision_core.derivations import (
    DerivationError,
    check_with,
    decimal_float,
    derivation,
    rebound_height_substitution,
    substitute,
    to_latex,
)
from collision_core.derivations import symbols as S
from collision_core.derivations._model import step_latex

SETTINGS = settings(max_examples=examples(40), deadline=None)

masses = st.fractions(min_value=Fraction(1, 1000), max_value=1000, max_denominator=1000)
velocities = st.fractions(min_value=-1000, max_value=1000, max_denominator=1000)
restitutions = st.fractions(min_value=0, max_value=1, max_denominator=1000)
heights = st.fractions(min_value=Fraction(1, 100), max_value=100, max_denominator=100)

m1, m2, u1, u2, e, h, hp = S.m1, S.m2, S.u1, S.u2, S.e, S.h, S.h_prime
m, M, v = S.m, S.M, S.v


@functools.cache
def rhs(name: str, key: str) -> sympy.Expr:
    """The derived result of step *key*, in the inputs alone (cached: simplify is slow)."""
    return derivation(name).result(key)


def value_at(expr: sympy.Expr, values: dict[sympy.Symbol, Fraction]) -> Fraction:
    """*expr* at exact *values*: a Fraction, or the test fails."""
    exact = expr.subs({s: sympy.Rational(x.numerator, x.denominator) for s, x in values.items()})
    assert exact.is_Rational, exact
    return Fraction(int(exact.p), int(exact.q))


# --- the core equals the symbols ----------------------------------------------------------------


@SETTINGS
@given(m1_=masses, m2_=masses, u1_=velocities, u2_=velocities)
@example(m1_=Fraction(1, 100), m2_=Fraction(3, 100), u1_=Fraction(5), u2_=Fraction(-5))
def test_collide_elastic_equals_equations_7_and_8(
    m1_: Fraction, m2_: Fraction, u1_: Fraction, u2_: Fraction
) -> None:
    at = {m1: m1_, m2: m2_, u1: u1_, u2: u2_}
    got = core.collide(m1_, m2_, u1_, u2_, Fraction(1))
    assert got == (
        value_at(rhs("elastic_velocities", "(7)"), at),
        value_at(rhs("elastic_velocities", "(8)"), at),
    )
    if (m1_, m2_, u1_, u2_) == (Fraction(1, 100), Fraction(3, 100), 5, -5):
        assert got == (-10, 0)  # the lesson's worked example


@SETTINGS
@given(m1_=masses, m2_=masses, u1_=velocities, u2_=velocities, e_=restitutions)
def test_collide_and_kinetic_energy_lost_equal_the_general_restitution_results(
    m1_: Fraction, m2_: Fraction, u1_: Fraction, u2_: Fraction, e_: Fraction
) -> None:
    at = {m1: m1_, m2: m2_, u1: u1_, u2: u2_, e: e_}
    assert core.collide(m1_, m2_, u1_, u2_, e_) == (
        value_at(rhs("restitution_general", "v1"), at),
        value_at(rhs("restitution_general", "v2"), at),
    )
    lost = value_at(rhs("restitution_general", "loss"), at)
    assert core.kinetic_energy_lost(m1_, m2_, u1_, u2_, e_) == lost
    if u1_ != 0 or u2_ != 0:
        before = (m1_ * u1_**2 + m2_ * u2_**2) / 2
        assert core.fractional_energy_loss(m1_, m2_, u1_, u2_, e_) == lost / before


@SETTINGS
@given(m1_=masses, u1_=velocities, u2_=velocities, e_=restitutions)
def test_a_wall_is_the_limit_of_an_infinitely_heavy_body(
    m1_: Fraction, u1_: Fraction, u2_: Fraction, e_: Fraction
) -> None:
    at = {u1: u1_, u2: u2_, e: e_}
    assert core.collide(m1_, math.inf, u1_, u2_, e_) == (
        value_at(rhs("restitution_general", "wall"), at),
        u2_,
    )


@SETTINGS
@given(m_=masses, u1_=velocities, u2_=velocities, m1_=masses, m2_=masses)
def test_collide_equals_the_special_cases(
    m_: Fraction, u1_: Fraction, u2_: Fraction, m1_: Fraction, m2_: Fraction
) -> None:
    one = Fraction(1)
    assert core.collide(m_, m_, u1_, u2_, one) == (
        value_at(rhs("special_cases", "case 1 v1"), {u2: u2_}),
        value_at(rhs("special_cases", "case 1 v2"), {u1: u1_}),
    )
    at = {m1: m1_, m2: m2_, u1: u1_}
    assert core.collide(m1_, m2_, u1_, Fraction(0), one) == (
        value_at(rhs("special_cases", "exact v1"), at),
        value_at(rhs("special_cases", "exact v2"), at),
    )


@SETTINGS
@given(m1_=masses, m2_=masses)
@example(m1_=Fraction(1), m2_=Fraction(1))
def test_energy_transfer_fraction_equals_the_derived_fraction(m1_: Fraction, m2_: Fraction) -> None:
    expected = value_at(rhs("energy_transfer", "fraction of masses"), {m1: m1_, m2: m2_})
    assert core.energy_transfer_fraction(m1_, m2_) == expected <= 1


@SETTINGS
@given(m_=masses, M_=masses, v_=velocities, u2_=velocities)
def test_perfectly_inelastic_and_its_loss_equal_the_dart_and_block(
    m_: Fraction, M_: Fraction, v_: Fraction, u2_: Fraction
) -> None:
    assert core.perfectly_inelastic(m_, M_, v_, Fraction(0)) == value_at(
        rhs("dart_and_block", "V"), {m: m_, M: M_, v: v_}
    )
    at = {m1: m_, m2: M_, u1: v_, u2: u2_, e: Fraction(0)}  # e = 0: both move at v_cm
    assert core.perfectly_inelastic(m_, M_, v_, u2_) == value_at(
        rhs("restitution_general", "v1"), at
    )
    if v_ != 0:
        assert core.fractional_energy_loss(m_, M_, v_, Fraction(0), Fraction(0)) == value_at(
            rhs("dart_and_block", "answer"), {m: m_, M: M_}
        )


@SETTINGS
@given(h_=heights, share=st.fractions(min_value=0, max_value=1, max_denominator=1000))
def test_restitution_from_heights_equals_the_derived_root(h_: Fraction, share: Fraction) -> None:
    exact = sympy.N(
        rhs("rebound_height", "e from heights").subs(
            {
                h: sympy.Rational(h_.numerator, h_.denominator),
                hp: sympy.Rational((h_ * share).numerator, (h_ * share).denominator),
            }
        ),
        40,
    )
    got = core.restitution_from_heights(h_, h_ * share)
    # A float from exact inputs: one rounding of h'/h and one of the root, so within one ulp.
    assert abs(sympy.Float(got, 40) - exact) <= math.ulp(got)


@SETTINGS
@given(h_=heights, k=st.integers(min_value=0, max_value=2**10))
def test_restitution_from_heights_is_exact_when_the_root_is(h_: Fraction, k: int) -> None:
    e_ = Fraction(k, 2**10)  # a dyadic e: e^2 is a float exactly, and so is its root
    assert (
        core.restitution_from_heights(h_, e_**2 * h_)
        == float(e_)
        == value_at(rhs("rebound_height", "e from heights"), {h: h_, hp: e_**2 * h_})
    )


@SETTINGS
@given(h_=heights, e_=restitutions, n=st.integers(min_value=0, max_value=5))
def test_rebound_height_is_h_prime_equals_e_squared_h_applied_n_times(
    h_: Fraction, e_: Fraction, n: int
) -> None:
    step = rhs("rebound_height", "h'")
    height = h  # the n-th apex: the rebound of the (n-1)-th, by h' = e^2 h
    for _ in range(n):
        height = step.subs(h, height)
    assert core.rebound_height(h_, e_, n) == value_at(height, {h: h_, e: e_})


# --- numbers substituted ------------------------------------------------------------------------


def test_the_lessons_heights_give_e_0_7746() -> None:
    step = rebound_height_substitution(1.00, 0.60, digits=4)
    # The heights as the lesson gives them; e rounded, so after "≈".
    assert step.latex == r"e = \sqrt{\frac{0.6 \,\mathrm{m}}{1 \,\mathrm{m}}} \approx 0.7746"
    assert str(step.value) == "0.7746"
    check_with("rebound_height", step)
    default = rebound_height_substitution(1.00, 0.60)  # the scenes' three figures
    assert default.latex.endswith(r"\approx 0.775")
    check_with("rebound_height", default)


def test_numbers_are_written_by_the_scenes_rule() -> None:
    written = {
        0.0: "0",
        0.6: "0.600",
        1.0: "1.00",
        0.00123: "0.00123",
        9990.0: "9990",
        12345.0: r"1.23 \times 10^{4}",
        0.000999: r"9.99 \times 10^{-4}",
    }
    for x, text in written.items():
        assert to_latex(decimal_float(x, 3)) == text


def test_changed_heights_change_the_shown_step() -> None:
    step = rebound_height_substitution(2.0, 0.5)
    # sqrt(1/4) is exactly 0.5: written after "=".
    assert step.latex == r"e = \sqrt{\frac{0.5 \,\mathrm{m}}{2 \,\mathrm{m}}} = 0.5"
    assert step.exact
    check_with("rebound_height", step)


def rounded(x: float, figures: int) -> str:
    """x (here 0 <= x <= 1) to *figures* significant figures, half to even on its binary
    value, zero as 0: the scenes' rule (scenes/kit/numbers.py)."""
    if x == 0:
        return "0"
    return format(x, f"#.{figures}g")


@SETTINGS
@given(
    h_drop=heights,
    share=st.fractions(min_value=0, max_value=1, max_denominator=100),
    digits=st.integers(min_value=2, max_value=6),
)
@example(h_drop=Fraction(1), share=Fraction(3, 5), digits=4)
@example(h_drop=Fraction(1, 100), share=Fraction(4, 17), digits=2)  # 0.49 held as 0.4902...
# make stress, 2026-12-17: 12.8 m and 11.6 m (the heights to 3 figures) give 0.952, not 0.949.
@example(h_drop=Fraction(77, 6), share=Fraction(9, 10), digits=3)
def test_the_shown_e_is_the_cores_e_rounded(h_drop: Fraction, share: Fraction, digits: int) -> None:
    h_rebound = float(h_drop * share)
    step = rebound_height_substitution(float(h_drop), h_rebound, digits=digits)
    core_e = core.restitution_from_heights(float(h_drop), h_rebound)
    # e from the heights the step takes (exactly as written, or the floats' values), exactly.
    taken = dict(step.inputs)
    e_exact = sympy.sqrt(taken[hp] / taken[h])
    decimal_e = e_exact.is_Rational and _short_decimal(Fraction(int(e_exact.p), int(e_exact.q)),
                                                       digits)
    if decimal_e:
        # An e that is a decimal of the figures shown is written exactly, after "=".
        assert step.exact and step.latex.endswith(f"= {decimal_e}")
        assert float(e_exact) == pytest.approx(core_e, rel=1e-12)
    else:
        assert not step.exact
        assert step.latex.endswith(rf"\approx {rounded(core_e, digits)}")
    check_with("rebound_height", step)


def _short_decimal(x: Fraction, digits: int) -> str | None:
    """``x`` written as a decimal of at most ``digits`` significant figures, if it is one
    ("0" for zero), else None."""
    if x == 0:
        return "0"
    for places in range(30):
        if (x * 10**places).denominator == 1:
            text = f"{float(x):.{places}f}"
            figures = text.replace("-", "").replace(".", "").lstrip("0")
            return text if len(figures) <= digits else None
    return None


def test_heights_that_rounded_would_not_give_the_shown_e_are_written_with_one_more_figure(
        ) -> None:
    h_drop = Fraction(77, 6)  # 12.83 m; the rebound 11.55 m: e = sqrt(0.9) = 0.9487
    step = rebound_height_substitution(float(h_drop), float(h_drop * Fraction(9, 10)))
    assert step.latex == (r"e = \sqrt{\frac{11.55 \,\mathrm{m}}{12.83 \,\mathrm{m}}}"
                          r" \approx 0.949")
    assert step.reason == "the numbers: h = 12.83 m, h' = 11.55 m"
    check_with("rebound_height", step)
    # Heights that are short decimals are written as they are (the lessons' heights).
    assert rebound_height_substitution(1.0, 0.6).latex.startswith(r"e = \sqrt{\frac{0.6 ")


def test_a_wrong_shown_value_fails_the_checker() -> None:
    step = rebound_height_substitution(1.0, 0.6, digits=3)
    wrong_value = sympy.Float("0.776", 3)
    wrong = dataclasses.replace(step, value=wrong_value, latex=step_latex(step.expr, wrong_value))
    with pytest.raises(DerivationError, match="exact value"):
        check_with("rebound_height", wrong)
    other = substitute(
        derivation("rebound_height").step("e from heights"), {h: 1.0, hp: 0.5}, key="e with numbers"
    )
    mixed = dataclasses.replace(other, inputs=step.inputs)  # numbers written != inputs
    with pytest.raises(DerivationError):
        check_with("rebound_height", mixed)


def test_the_worked_example_in_7_writes_each_mass_twice_and_a_swap_of_them_fails() -> None:
    d = derivation("elastic_velocities")
    given = {S.m1: Fraction("0.01"), S.m2: Fraction("0.03"), S.u1: Fraction(5),
             S.u2: Fraction(-5)}
    step = substitute(d.step("(7)"), given, key="(7) with numbers")
    # The module's numbers as it gives them, and v1 exactly: -10.
    assert step.latex == (r"v_1 = 5 \frac{0.01 - 0.03}{0.01 + 0.03} + "
                          r"\frac{2 \times 0.03 \left(-5\right)}{0.01 + 0.03} "
                          r"= -10")
    check_with("elastic_velocities", step)
    # The same numbers, the masses swapped in the expression: written once or twice, each is
    # an input, but the value they give is not the one shown.
    swapped = substitute(d.step("(7)"), {**given, S.m1: given[S.m2], S.m2: given[S.m1]},
                         key="(7) with numbers")
    wrong = dataclasses.replace(swapped, value=step.value, inputs=step.inputs, exact=step.exact,
                                latex=step_latex(swapped.expr, step.value, exact=step.exact))
    with pytest.raises(DerivationError, match="numbers written in give"):
        check_with("elastic_velocities", wrong)


def test_a_negative_number_after_a_minus_is_bracketed() -> None:
    d = derivation("restitution_general")
    step = substitute(d.step("e"), {S.u1: 5, S.u2: -5, S.v1: -6.25, S.v2: -1.25},
                      key="e with numbers")
    assert step.latex == (r"e = \frac{-1.25 - \left(-6.25\right)}{5 - \left(-5\right)} "
                          r"= 0.5")
    check_with("restitution_general", step)


def test_a_ratio_on_the_left_keeps_its_symbols_and_takes_the_numbers_on_the_right() -> None:
    d = derivation("dart_and_block")
    step = substitute(d.step("answer"), {S.M: Fraction(1), S.m: Fraction("0.02")},
                      key="answer with numbers")
    assert step.latex == r"\frac{\Delta K}{K_{\mathrm{i}}} = \frac{1}{0.02 + 1} \approx 0.980"
    check_with("dart_and_block", step)
    with pytest.raises(ValueError, match="without any of the inputs"):
        substitute(d.step("momentum"), {S.m: 1, S.v: 2, S.M: 3, S.V: 4})


@pytest.mark.parametrize(
    ("h_drop", "h_rebound", "word"),
    [
        (0.0, 0.0, "h must"),
        (1.0, 1.5, "h_rebound must"),
        (1.0, -0.1, "h_rebound must"),
        (math.nan, 0.5, "h must"),
    ],
)
def test_bad_heights_are_refused_naming_the_parameter(
    h_drop: float, h_rebound: float, word: str
) -> None:
    with pytest.raises(ValueError, match=word):
        rebound_height_substitution(h_drop, h_rebound)


# --- the landing and the ball stack ---------------------------------------------------------


def float_at(expr: sympy.Expr, values: dict[sympy.Symbol, float]) -> float:
    """*expr* at *values* (their exact binary values), to 30 digits, as a float."""
    exact = expr.subs({s: sympy.Rational(x) for s, x in values.items()})
    return float(sympy.N(exact, 30))


def test_the_landing_is_the_cores_speed_impulse_and_average_force() -> None:
    mass, height, g_, stop = 50.0, 5.0, 10.0, 0.1
    speed = core.landing_speed(height, g_)
    assert speed == float_at(rhs("landing", "v"), {h: height, S.g: g_}) == 10.0
    assert core.impulse(mass, -speed, 0.0) == mass * speed == 500.0  # J = m v, the change
    force = core.average_force(mass, -speed, 0.0, stop)
    in_weights = float_at(rhs("landing", "in weights"), {h: height, S.g: g_, S.dt: stop})
    assert force == 5000.0 and math.isclose(force / (mass * g_), in_weights, rel_tol=1e-15)


@pytest.mark.parametrize("e_", [1.0, 0.75, 0.7, 0.3])
def test_the_stacked_balls_leave_the_floor_as_the_ball_stack_derivation_says(e_: float) -> None:
    heavy, light, drop, g_ = 0.6, 0.057, 1.0, 9.8
    r_heavy, r_light = 0.12, 0.033
    bodies = [core.Body(math.inf, 0.0, 0.0, radius=0.0, name="floor"),
              core.Body(heavy, drop + r_heavy, 0.0, radius=r_heavy, name="heavy"),
              core.Body(light, drop + 2 * r_heavy + r_light, 0.0, radius=r_light, name="light")]
    run = core.simulate(bodies, restitution=e_, gravity=g_, t_end=1.0)
    # The floor first, then the two balls, at the same instant.
    assert [(ev.i, ev.j) for ev in run.events[:2]] == [(0, 1), (1, 2)]
    assert run.events[1].time == run.events[0].time
    u0 = core.landing_speed(drop, g_)
    leaves = float_at(rhs("ball_stack", "leaves"), {S.u0: u0, M: heavy, m: light, e: e_})
    assert math.isclose(run.events[1].v_j, leaves, rel_tol=1e-12)
    rise = float_at(rhs("ball_stack", "H"), {M: heavy, m: light, e: e_, h: drop})
    assert math.isclose(leaves**2 / (2 * g_), rise, rel_tol=1e-12)


def test_an_exact_value_is_written_after_equals_and_a_rounded_one_after_approx() -> None:
    d = derivation("dart_and_block")
    given = {S.m: Fraction("0.02"), S.v: Fraction(15), S.M: Fraction(1)}
    speed = substitute(d.step("V"), given, key="V with numbers")
    assert not speed.exact and speed.latex.endswith(r"\approx 0.294")
    heavy = substitute(d.step("V"), {**given, S.M: Fraction("0.28")}, key="V with numbers")
    assert heavy.exact and heavy.latex.endswith("= 1")  # 0.3 / 0.3 is exactly 1
    for step in (speed, heavy):
        check_with("dart_and_block", step)


def test_a_step_that_claims_equals_for_a_rounded_value_or_approx_for_an_exact_one_fails(
        ) -> None:
    d = derivation("dart_and_block")
    given = {S.m: Fraction("0.02"), S.v: Fraction(15), S.M: Fraction(1)}
    rounded_step = substitute(d.step("V"), given, key="V with numbers")
    claims_exact = dataclasses.replace(
        rounded_step, exact=True, latex=step_latex(rounded_step.expr, rounded_step.value,
                                                   exact=True))
    with pytest.raises(DerivationError, match=r"shows = 0\.294 but the exact value"):
        check_with("dart_and_block", claims_exact)
    exact_step = substitute(d.step("V"), {**given, S.M: Fraction("0.28")}, key="V with numbers")
    claims_rounded = dataclasses.replace(
        exact_step, exact=False, latex=step_latex(exact_step.expr, exact_step.value))
    with pytest.raises(DerivationError, match="which is the exact value and what the numbers "
                                              "written give: write it after ="):
        check_with("dart_and_block", claims_rounded)


def test_a_given_value_is_written_as_given_and_a_core_result_near_a_short_decimal_as_it() -> None:
    d = derivation("restitution_general")
    # The lesson's 5 and -5 m/s, and the core's float velocities for e = 0.5 (exact decimals).
    step = substitute(d.step("e"), {S.u1: Fraction(5), S.u2: Fraction(-5),
                                    S.v1: -6.250000000000001, S.v2: -1.2499999999999998},
                      key="e with numbers")
    assert step.latex == r"e = \frac{-1.25 - \left(-6.25\right)}{5 - \left(-5\right)} = 0.5"
    assert dict(step.inputs)[S.v1] == sympy.Rational(-25, 4)
    check_with("restitution_general", step)
