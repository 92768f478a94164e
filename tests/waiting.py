"""Waiting in a test for the event itself: a line a process prints, a file that appears, a state
that is reached, a process's exit. Each wait has one generous outer timeout, whose expiry fails
the test saying what did not happen; none decides a test by how long something took.

* :func:`wait_until`: a condition, looked at every :data:`POLL_S` (a file, a state of the Dask
  scheduler);
* :class:`Lines`: a process's output, read by a thread, so that a test can wait for a line;
* :func:`wait_for_exit`: processes that need not be this one's children, each watched through
  a pidfd (the kernel says when it ends); :func:`wait_for_group_exit`: every process of a
  process group;
* :func:`group_members`: the processes of a process group that are still running.
"""

from __future__ import annotations

import contextlib
import os
import queue
import select
import subprocess
import threading
import time
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import TypeVar

import pytest

__all__ = ["EVENT_TIMEOUT_S", "POLL_S", "Lines", "group_members", "wait_for_exit",
           "wait_for_group_exit", "wait_until"]

#: The longest any one event is waited for: far beyond what it takes on a loaded machine, so
#: that only an event that does not come fails the test.
EVENT_TIMEOUT_S = 120.0
#: How often :func:`wait_until` looks again.
POLL_S = 0.05

T = TypeVar("T")


def wait_until(condition: Callable[[], T], what: str, timeout: float = EVENT_TIMEOUT_S,
               unless: Callable[[], str | None] | None = None) -> T:
    """The first true value of ``condition()``. Fails if ``timeout`` passes first, or as soon as
    ``unless()`` says why the event can no longer come (a message)."""
    deadline = time.monotonic() + timeout
    while True:
        value = condition()
        if value:
            return value
        reason = unless() if unless is not None else None
        if reason:
            pytest.fail(f"{what} did not happen: {reason}")
        if time.monotonic() > deadline:
            pytest.fail(f"{what} did not happen within {timeout:g} s")
        time.sleep(POLL_S)


class Lines:
    """The output of ``process`` (text, stderr merged into stdout), read line by line by a
    thread from the start, so that a test can wait for a line with a timeout."""

    def __init__(self, process: subprocess.Popen[str]) -> None:
        assert process.stdout is not None
        self.process = process
        self.seen: list[str] = []
        self._lines: queue.Queue[str | None] = queue.Queue()
        self._ended = False
        self._thread = threading.Thread(target=self._read, args=(process.stdout,), daemon=True)
        self._thread.start()

    def _read(self, stream: Iterable[str]) -> None:
        for line in stream:
            self._lines.put(line)
        self._lines.put(None)

    @property
    def text(self) -> str:
        return "".join(self.seen)

    def wait_for(self, marker: str, timeout: float = EVENT_TIMEOUT_S) -> str:
        """The next line that holds ``marker``; fails if the output ends or ``timeout`` passes
        first."""
        deadline = time.monotonic() + timeout
        while not self._ended:
            try:
                line = self._lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                pytest.fail(f"no line with {marker!r} within {timeout:g} s:\n{self.text}")
            if line is None:
                self._ended = True
                break
            self.seen.append(line)
            if marker in line:
                return line
        pytest.fail(f"the output ended with no line with {marker!r}:\n{self.text}")

    def rest(self, timeout: float = EVENT_TIMEOUT_S) -> str:
        """Everything the process prints until it exits, and its exit code; fails if it has not
        exited within ``timeout``."""
        start = len(self.seen)
        deadline = time.monotonic() + timeout
        while not self._ended:
            try:
                line = self._lines.get(timeout=max(0.0, deadline - time.monotonic()))
            except queue.Empty:
                pytest.fail(f"the process did not end within {timeout:g} s:\n{self.text}")
            if line is None:
                self._ended = True
            else:
                self.seen.append(line)
        try:
            self.process.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            pytest.fail(f"the process closed its output but did not exit within {timeout:g} s")
        return "".join(self.seen[start:])


def _state(pid: int) -> tuple[str, int] | None:
    """A process's state letter and process group (None once it is gone)."""
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except (FileNotFoundError, ProcessLookupError):
        return None
    return fields[0], int(fields[2])


def group_members(pgid: int) -> list[int]:
    """The running processes of process group ``pgid``: not its zombies, which have exited and
    wait to be reaped (an orphan's init may do that late or, in some containers, never)."""
    members = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            state = _state(int(entry.name))
            if state is not None and state[1] == pgid and state[0] != "Z":
                members.append(int(entry.name))
    return sorted(members)


def wait_for_exit(pids: Iterable[int], what: str, timeout: float = EVENT_TIMEOUT_S) -> None:
    """Wait until every process of ``pids`` has exited (a pidfd each, readable once its process
    has ended, whoever its parent is); fails naming those still running after ``timeout``."""
    poller = select.poll()
    watched: dict[int, int] = {}
    try:
        for pid in pids:
            try:
                fd = os.pidfd_open(pid)
            except ProcessLookupError:
                continue  # gone already
            watched[fd] = pid
            poller.register(fd, select.POLLIN)
        deadline = time.monotonic() + timeout
        while watched:
            remaining = deadline - time.monotonic()
            ready = poller.poll(max(0, round(remaining * 1000))) if remaining > 0 else []
            if not ready:
                pytest.fail(f"{what}: processes {sorted(watched.values())} still running after "
                            f"{timeout:g} s")
            for fd, _ in ready:
                poller.unregister(fd)
                os.close(fd)
                del watched[fd]
    finally:
        for fd in watched:
            with contextlib.suppress(OSError):
                os.close(fd)


def wait_for_group_exit(pgid: int, what: str, timeout: float = EVENT_TIMEOUT_S) -> None:
    """Wait until no process of group ``pgid`` runs (its members exit; one they start meanwhile
    is waited for too); fails naming those still running after ``timeout``."""
    deadline = time.monotonic() + timeout
    while members := group_members(pgid):
        remaining = deadline - time.monotonic()
        if remaining <= 0:
            pytest.fail(f"{what}: processes {members} still running after {timeout:g} s")
        wait_for_exit(members, what, remaining)
