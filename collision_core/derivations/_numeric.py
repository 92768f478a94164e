"""Numbers substituted into a derived step, written as the lessons' number rule writes them.

An input that is an exact decimal (a lesson's given value, as a Fraction of the decimal it was
written as, or a core result within ``EXACT_RELATIVE`` of a decimal of at most *digits*
figures) is written as that decimal, in its shortest form ("0.01", "5"); any other input is
rounded, to as few figures as give the value shown (:func:`input_figures`). The value is
written after ``=`` when it is exact (a decimal of at most *digits* significant figures) and
after ``\\approx``, rounded once to *digits* figures, otherwise. The numbers are sympy Floats
whose precision is the number of figures written, so the printer writes "0.01", not
"0.0100000", and "5", not "5.0".
"""

from __future__ import annotations

import decimal
from collections.abc import Mapping
from fractions import Fraction
from typing import Any

import sympy
from sympy.core.numbers import prec_to_dps

from ._model import Rule, Step, eq, mul

__all__ = ["EXACT_RELATIVE", "MAX_INPUT_FIGURES", "WRITTEN_TOLERANCE_UNITS", "decimal_float",
           "exact_decimal", "input_figures", "significant_figures", "substitute",
           "unit_in_last_figure", "written_inputs", "written_number"]

#: How far the expression, worked out from the numbers written into it, may lie from the exact
#: value, in units of the last figure shown (of the value, or of the inputs if they show fewer):
#: what the checker allows (collision_core/derivations/_check.py).
WRITTEN_TOLERANCE_UNITS = 3
#: The most significant figures :func:`input_figures` writes an input with (a float's 17).
MAX_INPUT_FIGURES = 17
#: How close a float input must be to a short decimal to be taken as that decimal: the rounding
#: a float result of an exact formula carries, far below any rounding to a few figures (the
#: scenes' number rule uses the same bound: scenes/kit/numbers.py).
EXACT_RELATIVE = 1e-12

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


def exact_decimal(x: Number, digits: int) -> decimal.Decimal | None:
    """*x* as the exact decimal it is, or None: an int; a Fraction whose decimal ends (any
    number of figures: a given value written as a decimal); a float within
    :data:`EXACT_RELATIVE` of a decimal of at most *digits* significant figures."""
    if isinstance(x, bool):
        raise TypeError(f"a number to substitute must not be a bool, got {x!r}")
    if isinstance(x, int):
        return decimal.Decimal(x)
    if isinstance(x, Fraction):
        q = x.denominator
        for p in (2, 5):
            while q % p == 0:
                q //= p
        if q != 1:
            return None  # 1/3: no decimal ends
        with decimal.localcontext() as ctx:
            ctx.prec = 60  # a Fraction of a float's decimal has at most 17 figures
            d = decimal.Decimal(x.numerator) / decimal.Decimal(x.denominator)
        return d.normalize()
    x = float(x)
    if x == 0.0:
        return decimal.Decimal(0)
    rounded = decimal.Decimal(f"{x:.{digits - 1}e}")
    binary = decimal.Decimal(x)  # the float's exact value: compared in decimal, not in floats
    if abs(rounded - binary) <= decimal.Decimal(EXACT_RELATIVE) * abs(binary):
        return rounded.normalize()
    return None


def written_number(d: decimal.Decimal) -> Any:
    """The exact decimal *d* as the step writes it: a Float that prints exactly its own figures
    ("0.01", "5", "5000"; the printer drops a whole number's point)."""
    text = format(d.normalize(), "f")
    digits = len(text.lstrip("-").replace(".", "").lstrip("0")) or 1
    return sympy.Float(text, digits)


def unit_in_last_figure(x: Any, figures: int) -> Any:
    """One unit in the last of *figures* significant figures of the sympy number *x*."""
    if x.is_zero:
        return sympy.Integer(10) ** (-figures)
    exponent = sympy.floor(sympy.log(abs(x), 10))
    return sympy.Integer(10) ** (exponent - figures + 1)


