"""The two packages install and import: the suite's first line of defence."""

from __future__ import annotations

import importlib

import pytest


@pytest.mark.parametrize("name", ["collision_core", "scenes"])
def test_each_package_imports(name: str) -> None:
    module = importlib.import_module(name)
    assert module.__doc__, f"{name} has no module docstring"


def test_console_script_is_declared() -> None:
    from importlib.metadata import entry_points

    scripts = {ep.name: ep.value for ep in entry_points(group="console_scripts")}
    assert scripts.get("collision-lessons") == "collision_lessons.cli:main"
