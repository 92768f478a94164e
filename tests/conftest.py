"""Settings shared by the whole suite.

Hypothesis draws the *same* examples on every run unless a search is asked for, so that the
README's test command gives a newcomer exactly CI's result (``make test`` and ``.ci/run`` run
the same examples, and a local example database cannot change them: derandomized runs do not
read it).

``COLLISION_HYPOTHESIS=search`` (what ``make stress`` sets) instead searches afresh with random
seeds, ``COLLISION_SEARCH_FACTOR`` (default 20) times as many examples per test, and keeps what
it finds in ``.hypothesis/``; a counterexample it finds is then pinned with ``@example`` in the
test it broke.

The tests run on every core (pytest-xdist, ``-n logical`` in pyproject.toml, at most four
workers; ``-n 0`` runs them in one process): each test file is a unit that one worker runs
(tests/xdist_groups.py), and what is expensive and read-only is made once per run
(tests/shared_runs.py).
"""

from __future__ import annotations

import json
import os
import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

import pytest
from hypothesis import settings
from hypothesis_examples import examples
from shared_runs import SharedJob, run_folder, seed_speech_cache, seed_tex_cache
from worst_cases import merge_worker, send_to_controller, summarise
from xdist_groups import UnitScheduling, write_units

PROFILE_ENV = "COLLISION_HYPOTHESIS"
_profile = os.environ.get(PROFILE_ENV, "same-examples")
if _profile not in ("same-examples", "search"):
    raise RuntimeError(f"{PROFILE_ENV} must be 'same-examples' or 'search', got {_profile!r}")
# Registered before any folder's conftest, so profiles made later inherit the loaded one.
settings.register_profile("same-examples", derandomize=True, print_blob=True)
settings.register_profile("search", derandomize=False, print_blob=True,
                          max_examples=examples(settings.default.max_examples))
settings.load_profile(_profile)

#: One speech cache for the whole run, shared by every copy of the repository the tests render,
#: by their render workers and by the xdist workers (made in the controlling process, before
#: the xdist workers start: they inherit its environment; the cache is safe for parallel
#: writers): each sentence is synthesised at most once per run, and not at all if the
#: checkout's cache has it (``make lessons`` fills it; tests/shared_runs.py:seed_speech_cache).
#: A cache named by the caller's own $COLLISION_SPEECH_CACHE is used instead.
SPEECH_CACHE_ENV = "COLLISION_SPEECH_CACHE"
_OWN_SPEECH_CACHE = SPEECH_CACHE_ENV not in os.environ
if _OWN_SPEECH_CACHE:
    os.environ[SPEECH_CACHE_ENV] = tempfile.mkdtemp(prefix="collision-speech-")
    seed_speech_cache(Path(os.environ[SPEECH_CACHE_ENV]))


#: What many tests read and none changes, made once per run however many workers run the tests
#: (tests/shared_runs.py), started in the background as soon as a collected test needs it.
RENDERS_FIXTURE = "rendered_repo"
CALLS_FIXTURE = "lesson_calls"
_JOBS: dict[str, SharedJob] = {}
#: How much lower an xdist worker's priority is than the shared jobs' (twice their share at 3).
WORKER_NICENESS = 3


def _copy_repository(folder: Path) -> None:
    """The shared render's copy of the repository, its workers' formula caches seeded from the
    checkout's (tests/shared_runs.py:seed_tex_cache)."""
    from pipeline_helpers import REPO, copy_tree

    copy = copy_tree(REPO, folder / "repo")
    for slot in range(SHARED_RENDER_JOBS):
        seed_tex_cache(copy / "media" / ".cache" / f"worker-{slot}" / "Tex")


#: The shared render's workers.
SHARED_RENDER_JOBS = 2


def _render_command(folder: Path) -> list[str]:
    """The shared render's command: every lesson at preview quality by the real command, two
    workers, in the copy of the repository ``_copy_repository`` makes in ``folder``."""
    return [sys.executable, "-m", "collision_lessons", "--root", str(folder / "repo"), "render",
            "--quality", "preview", "--jobs", str(SHARED_RENDER_JOBS)]


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    if "PYTEST_XDIST_WORKER" in os.environ:
        write_units(items, run_folder(config._tmp_path_factory))  # type: ignore[attr-defined]


