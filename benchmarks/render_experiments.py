"""Section 2, one lesson in depth: the per-stage profile and the experiments on it."""

from __future__ import annotations

import math
import tempfile
from pathlib import Path
from typing import Any

from benchmarks.render_runs import ProjectCopy
from benchmarks.report import Section, Table, fmt_bytes, fmt_ratio, fmt_time

__all__ = ["PRESETS", "PROFILE_LESSON", "experiments", "profile_tables"]

#: The lesson profiled: it has the most kinds of work (LaTeX, text, a bouncing ball).
PROFILE_LESSON = "rebound-height-derivation"
#: x264 speed presets tried: the pipeline's (veryfast), faster, and x264's default that Manim
#: leaves it at (medium).
PRESETS = ("ultrafast", "veryfast", "medium")
#: Frames cycled for the encode bound with real pictures.
CONTENT_FRAMES = 60


def _lesson(copy: ProjectCopy, quality: str) -> str | None:
    entries = copy.entries(quality)
    if PROFILE_LESSON in entries:
        return PROFILE_LESSON
    return next(iter(sorted(entries)), None)


def profile_tables(copy: ProjectCopy, quality: str, section: Section,
                   figures: Path) -> dict[str, Any]:
    from benchmarks.encode_bound import conversion_cost, encode_only, sample_frames

    lesson = _lesson(copy, quality)
    if lesson is None:
        section.notes.append("Per-stage profile: not measured in this run: no lesson rendered.")
        return {}
    keep = Path(tempfile.mkdtemp(prefix="probe-video-")) / "baseline.mp4"
    probe, run = copy.probe(lesson, quality, "--keep", str(keep))
    if probe is None:
        section.notes.append(f"Per-stage profile: not measured in this run: the probe failed "
                             f"({run.tail()}).")
        return {}
    w, h, fps = probe["width"], probe["height"], probe["fps"]
    content = sample_frames(keep, CONTENT_FRAMES)
    pictures = probe.get("encoded_frames", probe["frames"])  # what the render encoded
    blank = encode_only(w, h, fps, pictures,
                        background=tuple(int(c) for c in content[0][0, 0]))  # type: ignore[arg-type]
    real = encode_only(w, h, fps, pictures, content=content)
    conv = conversion_cost(w, h)
    wall = probe["wall_seconds"]
    table = Table(f"Where the time goes: {lesson} at {quality} ({probe['frames']} frames, "
                  f"{pictures} pictures encoded, {probe['duration']:.1f} s of video), one "
                  "process, cold LaTeX cache",
                  ["stage", "seconds", "share of the process's wall time", "calls"])
    stages = sorted(probe["stages"].items(), key=lambda kv: kv[1], reverse=True)
    for name, seconds in stages:
        table.add(name, f"{seconds:.2f}", f"{100 * seconds / wall:.0f}%",
                  probe["calls"].get(name, "–"))
    table.add("process wall time (all of the above; the encoder thread overlaps)",
              f"{wall:.2f}", "100%", "–")
    table.add("CPU time of the render (both cores)", f"{probe['render_cpu_seconds']:.2f}",
              f"{100 * probe['render_cpu_seconds'] / wall:.0f}%", "–")
    table.notes.append(
        f"Largest stage: {stages[0][0]} ({stages[0][1]:.1f} s). "
        f"Mobjects drawn per frame: {probe['mobjects_drawn_per_frame']:.0f}. Encode-only bound "
        f"for these {pictures} pictures: {fmt_time(blank['seconds'])} with the background colour, "
        f"{fmt_time(real['seconds'])} with {CONTENT_FRAMES} of the lesson's own frames cycled. "
        f"Before x264 sees a frame, wrapping the RGBA array costs "
        f"{1e3 * conv['wrap_per_frame']:.1f} ms and swscale's RGBA -> yuv420p conversion "
        f"{1e3 * conv['convert_per_frame']:.1f} ms ({w}x{h}).")
    section.tables.append(table)
    try:
        from benchmarks.plots import bar_chart

        path = bar_chart([n for n, _ in stages], [s for _, s in stages],
                         figures / "render_stages.png",
                         title=f"{lesson} at {quality}: seconds per stage",
                         xlabel="seconds (the encoder thread runs beside the others)")
        section.figures.append((f"Per-stage profile of {lesson} at {quality}", str(path)))
    except ImportError:
        pass
    return {"lesson": lesson, "probe": probe, "bound_blank": blank, "bound_content": real,
            "conversion": conv, "video": str(keep)}


