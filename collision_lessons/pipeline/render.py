"""The main process of a render: plan, workers, commit, manifest, page.

1. Take the lock on ``media/`` (:mod:`collision_lessons.pipeline.lock`), put back anything a
   crashed run left half-moved, delete the outputs and manifest entries of lessons that are no
   longer in the lessons file (saying so), and make the plan
   (:mod:`collision_lessons.pipeline.plan`). A render with nothing to do stops here, without
   starting a worker or importing Manim.
2. Check the system pieces (:mod:`collision_lessons.pipeline.system`), then start
   ``min(--jobs, lessons to render)`` workers (``python -m collision_lessons.pipeline.worker``: a
   fresh interpreter each, with the project root first on ``sys.path``). Each worker renders lesson
   after lesson, so Manim is imported once per worker, not once per lesson. Lessons are handed
   out one at a time to whichever worker is free.
   With ``--scheduler`` the lessons go to a Dask cluster instead
   (:class:`collision_lessons.cluster.engine.ClusterRun`); what follows holds for both.
3. Commit each finished lesson at once (:mod:`collision_lessons.pipeline.publish`): its files
   were written to
   ``media/.tmp/<run>/<lesson>.<quality>/out``; the old quality folder is renamed aside, the new
   one renamed into place (same file system, so each rename is atomic), the old one deleted,
   then the manifest is rewritten atomically. Ctrl-C and SIGTERM are held back during a commit.
   A run that dies between the two renames is repaired by the next one (the aside folder is put
   back), so the last good output is never lost.
4. A lesson that fails is reported in one line (its traceback with ``--verbose``); its old
   outputs stay; the others go on; the exit code is 1. On Ctrl-C the workers are stopped (they
   ignore SIGINT; they get SIGTERM, then SIGKILL after
   :data:`collision_lessons.pipeline.pool.STOP_GRACE_S`), unfinished work is deleted, lessons
   already committed stay, and the exit code is 130.
5. Write the page; if anything was published or removed, rebuild the SCORM packages that
   ``collision-lessons package`` built before and whose inputs changed
   (:func:`collision_lessons.scorm.packages.refresh_packages`).
"""

from __future__ import annotations

import os
import queue
import shutil
import time
from collections import deque
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from collision_lessons.pipeline.deps import ModuleGraph
from collision_lessons.pipeline.lock import MediaLock
from collision_lessons.pipeline.manifest import read_manifest, write_json_atomic
from collision_lessons.pipeline.narration import (
    Narration,
    missing_narration_pieces,
    task_narration,
)
from collision_lessons.pipeline.page import write_page
from collision_lessons.pipeline.plan import LessonPlan, Plan, make_plan
from collision_lessons.pipeline.pool import Interrupts, WorkerProcess
from collision_lessons.pipeline.progress import Reporter
from collision_lessons.pipeline.project import (
    DEFAULT_QUALITY,
    Project,
    ProjectError,
    RawLesson,
    check_name,
    read_lessons,
)
from collision_lessons.pipeline.publish import (
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_OK,
    Publisher,
    RenderResult,
)
from collision_lessons.pipeline.system import SystemPiecesMissing, missing_pieces

if TYPE_CHECKING:
    from collision_lessons.cluster.settings import ClusterSettings

__all__ = [
    "EXIT_FAILED",
    "EXIT_INTERRUPTED",
    "EXIT_OK",
    "EXIT_UNUSABLE",
    "RenderOptions",
    "RenderResult",
    "SystemPiecesMissing",
    "default_jobs",
    "orphans",
    "recover",
    "remove_orphans",
    "render",
    "select",
]

EXIT_UNUSABLE = 2
#: Workers started again after one died, per run (then its lessons fail).
MAX_RESTARTS = 2


def _run_dir(project: Project) -> Path:
    """``media/.tmp/run-<time>-<pid>``: this run's unfinished work."""
    return project.tmp_dir / f"run-{time.strftime('%Y%m%d-%H%M%S')}-{os.getpid()}"


def default_jobs() -> int:
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:
        return max(1, os.cpu_count() or 1)


@dataclass
class RenderOptions:
    """What ``collision-lessons render`` was asked (``cluster``: render on a Dask cluster
    instead of local worker processes, see :mod:`collision_lessons.cluster`)."""

    lessons: list[str] = field(default_factory=list)
    quality: str = DEFAULT_QUALITY
    jobs: int | None = None
    force: bool = False
    dry_run: bool = False
    #: Every frame encoded (as Manim does), instead of each still picture once.
    constant_frame_rate: bool = False
    verbose: bool = False
    wait: bool = True
    #: Narration on or off and the voice (None: on, with the project's voice setting).
    narration: Narration | None = None
    cluster: ClusterSettings | None = None

    def narration_for(self, project: Project) -> Narration:
        return self.narration or Narration(voice=project.voice)



