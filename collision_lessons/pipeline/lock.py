"""One render at a time in a ``media/`` folder: an OS file lock (``filelock``) on ``media/.lock``.

The lock is held from before the plan is made until the manifest and page are written, so two
``render`` runs can never interleave their moves or manifest updates. The second run either
waits (saying who holds the lock) or, with ``--no-wait``, stops at once with that message. The
OS drops the lock when its holder exits, even on a crash, so a stale lock cannot block anyone.
"""

from __future__ import annotations

import json
import os
import socket
import time
from collections.abc import Callable
from types import TracebackType

from filelock import FileLock, Timeout

from collision_lessons.pipeline.project import Project

__all__ = ["LockBusy", "MediaLock"]


class LockBusy(Exception):
    """Another render holds ``media/``; the message says who and what to do."""


class MediaLock:
    """The lock on a project's ``media/`` folder (a context manager once acquired)."""

    def __init__(self, project: Project) -> None:
        self.media = project.media
        self._lock = FileLock(str(project.lock_path))
        self._owner = project.media / ".lock.owner"

    def _holder(self) -> str:
        try:
            owner = json.loads(self._owner.read_text(encoding="utf-8"))
            since = time.strftime("%H:%M:%S", time.localtime(owner["since"]))
            return f"pid {owner['pid']} on {owner['host']}, since {since}"
        except (OSError, ValueError, KeyError, TypeError):
            return "holder unknown"

    def acquire(self, *, wait: bool = True, timeout: float | None = None,
                on_wait: Callable[[str], None] = lambda message: None) -> MediaLock:
        """Take the lock; if it is held, wait (telling ``on_wait``) or raise :class:`LockBusy`."""
        self.media.mkdir(parents=True, exist_ok=True)
        try:
            self._lock.acquire(timeout=0)
        except Timeout:
            busy = f"another collision-lessons render holds {self.media} ({self._holder()})"
            if not wait:
                raise LockBusy(f"{busy}; run again when it has finished") from None
            on_wait(f"{busy}; waiting for it to finish (Ctrl-C to give up)")
            try:
                self._lock.acquire(timeout=-1 if timeout is None else timeout)
            except Timeout:
                raise LockBusy(f"{busy}; gave up after {timeout} s") from None
        owner = {"pid": os.getpid(), "host": socket.gethostname(), "since": time.time()}
        self._owner.write_text(json.dumps(owner), encoding="utf-8")
        return self

    def release(self) -> None:
        self._owner.unlink(missing_ok=True)
        self._lock.release()

    def __enter__(self) -> MediaLock:
        return self

    def __exit__(self, kind: type[BaseException] | None, value: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.release()