def experiments(copy: ProjectCopy, quality: str, section: Section,
                profile: dict[str, Any]) -> dict[str, Any]:
    from benchmarks.encode_bound import encode_only

    out: dict[str, Any] = {}
    if not profile:
        return out
    lesson, base = profile["lesson"], profile["probe"]
    w, h, fps = base["width"], base["height"], base["fps"]
    frames = base.get("encoded_frames", base["frames"])  # pictures the render encoded
    enc = "encoding: x264 (encoder thread)"
    presets = Table(f"Encoder speed presets: {lesson} at {quality} (x264, crf 23)",
                    ["preset", "render", "encoder thread", "video size", "size vs medium",
                     "encode-only bound"])
    results: dict[str, dict[str, Any]] = {}
    for preset in PRESETS:
        probed = (base if preset == base["preset"]
                  else copy.probe(lesson, quality, "--preset", preset)[0])
        bound = encode_only(w, h, fps, frames, preset=preset)
        results[preset] = {"probe": probed, "bound": bound}
    slow = results["medium"]["probe"]
    for preset, r in results.items():
        got = r["probe"]
        if got is None:
            presets.add(preset, "failed", "", "", "", fmt_time(r["bound"]["seconds"]))
            continue
        presets.add(preset, fmt_time(got["render_seconds"]), fmt_time(got["stages"].get(enc, 0)),
                    fmt_bytes(got["bytes"]),
                    f"{got['bytes'] / slow['bytes']:.2f}" if slow is not None else "–",
                    fmt_time(r["bound"]["seconds"]))
    chosen = results.get(base["preset"], {}).get("probe")
    if chosen is not None and slow is not None and base["preset"] != "medium":
        presets.notes.append(
            f"The pipeline encodes at {base['preset']} "
            "(collision_lessons.pipeline.worker.ENCODER_PRESET); Manim alone would leave x264 at "
            f"medium: {fmt_ratio(slow['render_seconds'] / chosen['render_seconds'])} the render "
            f"time for {slow['bytes'] / chosen['bytes']:.2f}x the file size.")
        fast = results.get("ultrafast", {}).get("probe")
        if fast is not None and base["preset"] != "ultrafast":
            speed = fmt_ratio(fast["render_seconds"] / chosen["render_seconds"])
            presets.notes.append(
                f"ultrafast renders in {speed} the time of {base['preset']} but writes "
                f"{fast['bytes'] / chosen['bytes']:.2f}x the bytes, which every viewer downloads.")
    section.tables.append(presets)
    out["presets"] = results

    static_video = Path(profile["video"]).with_name("static_out.mp4")
    static, run = copy.probe(lesson, quality, "--static-out", "--keep", str(static_video))
    static_table = Table(f"Static mobjects out of the per-frame path: {lesson} at {quality}",
                         ["variant", "render", "rasterisation", "mobjects drawn per frame",
                          "frame instants differing from the baseline (largest 8x8 block "
                          "difference)"])
    raster = "rasterisation: cairo"
    static_table.add("as the scenes are (Manim redraws everything above the first moving "
                     "mobject)", fmt_time(base["render_seconds"]),
                     fmt_time(base["stages"].get(raster, math.nan)),
                     f"{base['mobjects_drawn_per_frame']:.0f}", "–")
    if static is not None:
        from collision_lessons.verify.pictures import compare_pictures

        same = compare_pictures(Path(profile["video"]), static_video, float(base["fps"]))
        compared, differ = same.frames, same.frames - same.identical
        worst = round(same.max_block_diff, 1)
        static_table.add("only animated mobjects and those with updaters redrawn",
                         fmt_time(static["render_seconds"]),
                         fmt_time(static["stages"].get(raster, math.nan)),
                         f"{static['mobjects_drawn_per_frame']:.0f}",
                         f"{differ} of {compared} ({worst})")
        out["static_out"] = {"probe": static, "compared": compared, "differ": differ,
                             "worst": worst}
        static_table.notes.append(
            f"Not adopted: it changes what is drawn ({differ} of {compared} frame instants "
            f"differ, up to {worst} on average over an 8x8 block), for a saving that is small "
            "next to encoding."
            if differ else
            "It changes no frame here; not adopted: the saving is small next to encoding.")
    else:
        static_table.notes.append(f"The variant failed: {run.tail()}")
    section.tables.append(static_table)

    processes = Table("One process per lesson against one process for all lessons (preview)",
                      ["how", "wall time"])
    names = sorted(copy.entries("preview") or copy.entries(quality))
    per_lesson = [copy.cli("render", name, "--quality", "preview", "--force", "--jobs", "1")
                  for name in names]
    together = copy.cli("render", "--quality", "preview", "--force", "--jobs", "1")
    separate = sum(r.seconds for r in per_lesson)
    processes.add(f"{len(names)} commands, one lesson each (a worker per lesson)",
                  fmt_time(separate))
    processes.add("one command, one worker renders them all", fmt_time(together.seconds))
    processes.notes.append(f"Saving of one process for all: {fmt_time(separate - together.seconds)}"
                           f" ({fmt_ratio(separate / together.seconds)}).")
    section.tables.append(processes)
    out["processes"] = {"separate": separate, "together": together.seconds,
                        "per_lesson": [r.seconds for r in per_lesson]}
    return out