def select(lessons: dict[str, RawLesson], names: list[str]) -> list[str]:
    """``names`` in the order given (all lessons, in file order, when empty)."""
    if not names:
        return list(lessons)
    unknown = [name for name in names if name not in lessons]
    if unknown:
        raise ProjectError(f"unknown lesson(s) {', '.join(map(repr, unknown))}; lessons: "
                           f"{', '.join(lessons)}")
    return list(dict.fromkeys(names))


def recover(project: Project) -> None:
    """Undo what a crashed run left (only ever called with the lock held)."""
    if project.lessons_dir.is_dir():
        for aside in project.lessons_dir.glob("*/.*.old"):
            final = aside.with_name(aside.name[1:].removesuffix(".old"))
            if final.exists():
                shutil.rmtree(aside, ignore_errors=True)
            else:
                os.rename(aside, final)
    shutil.rmtree(project.tmp_dir, ignore_errors=True)


def orphans(project: Project, lessons: dict[str, RawLesson], manifest: dict[str, Any]
            ) -> list[str]:
    """Lessons rendered into ``media/`` (a manifest entry or a folder under
    ``media/lessons/``) that the lessons file no longer has, in name order."""
    found = set(manifest.get("lessons", {}))
    if project.lessons_dir.is_dir():
        found.update(p.name for p in project.lessons_dir.iterdir()
                     if p.is_dir() and check_name(p.name) is None)
    return sorted(found - set(lessons))


def remove_orphans(project: Project, names: list[str], manifest: dict[str, Any],
                   reporter: Reporter) -> None:
    """Delete the outputs and manifest entries of lessons gone from the lessons file (with the
    lock held), saying so; the page is rewritten afterwards by the caller."""
    for name in names:
        folder = project.lessons_dir / name
        shutil.rmtree(folder, ignore_errors=True)
        manifest["lessons"].pop(name, None)
        reporter.line(f"removed {name}: it is no longer in {project.lessons_file.name} "
                      f"(deleted {project.relative(folder)}/ and its manifest entry)")
    if names:
        write_json_atomic(project.manifest_path, manifest)


def report_plan(plan: Plan, reporter: Reporter, *, detailed: bool) -> None:
    reporter.line(f"{plan.summary()} (quality {plan.quality})")
    for item in plan.items:
        if item.action == "render" and detailed:
            reporter.line(f"  render      {item.lesson}: {', '.join(item.reasons)}")
        elif item.action == "up to date" and detailed:
            reporter.line(f"  up to date  {item.lesson}")
        elif item.action == "invalid":
            reporter.line(f"  invalid     {item.lesson}: {item.error}")


class _Run:
    """Renders the plan's lessons with a pool of workers and commits each as it finishes."""

    def __init__(self, publisher: Publisher, plan: Plan, options: RenderOptions,
                 reporter: Reporter, interrupts: Interrupts) -> None:
        self.publisher, self.project, self.lessons = publisher, publisher.project, publisher.lessons
        self.options, self.reporter, self.interrupts = options, reporter, interrupts
        self.result = publisher.result
        self.run_dir = publisher.run_dir
        self.events: queue.Queue[Any] = queue.Queue()
        self.pending: deque[LessonPlan] = deque(plan.to_render)
        self.workers: list[WorkerProcess] = []
        self.restarts = 0
        self.task_narration = task_narration(self.project, publisher.narration)

    def _spawn(self) -> None:
        slot = len(self.workers)
        self.workers.append(WorkerProcess(self.project, slot, self.run_dir, self.events,
                                           self.options.verbose))

    def _next(self, worker: WorkerProcess) -> None:
        if not self.pending:
            worker.task = None
            worker.send({"type": "stop"})
            return
        item = self.pending.popleft()
        worker.task = item
        workdir = self.publisher.work_dir(item.lesson, item.quality)
        sent = worker.send({"type": "render", "lesson": item.lesson, "quality": item.quality,
                            "table": self.lessons[item.lesson].table, "workdir": str(workdir),
                            "constant_frame_rate": self.options.constant_frame_rate,
                            "narration": self.task_narration})
        if not sent:
            self.pending.appendleft(item)
            worker.task = None

    def execute(self) -> None:
        jobs = self.options.jobs or default_jobs()
        count = min(jobs, len(self.pending))
        self.reporter.begin(len(self.pending), count)
        try:
            for _ in range(count):
                self._spawn()
            self._loop()
        except KeyboardInterrupt:
            self.result.interrupted = True
        finally:
            for worker in self.workers:
                worker.stop()
            self.reporter.end()

    def _alive(self) -> int:
        return sum(1 for w in self.workers if w.process.poll() is None or w.task is not None)

    def _loop(self) -> None:
        running = len(self.workers)
        while running:
            worker, event = self.events.get()
            kind = event["type"]
            if kind == "ready":
                worker.ready = True
                self._next(worker)
            elif kind == "started":
                expected = worker.task.expected_duration if worker.task else None
                self.reporter.started(event["lesson"], event["quality"], expected)
            elif kind == "progress":
                self.reporter.progress(event["lesson"], event["video_s"])
            elif kind == "done":
                with self.interrupts.held():
                    self.publisher.commit(event["lesson"], event["quality"], event["result"])
                self.reporter.done(event["lesson"], event["result"]["render_seconds"],
                                   event["result"]["duration"])
                self._next(worker)
            elif kind == "failed":
                self.publisher.fail(event["lesson"], event["error"], event.get("traceback"))
                self._next(worker)
            elif kind == "exit":
                running -= 1
                self._worker_exited(worker, event["code"])
                if self.pending and not self._alive():
                    if worker.ready and self.restarts < MAX_RESTARTS:
                        self.restarts += 1
                        self._spawn()
                        running += 1
                    else:
                        why = worker.last_words() or f"exit code {event['code']}"
                        while self.pending:
                            item = self.pending.popleft()
                            self.publisher.fail(item.lesson, f"no worker could render it ({why})")

    def _worker_exited(self, worker: WorkerProcess, code: int) -> None:
        if worker.task is None:
            return
        item, worker.task = worker.task, None
        words = worker.last_words()
        started = "" if worker.ready else " while starting"
        self.publisher.fail(item.lesson, f"the worker stopped{started} (exit code {code})"
                   + (f": {words}" if words else ""))


