"""The theme's text colours (scenes/kit/theme.py): every one at least 4.5:1 against the
background (WCAG 2.1 AA), every text and formula of every lesson drawn in one of them, and each
body's symbols (m₁, u₁, v₁; m₂, u₂, v₂) in its own colour, in formulas and texts alike, with the
glyphs where they were, in colours verify can never take for a ball."""

from __future__ import annotations

import colorsys
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from manim import MathTex, Text, tempconfig
from manim.mobject.svg.svg_mobject import VMobjectFromSVGPath
from scene_support import LOW, changed_lessons_file

from collision_core.derivations import derivation
from collision_lessons.verify.detect import COLOUR_TOLERANCE
from scenes.kit import theme
from scenes.kit.lessons import Lesson, load_lessons
from scenes.kit.motion import LessonScene

LESSONS = list(load_lessons())
#: What the theme promises beside the WCAG minimum: a symbol colour's RGB distance from any
#: reserved colour (as the share colours), and how far its hue may be from its ball's.
RESERVED_DISTANCE = 100.0
HUE_DEGREES = 10.0


def rgb(colour: str) -> np.ndarray:
    hexes = colour.lstrip("#")
    return np.array([int(hexes[k:k + 2], 16) for k in (0, 2, 4)], dtype=float)


def luminance(colour: str) -> float:
    """WCAG 2.1 relative luminance of an sRGB colour."""
    c = rgb(colour) / 255
    linear = np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)
    return float(linear @ np.array([0.2126, 0.7152, 0.0722]))


def contrast(a: str, b: str) -> float:
    """WCAG 2.1 contrast ratio of two colours, from 1 to 21."""
    high, low = sorted((luminance(a), luminance(b)), reverse=True)
    return (high + 0.05) / (low + 0.05)


def test_the_contrast_is_wcags() -> None:
    # The ratios WCAG's own examples give: black on white, and the lightest grey that passes
    # AA on white.
    assert contrast("#000000", "#FFFFFF") == pytest.approx(21.0)
    assert contrast("#767676", "#FFFFFF") == pytest.approx(4.54, abs=0.01)


def test_every_text_colour_is_at_least_4_5_to_1_on_the_background() -> None:
    assert theme.MIN_CONTRAST == 4.5
    ratios = {c: contrast(c, theme.BACKGROUND) for c in theme.TEXT_COLOURS}
    assert all(r >= theme.MIN_CONTRAST for r in ratios.values()), ratios
    # The substituted numbers' green, which read as dim at 5.4:1, is at AAA's 7:1.
    assert ratios[theme.HIGHLIGHT] >= 7.0
    # The check can fail: the dimmed share colours of the bars (never text) are below it.
    assert all(contrast(c, theme.BACKGROUND) < theme.MIN_CONTRAST
               for c in theme.BALL_SHARE_COLOURS)


def _hue(colour: str) -> float:
    r, g, b = rgb(colour) / 255
    return colorsys.rgb_to_hls(r, g, b)[0] * 360


def _nearest_on_blend(colour: str, target: str) -> float:
    """RGB distance from ``target`` to the nearest mix of ``colour`` and the background (the
    colours of a glyph's anti-aliased edge)."""
    c, bg, t = rgb(colour), rgb(theme.BACKGROUND), rgb(target)
    d = c - bg
    k = float(np.clip((t - bg) @ d / (d @ d), 0.0, 1.0))
    return float(np.linalg.norm(bg + k * d - t))


def test_each_symbol_colour_is_its_balls_hue_and_never_a_reserved_colour() -> None:
    reserved = (*theme.BALL_COLOURS, theme.MARKER)
    for symbol, ball in zip(theme.SYMBOL_COLOURS, theme.BALL_COLOURS, strict=True):
        gap = abs(_hue(symbol) - _hue(ball))
        assert min(gap, 360 - gap) <= HUE_DEGREES, (symbol, ball)
        for colour in reserved:
            assert np.linalg.norm(rgb(symbol) - rgb(colour)) > RESERVED_DISTANCE
            # Nor is any edge pixel of a symbol's glyph within verify's tolerance of a ball.
            assert _nearest_on_blend(symbol, colour) > COLOUR_TOLERANCE


def glyphs(mobject: Any) -> list[Any]:
    return [m for m in mobject.get_family() if isinstance(m, VMobjectFromSVGPath)]


def colours(mobject: Any) -> list[str]:
    return [m.get_fill_color().to_hex().upper() for m in glyphs(mobject)]


BODY_1, BODY_2 = (c.upper() for c in theme.SYMBOL_COLOURS)


