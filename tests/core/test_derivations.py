"""Every equation a lesson shows is derived with sympy, and every step is checked.

The checker (``collision_core.derivations._check``) proves each step from the steps it cites;
these tests run it on every derivation, show that it rejects wrong steps (the module's
misprint before (7) first of all), pin the premises and the results to formulas written out
here, check that each step's LaTeX is printed from its expression and compiles, and that the
core's numeric functions equal the symbolic results at exact Fractions.
"""

from __future__ import annotations

import dataclasses
import functools
import subprocess
import sys
from pathlib import Path

import pytest
import sympy
from sympy.printing.latex import LatexPrinter

from collision_core.derivations import (
    DERIVATIONS,
    SYMBOL_LATEX,
    Derivation,
    DerivationError,
    Rule,
    Step,
    check,
    derivation,
    rebound_height_substitution,
    to_latex,
)
from collision_core.derivations import symbols as S
from collision_core.derivations._model import add, eq, frac, mul, power, step_latex, sub

ROOT = Path(__file__).resolve().parents[2]



def replace_step(d: Derivation, key: str, new: Step) -> Derivation:
    steps = tuple(new if s.key == key else s for s in d.steps)
    return dataclasses.replace(d, steps=steps, symbols={})


def restated(step: Step, expr: object, **changes: object) -> Step:
    """The same step (same citations) stating *expr* instead."""
    fields = {
        "key": step.key,
        "label": step.label,
        "rule": step.rule,
        "uses": step.uses,
        "eliminate": step.eliminate,
        "conditions": step.conditions,
        **changes,
    }
    return Step.of(expr, step.reason, **fields)


def same(a: object, b: object) -> bool:
    return sympy.simplify(sympy.sympify(a) - sympy.sympify(b)) == 0


# --- every step follows ------------------------------------------------------------------------


@pytest.mark.parametrize("name", sorted(DERIVATIONS))
def test_every_step_follows_from_the_steps_it_cites(name: str) -> None:
    check(name)


m1, m2, u1, u2, v1, v2, e, g, h, hp = S.m1, S.m2, S.u1, S.u2, S.v1, S.v2, S.e, S.g, S.h, S.h_prime
m, M, v, V = S.m, S.M, S.v, S.V

# The premises of each derivation, written out here: only laws of the lesson and hypotheses of
# the case may be taken without proof.
PREMISES = {
    "elastic_velocities": {
        "(1)": sympy.Eq(m1 * u1 + m2 * u2, m1 * v1 + m2 * v2),
        "(2)": sympy.Eq(m1 * u1**2 / 2 + m2 * u2**2 / 2, m1 * v1**2 / 2 + m2 * v2**2 / 2),
    },
    "special_cases": {"case 1": sympy.Eq(m1, m2), "at rest": sympy.Eq(u2, 0)},
    "rebound_height": {
        "e": sympy.Eq(e, (v2 - v1) / (u1 - u2)),
        "u2": sympy.Eq(u2, 0),
        "v2": sympy.Eq(v2, 0),
        "fall": sympy.Eq(m1 * u1**2 / 2, m1 * g * h),
        "rise": sympy.Eq(m1 * v1**2 / 2, m1 * g * hp),
    },
    "energy_transfer": {"at rest": sympy.Eq(u2, 0), "equal masses": sympy.Eq(m1, m2)},
    "dart_and_block": {"momentum": sympy.Eq(m * v, (m + M) * V),
                       "swing": sympy.Eq((m + M) * V**2 / 2, (m + M) * g * S.H)},
    "restitution_general": {
        "(1)": sympy.Eq(m1 * u1 + m2 * u2, m1 * v1 + m2 * v2),
        "e": sympy.Eq(e, (v2 - v1) / (u1 - u2)),
    },
    "landing": {
        "fall": sympy.Eq(m * v**2 / 2, m * g * h),
        "impulse": sympy.Eq(S.J, m * v),
        "force": sympy.Eq(S.F, S.J / S.dt),
        "net": sympy.Eq(S.F_floor - S.W, S.F),
    },
    "ball_stack": {
        "fall": sympy.Eq(m * S.u0**2 / 2, m * g * h),
        "body 1": sympy.Eq(m1, M),
        "body 2": sympy.Eq(m2, m),
        "heavy up": sympy.Eq(u1, e * S.u0),
        "light down": sympy.Eq(u2, -S.u0),
        "rise": sympy.Eq(m * v2**2 / 2, m * g * S.H),
        "elastic": sympy.Eq(e, 1),
    },
}


