"""The stills-and-frame-rate tables of the render benchmark, on a project copy that pretends
to render (small scripted videos, chosen wall times) and to verify (verify's own result, judged
by verify from chosen measurements): the targets read what was measured, a picture that
differs fails the comparison, and a render verify fails or could not check misses the verify
target."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from manim.scene.video_segment_encoder import VideoSegmentEncoder
from video_helpers import Script, encode, spec

from benchmarks.frame_rate_bench import SPEEDUP, frame_rate_tables
from benchmarks.render_runs import CliRun
from benchmarks.report import Section, Target
from collision_lessons.pipeline.encoder import HoldingSegmentEncoder
from collision_lessons.verify import LessonResult
from collision_lessons.verify.bounds import Bounds
from collision_lessons.verify.compare import CollisionCheck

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


#: A render: its quality and whether it is at constant frame rate.
Render = tuple[str, bool]


class FakeCopy:
    """What frame_rate_tables uses of a ProjectCopy, rendering scripted videos.

    ``damaged``: the default renders' pictures are shifted. ``late``: in this render verify sees
    a collision a frame after its contact's. ``unverifiable``: verify cannot run on this one.
    """

    def __init__(self, root: Path, damaged: bool = False, late: Render | None = None,
                 unverifiable: Render | None = None) -> None:
        self.root, self.damaged, self.late, self.unverifiable = root, damaged, late, unverifiable
        self.entries_by_quality: dict[str, dict[str, dict[str, Any]]] = {}
        self.commands: list[tuple[str, ...]] = []
        self.rendered: Render | None = None

    def video(self, lesson: str, quality: str) -> Path:
        return self.root / lesson / quality / f"{lesson}.mp4"

    def cli(self, *args: str) -> CliRun:
        self.commands.append(args)
        quality, constant = args[args.index("--quality") + 1], "--constant-frame-rate" in args
        self.rendered = quality, constant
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
        """verify's result for the render just made: four collisions, three of them timed at
        1080p and two at 1080p60, each shown at its contact's frame (a frame late in the
        ``late`` render), judged by verify's own rules."""
        assert self.rendered is not None and self.rendered[0] == quality
        if self.rendered == self.unverifiable:
            return [], CliRun(("verify",), 1.0, 1, "", "Traceback: no track")
        timed = 3 if quality == "1080p" else 2
        result = LessonResult("lesson", quality, width=W, height=H,
                              bounds=Bounds.for_height(H))
        for k in range(4):
            frame = 10 * (k + 1)
            late = 1 if self.rendered == self.late and k == 0 else 0
            seen = frame + late if k < timed else None
            result.collisions.append(CollisionCheck(
                "run", k, ("a", "b"), frame / 30, frame, None, seen, 0.0 if seen else None,
                0.05 if seen else None, 0.0 if seen else None, "" if seen else "not timed"))
        result.judge()
        return [result.to_dict()], CliRun(("verify",), 1.0, 0, "", "")


def run(tmp_path: Path, **fake: Any) -> tuple[Section, FakeCopy]:
    copy = FakeCopy(tmp_path, **fake)
    section = Section("render", "2")
    frame_rate_tables(copy, "1080p", section, {})  # type: ignore[arg-type]
    return section, copy


def verify_target(section: Section) -> Target:
    return next(t for t in section.targets if t.name.startswith("verify"))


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
    verified = verify_target(section)
    assert verified.met and verified.explanation == "4 lesson renders verified."
    assert len(section.targets) == 4
    overall, per_lesson = section.tables
    assert overall.rows[0][0] == "1080p, default (stills once)"
    assert overall.rows[0][-1] == "3 of 4" and overall.rows[2][-1] == "2 of 4"
    assert all(row[-2] == "1 of 1 pass" for row in overall.rows)
    assert all(row[6] == "same" for row in per_lesson.rows)
    assert per_lesson.rows[0][-1] == "3 of 4 / 2 of 4"


def test_a_picture_that_differs_fails_the_comparison(tmp_path: Path) -> None:
    section, _ = run(tmp_path, damaged=True)
    same = next(t for t in section.targets if "same pictures" in t.name)
    assert not same.met and "different" in same.explanation
    _, per_lesson = section.tables
    assert {row[6] for row in per_lesson.rows} == {"DIFFERENT"}


def test_a_render_verify_fails_misses_the_verify_target_and_names_it(tmp_path: Path) -> None:
    section, _ = run(tmp_path, late=("1080p60", True))
    verified = verify_target(section)
    assert not verified.met and verified.ratio == 1.0
    assert verified.measured.startswith("1 failing, 0 render(s) not verified")
    assert verified.explanation == "1080p60 CFR: lesson"
    overall = section.tables[0]
    assert [row[-2] for row in overall.rows] == ["1 of 1 pass"] * 3 + ["0 of 1 pass"]
    # The other targets still read their own measurements.
    assert all(t.met for t in section.targets if t is not verified)


def test_a_render_verify_could_not_check_misses_the_verify_target(tmp_path: Path) -> None:
    section, _ = run(tmp_path, unverifiable=("1080p", False))
    verified = verify_target(section)
    assert not verified.met
    assert verified.measured == "0 failing, 1 render(s) not verified"
    assert verified.explanation == "1080p: not verified"
