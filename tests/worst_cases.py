"""The worst errors the stress tests observed (tests/stress), kept for the whole run.

Every stress test asserts an error bound stated in its module and also *records* the worst error
it observed (the ``worst_case`` fixture). At the end of the run the records are printed in the
terminal summary and written as JSON to the pytest cache
(``.pytest_cache/v/collision_core/stress_worst_case``) and to ``$COLLISION_STRESS_REPORT`` if
set, so measured worst-case errors can be reported next to the bounds.

With pytest-xdist each worker records its own tests; it sends them to the controlling process
at its end (``workeroutput``), which merges them (:func:`merge_worker`) and prints the summary.
The hooks that call these functions are in tests/conftest.py, the conftest every process loads.
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict, dataclass
from typing import Any

import pytest

__all__ = ["CACHE_KEY", "Record", "WorstCase", "merge_worker", "recorder", "send_to_controller",
           "summarise"]

CACHE_KEY = "collision_core/stress_worst_case"
#: Where a worker puts its records for the controlling process.
OUTPUT_KEY = "stress_worst_case"


@dataclass(frozen=True)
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
        self.keep(name, Record(float(error), float(bound), unit, repr(inputs)))

    def keep(self, name: str, record: Record) -> None:
        current = self.records.get(name)
        if current is None or record.error > current.error:
            self.records[name] = record


_STASH_KEY = pytest.StashKey[WorstCase]()


def recorder(config: pytest.Config) -> WorstCase:
    """This process's records (made on first use)."""
    if _STASH_KEY not in config.stash:
        config.stash[_STASH_KEY] = WorstCase()
    return config.stash[_STASH_KEY]


def send_to_controller(config: pytest.Config) -> None:
    """In an xdist worker, at its end: its records for the controlling process."""
    output = getattr(config, "workeroutput", None)
    if output is not None and _STASH_KEY in config.stash:
        records = config.stash[_STASH_KEY].records
        output[OUTPUT_KEY] = {name: asdict(r) for name, r in records.items()}


def merge_worker(config: pytest.Config, node: Any) -> None:
    """In the controlling process: the records a worker sent."""
    sent = getattr(node, "workeroutput", {}).get(OUTPUT_KEY, {})
    for name, fields in sent.items():
        recorder(config).keep(name, Record(**fields))


def summarise(terminalreporter: Any, config: pytest.Config) -> None:
    """The records in the terminal summary, the pytest cache and $COLLISION_STRESS_REPORT."""
    if getattr(config, "workeroutput", None) is not None:
        return  # a worker: the controlling process reports
    records = config.stash[_STASH_KEY].records if _STASH_KEY in config.stash else {}
    if not records:
        return
    terminalreporter.section("collision_core stress: worst observed errors")
    width = max(len(name) for name in records)
    for name, rec in sorted(records.items()):
        terminalreporter.write_line(
            f"{name:<{width}}  worst {rec.error:11.4g} {rec.unit:<14} bound {rec.bound:.4g}"
        )
    as_json = {name: asdict(rec) for name, rec in sorted(records.items())}
    cache = getattr(config, "cache", None)  # absent with -p no:cacheprovider
    if cache is not None:
        cache.set(CACHE_KEY, as_json)
        terminalreporter.write_line(f"(also in the pytest cache under {CACHE_KEY!r})")
    path = os.environ.get("COLLISION_STRESS_REPORT")
    if path:
        with open(path, "w", encoding="utf-8") as handle:
            json.dump(as_json, handle, indent=2)
