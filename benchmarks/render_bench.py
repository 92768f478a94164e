"""Section 2: the render budget, measured on real renders of every lesson.

Everything runs in a copy of the project (:mod:`benchmarks.render_runs`): the pipeline's
own ``render`` and ``verify``, the encode-only bound (:mod:`benchmarks.encode_bound`),
one lesson rendered stage by stage (:mod:`benchmarks.render_probe`), and what narration costs
(:mod:`benchmarks.narration_bench`: synthesis speed, renders with and without the voice).
"""

from __future__ import annotations

import math
import shutil
import tempfile
from pathlib import Path
from typing import Any

from benchmarks.config import BenchConfig
from benchmarks.encode_bound import encode_only, sample_frames
from benchmarks.frame_rate_bench import frame_rate_tables
from benchmarks.narration_bench import run_narration
from benchmarks.render_experiments import experiments, profile_tables
from benchmarks.render_runs import CliRun, ProjectCopy, missing_tex, video_bytes
from benchmarks.report import Section, Table, Target, fmt_bytes, fmt_ratio, fmt_time

__all__ = ["FULL_RENDER_LIMIT", "NOOP_LIMIT", "run_render_section"]

FULL_RENDER_LIMIT = 1.5
NOOP_LIMIT = 1.0
#: At 4k the bound is measured on this many frames and scaled to the lesson's count (x264's
#: cost per frame of a constant picture is constant once its look-ahead is full).
BOUND_SAMPLE_4K = 600
#: The one-formula change: a rewrite with the same bits (a product commuted), so the pipeline
#: must re-render the lessons that use it and the videos must not change.
FORMULA_EDIT = ("collision_core/bounce.py", "(h * power) * power", "(power * h) * power")


def _bound(copy: ProjectCopy, lesson: str, quality: str, frames: int) -> dict[str, Any]:
    """Encoding ``frames`` pictures of the lesson's background, one process, as the worker
    encodes them (the render's pictures: a still counts once in a variable-rate video)."""
    from collision_lessons.pipeline.project import QUALITIES

    q = QUALITIES[quality]
    w, h, fps = q.width, q.height, q.fps
    picture = sample_frames(copy.video(lesson, quality), 1)
    background = tuple(int(c) for c in picture[0][0, 0]) if picture else (0, 0, 0, 255)
    n = min(frames, BOUND_SAMPLE_4K) if quality == "4k" else frames
    out = encode_only(w, h, fps, n, background=background)  # type: ignore[arg-type]
    out["scaled_from"] = n
    out["seconds"] = out["seconds"] * frames / n
    return out


def _quality_rows(cfg: BenchConfig, copy: ProjectCopy, section: Section) -> dict[str, Any]:
    """Every lesson at every quality: one `render --force --jobs 1` per quality, then verify."""
    table = Table("Every lesson at every quality (one `render --force --jobs 1` per quality)",
                  ["lesson", "quality", "frames (pictures encoded)", "video", "render (worker)",
                   "real-time factor", "size", "encode-only bound", "render / bound",
                   "verifier: max / RMS px", "verifier"])
    data: dict[str, Any] = {}
    for quality in cfg.qualities:
        run = copy.cli("render", "--quality", quality, "--force", "--jobs", "1")
        data[quality] = {"wall": run.seconds, "ok": run.ok, "stdout": run.stdout[-4000:]}
        if not run.ok:
            section.notes.append(f"`render --quality {quality}` failed: {run.failure()}")
        entries = copy.entries(quality)
        verdicts, vrun = copy.verify(quality)
        if not vrun.ok:
            section.notes.append(f"`verify` at {quality} did not run: {vrun.failure()}")
        by_lesson = {v.get("lesson"): v for v in verdicts}
        lessons: dict[str, Any] = {}
        for name, e in sorted(entries.items()):
            pictures = int(e.get("encoded_frames", e["frames"]))
            bound = _bound(copy, name, quality, pictures)
            v = by_lesson.get(name, {})
            pos = v.get("positions") or {}
            render_s = float(e["render_seconds"])
            lessons[name] = {"entry": {k: e.get(k) for k in (
                                 "frames", "encoded_frames", "duration", "bytes", "width",
                                 "height", "fps", "render_seconds")},
                             "bound": bound, "verify": v}
            table.add(name, quality, f"{e['frames']} ({pictures})", fmt_time(float(e["duration"])),
                      fmt_time(render_s), f"{render_s / float(e['duration']):.2f}",
                      fmt_bytes(video_bytes(e)), fmt_time(bound["seconds"]),
                      fmt_ratio(render_s / bound["seconds"]),
                      f"{pos.get('max_px', math.nan):.3f} / {pos.get('rms_px', math.nan):.3f}"
                      if pos else "n/a",
                      ("pass" if v.get("ok") else "FAIL: " + "; ".join(v.get("failures", [])[:2]))
                      if v else "not run")
        data[quality]["lessons"] = lessons
    table.notes.append(
        "Render: the worker's time for the lesson (scene, encoding, faststart, poster, track), "
        "from the manifest, one worker. Real-time factor: render seconds per video second. "
        "Bound: PyAV encoding as many pictures as the render encoded (each still once) of the "
        "scene's background colour, same size, rate and settings, in one process as the "
        f"worker does (at 4k measured on {BOUND_SAMPLE_4K} pictures and scaled). Verifier: "
        "`collision-lessons verify`'s largest and RMS distance between where each ball is seen "
        "and where the track says it is.")
    section.tables.append(table)
    return data


