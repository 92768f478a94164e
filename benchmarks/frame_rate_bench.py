"""Section 2, stills and frame rate: the default render against ``--constant-frame-rate``.

All in the same copy and the same run, every render ``--force --jobs 1`` over all lessons:

* the default render at the target quality (each still encoded once, 30 fps at 1080p), taken
  from the per-quality row;
* the same quality with ``--constant-frame-rate`` (every frame encoded): the speed of encoding
  stills once, and the pictures compared at every frame instant
  (:func:`collision_lessons.verify.pictures.compare_pictures`);
* at 1080p, ``1080p60`` both ways: constant rate at 60 fps is the reference of the speed and
  size targets, and the pair shows what 60 fps buys in timed collisions.

Each render is verified; the tables say which collisions each frame rate times to its frame.
"""

from __future__ import annotations

import math
import shutil
import tempfile
from pathlib import Path
from typing import Any

from benchmarks.render_runs import CliRun, ProjectCopy, video_bytes
from benchmarks.report import Section, Table, Target, fmt_bytes, fmt_ratio, fmt_time

__all__ = ["REFERENCE_60", "SPEEDUP", "frame_rate_tables"]

#: The default render must be this many times faster than constant rate at 60 fps.
SPEEDUP = 3.0
#: The 60 fps quality a target quality is compared with (only 1080p has one).
REFERENCE_60 = {"1080p": "1080p60"}


def _render(copy: ProjectCopy, quality: str, constant: bool, data: dict[str, Any]
            ) -> dict[str, Any]:
    """``render --force --jobs 1`` at ``quality`` (or reuse the per-quality row's run), then
    verify; the videos are copied aside before the next render replaces them."""
    args = ["render", "--quality", quality, "--force", "--jobs", "1"]
    if constant:
        args.append("--constant-frame-rate")
    row = data.get(quality, {})
    if not constant and row.get("ok"):
        run = CliRun(tuple(args), row["wall"], 0, row["stdout"], "")
        verdicts = [info["verify"] for info in row.get("lessons", {}).values()
                    if info.get("verify")]
    else:
        run = copy.cli(*args)
        verdicts, _ = copy.verify(quality)
    entries = copy.entries(quality)
    aside = Path(tempfile.mkdtemp(prefix=f"frames-{quality}-"))
    videos = {}
    for name in entries:
        source = copy.video(name, quality)
        if source.is_file():
            videos[name] = aside / f"{name}.mp4"
            shutil.copy2(source, videos[name])
    return {"quality": quality, "constant": constant, "run": run, "entries": entries,
            "verdicts": {v.get("lesson"): v for v in verdicts}, "videos": videos,
            "folder": aside}


def _label(r: dict[str, Any]) -> str:
    mode = "`--constant-frame-rate`" if r["constant"] else "default (stills once)"
    return f"{r['quality']}, {mode}"


def _timed(verdict: dict[str, Any]) -> tuple[int, int]:
    collisions = verdict.get("collisions") or []
    return sum(1 for c in collisions if c.get("timed")), len(collisions)


