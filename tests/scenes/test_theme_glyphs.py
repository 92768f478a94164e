"""Text and formulas of the kit (scenes/kit/theme.py): made once per process and copied, without
the parsed SVG paths Manim keeps, and drawn with exactly Manim's own outlines."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from manim import MathTex, Text, tempconfig
from manim.mobject.svg.svg_mobject import VMobjectFromSVGPath
from scene_support import QUIET

from scenes.kit import theme

pytestmark = pytest.mark.render


def glyph_points(mobject: Any) -> list[np.ndarray]:
    return [m.points for m in mobject.get_family() if isinstance(m, VMobjectFromSVGPath)]


@pytest.mark.parametrize("make, manims", [
    (lambda: theme.text("v₁ = 0.980 m/s"),
     lambda: Text("v₁ = 0.980 m/s", font=theme.FONT, font_size=theme.BODY, color=theme.TEXT)),
    (lambda: theme.formula(r"v_1 = \frac{m_1 - m_2}{m_1 + m_2} u_1"),
     lambda: MathTex(r"v_1 = \frac{m_1 - m_2}{m_1 + m_2} u_1", font_size=theme.MATH,
                     color=theme.TEXT)),
], ids=["text", "formula"])
def test_each_copy_is_its_own_with_manims_outlines_and_no_svg_paths(make: Any, manims: Any,
                                                                     tmp_path: Any) -> None:
    with tempconfig({**QUIET, "media_dir": str(tmp_path)}):
        first, second, reference = make(), make(), manims()
    assert first is not second
    glyphs = [m for m in first.get_family() if isinstance(m, VMobjectFromSVGPath)]
    assert glyphs and not any(hasattr(m, "path_obj") for m in glyphs)
    assert all(np.array_equal(a, b) for a, b in zip(glyph_points(first), glyph_points(reference),
                                                    strict=True))
    first.set_color("#FF0000").shift((1.0, 0.0, 0.0))
    again = make()
    for other in (second, again):  # neither the other copy nor the cache moved or changed colour
        assert all(np.array_equal(a, b) for a, b in zip(glyph_points(other),
                                                        glyph_points(reference), strict=True))
        assert other.get_color().to_hex().upper() == theme.TEXT.upper()
