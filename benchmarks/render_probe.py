"""Render one lesson in this process with a timer on every stage; print the stages as JSON.

``python -m benchmarks.render_probe LESSON --quality 1080p [--preset P] [--static-out]``

Run in a fresh process (the benchmark starts it in a copy of the project), so the first stage,
imports, is what a worker pays. Stages are timed by wrapping Manim's own functions:

- imports: ``import manim``, then the project's lesson loader and the scene's module;
- LaTeX: ``compile_tex`` (latex) and ``convert_to_svg`` (dvisvgm), cold (empty TeX cache);
- text: Pango's ``Text._text2svg`` / ``MarkupText._text2svg``;
- rasterisation: ``CairoRenderer.update_frame`` (cairo draws the mobjects into the frame);
- hand-off: ``SceneFileWriter.write_frame`` (queueing a frame; it waits when the encoder lags);
- encoding: ``VideoSegmentEncoder.write_frame`` and ``finish`` (RGBA -> yuv420p and x264), in
  Manim's encoder thread, so it overlaps the stages above on a second core;
- concatenation: ``SceneFileWriter.combine_files`` (partial movies -> one MP4, no re-encode);
- animations and updaters: ``Scene.update_to_time`` (interpolating animations, running the
  updaters that sample the core's trajectory), once per drawn frame;
- waiting for the encoder: ``SceneFileWriter._join_job`` (the main thread blocks until an
  encoder thread has finished a segment);
- construction: the rest of ``scene.render()`` on the main thread (building mobjects, SVG
  parsing, the scene's own code);
- faststart: the pipeline's remux that moves the ``moov`` atom to the front.

Each still is encoded once, as the pipeline renders (:mod:`collision_lessons.pipeline.encoder`).
``--preset`` sets x264's speed preset (default: the pipeline's ``ENCODER_PRESET``; Manim itself
passes only crf 23, which leaves x264 at medium);
``--static-out`` makes Manim treat only animated mobjects and mobjects with updaters as moving,
so every other mobject is drawn once into the static background instead of on every frame.
"""

from __future__ import annotations

import time

_STARTED = time.perf_counter()

import argparse  # noqa: E402  (the start time must come first)
import functools  # noqa: E402
import importlib  # noqa: E402
import json  # noqa: E402
import shutil  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import threading  # noqa: E402
from collections import defaultdict  # noqa: E402
from pathlib import Path  # noqa: E402
from typing import Any  # noqa: E402

__all__ = ["main"]



class Stages:
    """Seconds and calls per stage; thread-safe (the encoder runs in its own thread)."""

    def __init__(self) -> None:
        self.seconds: dict[str, float] = defaultdict(float)
        self.calls: dict[str, int] = defaultdict(int)
        self._lock = threading.Lock()

    def wrap(self, owner: Any, name: str, stage: str) -> None:
        original = getattr(owner, name)

        @functools.wraps(original)
        def timed(*args: Any, **kwargs: Any) -> Any:
            start = time.perf_counter()
            try:
                return original(*args, **kwargs)
            finally:
                elapsed = time.perf_counter() - start
                with self._lock:
                    self.seconds[stage] += elapsed
                    self.calls[stage] += 1

        setattr(owner, name, timed)


