"""The work shared by the xdist workers of a run (tests/shared_runs.py): made once, its failure
reported to every worker, its background process stopped when the run is interrupted; the run's
speech and formula caches seeded from the checkout's."""

from __future__ import annotations

import signal
import sys
from pathlib import Path

import pytest
import shared_runs
from shared_runs import POLL_S, SharedJob, seed_speech_cache, seed_tex_cache, shared_folder
from waiting import wait_for_exit, wait_until


class _Factory:
    """A TempPathFactory whose base folder is a test's own."""

    def __init__(self, base: Path) -> None:
        self.base = base

    def getbasetemp(self) -> Path:
        return self.base


class _Clock:
    """The clock shared_runs waits by, in virtual time: a sleep moves it on without sleeping, and
    counts."""

    def __init__(self) -> None:
        self.now, self.sleeps = 1000.0, 0

    def monotonic(self) -> float:
        return self.now

    def sleep(self, seconds: float) -> None:
        self.now += seconds
        self.sleeps += 1


@pytest.fixture
def factory(tmp_path: Path) -> _Factory:
    return _Factory(tmp_path / "run")


@pytest.fixture
def clock(monkeypatch: pytest.MonkeyPatch) -> _Clock:
    clock = _Clock()
    monkeypatch.setattr(shared_runs, "time", clock)
    return clock


def test_a_shared_folder_is_made_once_and_then_reused(factory: _Factory) -> None:
    made: list[Path] = []

    def make(folder: Path) -> None:
        folder.mkdir(parents=True)
        made.append(folder)

    factory.base.mkdir()
    first = shared_folder(factory, "thing", make)  # type: ignore[arg-type]
    second = shared_folder(factory, "thing", make)  # type: ignore[arg-type]
    assert first == second and made == [first]


def test_a_shared_folder_that_failed_fails_the_next_worker_without_trying_again(
        factory: _Factory) -> None:
    calls = []

    def make(folder: Path) -> None:
        calls.append(folder)
        raise RuntimeError("no disk")

    factory.base.mkdir()
    with pytest.raises(RuntimeError, match="no disk"):
        shared_folder(factory, "thing", make)  # type: ignore[arg-type]
    with pytest.raises(pytest.fail.Exception, match="RuntimeError: no disk"):
        shared_folder(factory, "thing", make)  # type: ignore[arg-type]
    assert len(calls) == 1


def test_a_job_starts_once_and_any_worker_reads_its_output(factory: _Factory) -> None:
    job = SharedJob(factory, "job")  # type: ignore[arg-type]
    other = SharedJob(factory, "job")  # type: ignore[arg-type]
    argv = [sys.executable, "-c", "print('made')"]
    assert job.start(argv, cwd=factory.base.parent)
    assert not other.start(argv, cwd=factory.base.parent)
    assert "made" in other.wait(timeout=60)
    job.finish(interrupted=False)


def test_a_job_done_in_a_worker_is_done_once_and_its_failure_reaches_the_others(
        factory: _Factory) -> None:
    done = []
    job = SharedJob(factory, "job")  # type: ignore[arg-type]
    assert job.run_here(lambda folder: done.append((folder / "out").write_text("made")))
    assert not SharedJob(factory, "job").run_here(done.append)  # type: ignore[arg-type]
    assert len(done) == 1 and SharedJob(factory, "job").wait(timeout=5) == ""  # type: ignore
    assert (job.folder / "out").read_text() == "made"

    def broken(folder: Path) -> None:
        raise RuntimeError("no disk")

    failing = SharedJob(factory, "failing")  # type: ignore[arg-type]
    with pytest.raises(RuntimeError, match="no disk"):
        failing.run_here(broken)
    with pytest.raises(pytest.fail.Exception, match=r"exit code 1\):\nRuntimeError: no disk"):
        SharedJob(factory, "failing").wait(timeout=5)  # type: ignore[arg-type]


def test_a_failed_job_fails_with_its_exit_code_and_log(factory: _Factory) -> None:
    job = SharedJob(factory, "job")  # type: ignore[arg-type]
    job.start([sys.executable, "-c", "import sys; print('broken'); sys.exit(3)"],
              cwd=factory.base.parent)
    with pytest.raises(pytest.fail.Exception, match=r"exit code 3\):\nbroken"):
        job.wait(timeout=60)