# What a step may assume besides the symbols' signs, also written out here: a condition can only
# discard solutions, but a wrong one could discard the solution that refutes a step.
CONDITIONS = {
    ("elastic_velocities", "(4)/(3)"): [sympy.Ne(u1, v1)],
    ("rebound_height", "u1"): [sympy.Lt(u1, 0)],
    ("rebound_height", "v1"): [sympy.Gt(v1, 0)],
    ("landing", "v"): [sympy.Gt(v, 0)],
    ("dart_and_block", "v from H"): [sympy.Gt(V, 0)],
}
ASSUMPTIONS = {
    "elastic_velocities": [],
    "special_cases": [],
    "rebound_height": [sympy.Ne(u1, u2)],
    "energy_transfer": [sympy.Ne(u1, 0)],
    "dart_and_block": [sympy.Ne(v, 0)],
    "restitution_general": [sympy.Ne(u1, u2)],
    "landing": [],
    "ball_stack": [sympy.Ne(M, m)],
}


@pytest.mark.parametrize("name", sorted(DERIVATIONS))
def test_the_only_premises_are_the_laws_and_hypotheses_of_the_lesson(name: str) -> None:
    premises = {s.key: s for s in derivation(name) if s.rule in (Rule.LAW, Rule.GIVEN)}
    assert set(premises) == set(PREMISES[name])
    for key, expected in PREMISES[name].items():
        stated = premises[key].expr
        assert same(stated.lhs.doit() - stated.rhs.doit(), expected.lhs - expected.rhs), key
    # Every other step is a definition of a new quantity or is derived from cited steps.
    for step in derivation(name):
        assert step.rule in (Rule.LAW, Rule.GIVEN, Rule.DEFINITION, Rule.DERIVED), step.key
        if step.rule is Rule.DERIVED and not step.uses:
            # A derived step that cites nothing is an identity of algebra, true as it stands
            # (a^2 - b^2 = (a - b)(a + b)): never a hidden premise about the bodies.
            assert sympy.expand(step.expr.lhs - step.expr.rhs) == 0, step.key
            assert not step.expr.free_symbols & {m1, m2, u1, u2, v1, v2, e, g, h, hp}, step.key


@pytest.mark.parametrize("name", sorted(DERIVATIONS))
def test_the_only_conditions_are_the_stated_ones(name: str) -> None:
    d = derivation(name)
    assert [c.expr for c in d.assumptions] == ASSUMPTIONS[name]
    for step in d:
        assert [c.expr for c in step.conditions] == CONDITIONS.get((name, step.key), [])
        assert all(c.text.strip() for c in step.conditions)


# --- each derivation ends where the lesson says ----------------------------------------------


@functools.cache
def rhs(name: str, key: str) -> sympy.Expr:
    """The derived result of step *key*, in the inputs alone (cached: simplify is slow)."""
    return derivation(name).result(key)


def test_elastic_velocities_reach_equations_7_and_8_through_the_corrected_step() -> None:
    d = derivation("elastic_velocities")
    assert [s.label for s in d if s.label] == [f"({i})" for i in range(1, 9)]
    corrected = d.step("before (7)").expr
    assert same(corrected.lhs - corrected.rhs, v1 * (m1 + m2) - u1 * (m1 - m2) - 2 * m2 * u2)
    assert same(rhs("elastic_velocities", "(7)"), ((m1 - m2) * u1 + 2 * m2 * u2) / (m1 + m2))
    assert same(rhs("elastic_velocities", "(8)"), (2 * m1 * u1 - (m1 - m2) * u2) / (m1 + m2))
    assert d.step("(4)/(3)").conditions[0].expr == sympy.Ne(u1, v1)


