"""The one rule for writing numbers on screen, shared by every scene.

The rule
--------
1. Three significant figures, trailing zeros kept: ``2.00``, ``20.0``, ``0.0198``, ``1.98``.
   Rounding is round-half-even on the binary value (Python's ``format``).
2. A true minus sign, U+2212 (``−1.00``), never the hyphen ``-``.
3. Signed quantities (velocities, momenta, anything along the track's +x direction) always carry
   their sign: ``+2.00`` or ``−1.00``. Unsigned quantities (masses, energies, heights, g) carry
   none.
4. Zero is written ``0`` (no sign, no decimals). A value counts as zero when its size is at most
   ``ZERO_RELATIVE`` times a scale the caller gives (the size of the other values in the same
   collision), so that a float result such as ``2e-16`` m/s for a ball that stops is not shown as
   a number the physics does not mean. Without a scale only an exact 0 is zero.
5. Plain decimals for ``1e-3 <= |x| < 1e4``; outside that range ``1.23×10⁴`` (times sign U+00D7,
   superscript exponent).
6. SI units after a thin space U+2009: ``2.00 m/s``, ``20.0 kg·m/s``, ``0.200 J``, ``10.0 kg``.

Every scene formats every number through :func:`fmt` or :func:`quantity`, so tests can format the
core's values with the same functions and compare strings.
"""

from __future__ import annotations

import math
import re

__all__ = [
    "MINUS",
    "NUMBER_PATTERN",
    "SIG_FIGS",
    "THIN_SPACE",
    "UNITS",
    "ZERO_RELATIVE",
    "fmt",
    "numbers_in",
    "quantity",
]

SIG_FIGS = 3
MINUS = "\u2212"
THIN_SPACE = "\u2009"
TIMES = "\u00d7"
ZERO_RELATIVE = 1e-9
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


def fmt(x: float, *, signed: bool = False, scale: float | None = None, sig: int = SIG_FIGS) -> str:
    """Write ``x`` under the rule of this module.

    Parameters
    ----------
    x
        The value (any real number; NaN and infinities are refused).
    signed
        Write a ``+`` before positive values (vector components along the track).
    scale
        Size of the values ``x`` is compared with; ``|x| <= ZERO_RELATIVE * scale`` is shown as 0.
    sig
        Significant figures (the rule is 3; other values only for tests of the rule itself).

    Raises
    ------
    ValueError
        If ``x`` is not finite: a scene must never show ``nan`` or ``inf``.
    """
    x = float(x)
    if not math.isfinite(x):
        raise ValueError(f"cannot show a non-finite number on screen, got {x!r}")
    if sig < 1:
        raise ValueError(f"sig must be >= 1, got {sig}")
    threshold = ZERO_RELATIVE * abs(scale) if scale is not None else 0.0
    if x == 0.0 or abs(x) <= threshold:
        return "0"
    mantissa, exponent = f"{abs(x):.{sig - 1}e}".split("e")
    exp = int(exponent)
    rounded = float(f"{mantissa}e{exp}")
    if PLAIN_MIN <= rounded < PLAIN_MAX:
        decimals = sig - 1 - exp
        body = f"{rounded:.{decimals}f}" if decimals > 0 else f"{round(rounded):d}"
    else:
        body = f"{mantissa}{TIMES}10{str(exp).translate(_SUPERSCRIPT)}"
    if x < 0:
        return MINUS + body
    return ("+" + body) if signed else body


def quantity(
    x: float,
    unit: str,
    *,
    signed: bool = False,
    scale: float | None = None,
) -> str:
    """Write ``x`` followed by a thin space and its SI unit (``"+2.00 m/s"``).

    ``unit`` is either a key of :data:`UNITS` (``"velocity"``) or a unit symbol (``"m/s"``).
    """
    symbol = UNITS.get(unit, unit)
    return f"{fmt(x, signed=signed, scale=scale)}{THIN_SPACE}{symbol}"


def numbers_in(text: str) -> list[str]:
    """Every number in ``text`` as written by :func:`fmt`, in order (digits in subscripts such as
    ``u₁`` and superscripts such as ``m/s²`` are not decimal digits and are not matched)."""
    return NUMBER_PATTERN.findall(text)
