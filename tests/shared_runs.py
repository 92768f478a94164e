"""Work a test run does once, however many pytest-xdist workers run its tests.

The suite runs on every core (``-n logical`` in pyproject.toml). A session fixture is made once per
*worker*, so what is expensive and read-only (the preview render of every lesson, the lessons'
recorded builds, the rendered fixture project) is made once per *run* instead, in the folder
all workers of the run share (the run's base temporary folder), under a lock:

* :func:`shared_folder`: made by the first worker that asks, synchronously; the others wait
  for it, then use it. A failure is kept, so the other workers report it without trying again.
* :class:`SharedJob`: a command started in the background as soon as the run knows that a
  collected test needs it (``pytest_collection_finish``), by the first worker to get there, or
  work a worker does itself (:meth:`SharedJob.run_here`); any worker then waits for its end.
  Its exit code goes to a file, since only the worker that started it could ``wait()`` for it.

Without xdist (``-n 0``, or ``-p no:xdist``) the same code runs with one worker.
"""

from __future__ import annotations

import contextlib
import os
import signal
import subprocess
import time
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path

import pytest
from filelock import FileLock

__all__ = ["CHECKOUT_CACHE", "CHECKOUT_SPEECH", "JOB_TIMEOUT_S", "SharedJob", "run_folder",
           "seed_speech_cache", "seed_tex_cache", "shared_folder"]

#: The longest a shared piece of work may take before the tests that need it fail.
JOB_TIMEOUT_S = 1200.0
#: How often a waiting worker looks for the end of a background job.
POLL_S = 0.2
#: The checkout's own cache folder, which ``make lessons`` fills: its speech
#: (narration.speech_cache_dir) and its render workers' formulas (``worker-<slot>/Tex``).
CHECKOUT_CACHE = Path(__file__).resolve().parents[1] / "media" / ".cache"
CHECKOUT_SPEECH = CHECKOUT_CACHE / "speech"


def run_folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """The folder every worker of this run shares: xdist gives each worker a folder of its own
    (``popen-gw0``, ...) inside the run's."""
    base = tmp_path_factory.getbasetemp()
    return base.parent if "PYTEST_XDIST_WORKER" in os.environ else base


def shared_folder(tmp_path_factory: pytest.TempPathFactory, name: str,
                  make: Callable[[Path], None]) -> Path:
    """``<run folder>/<name>``, made by ``make(folder)`` once per run. ``make`` raises (or fails
    an assert) to refuse; every worker then fails with the same message."""
    root = run_folder(tmp_path_factory)
    folder, done, failed = root / name, root / f"{name}.done", root / f"{name}.failed"
    with FileLock(str(root / f"{name}.lock")):
        if not done.exists() and not failed.exists():
            try:
                make(folder)
            except BaseException as error:
                failed.write_text(f"{type(error).__name__}: {error}", encoding="utf-8")
                raise
            done.touch()
    if failed.exists():
        pytest.fail(f"the shared {name} could not be made (by another worker):\n"
                    f"{failed.read_text(encoding='utf-8')}")
    return folder


