"""How many examples a hypothesis test draws: its own number, times the search factor.

A test that sets its own ``max_examples`` writes ``max_examples=examples(100)``, so that
``make stress`` (``COLLISION_HYPOTHESIS=search``) searches ``COLLISION_SEARCH_FACTOR`` (20) times
as widely while the suite itself keeps its number. See tests/conftest.py.
"""

from __future__ import annotations

import os

__all__ = ["SEARCHING", "examples", "search_factor"]

SEARCHING = os.environ.get("COLLISION_HYPOTHESIS", "same-examples") == "search"


def search_factor() -> int:
    """20 (or ``$COLLISION_SEARCH_FACTOR``) in a search, 1 in the suite."""
    if not SEARCHING:
        return 1
    factor = int(os.environ.get("COLLISION_SEARCH_FACTOR", "20"))
    if factor < 1:
        raise ValueError(f"COLLISION_SEARCH_FACTOR must be >= 1, got {factor}")
    return factor


def examples(n: int) -> int:
    """``n`` examples in the suite, ``n`` times the search factor in a search."""
    return n * search_factor()
