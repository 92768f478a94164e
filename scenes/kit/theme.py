"""The shared look of every lesson: palette, fonts, sizes, layout bands, rail, floor, balls.

Palette
-------
Okabe & Ito's colour-blind-safe palette (Okabe, M. and Ito, K., *Color Universal Design*, 2002) on
a dark background. The two ball colours (orange, sky blue) are used for balls and for nothing
else, so a checker can find a ball in a frame by its colour alone; arrows, labels and readouts use
the other colours.

Sizes
-----
The frame is Manim's 14.2 x 8 units. A learner watches the course page's player on a phone: about
640 px wide held sideways (one unit is 45 px there), 330 px held upright. The smallest text
(``SMALL``, 42) has a lowercase x-height of 14 px in the 640 px player (7 px in the 330 px one),
and a formula at ``MATH`` (84; TeX's glyphs are smaller than Pango's at one size) 18 px, and
14 px at ``MATH_SMALLEST`` (66), the least a formula shrunk to fit may keep: the rows
of a 640 x 360 render at least half covered by a line of x's, in DejaVu Sans and in TeX's
Computer Modern (tests/scenes/test_theme_sizes.py measures them). These sizes are 1.5 times the
first ones (28 and 56), whose smallest text had an x-height of 10 px there, 5 px upright.

Layout bands (scene units, top to bottom), the same in every lesson:

* the title above ``TITLE_BOTTOM``, and the pace ("slowed 10×") and g at ``SLOWED_Y``, right;
* the stage, from ``STAGE_TOP`` down to ``STAGE_BOTTOM``: the objects of the physics, large and
  central (the rail at ``RAIL_Y``, its velocity arrows above the balls and masses below them);
* the readouts, from ``READOUT_TOP`` down to ``CAPTION_SAFE_Y``: bars of momentum and energy, the
  limits, the takeaway (``TAKEAWAY_Y``), just under what they describe;
* nothing essential below ``CAPTION_SAFE_Y``, the bottom sixth of the frame: the player draws its
  captions and controls there.

Balls
-----
A lesson's balls are drawn with radii that grow with the cube root of their mass, as for balls
of one material, the heaviest of the lesson at ``BALL_RADIUS_BIG``
(:func:`ball_radii`): ``r = BALL_RADIUS_BIG * (m / m_max)^(1/3)``, at least ``BALL_RADIUS_MIN``
so that a light ball stays visible. :func:`ball_radius` is the same law for one mass against
1 kg. Only the drawn size is chosen so; the scene then gives the physics the same radius (drawn
radius divided by the scene's scale), so contact on screen is contact in the simulation.

Colours reserved for what verify finds
--------------------------------------
The ball colours (``BALL_COLOURS``) and the plot marker's colour (``MARKER``) are used for
nothing else. A bar standing for a ball's share of a total uses a dimmed ball colour
(``BALL_SHARE_COLOURS``), far enough from the ball's own (more than 100 in 8-bit RGB, against the
checker's tolerance of 40) never to be taken for it.

Text colours
------------
Every text and formula is drawn in one of ``TEXT_COLOURS``, each at least ``MIN_CONTRAST``
(4.5:1, WCAG 2.1 AA for text) against ``BACKGROUND`` (tests/scenes/test_theme_colours.py).
``HIGHLIGHT`` writes the numbers put into formulas, in the thin strokes of TeX's digits: it is
Okabe and Ito's bluish green made lighter, to 7:1 (AAA), because at 5.4:1 it read as dim.

Symbols carry their body's colour
---------------------------------
The symbols of body 1 and body 2 (m₁, u₁, v₁ and m₂, u₂, v₂; in LaTeX ``m_1``, ``u_1^{2}``, ...)
are drawn in ``SYMBOL_COLOURS``, in every text (:func:`text`) and formula (:func:`formula`), by
the kit: each is its ball's hue made lighter, so that a learner ties the symbol to its ball,
more than 100 in 8-bit RGB from the ball's own colour (as the share colours) so that verify
never takes a symbol for a ball. Only the colour changes, never the glyphs' layout: a formula
is typeset once with the symbols marked as groups (Manim's ``substrings_to_isolate``, which
adds no box), and a text's glyphs are coloured one by one after Pango laid them out.
Capital M and a bare m name different bodies in different lessons (the dart, the tennis
ball), so they are a lesson's to colour, not the kit's.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Sequence
from typing import Any, TypeVar

from manim import (
    DOWN,
    LEFT,
    RIGHT,
    Circle,
    Line,
    MathTex,
    Mobject,
    Rectangle,
    Text,
    VGroup,
)
from manim.mobject.svg.svg_mobject import VMobjectFromSVGPath

__all__ = [
    "ARROW",
    "BACKGROUND",
    "BALL_COLOURS",
    "BALL_RADIUS_1KG",
    "BALL_RADIUS_BIG",
    "BALL_RADIUS_MAX",
    "BALL_RADIUS_MIN",
    "BALL_SHARE_COLOURS",
    "BODY",
    "CAPTION_SAFE_Y",
    "FLOOR",
    "FONT",
    "FRAME_LEFT",
    "FRAME_RIGHT",
    "HIGHLIGHT",
    "LABEL",
    "LIMIT",
    "LOST",
    "MARKER",
    "MATH",
    "MATH_SMALLEST",
    "MIN_CONTRAST",
    "MUTED",
    "RAIL",
    "RAIL_HALF_WIDTH",
    "RAIL_Y",
    "READOUT_TOP",
    "SLOWED_Y",
    "SMALL",
    "STAGE_BOTTOM",
    "STAGE_TOP",
    "SYMBOL_COLOURS",
    "TAKEAWAY_WIDTH",
    "TAKEAWAY_Y",
    "TEXT",
    "TEXT_CACHE_SIZE",
    "TEXT_COLOURS",
    "TITLE",
    "TITLE_BOTTOM",
    "TITLE_Y",
    "WALL_THICKNESS",
    "ball",
    "ball_radii",
    "ball_radius",
    "block",
    "fit_width",
    "floor",
    "formula",
    "lines",
    "rail",
    "slowed_label",
    "symbol_spans",
    "tex_symbols",
    "text",
    "wall",
    "wrapped",
]

_Glyphs = TypeVar("_Glyphs", bound=Mobject)
#: Distinct texts, and formulas, kept per process (a lesson shows a few dozen).
TEXT_CACHE_SIZE = 512

# Okabe-Ito colours.
ORANGE = "#E69F00"
SKY_BLUE = "#56B4E9"
BLUISH_GREEN = "#009E73"
YELLOW = "#F0E442"
BLUE = "#0072B2"
VERMILLION = "#D55E00"
REDDISH_PURPLE = "#CC79A7"

BACKGROUND = "#111418"
TEXT = "#F2F2F2"
MUTED = "#A8A8A8"
#: Ball colours, in body order (ball 1, ball 2). Reserved for balls.
BALL_COLOURS = (ORANGE, SKY_BLUE)
#: A ball's share of a total in a bar chart: its colour dimmed (RGB distance 112 and 118).
BALL_SHARE_COLOURS = ("#8A5F00", "#33708F")
#: The dot that moves along a plot. Reserved for it (verify finds it by this colour).
MARKER = VERMILLION
# White arrows: their antialiased and chroma-subsampled edges stay grey, never ball-coloured
# (yellow edges decode close to orange in H.264).
ARROW = TEXT
#: Okabe-Ito bluish green, lighter: the numbers put into formulas (see "Text colours").
HIGHLIGHT = "#00BA88"
LIMIT = REDDISH_PURPLE
#: The symbols of ball 1 and ball 2 in texts and formulas: each ball's hue, lighter (RGB
#: distance 135 and 117 from the ball colours; see "Symbols carry their body's colour").
SYMBOL_COLOURS = ("#FFD27A", "#BDE6FF")
#: Every colour a text or formula may be drawn in.
TEXT_COLOURS = (TEXT, MUTED, HIGHLIGHT, LIMIT, *SYMBOL_COLOURS)
#: Least contrast of a text colour against the background (WCAG 2.1 AA for text).
MIN_CONTRAST = 4.5
RAIL = "#6E7681"
FLOOR = "#8B949E"
WALL_FILL = "#262C33"
#: Kinetic energy lost, in the energy bars.
LOST = "#4A4F57"

FONT = "DejaVu Sans"
TITLE = 60
BODY = 48
LABEL = 45
SMALL = 42
MATH = 84
#: The smallest a formula may be drawn, shrunk to fit its room: the x-height of ``SMALL`` text.
MATH_SMALLEST = 66

TITLE_Y = 3.55
TITLE_BOTTOM = 3.15
SLOWED_Y = 2.85
STAGE_TOP = 3.1
RAIL_Y = 0.9
STAGE_BOTTOM = -0.65
READOUT_TOP = -0.75
#: The bottom sixth of the frame (y from -4 to -4 + 8/6): the player's captions and controls.
CAPTION_SAFE_Y = -4.0 + 8.0 / 6.0
TAKEAWAY_Y = -1.75
RAIL_HALF_WIDTH = 6.7
TAKEAWAY_WIDTH = 13.6
#: Left and right edges of the usable frame (the frame itself ends at +-7.11).
FRAME_LEFT = -7.0
FRAME_RIGHT = 7.0

BALL_RADIUS_1KG = 0.55
#: Drawn radius of the heaviest ball of a lesson.
BALL_RADIUS_BIG = 0.62
BALL_RADIUS_MIN = 0.2
BALL_RADIUS_MAX = 1.1

ARROW_STROKE = 6
WALL_THICKNESS = 0.3
RAIL_STROKE = 3


def ball_radius(m: float) -> float:
    """Drawn radius in scene units of a ball of mass ``m`` kg (cube-root law, clamped)."""
    if not (math.isfinite(m) and m > 0):
        raise ValueError(f"m must be a finite mass > 0 kg, got {m!r}")
    r = BALL_RADIUS_1KG * float(m) ** (1.0 / 3.0)
    return float(min(max(r, BALL_RADIUS_MIN), BALL_RADIUS_MAX))


def ball_radii(*masses: float, big: float = BALL_RADIUS_BIG) -> tuple[float, ...]:
    """Drawn radii in scene units of a lesson's balls: the heaviest ``big``, the others by the
    cube root of their mass ratio to it, at least ``BALL_RADIUS_MIN``."""
    for m in masses:
        if not (math.isfinite(m) and m > 0):
            raise ValueError(f"every mass must be finite and > 0 kg, got {m!r}")
    if not masses:
        raise ValueError("ball_radii needs at least one mass")
    heaviest = max(masses)
    return tuple(max(big * (float(m) / heaviest) ** (1.0 / 3.0), BALL_RADIUS_MIN)
                 for m in masses)


def ball(radius: float, colour: str) -> Circle:
    """A filled ball without outline: its drawn edge is exactly ``radius`` from its centre."""
    return Circle(radius=radius, fill_color=colour, fill_opacity=1.0, stroke_width=0)


def block(half_width: float, height: float, colour: str) -> Rectangle:
    """A filled block without outline (a body that is not a ball): its drawn faces are exactly
    ``half_width`` from its centre along the rail."""
    return Rectangle(width=2 * half_width, height=height, fill_color=colour, fill_opacity=1.0,
                     stroke_width=0)


def _without_svg_paths(glyphs: _Glyphs) -> _Glyphs:
    """``glyphs`` without the parsed SVG paths their outlines were made from.

    Manim keeps each glyph's svgelements path after turning it into points, and every copy of
    the mobject deep-copies them (each Transform, FadeIn and FadeOut copies what it animates):
    for text they are most of a copy's work, and copying is much of a lesson's build
    (docs/BENCHMARKS.md, section 2, "Measured once").
    Nothing reads a path once the points exist (Manim generates points once, at creation); an
    attribute deleted, not emptied, makes any later reader fail loudly.
    """
    for part in glyphs.get_family():
        if isinstance(part, VMobjectFromSVGPath) and hasattr(part, "path_obj"):
            del part.path_obj
    return glyphs


#: A body's symbol in a text: m, u or v with the subscript 1 or 2, not inside a word.
_TEXT_SYMBOL = re.compile(r"(?<![^\W\d_])[muv]([₁₂])")
#: The same in LaTeX as the derivations print it (``m_1``, ``u_{2}``), with its power if it has
#: one (``u_1^{2}``: the power is typeset with the symbol, so it is marked with it).
_TEX_SYMBOL = re.compile(r"(?<![\\A-Za-z])[muv]_(?:\{([12])\}|([12]))(?:\^(?:\{[^{}]*\}|[0-9]))?")


def symbol_spans(content: str) -> list[tuple[int, int, int]]:
    """``(start, end, body)`` of each body's symbol in a text (body 0 or 1)."""
    return [(m.start(), m.end(), "₁₂".index(m[1])) for m in _TEXT_SYMBOL.finditer(content)]