def test_waiting_for_a_job_that_was_never_started_fails_at_once(factory: _Factory,
                                                                 clock: _Clock) -> None:
    with pytest.raises(pytest.fail.Exception, match="never started"):
        SharedJob(factory, "job").wait(timeout=60)  # type: ignore[arg-type]
    assert clock.sleeps == 0  # not one look for an end that cannot come


def test_waiting_is_bounded(factory: _Factory, clock: _Clock) -> None:
    job = SharedJob(factory, "job")  # type: ignore[arg-type]
    job.start(["sleep", "3600"], cwd=factory.base.parent)
    try:
        started = clock.now
        with pytest.raises(pytest.fail.Exception, match="took more than 1 s"):
            job.wait(timeout=1)
        # It looked every POLL_S and gave up at the first look after the timeout had passed.
        assert started + 1 < clock.now <= started + 1 + POLL_S
    finally:
        job.finish(interrupted=True)
    assert job.process is not None and job.process.returncode == -signal.SIGTERM


def test_an_interrupted_run_stops_the_job_and_its_children(factory: _Factory,
                                                           tmp_path: Path) -> None:
    job = SharedJob(factory, "job")  # type: ignore[arg-type]
    child = tmp_path / "child.pid"
    job.start(["sh", "-c", f"sleep 3600 & echo $! > {child}.tmp; mv {child}.tmp {child}; wait"],
              cwd=factory.base.parent)
    assert job.process is not None
    pid = int(wait_until(lambda: child.exists() and child.read_text().strip(),
                         "the job starting its child"))
    job.finish(interrupted=True)
    # Stopped by the signal (an hour's sleep would otherwise still run), and reaped.
    assert job.process.returncode == -signal.SIGTERM
    assert not job.code_file.exists()  # it never got to write an exit code
    # The child got its SIGTERM with the job's group; on a busy machine it may not have run since.
    wait_for_exit([pid], "the job's child after the job was stopped")


def test_the_run_says_what_the_checkouts_cache_holds_and_writes_only_into_its_own(
        tmp_path: Path) -> None:
    import numpy as np

    from scenes.speech.voice import SpeechCache

    checkout, run = tmp_path / "checkout", tmp_path / "run"
    run.mkdir()
    assert seed_speech_cache(run, checkout) == 0  # no cache yet: nothing to link
    kept = np.linspace(-0.5, 0.5, 7, dtype=np.float32)
    SpeechCache(checkout).get("ab" + "0" * 62, lambda: kept)
    (checkout / "ab" / "not-speech.lock").touch()  # locks and stray files are not sentences
    assert seed_speech_cache(run, checkout) == 1

    cache = SpeechCache(run)
    assert np.array_equal(cache.get("ab" + "0" * 62, lambda: pytest.fail("synthesised")), kept)
    fresh = np.ones(3, dtype=np.float32)
    cache.get("ab" + "1" * 62, lambda: fresh)
    assert (cache.hits, cache.misses) == (1, 1)
    assert [p.name for p in (checkout / "ab").glob("*.npy")] == [f"ab{'0' * 62}.npy"]
    assert not (run / "ab" / f"ab{'1' * 62}.npy").is_symlink()


def test_every_formula_the_checkouts_workers_compiled_is_linked_once_into_a_tex_folder(
        tmp_path: Path) -> None:
    cache, tex = tmp_path / "checkout" / ".cache", tmp_path / "media" / "Tex"
    for slot, names in ((0, ["a1.svg", "b2.svg", "a1.tex"]), (1, ["b2.svg", "c3.svg"])):
        folder = cache / f"worker-{slot}" / "Tex"
        folder.mkdir(parents=True)
        for name in names:
            (folder / name).write_text(f"{slot}:{name}", encoding="utf-8")
    (cache / "speech").mkdir()  # not a worker's
    (cache / "speech" / "d4.svg").touch()
    assert seed_tex_cache(tex, cache) == 3
    assert sorted(p.name for p in tex.iterdir()) == ["a1.svg", "b2.svg", "c3.svg"]
    assert (tex / "b2.svg").read_text(encoding="utf-8") == "0:b2.svg"
    assert seed_tex_cache(tex, cache) == 0  # already there
    assert seed_tex_cache(tmp_path / "other", tmp_path / "no-cache") == 0
