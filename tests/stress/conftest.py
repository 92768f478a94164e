"""Shared set-up of the numerical stress tests: their hypothesis profile and the recorder of the
worst errors they observe (``worst_case``; reported at the end of the run: tests/worst_cases.py).

The number of hypothesis examples per stress test is ``COLLISION_STRESS_EXAMPLES`` (default
200, which keeps the suite fast), times the search factor (20) under ``make stress``
(tests/conftest.py).
"""

from __future__ import annotations

import os

import pytest
from hypothesis import HealthCheck, settings
from hypothesis_examples import examples
from worst_cases import WorstCase, recorder

STRESS_PROFILE = "collision_core.stress"
DEFAULT_STRESS_EXAMPLES = 200

# A named profile, applied per test with @settings(settings.get_profile(STRESS_PROFILE)), so
# that loading the stress tests does not change hypothesis defaults for anyone else's tests.
settings.register_profile(
    STRESS_PROFILE,
    max_examples=examples(int(os.environ.get("COLLISION_STRESS_EXAMPLES",
                                             DEFAULT_STRESS_EXAMPLES))),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)


@pytest.fixture(scope="session")
def worst_case(request: pytest.FixtureRequest) -> WorstCase:
    """Session-wide recorder of worst observed errors (session scope suits hypothesis)."""
    return recorder(request.config)