def tex_symbols(latex: str) -> dict[str, int]:
    r"""Each body's symbol in a formula's LaTeX, as written there, and its body (0 or 1).

    Manim finds what it isolates by plain search, earliest and longest first; a symbol's
    letters inside something else (``\mu_1``) would be coloured too, so that is refused."""
    found = {m[0]: int(m[1] or m[2]) - 1 for m in _TEX_SYMBOL.finditer(latex)}
    spans = [(m.start(), m.end()) for m in _TEX_SYMBOL.finditer(latex)]
    # Manim's search (MathTex._locate_first_match), replayed: it must find exactly those.
    searched, at = [], 0
    while found:
        hits = [(latex.find(k, at), -len(k)) for k in found if latex.find(k, at) >= 0]
        if not hits:
            break
        start, length = min(hits)
        searched.append((start, start - length))
        at = start - length
    if searched != spans:
        raise ValueError(f"formula {latex!r}: a body's symbol's letters also stand inside "
                         "another symbol; colouring them would colour that one too")
    return found


def _coloured_symbols(made: Text, content: str) -> Text:
    """``made`` with each body's symbol in its colour, glyph by glyph: a text's glyphs are its
    characters other than spaces, in order, when nothing is set as a ligature (and with
    ligatures off Manim keeps an empty placeholder for each space, so one per character)."""
    if len(made.submobjects) == len(content):
        index = {k: k for k in range(len(content))}
    else:
        index = {k: n for n, k in enumerate(k for k, ch in enumerate(content)
                                            if not ch.isspace())}
    for start, end, body in symbol_spans(content):
        for k in range(start, end):
            made.submobjects[index[k]].set_color(SYMBOL_COLOURS[body])
    return made


