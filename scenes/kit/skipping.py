"""``SkippingRenderer``: Manim's Cairo renderer, drawing no picture while it skips animations.

A scene built with ``skip_animations`` (a narrated lesson's rehearsal, a build without video)
still has Manim draw every play: the still mobjects into a background image, then the moving
ones over it, and a copy of the canvas for each frozen wait, all thrown away, because
``CairoRenderer.update_frame`` ignores skipping unless told not to. That drawing was a third of
a skipped build's CPU: building the ten lessons a second time in one process took 11.5 s with
Manim's renderer and 7.5 s with this one (measured 2026-12-16, one process, same machine).

While skipping, this renderer draws nothing; the mobjects, the animations' end states, the
timeline and the captions are what they were. While not skipping (every frame of a video) it
is Manim's renderer unchanged.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from manim import Mobject, Scene
from manim.renderer.cairo_renderer import CairoRenderer

__all__ = ["SkippingRenderer"]


class SkippingRenderer(CairoRenderer):
    """A :class:`manim.renderer.cairo_renderer.CairoRenderer` that draws no frame while
    ``skip_animations`` is on (see the module docstring)."""

    def update_frame(self, scene: Scene, mobjects: Iterable[Mobject] | None = None,
                     include_submobjects: bool = True, ignore_skipping: bool = True,
                     **kwargs: Any) -> None:
        if self.skip_animations:
            return
        super().update_frame(scene, mobjects, include_submobjects, ignore_skipping, **kwargs)

    def save_static_frame_data(self, scene: Scene, static_mobjects: Iterable[Mobject]
                               ) -> Any:
        if self.skip_animations:
            self.static_image = None
            return None
        return super().save_static_frame_data(scene, static_mobjects)

    def freeze_current_frame(self, duration: float) -> None:
        # Skipped, add_frame writes nothing; the canvas copy it would be given is not made.
        if self.skip_animations:
            return
        super().freeze_current_frame(duration)
