"""The stills-and-frame-rate tables of the render benchmark, on a project copy that pretends
to render (small scripted videos, chosen wall times): the targets read what was measured, and a
picture that differs fails the comparison."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from manim.scene.video_segment_encoder import VideoSegmentEncoder
from video_helpers import Script, encode, spec

from benchmarks.frame_rate_bench import SPEEDUP, frame_rate_tables
from benchmarks.render_runs import CliRun
from benchmarks.report_model import Section
from collision_lessons.pipeline.encoder import HoldingSegmentEncoder

W, H = 64, 48
#: Wall time of each render (s): constant rate at 60 fps is 4x the default at 30.
SECONDS = {("1080p", False): 10.0, ("1080p", True): 25.0, ("1080p60", False): 18.0,
           ("1080p60", True): 40.0}


def script(fps: int, shift: int = 0) -> Script:
    def picture(x: int) -> np.ndarray:
        image = np.zeros((H, W, 4), dtype=np.uint8)
        image[..., 3] = 255
        image[16:32, x:x + 12, :3] = 220
        return image

    moving = [(picture(2 * k), 1) for k in range(fps // 3)]
    return [*moving, (picture(2 * (fps // 3) + shift), fps)]


class FakeCopy:
    """What frame_rate_tables uses of a ProjectCopy, rendering scripted videos."""

    def __init__(self, root: Path, damaged: bool = False) -> None:
        self.root, self.damaged = root, damaged
        self.entries_by_quality: dict[str, dict[str, dict[str, Any]]] = {}
        self.commands: list[tuple[str, ...]] = []

    def video(self, lesson: str, quality: str) -> Path:
        return self.root / lesson / quality / f"{lesson}.mp4"

    def cli(self, *args: str) -> CliRun:
        self.commands.append(args)
        quality, constant = args[args.index("--quality") + 1], "--constant-frame-rate" in args
        fps = 60 if quality.endswith("60") else 30
        shift = 6 if self.damaged and not constant else 0
        cls = VideoSegmentEncoder if constant else HoldingSegmentEncoder
        frames = sum(r for _, r in script(fps))
        made = encode(script(fps, shift), cls, self.root / "work" / quality / str(constant),
                      spec(W, H, fps))
        target = self.video("lesson", quality)
        target.parent.mkdir(parents=True, exist_ok=True)
        made.replace(target)
        self.entries_by_quality[quality] = {"lesson": {
            "frames": frames, "encoded_frames": frames if constant else fps // 3 + 1,
            "bytes": {"lesson.mp4": 1000 if constant and fps == 60 else 600}}}
        return CliRun(args, SECONDS[quality, constant], 0, "rendered 1", "")

    def entries(self, quality: str) -> dict[str, dict[str, Any]]:
        return self.entries_by_quality.get(quality, {})

    def verify(self, quality: str) -> tuple[list[dict[str, Any]], CliRun]:
        timed = 3 if quality == "1080p" else 2
        verdict = {"lesson": "lesson", "ok": True,
                   "collisions": [{"timed": k < timed} for k in range(4)]}
        return [verdict], CliRun(("verify",), 1.0, 0, "", "")


def run(tmp_path: Path, damaged: bool = False) -> tuple[Section, FakeCopy]:
    copy = FakeCopy(tmp_path, damaged)
    section = Section("render", "2")
    frame_rate_tables(copy, "1080p", section, {})  # type: ignore[arg-type]
    return section, copy


def test_every_render_is_measured_and_the_targets_read_the_measurements(tmp_path: Path
                                                                         ) -> None:
    section, copy = run(tmp_path)
    assert [c[2] for c in copy.commands] == ["1080p", "1080p", "1080p60", "1080p60"]
    assert sum("--constant-frame-rate" in c for c in copy.commands) == 2
    speed = next(t for t in section.targets if "faster" in t.name)
    assert speed.ratio == pytest.approx(SPEEDUP * 10.0 / 40.0) and speed.met
    assert "4.00x faster" in speed.explanation and "2.50x" in speed.explanation
    size = next(t for t in section.targets if "no larger" in t.name)
    assert size.ratio == pytest.approx(0.6) and size.met
    same = next(t for t in section.targets if "same pictures" in t.name)
    assert same.met, same.measured
    assert next(t for t in section.targets if t.name.startswith("verify")).met
    assert len(section.targets) == 4
    overall, per_lesson = section.tables
    assert overall.rows[0][0] == "1080p, default (stills once)"
    assert overall.rows[0][-1] == "3 of 4" and overall.rows[2][-1] == "2 of 4"
    assert all(row[6] == "same" for row in per_lesson.rows)
    assert per_lesson.rows[0][-1] == "3 of 4 / 2 of 4"


def test_a_picture_that_differs_fails_the_comparison(tmp_path: Path) -> None:
    section, _ = run(tmp_path, damaged=True)
    same = next(t for t in section.targets if "same pictures" in t.name)
    assert not same.met and "different" in same.explanation
    _, per_lesson = section.tables
    assert {row[6] for row in per_lesson.rows} == {"DIFFERENT"}
