"""The kit's renderer (scenes/kit/skipping.py) draws nothing while a scene skips its animations,
and the scene ends in the same state as with Manim's own renderer; a scene that does not skip
draws its frames as ever."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from manim import FadeIn, FadeOut, tempconfig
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
    def construct(self) -> None:
        title = self.title_card()
        self.play(FadeIn(title), run_time=FADE_S)
        self.say("A caption.")
        self.wait(0.5)
        self.play(FadeOut(title), run_time=FADE_S)


def build(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, *, skip: bool,
          renderer: Any = None) -> tuple[Any, int]:
    """The scene built (frames written only when not skipping), and how many times the camera
    drew mobjects."""
    drawn = []
    capture = Camera.capture_mobjects
    monkeypatch.setattr(Camera, "capture_mobjects",
                        lambda self, *a, **k: drawn.append(1) or capture(self, *a, **k))
    extra = {} if renderer is None else {"renderer": renderer}
    with tempconfig({**QUIET, "quality": "low_quality", "media_dir": str(tmp_path / "media"),
                     "dry_run": True}):
        scene = Short(lesson=LESSON, skip_animations=skip, **extra)
        scene.render()
    return scene, len(drawn)


def state(scene: Any) -> list[tuple[str, list[float]]]:
    return [(type(m).__name__, np.round(m.get_center(), 9).tolist())
            for m in scene.mobjects for m in m.get_family()]


def test_a_scene_that_skips_draws_nothing_and_ends_as_with_manims_renderer(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    scene, drawn = build(tmp_path, monkeypatch, skip=True)
    assert isinstance(scene.renderer, SkippingRenderer) and drawn == 0
    manims, drawn_by_manim = build(tmp_path, monkeypatch, skip=True,
                                   renderer=CairoRenderer(skip_animations=True))
    assert drawn_by_manim > 0  # what the kit's renderer saves
    assert (scene.frames, state(scene)) == (manims.frames, state(manims))


def test_a_scene_that_does_not_skip_draws_every_play(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    scene, drawn = build(tmp_path, monkeypatch, skip=False)
    assert isinstance(scene.renderer, SkippingRenderer)
    # Each frame of the two fades at least (a held wait is drawn once).
    assert drawn >= 2 * round(FADE_S * scene.frame_rate) > 0
