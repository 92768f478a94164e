"""Real renders, deliberately broken, must fail ``verify``; the same render unbroken passes.

The lesson's collision alone (a subclass that draws nothing else) is rendered in this process at
preview quality, as the pipeline renders a lesson (Manim's
``tempconfig``, the scene given its lesson), with one fault injected into what the scene draws
only: the track is written afterwards from the scene's unbroken mapping and time, so it says
what the physics says and the video shows something else.

* 5 px offset: every ball's world-to-scene mapping is shifted right by 5 px while frames are
  drawn.
* one-frame delay: the time tracker shows, in frame ``k`` of every motion, the physical time of
  frame ``k - 1``.
"""

from __future__ import annotations

import contextlib
import json
import shutil
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from manim import tempconfig

from collision_lessons.cli import main
from collision_lessons.track import write_track
from collision_lessons.verify import format_result, verify_lesson
from scenes.heavy_on_light_twice_u import HeavyOnLightTwiceU
from scenes.kit.lessons import load_lessons
from scenes.kit.motion import DrawnBody, _AdvancePhysicalTime

pytestmark = pytest.mark.render

LESSON = "heavy-on-light-twice-u"
PREVIEW = {"pixel_width": 854, "pixel_height": 480, "frame_rate": 15}
OFFSET_PX = 5.0


@contextlib.contextmanager
def offset_drawing(px: float) -> Iterator[None]:
    original = DrawnBody.to_scene
    shift = np.array([px * 8.0 / 480, 0.0, 0.0])  # 480 px span Manim's 8 units

    def shifted(self: DrawnBody, x: float | np.ndarray) -> np.ndarray:
        return original(self, x) + shift

    DrawnBody.to_scene = shifted  # type: ignore[method-assign]
    try:
        yield
    finally:
        DrawnBody.to_scene = original  # type: ignore[method-assign]


@contextlib.contextmanager
def one_frame_late() -> Iterator[None]:
    original = _AdvancePhysicalTime.interpolate_mobject

    def late(self: _AdvancePhysicalTime, alpha: float) -> None:
        k = round(alpha * self.run_time * self.fps) if alpha < 1.0 else self.n_frames
        original(self, max(k - 1, 0) / (self.run_time * self.fps))

    _AdvancePhysicalTime.interpolate_mobject = late  # type: ignore[method-assign]
    try:
        yield
    finally:
        _AdvancePhysicalTime.interpolate_mobject = original  # type: ignore[method-assign]


class CollisionOnly(HeavyOnLightTwiceU):
    """The lesson's collision and nothing else (no captions, no readouts): the fewest frames
    that show the claim (about 90 at preview instead of 720)."""

    def construct(self) -> None:
        balls = self.balls_for(self.hit)
        self.add(*balls)
        self.wait(0.4)
        self.advance(self.hit.key, self.hit.t_end)
        self.wait(0.4)


def render(folder: Path, fault: contextlib.AbstractContextManager[None]) -> Path:
    """Render the lesson's collision with ``fault`` active while drawing; returns the media
    folder with ``lessons/<lesson>/preview/<lesson>.mp4`` and its (faithful) track."""
    lesson = load_lessons()[LESSON]
    cls = CollisionOnly
    out = folder / "media" / "lessons" / LESSON / "preview"
    out.mkdir(parents=True)
    with tempconfig({**PREVIEW, "media_dir": str(folder / "manim"), "output_file": LESSON,
                     "disable_caching": True, "progress_bar": "none",
                     "verbosity": "WARNING"}):
        scene = cls(lesson=lesson)
        with fault:
            scene.render()
        shutil.copy(scene.renderer.file_writer.movie_file_path, out / f"{LESSON}.mp4")
        write_track(scene, out / f"{LESSON}.track.json", lesson=LESSON)
    return folder / "media"


def verify(media: Path):
    lesson = load_lessons()[LESSON]
    out = media / "lessons" / LESSON / "preview"
    result = verify_lesson(out / f"{LESSON}.mp4", out / f"{LESSON}.track.json", lesson=LESSON,
                           quality="preview", scene=lesson.scene, params=lesson.params)
    print(format_result(result))
    return result


def test_a_render_drawn_5_px_off_fails_verify_with_exit_code_1(tmp_path, capsys):
    media = render(tmp_path, offset_drawing(OFFSET_PX))
    figures = tmp_path / "figures.json"
    code = main(["--media", str(media), "verify", LESSON, "--quality", "preview",
                 "--json", str(figures)])
    out = capsys.readouterr().out
    print(out)
    assert code == 1
    assert "FAIL: seen 5." in out and "0 of 1 lessons pass" in out
    (result,) = json.loads(figures.read_text())
    assert result["positions"]["max_px"] == pytest.approx(OFFSET_PX, abs=0.3)
    assert result["positions"]["rms_px"] == pytest.approx(OFFSET_PX, abs=0.3)
    assert result["physics"]["problems"] == []  # the physics is right; only the picture is not


def test_a_render_one_frame_late_fails_verify_at_its_collision(tmp_path):
    media = render(tmp_path, one_frame_late())
    result = verify(media)
    assert not result.ok
    (collision,) = [c for c in result.collisions if c.timed]
    assert collision.frame_seen == collision.frame_expected + 1
    assert collision.offset_frames == pytest.approx(1.0, abs=0.05)
    assert any("shown at frame" in f for f in result.failures)


def test_the_same_render_unbroken_passes(tmp_path):
    result = verify(render(tmp_path, contextlib.nullcontext()))
    assert result.ok, result.failures
