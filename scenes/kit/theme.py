"""The shared look of every lesson: palette, fonts, sizes, layout bands, track, floor, balls.

Palette
-------
Okabe & Ito's colour-blind-safe palette (Okabe, M. and Ito, K., *Color Universal Design*, 2002) on
a dark background. The two ball colours (orange, sky blue) are used for balls and for nothing
else, so a checker can find a ball in a frame by its colour alone; arrows, labels and readouts use
the other colours.

Sizes
-----
The frame is Manim's 14.2 x 8 units. At 854 x 480 one unit is 60 px, so the smallest text size
used (``SMALL``, 24) is about 16 px high: the floor for legibility at 480p.

Layout bands (scene units, top to bottom): title above ``TITLE_Y``; readouts between the title and
the track; the track at ``TRACK_Y``; labels under it; the takeaway at ``TAKEAWAY_Y``. The strip
below ``CAPTION_SAFE_Y`` stays empty because players draw the captions there.

Balls
-----
A ball's drawn radius grows with the cube root of its mass, as for balls of one material:
``r = BALL_RADIUS_1KG * (m / 1 kg)^(1/3)``, clamped to ``[BALL_RADIUS_MIN, BALL_RADIUS_MAX]``
scene units so that a 1e-3 kg ball stays visible and a 1e3 kg ball stays on screen. Only the drawn
size is clamped; the scene then gives the physics the same radius (drawn radius divided by the
scene's scale), so contact on screen is contact in the simulation.
"""

from __future__ import annotations

import math

from manim import (
    Circle,
    Line,
    Mobject,
    Rectangle,
    Text,
    VGroup,
)

__all__ = [
    "ARROW",
    "BACKGROUND",
    "BALL_COLOURS",
    "BALL_RADIUS_1KG",
    "BALL_RADIUS_MAX",
    "BALL_RADIUS_MIN",
    "BODY",
    "CAPTION_SAFE_Y",
    "FLOOR",
    "FONT",
    "FRAME_RIGHT",
    "HIGHLIGHT",
    "LABEL",
    "LIMIT",
    "MUTED",
    "READOUT_Y",
    "SLOWED_Y",
    "SMALL",
    "TAKEAWAY_WIDTH",
    "TAKEAWAY_Y",
    "TEXT",
    "TITLE",
    "TITLE_Y",
    "TRACK",
    "TRACK_HALF_WIDTH",
    "TRACK_Y",
    "WALL_THICKNESS",
    "ball",
    "ball_radius",
    "fit_width",
    "floor",
    "text",
    "track",
    "wall",
]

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
# White arrows: their antialiased and chroma-subsampled edges stay grey, never ball-coloured
# (yellow edges decode close to orange in H.264).
ARROW = TEXT
HIGHLIGHT = BLUISH_GREEN
LIMIT = REDDISH_PURPLE
TRACK = "#6E7681"
FLOOR = "#8B949E"
WALL_FILL = "#262C33"

FONT = "DejaVu Sans"
TITLE = 40
BODY = 28
LABEL = 26
SMALL = 24

TITLE_Y = 3.45
TRACK_Y = -0.55
READOUT_Y = 2.6
SLOWED_Y = 3.02
TAKEAWAY_Y = -2.75
CAPTION_SAFE_Y = -3.25
TRACK_HALF_WIDTH = 6.6
TAKEAWAY_WIDTH = 13.4
#: Right edge of the usable frame (the frame itself ends at 7.11).
FRAME_RIGHT = 7.0

BALL_RADIUS_1KG = 0.40
BALL_RADIUS_MIN = 0.16
BALL_RADIUS_MAX = 0.95

ARROW_STROKE = 6
WALL_THICKNESS = 0.3
TRACK_STROKE = 3


def ball_radius(m: float) -> float:
    """Drawn radius in scene units of a ball of mass ``m`` kg (cube-root law, clamped)."""
    if not (math.isfinite(m) and m > 0):
        raise ValueError(f"m must be a finite mass > 0 kg, got {m!r}")
    r = BALL_RADIUS_1KG * float(m) ** (1.0 / 3.0)
    return float(min(max(r, BALL_RADIUS_MIN), BALL_RADIUS_MAX))


def ball(radius: float, colour: str) -> Circle:
    """A filled ball without outline: its drawn edge is exactly ``radius`` from its centre."""
    return Circle(radius=radius, fill_color=colour, fill_opacity=1.0, stroke_width=0)


def text(content: str, size: int = BODY, colour: str = TEXT, **kwargs: object) -> Text:
    """Text in the lesson font (Pango, no LaTeX)."""
    return Text(content, font=FONT, font_size=size, color=colour, **kwargs)  # type: ignore[arg-type]


def track(y: float = TRACK_Y, x0: float = -TRACK_HALF_WIDTH,
          x1: float = TRACK_HALF_WIDTH) -> Line:
    """The straight track from ``x0`` to ``x1``: a thin line through the balls' centres."""
    return Line((x0, y, 0.0), (x1, y, 0.0), color=TRACK, stroke_width=TRACK_STROKE)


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
    # Opaque, so the track ends at the wall's face.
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
