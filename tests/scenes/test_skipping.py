"""The kit's renderer (scenes/kit/skipping.py) draws nothing while a scene skips its animations
and plays its fades without copies, and the scene ends in exactly the same state as with
Manim's own renderer (every point, colour and width, what is on screen, the frames and the
captions); a scene that does not skip draws its frames and copies as ever."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from manim import LEFT, RIGHT, UP, Circle, Dot, FadeIn, FadeOut, Mobject, Square, VGroup, tempconfig
from manim.camera.camera import Camera
from manim.renderer.cairo_renderer import CairoRenderer
from scene_support import QUIET

from scenes.heavy_on_light_twice_u import HeavyOnLightTwiceU
from scenes.kit.lessons import load_lessons
from scenes.kit.skipping import SkippingRenderer

pytestmark = pytest.mark.render

LESSON = load_lessons()["heavy-on-light-twice-u"]
FADE_S = 0.5


class Short(HeavyOnLightTwiceU):
    """Every kind of fade: plain, shifted, scaled, of two mobjects at once (a Group), towards
    another mobject, out of part of a group, and a fade out beside a fade in; what is on screen
    is kept after each play (``snapshots``)."""

    snapshots: list[Any]

    def play(self, *args: Any, **kwargs: Any) -> None:
        super().play(*args, **kwargs)
        self.snapshots.append(state(self))

    def construct(self) -> None:
        self.snapshots = []
        title = self.title_card()
        row = VGroup(Square(0.5), Circle(0.3).shift(RIGHT), Dot(LEFT))
        self.play(FadeIn(title), run_time=FADE_S)
        self.play(FadeIn(row[0], shift=UP), FadeIn(row[1], row[2], scale=1.5), run_time=FADE_S)
        self.say("A caption.")
        self.wait(0.5)
        self.play(FadeOut(row[1], target_position=title), run_time=FADE_S)
        self.play(FadeOut(title, shift=UP), FadeIn(row[1]), run_time=FADE_S)
        self.play(FadeOut(row[0]), run_time=FADE_S)


def build(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, *, skip: bool,
          renderer: Any = None) -> tuple[Any, int, int]:
    """The scene built (frames written only when not skipping), how many times the camera drew
    mobjects, and how many mobjects were copied."""
    drawn, copies = [], []
    capture, copy = Camera.capture_mobjects, Mobject.copy
    monkeypatch.setattr(Camera, "capture_mobjects",
                        lambda self, *a, **k: drawn.append(1) or capture(self, *a, **k))
    monkeypatch.setattr(Mobject, "copy", lambda self, *a, **k: copies.append(1) or copy(self))
    extra = {} if renderer is None else {"renderer": renderer}
    with tempconfig({**QUIET, "quality": "low_quality", "media_dir": str(tmp_path / "media"),
                     "dry_run": True}):
        scene = Short(lesson=LESSON, skip_animations=skip, **extra)
        scene.render()
    return scene, len(drawn), len(copies)


FADE_COPIES = 2 * 4 + 3 * 3
STYLE = ("fill_rgbas", "stroke_rgbas", "background_stroke_rgbas", "stroke_width",
         "background_stroke_width", "z_index")


def state(scene: Any) -> list[Any]:
    """What is on screen (top-level mobjects and their families, by position in the scene), and
    every point and style value of each, to the bit (as floats: Manim's FadeOut puts a stroke
    width of 4 back as 4.0)."""
    return [(top, type(m).__name__, m.points.tobytes(),
             [np.asarray(getattr(m, name, np.nan), dtype=float).tobytes() for name in STYLE],
             m.updating_suspended)
            for top, mobject in enumerate(scene.mobjects) for m in mobject.get_family()]


def timeline(scene: Any) -> Any:
    return (scene.frames, scene.time, [(c.content, c.start, c.end)
                                       for c in scene.renderer.file_writer.subcaptions])


def test_a_scene_that_skips_draws_nothing_copies_no_fade_and_ends_as_with_manims_renderer(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    scene, drawn, copied = build(tmp_path, monkeypatch, skip=True)
    assert isinstance(scene.renderer, SkippingRenderer) and drawn == 0
    manims, drawn_by_manim, copied_by_manim = build(
        tmp_path, monkeypatch, skip=True, renderer=CairoRenderer(skip_animations=True))
    assert drawn_by_manim > 0  # what the kit's renderer saves
    # Manim copies twice per FadeIn (the faded start, the target's copy) and three times per
    # FadeOut (the start, the faded target, its copy): four of one, three of the other.
    assert copied_by_manim - copied == FADE_COPIES
    assert len(scene.snapshots) == 5 and max(map(len, scene.snapshots)) > 10  # the letters
    assert scene.snapshots == manims.snapshots
    assert timeline(scene) == timeline(manims)


def test_a_scene_that_does_not_skip_draws_every_play_and_copies_for_each_fade(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    scene, drawn, copied = build(tmp_path, monkeypatch, skip=False)
    assert isinstance(scene.renderer, SkippingRenderer)
    # Each frame of the five fading plays at least (a held wait is drawn once).
    assert drawn >= 5 * round(FADE_S * scene.frame_rate) > 0
    assert copied >= FADE_COPIES
