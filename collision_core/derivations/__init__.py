"""Symbolic derivations (sympy) of every equation the lessons show, as data for the scenes.

Imported only on demand (``import collision_core`` never imports sympy)::

    from collision_core.derivations import derivation
    for step in derivation("rebound_height"):
        MathTex(step.latex)            # one equation per step; step.reason says why it holds
    MathTex(rebound_height_substitution(h, h_rebound).latex)   # the numbers, from parameters

Each :class:`Derivation` is an ordered tuple of :class:`Step` s. A step's LaTeX is printed from
its sympy expression (never typed), and :func:`check` proves that every step follows from the
steps it cites (see ``_check``); the tests run it on every derivation and show that the
lesson's misprinted step before (7) fails it.

Derivations (``DERIVATIONS``): ``elastic_velocities`` (equations (1)-(8), with the corrected
step before (7)), ``special_cases`` (equal masses; cases 2 and 3 as limits), ``rebound_height``
(e = sqrt(h'/h), h' = e^2 h), ``energy_transfer`` (4 m1 m2/(m1 + m2)^2, at most 1),
``dart_and_block`` (loss M/(m + M)), ``restitution_general`` (any e, the loss
(1/2) mu (1 - e^2)(u1 - u2)^2, the wall as a limit), ``landing`` (a jump: impulse, the net
force and the floor's push) and ``ball_stack`` (a light ball on a heavy one, dropped together:
its rise, ((3M - m)/(M + m))^2 h for e = 1, tending to 9 h).
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable, Mapping

from . import _model as symbols
from ._check import DerivationError, check_derivation, check_step
from ._model import SYMBOL_LATEX, Condition, Derivation, Rule, Step, to_latex
from ._numeric import decimal_float, substitute
from .elastic import elastic_velocities, energy_transfer, special_cases
from .impulse import landing
from .inelastic import dart_and_block, restitution_general
from .rebound import (
    DEFAULT_DIGITS,
    DEFAULT_HEIGHT_DIGITS,
    rebound_height,
    rebound_height_substitution,
)
from .stack import ball_stack

__all__ = [
    "DEFAULT_DIGITS",
    "DEFAULT_HEIGHT_DIGITS",
    "DERIVATIONS",
    "SYMBOL_LATEX",
    "Condition",
    "Derivation",
    "DerivationError",
    "Rule",
    "Step",
    "check",
    "check_with",
    "decimal_float",
    "derivation",
    "rebound_height_substitution",
    "substitute",
    "symbols",
    "to_latex",
]

DERIVATIONS: Mapping[str, Callable[[], Derivation]] = {
    "elastic_velocities": elastic_velocities,
    "special_cases": special_cases,
    "rebound_height": rebound_height,
    "energy_transfer": energy_transfer,
    "dart_and_block": dart_and_block,
    "restitution_general": restitution_general,
    "landing": landing,
    "ball_stack": ball_stack,
}


@functools.cache
def derivation(name: str) -> Derivation:
    """The derivation called *name* (built once, then cached; derivations are immutable)."""
    try:
        build = DERIVATIONS[name]
    except KeyError:
        raise KeyError(f"no derivation {name!r}; the derivations are {sorted(DERIVATIONS)}") \
            from None
    return build()


def check(d: Derivation | str) -> None:
    """Raise :class:`DerivationError` unless every step of *d* follows from what it cites."""
    check_derivation(derivation(d) if isinstance(d, str) else d, derivation)


def check_with(d: Derivation | str, *extra: Step) -> None:
    """Check steps made outside *d* (a numeric substitution, a step under test) as if they
    were appended to it; the steps of *d* itself are not re-checked."""
    base = derivation(d) if isinstance(d, str) else d
    extended = dataclasses.replace(base, steps=base.steps + extra, symbols={})
    for step in extra:
        check_step(extended, step.key, derivation)
