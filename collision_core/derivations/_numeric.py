"""Numbers substituted into a derived step, shown to a stated number of significant figures.

The numbers written into the expression are sympy Floats whose precision is the number of
figures shown, so the printer writes "1.00", not "1" or "1.0000000". The value after
``\\approx`` is the exact result for the exact inputs (what the core computes), rounded once.
"""

from __future__ import annotations

import decimal
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import sympy
from sympy.core.numbers import prec_to_dps

from ._model import Rule, Step, eq, mul

__all__ = ["MAX_INPUT_FIGURES", "WRITTEN_TOLERANCE_UNITS", "decimal_float", "input_figures",
           "significant_figures", "substitute", "unit_in_last_figure"]

#: How far the expression, worked out from the numbers written into it, may lie from the exact
#: value, in units of the last figure shown (of the value, or of the inputs if they show fewer):
#: what the checker allows (collision_core/derivations/_check.py).
WRITTEN_TOLERANCE_UNITS = 3
#: The most significant figures :func:`input_figures` writes an input with (a float's 17).
MAX_INPUT_FIGURES = 17

Number = int | float | Fraction


def _exact(x: Any) -> Any:
    if isinstance(x, Fraction):
        return sympy.Rational(x.numerator, x.denominator)
    return sympy.Rational(x)  # a float is taken at its exact binary value


def decimal_float(x: Any, figures: int) -> Any:
    """*x* rounded (half to even) to *figures* significant figures, as a sympy Float that
    prints exactly those figures."""
    if figures < 1:
        raise ValueError(f"figures must be a whole number >= 1, got {figures}")
    q = _exact(x)
    with decimal.localcontext() as ctx:
        ctx.prec = figures
        ctx.rounding = decimal.ROUND_HALF_EVEN
        d = decimal.Decimal(int(q.p)) / decimal.Decimal(int(q.q))
    return sympy.Float(str(d), figures)


def unit_in_last_figure(x: Any, figures: int) -> Any:
    """One unit in the last of *figures* significant figures of the sympy number *x*."""
    if x.is_zero:
        return sympy.Integer(10) ** (-figures)
    exponent = sympy.floor(sympy.log(abs(x), 10))
    return sympy.Integer(10) ** (exponent - figures + 1)


def input_figures(expr: Any, inputs: Mapping[Any, Number], digits: int, start: int) -> int:
    """The fewest significant figures, from *start* on, to write *inputs* with so that *expr*
    worked out from the written numbers lies within :data:`WRITTEN_TOLERANCE_UNITS` units of the
    last figure of its exact value shown to *digits* figures (or to the inputs' figures, if
    fewer).

    Rounding the inputs moves the result by their rounding errors times its sensitivity to
    them: ``sqrt(11.6 m / 12.8 m)`` is 0.952 where the exact heights 12.83 m and 11.55 m give
    e = 0.949, and a learner who works the step out from the numbers shown must get the value
    shown. One more figure at a time until it holds (0.9488 from 11.55 and 12.83).

    Raises
    ------
    ValueError
        If even :data:`MAX_INPUT_FIGURES` figures do not bring it within the bound.
    """
    evaluated = expr.doit()
    exact = sympy.N(evaluated.subs({s: _exact(x) for s, x in inputs.items()}), 30)
    for figures in range(start, MAX_INPUT_FIGURES + 1):
        written = {s: sympy.Rational(str(decimal_float(x, figures))) for s, x in inputs.items()}
        worked = sympy.N(evaluated.subs(written), 30)
        bound = WRITTEN_TOLERANCE_UNITS * unit_in_last_figure(exact, min(digits, figures))
        if worked.is_number and abs(worked - exact) <= bound:
            return figures
    raise ValueError(f"the numbers of {expr} cannot be written to {MAX_INPUT_FIGURES} figures "
                     f"or fewer so that they give its value {exact} to {digits} figures")


def significant_figures(x: Any) -> int:
    """How many significant figures the Float *x* carries (and prints)."""
    return int(prec_to_dps(x._prec))


def substitute(
    step: Step,
    inputs: Mapping[Any, Number],
    *,
    digits: int = 3,
    input_digits: int | None = None,
    units: Mapping[Any, Any] | None = None,
    reason: str | None = None,
    key: str | None = None,
) -> Step:
    """The numeric step that puts *inputs* into *step* (an ``Eq`` whose left side, a symbol or
    a ratio such as Delta K / K_i, holds none of the inputs).

    Each input is written rounded to *input_digits* (default *digits*) significant figures, or
    to more where those would not give the value shown (:func:`input_figures`), times its unit
    when *units* gives one (e.g. the symbol ``metre``); the value after ``\\approx`` is the
    right-hand side at the exact inputs, rounded to *digits*. The result is a NUMERIC step that
    the checker verifies against *step*.
    """
    # The left side names what is computed (v1, or the fraction Delta K / K_i): it keeps its
    # symbols, so none of them may be an input.
    if not isinstance(step.expr, sympy.Eq) or step.expr.lhs.free_symbols & set(inputs):
        raise ValueError(f"step {step.key!r} must be 'quantity = expression', the quantity "
                         "without any of the inputs, to substitute into")
    units = dict(units or {})
    missing = step.expr.rhs.free_symbols - set(inputs)
    if missing:
        raise ValueError(f"inputs must give every symbol of step {step.key!r}; "
                         f"missing {sorted(map(str, missing))}")
    figures = input_figures(step.expr.rhs, inputs, digits,
                            digits if input_digits is None else input_digits)
    written = {}
    for s, x in inputs.items():
        shown = decimal_float(x, figures)
        written[s] = mul(shown, units[s]) if s in units else shown
    exact = {s: _exact(x) for s, x in inputs.items()}
    value = decimal_float(_rational_value(step.expr.rhs, exact), digits)
    with sympy.evaluate(False):  # keep the written numbers as written: sqrt(0.600 m/1.00 m)
        rhs = step.expr.rhs.xreplace(written)
    return Step.of(
        eq(step.expr.lhs, rhs),
        reason or "put in the numbers",
        key=key or f"{step.key} with numbers",
        rule=Rule.NUMERIC,
        uses=(step.key,),
        value=value,
        inputs=tuple(exact.items()),
    )


def _rational_value(expr: Any, exact: Mapping[Any, Any]) -> Any:
    """The exact value of *expr* at *exact*, as a Rational close enough to round correctly."""
    value = expr.doit().subs(exact)
    if value.is_Rational:
        return value
    # An irrational value (a square root): 40 digits settle any rounding to <= 17 figures.
    return sympy.Rational(str(sympy.N(value, 40)))
