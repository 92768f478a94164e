"""The task a Dask worker runs for one (lesson, quality): check, render, send the files back.

:func:`render_lesson` runs in a thread of a ``dask worker`` started on a machine with the same
set-up as the client (a checkout of the project from the same commit, installed by
``tools/bootstrap.sh``; its root is ``$COLLISION_LESSONS_ROOT`` in the worker's environment,
else the checkout that holds the installed ``collision_lessons``). It

1. computes the worker's :class:`~collision_lessons.cluster.fingerprint.Fingerprint` and
   compares it with the client's: if they differ it renders nothing and answers ``refused``,
   with the differences; so does a worker that lacks LaTeX, dvisvgm or a font;
2. renders the lesson in a worker process, exactly as a local render does (``python -m
   collision_lessons.pipeline.worker``, :class:`collision_lessons.pipeline.pool.
   WorkerProcess`), in a folder under the Dask worker's local directory (nothing shared with
   the client). The process, and its TeX and text caches, are kept from task to task, one per
   task running at once, while the worker's fingerprint is unchanged (Manim is imported once);
3. forwards ``started`` and ``progress`` as Dask structured events on the run's topic
   (:meth:`distributed.Worker.log_event`; the client subscribes to it);
4. hashes the lesson's inputs with the depfile the render reported, checks that the project's
   code did not change while it rendered, and returns the files it made, as bytes.

Faults: a render process killed by a signal raises :class:`RenderProcessLost`, so that Dask's
``retries`` render the lesson again; a lesson whose scene fails answers ``failed`` with the
cause (rendering it again would fail again). If the Dask worker itself dies, the render
process gets SIGTERM from the kernel (the worker process's parent-death signal) and Dask
reschedules the task elsewhere. A task whose key is cancelled (the client's Ctrl-C, or a
client that went away) stops its render process within :data:`POLL_S`.

The answer is plain data (msgpack- and pickle-friendly), one of ``{"status": "done",
"result", "files", "inputs", "fingerprint", "worker"}``, ``{"status": "failed", "error",
"traceback", "worker"}``, ``{"status": "refused", "differences", "worker"}`` or
``{"status": "cancelled", "worker"}``.
"""

from __future__ import annotations

import os
import queue
import re
import shutil
import threading
import time
import uuid
from pathlib import Path
from typing import Any

from collision_lessons.cluster.fingerprint import Fingerprint, differences, fingerprint
from collision_lessons.pipeline.deps import ModuleGraph
from collision_lessons.pipeline.narration import (
    Narration,
    missing_narration_pieces,
    task_narration,
)
from collision_lessons.pipeline.plan import new_inputs
from collision_lessons.pipeline.pool import WorkerProcess
from collision_lessons.pipeline.project import Project, ProjectError, RawLesson, load_project
from collision_lessons.pipeline.system import missing_pieces

__all__ = ["POLL_S", "PROGRESS_EVERY_S", "RenderProcessLost", "render_lesson"]

#: Seconds between two checks that the task is still wanted.
POLL_S = 0.5
#: Seconds between two progress events of a lesson on the scheduler's event log.
PROGRESS_EVERY_S = 1.0
#: The folder under the Dask worker's local directory that holds renders and caches.
SCRATCH = "collision-lessons"


class RenderProcessLost(RuntimeError):
    """The render process was killed (a signal: out of memory, an operator): Dask retries."""


