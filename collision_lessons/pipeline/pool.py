"""The main process's side of the workers: their processes, and Ctrl-C held back in a commit.

:class:`WorkerProcess` starts ``python -m collision_lessons.pipeline.worker`` with the project root
first on ``PYTHONPATH`` (so a copy of the project renders its own code), sends it tasks on stdin,
and forwards its JSON events to one queue from a thread; the worker's stderr goes to a log file
(to the terminal with ``--verbose``), whose last line explains a worker that died.

:class:`Interrupts` turns SIGINT and SIGTERM into ``KeyboardInterrupt`` in the main thread,
except inside :meth:`Interrupts.held`, where the signal waits until the block ends: a commit
(two renames and a manifest write) is never cut in the middle.
"""

from __future__ import annotations

import json
import os
import queue
import signal
import subprocess
import sys
import threading
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import IO, Any

from collision_lessons.pipeline.plan import LessonPlan
from collision_lessons.pipeline.project import Project

__all__ = ["STOP_GRACE_S", "Interrupts", "WorkerProcess"]

#: Seconds a stopped worker gets to exit after SIGTERM before it is killed.
STOP_GRACE_S = 5.0


class Interrupts:
    """SIGINT and SIGTERM as KeyboardInterrupt, except inside :meth:`held` (a commit)."""

    def __init__(self) -> None:
        self.depth = 0
        self.pending = False
        self._saved: dict[int, Any] = {}

    def _handler(self, signum: int, frame: Any) -> None:
        if self.depth:
            self.pending = True
        else:
            raise KeyboardInterrupt

    def __enter__(self) -> Interrupts:
        if threading.current_thread() is threading.main_thread():
            for sig in (signal.SIGINT, signal.SIGTERM):
                self._saved[sig] = signal.signal(sig, self._handler)
        return self

    def __exit__(self, *exc: object) -> None:
        for sig, handler in self._saved.items():
            signal.signal(sig, handler)

    @contextmanager
    def held(self) -> Iterator[None]:
        self.depth += 1
        try:
            yield
        finally:
            self.depth -= 1
            if not self.depth and self.pending:
                self.pending = False
                raise KeyboardInterrupt


class WorkerProcess:
    """One worker subprocess, its log, and a thread that forwards its events (``environ``: its
    environment, default this process's; the project root is put first on its path)."""

    def __init__(self, project: Project, slot: int, run_dir: Path, events: queue.Queue[Any],
                 verbose: bool, environ: Mapping[str, str] | None = None) -> None:
        self.slot = slot
        self.log = run_dir / f"worker-{slot}.log"
        self.task: LessonPlan | None = None
        self.ready = False
        env = dict(os.environ if environ is None else environ)
        env["PYTHONPATH"] = os.pathsep.join(
            p for p in (str(project.root), env.get("PYTHONPATH", "")) if p)
        command = [sys.executable, "-m", "collision_lessons.pipeline.worker",
                   "--root", str(project.root), "--media", str(project.media),
                   "--slot", str(slot)]
        if verbose:
            command.append("--verbose")
        self._log_stream: IO[bytes] | None = None if verbose else self.log.open("wb")
        self.process = subprocess.Popen(
            command, cwd=project.root, env=env, stdin=subprocess.PIPE, stdout=subprocess.PIPE,
            stderr=self._log_stream, text=True, encoding="utf-8", bufsize=1)
        self._thread = threading.Thread(target=self._forward, args=(events,), daemon=True)
        self._thread.start()

    def _forward(self, events: queue.Queue[Any]) -> None:
        assert self.process.stdout is not None
        for line in self.process.stdout:
            try:
                events.put((self, json.loads(line)))
            except json.JSONDecodeError:
                continue
        events.put((self, {"type": "exit", "code": self.process.wait()}))

    def send(self, message: dict[str, Any]) -> bool:
        assert self.process.stdin is not None
        try:
            self.process.stdin.write(json.dumps(message) + "\n")
            self.process.stdin.flush()
            return True
        except (OSError, ValueError):  # the worker has gone (a broken or closed pipe)
            return False

    def last_words(self) -> str:
        try:
            lines = self.log.read_text(encoding="utf-8", errors="replace").strip().splitlines()
        except OSError:
            return ""
        return lines[-1].strip() if lines else ""

    def stop(self) -> None:
        """End the worker: at once if it is still running (a finished one has exited)."""
        if self.process.poll() is None:
            self.process.terminate()
        try:
            self.process.wait(timeout=STOP_GRACE_S)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()
        self._thread.join(timeout=STOP_GRACE_S)
        if self._log_stream is not None:
            self._log_stream.close()
