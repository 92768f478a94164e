"""Progress of a render: rich bars on a terminal, plain lines in CI and in pipes.

:func:`make_reporter` picks :class:`RichReporter` when the output is a terminal and ``$CI`` is
not set, else :class:`PlainReporter`. Both say the same things: each lesson as it starts,
progress (seconds of video drawn, against the length of its last render when known), each
lesson done or failed, and the summary. Rich is imported only when it draws.
"""

from __future__ import annotations

import os
import sys
from typing import Any, TextIO

__all__ = ["PlainReporter", "Reporter", "RichReporter", "make_reporter"]


class Reporter:
    """What the render tells the user (plain lines; subclasses draw differently)."""

    def __init__(self, stream: TextIO | None = None, *, verbose: bool = False) -> None:
        self.stream = stream or sys.stdout
        self.verbose = verbose
        self.total = 0
        self.finished = 0

    def line(self, text: str) -> None:
        print(text, file=self.stream, flush=True)

    def begin(self, total: int, workers: int, where: str | None = None) -> None:
        """``where``: the cluster, for a render that is not local."""
        self.total, self.finished = total, 0
        self.line(f"rendering {total} lesson{'s' * (total != 1)} with {workers} "
                  f"worker{'s' * (workers != 1)}" + (f" {where}" if where else ""))

    def started(self, lesson: str, quality: str, expected_s: float | None,
                where: str | None = None) -> None:
        """``where``: the worker's address, for a render on a cluster (a lesson may start
        again there, on another worker, when the first was lost)."""
        self.line(f"  started  {lesson} ({quality})" + (f" on {where}" if where else ""))

    def progress(self, lesson: str, video_s: float) -> None:
        """Seconds of video drawn so far (plain output stays quiet: one line per event)."""

    def done(self, lesson: str, seconds: float, duration: float) -> None:
        self.finished += 1
        self.line(f"[{self.finished}/{self.total}] rendered {lesson}: {duration:.1f} s of video "
                  f"in {seconds:.1f} s")

    def failed(self, lesson: str, error: str, details: str | None = None) -> None:
        self.finished += 1
        self.line(f"[{self.finished}/{self.total}] FAILED {lesson}: {error}")
        if self.verbose and details:
            self.line(details.rstrip())

    def end(self) -> None:
        """The render is over (bars, if any, are removed)."""


class PlainReporter(Reporter):
    """One line per event: what CI logs and pipes get."""


class RichReporter(Reporter):
    """A bar for the whole render and one per lesson being drawn."""

    def __init__(self, stream: TextIO | None = None, *, verbose: bool = False) -> None:
        super().__init__(stream, verbose=verbose)
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            Progress,
            TaskProgressColumn,
            TextColumn,
            TimeElapsedColumn,
        )

        self.console = Console(file=self.stream)
        self._progress = Progress(
            TextColumn("{task.description}"), BarColumn(), TaskProgressColumn(),
            TextColumn("{task.fields[note]}"), TimeElapsedColumn(),
            console=self.console, transient=True,
        )
        self._overall: Any = None
        self._tasks: dict[str, Any] = {}

    def line(self, text: str) -> None:
        self.console.print(text, markup=False, highlight=False)

    def begin(self, total: int, workers: int, where: str | None = None) -> None:
        super().begin(total, workers, where)
        self._progress.start()
        self._overall = self._progress.add_task("all lessons", total=total, note="")

    def started(self, lesson: str, quality: str, expected_s: float | None,
                where: str | None = None) -> None:
        old = self._tasks.pop(lesson, None)
        if old is not None:  # started again on another worker: one bar per lesson
            self._progress.remove_task(old)
        if where:
            self.line(f"  started  {lesson} ({quality}) on {where}")
        self._tasks[lesson] = self._progress.add_task(
            f"  {lesson}", total=expected_s or None, note="")

    def progress(self, lesson: str, video_s: float) -> None:
        task = self._tasks.get(lesson)
        if task is not None:
            self._progress.update(task, completed=video_s, note=f"{video_s:.1f} s of video")

    def _close(self, lesson: str) -> None:
        task = self._tasks.pop(lesson, None)
        if task is not None:
            self._progress.remove_task(task)
        self._progress.advance(self._overall)

    def done(self, lesson: str, seconds: float, duration: float) -> None:
        self._close(lesson)
        super().done(lesson, seconds, duration)

    def failed(self, lesson: str, error: str, details: str | None = None) -> None:
        self._close(lesson)
        super().failed(lesson, error, details)

    def end(self) -> None:
        self._progress.stop()


def make_reporter(stream: TextIO | None = None, *, verbose: bool = False) -> Reporter:
    out = stream or sys.stdout
    if out.isatty() and not os.environ.get("CI"):
        return RichReporter(out, verbose=verbose)
    return PlainReporter(out, verbose=verbose)