def frame_rate_tables(copy: ProjectCopy, quality: str, section: Section,
                      data: dict[str, Any]) -> dict[str, Any]:
    from collision_lessons.pipeline.project import QUALITIES
    from collision_lessons.verify.pictures import MAX_BLOCK_DIFF, MIN_PSNR_DB, compare_pictures

    renders = [_render(copy, quality, False, data), _render(copy, quality, True, data)]
    reference = REFERENCE_60.get(quality)
    if reference:
        renders += [_render(copy, reference, False, data), _render(copy, reference, True, data)]
    try:
        cfr60 = renders[3] if reference else None
        overall = Table(
            "Stills encoded once, and the frame rate: all lessons, `render --force --jobs 1`",
            ["render", "fps", "frames (pictures encoded)", "wall time",
             "vs constant rate, same fps", "vs constant rate at 60 fps", "video bytes",
             "verify", "collisions timed"])
        by_key = {(r["quality"], r["constant"]): r for r in renders}
        for r in renders:
            frames = sum(int(e["frames"]) for e in r["entries"].values())
            pictures = sum(int(e.get("encoded_frames", e["frames"]))
                           for e in r["entries"].values())
            same = by_key.get((r["quality"], True))
            passed = sum(1 for v in r["verdicts"].values() if v.get("ok"))
            timed = [_timed(v) for v in r["verdicts"].values()]
            overall.add(
                _label(r), QUALITIES[r["quality"]].fps, f"{frames:,} ({pictures:,})",
                fmt_time(r["run"].seconds) + ("" if r["run"].ok else " (FAILED)"),
                fmt_ratio(same["run"].seconds / r["run"].seconds) if same else "–",
                fmt_ratio(cfr60["run"].seconds / r["run"].seconds) if cfr60 else "–",
                fmt_bytes(sum(video_bytes(e) for e in r["entries"].values())),
                f"{passed} of {len(r['entries'])} pass",
                f"{sum(t for t, _ in timed)} of {sum(n for _, n in timed)}")
        overall.notes.append(
            "Ratios are wall times of the constant-rate render over this row's, measured in "
            "this run. Collisions timed: contacts verify could time to a frame from the video "
            "(the rest are checked by position only; docs/VERIFY.md, untimed contacts).")
        section.tables.append(overall)

        per_lesson = Table(
            "The same pictures: default against `--constant-frame-rate`, every frame instant",
            ["lesson", "quality", "frame instants", "identical", "min PSNR",
             "largest 8x8 block difference", "pictures", "bytes: default / constant 60",
             "collisions timed (this fps / 60 fps)"])
        comparisons: dict[str, Any] = {}
        pairs = [(renders[0], renders[1])] + ([(renders[2], renders[3])] if reference else [])
        for default, constant in pairs:
            fps = QUALITIES[default["quality"]].fps
            for name in sorted(constant["videos"]):
                if name not in default["videos"]:
                    continue
                got = compare_pictures(constant["videos"][name], default["videos"][name], fps)
                comparisons[f"{name}@{default['quality']}"] = got.to_dict()
                size = video_bytes(default["entries"][name])
                ref_size = (video_bytes(cfr60["entries"][name])
                            if cfr60 and name in cfr60["entries"] else 0)
                here = _timed(default["verdicts"].get(name, {}))
                at60 = _timed(renders[2]["verdicts"].get(name, {})) if reference else None
                psnr = "identical" if math.isinf(got.min_psnr_db) else f"{got.min_psnr_db:.1f} dB"
                per_lesson.add(
                    name, default["quality"], got.frames, got.identical, psnr,
                    f"{got.max_block_diff:.1f}", "same" if got.ok else "DIFFERENT",
                    f"{fmt_bytes(size)} / {fmt_bytes(ref_size)}" if ref_size else fmt_bytes(size),
                    f"{here[0]} of {here[1]}"
                    + (f" / {at60[0]} of {at60[1]}" if at60 else ""))
        per_lesson.notes.append(
            f"Pictures are the same when every frame instant's PSNR is at least {MIN_PSNR_DB:g} "
            f"dB and no 8x8 block differs by more than {MAX_BLOCK_DIFF:g} on average (0-255); "
            "tests/verify/test_pictures.py shows a ball a quarter of its radius off and a "
            "missing caption line failing it.")
        section.tables.append(per_lesson)
        if reference:
            section.notes.append(_frame_rate_choice(quality, renders))
        _targets(section, quality, renders, cfr60, comparisons)
        return {"renders": [{"quality": r["quality"], "constant": r["constant"],
                             "seconds": r["run"].seconds, "ok": r["run"].ok,
                             "entries": r["entries"], "verify": r["verdicts"]}
                            for r in renders],
                "comparisons": comparisons}
    finally:
        for r in renders:
            shutil.rmtree(r["folder"], ignore_errors=True)


