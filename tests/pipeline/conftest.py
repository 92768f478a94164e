"""Shared set-up of the pipeline tests: copies of a project, and renders shared by many tests.

Tests never touch the real tree or its ``media/``: they work on a copy (of the small fixture
project in ``fixtures/project``, or of this repository), with ``--root`` pointing at it. The
renders are made once per session (the fixture at preview quality here, the real lessons at
preview quality in tests/conftest.py) and each test that changes something works on its own
copy of the rendered project.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from pipeline_helpers import FIXTURE, copy_rendered, copy_tree, run_cli
from shared_runs import shared_folder


@pytest.fixture(scope="session")
def rendered_fixture(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The fixture project, every lesson rendered at preview quality with two workers: once
    per run, by the first xdist worker that needs it (tests/shared_runs.py)."""

    def render(folder: Path) -> None:
        root = copy_tree(FIXTURE, folder / "project")
        outcome = run_cli(root, "render", "--quality", "preview", "--jobs", "2")
        assert outcome.code == 0, outcome.out + outcome.err

    return shared_folder(tmp_path_factory, "rendered-fixture", render) / "project"


@pytest.fixture
def fixture_copy(rendered_fixture: Path, tmp_path: Path) -> Path:
    """This test's own copy of the rendered fixture project."""
    return copy_rendered(rendered_fixture, tmp_path / "project")


