"""The call recorder of the lessons' builds (tests/call_recorder.py) records each project
function that ran, under its top-level name, and whether another package called it; it
restores the code it swapped, and refuses a recording during which a project module was
imported."""

from __future__ import annotations

import importlib
import sys
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest
from call_recorder import CallRecorder

CORE = '''
import functools

def unused():
    return 0

def helper(x):
    return 2 * x

@functools.cache
def cached(x):
    """A decorated top-level function: its code starts at the decorator's line."""
    return helper(x) + 1

class Model:
    def value(self, x):
        square = lambda y: y * y
        def inner():
            return square(x)
        return inner()

def generate(n):
    yield from range(n)
'''

SCENE = '''
from rec_core import core

def show(x):
    return core.cached(x) + core.Model().value(x) + sum(core.generate(3))

LATER = "rec_core.late"
'''


@pytest.fixture()
def packages(tmp_path: Path) -> Iterator[tuple[ModuleType, ModuleType]]:
    for package, source in (("rec_core", CORE), ("rec_scene", SCENE)):
        (tmp_path / package).mkdir()
        (tmp_path / package / "__init__.py").write_text("", encoding="utf-8")
        name = "core" if package == "rec_core" else "scene"
        (tmp_path / package / f"{name}.py").write_text(source, encoding="utf-8")
    (tmp_path / "rec_core" / "late.py").write_text("def f():\n    return 1\n", encoding="utf-8")
    sys.path.insert(0, str(tmp_path))
    try:
        yield (importlib.import_module("rec_core.core"), importlib.import_module("rec_scene.scene"))
    finally:
        sys.path.remove(str(tmp_path))
        for name in [n for n in sys.modules if n.split(".")[0] in ("rec_core", "rec_scene")]:
            del sys.modules[name]


def test_each_function_that_ran_is_recorded_under_its_top_level_name_with_who_called_it(
        tmp_path: Path, packages: tuple[ModuleType, ModuleType]) -> None:
    core, scene = packages
    original = core.helper.__code__
    with CallRecorder(tmp_path, ("rec_core", "rec_scene")) as recorder:
        assert core.helper.__code__ is not original
        with recorder.recording():
            assert scene.show(3) == 7 + 9 + 3  # the instrumented code computes as before
        calls = recorder.take()
        with recorder.recording():
            core.helper(1)
        again = recorder.take()
    assert calls["called"] == {("rec_scene.scene", "show"), ("rec_core.core", "cached"),
                               ("rec_core.core", "helper"), ("rec_core.core", "Model"),
                               ("rec_core.core", "generate")}
    # Called from the other package: cached, Model.value and generate; helper only from core.
    assert calls["direct"] == {("rec_core.core", "cached"), ("rec_core.core", "Model"),
                               ("rec_core.core", "generate")}
    # A new record per take(); this test's own file is in no package of the repository.
    assert again == {"called": {("rec_core.core", "helper")}, "direct": set()}
    assert core.helper.__code__ is original


def test_calls_outside_a_recording_are_not_recorded(
        tmp_path: Path, packages: tuple[ModuleType, ModuleType]) -> None:
    _, scene = packages
    with CallRecorder(tmp_path, ("rec_core", "rec_scene")) as recorder:
        scene.show(1)
        assert recorder.take() == {"called": set(), "direct": set()}


def test_a_project_module_imported_during_a_recording_fails_it(
        tmp_path: Path, packages: tuple[ModuleType, ModuleType]) -> None:
    _, scene = packages
    with CallRecorder(tmp_path, ("rec_core", "rec_scene")) as recorder, \
            pytest.raises(RuntimeError, match=r"imported during the recording.*rec_core\.late"), \
            recorder.recording():
        importlib.import_module(scene.LATER)
