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

import json
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import pytest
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

#: One speech cache for the whole session, shared by every copy of the repository the tests
#: render and by their workers (it is safe for parallel writers): each sentence is synthesised
#: once per session. A cache named by the caller's own $COLLISION_SPEECH_CACHE is used instead.
SPEECH_CACHE_ENV = "COLLISION_SPEECH_CACHE"
_OWN_SPEECH_CACHE = SPEECH_CACHE_ENV not in os.environ
if _OWN_SPEECH_CACHE:
    os.environ[SPEECH_CACHE_ENV] = tempfile.mkdtemp(prefix="collision-speech-")


@pytest.fixture(scope="session")
def rendered_repo(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of this repository with every lesson rendered at preview quality by the real
    command (two workers): made once per session, shared by the scene, pipeline and verify
    tests; a test that changes something works on its own copy (``copy_rendered``)."""
    from pipeline_helpers import REPO, copy_tree, run_cli

    root = copy_tree(REPO, tmp_path_factory.mktemp("repo") / "repo")
    outcome = run_cli(root, "render", "--quality", "preview", "--jobs", "2")
    assert outcome.code == 0, outcome.out + outcome.err
    return root


@pytest.fixture(scope="session")
def built(tmp_path_factory: pytest.TempPathFactory) -> Any:
    """``built(lesson)``: the lesson's scene built without video, once per session
    (tests/scene_builds.py)."""
    from scene_builds import Builds

    return Builds(tmp_path_factory.mktemp("media"))


#: The background build of every lesson under cProfile (tests/scene_builds.py), if a test
#: needs what the lessons call: (process, output file, log file).
_CALLS_JOB: tuple[subprocess.Popen[bytes], Path, Path] | None = None
CALLS_FIXTURE = "lesson_calls"


def pytest_collection_finish(session: pytest.Session) -> None:
    """Start the profiled builds at once, on the other core, if a collected test needs them."""
    global _CALLS_JOB
    if _CALLS_JOB is None and any(CALLS_FIXTURE in getattr(item, "fixturenames", ())
                                  for item in session.items):
        folder = Path(tempfile.mkdtemp(prefix="collision-lesson-calls-"))
        out, log = folder / "calls.json", folder / "log.txt"
        with log.open("wb") as stream:
            process = subprocess.Popen(
                [sys.executable, str(Path(__file__).with_name("scene_builds.py")), str(out)],
                cwd=Path(__file__).resolve().parents[1], stdout=stream, stderr=stream)
        _CALLS_JOB = (process, out, log)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    if _OWN_SPEECH_CACHE:
        shutil.rmtree(os.environ[SPEECH_CACHE_ENV], ignore_errors=True)
    if _CALLS_JOB is not None:
        process, out, _ = _CALLS_JOB
        if process.poll() is None:
            process.kill()
            process.wait()
        shutil.rmtree(out.parent, ignore_errors=True)


@pytest.fixture(scope="session")
def lesson_calls() -> dict[str, dict[str, set[tuple[str, str]]]]:
    """Every lesson of lessons.toml -> {"called", "direct"}: the project functions its build ran
    (tests/scene_builds.py: project_calls), from the background job started at collection."""
    if _CALLS_JOB is None:
        pytest.fail(f"the profiled builds were not started: a test that uses {CALLS_FIXTURE} "
                    "must be collected")
    process, out, log = _CALLS_JOB
    try:
        code = process.wait(timeout=900)
    except subprocess.TimeoutExpired:
        pytest.fail("the profiled builds took more than 15 minutes")
    if code != 0:
        pytest.fail(f"the profiled builds failed:\n{log.read_text(errors='replace')[-3000:]}")
    data = json.loads(out.read_text(encoding="utf-8"))
    return {lesson: {kind: {(m, n) for m, n in pairs} for kind, pairs in sets.items()}
            for lesson, sets in data.items()}
