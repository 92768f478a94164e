"""Steps, derivations, the fixed symbols and the one LaTeX printer they are shown with.

A step's LaTeX is never typed by hand: it is printed from the step's sympy expression by
:func:`to_latex`, with one fixed name for every symbol (``SYMBOL_LATEX``), so that what a scene
shows is what the checker verified. Expressions meant for display are built unevaluated (the
helpers :func:`add`, :func:`mul`, :func:`frac`, ...) so that they keep the textbook's order and
grouping; the checker evaluates them before comparing.
"""

from __future__ import annotations

import enum
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any

import sympy
from sympy.printing.latex import LatexPrinter
from sympy.printing.precedence import PRECEDENCE

__all__ = [
    "SYMBOL_LATEX",
    "Condition",
    "Derivation",
    "Rule",
    "Step",
    "add",
    "eq",
    "frac",
    "mul",
    "neg",
    "power",
    "root",
    "sub",
    "to_latex",
]

# ---------------------------------------------------------------------------------------------
# Symbols. One object per physical quantity, shared by every derivation, so that a step cited
# from another derivation means the same thing there. Masses, heights and g are positive; the
# assumptions let sympy split sqrt(2 g h) and discard roots that cannot be physical.
_POS = {"positive": True}
_REAL = {"real": True}

m1 = sympy.Symbol("m1", **_POS)
m2 = sympy.Symbol("m2", **_POS)
u1 = sympy.Symbol("u1", **_REAL)
u2 = sympy.Symbol("u2", **_REAL)
v1 = sympy.Symbol("v1", **_REAL)
v2 = sympy.Symbol("v2", **_REAL)
e = sympy.Symbol("e", nonnegative=True)
g = sympy.Symbol("g", **_POS)
h = sympy.Symbol("h", **_POS)
h_prime = sympy.Symbol("h_prime", **_POS)
m = sympy.Symbol("m", **_POS)
M = sympy.Symbol("M", **_POS)
v = sympy.Symbol("v", **_REAL)
V = sympy.Symbol("V", **_REAL)
v_cm = sympy.Symbol("v_cm", **_REAL)
mu = sympy.Symbol("mu", **_POS)
K_1 = sympy.Symbol("K_1", **_POS)
K_2_after = sympy.Symbol("K_2_after", nonnegative=True)
K_i = sympy.Symbol("K_i", **_POS)
K_f = sympy.Symbol("K_f", nonnegative=True)
K_lost = sympy.Symbol("K_lost", **_REAL)
# Landing from a jump (impulse) and the ball stack: the impulse, the time of the stop, the net
# force, the floor's push, the weight; the common speed at the floor and the rise.
J = sympy.Symbol("J", **_REAL)
dt = sympy.Symbol("dt", **_POS)
F = sympy.Symbol("F", **_REAL)
F_floor = sympy.Symbol("F_floor", **_REAL)
W = sympy.Symbol("W", **_POS)
u0 = sympy.Symbol("u0", **_POS)
H = sympy.Symbol("H", **_POS)
# Any two numbers, for an identity of algebra a step uses (a^2 - b^2 = (a - b)(a + b)).
a = sympy.Symbol("a", **_REAL)
b = sympy.Symbol("b", **_REAL)
# Mass ratios, shown inline as the ratio they abbreviate (see Derivation.notation).
ratio_21 = sympy.Symbol("ratio_21", **_POS)
ratio_12 = sympy.Symbol("ratio_12", **_POS)
ratio_Mm = sympy.Symbol("ratio_Mm", **_POS)
# The metre as a symbol, so that "0.600 m / 1.00 m" is an honest sympy expression.
metre = sympy.Symbol("metre", **_POS)

SYMBOL_LATEX: Mapping[sympy.Symbol, str] = {
    m1: "m_1",
    m2: "m_2",
    u1: "u_1",
    u2: "u_2",
    v1: "v_1",
    v2: "v_2",
    e: "e",
    g: "g",
    h: "h",
    h_prime: "h'",
    m: "m",
    M: "M",
    v: "v",
    V: "V",
    v_cm: r"v_{\mathrm{cm}}",
    mu: r"\mu",
    K_1: "K_1",
    K_2_after: "K_2'",
    K_i: r"K_{\mathrm{i}}",
    K_f: r"K_{\mathrm{f}}",
    K_lost: r"\Delta K",
    # The impulse is the change of momentum, written so: J is the joule's letter.
    a: "a",
    b: "b",
    J: r"\Delta p",
    dt: r"\Delta t",
    F: "F",
    F_floor: r"F_{\mathrm{floor}}",
    W: "W",
    u0: "u_0",
    H: "H",
    ratio_21: "m_2/m_1",
    ratio_12: "m_1/m_2",
    ratio_Mm: "M/m",
    metre: r"\,\mathrm{m}",
}