def _frame_rate_choice(quality: str, renders: list[dict[str, Any]]) -> str:
    """The frame rate decision, in the figures of this run."""
    from collision_lessons.pipeline.project import QUALITIES

    low, high = renders[0], renders[2]
    timed_low = [_timed(v) for v in low["verdicts"].values()]
    timed_high = [_timed(v) for v in high["verdicts"].values()]
    more = sum(t for t, _ in timed_high) - sum(t for t, _ in timed_low)
    gain = f"times {more} more collision(s)" if more > 0 else "does not time more collisions"
    return (
        f"Frame rate: {quality} renders at {QUALITIES[quality].fps} fps, "
        f"{high['quality']} at {QUALITIES[high['quality']].fps}. At "
        f"{QUALITIES[quality].fps} fps verify timed {sum(t for t, _ in timed_low)} of "
        f"{sum(n for _, n in timed_low)} collisions to their frame, at "
        f"{QUALITIES[high['quality']].fps} fps {sum(t for t, _ in timed_high)} of "
        f"{sum(n for _, n in timed_high)} (a contact is timed when the video shows enough "
        "frames of motion on both sides; the bounce lesson's last, fast bounces are untimed at "
        "either rate and checked by position). 60 fps costs "
        f"{fmt_ratio(high['run'].seconds / low['run'].seconds)} the render time and {gain}; "
        "edX asks for 1080p at 29.97 fps.")


def _targets(section: Section, quality: str, renders: list[dict[str, Any]],
             cfr60: dict[str, Any] | None, comparisons: dict[str, Any]) -> None:
    from collision_lessons.verify.pictures import MAX_BLOCK_DIFF, MIN_PSNR_DB

    default = renders[0]
    if cfr60 is not None:
        speedup = cfr60["run"].seconds / default["run"].seconds
        section.targets.append(Target(
            f"default render of all lessons at {quality} at least {SPEEDUP:g}x faster than "
            f"`--constant-frame-rate` at 60 fps ({cfr60['quality']})",
            fmt_time(default["run"].seconds), f"{fmt_time(cfr60['run'].seconds)} / {SPEEDUP:g}",
            SPEEDUP / speedup, 1.0,
            f"{fmt_ratio(speedup)} faster; at the same frame rate, encoding stills once alone: "
            f"{fmt_ratio(renders[1]['run'].seconds / default['run'].seconds)}."))
        worst = max((video_bytes(default["entries"][n]) / video_bytes(e)
                     for n, e in cfr60["entries"].items()
                     if n in default["entries"] and video_bytes(e)), default=math.nan)
        section.targets.append(Target(
            f"video files no larger than constant rate at 60 fps (what {quality} was)",
            f"largest ratio {worst:.2f}", "1 per lesson", worst, 1.0))
    else:
        section.notes.append(f"The {SPEEDUP:g}x target against 60 fps: not measured in this "
                             f"run: only 1080p has a 60 fps reference ({quality} measured).")
    psnrs = [c["min_psnr_db"] for c in comparisons.values()]
    blocks = [c["max_block_diff"] for c in comparisons.values()]
    if comparisons:
        low, high = min(psnrs), max(blocks)
        ratio = max(MIN_PSNR_DB / low if low > 0 else math.inf, high / MAX_BLOCK_DIFF)
        bad = [k for k, c in comparisons.items() if not c["ok"]]
        section.targets.append(Target(
            "the same pictures as `--constant-frame-rate` at every frame instant",
            f"min PSNR {low:.1f} dB, largest block difference {high:.1f}",
            f">= {MIN_PSNR_DB:g} dB, <= {MAX_BLOCK_DIFF:g}", ratio if not bad else math.inf,
            1.0, ("different: " + ", ".join(bad)) if bad else
            f"{len(comparisons)} lesson renders compared frame by frame."))
    failing = [f"{r['quality']}{' CFR' if r['constant'] else ''}: {name}"
               for r in renders for name, v in r["verdicts"].items() if not v.get("ok")]
    unverified = [r["quality"] for r in renders if not r["verdicts"]]
    section.targets.append(Target(
        "verify passes on the default and the constant-rate outputs",
        f"{len(failing)} failing, {len(unverified)} render(s) not verified", "0",
        float(len(failing) + len(unverified)), 0.0,
        "; ".join(failing + [f"{q}: not verified" for q in unverified]) or
        f"{sum(len(r['verdicts']) for r in renders)} lesson renders verified."))
