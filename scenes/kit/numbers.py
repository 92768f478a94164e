"""The one rule for writing numbers on screen, shared by every scene (and by the voice, which
says what the screen shows: :mod:`scenes.speech.spoken`).

The rule
--------
1. **A value the lesson gives** (a parameter of ``lessons.toml``) is written as given: its
   shortest decimal form, the figures the course chose and no more (``0.01``, ``5``, ``50``,
   ``0.1``, ``0.7``; :func:`given`).
2. **A derived value that is exact** is written exactly: the shortest decimal with at most
   ``SIG_FIGS`` significant figures that it equals (``−10``, ``5000``, ``0.5``, ``2.25``). A
   float counts as equal to that decimal when it lies within ``EXACT_RELATIVE`` of it: the
   rounding a float result of an exact formula carries (a value that close to a short decimal
   and not equal to it does not occur in these lessons' numbers).
3. **A derived value that had to be rounded** is written with ``SIG_FIGS`` significant figures,
   trailing zeros kept, for they are figures it claims (``0.294``, ``0.980``, ``2.21``). Rounding
   is round-half-even on the binary value (Python's ``format``).
4. **"=" or "≈"** follows from the value, never from the scene: :func:`relation` gives ``=`` for
   an exact value (rules 1, 2) and ``≈`` for a rounded one (rule 3); :func:`stated` writes
   ``V ≈ +0.294 m/s`` or ``v₁ = −10 m/s`` in one call.
5. A true minus sign, U+2212 (``−1``), never the hyphen ``-``. Signed quantities (velocities,
   momenta, anything along the rail's +x direction) always carry their sign: ``+2`` or ``−1``;
   unsigned ones (masses, energies, heights, g) carry none.
6. Zero is written ``0`` (no sign, no decimals), and is exact. A value counts as zero when its
   size is at most ``ZERO_RELATIVE`` times a scale the caller gives (the size of the other
   values in the same collision), so that a float result such as ``2e-16`` m/s for a ball that
   stops is not shown as a number the physics does not mean. Without a scale only 0 is zero.
7. Plain decimals for ``1e-3 <= |x| < 1e4``; outside that range ``1.23×10⁴`` (times sign
   U+00D7, superscript exponent).
8. SI units after a thin space U+2009: ``2 m/s``, ``0.3 kg·m/s``, ``2.25 J``, ``50 kg``.
9. A share of a whole is given in whole percent, ``=`` or ``≈`` as the value is: ``75 %``,
   ``≈ 56 %`` (:func:`percent`).

Every scene formats every number through these functions, so tests can format the core's
values with the same functions and compare strings.
"""

from __future__ import annotations

import math
import re
from decimal import Decimal

__all__ = [
    "APPROX",
    "EXACT_RELATIVE",
    "MINUS",
    "NUMBER_PATTERN",
    "SIG_FIGS",
    "THIN_SPACE",
    "UNITS",
    "ZERO_RELATIVE",
    "fmt",
    "given",
    "is_exact",
    "marked",
    "multiple",
    "numbers_in",
    "percent",
    "quantity",
    "relation",
    "stated",
    "times",
]

SIG_FIGS = 3
MINUS = "\u2212"
THIN_SPACE = "\u2009"
TIMES = "\u00d7"
APPROX = "\u2248"
ZERO_RELATIVE = 1e-9
#: How close a float must be to a short decimal to be that decimal (rule 2): far above the
#: rounding of a float formula (a few units of 2^-53, about 1e-16 each), far below the rounding
#: of a value to three figures (5e-4 at least).
EXACT_RELATIVE = 1e-12
# Plain decimals inside [PLAIN_MIN, PLAIN_MAX); scientific notation outside.
PLAIN_MIN = 1e-3
PLAIN_MAX = 1e4

#: SI units as written on screen (middle dot U+00B7 for a product of units).
UNITS = {
    "mass": "kg",
    "velocity": "m/s",
    "momentum": "kg\u00b7m/s",
    "energy": "J",
    "length": "m",
    "acceleration": "m/s\u00b2",
    "time": "s",
}