@functools.lru_cache(maxsize=TEXT_CACHE_SIZE)
def _made_text(content: str, size: int, colour: str, options: tuple[tuple[str, Any], ...]
               ) -> Text:
    made = Text(content, font=FONT, font_size=size, color=colour, **dict(options))
    if symbol_spans(content) and len(made.submobjects) != len(made.text):
        # Pango set letters as one glyph ("fi"): apart, each glyph is one character again.
        made = Text(content, font=FONT, font_size=size, color=colour,
                    **{**dict(options), "disable_ligatures": True})
    return _without_svg_paths(_coloured_symbols(made, content))


def text(content: str, size: int = BODY, colour: str = TEXT, **kwargs: object) -> Text:
    """Text in the lesson font (Pango, no LaTeX); each body's symbol in its colour.

    Each distinct text is made once per process and copied (as Manim's own SVG cache does for
    formulas): parsing Pango's SVG is most of the cost, a copy a tenth of it, and many texts
    recur (labels, numbers, and every lesson a render worker builds after its first)."""
    options = tuple(sorted(kwargs.items()))
    try:
        made = _made_text(content, size, colour, options)
    except TypeError:  # an option that cannot be a cache key (a dict of colours, say)
        return _made_text.__wrapped__(content, size, colour, options)  # made for this call only
    return made.copy()


