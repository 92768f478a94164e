"""What the layout check (scenes/kit/layout.py) finds in the lessons: the list to work from while
a lesson is in ``LAYOUT_PENDING``.

    python tests/layout_report.py [LESSON ...] [--changed] [--narrated]

builds each lesson (all of ``scenes/lessons.toml`` by default; ``--changed`` with its oracle's
``CHANGED`` parameters) without video, its faults recorded instead of raised, and prints each
fault once, at the first frame it is seen in; a play that cross-fades several texts into one is
one line. ``--narrated`` times the video as a narrated render does (the voice's speech, from the
speech cache: ``$COLLISION_SPEECH_CACHE``, else ``media/.cache/speech``); without it, captions
are paced for reading, as in the tests' builds.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests"), str(ROOT / "tests" / "scenes")]


def build(lesson: Any, media: Path, narration: dict[str, str] | None) -> Any:
    """The lesson's scene, built without video (tests/scene_builds.py's settings)."""
    from manim import tempconfig
    from scene_builds import LOW

    from scenes.kit.lessons import scene_modules

    cls = getattr(importlib.import_module(scene_modules()[lesson.scene]), lesson.scene)
    with tempconfig({**LOW, "media_dir": str(media), "dry_run": True}):
        scene = cls(lesson=lesson, narration=narration, skip_animations=True)
        scene.render()
    return scene


def lines(faults: Sequence[Any]) -> list[str]:
    """Each fault in a line; the texts one play fades out over one text fading in, together."""
    from scenes.kit.layout import describe

    # (before, the texts faded out for a cross-fade, after): one line each.
    out: list[tuple[str, list[str], str]] = []
    fading: dict[tuple[float, int], list[str]] = {}
    for fault in faults:
        if fault.kind == "crossfade":
            key = (fault.at_s, id(fault.second))
            if key not in fading:
                fading[key] = []
                out.append((f"{fault.at_s:7.2f} s  cross-fade {fault.edge} s: ", fading[key],
                            f" fade out over {describe(fault.second)} fading in"))
            fading[key].append(describe(fault.first))
            continue
        if fault.kind == "edge":
            what = f"{describe(fault.first)} leaves the frame ({fault.edge}): {fault.detail}"
        elif fault.kind == "size":
            what = f"{describe(fault.first)} is too small: {fault.detail}"
        elif fault.kind == "body":
            what = f"{describe(fault.first)} covers a drawn body: {fault.detail}"
        else:
            what = f"{describe(fault.first)} overlaps {describe(fault.second)}: {fault.detail}"
        out.append((f"{fault.at_s:7.2f} s  {what}", [], ""))
    return [before + ", ".join(texts) + after for before, texts, after in out]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("lessons", nargs="*", metavar="LESSON")
    parser.add_argument("--changed", action="store_true",
                        help="the oracles' CHANGED parameters instead of the lessons file's")
    parser.add_argument("--narrated", action="store_true",
                        help="time the video as a narrated render does")
    args = parser.parse_args(argv)

    from scene_support import changed_lessons_file

    import scenes.kit.layout as layout
    from scenes.kit.lessons import load_lessons

    with tempfile.TemporaryDirectory(prefix="layout-report-") as folder:
        lessons = load_lessons(changed_lessons_file(Path(folder)) if args.changed else None)
        pending = layout.LAYOUT_PENDING
        # Every lesson's faults recorded, none raised: the whole list, not the first fault.
        layout.LAYOUT_PENDING = frozenset(lessons)
        narration = None
        if args.narrated:
            from collision_lessons.pipeline import narration as voices

            voice = voices.resolve_voice(voices.DEFAULT_VOICE)
            cache = os.environ.get(voices.CACHE_ENV, str(ROOT / "media" / ".cache" / "speech"))
            narration = {"model": str(voice.model), "config": str(voice.config),
                         "cache": cache}
        for name in args.lessons or list(lessons):
            scene = build(lessons[name], Path(folder) / "media", narration)
            found = scene.layout_violations
            print(f"{name}: {len(found)} fault(s) in {scene.video_duration:.1f} s of video"
                  + (" (in LAYOUT_PENDING)" if name in pending else ""))
            for line in lines(found):
                print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
