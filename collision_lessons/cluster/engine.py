"""The client's side of a render on a Dask cluster: submit, follow, refuse, publish.

:class:`ClusterRun` runs inside :func:`collision_lessons.pipeline.render.render`, with the lock
on ``media/`` held and the plan made, in place of the local worker pool:

* one Dask task per lesson to render (:func:`collision_lessons.cluster.task.render_lesson`),
  carrying the lesson's table, the quality and this machine's fingerprint; no file is shared.
  The longest lessons (by their last render's video length) go first, so that the run does not
  end waiting for one long lesson started last;
* progress comes from the cluster's structured events (the tasks log ``started`` and
  ``progress`` on a topic of this run; :meth:`distributed.Client.subscribe_topic`), and the
  reporter prints the same lines and bars as a local render;
* an answer is published only when the files are whole (sizes and the video's SHA-256 as the
  worker reported them), the worker's fingerprint is this machine's and the lesson's inputs, as
  this machine hashes them from the depfile the render reported, are the worker's; then the
  files are written into this run's folder under ``media/.tmp`` and committed by the same
  :class:`~collision_lessons.pipeline.publish.Publisher` as a local render (same manifest, same
  incremental rules);
* a worker whose code or tools differ is refused once, with what differs, and its lesson goes
  to the other workers (tasks restricted to those not refused); with none left the lesson
  fails;
* a worker that dies mid-render: Dask reschedules its task elsewhere (up to the scheduler's
  ``allowed-failures``; then the lesson fails, the others still publish). A render process
  killed by a signal: the task raises and Dask's ``retries`` run it again;
* Ctrl-C cancels this run's tasks on the cluster (each stops its render process within
  :data:`collision_lessons.cluster.task.POLL_S`) and publishes nothing more.
"""

from __future__ import annotations

import hashlib
import queue
import re
import time
import uuid
from dataclasses import dataclass, field
from typing import Any

from collision_lessons.cluster.fingerprint import Fingerprint, differences, fingerprint
from collision_lessons.cluster.settings import DOCS, ClusterError, ClusterSettings
from collision_lessons.pipeline.plan import LessonPlan, Plan, compare
from collision_lessons.pipeline.pool import Interrupts
from collision_lessons.pipeline.progress import Reporter
from collision_lessons.pipeline.publish import Publisher
from collision_lessons.pipeline.worker import PUBLISHED_MODE

__all__ = ["CONNECT_TIMEOUT_S", "NO_WORKER_TIMEOUT_S", "RENDER_RETRIES", "ClusterRun",
           "connect"]

#: Seconds to reach the scheduler before giving up.
CONNECT_TIMEOUT_S = 20.0
#: Seconds the run waits for a worker that can render (none joined, all lost or refused).
NO_WORKER_TIMEOUT_S = 60.0
#: Times Dask runs a task again after it raised (a render process killed by a signal).
RENDER_RETRIES = 2
#: Seconds between two looks at the cluster's workers while waiting for answers.
WATCH_S = 2.0
#: Seconds to fetch a finished task's files from the cluster.
FETCH_TIMEOUT_S = 600.0
#: Seconds to close the connection at the end.
CLOSE_TIMEOUT_S = 10.0
_EXTRA = "pip install -e '.[cluster]' (tools/bootstrap.sh installs it)"


#: Priority of a lesson never rendered before (above any known one: it may be the longest).
NEW_LESSON_PRIORITY = 10**9


def _priority(item: LessonPlan) -> int:
    """Longest first (Dask runs higher priorities first): by the video's length at its last
    render, so that a long lesson does not start last and hold up the end of the run."""
    if item.expected_duration is None:
        return NEW_LESSON_PRIORITY
    return round(item.expected_duration * 1000)


def _count(n: int, noun: str) -> str:
    return f"{n} {noun}" + "s" * (n != 1)


