"""The one rule for saying a caption: the text spoken beside the text shown.

Captions are written for the eye (``v₁ = −0.980 u₁``, ``√(h′/h)``, ``2.00 m/s``); a voice reading
them as they are says "em slash es" and drops subscripts. :func:`spoken_form` turns a caption
into words, from the same values the screen shows (the numbers as :mod:`scenes.kit.numbers`
wrote them, less any zeros their decimals end in; Piper reads ``1.96`` as "one point nine
six"). Manim-free, used by
:mod:`scenes.kit.timeline` for every caption of every lesson.

The rule
--------
1. **Quantities.** A number followed by a space (thin or not) and an SI unit symbol is read with
   the unit in words: ``2 m/s`` "2 metres per second", ``0.3 kg·m/s`` "0.3 kilogram metres
   per second", ``9.8 m/s²`` "9.8 metres per second squared", ``2.25 J`` "2.25 joules"
   (:data:`UNIT_WORDS`; singular only for exactly ``1``: "1 kilogram"). After "a" or "an" and
   before a noun, a quantity describes the noun and is one hyphenated word with the unit
   singular: ``a 0.02 kg dart`` "a 0.02-kilogram dart". A unit letter followed by a subscript
   or prime is a symbol, not a unit (``2 m₁`` is "2 m one").
2. **Numbers.** A number is said as the screen shows it, but never with zeros at the end of its
   decimals (``0.980`` "0.98", ``20.0`` "20"): they are figures of the written value, not
   words. An equation's number, ``(4)``, is said only after "equation" or "equations" ("equation
   4", "equations 3 and 4"); standing alone it is an error (heard as a count, it misleads).
3. **Signs.** A sign glued to what follows is said: ``+2`` "plus 2", ``−1.96`` "minus 1.96",
   ``−u₁`` "minus u one". Between spaces ``+`` and ``−`` are "plus" and "minus".
   ``1.23×10⁴`` is "1.23 times ten to the power 4".
4. **Symbols.** A letter with subscripts, primes or a power is a symbol: ``u₁`` "u one", ``m₂``
   "m two", ``h′`` "h prime", ``e²`` "e squared", ``e⁴`` "e to the power 4". A single letter
   standing alone is a symbol too (``e``, ``g``, ``K``), read by its name, except ``a``, ``A``
   and ``I``, which are English words. Letters glued to a digit or to another symbol are
   separate symbols: ``2gh`` "2 g h", ``e²h`` "e squared h". Where a caption has a capital
   and its small letter both as symbols (``M`` and ``m``), the capital is "capital M": a
   listener hears no case. Ordinals (``2nd``) are words. Greek letters are named (``μ`` "mu",
   ``Δ`` "delta").
5. **Operators.** ``=`` "equals", ``≈`` "is about" after a symbol or number ("about" otherwise),
   ``≠`` "does not equal", ``<`` "is less than", ``>`` "is greater than", ``≤`` "is at most",
   ``≥`` "is at least", ``±`` "plus or minus", ``×`` and ``·`` "times", ``/`` "over" (with a
   pause before it after a bracket: ``(v₂ − v₁)/(u₁ − u₂)`` "v two minus v one, over u one
   minus u two"), ``%`` "percent", ``°`` "degrees", ``∞`` "infinity".
6. **Roots.** ``√x`` and ``√(…)`` are "the square root of …" (``∛`` "the cube root of").
7. **Arrows and limits.** ``→`` is "tends to"; an arrow to infinity whose left side begins a
   clause (the start, after punctuation, or after the word "limit") is a condition: ``m₂/m₁ →
   ∞`` "as m two over m one tends to infinity".
8. **Punctuation** stays (``. , ; : ? !``, apostrophes and hyphens in words); brackets holding
   only words (prose) become commas, other brackets group a formula and are not said; dashes
   become commas, quotation marks are dropped.

Anything else (``^``, ``_``, ``*``, ``\\``, braces, a symbol this rule does not know) cannot be
said: :class:`Unsayable` names the character and where it is, and the caption's scene fails
before any frame is drawn. A scene may give a caption's spoken text by hand instead
(``say(text, spoken=...)``); the hand-written text goes through the same rule, so it must be
plain words too.

The spoken text uses only :data:`SPOKEN_CHARACTERS`, so Piper's phonemizer never meets a symbol
it would name ("slash", "arrow", "caret").
"""

from __future__ import annotations