class _LessonLatexPrinter(LatexPrinter):  # type: ignore[misc]  # sympy ships no stubs
    """sympy's LaTeX printer with the lesson's symbol names, the expression's own term order,
    and numbers written by the scenes' rule (scenes/kit/numbers.py): every significant figure a
    Float carries (its precision is the number of figures shown), plain decimals for
    1e-3 <= |x| < 1e4, else ``1.23 \\times 10^{4}``, and zero as ``0``."""

    def __init__(self) -> None:
        super().__init__({"order": "none", "symbol_names": dict(SYMBOL_LATEX),
                          "full_prec": True, "min": -4, "max": 4})
        self._settings["mul_symbol_latex_numbers"] = r" \times "

    def _print_Mul(self, expr: Any) -> str:
        # The lesson writes (1/2) m v^2, not m v^2 / 2: a leading 1/n stays in front.
        first, *rest = expr.args
        if rest and first.is_Rational and first.p == 1 and first.q > 1:
            tail = rest[0] if len(rest) == 1 else sympy.Mul(*rest, evaluate=False)
            return f"{self._print(first)} {self.parenthesize(tail, PRECEDENCE['Mul'], strict=True)}"
        return str(super()._print_Mul(expr))

    def _print_Add(self, expr: Any, order: Any = None) -> str:
        # sympy's own, except that a negative number after an operator is bracketed:
        # "-1.25 - (-6.25)", never "-1.25 - -6.25".
        tex = ""
        for i, term in enumerate(self._as_ordered_terms(expr, order=order)):
            if i > 0:
                if term.could_extract_minus_sign():
                    tex += " - "
                    term = -term
                else:
                    tex += " + "
            term_tex = str(self._print(term))
            if self._needs_add_brackets(term) or (i > 0 and term_tex.startswith("-")):
                term_tex = rf"\left({term_tex}\right)"
            tex += term_tex
        return tex

    def _print_Float(self, expr: Any) -> str:
        if expr.is_zero:
            return "0"
        text: str = super()._print_Float(expr)
        # mpmath writes 123 to 3 figures as "123."; a slide shows "123".
        return text[:-1] if text.endswith(".") else text


RATIOS = frozenset({ratio_21, ratio_12, ratio_Mm})


def _ambiguous_ratio(expr: Any) -> Any:
    """A subexpression in which a ratio printed as "m_2/m_1" would be misread, or None.

    "u_2 m_2/m_1" reads as (u2 m2)/m1, which is right; "m_2/m_1 u_2" and "m_2/m_1^{2}" do
    not read as meant, so a ratio must be the last factor of a product and never a base.
    """
    for node in sympy.preorder_traversal(expr):
        if isinstance(node, sympy.Pow) and node.base in RATIOS and node.exp != -1:
            return node
        if isinstance(node, sympy.Mul):
            factors = [a for a in node.args
                       if not (isinstance(a, sympy.Pow) and a.exp == -1)]
            if any(a in RATIOS for a in factors[:-1]):
                return node
    return None


def to_latex(expr: Any) -> str:
    """The LaTeX of *expr* as every scene shows it (MathTex-compatible, amsmath only)."""
    bad = _ambiguous_ratio(expr)
    if bad is not None:
        raise ValueError(f"{bad} would print a mass ratio where it is misread; put the ratio "
                         "last in the product, or write the masses out")
    return str(_LessonLatexPrinter().doprint(expr))


# ---------------------------------------------------------------------------------------------
# Unevaluated constructors: they keep the textbook's order, e.g. m2 (v2 - u2), not m2 (-u2 + v2).
def add(*terms: Any) -> Any:
    return sympy.Add(*terms, evaluate=False)


def mul(*factors: Any) -> Any:
    return sympy.Mul(*factors, evaluate=False)


def neg(x: Any) -> Any:
    return sympy.Mul(sympy.S.NegativeOne, x, evaluate=False)


def sub(a: Any, b: Any) -> Any:
    return add(a, neg(b))


def frac(numerator: Any, denominator: Any) -> Any:
    return mul(numerator, sympy.Pow(denominator, -1, evaluate=False))


def power(base: Any, exponent: Any) -> Any:
    return sympy.Pow(base, exponent, evaluate=False)