class _Slots:
    """Small numbers for the tasks running at once in this worker: each has its own caches."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._used: set[int] = set()

    def take(self) -> int:
        with self._lock:
            slot = next(i for i in range(len(self._used) + 1) if i not in self._used)
            self._used.add(slot)
            return slot

    def give(self, slot: int) -> None:
        with self._lock:
            self._used.discard(slot)


_SLOTS = _Slots()


class _RenderProcesses:
    """One render process per slot, kept from task to task (Manim and the scenes are imported
    once, as in a local render's worker) while the worker's fingerprint stays the one it
    started with: a process never renders with code it imported before the files changed."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._by_slot: dict[int, tuple[Any, WorkerProcess, queue.Queue[Any]]] = {}

    def get(self, slot: int, project: Project, here: Fingerprint, verbose: bool
            ) -> tuple[WorkerProcess, queue.Queue[Any]]:
        key = (project.root, project.media, here, verbose)
        with self._lock:
            current = self._by_slot.pop(slot, None)
        if current is not None:
            if current[0] == key and current[1].process.poll() is None:
                with self._lock:
                    self._by_slot[slot] = current
                return current[1], current[2]
            current[1].stop()
        folder = project.media / ".processes"
        folder.mkdir(parents=True, exist_ok=True)
        events: queue.Queue[Any] = queue.Queue()
        process = WorkerProcess(project, slot, folder, events, verbose, render_environment())
        with self._lock:
            self._by_slot[slot] = (key, process, events)
        return process, events

    def drop(self, slot: int) -> None:
        """Stop the slot's process (cancelled, lost, or its code is stale)."""
        with self._lock:
            current = self._by_slot.pop(slot, None)
        if current is not None:
            current[1].stop()


_PROCESSES = _RenderProcesses()


def _cancelled(worker: Any, key: Any) -> bool:
    """Whether the scheduler no longer wants the task ``key`` (cancelled or forgotten)."""
    state = worker.state.tasks.get(key)
    return state is None or state.state in ("cancelled", "released", "forgotten")


def render_environment() -> dict[str, str]:
    """This worker's environment without what Dask's nanny set for the worker process itself
    (``distributed.nanny.pre-spawn-environ``): a render process runs as a local render's does.
    Its ``MALLOC_TRIM_THRESHOLD_=65536`` makes the frames' buffers go back to the kernel and
    fault in again, which costs a render CPU time (docs/BENCHMARKS.md, section 4)."""
    import dask
    import distributed  # noqa: F401  (its defaults are Dask's configuration once imported)

    environ = dict(os.environ)
    for name, value in (dask.config.get("distributed.nanny.pre-spawn-environ", {}) or {}).items():
        if environ.get(name) == str(value):
            del environ[name]
    return environ


def _raw(lesson: dict[str, Any]) -> RawLesson:
    return RawLesson(name=lesson["name"], scene=lesson["scene"], title=lesson["title"],
                     description=lesson["description"], params=lesson["params"],
                     table=lesson["table"])


def render_lesson(request: dict[str, Any]) -> dict[str, Any]:
    """Render ``request["lesson"]`` at ``request["quality"]`` on this Dask worker.

    ``request``: ``lesson`` (``name``, ``scene``, ``title``, ``description``, ``params``,
    ``table``: the lesson as the client's lessons file has it), ``quality``, ``fingerprint``
    (the client's, :meth:`Fingerprint.to_wire`), ``fonts`` (families earlier renders used),
    ``topic`` (where to log events), ``verbose``, ``narration`` (``enabled`` and the ``voice``
    setting, resolved on this worker: its voice files and speech cache are its own) and
    ``constant_frame_rate``.
    """
    from distributed import get_worker

    worker = get_worker()
    key = worker.get_current_task()
    address = str(worker.address)
    lesson, quality = request["lesson"]["name"], request["quality"]

    def tell(kind: str, **fields: Any) -> None:
        worker.log_event(request["topic"], {"type": kind, "lesson": lesson,
                                            "quality": quality, "key": str(key),
                                            "worker": address, **fields})

    scratch = Path(worker.local_directory) / SCRATCH
    try:
        project = load_project(None, scratch)
    except ProjectError as error:
        return {"status": "refused", "worker": address,
                "differences": [f"its project cannot be loaded: {error}"]}
    graph = ModuleGraph(project)
    graph.freeze()
    here = fingerprint(project, graph)
    try:
        theirs = Fingerprint.from_wire(request["fingerprint"])
    except (ValueError, KeyError, TypeError) as error:
        return {"status": "refused", "worker": address,
                "differences": [f"it cannot read the client's fingerprint: {error}"]}
    found = differences(theirs, here, project.category)
    if found:
        return {"status": "refused", "worker": address, "differences": found}
    narration = Narration(**request["narration"])
    constant_frame_rate = bool(request["constant_frame_rate"])
    problems = missing_pieces(project, fonts=set(request["fonts"])) + \
        missing_narration_pieces(narration, project.root)
    if problems:
        return {"status": "refused", "worker": address,
                "differences": [f"it cannot render: {p}" for p in problems]}

    slot = _SLOTS.take()
    task_dir = scratch / ".tmp" / f"{re.sub(r'[^A-Za-z0-9_.-]', '_', lesson)}-{uuid.uuid4().hex}"
    workdir = task_dir / f"{lesson}.{quality}"
    task_dir.mkdir(parents=True)
    process, events = _PROCESSES.get(slot, project, here, bool(request["verbose"]))
    try:
        sent = process.send({"type": "render", "lesson": lesson, "quality": quality,
                             "table": request["lesson"]["table"], "workdir": str(workdir),
                             "constant_frame_rate": constant_frame_rate,
                             "narration": task_narration(project, narration)})
        outcome: dict[str, Any] | None = None
        code = None if sent else -1
        last_progress = 0.0
        while sent:
            try:
                _, event = events.get(timeout=POLL_S)
            except queue.Empty:
                if _cancelled(worker, key):
                    _PROCESSES.drop(slot)
                    return {"status": "cancelled", "worker": address}
                continue
            kind = event["type"]
            if kind == "started":
                tell("started")
            elif kind == "progress":
                now = time.monotonic()
                if now - last_progress >= PROGRESS_EVERY_S:
                    last_progress = now
                    tell("progress", video_s=event["video_s"])
            elif kind in ("done", "failed"):
                outcome = event
                break
            elif kind == "exit":
                code = int(event["code"])
                break
        if outcome is None:
            words = process.last_words()
            _PROCESSES.drop(slot)
            if code is None or code < 0:
                raise RenderProcessLost(f"the render process on {address} was killed"
                                        + (f" by signal {-code}" if code else "")
                                        + (f": {words}" if words else ""))
            return {"status": "failed", "worker": address, "traceback": None,
                    "error": f"the render process on {address} stopped (exit code {code})"
                             + (f": {words}" if words else "")}
        if outcome["type"] == "failed":
            return {"status": "failed", "worker": address, "error": outcome["error"],
                    "traceback": outcome.get("traceback")}
        result = outcome["result"]
        out = workdir / "out"
        files = {name: (out / name).read_bytes() for name in result["files"]}
        after = fingerprint(project)
        if after != here:
            _PROCESSES.drop(slot)
            return {"status": "refused", "worker": address, "differences": [
                "its project code changed while it rendered: "
                + "; ".join(differences(here, after, project.category))]}
        inputs = new_inputs(project, _raw(request["lesson"]), quality, result["deps"], graph,
                            narration, constant_frame_rate)
        return {"status": "done", "worker": address, "result": result, "files": files,
                "inputs": inputs, "fingerprint": here.to_wire()}
    except BaseException:
        _PROCESSES.drop(slot)
        raise
    finally:
        _SLOTS.give(slot)
        shutil.rmtree(task_dir, ignore_errors=True)