@pytest.mark.parametrize(("derivation_name", "key"), [
    ("elastic_velocities", "(1)"), ("elastic_velocities", "(2)"),
    ("elastic_velocities", "(7)"), ("energy_transfer", "fraction"),
    ("restitution_general", "wall"), ("restitution_general", "v_cm of ratio"),
    ("rebound_height", "fall"), ("restitution_general", "mu"),
])
def test_a_formula_colours_each_bodys_symbols_without_moving_a_glyph(
    tmp_path: Path, derivation_name: str, key: str
) -> None:
    latex = derivation(derivation_name).step(key).latex
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        plain = MathTex(latex, font_size=theme.MATH, color=theme.TEXT)
        coloured = theme.formula(latex)
    assert coloured.tex_string == latex  # what the tests read back is the derivation's LaTeX
    assert len(glyphs(plain)) == len(glyphs(coloured))
    for a, b in zip(glyphs(plain), glyphs(coloured), strict=True):
        assert np.allclose(a.points, b.points)
    # Each symbol is its letter and its subscript (and a power typeset with it).
    expected = {body: 0 for body in (0, 1)}
    for symbol, body in theme.tex_symbols(latex).items():
        expected[body] += latex.count(symbol) * (3 if "^" in symbol else 2)
    shown = colours(coloured)
    assert (shown.count(BODY_1), shown.count(BODY_2)) == (expected[0], expected[1]) != (0, 0) \
        or key == "mu"


def test_a_symbols_letters_inside_another_symbol_are_refused() -> None:
    with pytest.raises(ValueError, match="inside another symbol"):
        theme.tex_symbols(r"\mu_1 = u_1")


@pytest.mark.parametrize("content", ["m₁ = 0.1 kg at u₁ = +2 m/s", "v₂ − v₁ = 10 m/s",
                                     "fixed: m₂/m₁ → ∞, 2u₁"])
def test_a_text_colours_each_bodys_symbols_glyph_by_glyph(tmp_path: Path, content: str
                                                          ) -> None:
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        made = theme.text(content, theme.SMALL, theme.MUTED)
        plain = Text(content, font=theme.FONT, font_size=theme.SMALL,
                     disable_ligatures=True)
    letters = [ch for ch in content if not ch.isspace()]
    assert len(glyphs(made)) == len(letters)
    for a, b in zip(glyphs(made), glyphs(plain), strict=True):  # "fi" set apart, as here
        assert np.allclose(a.points, b.points)
    body_of = {k: body for start, end, body in theme.symbol_spans(content)
               for k in range(start, end)}
    expected = [(BODY_1, BODY_2)[body_of[k]] if k in body_of else theme.MUTED.upper()
                for k, ch in enumerate(content) if not ch.isspace()]
    assert colours(made) == expected


def off_palette(scene: LessonScene) -> list[tuple[str, str]]:
    """Every glyph of every text and formula the scene showed whose colour is not a theme text
    colour, or, in a body's symbol, not that body's colour: (text, colour)."""
    allowed = {c.upper() for c in theme.TEXT_COLOURS}
    bad = []
    for shown in scene.shown_texts:
        content = shown.original_text if isinstance(shown, Text) else shown.tex_string
        bad += [(content, c) for c in colours(shown) if c not in allowed]
        body_of = {k: body for start, end, body in theme.symbol_spans(content)
                   for k in range(start, end)}
        if isinstance(shown, Text) and body_of:  # set without ligatures: a glyph a letter
            letters = [k for k, ch in enumerate(content) if not ch.isspace()]
            bad += [(content, c) for k, c in zip(letters, colours(shown), strict=True)
                    if k in body_of and c != (BODY_1, BODY_2)[body_of[k]]]
    return bad


@pytest.mark.parametrize("changed", [False, True], ids=["defaults", "changed"])
@pytest.mark.parametrize("name", LESSONS)
def test_every_text_and_formula_of_every_lesson_is_in_a_theme_text_colour(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    lessons = load_lessons(changed_lessons_file(tmp_path)) if changed else load_lessons()
    scene = built(lessons[name])
    assert scene.shown_texts and off_palette(scene) == []


def test_the_palette_check_finds_a_text_in_another_colour(tmp_path: Path) -> None:
    class Stray:
        with tempconfig({**LOW, "media_dir": str(tmp_path)}):
            shown_texts = [theme.text("0.5", theme.SMALL, theme.RAIL),
                           Text("m₁ = 1 kg", font=theme.FONT, font_size=theme.SMALL,
                                color=theme.TEXT)]

    found = off_palette(Stray())  # type: ignore[arg-type]
    assert ("0.5", theme.RAIL.upper()) in found
    assert ("m₁ = 1 kg", theme.TEXT.upper()) in found  # white, not ball 1's colour
    assert math.isclose(contrast(theme.RAIL, theme.BACKGROUND), 4.02, abs_tol=0.01)
