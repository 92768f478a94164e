"""One render worker: ``python -m collision_lessons.pipeline.worker --root R --media M --slot K``.

A worker imports Manim once (about a second) and then renders lesson after lesson in the same
process, each inside ``manim.tempconfig`` with the quality's size and rate and folders of its
own under ``media/.tmp``. It never writes outside that folder and its cache: the main process
moves finished outputs into place (:mod:`collision_lessons.pipeline.render`).

Protocol (JSON, one object a line)
-----------------------------------
stdin, from the main process: ``{"type": "render", "lesson", "quality", "table", "workdir",
"narration"}`` or ``{"type": "stop"}``; end of input also stops the worker. ``narration`` is
None (silent) or the voice's files and the speech cache
(:mod:`collision_lessons.pipeline.narration`): a scene class that takes a ``narration``
keyword gets them, and the soundtrack it ends with is muxed into the MP4 as AAC, with a
transcript beside it (:mod:`collision_lessons.pipeline.audio`).
Events, on the descriptor that was stdout when it started (anything else that prints to stdout
goes to stderr instead): ``ready``, ``started``, ``progress`` (video seconds drawn), ``done``
(with everything the manifest needs) and ``failed`` (one-line cause and the traceback).

The worker ignores SIGINT: on Ctrl-C the main process stops the workers itself, so that it can
leave the outputs as they were. SIGTERM (from the main process, or from the kernel when the main
process dies, even by SIGKILL: ``PR_SET_PDEATHSIG``, and a watchdog thread elsewhere) stops it
at once and deletes the work folder of the lesson it was rendering.

What it records for the depfile: see :mod:`collision_lessons.pipeline.record`. Its formulas are
cached in ``media/.cache/worker-<slot>/Tex``, each file written whole
(:mod:`collision_lessons.pipeline.tex_cache`).

Other outputs: the project's ``artefacts`` setting (:mod:`collision_lessons.pipeline.project`) names
functions ``f(scene, out_dir, stem)`` called after a render with the finished scene; the files
they write into ``out_dir`` are published with the video (the frame track,
``<lesson>.track.json``, is written this way). They are roots of the depfile too, so a change to
a writer re-renders what it wrote. A scene that asks a predict-then-watch question (its
``question`` attribute after the render) gets ``<lesson>.question.json``, checked against the
video's length (:mod:`collision_lessons.question`).
"""

from __future__ import annotations

import argparse
import contextlib
import ctypes
import importlib
import json
import os
import shutil
import signal
import sys
import threading
import time
import traceback
from collections.abc import Callable
from pathlib import Path
from typing import Any, TextIO

from collision_lessons.pipeline import tex_cache
from collision_lessons.pipeline.audio import publish_sound
from collision_lessons.pipeline.captions import srt_to_vtt
from collision_lessons.pipeline.narration import scene_narration
from collision_lessons.pipeline.plan import sha256_file
from collision_lessons.pipeline.poster import PosterPicker, frame_at, save_png
from collision_lessons.pipeline.project import (
    OUTPUT_SUFFIXES,
    QUALITIES,
    Project,
    lesson_toml,
    load_lessons_with,
    load_project,
    resolve,
    scene_modules,
)
from collision_lessons.pipeline.record import Recorder, font_file, tex_files
from collision_lessons.pipeline.webready import faststart, probe, problems
from collision_lessons.question import QUESTION_SUFFIX, write_question

__all__ = ["ENCODER_PRESET", "describe_error", "main"]

#: Seconds between two progress events of one lesson.
PROGRESS_INTERVAL_S = 0.5
#: Mode of every published file.
PUBLISHED_MODE = 0o644
#: Longest one-line cause reported for a failure.
MAX_CAUSE = 400
#: x264's speed preset. Manim sets only crf 23, which leaves x264 at its "medium" preset, and
#: encoding is the largest stage of a render: "veryfast" at the same crf renders faster and
#: writes a smaller file (docs/BENCHMARKS.md, section 2, "Encoder speed presets").
ENCODER_PRESET = "veryfast"