import re
import string

__all__ = [
    "SPOKEN_CHARACTERS",
    "UNIT_WORDS",
    "Unsayable",
    "sentences",
    "spoken_form",
]

#: Unit symbol -> (singular, plural) words. Longest symbols are matched first.
UNIT_WORDS: dict[str, tuple[str, str]] = {
    "kg\u00b7m/s": ("kilogram metre per second", "kilogram metres per second"),
    "N\u00b7s": ("newton second", "newton seconds"),
    "m/s\u00b2": ("metre per second squared", "metres per second squared"),
    "m/s": ("metre per second", "metres per second"),
    "km/h": ("kilometre per hour", "kilometres per hour"),
    "kg": ("kilogram", "kilograms"),
    "cm": ("centimetre", "centimetres"),
    "mm": ("millimetre", "millimetres"),
    "km": ("kilometre", "kilometres"),
    "ms": ("millisecond", "milliseconds"),
    "J": ("joule", "joules"),
    "N": ("newton", "newtons"),
    "W": ("watt", "watts"),
    "m": ("metre", "metres"),
    "s": ("second", "seconds"),
    "g": ("gram", "grams"),
    "h": ("hour", "hours"),
    "%": ("percent", "percent"),
}
#: Units that are read only after a thin space (U+2009, as :func:`scenes.kit.numbers.quantity`
#: writes them): after an ordinary space these letters are more often symbols ("2 g", "2 h").
_THIN_ONLY_UNITS = frozenset({"g", "h"})

#: Every character the spoken form may contain.
SPOKEN_CHARACTERS = frozenset(string.ascii_letters + string.digits + " .,;:?!'-")

