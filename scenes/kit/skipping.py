"""``SkippingRenderer``: Manim's Cairo renderer, drawing no picture while it skips animations.

A scene built with ``skip_animations`` (a build without video: the tests' builds, ``dry_run``)
still has Manim draw every play: the still mobjects into a background image, then the moving
ones over it, and a copy of the canvas for each frozen wait, all thrown away, because
``CairoRenderer.update_frame`` ignores skipping unless told not to. That drawing is a large
share of a skipped build's CPU, spent on pictures nobody sees (docs/BENCHMARKS.md, section 2,
"Measured once").

While skipping, this renderer draws nothing; the mobjects, the animations' end states, the
timeline and the captions are what they were. While not skipping (every frame of a video) it
is Manim's renderer unchanged.

A scene skipped from start to end (the renderer was made with ``skip_animations``) also plays
its fades without their copies. ``FadeIn`` and ``FadeOut`` are Manim transforms: each copies
its mobject two or three times (a faded start or target, the target's copy, and for a FadeOut
its start) to interpolate between them, and a skipped play only ever shows the end, where a
FadeIn leaves the mobject as it was and a FadeOut removes it and puts it back as it was
(``interpolate(0)``). Those copies were the largest cost of a skipped build after drawing. So
while the whole scene skips, a fade (with its mobject's updaters suspended, Manim's default)
still adds or removes its mobject through Manim's own steps, and its interpolation does
nothing; tests/scenes/test_skipping.py checks that the scene ends as with Manim's renderer,
value for value, after every play.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from manim import FadeIn, FadeOut, Mobject, Scene
from manim.animation.animation import Animation
from manim.renderer.cairo_renderer import CairoRenderer

__all__ = ["SkippingRenderer"]


class SkippingRenderer(CairoRenderer):
    """A :class:`manim.renderer.cairo_renderer.CairoRenderer` that draws no frame while
    ``skip_animations`` is on (see the module docstring)."""

    def play(self, scene: Scene, *args: Any, **kwargs: Any) -> None:
        # Manim's renderer keeps the status it was made with: a scene skipped from its first
        # play to its last (not one skipped up to an animation number).
        if self._original_skipping_status:
            for animation in args:
                if isinstance(animation, FadeIn | FadeOut) and \
                        animation.suspend_mobject_updating:
                    _end_only(animation)
        super().play(scene, *args, **kwargs)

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


def _end_only(fade: Animation) -> None:
    """Make ``fade`` a skipped play's fade: no copies, no interpolation (its mobject is already
    in its end state), its updaters suspended for the play as Manim's ``begin`` does; adding it
    to the scene (introducer) and removing it (remover) are Manim's own."""

    def begin() -> None:
        fade.mobject.suspend_updating()

    def unchanged(*args: Any, **kwargs: Any) -> None:
        """The mobject is left as it is: a skipped play shows only the end."""

    fade.begin = begin  # type: ignore[method-assign]
    fade.interpolate_mobject = unchanged  # type: ignore[method-assign]
    fade.update_mobjects = unchanged  # type: ignore[method-assign]
