"""Which xdist worker runs which tests: one test file per work unit, except that every test of a
fixture kept in a worker's memory (the scenes ``built`` once, the ``synthetic`` videos) is one
unit, so each of those values is made once per run, and that each test of a file that sets
``ONE_UNIT_PER_TEST = True`` is a unit of its own (long tests that share no state in memory).

xdist's own ``--dist loadgroup`` cannot do this with pytest 9 (it renames ``item._nodeid``,
which pytest no longer reads), so the suite runs ``--dist loadscope`` with this scheduler: each
worker writes the unit of every test it collected (from the test's fixtures) to the run folder,
and the controlling process reads it when it splits the tests into units.

Order: xdist hands out the largest units first, one at a time as workers free up. The units with
a test of the shared render (``rendered_repo``, made in the background from the start) or of
the lessons' recorded builds (``lesson_calls``) are handed out after all the others, so the
workers run what needs nothing while those are made; the single tests go last. A worker is
handed its next unit while it still runs the last two tests of its current one (xdist's worker
holds one test back until it knows the next), so a long unit handed out last would leave the
other worker idle to the end.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest
from xdist.scheduler import LoadScopeScheduling

__all__ = ["LATE_FIXTURES", "PER_TEST_FLAG", "PER_WORKER_UNITS", "UNITS_FILE", "UnitScheduling",
           "write_units"]

#: Fixtures whose values live in a worker's memory -> the unit of the tests that use them.
PER_WORKER_UNITS = {"built": "scene-builds", "synthetic": "synthetic-videos"}
UNITS_FILE = "xdist-units.json"
#: The tests of what is made once per run while the tests run (the shared render, the lessons'
#: recorded builds): their units go last.
LATE_FIXTURES = ("rendered_repo", "lesson_calls")
#: A test module's flag: each of its tests is a unit.
PER_TEST_FLAG = "ONE_UNIT_PER_TEST"


def _file_of(nodeid: str) -> str:
    return nodeid.split("::", 1)[0]


def write_units(items: list[pytest.Item], folder: Path) -> None:
    """In a worker, after collection: the unit of each test that is not its file's, the units
    that wait for what is made once per run, and the units of one test."""
    units, late, single = {}, set(), set()
    for item in items:
        names = getattr(item, "fixturenames", ())
        unit = next((u for fixture, u in PER_WORKER_UNITS.items() if fixture in names), None)
        if unit is None and getattr(getattr(item, "module", None), PER_TEST_FLAG, False):
            unit = item.nodeid
            single.add(unit)
        if unit is not None:
            units[item.nodeid] = unit
        if any(fixture in names for fixture in LATE_FIXTURES):
            late.add(unit or _file_of(item.nodeid))
    # Every worker collects the same tests and writes the same file: one rename each.
    pending = folder / f".{UNITS_FILE}.{os.getpid()}"
    pending.write_text(json.dumps({"units": units, "late": sorted(late),
                                   "single": sorted(single)}), encoding="utf-8")
    os.replace(pending, folder / UNITS_FILE)


class UnitScheduling(LoadScopeScheduling):
    """``loadscope`` whose scope of a test is its unit, the late units last (see the module
    docstring)."""

    def __init__(self, config: pytest.Config, log: Any, folder: Path) -> None:
        super().__init__(config, log)
        self._folder = folder
        self._read: dict[str, Any] | None = None

    def _written(self) -> dict[str, Any]:
        if self._read is None:
            # Read once, when the tests are split: every worker has collected by then.
            path = self._folder / UNITS_FILE
            self._read = (json.loads(path.read_text(encoding="utf-8")) if path.exists()
                          else {"units": {}, "late": [], "single": []})
        return self._read

    def _split_scope(self, nodeid: str) -> str:
        unit: str = self._written()["units"].get(nodeid, _file_of(nodeid))
        return unit

    def schedule(self) -> None:
        first = self.collection is None
        super().schedule()  # the first unit of each worker: the largest ones
        if first and self.collection:
            late, single = set(self._written()["late"]), set(self._written()["single"])
            waiting = list(self.workqueue.items())
            self.workqueue.clear()
            for scope, nodeids in sorted(waiting, key=lambda item: (item[0] in late,
                                                                    item[0] in single)):
                self.workqueue[scope] = nodeids