def root(x: Any) -> Any:
    return sympy.Pow(x, sympy.S.Half, evaluate=False)


def eq(lhs: Any, rhs: Any) -> Any:
    return sympy.Eq(lhs, rhs, evaluate=False)


# ---------------------------------------------------------------------------------------------
class Rule(enum.Enum):
    """How a step is justified, and so how the checker treats it."""

    LAW = "law"  # a law of physics or a definition from the lesson (momentum, e = ...): accepted
    GIVEN = "given"  # a hypothesis of the case or problem (u2 = 0, m1 = m2): accepted
    DEFINITION = "definition"  # names a new quantity, K_1 = m1 u1^2 / 2: checked to be fresh
    DERIVED = "derived"  # follows from the steps in `uses`: checked by elimination
    NUMERIC = "numeric"  # numbers substituted into the step in `uses`: checked numerically


_ACCEPTED = (Rule.LAW, Rule.GIVEN, Rule.DEFINITION)
_RELATIONS = (sympy.Eq, sympy.Le, sympy.Lt, sympy.Ge, sympy.Gt)


@dataclass(frozen=True)
class Condition:
    """A condition a step needs beyond the symbols' signs, e.g. ``u1 != v1`` to divide by it."""

    expr: Any
    text: str

    def __post_init__(self) -> None:
        if not isinstance(self.expr, sympy.core.relational.Relational):
            raise TypeError(f"Condition.expr must be a sympy relation, got {self.expr!r}")
        if not self.text.strip():
            raise ValueError("Condition.text must say in words why the condition holds")

    @property
    def latex(self) -> str:
        return to_latex(self.expr)


@dataclass(frozen=True)
class Step:
    """One line of a derivation: an equation (or inequality), its LaTeX and why it holds.

    Parameters
    ----------
    latex : str
        ``to_latex(expr)``, followed for a numeric step by ``= value`` (an exact value) or
        ``\\approx value`` (a rounded one); checked on creation.
    expr : sympy relation
        What the step states (usually ``sympy.Eq``), built unevaluated for display.
    reason : str
        Plain English for the viewer ("divide (4) by (3)").
    label : str or None
        The lesson's equation number, e.g. ``"(7)"``.
    key : str
        How later steps refer to this one; defaults to ``label``. A step of another derivation
        is referred to as ``"<derivation name>:<key>"``.
    rule : Rule
        How the step is justified.
    uses : tuple of str
        Keys of the earlier steps a DERIVED or NUMERIC step follows from.
    eliminate : tuple of sympy.Symbol
        The unknowns the checker solves the used steps for and substitutes into this step.
    conditions : tuple of Condition
        What this step needs besides the derivation's assumptions (``u1 != v1``).
    value : sympy.Float, sympy.Integer or None
        A numeric step's right-hand side: exactly (``exact``), or rounded to the significant
        figures shown.
    inputs : tuple of (sympy.Symbol, sympy.Rational)
        A numeric step's exact input values (what the core is called with).
    exact : bool
        Whether a numeric step's value is its right-hand side exactly (written after ``=``).
    """

    latex: str
    expr: Any
    reason: str
    label: str | None = None
    key: str = ""
    rule: Rule = Rule.DERIVED
    uses: tuple[str, ...] = ()
    eliminate: tuple[Any, ...] = ()
    conditions: tuple[Condition, ...] = ()
    value: Any = None
    inputs: tuple[tuple[Any, Any], ...] = ()
    exact: bool = False

    def __post_init__(self) -> None:
        if not self.key:
            if self.label is None:
                raise ValueError("a Step needs a key or a label, got neither; pass key='...'")
            object.__setattr__(self, "key", self.label)
        where = f"step {self.key!r}"
        if ":" in self.key:
            raise ValueError(f"{where}: a key must not contain ':' (it separates derivations)")
        if not isinstance(self.expr, _RELATIONS):
            raise TypeError(
                f"{where}: expr must be a sympy Eq, Le, Lt, Ge or Gt, got {self.expr!r}"
            )
        if not self.reason.strip():
            raise ValueError(f"{where}: reason must say in plain English why the step holds")
        expected = step_latex(self.expr, self.value, exact=self.exact)
        if self.latex != expected:
            raise ValueError(
                f"{where}: latex must be printed from expr, got {self.latex!r}; "
                f"expected {expected!r} (build steps with Step.of)"
            )
        if self.rule in _ACCEPTED and (self.uses or self.eliminate):
            raise ValueError(f"{where}: a {self.rule.value} step uses no earlier step")
        if self.rule is Rule.DERIVED and self.value is not None:
            raise ValueError(f"{where}: only a numeric step carries a value")
        if self.rule is Rule.NUMERIC and (len(self.uses) != 1 or self.value is None):
            raise ValueError(f"{where}: a numeric step uses exactly one step and has a value")
        if self.exact and self.rule is not Rule.NUMERIC:
            raise ValueError(f"{where}: only a numeric step has an exact value")
        if self.rule is Rule.DEFINITION and not isinstance(self.expr.lhs, sympy.Symbol):
            raise ValueError(f"{where}: a definition has the new symbol alone on the left")

    @classmethod
    def of(cls, expr: Any, reason: str, *, value: Any = None, exact: bool = False,
           **fields: Any) -> Step:
        """The step stating *expr*, with its LaTeX printed from it."""
        return cls(step_latex(expr, value, exact=exact), expr, reason, value=value,
                   exact=exact, **fields)