def test_the_misprinted_step_before_7_fails_the_checker() -> None:
    d = derivation("elastic_velocities")
    good = d.step("before (7)")
    misprint = restated(good, eq(mul(v1, add(m1, m2)), add(mul(u1, sub(m1, m2)), mul(2, m1, m2))))
    assert misprint.latex == r"v_1 \left(m_1 + m_2\right) = u_1 \left(m_1 - m_2\right) + 2 m_1 m_2"
    with pytest.raises(DerivationError, match=r"before \(7\).*does not follow"):
        check(replace_step(d, "before (7)", misprint))


def test_no_derivation_shows_the_misprint() -> None:
    for name in DERIVATIONS:
        for step in derivation(name):
            assert "2 m_1 m_2" not in step.latex, (name, step.key)


def test_dividing_4_by_3_needs_u1_not_equal_to_v1() -> None:
    # Without the condition the no-collision solution v1 = u1, v2 = u2 is admissible, and there
    # u1 + v1 = v2 + u2 is false: the checker must refuse the division.
    d = derivation("elastic_velocities")
    bare = dataclasses.replace(d.step("(4)/(3)"), conditions=())
    with pytest.raises(DerivationError, match=r"v1: u1"):
        check(replace_step(d, "(4)/(3)", bare))


def test_a_wrong_sign_in_equation_8_fails_the_checker() -> None:
    d = derivation("elastic_velocities")
    good = d.step("(8)")
    wrong = restated(
        good,
        eq(v2, add(frac(mul(2, m1, u1), add(m1, m2)), mul(u2, frac(sub(m1, m2), add(m1, m2))))),
    )
    with pytest.raises(DerivationError, match=r"\(8\)"):
        check(replace_step(d, "(8)", wrong))


def test_special_cases_are_exact_for_every_ratio_and_limits_only_at_the_ends() -> None:
    assert rhs("special_cases", "case 1 v1") == u2
    assert rhs("special_cases", "case 1 v2") == u1
    assert same(rhs("special_cases", "exact v1"), u1 * (m1 - m2) / (m1 + m2))
    assert same(rhs("special_cases", "exact v2"), 2 * m1 * u1 / (m1 + m2))
    d = derivation("special_cases")
    limits = {
        "case 2 limit v1": (S.ratio_21, -u1),
        "case 2 limit v2": (S.ratio_21, 0),
        "case 3 limit v1": (S.ratio_12, u1),
        "case 3 limit v2": (S.ratio_12, 2 * u1),
    }
    for key, (ratio, value) in limits.items():
        limit = d.step(key).expr.lhs
        assert isinstance(limit, sympy.Limit) and limit.args[1:3] == (ratio, sympy.oo), key
        assert d.step(key).expr.rhs.doit() == value, key
    assert dict(d.notation) == {S.ratio_21: m2 / m1, S.ratio_12: m1 / m2}
    # The lesson's finite example, 10 kg on 0.1 kg: v1 = 0.980 u1, v2 = 1.980 u1, not u1, 2 u1.
    at = {m1: 10, m2: sympy.Rational(1, 10)}
    assert rhs("special_cases", "exact v1").subs(at) == sympy.Rational(99, 101) * u1
    assert rhs("special_cases", "exact v2").subs(at) == sympy.Rational(200, 101) * u1


def test_case_2_stated_as_an_equality_fails_the_checker() -> None:
    d = derivation("special_cases")
    good = d.step("case 2 v1")
    equality = restated(good, eq(v1, mul(-1, u1)))
    with pytest.raises(DerivationError):
        check(replace_step(d, "case 2 v1", equality))
    wrong_limit = restated(d.step("case 2 limit v2"), eq(sympy.Limit(v2, S.ratio_21, sympy.oo), u1))
    with pytest.raises(DerivationError):
        check(replace_step(d, "case 2 limit v2", wrong_limit))


def test_rebound_height_gives_e_from_heights_and_each_rebound_e_squared_as_high() -> None:
    d = derivation("rebound_height")
    assert d.step("e").latex == r"e = \frac{v_2 - v_1}{u_1 - u_2}"
    assert d.step("u1").latex == r"u_1 = - \sqrt{2 g h}"
    assert d.step("v1").latex == r"v_1 = \sqrt{2 g h'}"
    assert d.step("e from heights").latex == r"e = \sqrt{\frac{h'}{h}}"
    assert d.step("h'").latex == r"h' = e^{2} h"
    assert same(rhs("rebound_height", "e from heights"), sympy.sqrt(hp / h))
    assert same(rhs("rebound_height", "h'"), e**2 * h)