def connect(settings: ClusterSettings, reporter: Reporter) -> Any:
    """A :class:`distributed.Client` of the scheduler at ``settings.address``, with at least
    one worker; :class:`ClusterError` (exit 2) with what to do when that cannot be had."""
    try:
        from distributed import Client
    except ImportError as error:
        raise ClusterError(f"--scheduler needs Dask distributed, which is not installed "
                           f"({error}): {_EXTRA}") from error
    if settings.scheme == "tcp" and not settings.is_local:
        reporter.line(f"warning: {settings.address} is plain tcp:// off this machine "
                      "(--insecure): anyone who can reach that port can run code on the "
                      "cluster and read the videos")
    try:
        client = Client(settings.address, security=settings.security(),
                        timeout=CONNECT_TIMEOUT_S, set_as_default=False)
    except (OSError, TimeoutError) as error:
        hint = ("the CA, certificate and key must be those the scheduler trusts"
                if settings.scheme == "tls" else "is `dask scheduler` running there?")
        raise ClusterError(f"cannot connect to the Dask scheduler at {settings.address} "
                           f"within {CONNECT_TIMEOUT_S:g} s: {error}; {hint} "
                           f"(see {DOCS})") from error
    if not client.nthreads():
        reporter.line(f"waiting up to {NO_WORKER_TIMEOUT_S:g} s for a worker to join "
                      f"{settings.address}")
        try:
            client.wait_for_workers(1, timeout=NO_WORKER_TIMEOUT_S)
        except TimeoutError:
            client.close(timeout=CLOSE_TIMEOUT_S)
            raise ClusterError(
                f"the Dask scheduler at {settings.address} has no worker (none joined in "
                f"{NO_WORKER_TIMEOUT_S:g} s): start one with `dask worker {settings.address}` "
                f"on a machine with this project's set-up (see {DOCS})") from None
    return client


@dataclass
class _Pending:
    """A lesson on the cluster: its current task, and where its attempts started."""

    item: LessonPlan
    future: Any
    workers: list[str] | None
    started_on: list[str] = field(default_factory=list)


