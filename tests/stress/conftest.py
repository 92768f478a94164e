"""Shared set-up of the numerical stress tests: hypothesis profile and worst-case records.

Every stress test asserts an error bound stated in the test module and also *records* the worst
error it observed through the ``worst_case`` fixture. At the end of the session the records are
printed in the terminal summary and written as JSON to the pytest cache
(``.pytest_cache/v/collision_core/stress_worst_case``), so measured worst-case errors can be
reported next to the bounds.

The number of hypothesis examples per stress test is ``COLLISION_STRESS_EXAMPLES`` (default
200, which keeps the suite fast), times the search factor (20) under ``make stress``
(tests/conftest.py).
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from typing import Any

import pytest
from hypothesis import HealthCheck, settings
from hypothesis_examples import examples

STRESS_PROFILE = "collision_core.stress"
DEFAULT_STRESS_EXAMPLES = 200
CACHE_KEY = "collision_core/stress_worst_case"

# A named profile, applied per test with @settings(settings.get_profile(STRESS_PROFILE)), so
# that loading the stress tests does not change hypothesis defaults for anyone else's tests.
settings.register_profile(
    STRESS_PROFILE,
    max_examples=examples(int(os.environ.get("COLLISION_STRESS_EXAMPLES",
                                             DEFAULT_STRESS_EXAMPLES))),
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow],
)


@dataclass
class Record:
    """The worst error seen for one quantity, with its bound and the inputs that produced it."""

    error: float
    bound: float
    unit: str
    inputs: str


class WorstCase:
    """Keeps the largest error observed per named quantity."""

    def __init__(self) -> None:
        self.records: dict[str, Record] = {}

    def record(self, name: str, error: float, *, bound: float, unit: str, inputs: Any) -> None:
        """Remember ``error`` (in ``unit``) for ``name`` if it is the largest so far."""
        error = float(error)
        current = self.records.get(name)
        if current is None or error > current.error:
            self.records[name] = Record(error, float(bound), unit, repr(inputs))


_STASH_KEY = pytest.StashKey[WorstCase]()


def pytest_configure(config: pytest.Config) -> None:
    config.stash[_STASH_KEY] = WorstCase()


@pytest.fixture(scope="session")
def worst_case(request: pytest.FixtureRequest) -> WorstCase:
    """Session-wide recorder of worst observed errors (session scope suits hypothesis)."""
    return request.config.stash[_STASH_KEY]


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
    recorder = config.stash.get(_STASH_KEY, None)
    records = recorder.records if recorder is not None else {}
    if not records:
        return
    terminalreporter.section("collision_core stress: worst observed errors")
    width = max(len(name) for name in records)
    for name, rec in sorted(records.items()):
        terminalreporter.write_line(
            f"{name:<{width}}  worst {rec.error:11.4g} {rec.unit:<14} bound {rec.bound:.4g}"
        )
    cache = getattr(config, "cache", None)  # absent with -p no:cacheprovider
    if cache is not None:
        cache.set(CACHE_KEY, {name: asdict(rec) for name, rec in sorted(records.items())})
        terminalreporter.write_line(f"(also in the pytest cache under {CACHE_KEY!r})")
    path = os.environ.get("COLLISION_STRESS_REPORT")
    if path:
        with open(path, "w", encoding="utf-8") as handle:
            json.dump({name: asdict(rec) for name, rec in records.items()}, handle, indent=2)
