"""Settings shared by the whole suite.

Hypothesis draws the *same* examples on every run unless a search is asked for, so that the
README's test command gives a newcomer exactly CI's result (``make test`` and ``.ci/run`` run
the same examples, and a local example database cannot change them: derandomized runs do not
read it).

``COLLISION_HYPOTHESIS=search`` (what ``make stress`` sets) instead searches afresh with random
seeds, ``COLLISION_SEARCH_FACTOR`` (default 20) times as many examples per test, and keeps what
it finds in ``.hypothesis/``; a counterexample it finds is then pinned with ``@example`` in the
test it broke.
"""

from __future__ import annotations

import os

from hypothesis import settings
from hypothesis_examples import examples

PROFILE_ENV = "COLLISION_HYPOTHESIS"
_profile = os.environ.get(PROFILE_ENV, "same-examples")
if _profile not in ("same-examples", "search"):
    raise RuntimeError(f"{PROFILE_ENV} must be 'same-examples' or 'search', got {_profile!r}")
# Registered before any folder's conftest, so profiles made later inherit the loaded one.
settings.register_profile("same-examples", derandomize=True, print_blob=True)
settings.register_profile("search", derandomize=False, print_blob=True,
                          max_examples=examples(settings.default.max_examples))
settings.load_profile(_profile)