class ClusterRun:
    """Renders the plan's lessons on a Dask cluster and publishes each as it comes back."""

    def __init__(self, publisher: Publisher, plan: Plan, settings: ClusterSettings,
                 reporter: Reporter, interrupts: Interrupts, *, verbose: bool) -> None:
        self.publisher, self.plan, self.settings = publisher, plan, settings
        self.project, self.lessons = publisher.project, publisher.lessons
        self.reporter, self.interrupts, self.verbose = reporter, interrupts, verbose
        self.run_id = uuid.uuid4().hex[:12]
        self.topic = f"collision-lessons-{self.run_id}"
        self.events: queue.Queue[tuple[str, Any]] = queue.Queue()
        self.pending: dict[str, _Pending] = {}
        self.refused: dict[str, list[str]] = {}
        self.attempts = 0
        self.here = fingerprint(self.project, publisher.graph)
        self.fonts = sorted({family for lesson in publisher.manifest["lessons"].values()
                             for item in lesson.values()
                             for family in item.get("deps", {}).get("font_families", [])})
        self.client: Any = None
        self._no_worker_since: float | None = None

    # -- the run --------------------------------------------------------------------------------

    def execute(self) -> None:
        self.client = connect(self.settings, self.reporter)
        try:
            self.client.subscribe_topic(self.topic, self._on_event)
            workers = self.client.nthreads()
            for item in self.plan.to_render:
                self._submit(item, None)
            self.reporter.begin(len(self.pending), len(workers),
                                where=f"on the Dask cluster at {self.settings.address} "
                                      f"({_count(sum(workers.values()), 'thread')})")
            try:
                self._loop()
            except KeyboardInterrupt:
                self.publisher.result.interrupted = True
                self._cancel()
        finally:
            self.reporter.end()
            try:
                self.client.unsubscribe_topic(self.topic)
            finally:
                self.client.close(timeout=CLOSE_TIMEOUT_S)

    def _loop(self) -> None:
        while self.pending:
            try:
                kind, payload = self.events.get(timeout=WATCH_S)
            except queue.Empty:
                self._watch()
                continue
            if kind == "event":
                self._event(payload)
            else:
                self._answer(payload)

    def _cancel(self) -> None:
        futures = [p.future for p in self.pending.values()]
        self.pending.clear()
        if futures:
            self.client.cancel(futures)

    # -- tasks --------------------------------------------------------------------------------

    def _request(self, item: LessonPlan) -> dict[str, Any]:
        raw = self.lessons[item.lesson]
        return {"lesson": {"name": raw.name, "scene": raw.scene, "title": raw.title,
                           "description": raw.description, "params": raw.params,
                           "table": raw.table},
                "quality": item.quality, "fingerprint": self.here.to_wire(),
                "fonts": self.fonts, "topic": self.topic, "verbose": self.verbose,
                "narration": {"enabled": self.publisher.narration.enabled,
                              "voice": self.publisher.narration.voice},
                "constant_frame_rate": self.publisher.constant_frame_rate}

    def _submit(self, item: LessonPlan, workers: list[str] | None) -> None:
        from collision_lessons.cluster.task import render_lesson

        self.attempts += 1
        key = f"collision-lessons-{item.lesson}-{item.quality}-{self.run_id}-{self.attempts}"
        future = self.client.submit(render_lesson, self._request(item), key=key, pure=False,
                                    retries=RENDER_RETRIES, workers=workers,
                                    allow_other_workers=False, priority=_priority(item))
        before = self.pending.get(item.lesson)
        self.pending[item.lesson] = _Pending(item, future, workers,
                                             before.started_on if before else [])
        future.add_done_callback(lambda done: self.events.put(("answer", done)))

    def _on_event(self, event: tuple[float, Any]) -> None:
        """Called by the client's event loop (another thread) for each event of the topic."""
        self.events.put(("event", event[1]))

    def _current(self, lesson: Any, key: Any) -> _Pending | None:
        pending = self.pending.get(lesson) if isinstance(lesson, str) else None
        return pending if pending is not None and pending.future.key == key else None

    def _event(self, message: dict[str, Any]) -> None:
        pending = self._current(message.get("lesson"), message.get("key"))
        if pending is None:
            return  # an attempt that is over (cancelled, refused, lost)
        lesson = pending.item.lesson
        if message.get("type") == "started":
            worker = str(message.get("worker"))
            if pending.started_on:
                self.reporter.line(f"  again    {lesson}: the render on "
                                   f"{pending.started_on[-1]} did not finish (its worker or "
                                   "render process was lost)")
            pending.started_on.append(worker)
            self.reporter.started(lesson, pending.item.quality, pending.item.expected_duration,
                                  where=worker)
        elif message.get("type") == "progress":
            self.reporter.progress(lesson, float(message.get("video_s", 0.0)))

    def _answer(self, future: Any) -> None:
        pending = next((p for p in self.pending.values() if p.future.key == future.key), None)
        if pending is None:
            return  # a task of this run that was replaced or cancelled
        lesson = pending.item.lesson
        try:
            answer = future.result(timeout=FETCH_TIMEOUT_S)
        except Exception as error:  # the cluster's: a lost worker, a task that raised
            del self.pending[lesson]
            self.publisher.fail(lesson, self._why_failed(error, pending))
            return
        finally:
            future.release()
        if not isinstance(answer, dict):
            del self.pending[lesson]
            self.publisher.fail(lesson, f"a worker answered {type(answer).__name__}, not a "
                                        "render's answer: does it run another version of "
                                        f"collision-lessons? (see {DOCS})")
            return
        status = answer.get("status")
        worker = str(answer.get("worker"))
        if status == "refused":
            self._refuse(worker, list(answer.get("differences", [])))
            self._resubmit(pending)
        elif status == "failed":
            del self.pending[lesson]
            self.publisher.fail(lesson, str(answer.get("error")), answer.get("traceback"))
        elif status == "done":
            problem, inputs = self._check(pending.item, answer)
            if problem is not None:
                self._refuse(worker, [problem])
                pending.started_on.clear()  # refused, not lost: the next start is no "again"
                self._resubmit(pending)
                return
            del self.pending[lesson]
            self._publish(pending.item, answer, inputs)
        else:  # "cancelled" by the cluster, not by us: the scheduler forgot the task
            self._resubmit(pending)

    def _why_failed(self, error: BaseException, pending: _Pending) -> str:
        name = type(error).__name__
        if name == "KilledWorker":
            allowed = getattr(error, "allowed_failures", None)
            last = getattr(getattr(error, "last_worker", None), "address", None)
            lost = list(dict.fromkeys(pending.started_on)) or ([last] if last else [])
            return (f"every worker that rendered it died ({_count(len(lost), 'worker')} lost: "
                    f"{', '.join(lost) or 'unknown'}; the scheduler's allowed-failures is "
                    f"{allowed}); the workers' logs say why")
        if name == "RenderProcessLost":
            return f"{error} (tried {RENDER_RETRIES + 1} times)"
        if name in ("ModuleNotFoundError", "ImportError"):
            return (f"a worker cannot run the task: {name}: {error}; every worker needs this "
                    f"project's set-up, with the cluster extra (see {DOCS})")
        text = str(error).strip().splitlines()
        return f"the task failed on the cluster: {name}" + (f": {text[0]}" if text else "")

    def _refuse(self, worker: str, reasons: list[str]) -> None:
        if worker in self.refused:
            return
        self.refused[worker] = reasons
        self.reporter.line(f"refused worker {worker}: " + "; ".join(reasons)
                           + f". It renders nothing for this run: set it up from this "
                           f"machine's commit with the same tools (see {DOCS})")

    def _good_workers(self) -> list[str]:
        return sorted(set(self.client.nthreads()) - set(self.refused))

    def _resubmit(self, pending: _Pending) -> None:
        good = self._good_workers()
        if not good:
            del self.pending[pending.item.lesson]
            refused = "; ".join(f"{w}: {', '.join(r)}" for w, r in self.refused.items())
            self.publisher.fail(pending.item.lesson,
                                "no worker of the cluster can render it (refused: "
                                f"{refused or 'none'})")
            return
        self._submit(pending.item, good)

    def _watch(self) -> None:
        """Resubmit lessons whose allowed workers are all gone; fail everything when no worker
        has been able to render for :data:`NO_WORKER_TIMEOUT_S`."""
        alive = set(self.client.nthreads())
        good = sorted(alive - set(self.refused))
        now = time.monotonic()
        if not good:
            if self._no_worker_since is None:
                self._no_worker_since = now
                self.reporter.line(f"no worker of {self.settings.address} can render (lost "
                                   f"or refused): waiting up to {NO_WORKER_TIMEOUT_S:g} s for "
                                   "one to join")
            elif now - self._no_worker_since > NO_WORKER_TIMEOUT_S:
                for lesson, pending in list(self.pending.items()):
                    del self.pending[lesson]
                    pending.future.cancel()
                    self.publisher.fail(lesson, f"no worker of the cluster could render it for "
                                                f"{NO_WORKER_TIMEOUT_S:g} s")
            return
        self._no_worker_since = None
        for pending in list(self.pending.values()):
            if pending.workers is not None and not set(pending.workers) & alive:
                pending.future.cancel()
                self._submit(pending.item, good)

    # -- publishing -----------------------------------------------------------------------------

    def _check(self, item: LessonPlan, answer: dict[str, Any]
               ) -> tuple[str | None, dict[str, Any]]:
        """Why the answer must not be published (None if it may: files whole, the same
        fingerprint, inputs that this machine hashes the same), and this machine's inputs."""
        result, files = answer["result"], answer["files"]
        lesson = item.lesson
        name_ok = re.compile(re.escape(lesson) + r"\.[A-Za-z0-9_-]+(\.[A-Za-z0-9_-]+)*")
        if set(files) != set(result["files"]) or not all(name_ok.fullmatch(n) for n in files):
            return f"it sent files {sorted(files)} for {lesson}, not the ones it reported", {}
        for name, data in files.items():
            if len(data) != result["bytes"].get(name):
                return (f"{name} came back with {len(data)} bytes, not "
                        f"{result['bytes'].get(name)}"), {}
        video = f"{lesson}.mp4"
        if hashlib.sha256(files.get(video, b"")).hexdigest() != result["sha256"]["video"]:
            return f"{video} came back with another SHA-256 than the worker reported", {}
        try:
            theirs = Fingerprint.from_wire(answer["fingerprint"])
        except (ValueError, KeyError, TypeError) as error:
            return f"its fingerprint cannot be read: {error}", {}
        found = differences(self.here, theirs, self.project.category)
        if found:
            return "; ".join(found), {}
        ours = self.publisher.inputs(lesson, item.quality, result["deps"])
        if ours != answer["inputs"]:
            roots = result["deps"].get("roots") or [[""]]
            reasons = compare(self.project, ours, answer["inputs"], roots[0][0])
            return (f"the inputs of {lesson} it rendered from differ from this machine's ("
                    + (", ".join(reasons) or "in a way the plan has no name for") + ")"), ours
        return None, ours

    def _publish(self, item: LessonPlan, answer: dict[str, Any], inputs: dict[str, Any]
                 ) -> None:
        out = self.publisher.out_dir(item.lesson, item.quality)
        out.mkdir(parents=True, exist_ok=True)
        for name, data in answer["files"].items():
            path = out / name
            path.write_bytes(data)
            path.chmod(PUBLISHED_MODE)
        result = answer["result"]
        with self.interrupts.held():
            self.publisher.commit(item.lesson, item.quality, result, inputs)
        self.reporter.done(item.lesson, result["render_seconds"], result["duration"])