_SUBSCRIPT_DIGITS = dict(zip("₀₁₂₃₄₅₆₇₈₉", "0123456789", strict=True))
_SUBSCRIPT_LETTERS = dict(zip("ₐₑₒₓₕₖₗₘₙₚₛₜ", "aeoxhklmnpst", strict=True))
_SUPERSCRIPTS = dict(zip("⁰¹²³⁴⁵⁶⁷⁸⁹⁻ⁿ", "0123456789-n", strict=True))
_DIGIT_WORDS = ("zero", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")
_PRIMES = {"′": "prime", "″": "double prime", "‴": "triple prime"}
_GREEK = {
    "α": "alpha", "β": "beta", "γ": "gamma", "δ": "delta", "ε": "epsilon", "ζ": "zeta",
    "η": "eta", "θ": "theta", "κ": "kappa", "λ": "lambda", "μ": "mu", "ν": "nu", "ξ": "xi",
    "π": "pi", "ρ": "rho", "σ": "sigma", "τ": "tau", "φ": "phi", "χ": "chi", "ψ": "psi",
    "ω": "omega", "Δ": "delta", "Σ": "sigma", "Ω": "omega", "Φ": "phi", "Θ": "theta",
    "Λ": "lambda", "Π": "pi", "Γ": "gamma",
}
#: Single letters that are English words, never symbols.
_WORD_LETTERS = frozenset("aAI")
#: Words after which a quantity describes the noun that follows ("a 20 kg dart").
_ARTICLES = frozenset({"a", "an"})
#: Words an equation number may follow: "equation (4)", "equations (3) and (4)".
_EQUATION_WORDS = frozenset({"equation", "equations", "and", "or", "to"})
_MINUS_SIGNS = "\u2212-"
_SPACES = " \u2009\u00a0\u202f\t\n"
_OPERATORS = {
    "=": "equals", "≠": "does not equal", "<": "is less than", ">": "is greater than",
    "≤": "is at most", "≥": "is at least", "±": "plus or minus", "∝": "is proportional to",
    "×": "times", "·": "times", "∞": "infinity", "°": "degrees", "&": "and", "~": "about",
    "½": "one half", "¼": "one quarter", "¾": "three quarters",
}
_ROOTS = {"√": "the square root of", "∛": "the cube root of"}
_PUNCTUATION = ".,;:?!"
_DROPPED = "\"“”‘«»"
_DASHES = "–—"

_NUMBER = re.compile(
    r"(?P<digits>\d+(?:\.\d+)?)(?:×10(?P<exp>[⁻]?[⁰¹²³⁴⁵⁶⁷⁸⁹]+))?")
_UNIT = re.compile(
    r"(?P<space>[ \u2009\u00a0\u202f])(?P<unit>"
    + "|".join(re.escape(u) for u in sorted(UNIT_WORDS, key=len, reverse=True))
    + r")(?![A-Za-z0-9₀-₉ₐₑₒₓₕₖₗₘₙₚₛₜ′″‴⁰¹²³⁴⁵⁶⁷⁸⁹⁻ⁿ(])")
_ORDINAL = re.compile(r"\d+(?:st|nd|rd|th)\b")
_WORD = re.compile(r"[A-Za-z]+(?:['’][A-Za-z]+)*(?:-[A-Za-z]+)*")
_SENTENCE_END = re.compile(r"(?<=[.?!])\s+(?=\S)")


class Unsayable(ValueError):
    """A caption holds a character the rule cannot say (``text[index]``)."""

    def __init__(self, text: str, index: int, reason: str = "") -> None:
        self.text, self.index, self.reason = text, index, reason
        super().__init__(text, index, reason)

    def __str__(self) -> str:
        char = self.text[self.index]
        name = f"U+{ord(char):04X}"
        why = f" ({self.reason})" if self.reason else ""
        return (f"cannot say {char!r} ({name}) at character {self.index + 1} of "
                f"{self.text!r}{why}: write it in words, or give the caption's spoken text "
                "by hand (say(..., spoken=...))")


def _without_trailing_zeros(digits: str) -> str:
    """A number as a voice says it: no zeros at the end of its decimals ("0.980" "0.98",
    "20.0" "20"): a trailing zero is a figure of the written value, not a word."""
    if "." not in digits:
        return digits
    return digits.rstrip("0").rstrip(".")


def _digit_words(digits: str) -> str:
    return " ".join(_DIGIT_WORDS[int(d)] for d in digits)


def _power(exponent: str) -> str:
    """Words for a superscript exponent, as plain text ("-1", "2", "n")."""
    if exponent == "2":
        return "squared"
    if exponent == "3":
        return "cubed"
    if exponent.startswith("-"):
        return f"to the power minus {exponent[1:]}"
    return f"to the power {exponent}"


class _Speaker:
    """One pass over a caption; ``out`` collects words and punctuation marks."""

    def __init__(self, text: str, *, capitals: frozenset[str] = frozenset()) -> None:
        self.text = text
        #: Letters said with "capital" (a caption that also has their small letter).
        self.capitals = capitals
        #: Every letter read as a symbol, to tell M from m on a second pass.
        self.symbols: set[str] = set()
        self.i = 0
        self.out: list[str] = []
        #: Index in ``out`` where the mathematical expression being read began (None: prose).
        self.expr_start: int | None = None
        #: Whether the previous item was a symbol, number or closing bracket (no space since).
        self.glued = False
        #: Open brackets: True for a root's group, False for an ordinary one.
        self.groups: list[bool] = []

    # -- helpers ---------------------------------------------------------------------------

    def peek(self, offset: int = 0) -> str:
        j = self.i + offset
        return self.text[j] if 0 <= j < len(self.text) else ""

    def emit(self, *words: str, math: bool = True) -> None:
        if math and self.expr_start is None:
            self.expr_start = len(self.out)
        if not math:
            self.expr_start = None
        self.out.extend(words)

    def fail(self, reason: str = "") -> Unsayable:
        return Unsayable(self.text, self.i, reason)

    # -- pieces ----------------------------------------------------------------------------

    def number(self, sign: str) -> bool:
        match = _NUMBER.match(self.text, self.i)
        if match is None:
            return False
        words = []
        if sign:
            words.append("plus" if sign == "+" else "minus")
        digits = _without_trailing_zeros(match["digits"])
        words.append(digits)
        if match["exp"]:
            exponent = "".join(_SUPERSCRIPTS[c] for c in match["exp"])
            words += ["times", "ten", _power(exponent)]
        self.i = match.end()
        unit = _UNIT.match(self.text, self.i)
        if unit and not (unit["unit"] in _THIN_ONLY_UNITS and unit["space"] != "\u2009"):
            singular, plural = UNIT_WORDS[unit["unit"]]
            self.i = unit.end()
            if self.out and self.out[-1].lower() in _ARTICLES and not sign \
                    and _WORD.match(self.text, self.i + 1) and self.peek() == " ":
                # "a 0.02 kg dart": the quantity describes the noun, "a 0.02-kilogram dart".
                words[-1] = f"{words[-1]}-{singular.replace(' ', '-')}"
            else:
                words.append(singular if digits == "1" else plural)
            self.emit(*words)
            self.glued = False
            return True
        if self.peek() == "%":
            words.append("percent")
            self.i += 1
        self.emit(*words)
        self.glued = True
        return True

    def symbol(self, letter: str) -> None:
        """A letter (already consumed) and the subscripts, primes and power that follow."""
        self.symbols.add(letter)
        words = [f"capital {letter}" if letter in self.capitals else letter]
        while True:
            c = self.peek()
            if c in _SUBSCRIPT_DIGITS:
                words.append(_DIGIT_WORDS[int(_SUBSCRIPT_DIGITS[c])])
            elif c in _SUBSCRIPT_LETTERS:
                words.append(_SUBSCRIPT_LETTERS[c])
            elif c in _PRIMES:
                words.append(_PRIMES[c])
            elif c == "'" and not self.peek(1).isalpha():
                words.append(_PRIMES["′"])  # an ASCII apostrophe after a symbol is its prime
            else:
                break
            self.i += 1
        self.superscript(words)
        self.emit(*words)
        self.glued = True

    def superscript(self, words: list[str]) -> None:
        start = self.i
        while self.peek() in _SUPERSCRIPTS and self.peek():
            self.i += 1
        if self.i > start:
            exponent = "".join(_SUPERSCRIPTS[c] for c in self.text[start:self.i])
            words.append(_power(exponent))

    def word(self) -> bool:
        ordinal = _ORDINAL.match(self.text, self.i)
        if ordinal:
            self.emit(ordinal.group(), math=False)
            self.i = ordinal.end()
            self.glued = False
            return True
        match = _WORD.match(self.text, self.i)
        if match is None:
            return False
        run = match.group().replace("’", "'")
        end = match.end()
        after = self.text[end] if end < len(self.text) else ""
        mathy_after = bool(after) and (after in _SUBSCRIPT_DIGITS or after in _SUBSCRIPT_LETTERS
                       or after in _PRIMES or after in _SUPERSCRIPTS or after in "/(·")
        plain_run = run.isalpha()
        if plain_run and (self.glued or mathy_after or (len(run) == 1
                                                         and run not in _WORD_LETTERS)):
            # Letters glued to a number or a symbol, or carrying a subscript: symbols, one a
            # letter (the last one takes the subscripts and primes).
            for letter in run[:-1]:
                self.emit(letter)
            self.i = match.start() + len(run)
            self.symbol(run[-1])
            return True
        self.emit(run, math=False)
        self.i = end
        self.glued = False
        return True

    def arrow(self) -> None:
        self.i += 1
        rest = self.text[self.i:].lstrip(_SPACES)
        if rest.startswith("∞") and self.expr_start is not None:
            before = self.out[self.expr_start - 1] if self.expr_start > 0 else ""
            if before == "" or before in _PUNCTUATION or before.lower() == "limit":
                self.out.insert(self.expr_start, "as")
        self.out.append("tends to")
        self.glued = False

    def operator(self, c: str) -> None:
        if c == "≈":
            self.out.append("is about" if self.expr_start is not None else "about")
        else:
            self.out.append(_OPERATORS[c])
        self.i += 1
        self.glued = False

    def bracket(self, c: str) -> None:
        self.i += 1
        if c == "(":
            close = self.text.find(")", self.i)
            inside = self.text[self.i:close if close >= 0 else len(self.text)]
            if inside.isdigit() and close >= 0:
                # An equation's number: said as a number after "equation" ("equation 4",
                # "equations 3 and 4"); standing alone it would be heard as a count.
                if not (self.out and self.out[-1].lower() in _EQUATION_WORDS):
                    raise Unsayable(self.text, self.i - 1, "an equation number stands alone: "
                                    f"write \"equation ({inside})\"")
                self.emit(inside, math=False)
                self.i = close + 1
                self.glued = False
                return
            # A bracket of prose holds only words; anything else is a group of a formula.
            prose = all(ch.isascii() and (ch.isalnum() or ch in " ,.;:'-") for ch in inside)
            if self.i >= 2 and self.text[self.i - 2] == ")":
                # "(a − b)(a + b)": a product of two groups, "a minus b, times a plus b".
                self.out.extend([",", "times"])
            in_math = self.glued or bool(self.out and self.out[-1] in _ROOTS.values()) \
                or not prose
            self.groups.append(in_math)
            if not in_math:
                self.out.append(",")
            self.glued = False
            return
        if not self.groups:
            raise Unsayable(self.text, self.i - 1, "a closing bracket without an opening one")
        in_math = self.groups.pop()
        if in_math:
            if self.peek() == "/":
                self.out.append(",")
            self.glued = True
            self.superscript_after_group()
        else:
            self.out.append(",")
            self.glued = False

    def superscript_after_group(self) -> None:
        words: list[str] = []
        self.superscript(words)
        self.out.extend(words)

    # -- the pass --------------------------------------------------------------------------

    def run(self) -> str:
        text = self.text
        while self.i < len(text):
            c = text[self.i]
            if c in _SPACES:
                self.i += 1
                self.glued = False
                continue
            if c in "+" + _MINUS_SIGNS:
                self.sign(c)
                continue
            if c.isdigit() and c.isascii():
                if not self.word():  # an ordinal ("2nd") is a word
                    self.number("")
                continue
            if c.isascii() and c.isalpha():
                self.word()
                continue
            if c in _GREEK:
                self.i += 1
                self.symbol(_GREEK[c])
                continue
            if c in _ROOTS:
                self.i += 1
                self.emit(_ROOTS[c])
                self.glued = False
                continue
            if c == "→":
                self.arrow()
                continue
            if c == "≈" or c in _OPERATORS:
                self.operator(c)
                continue
            if c == "/":
                self.i += 1
                self.out.append("over")
                self.glued = False
                continue
            if c in "()":
                self.bracket(c)
                continue
            if c in _PUNCTUATION:
                self.out.append(c)
                self.i += 1
                self.expr_start = None
                self.glued = False
                continue
            if c == "…":
                self.out.append("...")
                self.i += 1
                continue
            if c in _DASHES:
                self.out.append(",")
                self.i += 1
                self.expr_start = None
                continue
            if c in "'’" and self.peek(1) == "s" and not self.peek(2).isalpha() and self.out \
                    and self.out[-1][-1:].isalnum():
                # "ball 1's energy": the possessive stays on its word.
                self.out[-1] += "'s"
                self.i += 2
                continue
            if c in _DROPPED or c in "'’":
                self.i += 1
                continue
            raise self.fail()
        return _tidy(self.out)

    def sign(self, c: str) -> None:
        prev = self.text[self.i - 1] if self.i > 0 else " "
        nxt = self.peek(1)
        unary = (prev in _SPACES or prev in "(=") and nxt and nxt not in _SPACES
        if unary:
            self.i += 1
            if nxt.isdigit() and self.number(c):
                return
            self.emit("plus" if c == "+" else "minus")
            self.glued = False
            return
        self.out.append("plus" if c == "+" else "minus")
        self.i += 1
        self.glued = False


def _tidy(parts: list[str]) -> str:
    text = ""
    for part in parts:
        if part in _PUNCTUATION or part == "...":
            text = text.rstrip() + part
        else:
            text += (" " if text else "") + part
    # Brackets turned into commas next to other punctuation: keep the stronger mark.
    text = re.sub(r",(\s*,)+", ",", text)
    text = re.sub(r",\s*([.;:?!])", r"\1", text)
    text = re.sub(r"([.;:?!])\s*,", r"\1", text)
    text = re.sub(r"\s+", " ", text).strip()
    text = re.sub(r"([,;:])(?=\S)", r"\1 ", text)
    return text.strip(",; ")


def spoken_form(text: str) -> str:
    """The words a voice says for caption ``text`` (see the module docstring).

    Raises
    ------
    Unsayable
        If ``text`` holds a character the rule cannot say.
    """
    speaker = _Speaker(text)
    spoken = speaker.run()
    # M and m together (a block M and a dart m): a listener hears no case, so M is "capital M".
    both = frozenset(c for c in speaker.symbols if c.isupper() and c.lower() in speaker.symbols)
    if both:
        spoken = _Speaker(text, capitals=both).run()
    bad = next((i for i, ch in enumerate(spoken) if ch not in SPOKEN_CHARACTERS), None)
    if bad is not None:  # the rule itself let a symbol through: never hand it to the voice
        raise Unsayable(spoken, bad, "left in the spoken text by the rule")
    return spoken


def sentences(text: str) -> list[str]:
    """``text`` split after each ``.``, ``?`` or ``!`` followed by a space."""
    return [part for part in _SENTENCE_END.split(text.strip()) if part]