def _tex_cause(message: str) -> str | None:
    """The first error of the TeX log a Manim TeX error names, with its line."""
    marker = "the log file: "
    if marker not in message:
        return None
    log = Path(message.split(marker, 1)[1].strip())
    try:
        lines = log.read_text(encoding="utf-8", errors="replace").splitlines()
    except OSError:
        return None
    for i, line in enumerate(lines):
        if line.startswith("! "):
            after = [ln.strip() for ln in lines[i + 1:i + 8] if ln.strip()]
            context = next((ln for ln in after if not ln.startswith("l.")), "")
            where = next((ln.split(" ", 1)[0] for ln in after if ln.startswith("l.")), "")
            detail = ", ".join(part for part in (context, where) if part)
            return f"LaTeX error: {line[2:].strip()}" + (f" ({detail})" if detail else "")
    return None


def describe_error(error: BaseException, project_root: Path | None = None) -> str:
    """One readable line: the cause, and where in the project's code it was raised."""
    text = str(error).strip().splitlines()
    first = text[0] if text else ""
    if type(error).__name__ == "LessonError":
        return first  # it already names the lesson, the scene, the parameter and the range
    cause = (_tex_cause(str(error)) if isinstance(error, ValueError) else None) or (
        f"{type(error).__name__}: {first}".rstrip(": "))
    where = ""
    if project_root is not None:
        root = str(project_root) + os.sep
        for frame in reversed(traceback.extract_tb(error.__traceback__)):
            if frame.filename.startswith(root) and "/collision_lessons/" not in frame.filename:
                where = f" ({os.path.relpath(frame.filename, project_root)}:{frame.lineno})"
                break
    line = cause + where
    return line if len(line) <= MAX_CAUSE else line[: MAX_CAUSE - 3] + "..."


