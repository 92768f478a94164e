"""The checker: every step of a derivation follows from the steps it says it uses.

A DERIVED step names the earlier steps it uses and the unknowns to eliminate. The checker solves
the used equations for those unknowns (all solutions, ``sympy.solve``), drops the solutions that
contradict a stated condition (dividing (4) by (3) needs ``u1 != v1``, which removes the
no-collision solution ``v1 = u1``), substitutes each remaining solution into the step, evaluates
limits, replaces the notation (m2/m1) by what it stands for, and requires the step to hold
identically: ``lhs - rhs`` simplifies to 0, or for an inequality the difference is provably of
the right sign. There must be at least one admissible solution, so contradictory premises
cannot prove anything. This shows that the used steps (under the conditions) imply the step;
LAW and GIVEN steps are the premises, and tests pin what they say.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

import sympy

from ._model import Derivation, Rule, Step
from ._numeric import (
    WRITTEN_TOLERANCE_UNITS,
    decimal_float,
    significant_figures,
    unit_in_last_figure,
)

__all__ = ["DerivationError", "check_derivation", "check_step"]


class DerivationError(AssertionError):
    """A step does not follow from what it says it uses."""


Resolver = Callable[[str], Derivation]


def _where(d: Derivation, step: Step) -> str:
    return f"step {step.key!r} of {d.name!r}"


def _used_step(d: Derivation, key: str, resolve: Resolver) -> Step:
    if ":" in key:
        other, _, inner = key.partition(":")
        return resolve(other).step(inner)
    return d.step(key)


def _evaluated(x: Any) -> Any:
    # doit() rebuilds the unevaluated display trees with evaluation, and evaluates Limit.
    return x.doit() if isinstance(x, sympy.Basic) else sympy.sympify(x)


def _is_zero(x: Any) -> bool:
    x = sympy.cancel(sympy.together(sympy.expand(x)))
    if x == 0:
        return True
    return bool(sympy.simplify(x) == 0)


def _sign_holds(difference: Any, strict: bool) -> bool:
    for form in (difference, sympy.factor(sympy.cancel(difference))):
        verdict = form.is_positive if strict else form.is_nonnegative
        if verdict:
            return True
    return False


def _holds(relation: Any) -> bool:
    lhs, rhs = relation.lhs, relation.rhs
    if isinstance(relation, sympy.Eq):
        return _is_zero(lhs - rhs)
    if isinstance(relation, (sympy.Le, sympy.Lt)):
        return _sign_holds(rhs - lhs, strict=isinstance(relation, sympy.Lt))
    return _sign_holds(lhs - rhs, strict=isinstance(relation, sympy.Gt))


def _check_definition(d: Derivation, index: int, step: Step, resolve: Resolver) -> None:
    new = step.expr.lhs
    if not isinstance(step.expr, sympy.Eq) or new in step.expr.rhs.free_symbols:
        raise DerivationError(f"{_where(d, step)}: a definition is 'symbol = expression "
                              "without that symbol'")
    # Fresh means unused so far, here and in every step cited from another derivation.
    earlier = list(d.steps[:index])
    earlier += [_used_step(d, key, resolve) for s in d.steps for key in s.uses if ":" in key]
    for other in earlier:
        if new in other.expr.free_symbols:
            raise DerivationError(f"{_where(d, step)}: {new} is already used by step "
                                  f"{other.key!r}, so this is not a definition")
    notation = {s for s, _ in d.notation}
    if new in notation:
        raise DerivationError(f"{_where(d, step)}: {new} is notation, not a new quantity")


def _check_derived(d: Derivation, step: Step, resolve: Resolver) -> None:
    used = [_used_step(d, key, resolve) for key in step.uses]
    equations = [_evaluated(u.expr.lhs) - _evaluated(u.expr.rhs) for u in used]
    if step.eliminate:
        solutions: Sequence[dict[Any, Any]] = sympy.solve(
            equations, list(step.eliminate), dict=True
        )
    else:
        if any(not _is_zero(x) for x in equations):
            raise DerivationError(f"{_where(d, step)}: with nothing to eliminate the steps it "
                                  "uses must be identities")
        solutions = [{}]
    conditions = [c.expr for c in (*d.assumptions, *step.conditions)]
    notation = dict(d.notation)
    admissible = []
    for solution in solutions:
        verdicts = [sympy.simplify(_evaluated(c.subs(solution)).subs(notation))
                    for c in conditions]
        if all(v is not sympy.false for v in verdicts):
            admissible.append(solution)
    if not admissible:
        raise DerivationError(
            f"{_where(d, step)}: solving {list(step.uses)} for {list(step.eliminate)} leaves no "
            f"solution that meets the conditions (solutions: {solutions})"
        )
    for solution in admissible:
        # Substitute side by side: substituting into the relation would let sympy decide it.
        relation = step.expr.func(
            _evaluated(step.expr.lhs.subs(solution)).subs(notation),
            _evaluated(step.expr.rhs.subs(solution)).subs(notation),
            evaluate=False,
        )
        if not _holds(relation):
            raise DerivationError(
                f"{_where(d, step)} does not follow from {list(step.uses)}: with {solution} "
                f"it reads {relation.lhs} vs {relation.rhs}, and the difference is not "
                f"{'zero' if isinstance(step.expr, sympy.Eq) else 'of the right sign'}"
            )


def _check_numeric(d: Derivation, step: Step, resolve: Resolver) -> None:
    """A numeric step writes its inputs as the number rule does (an exact decimal as itself,
    any other rounded, all to the same figures), its value exactly after ``=`` or rounded after
    ``\\approx``, and the numbers written work out to the value shown."""
    (used,) = (_used_step(d, key, resolve) for key in step.uses)
    if not (isinstance(used.expr, sympy.Eq) and isinstance(step.expr, sympy.Eq)
            and used.expr.lhs == step.expr.lhs):
        raise DerivationError(f"{_where(d, step)}: a numeric step keeps the left-hand side "
                              f"{used.expr.lhs} of the step it evaluates")
    inputs = dict(step.inputs)
    missing = used.expr.rhs.free_symbols - set(inputs)
    if missing:
        raise DerivationError(f"{_where(d, step)}: no number given for {sorted(map(str, missing))}")
    figures = significant_figures(step.value)
    value = _decimal(step.value)
    # The right-hand side at the exact inputs, exactly (a Rational, or a root of one).
    at_inputs = used.expr.rhs.doit().subs(inputs)
    exact = at_inputs if step.exact else sympy.N(used.expr.rhs.subs(inputs), 30)
    if step.exact:
        # "=": the value is the right-hand side exactly.
        if sympy.simplify(exact - value) != 0:
            raise DerivationError(f"{_where(d, step)}: shows = {step.value} but the exact value "
                                  f"is {sympy.N(exact, 20)}")
    else:
        # "≈": the value shown is the exact value rounded to the figures shown ...
        half_unit = sympy.Rational(1, 2) * unit_in_last_figure(exact, figures)
        if abs(value - exact) > half_unit:
            raise DerivationError(f"{_where(d, step)}: shows {step.value} but the exact value "
                                  f"is {exact} (to {figures} figures)")
        # ... and had to be: a value that the numbers written give exactly is written after
        # "=" (checked below, once those numbers are known).
        exact_value = sympy.simplify(at_inputs - value) == 0
    # The numbers written into the expression: each input either as itself, exactly, or
    # rounded, all the rounded ones to the same figures. An input may be written more than once
    # (m1 + m2 under two fractions): they are compared as sets; where each one is written is
    # checked by the value below.
    floats = [x for x in sympy.preorder_traversal(step.expr.rhs) if isinstance(x, sympy.Float)]
    written = {_decimal(f) for f in floats}
    as_given = {x for x in inputs.values() if x in written}
    rounded_floats = [f for f in floats if _decimal(f) not in as_given]
    rounded_figures = {significant_figures(f) for f in rounded_floats}
    if len(rounded_figures) > 1:
        raise DerivationError(f"{_where(d, step)}: writes its rounded inputs to different "
                              f"numbers of figures {sorted(rounded_figures)}")
    input_figures = rounded_figures.pop() if rounded_figures else figures
    expected = sorted(as_given | {_decimal(decimal_float(x, input_figures))
                                  for x in inputs.values() if x not in as_given})
    if sorted(written) != expected:
        raise DerivationError(f"{_where(d, step)}: writes the numbers {sorted(written)}, but "
                              f"its inputs, exact or to {input_figures} figures, are {expected}")
    # ... and with them the expression evaluates to the value shown: exactly after "=", up to
    # the rounding after "≈".
    shown_exact = _evaluated(step.expr.rhs.xreplace({f: _decimal(f) for f in floats}))
    if step.exact:
        if sympy.simplify(shown_exact - value) == 0:
            return
        raise DerivationError(f"{_where(d, step)}: the numbers written in give "
                              f"{sympy.N(shown_exact, 20)}, not exactly {step.value}")
    if exact_value and sympy.simplify(shown_exact - value) == 0:
        raise DerivationError(f"{_where(d, step)}: shows ≈ {step.value}, which is the exact "
                              "value and what the numbers written give: write it after =")
    shown = sympy.N(shown_exact, 30)
    bound = WRITTEN_TOLERANCE_UNITS * unit_in_last_figure(exact, min(figures, input_figures))
    if not shown.is_number or abs(shown - exact) > bound:
        raise DerivationError(f"{_where(d, step)}: the numbers written in give {shown}, "
                              f"not the exact value {exact}")


def _decimal(x: Any) -> Any:
    """The decimal a Float prints as, exactly (its binary value has only that many figures'
    worth of bits, so it is not the decimal itself)."""
    return sympy.Rational(str(x))


def check_step(d: Derivation, key: str, resolve: Resolver) -> None:
    """Raise :class:`DerivationError` unless step *key* of *d* follows from what it uses."""
    index = next((i for i, s in enumerate(d.steps) if s.key == key), None)
    if index is None:
        raise KeyError(f"derivation {d.name!r} has no step {key!r}")
    step = d.steps[index]
    if step.rule is Rule.DEFINITION:
        _check_definition(d, index, step, resolve)
    elif step.rule is Rule.DERIVED:
        _check_derived(d, step, resolve)
    elif step.rule is Rule.NUMERIC:
        _check_numeric(d, step, resolve)


def _cited(d: Derivation) -> set[str]:
    return {key.partition(":")[0] for s in d.steps for key in s.uses if ":" in key}


def check_derivation(d: Derivation, resolve: Resolver) -> None:
    """Check every step of *d*, and that no chain of citations leads back to *d*."""
    stack, seen = list(_cited(d)), set()
    while stack:
        name = stack.pop()
        if name == d.name:
            raise DerivationError(f"derivation {d.name!r} cites itself through other derivations")
        if name not in seen:
            seen.add(name)
            stack.extend(_cited(resolve(name)))
    for step in d.steps:
        check_step(d, step.key, resolve)
