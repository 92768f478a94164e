"""Which project functions each lesson really calls: a run-time trace to check the depfile by.

``python trace_calls.py ROOT OUT.json`` (with ROOT first on ``sys.path``) constructs every lesson
of the project at ROOT with Manim's animations skipped (no frame drawn, nothing written) under a
trace hook, and writes ``{lesson: {"called": [[module, name], ...], "direct": [...]}}``:
``called`` is every function or method of the project's code that ran (a method counts as its
class, a nested function as the function that holds it), ``direct`` those of them that code of
another package called (the core functions a scene calls itself). The static depfile must
contain every one of them.
"""

from __future__ import annotations

import importlib
import json
import os
import sys
import tempfile
from pathlib import Path
from typing import Any


def module_of(root: Path, filename: str) -> str:
    return ".".join(Path(filename).relative_to(root).with_suffix("").parts).removesuffix(
        ".__init__")


def main(root: Path, out: Path) -> None:
    from manim import tempconfig

    from collision_lessons.pipeline.project import (
        lesson_toml,
        load_lessons_with,
        load_project,
        read_lessons,
        scene_modules,
    )

    project = load_project(root)
    scenes = scene_modules(project)
    prefix = str(project.root) + os.sep
    calls: dict[str, dict[str, list[list[str]]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, raw in read_lessons(project).items():
            lesson_file = Path(tmp) / f"{name}.toml"
            lesson_file.write_text(lesson_toml(name, raw.table), encoding="utf-8")
            lesson = load_lessons_with(project, lesson_file)[name]
            cls = getattr(importlib.import_module(scenes[lesson.scene]), lesson.scene)
            seen: dict[tuple[str, str], set[str]] = {}

            def trace(frame: Any, event: str, arg: Any,
                      seen: dict[tuple[str, str], set[str]] = seen) -> None:
                # A global trace function sees each Python call once and, returning None,
                # traces no line inside it: the cheapest hook that sees every call.
                if frame.f_code.co_filename.startswith(prefix):
                    caller = frame.f_back.f_code.co_filename if frame.f_back else ""
                    seen.setdefault((frame.f_code.co_filename, frame.f_code.co_qualname),
                                    set()).add(caller)

            # $TRACE_TEX_DIR: formulas already typeset (by the render being checked).
            tex_dir = os.environ.get("TRACE_TEX_DIR", f"{tmp}/Tex")
            settings = {"dry_run": True, "media_dir": tmp, "tex_dir": tex_dir,
                        "text_dir": f"{tmp}/texts", "disable_caching": True,
                        "progress_bar": "none", "verbosity": "ERROR", "pixel_width": 854,
                        "pixel_height": 480, "frame_rate": 15}
            with tempconfig(settings):
                sys.settrace(trace)
                try:
                    cls(lesson=lesson, skip_animations=True).render()
                finally:
                    sys.settrace(None)
            called, direct = set(), set()
            for (filename, qualname), callers in seen.items():
                module = module_of(project.root, filename)
                top = qualname.split(".")[0]
                if project.is_project_module(module) and not top.startswith("<"):
                    called.add((module, top))
                    package = module.split(".")[0]
                    if any(c.startswith(prefix) and module_of(project.root, c).split(".")[0]
                           != package for c in callers):
                        direct.add((module, top))
            calls[name] = {"called": sorted([m, n] for m, n in called),
                           "direct": sorted([m, n] for m, n in direct)}
    out.write_text(json.dumps(calls, indent=1), encoding="utf-8")


if __name__ == "__main__":
    main(Path(sys.argv[1]).resolve(), Path(sys.argv[2]))