@functools.lru_cache(maxsize=TEXT_CACHE_SIZE)
def _made_formula(latex: str, colour: str, size: int) -> MathTex:
    # Not in Manim's own SVG cache: this function's cache holds each formula once already, and
    # Manim's would first deep-copy the new glyphs with their parsed paths (0.1 s a formula).
    # The symbols are isolated (marked groups in the one compile, no box of their own) and
    # coloured; tex_string stays the derivation's LaTeX.
    symbols = tex_symbols(latex)
    return _without_svg_paths(MathTex(
        latex, font_size=size, color=colour, use_svg_cache=False,
        substrings_to_isolate=list(symbols),
        tex_to_color_map={symbol: SYMBOL_COLOURS[body] for symbol, body in symbols.items()}))


def formula(latex: str, colour: str = TEXT, size: int = MATH) -> MathTex:
    """A formula: the LaTeX of a checked derivation step (never typed in a scene); each
    body's symbol in its colour.

    Made once per process and copied, as :func:`text` is: Manim's own SVG cache would copy its
    glyphs with their parsed paths each time (see :func:`_without_svg_paths`)."""
    return _made_formula(latex, colour, size).copy()


def slowed_label(content: str) -> Text:
    """The pace (and g) in the top right corner, under the title."""
    label = text(content, SMALL, MUTED)
    label.move_to((FRAME_RIGHT, SLOWED_Y, 0.0), aligned_edge=RIGHT)
    return label


