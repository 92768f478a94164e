"""Publishing a finished lesson into ``media/``: one code path for every engine.

A render engine (the local worker pool, :mod:`collision_lessons.pipeline.render`, or a Dask
cluster, :mod:`collision_lessons.cluster.engine`) brings a lesson's files into
``media/.tmp/<run>/<lesson>.<quality>/out`` and calls :meth:`Publisher.commit`: the old quality
folder is renamed aside, the new one renamed into place (same file system, so each rename is
atomic), the old one deleted, then the manifest is rewritten atomically with the inputs *this*
machine hashes for the render. A run that dies between the two renames is repaired by the next
one (:func:`collision_lessons.pipeline.render.recover`). The caller holds the lock on
``media/`` and holds Ctrl-C back around a commit (:class:`collision_lessons.pipeline.pool.
Interrupts`).
"""

from __future__ import annotations

import datetime
import os
import shutil
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from collision_lessons.pipeline.deps import ModuleGraph
from collision_lessons.pipeline.manifest import write_json_atomic
from collision_lessons.pipeline.narration import Narration
from collision_lessons.pipeline.plan import Plan, new_inputs
from collision_lessons.pipeline.progress import Reporter
from collision_lessons.pipeline.project import OUTPUT_SUFFIXES, Project, RawLesson

__all__ = ["Publisher", "RenderResult"]

EXIT_OK, EXIT_FAILED, EXIT_INTERRUPTED = 0, 1, 130


@dataclass
class RenderResult:
    """What a render did: the plan, the lessons published and failed, time, interruption."""

    plan: Plan
    rendered: list[str] = field(default_factory=list)
    failed: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0
    interrupted: bool = False

    @property
    def exit_code(self) -> int:
        if self.interrupted:
            return EXIT_INTERRUPTED
        return EXIT_FAILED if self.failed else EXIT_OK

    def summary(self) -> str:
        parts = [f"rendered {len(self.rendered)}", f"up to date {len(self.plan.up_to_date)}",
                 f"failed {len(self.failed)}"]
        if self.interrupted:
            parts.append("interrupted")
        return ", ".join(parts) + f" in {self.seconds:.1f} s"


class Publisher:
    """Commits finished lessons and records failures (with the lock on ``media/`` held)."""

    def __init__(self, project: Project, lessons: dict[str, RawLesson],
                 manifest: dict[str, Any], graph: ModuleGraph, reporter: Reporter,
                 result: RenderResult, run_dir: Path, narration: Narration | None = None,
                 *, constant_frame_rate: bool = False) -> None:
        self.project, self.lessons, self.manifest = project, lessons, manifest
        self.graph, self.reporter, self.result, self.run_dir = graph, reporter, result, run_dir
        #: Narration (default: the project's voice, as the plan's) and frame-rate mode of this
        #: run: inputs of every render it publishes.
        self.narration = narration or Narration(voice=project.voice)
        self.constant_frame_rate = constant_frame_rate

    def work_dir(self, lesson: str, quality: str) -> Path:
        """``media/.tmp/<run>/<lesson>.<quality>``: where a lesson's render is unfinished."""
        return self.run_dir / f"{lesson}.{quality}"

    def out_dir(self, lesson: str, quality: str) -> Path:
        """The folder whose files :meth:`commit` publishes."""
        return self.work_dir(lesson, quality) / "out"

    def inputs(self, lesson: str, quality: str, deps: dict[str, Any]) -> dict[str, Any]:
        """The inputs of ``lesson``'s render with depfile ``deps``, as this machine hashes them
        (the code as it was when the render began: the graph is frozen)."""
        return new_inputs(self.project, self.lessons[lesson], quality, deps, self.graph,
                          self.narration, self.constant_frame_rate)

    def fail(self, lesson: str, error: str, details: str | None = None) -> None:
        self.result.failed[lesson] = error
        self.reporter.failed(lesson, error, details)

    def commit(self, lesson: str, quality: str, result: dict[str, Any],
               inputs: dict[str, Any] | None = None) -> None:
        """Publish the files in :meth:`out_dir` and the manifest entry (``inputs`` default to
        :meth:`inputs` of the depfile the render reported)."""
        out = self.out_dir(lesson, quality)
        final = self.project.lesson_dir(lesson, quality)
        aside = final.with_name(f".{quality}.old")
        final.parent.mkdir(parents=True, exist_ok=True)
        shutil.rmtree(aside, ignore_errors=True)
        if final.exists():
            os.rename(final, aside)
        os.rename(out, final)
        shutil.rmtree(aside, ignore_errors=True)
        if inputs is None:
            inputs = self.inputs(lesson, quality, result["deps"])
        self.manifest["lessons"].setdefault(lesson, {})[quality] = self._entry(
            lesson, quality, result, inputs)
        write_json_atomic(self.project.manifest_path, self.manifest)
        self.result.rendered.append(lesson)

    def _entry(self, lesson: str, quality: str, result: dict[str, Any],
               inputs: dict[str, Any]) -> dict[str, Any]:
        raw = self.lessons[lesson]
        folder = self.project.lesson_dir(lesson, quality)
        files = {kind: self.project.relative(folder / f"{lesson}{suffix}")
                 for kind, suffix in OUTPUT_SUFFIXES.items()}
        standard = {Path(path).name for path in files.values()}
        for name in result["files"]:
            if name not in standard:
                files[name.removeprefix(f"{lesson}.")] = self.project.relative(folder / name)
        return {
            "lesson": lesson,
            "scene": result["scene"],
            "title": raw.title,
            "description": raw.description,
            "parameters": raw.params,
            "quality": quality,
            "width": result["width"],
            "height": result["height"],
            "fps": result["fps"],
            "duration": result["duration"],
            "frames": result["frames"],
            "encoded_frames": result["encoded_frames"],
            "frame_rate_mode": result["frame_rate_mode"],
            "files": files,
            "bytes": result["bytes"],
            "sha256": result["sha256"],
            "video": result["video"],
            "poster_time": result["poster_time"],
            "audio": result.get("audio"),
            "inputs": inputs,
            "deps": result["deps"],
            "manim_version": result["manim_version"],
            "rendered_at": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
            "render_seconds": result["render_seconds"],
        }