class Worker:
    """Renders the tasks it is sent, one at a time, and reports on ``events``."""

    def __init__(self, project: Project, slot: int, events: TextIO, verbose: bool) -> None:
        self.project, self.slot, self.events, self.verbose = project, slot, events, verbose
        self.recorder = Recorder(project)
        started = time.perf_counter()
        import manim

        self.manim_version = manim.__version__
        tex_cache.install()  # before the recorder's hook, which then sees every formula
        self.recorder.install_manim_hooks()
        self.loader: Callable[..., dict[str, Any]] = resolve(project.loader)
        self.scenes = scene_modules(project)
        self.artefacts: list[Callable[..., Any]] = [resolve(spec) for spec in project.artefacts]
        self.send("ready", pid=os.getpid(), manim=self.manim_version,
                  startup_s=time.perf_counter() - started)

    def send(self, kind: str, **fields: Any) -> None:
        self.events.write(json.dumps({"type": kind, **fields}) + "\n")
        self.events.flush()

    def run(self, tasks: TextIO) -> None:
        for line in tasks:
            task = json.loads(line)
            if task.get("type") != "render":
                break
            name = task["lesson"]
            self.send("started", lesson=name, quality=task["quality"])
            started = time.perf_counter()
            workdir = Path(task["workdir"])
            try:
                result = self.render(name, task["quality"], task["table"], workdir,
                                     task.get("narration"),
                                     constant_frame_rate=task.get("constant_frame_rate", False))
            except (SystemExit, KeyboardInterrupt):
                # Stopped (SIGTERM: by the main process, or because it died): no half files.
                shutil.rmtree(workdir, ignore_errors=True)
                raise
            except Exception as error:
                self.send("failed", lesson=name, quality=task["quality"],
                          error=describe_error(error, self.project.root),
                          traceback=traceback.format_exc())
                continue
            result["render_seconds"] = round(time.perf_counter() - started, 3)
            self.send("done", lesson=name, quality=task["quality"], result=result)

    def render(self, name: str, quality: str, table: dict[str, Any], workdir: Path,
               narration: dict[str, Any] | None = None, *,
               constant_frame_rate: bool = False) -> dict[str, Any]:
        from manim import tempconfig

        from collision_lessons.pipeline.encoder import holding_frames

        q = QUALITIES[quality]
        out, manim_dir = workdir / "out", workdir / "manim"
        out.mkdir(parents=True, exist_ok=True)
        lesson_file = workdir / "lesson.toml"
        lesson_file.write_text(lesson_toml(name, table), encoding="utf-8")
        lesson = load_lessons_with(self.project, lesson_file)[name]
        if lesson.scene not in self.scenes:
            raise LookupError(f"unknown scene {lesson.scene!r}; known scenes: "
                              f"{', '.join(self.scenes)}")
        cache = self.project.cache_dir / f"worker-{self.slot}"
        settings = {
            "pixel_width": q.width,
            "pixel_height": q.height,
            "frame_rate": q.fps,
            "media_dir": str(manim_dir),
            "video_dir": str(manim_dir / "video"),
            "partial_movie_dir": str(manim_dir / "partial"),
            "images_dir": str(manim_dir / "images"),
            "tex_dir": str(cache / "Tex"),
            "text_dir": str(cache / "texts"),
            "output_file": name,
            "format": "mp4",
            "video_encoder_options": {"preset": ENCODER_PRESET},
            # The pipeline's own hashes decide what to render; Manim's segment cache would
            # only cost the hashing of every mobject of every play.
            "disable_caching": True,
            "progress_bar": "none",
            "verbosity": "INFO" if self.verbose else "WARNING",
            "preview": False,
            "save_sections": False,
            "log_to_file": False,
        }
        picker = PosterPicker()
        with self.recorder.lesson():
            module = importlib.import_module(self.scenes[lesson.scene])
            cls = getattr(module, lesson.scene)
            frames = contextlib.nullcontext() if constant_frame_rate else holding_frames()
            with tempconfig(settings), frames:
                scene = cls(lesson=lesson, **scene_narration(cls, narration))
                self._watch_frames(scene, name, picker)
                scene.render()
            movie = Path(scene.renderer.file_writer.movie_file_path)
        result = self._publish(scene, cls, lesson, name, movie, out, picker)
        result["frame_rate_mode"] = "constant" if constant_frame_rate else "variable"
        shutil.rmtree(manim_dir, ignore_errors=True)  # partial movies: only out/ is published
        return result

    def _watch_frames(self, scene: Any, name: str, picker: PosterPicker) -> None:
        renderer = scene.renderer
        original = renderer.add_frame
        last = [0.0]

        def add_frame(frame: Any, num_frames: int = 1) -> None:
            original(frame, num_frames)
            if renderer.skip_animations:
                return
            held = num_frames / renderer.camera.frame_rate
            picker.offer(frame, renderer.time - held, held)
            now = time.monotonic()
            if now - last[0] >= PROGRESS_INTERVAL_S:
                last[0] = now
                self.send("progress", lesson=name, video_s=round(renderer.time, 3))

        renderer.add_frame = add_frame

    def _publish(self, scene: Any, cls: type, lesson: Any, name: str, movie: Path, out: Path,
                 picker: PosterPicker) -> dict[str, Any]:
        if not movie.is_file():
            raise RuntimeError(f"the scene wrote no video (no animation played?): {movie}")
        files = {kind: out / f"{name}{suffix}" for kind, suffix in OUTPUT_SUFFIXES.items()}
        frames = getattr(scene, "frames", None)  # the scene's own count, when it keeps one
        fps = float(scene.renderer.camera.frame_rate)  # nominal: a still lasts many periods
        faststart(movie, files["video"], frames if isinstance(frames, int) else None)
        # The scene's soundtrack, if it has one, goes in after the video exists (audio.py).
        sound = publish_sound(scene, files["video"], out, name, lesson.title)
        srt = movie.with_suffix(".srt")
        srt_text = srt.read_text(encoding="utf-8") if srt.is_file() else ""
        files["srt"].write_text(srt_text, encoding="utf-8")
        files["vtt"].write_text(srt_to_vtt(srt_text), encoding="utf-8")
        info = probe(files["video"])
        issues = problems(info)
        if issues:
            raise RuntimeError("the video is not web-ready: " + "; ".join(issues))
        designated = getattr(scene, "poster_time", None)
        if isinstance(designated, int | float) and not isinstance(designated, bool):
            poster_time = float(designated)
            frame = frame_at(files["video"], poster_time)
        elif picker.best is not None:
            poster_time, frame = picker.best_time, picker.best
        else:
            poster_time = info.duration / 2
            frame = frame_at(files["video"], poster_time)
        save_png(frame, files["poster"])
        for write in self.artefacts:
            write(scene, out, name)
        # The predict-then-watch question, checked against the finished video's length.
        asked = getattr(scene, "question", None)
        if asked is not None:
            write_question(out / f"{name}{QUESTION_SUFFIX}", asked, info.duration)
        recorder = self.recorder
        # What the render starts from: the scene class, the classes of the lesson and of its
        # parameters (their methods may be called), the loader that built them, and the
        # writers of the other outputs.
        owners: list[Any] = [cls, type(lesson), type(getattr(scene, "params", lesson.params)),
                             self.loader, *self.artefacts]
        roots = [(owner.__module__, owner.__qualname__.split(".")[0]) for owner in owners]
        published = {p.name: p for p in sorted(out.iterdir()) if p.is_file()}
        for path in published.values():
            path.chmod(PUBLISHED_MODE)  # whatever wrote it, a web server must be able to read it
        return {
            "scene": lesson.scene,
            "width": info.width,
            "height": info.height,
            "fps": fps,
            "duration": info.duration,
            "frames": round(info.duration * fps),  # frame periods: the scene's own frames
            "encoded_frames": info.frames,  # pictures in the file (each still one once)
            "video": {"codec": info.codec, "pix_fmt": info.pix_fmt, "profile": info.profile,
                      "faststart": info.faststart, "audio": list(info.audio)},
            "sha256": {"video": sha256_file(files["video"])},
            "files": sorted(published),
            "bytes": {file: path.stat().st_size for file, path in published.items()},
            "poster_time": round(poster_time, 3),
            "audio": sound,
            "manim_version": self.manim_version,
            "deps": {
                "roots": [list(root) for root in dict.fromkeys(roots)
                          if self.project.is_project_module(root[0])],
                "imported": sorted(recorder.imported),
                "font_families": sorted(recorder.fonts),
                "data": sorted(recorder.data),
                "system": {
                    "fonts": sorted({f for f in map(font_file, recorder.fonts) if f}),
                    "tex": tex_files(recorder.tex_compilers),
                    "voice": [] if sound is None else sound["voice_files"],
                },
            },
        }