def test_the_falling_ball_must_move_down() -> None:
    # Without "u1 < 0" the root +sqrt(2 g h) is admissible too, and u1 = -sqrt(2 g h) does not
    # follow from energy alone.
    d = derivation("rebound_height")
    bare = dataclasses.replace(d.step("u1"), conditions=())
    with pytest.raises(DerivationError):
        check(replace_step(d, "u1", bare))


def test_energy_transfer_is_4_m1_m2_over_the_squared_sum_and_at_most_1() -> None:
    d = derivation("energy_transfer")
    assert same(rhs("energy_transfer", "fraction of masses"), 4 * m1 * m2 / (m1 + m2) ** 2)
    ratio = rhs("energy_transfer", "fraction of ratio")
    assert same(ratio, 4 * (m1 / m2) / (1 + m1 / m2) ** 2)
    assert isinstance(d.step("at most 1").expr, sympy.Le)
    assert rhs("energy_transfer", "all of it") == 1
    x = sympy.Symbol("x", positive=True)  # the maximum by calculus, too: only at m1 = m2
    f = 4 * x / (1 + x) ** 2
    assert sympy.solve(sympy.diff(f, x), x) == [1] and f.subs(x, 1) == 1


def test_a_wrong_bound_fails_the_checker() -> None:
    d = derivation("energy_transfer")
    good = d.step("at most 1")
    wrong = restated(good, sympy.Le(frac(S.K_2_after, S.K_1), sympy.Rational(1, 2), evaluate=False))
    with pytest.raises(DerivationError, match="right sign"):
        check(replace_step(d, "at most 1", wrong))


def test_dart_and_block_loses_M_over_m_plus_M() -> None:
    assert same(rhs("dart_and_block", "V"), m * v / (m + M))
    assert same(rhs("dart_and_block", "answer"), M / (m + M))
    assert derivation("dart_and_block").step("answer").latex == (
        r"\frac{\Delta K}{K_{\mathrm{i}}} = \frac{M}{m + M}"
    )


def test_the_hanging_block_swings_up_to_V_squared_over_2g_and_gives_the_darts_speed() -> None:
    assert same(rhs("dart_and_block", "H"), V**2 / (2 * g))
    assert same(rhs("dart_and_block", "v from H"), (m + M) / m * sympy.sqrt(2 * g * S.H))
    d = derivation("dart_and_block")
    assert d.step("v from H").latex == r"v = \frac{m + M}{m} \sqrt{2 g H}"
    # Without the condition V > 0 the swing's other root (V < 0) would give a dart flying
    # backwards, and the step could not claim the positive root alone.
    bare = restated(d.step("v from H"), d.step("v from H").expr, conditions=())
    with pytest.raises(DerivationError, match="does not follow"):
        check(replace_step(d, "v from H", bare))


def test_landing_gives_the_net_force_the_floors_push_and_the_force_in_weights() -> None:
    assert same(rhs("landing", "v"), sympy.sqrt(2 * g * h))
    assert same(rhs("landing", "floor"), S.F + m * g)  # the weight W = m g written out
    assert same(rhs("landing", "in weights"), sympy.sqrt(2 * g * h) / (g * S.dt))


def test_the_light_ball_on_a_heavy_one_rises_to_3M_minus_m_squared_tending_to_9h() -> None:
    rise = ((e * (2 + e) * M - m) / (M + m)) ** 2 * h
    assert same(rhs("ball_stack", "H"), rise)
    assert same(rhs("ball_stack", "H elastic"), ((3 * M - m) / (M + m)) ** 2 * h)
    assert same(rhs("ball_stack", "limit"), 9 * h)
    # A limit, not the module's "about 3 m": 9 h only as M/m grows without bound.
    assert derivation("ball_stack").step("limit").latex == r"\lim_{M/m \to \infty} H = 9 h"


