"""The theme's sizes (scenes/kit/theme.py) are legible on a phone: in a 640 px wide player (a
phone held sideways) the smallest text and the smallest formula have a lowercase x-height of
14 px, measured from the pixels Manim's camera draws, as the theme's docstring says (the layout
check refuses anything drawn smaller: tests/scenes/test_layout.py)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from manim import MathTex, Text, tempconfig
from manim.camera.camera import Camera
from scene_support import LOW

from scenes.kit import theme

#: The phone held sideways: the player's picture, in px.
PLAYER = (640, 360)
#: The x-height the theme's docstring gives for the smallest text and for formulas there, px.
SMALL_X_HEIGHT_PX = 14
MATH_X_HEIGHT_PX = 18
MATH_SMALLEST_X_HEIGHT_PX = 14


def x_height_px(make: Any, tmp_path: Path) -> int:
    """Rows of a 640 x 360 frame at least half covered by a row of lowercase x's."""
    width, height = PLAYER
    with tempconfig({**LOW, "media_dir": str(tmp_path), "pixel_width": width,
                     "pixel_height": height}):
        camera = Camera(background_color="#000000")
        camera.capture_mobjects([make()])
        grey = camera.pixel_array[:, :, :3].astype(float).mean(axis=2) / 255
    return int(np.count_nonzero(grey.max(axis=1) >= 0.5))


@pytest.mark.parametrize(("make", "px"), [
    (lambda: Text("xxxxxxxx", font=theme.FONT, font_size=theme.SMALL, color="#FFFFFF"),
     SMALL_X_HEIGHT_PX),
    (lambda: MathTex("xxxxxxxx", font_size=theme.MATH, color="#FFFFFF"), MATH_X_HEIGHT_PX),
    (lambda: MathTex("xxxxxxxx", font_size=theme.MATH_SMALLEST, color="#FFFFFF"),
     MATH_SMALLEST_X_HEIGHT_PX),
], ids=["smallest text", "formula", "smallest formula"])
def test_the_smallest_text_and_a_formula_are_legible_in_a_640_px_player(
    make: Any, px: int, tmp_path: Path
) -> None:
    assert x_height_px(make, tmp_path) == px


def test_the_measure_sees_a_smaller_text_as_smaller(tmp_path: Path) -> None:
    # Today's sizes were two thirds of these: their x-height is under the minimum.
    small = x_height_px(lambda: Text("xxxxxxxx", font=theme.FONT, font_size=theme.SMALL * 2 // 3,
                                     color="#FFFFFF"), tmp_path)
    assert small < SMALL_X_HEIGHT_PX * 0.75


def test_a_derivation_row_shrunk_to_fit_keeps_its_equation_numbers_at_the_smallest_size(
    tmp_path: Path
) -> None:
    from collision_core.derivations import derivation
    from scenes.kit.derive import step_row

    d = derivation("elastic_velocities")
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        row = step_row([d.step("(5)"), d.step("(6)")], width=8.0)
    texts = [m for m in row.get_family() if isinstance(m, Text)]
    formulas = [m for m in row.get_family() if isinstance(m, MathTex)]
    assert row.width == pytest.approx(8.0)
    assert [t.original_text for t in texts] == ["(5)", "(6)"]
    assert all(t.font_size == pytest.approx(theme.SMALL) for t in texts)
    assert all(f.font_size < theme.MATH for f in formulas)  # only the formulas shrank


def test_a_step_too_wide_for_one_line_is_broken_at_its_equals_sign_not_shrunk(
    tmp_path: Path
) -> None:
    from collision_core.derivations import derivation
    from scenes.kit.derive import WHOLE_PAGE, step_row

    d = derivation("elastic_velocities")
    step = d.step("(4) factorised")
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        one_line = step_row([step], width=WHOLE_PAGE.width)
        broken = step_row([step], width=WHOLE_PAGE.width, broken=True)
        labelled = step_row([d.step("(7)")], width=4.0, broken=True)
    # On one line it would be drawn under the smallest formula size; on two it keeps MATH.
    assert one_line[0].font_size < theme.MATH_SMALLEST
    first, second = broken
    assert first.tex_string + " " + second.tex_string == step.latex
    assert second.tex_string.startswith("= ")
    assert first.font_size == second.font_size == pytest.approx(theme.MATH)
    assert second.get_top()[1] < first.get_bottom()[1]
    assert second.get_left()[0] > first.get_left()[0]  # the second line set in
    # Shrunk to a width too narrow for even two lines, the equation number keeps its size,
    # after the second line.
    formulas, label = labelled
    assert labelled.width == pytest.approx(4.0)
    assert label.original_text == "(7)" and label.font_size == pytest.approx(theme.SMALL)
    assert label.get_left()[0] > formulas[1].get_right()[0]


def test_a_step_broken_needs_an_equals_sign_outside_braces() -> None:
    from collision_core.derivations import derivation
    from scenes.kit.derive import sides, step_row

    assert sides(r"a^{2} - b^{2} = \left(a - b\right)") == (r"a^{2} - b^{2}",
                                                            r"= \left(a - b\right)")
    assert sides(r"\frac{a = b}{c}") is None
    d = derivation("elastic_velocities")
    with pytest.raises(ValueError, match="only a row of one step"):
        step_row([d.step("(5)"), d.step("(6)")], width=8.0, broken=True)