def _static_out(scene_cls: Any) -> None:
    """Make only animated mobjects and those with updaters 'moving'."""
    original = scene_cls.get_moving_mobjects

    def get_moving_mobjects(self: Any, *animations: Any) -> list[Any]:
        default = original(self, *animations)
        animated: set[int] = set()
        for anim in animations:
            animated.update(id(m) for m in anim.mobject.get_family())
        moving = [m for m in self.mobjects
                  if any(id(f) in animated or f.updaters for f in m.get_family())]
        return moving if len(moving) < len(default) else default

    scene_cls.get_moving_mobjects = get_moving_mobjects


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.render_probe")
    parser.add_argument("lesson")
    from collision_lessons.pipeline.project import DEFAULT_QUALITY, QUALITIES

    parser.add_argument("--quality", default=DEFAULT_QUALITY, choices=sorted(QUALITIES))
    parser.add_argument("--preset", default=None, help="x264 preset (default: the pipeline's)")
    parser.add_argument("--static-out", action="store_true")
    parser.add_argument("--keep", type=Path, default=None, help="copy the MP4 here")
    args = parser.parse_args(argv)
    stages = Stages()
    t0 = time.perf_counter()
    import manim
    from manim import tempconfig
    from manim.renderer.cairo_renderer import CairoRenderer
    from manim.scene import scene_file_writer
    from manim.utils import tex_file_writing

    stages.seconds["imports: manim"] = time.perf_counter() - t0 + (t0 - _STARTED)
    t0 = time.perf_counter()
    from collision_lessons.pipeline.encoder import HoldingSegmentEncoder, holding_frames
    from collision_lessons.pipeline.worker import ENCODER_PRESET
    from scenes.kit.lessons import load_lessons, scene_modules

    lesson = load_lessons()[args.lesson]
    module = importlib.import_module(scene_modules()[lesson.scene])
    scene_cls = getattr(module, lesson.scene)
    stages.seconds["imports: project and scene"] = time.perf_counter() - t0

    stages.wrap(tex_file_writing, "compile_tex", "LaTeX: latex")
    stages.wrap(tex_file_writing, "convert_to_svg", "LaTeX: dvisvgm")
    from manim.mobject.text import text_mobject

    stages.wrap(text_mobject.Text, "_text2svg", "text: Pango")
    stages.wrap(text_mobject.MarkupText, "_text2svg", "text: Pango")
    stages.wrap(CairoRenderer, "update_frame", "rasterisation: cairo")
    stages.wrap(scene_file_writer.SceneFileWriter, "write_frame", "hand-off to the encoder")
    stages.wrap(HoldingSegmentEncoder, "write_frame", "encoding: x264 (encoder thread)")
    stages.wrap(HoldingSegmentEncoder, "finish", "encoding: x264 (encoder thread)")
    stages.wrap(scene_file_writer.SceneFileWriter, "combine_files", "concatenation")
    stages.wrap(scene_file_writer.SceneFileWriter, "_join_job", "waiting for the encoder")
    from manim.scene.scene import Scene

    stages.wrap(Scene, "update_to_time", "animations and updaters (per frame)")
    if args.static_out:
        _static_out(scene_cls)
    drawn = {"frames": 0, "mobjects": 0}
    original_update = CairoRenderer.update_frame

    def counting_update(self: Any, scene: Any, mobjects: Any = None, *a: Any, **k: Any) -> Any:
        if mobjects is not None:
            drawn["frames"] += 1
            drawn["mobjects"] += sum(len(m.get_family()) for m in mobjects)
        return original_update(self, scene, mobjects, *a, **k)

    CairoRenderer.update_frame = counting_update  # type: ignore[method-assign]
    quality = QUALITIES[args.quality]
    width, height, fps = quality.width, quality.height, quality.fps
    work = Path(tempfile.mkdtemp(prefix="probe-"))
    settings: dict[str, Any] = {
        "pixel_width": width, "pixel_height": height, "frame_rate": fps,
        "media_dir": str(work / "manim"), "video_dir": str(work / "manim" / "video"),
        "partial_movie_dir": str(work / "manim" / "partial"),
        "images_dir": str(work / "manim" / "images"), "tex_dir": str(work / "Tex"),
        "text_dir": str(work / "texts"), "output_file": args.lesson, "format": "mp4",
        "disable_caching": True, "progress_bar": "none", "verbosity": "WARNING",
        "preview": False, "save_sections": False, "log_to_file": False,
    }
    settings["video_encoder_options"] = {"preset": args.preset or ENCODER_PRESET}
    t0 = time.perf_counter()
    cpu0 = time.process_time()
    with tempconfig(settings), holding_frames():
        scene = scene_cls(lesson=lesson)
        scene.render()
    render_seconds = time.perf_counter() - t0
    render_cpu = time.process_time() - cpu0
    movie = Path(scene.renderer.file_writer.movie_file_path)
    out = work / f"{args.lesson}.mp4"
    t0 = time.perf_counter()
    from collision_lessons.pipeline.webready import faststart

    faststart(movie, out, getattr(scene, "frames", None))
    stages.seconds["faststart remux"] = time.perf_counter() - t0
    import av

    with av.open(str(out)) as container:
        stream = container.streams.video[0]
        encoded = stream.frames
        duration = float(container.duration or 0) / 1e6
    main_thread = sum(v for k, v in stages.seconds.items()
                      if k.startswith(("LaTeX", "text", "rasterisation", "hand-off",
                                       "concatenation", "waiting", "animations")))
    stages.seconds["construction (mobjects, SVG, the rest)"] = render_seconds - main_thread
    result = {
        "lesson": args.lesson, "quality": args.quality, "width": width, "height": height,
        "fps": fps, "frames": round(duration * fps), "encoded_frames": encoded,
        "duration": duration,
        "bytes": out.stat().st_size,
        "preset": args.preset or ENCODER_PRESET,
        "static_out": args.static_out, "render_seconds": render_seconds,
        "render_cpu_seconds": render_cpu,
        "wall_seconds": time.perf_counter() - _STARTED,
        "stages": dict(stages.seconds), "calls": dict(stages.calls),
        "mobjects_drawn_per_frame": drawn["mobjects"] / max(drawn["frames"], 1),
        "manim": manim.__version__,
    }
    if args.keep:
        args.keep.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(out, args.keep)
    shutil.rmtree(work, ignore_errors=True)
    sys.stdout.write(json.dumps(result) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