class SharedJob:
    """A command of this run, started once in the background; its output in ``log``."""

    def __init__(self, tmp_path_factory: pytest.TempPathFactory, name: str) -> None:
        self.name = name
        self.folder = run_folder(tmp_path_factory) / name
        self.log, self.code_file = self.folder / "log.txt", self.folder / "exit-code"
        #: The job's process, in the worker that started it (None in the others).
        self.process: subprocess.Popen[bytes] | None = None

    def start(self, argv: Sequence[str], *, cwd: Path,
              prepare: Callable[[Path], None] | None = None) -> bool:
        """Start ``argv`` (after ``prepare(folder)``) unless a worker already did; whether
        this call started it."""
        if not self._claim():
            return False
        if prepare is not None:
            try:
                prepare(self.folder)
            except BaseException as error:
                self.log.write_text(f"preparing the job failed: {error!r}", encoding="utf-8")
                self._exit(-1)
                raise
        # The shell writes the exit code once the command is over, for every worker to read.
        script = '"$@" > "$JOB_LOG" 2>&1; echo $? > "$JOB_CODE.tmp"; mv "$JOB_CODE.tmp" "$JOB_CODE"'
        env = {**os.environ, "JOB_LOG": str(self.log), "JOB_CODE": str(self.code_file)}
        self.process = subprocess.Popen(["sh", "-c", script, "sh", *argv], cwd=cwd, env=env,
                                        start_new_session=True)
        return True

    def run_here(self, make: Callable[[Path], None]) -> bool:
        """Do the job in this process, ``make(folder)``, unless a worker already started it;
        whether this call did. The other workers wait for it as for a command; an exception is
        its failure (in the log, exit code 1), and is raised here too."""
        if not self._claim():
            return False
        try:
            make(self.folder)
        except BaseException as error:
            self.log.write_text(f"{type(error).__name__}: {error}", encoding="utf-8")
            self._exit(1)
            raise
        self._exit(0)
        return True

    def _claim(self) -> bool:
        """Mark the job started; False if a worker already had."""
        self.folder.mkdir(parents=True, exist_ok=True)
        try:
            os.close(os.open(self.folder / "started", os.O_CREAT | os.O_EXCL | os.O_WRONLY))
        except FileExistsError:
            return False
        return True

    def _exit(self, code: int) -> None:
        pending = self.code_file.with_suffix(".tmp")
        pending.write_text(str(code), encoding="utf-8")
        os.replace(pending, self.code_file)

    def wait(self, timeout: float = JOB_TIMEOUT_S) -> str:
        """Wait for the job to end (bounded); its log. Fails the test if it failed, was never
        started, or outlived ``timeout``."""
        if not (self.folder / "started").exists():
            pytest.fail(f"the background job {self.name!r} was never started: a test that "
                        "needs it must be collected")
        deadline = time.monotonic() + timeout
        while not self.code_file.exists():
            if time.monotonic() > deadline:
                pytest.fail(f"the background job {self.name!r} took more than {timeout:.0f} s")
            time.sleep(POLL_S)
        log = self.log.read_text(encoding="utf-8", errors="replace") if self.log.exists() else ""
        code = self.code_file.read_text(encoding="utf-8").strip()
        if code != "0":
            pytest.fail(f"the background job {self.name!r} failed (exit code {code}):\n"
                        f"{log[-4000:]}")
        return log

    def finish(self, interrupted: bool) -> None:
        """At the end of the worker that started it: wait for it (a test of another worker may
        still need it), or stop it and its children if the run was interrupted."""
        if self.process is None or self.process.poll() is not None:
            return
        if not interrupted:
            try:
                self.process.wait(timeout=JOB_TIMEOUT_S)
                return
            except subprocess.TimeoutExpired:
                pass
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.process.pid, signal.SIGTERM)
        try:
            self.process.wait(timeout=10)
        except subprocess.TimeoutExpired:
            with contextlib.suppress(ProcessLookupError):
                os.killpg(self.process.pid, signal.SIGKILL)
            self.process.wait()


def _link_all(files: Iterable[Path], target: Callable[[Path], Path]) -> int:
    """Link each of ``files`` at ``target(file)`` (skipping names already there); how many."""
    linked = 0
    for source in files:
        place = target(source)
        if place.exists() or place.is_symlink():
            continue
        place.parent.mkdir(parents=True, exist_ok=True)
        place.symlink_to(source)
        linked += 1
    return linked


def seed_speech_cache(run_cache: Path, checkout_cache: Path = CHECKOUT_SPEECH) -> int:
    """Link every sentence of the checkout's speech cache into the run's; how many.

    A cache file is named by the SHA-256 of all its samples depend on (the text, the voice's
    files, the settings, the versions: scenes/speech/voice.py) and written whole under a temporary
    name, then renamed; so a file found under its name is what synthesis would make now, and a
    run after ``make lessons`` says the lessons' sentences without synthesising them again: the
    same results, a minute less CPU. Symbolic links leave the checkout's cache as it is (a new
    sentence is written into the run's folder, replacing no file of the checkout). The suite's
    own tests of synthesis (tests/scenes/test_voice.py, the benchmarks) use folders of their
    own."""
    return _link_all(sorted(checkout_cache.glob("??/*.npy")),
                     lambda source: run_cache / source.parent.name / source.name)


def seed_tex_cache(tex_dir: Path, checkout_cache: Path = CHECKOUT_CACHE) -> int:
    """Link every formula the checkout's render workers compiled (``worker-*/Tex/*.svg`` of its
    cache folder) into ``tex_dir``; how many.

    Manim names a compiled formula by the hash of its whole ``.tex`` code and uses a file found
    under that name; a worker writes each one whole (collision_lessons/pipeline/tex_cache.py).
    So a build or render of the suite after ``make lessons`` typesets no formula the lessons
    already had (about 20 s of CPU each for the shared render and the tests' builds). LaTeX
    itself is still run by the suite: every derivation step is compiled from scratch by
    tests/core/test_derivations.py, and the fixture project's formula by its renders."""
    return _link_all(sorted(checkout_cache.glob("worker-*/Tex/*.svg")),
                     lambda source: tex_dir / source.name)