def test_restitution_general_gives_the_centre_of_mass_form_and_the_loss() -> None:
    vcm = (m1 * u1 + m2 * u2) / (m1 + m2)
    assert same(rhs("restitution_general", "v1"), (1 + e) * vcm - e * u1)
    assert same(rhs("restitution_general", "v2"), (1 + e) * vcm - e * u2)
    mu = m1 * m2 / (m1 + m2)
    assert same(rhs("restitution_general", "loss"), mu * (1 - e**2) * (u1 - u2) ** 2 / 2)
    assert same(rhs("restitution_general", "wall"), (1 + e) * u2 - e * u1)


# --- the checker cannot be fooled ---------------------------------------------------------------


def test_contradictory_premises_prove_nothing() -> None:
    steps = (
        Step.of(eq(m1, m2), "one hypothesis", key="a", rule=Rule.GIVEN),
        Step.of(eq(m1, mul(2, m2)), "a contradicting one", key="b", rule=Rule.GIVEN),
        Step.of(eq(v1, u1), "anything at all", key="c", uses=("a", "b"), eliminate=(m1,)),
    )
    with pytest.raises(DerivationError, match="no solution"):
        check(Derivation("contradiction", "a contradiction", steps))


def test_a_definition_must_name_a_new_quantity() -> None:
    steps = (
        Step.of(eq(v1, u1), "a hypothesis", key="a", rule=Rule.GIVEN),
        Step.of(eq(v1, mul(2, u1)), "not a definition: v1 is taken", key="b", rule=Rule.DEFINITION),
    )
    with pytest.raises(DerivationError, match="already used"):
        check(Derivation("redefinition", "a redefinition", steps))


def test_a_definition_must_be_new_to_the_cited_derivations_too() -> None:
    # m1 occurs in no step before the definition, but in (8) of elastic_velocities, cited later.
    eight = derivation("elastic_velocities").step("(8)").expr
    fresh = Step.of(eq(S.K_1, mul(2, u1)), "a new quantity", key="a", rule=Rule.DEFINITION)
    taken = Step.of(eq(m1, mul(2, u1)), "m1 means a mass in (8)", key="a",
                    rule=Rule.DEFINITION)
    cited = Step.of(eight, "cited", key="(8)", uses=("elastic_velocities:(8)",),
                    eliminate=(v2,))
    check(Derivation("fresh", "a fresh definition", (fresh, cited)))
    with pytest.raises(DerivationError, match=r"already used by step '\(8\)'"):
        check(Derivation("clash", "a clash with a cited step", (taken, cited)))


def test_a_step_may_cite_only_earlier_steps() -> None:
    later = Step.of(eq(v1, u1), "cites the future", key="a", uses=("b",), eliminate=(v1,))
    with pytest.raises(ValueError, match="not an earlier step"):
        Derivation(
            "future",
            "a forward citation",
            (later, Step.of(eq(v1, u1), "x", key="b", rule=Rule.GIVEN)),
        )


def test_a_premise_cannot_cite_and_a_numeric_step_needs_a_value() -> None:
    with pytest.raises(ValueError, match="uses no earlier step"):
        Step.of(eq(v1, u1), "x", key="a", rule=Rule.LAW, uses=("b",))
    with pytest.raises(ValueError, match="exactly one step and has a value"):
        Step.of(eq(v1, u1), "x", key="a", rule=Rule.NUMERIC, uses=("b",))


# --- LaTeX -------------------------------------------------------------------------------------


def all_steps() -> list[tuple[str, Step]]:
    return [(name, s) for name in sorted(DERIVATIONS) for s in derivation(name)]


def test_every_steps_latex_is_printed_from_its_expression() -> None:
    for name, step in all_steps():
        assert step.latex == step_latex(step.expr, step.value), (name, step.key)


def test_a_hand_typed_latex_is_refused() -> None:
    good = derivation("elastic_velocities").step("(7)")
    with pytest.raises(ValueError, match="latex must be printed from expr"):
        dataclasses.replace(good, latex=good.latex.replace("2 m_2", "2 m_1"))