#: Seconds between two checks that the main process is still there.
PARENT_CHECK_S = 1.0


def _stop(signum: int, frame: Any) -> None:
    """SIGTERM: unwind (the current lesson's work folder is deleted on the way out)."""
    raise SystemExit(128 + signum)


def _die_with_parent(parent: int) -> None:
    """Stop soon after the main process dies, even by SIGKILL: on Linux the kernel sends
    SIGTERM (``PR_SET_PDEATHSIG``); everywhere a watchdog thread sees the parent change."""
    if sys.platform.startswith("linux"):
        try:
            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(PR_SET_PDEATHSIG, signal.SIGTERM)
        except (OSError, AttributeError):
            pass  # the watchdog still works
    if os.getppid() != parent:  # it died before the request took effect
        os.kill(os.getpid(), signal.SIGTERM)

    def watch() -> None:
        while os.getppid() == parent:
            time.sleep(PARENT_CHECK_S)
        os.kill(os.getpid(), signal.SIGTERM)

    threading.Thread(target=watch, name="parent-watchdog", daemon=True).start()


#: prctl option: the signal the process gets when its parent dies (linux/prctl.h).
PR_SET_PDEATHSIG = 1


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m collision_lessons.pipeline.worker")
    parser.add_argument("--root", required=True)
    parser.add_argument("--media", required=True)
    parser.add_argument("--slot", type=int, default=0)
    parser.add_argument("--verbose", action="store_true")
    args = parser.parse_args(argv)
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _stop)
    _die_with_parent(os.getppid())
    events = os.fdopen(os.dup(1), "w", encoding="utf-8", buffering=1)
    os.dup2(2, 1)
    project = load_project(args.root, args.media)
    worker = Worker(project, args.slot, events, args.verbose)
    worker.run(sys.stdin)
    return 0


if __name__ == "__main__":
    sys.exit(main())