@pytest.hookimpl(optionalhook=True)
def pytest_xdist_make_scheduler(config: pytest.Config, log: Any) -> Any:
    """The suite's split of the tests between workers (tests/xdist_groups.py)."""
    if config.getvalue("dist") != "loadscope":
        return None
    folder = config._tmp_path_factory.getbasetemp()  # type: ignore[attr-defined]
    return UnitScheduling(config, log, folder)


def pytest_collection_finish(session: pytest.Session) -> None:
    """Start the shared background jobs the collected tests need (the first worker does)."""
    if session.config.option.collectonly:
        return  # nothing runs
    needed = {name for item in session.items for name in getattr(item, "fixturenames", ())}
    factory = session.config._tmp_path_factory  # type: ignore[attr-defined]
    if RENDERS_FIXTURE in needed and RENDERS_FIXTURE not in _JOBS:
        job = SharedJob(factory, _job_name(RENDERS_FIXTURE))
        job.start(_render_command(job.folder), cwd=Path(__file__).resolve().parents[1],
                  prepare=_copy_repository)
        _JOBS[RENDERS_FIXTURE] = job
    if _JOBS and "PYTEST_XDIST_WORKER" in os.environ:
        # Once per worker (collection finishes once). Most pipeline tests wait for the shared
        # render: it gets the larger share of the cores while the workers run the tests that
        # need nothing (the jobs keep niceness 0).
        os.nice(WORKER_NICENESS)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    send_to_controller(session.config)
    for job in _JOBS.values():
        job.finish(interrupted=exitstatus == pytest.ExitCode.INTERRUPTED)
    if _OWN_SPEECH_CACHE:
        shutil.rmtree(os.environ[SPEECH_CACHE_ENV], ignore_errors=True)


@pytest.hookimpl(optionalhook=True)
def pytest_testnodedown(node: Any, error: object) -> None:
    """An xdist worker is done: keep the stress records it sent."""
    merge_worker(node.config, node)


def pytest_terminal_summary(terminalreporter: Any, exitstatus: int, config: pytest.Config) -> None:
    summarise(terminalreporter, config)


def _job_name(fixture: str) -> str:
    return fixture.replace("_", "-")


@pytest.fixture(scope="session")
def rendered_repo(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of this repository with every lesson rendered at preview quality by the real
    command (two workers): made once per run, shared by the scene, pipeline and verify tests of
    every worker; a test that changes something works on its own copy (``copy_rendered``)."""
    job = SharedJob(tmp_path_factory, _job_name(RENDERS_FIXTURE))
    job.wait()  # fails if no worker started it
    return job.folder / "repo"


@pytest.fixture(scope="session")
def built(request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory) -> Any:
    """``built(lesson)``: the lesson's scene built without video, once per session
    (tests/scene_builds.py). If the run needs ``lesson_calls``, the first worker to make this
    builds every lesson with its calls recorded now, for its own tests and every worker's calls."""
    from scene_builds import Builds

    builds = Builds(tmp_path_factory.mktemp("media"))
    if any(CALLS_FIXTURE in getattr(item, "fixturenames", ()) for item in request.session.items):
        def write_calls(folder: Path) -> None:
            (folder / "calls.json").write_text(json.dumps(builds.record_lessons()),
                                               encoding="utf-8")

        SharedJob(tmp_path_factory, _job_name(CALLS_FIXTURE)).run_here(write_calls)
    return builds


@pytest.fixture(scope="session")
def lesson_calls(
    request: pytest.FixtureRequest, tmp_path_factory: pytest.TempPathFactory,
) -> dict[str, dict[str, set[tuple[str, str]]]]:
    """Every lesson of lessons.toml -> {"called", "direct"}: the project functions its build ran
    (tests/call_recorder.py), from the builds of ``built``, made in this worker
    unless another worker has. ``built`` is asked for here, not named as a parameter: a test of
    these calls would otherwise join the unit of the scene builds (tests/xdist_groups.py)."""
    request.getfixturevalue("built")
    job = SharedJob(tmp_path_factory, _job_name(CALLS_FIXTURE))
    job.wait()
    data = json.loads((job.folder / "calls.json").read_text(encoding="utf-8"))
    return {lesson: {kind: {(m, n) for m, n in pairs} for kind, pairs in sets.items()}
            for lesson, sets in data.items()}