def test_the_printer_is_sympys_own_but_for_the_half_in_front() -> None:
    # Where the printer's one rewrite (1/2 m v^2 rather than m v^2/2) does not apply, its text
    # is exactly sympy's stock LaTeX printer's: the LaTeX means what sympy means by expr.
    stock = LatexPrinter({"order": "none", "symbol_names": dict(SYMBOL_LATEX), "full_prec": True})
    half = sympy.S.Half
    compared = 0
    for _, step in all_steps():
        if not any(
            isinstance(x, sympy.Mul) and half in x.args for x in sympy.preorder_traversal(step.expr)
        ):
            assert step.latex == stock.doprint(step.expr), step.key
            compared += 1
    assert compared > 40
    assert to_latex(mul(half, m1, power(u1, 2))) == r"\frac{1}{2} m_1 u_1^{2}"
    assert to_latex(mul(half, add(m, M), power(V, 2))) == r"\frac{1}{2} \left(m + M\right) V^{2}"
    assert stock.doprint(mul(half, m1, power(u1, 2))) == r"\frac{m_1 u_1^{2}}{2}"


def test_every_symbol_has_its_fixed_name_and_no_internal_name_reaches_the_screen() -> None:
    internal = ("ratio", "prime", "_after", "v_cm", "K_lost", "metre")
    for name, step in all_steps():
        symbols = step.expr.free_symbols | {
            x.args[1] for x in sympy.preorder_traversal(step.expr) if isinstance(x, sympy.Limit)
        }
        assert symbols <= set(SYMBOL_LATEX), (name, step.key)
        for word in internal:
            assert word not in step.latex, (name, step.key, word)


def test_a_mass_ratio_is_never_printed_where_it_is_misread() -> None:
    with pytest.raises(ValueError, match="mass ratio"):
        to_latex(mul(S.ratio_21, u2))  # "m_2/m_1 u_2"
    with pytest.raises(ValueError, match="mass ratio"):
        to_latex(power(S.ratio_12, 2))  # "m_1/m_2^{2}"
    assert to_latex(mul(u2, S.ratio_21)) == "u_2 m_2/m_1"


# --- the registry and the import rule ----------------------------------------------------------


def test_derivations_are_built_once_and_unknown_names_are_refused() -> None:
    assert derivation("special_cases") is derivation("special_cases")
    with pytest.raises(KeyError, match="elastic_velocities"):
        derivation("elastic")
    for name in DERIVATIONS:
        d = derivation(name)
        assert d.name == name and d.title
        used = {s for step in d for s in step.expr.free_symbols}
        assert used <= set(d.symbols.values())


def test_importing_the_core_imports_neither_sympy_nor_manim() -> None:
    code = (
        "import sys, collision_core; "
        "bad = [m for m in ('sympy', 'manim', 'collision_core.derivations') "
        "if m in sys.modules]; print(bad); sys.exit(1 if bad else 0)"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], cwd=ROOT, capture_output=True, text=True, check=False
    )
    assert result.returncode == 0, result.stdout + result.stderr


# --- every formula compiles --------------------------------------------------------------------


@pytest.mark.render
def test_every_steps_latex_compiles_with_mathtexs_template(tmp_path: Path) -> None:
    """All formulas in one document, each in MathTex's own environment (align*) under its
    template: one LaTeX run and one dvisvgm run instead of one each per formula; if it fails,
    each formula alone names the culprit."""
    from manim import MathTex, SVGMobject, config, tempconfig
    from manim.utils.tex_file_writing import tex_to_svg_file

    shown = [s.latex for _, s in all_steps()]
    shown += [
        rebound_height_substitution(1.0, 0.6, digits=4).latex,
        rebound_height_substitution(2.0, 0.5).latex,
    ]
    # MathTex takes each as one string: no {{ }} that it would split on, nothing empty.
    assert all(latex.strip() and "{{" not in latex for latex in shown)
    body = "\n".join(f"\\begin{{align*}}\n{latex}\n\\end{{align*}}" for latex in shown)
    with tempconfig({"media_dir": str(tmp_path)}):
        try:
            svg = tex_to_svg_file(body, None, config.tex_template)
        except ValueError:
            for latex in shown:  # which one: its own MathTex raises with the TeX error
                MathTex(latex)
            raise
        assert len(SVGMobject(svg).submobjects) > len(shown)  # glyphs of every formula