def render(project: Project, options: RenderOptions, reporter: Reporter) -> RenderResult:
    """Render what is out of date among ``options.lessons`` (see the module docstring)."""
    started = time.perf_counter()
    lessons = read_lessons(project)
    names = select(lessons, options.lessons)
    if options.dry_run:
        manifest, warning = read_manifest(project.manifest_path)
        if warning:
            reporter.line(f"warning: {warning}")
        plan = make_plan(project, lessons, names, options.quality, manifest,
                         force=options.force, narration=options.narration_for(project),
                         constant_frame_rate=options.constant_frame_rate)
        report_plan(plan, reporter, detailed=True)
        for name in orphans(project, lessons, manifest):
            reporter.line(f"  remove      {name}: no longer in {project.lessons_file.name}")
        result = RenderResult(plan)
        result.failed = {item.lesson: item.error or "" for item in plan.invalid}
        result.seconds = time.perf_counter() - started
        return result
    with Interrupts() as interrupts:
        lock = MediaLock(project).acquire(wait=options.wait, on_wait=reporter.line)
        with lock:
            recover(project)
            manifest, warning = read_manifest(project.manifest_path)
            if warning:
                reporter.line(f"warning: {warning}")
            gone = orphans(project, lessons, manifest)
            remove_orphans(project, gone, manifest, reporter)
            graph = ModuleGraph(project)
            graph.freeze()
            plan = make_plan(project, lessons, names, options.quality, manifest,
                             force=options.force, graph=graph,
                             narration=options.narration_for(project),
                             constant_frame_rate=options.constant_frame_rate)
            report_plan(plan, reporter, detailed=options.verbose)
            result = RenderResult(plan)
            result.failed = {item.lesson: item.error or "" for item in plan.invalid}
            if plan.to_render:
                families = {family for lesson in manifest["lessons"].values()
                            for item in lesson.values()
                            for family in item.get("deps", {}).get("font_families", [])}
                problems = missing_pieces(project, fonts=families) + \
                    missing_narration_pieces(options.narration_for(project), project.root)
                if problems:
                    raise SystemPiecesMissing("\n".join(problems))
                publisher = Publisher(project, lessons, manifest, graph, reporter, result,
                                      _run_dir(project), options.narration_for(project),
                                      constant_frame_rate=options.constant_frame_rate)
                publisher.run_dir.mkdir(parents=True, exist_ok=True)
                try:
                    if options.cluster is not None:
                        from collision_lessons.cluster.engine import ClusterRun

                        ClusterRun(publisher, plan, options.cluster, reporter, interrupts,
                                   verbose=options.verbose).execute()
                    else:
                        _Run(publisher, plan, options, reporter, interrupts).execute()
                finally:
                    shutil.rmtree(publisher.run_dir, ignore_errors=True)
            # Kept in step with the manifest, also after an interrupt.
            write_page(project, lessons, manifest)
            if result.rendered or gone:
                # The SCORM packages built before (collision-lessons package), kept in step too.
                from collision_lessons.scorm.packages import refresh_packages

                refresh_packages(project, lessons, manifest, reporter.line)
            graph.save()  # the analyses of the inputs recorded after each render, for next time
    result.seconds = time.perf_counter() - started
    return result
