"""Settings shared by the whole suite."""

from __future__ import annotations

import os

from hypothesis import settings

# CI must not fail on an example nobody has seen before: there hypothesis draws the same
# examples every run. Elsewhere it searches afresh each run, and what it finds is pinned with
# @example. Registered before any folder's conftest, so profiles made later inherit it.
settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")