def input_figures(expr: Any, inputs: Mapping[Any, Number], digits: int, start: int,
                  exact_inputs: Mapping[Any, Any] | None = None) -> int:
    """The fewest significant figures, from *start* on, to write *inputs* with so that *expr*
    worked out from the written numbers (and *exact_inputs*, written exactly) lies within
    :data:`WRITTEN_TOLERANCE_UNITS` units of the last figure of its exact value shown to
    *digits* figures (or to the inputs' figures, if fewer).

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
    fixed = dict(exact_inputs or {})
    exact = sympy.N(evaluated.subs({**fixed, **{s: _exact(x) for s, x in inputs.items()}}), 30)
    for figures in range(start, MAX_INPUT_FIGURES + 1):
        written = {s: sympy.Rational(str(decimal_float(x, figures))) for s, x in inputs.items()}
        worked = sympy.N(evaluated.subs({**fixed, **written}), 30)
        bound = WRITTEN_TOLERANCE_UNITS * unit_in_last_figure(exact, min(digits, figures))
        if worked.is_number and abs(worked - exact) <= bound:
            return figures
    raise ValueError(f"the numbers of {expr} cannot be written to {MAX_INPUT_FIGURES} figures "
                     f"or fewer so that they give its value {exact} to {digits} figures")


def significant_figures(x: Any) -> int:
    """How many significant figures the Float *x* carries (and prints)."""
    return int(prec_to_dps(x._prec))


def written_inputs(expr: Any, inputs: Mapping[Any, Number], *, digits: int = 3,
                   input_digits: int | None = None) -> tuple[dict[Any, Any], dict[Any, Any]]:
    """The exact value each input is taken as, and the number written for it in *expr*: an
    exact decimal (:func:`exact_decimal`) as itself, any other rounded to *input_digits*
    (default *digits*) figures or to more where those would not give *expr*'s value to
    *digits* figures (:func:`input_figures`)."""
    decimals = {s: exact_decimal(x, digits) for s, x in inputs.items()}
    exact = {s: sympy.Rational(str(d)) if d is not None else _exact(inputs[s])
             for s, d in decimals.items()}
    rounded = {s: inputs[s] for s, d in decimals.items() if d is None}
    fixed = {s: exact[s] for s, d in decimals.items() if d is not None}
    figures = input_figures(expr, rounded, digits,
                            digits if input_digits is None else input_digits, fixed) \
        if rounded else digits
    numbers = {s: written_number(d) if d is not None else decimal_float(inputs[s], figures)
               for s, d in decimals.items()}
    return exact, numbers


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

    An input that is an exact decimal (:func:`exact_decimal`) is written as that decimal, and
    taken as it; any other is written rounded to *input_digits* (default *digits*) significant
    figures, or to more where those would not give the value shown (:func:`input_figures`);
    each times its unit when *units* gives one (e.g. the symbol ``metre``). The value is the
    right-hand side at the exact inputs: after ``=`` when it is a decimal of at most *digits*
    figures, else after ``\\approx``, rounded to *digits*. The result is a NUMERIC step that the
    checker verifies against *step*.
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
    exact, numbers = written_inputs(step.expr.rhs, inputs, digits=digits,
                                    input_digits=input_digits)
    written = {s: mul(n, units[s]) if s in units else n for s, n in numbers.items()}
    result = _rational_value(step.expr.rhs, exact)
    ends = exact_decimal(Fraction(int(result.p), int(result.q)), digits) \
        if result.is_Rational else None
    short = ends is not None and len(ends.as_tuple().digits) <= digits
    if short and numbers.keys() - {s for s in numbers if sympy.Rational(str(numbers[s]))
                                   == exact[s]}:
        # Some inputs are rounded: "=" only if the numbers written still give it exactly.
        worked = step.expr.rhs.doit().subs({s: sympy.Rational(str(n)) for s, n in
                                            numbers.items()})
        short = sympy.simplify(worked - result) == 0
    value = written_number(ends) if short and ends is not None else \
        decimal_float(result, digits)
    with sympy.evaluate(False):  # keep the written numbers as written: sqrt(0.6 m/1 m)
        rhs = step.expr.rhs.xreplace(written)
    return Step.of(
        eq(step.expr.lhs, rhs),
        reason or "put in the numbers",
        key=key or f"{step.key} with numbers",
        rule=Rule.NUMERIC,
        uses=(step.key,),
        value=value,
        exact=short,
        inputs=tuple(exact.items()),
    )


def _rational_value(expr: Any, exact: Mapping[Any, Any]) -> Any:
    """The exact value of *expr* at *exact*, as a Rational close enough to round correctly."""
    value = expr.doit().subs(exact)
    if value.is_Rational:
        return value
    # An irrational value (a square root): 40 digits settle any rounding to <= 17 figures.
    return sympy.Rational(str(sympy.N(value, 40)))
