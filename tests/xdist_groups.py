"""Which xdist worker runs which tests: one test file per work unit, except that every test of a
fixture kept in a worker's memory (the scenes ``built`` once, the ``synthetic`` videos) is one
unit, so each of those values is made once per run.

xdist's own ``--dist loadgroup`` cannot do this with pytest 9 (it renames ``item._nodeid``,
which pytest no longer reads), so the suite runs ``--dist loadscope`` with this scheduler: each
worker writes the unit of every test it collected (from the test's fixtures) to the run folder,
and the controlling process reads it when it splits the tests into units.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest
from xdist.scheduler import LoadScopeScheduling

__all__ = ["PER_WORKER_UNITS", "UNITS_FILE", "UnitScheduling", "write_units"]

#: Fixtures whose values live in a worker's memory -> the unit of the tests that use them.
PER_WORKER_UNITS = {"built": "scene-builds", "synthetic": "synthetic-videos"}
UNITS_FILE = "xdist-units.json"


def _file_of(nodeid: str) -> str:
    return nodeid.split("::", 1)[0]


def write_units(items: list[pytest.Item], folder: Path) -> None:
    """In a worker, after collection: the unit of each test that is not its file's."""
    units = {}
    for item in items:
        names = getattr(item, "fixturenames", ())
        unit = next((u for fixture, u in PER_WORKER_UNITS.items() if fixture in names), None)
        if unit is not None:
            units[item.nodeid] = unit
    # Every worker collects the same tests and writes the same file: one rename each.
    pending = folder / f".{UNITS_FILE}.{os.getpid()}"
    pending.write_text(json.dumps(units), encoding="utf-8")
    os.replace(pending, folder / UNITS_FILE)


class UnitScheduling(LoadScopeScheduling):
    """``loadscope`` whose scope of a test is its unit (see the module docstring)."""

    def __init__(self, config: pytest.Config, log: Any, folder: Path) -> None:
        super().__init__(config, log)
        self._folder = folder
        self._units: dict[str, str] | None = None

    def _split_scope(self, nodeid: str) -> str:
        if self._units is None:
            # Read once, when the tests are split: every worker has collected by then.
            path = self._folder / UNITS_FILE
            self._units = json.loads(path.read_text(encoding="utf-8")) if path.exists() else {}
        return self._units.get(nodeid, _file_of(nodeid))