_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")

#: Matches one number as written by :func:`fmt` (used by tests to read numbers back from text).
#: A digit glued to a letter is a coefficient in a formula ("2u₁", "2g"), not a number shown.
NUMBER_PATTERN = re.compile(
    r"(?<![\w.])[+\u2212]?\d+(?:\.\d+)?(?:\u00d710[⁻]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+)?(?![A-Za-z\d])"
)


def _finite(x: float) -> float:
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"cannot show a non-finite number on screen, got {x!r}")
    return x


def _is_zero(x: float, scale: float | None) -> bool:
    threshold = ZERO_RELATIVE * abs(scale) if scale is not None else 0.0
    return x == 0.0 or abs(x) <= threshold


def _short(x: float, sig: int) -> Decimal | None:
    """The decimal with at most ``sig`` significant figures that ``x`` is (rule 2), or None."""
    rounded = Decimal(f"{abs(x):.{sig - 1}e}")
    binary = Decimal(abs(x))  # the float's exact value: compared in decimal, not in floats
    if abs(rounded - binary) <= Decimal(EXACT_RELATIVE) * binary:
        return rounded.normalize()
    return None


def _plain(d: Decimal) -> str:
    """A positive decimal in the plain or the ×10ⁿ form of rule 7, with its own figures."""
    if PLAIN_MIN <= float(d) < PLAIN_MAX:
        return format(d, "f")
    _, digits, exponent = d.as_tuple()
    assert isinstance(exponent, int)
    mantissa = "".join(map(str, digits))
    power = len(digits) - 1 + exponent
    body = mantissa[0] + ("." + mantissa[1:] if len(mantissa) > 1 else "")
    return f"{body}{TIMES}10{str(power).translate(_SUPERSCRIPT)}"


def _signed(x: float, body: str, signed: bool) -> str:
    if x < 0:
        return MINUS + body
    return ("+" + body) if signed else body


def is_exact(x: float, *, scale: float | None = None, sig: int = SIG_FIGS) -> bool:
    """Whether ``x`` is written exactly under the rule (zero, or a decimal of at most ``sig``
    significant figures), so that it takes ``=``, not ``≈``."""
    x = _finite(x)
    return _is_zero(x, scale) or _short(x, sig) is not None


def relation(x: float, *, scale: float | None = None, sig: int = SIG_FIGS) -> str:
    """``=`` before an exact value, ``≈`` before a rounded one (rule 4)."""
    return "=" if is_exact(x, scale=scale, sig=sig) else APPROX


def fmt(x: float, *, signed: bool = False, scale: float | None = None, sig: int = SIG_FIGS) -> str:
    """Write the derived value ``x`` under the rule of this module.

    Parameters
    ----------
    x
        The value (any real number; NaN and infinities are refused).
    signed
        Write a ``+`` before positive values (vector components along the rail).
    scale
        Size of the values ``x`` is compared with; ``|x| <= ZERO_RELATIVE * scale`` is shown as 0.
    sig
        Significant figures of a rounded value (the rule is 3; other values only for tests of
        the rule itself).

    Raises
    ------
    ValueError
        If ``x`` is not finite: a scene must never show ``nan`` or ``inf``.
    """
    x = _finite(x)
    if sig < 1:
        raise ValueError(f"sig must be >= 1, got {sig}")
    if _is_zero(x, scale):
        return "0"
    exact = _short(x, sig)
    if exact is not None:
        return _signed(x, _plain(exact), signed)
    mantissa, exponent = f"{abs(x):.{sig - 1}e}".split("e")
    exp = int(exponent)
    rounded = float(f"{mantissa}e{exp}")
    if PLAIN_MIN <= rounded < PLAIN_MAX:
        decimals = sig - 1 - exp
        body = f"{rounded:.{decimals}f}" if decimals > 0 else f"{round(rounded):d}"
    else:
        body = f"{mantissa}{TIMES}10{str(exp).translate(_SUPERSCRIPT)}"
    return _signed(x, body, signed)