def _full_renders(copy: ProjectCopy, quality: str, data: dict[str, Any], section: Section
                  ) -> None:
    table = Table(f"Full renders of all lessons at {quality}",
                  ["command", "wall time", "exit", "what it did"])
    runs: dict[str, CliRun] = {}
    for label, args in (
        ("--jobs 1", ("render", "--quality", quality, "--force", "--jobs", "1")),
        ("--jobs 2", ("render", "--quality", quality, "--force", "--jobs", "2")),
        ("no-op", ("render", "--quality", quality)),
    ):
        if label == "--jobs 1" and data.get(quality, {}).get("ok"):
            # The per-quality run above is exactly this command: reuse it, do not render twice.
            run = CliRun(args, data[quality]["wall"], 0, data[quality]["stdout"], "")
        else:
            run = copy.cli(*args)
        runs[label] = run
        table.add(f"`collision-lessons {' '.join(args)}`", fmt_time(run.seconds),
                  run.returncode, run.tail(2))
    before = {n: e.get("rendered_at") for n, e in copy.entries(quality).items()}
    path, old, new = FORMULA_EDIT
    if copy.edit(path, old, new):
        run = copy.cli("render", "--quality", quality)
        runs["formula"] = run
        after = copy.entries(quality)
        again = sorted(n for n, e in after.items() if e.get("rendered_at") != before.get(n))
        table.add(f"one-formula change ({path}: `{old}` -> `{new}`), then "
                  f"`render --quality {quality}`", fmt_time(run.seconds), run.returncode,
                  f"re-rendered: {', '.join(again) or 'nothing'}; {run.tail(1)}")
    else:
        table.notes.append(f"One-formula change: not measured in this run: `{old}` is not in "
                           f"{path} any more.")
    lessons = data.get(quality, {}).get("lessons", {})
    frames = sum(int(i["entry"]["frames"]) for i in lessons.values())
    video = sum(float(i["entry"]["duration"]) for i in lessons.values())
    table.notes.append(f"All lessons together: {frames:,} frames, {video:.1f} s of video at "
                       f"{quality}.")
    section.tables.append(table)
    data["full"] = {k: {"seconds": r.seconds, "returncode": r.returncode, "tail": r.tail()}
                    for k, r in runs.items()}
    bound = sum(info["bound"]["seconds"]
                for info in data.get(quality, {}).get("lessons", {}).values())
    one = runs["--jobs 1"].seconds
    if bound > 0:
        # One worker against one encoding process: the bound is measured the way the render
        # runs (a 2-worker render against a 1-process bound would beat its own bound).
        section.targets.append(Target(
            f"full render of all lessons at {quality} within {FULL_RENDER_LIMIT:g}x of the "
            "encode-only bound, both in one process", f"{fmt_time(one)} (`--jobs 1`)",
            f"{fmt_time(bound)} (sum over lessons, one process)", one / bound,
            FULL_RENDER_LIMIT,
            f"--jobs 2: {fmt_time(runs['--jobs 2'].seconds)} "
            f"({fmt_ratio(one / runs['--jobs 2'].seconds)} faster than --jobs 1); see the "
            "stage profile for where the rest goes."))
    section.tables.append(_noop_breakdown(copy, quality))
    noop = runs["no-op"]
    section.targets.append(Target(
        "no-op render within 1 s", fmt_time(noop.seconds), f"{NOOP_LIMIT:g} s",
        noop.seconds / NOOP_LIMIT, 1.0,
        "up to date" if "up to date" in noop.stdout else f"output: {noop.tail(2)}"))