def rail(y: float = RAIL_Y, x0: float = -RAIL_HALF_WIDTH,
         x1: float = RAIL_HALF_WIDTH) -> Line:
    """The straight rail the bodies move along, from ``x0`` to ``x1``: a thin line through
    their centres."""
    return Line((x0, y, 0.0), (x1, y, 0.0), color=RAIL, stroke_width=RAIL_STROKE)


def floor(y: float, x0: float, x1: float, hatch: float = 0.22) -> VGroup:
    """A floor whose top surface is the line ``y`` from ``x0`` to ``x1``, hatched below."""
    surface = Line((x0, y, 0.0), (x1, y, 0.0), color=FLOOR, stroke_width=4)
    n = max(int((x1 - x0) / hatch), 1)
    hatches = VGroup(*[
        Line((x0 + (k + 1) * hatch, y, 0.0), (x0 + k * hatch, y - hatch, 0.0),
             color=FLOOR, stroke_width=2)
        for k in range(n)
    ])
    return VGroup(surface, hatches)


def wall(x: float, y0: float, y1: float, thickness: float = WALL_THICKNESS,
         hatch: float = 0.22) -> VGroup:
    """A fixed wall whose contact face is the vertical line ``x`` (the wall lies to its right)."""
    face = Line((x, y0, 0.0), (x, y1, 0.0), color=FLOOR, stroke_width=4)
    # Opaque, so the rail ends at the wall's face.
    body = Rectangle(width=thickness, height=y1 - y0, stroke_width=0,
                     fill_color=WALL_FILL, fill_opacity=1.0)
    body.move_to((x + thickness / 2, (y0 + y1) / 2, 0.0))
    n = max(int((y1 - y0) / hatch), 1)
    hatches = VGroup(*[
        Line((x, y0 + k * hatch, 0.0), (x + thickness, y0 + (k + 1) * hatch, 0.0),
             color=FLOOR, stroke_width=2)
        for k in range(n)
    ])
    return VGroup(body, face, hatches)


def fit_width(mobject: Mobject, width: float = TAKEAWAY_WIDTH) -> Mobject:
    """Shrink ``mobject`` to ``width`` scene units if it is wider (never enlarge it)."""
    if mobject.width > width:
        mobject.scale_to_fit_width(width)
    return mobject


def lines(content: Sequence[str], size: int = BODY, colour: str = TEXT,
          width: float = TAKEAWAY_WIDTH) -> VGroup:
    """Lines of text stacked and centred; a line wider than ``width`` is broken at spaces
    into as many lines as it needs (:func:`wrapped`), not shrunk, so it keeps ``size``."""
    rows = [row for line in content for row in wrapped(line, size, colour, width)]
    group = VGroup(*rows)
    group.arrange(DOWN, buff=0.18)
    return group


def wrapped(content: str, size: int = BODY, colour: str = TEXT,
            width: float = TAKEAWAY_WIDTH) -> VGroup:
    """``content`` broken into lines at spaces so that each line is at most ``width`` wide
    (a word wider than that stands on a line of its own, shrunk), stacked and left-aligned."""
    rows: list[str] = []
    for word in content.split():
        trial = f"{rows[-1]} {word}" if rows else word
        if rows and text(trial, size, colour).width <= width:
            rows[-1] = trial
        else:
            rows.append(word)
    group = VGroup(*[text(row, size, colour) for row in rows])
    group.arrange(DOWN, aligned_edge=LEFT, buff=0.18)
    fit_width(group, width)
    return group