def given(x: float, *, signed: bool = False) -> str:
    """Write a value the lesson gives (a ``lessons.toml`` parameter) as given: its shortest
    decimal form (rule 1): ``0.01``, ``5``, ``12.83``."""
    x = _finite(x)
    if x == 0.0:
        return "0"
    return _signed(x, _plain(Decimal(repr(abs(x))).normalize()), signed)


def quantity(
    x: float,
    unit: str,
    *,
    signed: bool = False,
    scale: float | None = None,
    as_given: bool = False,
) -> str:
    """Write ``x`` followed by a thin space and its SI unit (``"+2 m/s"``); ``as_given`` writes
    a lesson's parameter as given (:func:`given`), else ``x`` is a derived value (:func:`fmt`).

    ``unit`` is either a key of :data:`UNITS` (``"velocity"``) or a unit symbol (``"m/s"``).
    """
    symbol = UNITS.get(unit, unit)
    number = given(x, signed=signed) if as_given else fmt(x, signed=signed, scale=scale)
    return f"{number}{THIN_SPACE}{symbol}"


def stated(name: str, x: float, unit: str = "", *, signed: bool = False,
           scale: float | None = None) -> str:
    """``name``, then ``=`` or ``≈`` as the value decides, then the value and its unit:
    ``"V ≈ +0.294 m/s"``, ``"F = 5000 N"``; zero without a unit, ``"v₂ = 0"``."""
    number = fmt(x, signed=signed, scale=scale)
    value = quantity(x, unit, signed=signed, scale=scale) if unit and number != "0" else number
    return f"{name} {relation(x, scale=scale)} {value}"


def marked(x: float, unit: str = "", *, signed: bool = False,
           scale: float | None = None) -> str:
    """A value standing alone (a readout, a bar's total): ``≈`` before it if it was rounded,
    nothing before an exact one: ``"≈ 0.0441 J"``, ``"2.25 J"``."""
    value = quantity(x, unit, signed=signed, scale=scale) if unit else \
        fmt(x, signed=signed, scale=scale)
    return value if is_exact(x, scale=scale) else f"{APPROX} {value}"


def multiple(name: str, k: float, symbol: str, *, scale: float | None = None) -> str:
    """``name`` as a multiple ``k`` of ``symbol``, ``=`` or ``≈`` as ``k`` is: ``"v₁ ≈ −0.980
    u₁"``, ``"v₁ = −u₁"`` (a coefficient of exactly 1 is not written), ``"v₂ = 2u₁"``."""
    text = fmt(k, scale=scale)
    if text in ("1", MINUS + "1"):
        body = text[:-1] + symbol
    elif text == "0":
        body = "0"
    else:
        body = f"{fmt(k, signed=True, scale=scale)} {symbol}"
    return f"{name} {relation(k, scale=scale)} {body}"


def percent(share: float) -> str:
    """A share (0.5625) in whole percent, as a teacher gives one: ``"75 %"`` when that is
    exact, ``"≈ 56 %"`` when it had to be rounded (round-half-even)."""
    hundredths = _finite(share) * 100
    whole = round(hundredths)
    exact = abs(hundredths - whole) <= EXACT_RELATIVE * max(abs(hundredths), 1.0)
    return f"{'' if exact else APPROX + ' '}{whole}{THIN_SPACE}%"


def times(k: float, what: str) -> str:
    """``k`` times ``what``, as a teacher says it: "equal to his weight" (exactly 1), "twice
    his weight" (exactly 2), "10 times his weight", "about 3.33 times his weight"."""
    text = fmt(k)
    if text == "1":
        return f"equal to {what}"
    if text == "2":
        return f"twice {what}"
    return f"{'' if is_exact(k) else 'about '}{text} times {what}"


def numbers_in(text: str) -> list[str]:
    """Every number in ``text`` as written by :func:`fmt`, in order (digits in subscripts such as
    ``u₁`` and superscripts such as ``m/s²`` are not decimal digits and are not matched)."""
    return NUMBER_PATTERN.findall(text)