def step_latex(expr: Any, value: Any = None, *, exact: bool = False) -> str:
    """A step's LaTeX: the printed expression, then for a numeric step ``= value`` (exact) or
    ``\\approx value`` (rounded)."""
    text = to_latex(expr)
    if value is None:
        return text
    return rf"{text} {'=' if exact else chr(92) + 'approx'} {to_latex(value)}"


@dataclass(frozen=True)
class Derivation:
    """An ordered list of steps from laws and hypotheses to a result, for a scene to show.

    ``symbols`` maps each symbol's name to the symbol (every symbol that occurs in a step);
    ``assumptions`` hold for every step (e.g. ``u1 != u2``: the bodies do collide), besides the
    signs declared on the symbols; ``notation`` lists abbreviations printed inline, such as the
    mass ratio m2/m1, which the checker replaces by what they stand for.
    """

    name: str
    title: str
    steps: tuple[Step, ...]
    symbols: dict[str, Any] = field(default_factory=dict)
    assumptions: tuple[Condition, ...] = ()
    notation: tuple[tuple[Any, Any], ...] = ()

    def __post_init__(self) -> None:
        if not self.steps:
            raise ValueError(f"derivation {self.name!r} has no steps")
        seen: set[str] = set()
        for step in self.steps:
            if step.key in seen:
                raise ValueError(f"derivation {self.name!r}: step key {step.key!r} is repeated")
            for used in step.uses:
                if ":" not in used and used not in seen:
                    raise ValueError(
                        f"derivation {self.name!r}: step {step.key!r} uses {used!r}, which is "
                        "not an earlier step (cite another derivation as 'name:key')"
                    )
            seen.add(step.key)
        found = {s.name: s for step in self.steps for s in step.expr.free_symbols}
        for s, _ in self.notation:
            found.setdefault(s.name, s)
        if not self.symbols:
            object.__setattr__(self, "symbols", dict(sorted(found.items())))
        elif set(self.symbols) != set(found):
            raise ValueError(
                f"derivation {self.name!r}: symbols must be those in its steps, "
                f"{sorted(found)}, got {sorted(self.symbols)}"
            )

    def __iter__(self) -> Iterator[Step]:
        return iter(self.steps)

    def __len__(self) -> int:
        return len(self.steps)

    def step(self, key: str) -> Step:
        """The step with this key (or label)."""
        for s in self.steps:
            if s.key == key or s.label == key:
                return s
        raise KeyError(f"derivation {self.name!r} has no step {key!r}; it has "
                       f"{[s.key for s in self.steps]}")

    def result(self, key: str) -> Any:
        """The right-hand side of step *key* in the inputs alone, evaluated: every quantity the
        derivation defines (v_cm, mu, ...) and every notation (m2/m1) written out."""
        target = self.step(key).expr
        if not isinstance(target, sympy.Eq):
            raise ValueError(f"step {key!r} of {self.name!r} is not an equation")
        definitions = dict(self.notation)
        definitions.update({s.expr.lhs: s.expr.rhs for s in self.steps
                            if s.rule is Rule.DEFINITION})
        value = target.rhs.doit()
        # Each pass writes out one more level of definitions; they cannot nest deeper than
        # there are definitions, so this many passes always end.
        for _ in range(len(definitions) + 1):
            expanded = value.subs(definitions).doit()
            if expanded == value:
                return sympy.simplify(value)
            value = expanded
        raise ValueError(f"the definitions of {self.name!r} refer to each other in a cycle")

    @property
    def latex(self) -> tuple[str, ...]:
        """Every step's LaTeX, in order (one MathTex each)."""
        return tuple(s.latex for s in self.steps)