def _noop_breakdown(copy: ProjectCopy, quality: str) -> Table:
    """Where a no-op render's second goes: interpreter start, imports, and the plan itself."""
    bare = min(copy.python("-c", "pass").seconds for _ in range(3))
    runs = [copy.cli("render", "--quality", quality) for _ in range(3)]
    traced = copy.python("-X", "importtime", "-m", "collision_lessons", "--root", str(copy.root),
                         "render", "--quality", quality)
    imports: dict[str, float] = {}
    for line in traced.stderr.splitlines():
        # "import time: self [us] | cumulative | imported package"; top level has no indent.
        parts = line.split("|")
        if len(parts) == 3 and parts[2].strip() and not parts[2].startswith("  "):
            name = parts[2].strip()
            try:
                imports[name] = imports.get(name, 0.0) + float(parts[1]) / 1e6
            except ValueError:
                continue
    total_imports = sum(imports.values())
    best = min(r.seconds for r in runs)
    # What reading the lessons from source saves: the same check by importing the scenes.
    loaded = min(copy.python("-c", "from scenes.kit.lessons import load_lessons; "
                                   "load_lessons()").seconds for _ in range(3))
    imported = min(copy.python("-c", "import importlib; from scenes.kit.lessons import "
                                     "scene_modules; [importlib.import_module(m) for m in "
                                     "set(scene_modules().values())]").seconds
                   for _ in range(3))
    table = Table(f"A no-op `render --quality {quality}`: where its time goes (best of 3)",
                  ["part", "seconds"])
    table.add("the whole command", f"{best:.3f}")
    table.add("starting Python (`python -c pass`)", f"{bare:.3f}")
    table.add("imports (python -X importtime, all top-level modules)", f"{total_imports:.3f}")
    table.add("the rest: lock, reading the manifest, hashing the inputs, the plan, the page",
              f"{best - bare - total_imports:.3f}")
    table.add("checking every lesson from source, alone (`load_lessons()`, its own process)",
              f"{loaded:.3f}")
    table.add("importing every scene module instead, alone (its own process, Manim with it)",
              f"{imported:.3f}")
    top = sorted(imports.items(), key=lambda kv: kv[1], reverse=True)[:5]
    table.notes.append("Largest imports: " + ", ".join(f"{n} {s:.3f} s" for n, s in top) + ".")
    return table


def run_render_section(cfg: BenchConfig, figures: Path) -> Section:
    section = Section("render", "2. The render budget")
    section.not_measured = missing_tex()
    if section.not_measured:
        return section
    folder = Path(tempfile.mkdtemp(prefix="bench-render-"))
    try:
        copy = ProjectCopy(folder)
        section.intro.append(
            f"All renders ran in a copy of the project ({copy.root}, deleted afterwards) with "
            "its own media/, so the real tree was never touched.")
        data = _quality_rows(cfg, copy, section)
        target_quality = "1080p" if "1080p" in cfg.qualities else cfg.qualities[0]
        _full_renders(copy, target_quality, data, section)
        data["narration"] = run_narration(copy, cfg.qualities[0], section)
        profile = profile_tables(copy, target_quality, section, figures)
        data["profile"] = profile
        if cfg.render_experiments:
            data["experiments"] = experiments(copy, target_quality, section, profile)
        else:
            section.notes.append("Experiments (encoder presets, static mobjects, one process "
                                 "per lesson): not measured in this run: the quick preset "
                                 "skips them.")
        # Last: it leaves the copy's renders at constant frame rate.
        data["frame_rate"] = frame_rate_tables(copy, target_quality, section, data)
        section.data = data
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    return section
