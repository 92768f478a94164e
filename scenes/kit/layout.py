"""The layout check: after every animation, every text and formula on screen can be read.

:class:`scenes.kit.timeline.TimelineScene` runs :func:`violations` after every ``play`` and
``wait`` (and :mod:`scenes.kit.motion` and :mod:`scenes.kit.markers` after every ``advance`` and
marker move), on the mobjects the frame ends with, in a build without video as in a render (it
is geometry: no pixel is drawn). What it asks of every ``Text`` and ``MathTex`` on screen:

* **Inside the usable frame**: between ``theme.FRAME_LEFT`` and ``theme.FRAME_RIGHT``, under the
  frame's top edge and above ``theme.CAPTION_SAFE_Y`` (the bottom sixth is the player's, for its
  captions and controls). A glyph past an edge is cut off or hidden under the player's
  controls.
* **Clear of every other text and formula**, and **of every drawn body** (a ball, a block, a
  plot's marker: what verify finds by its colour, and what a label covering it would hide).
* **Not smaller than legible**: a text drawn at least at ``theme.SMALL``, a formula at least at
  ``theme.MATH_SMALLEST`` (a lowercase x-height of 14 px in a 640 px wide player), however it
  was shrunk to fit.
* **No cross-fade of texts over each other** unless declared: a play that fades a text out
  where it fades another in shows both, half drawn, one over the other (:func:`crossings`:
  the leaving text where it was against the arriving one where it ends). A text replaced by
  its twin (the same words, the same glyphs in the same place) is not a cross-fade.

What "overlap" means
--------------------
Each text is its glyphs, each glyph the box of its own outline (the points of its Bezier curves:
a letter's outline passes through its extremes, so the box is the glyph's extent, a fraction
bar's box is the bar). Two texts overlap when a glyph of one comes closer than
:data:`CLEARANCE` to a glyph of the other, along both axes at once: their boxes, each grown by
half the clearance, intersect. So two lines stacked with the kit's gaps never overlap, however
their loose boxes (a line's ascender and descender room) would, and two glyphs that touch, or
nearly, do: in a 640 px wide player a unit is 45 px, and glyphs a pixel or two apart merge
into one shape. A glyph overlaps a ball when its box comes closer than the clearance to the disc, a
block or marker when it does to its box. A text's glyphs are never compared with each other
(a formula's glyphs are TeX's layout).

Texts whose glyphs are all transparent are not on screen (nothing draws them).

An overlap that is meant is declared where it is made, with
:meth:`scenes.kit.timeline.TimelineScene.allow_overlap` (two mobjects, each holding a text,
formula or body, and why); a declaration that no frame needed fails the lesson at its end, so
declarations cannot outlive their reason. A frame that breaks the rules fails the lesson with
:class:`LayoutError`, which names both texts (or the text and the edge), where, and the time in
the video; the pipeline publishes only finished renders.

Lessons whose layout is known to fail are in :data:`LAYOUT_PENDING` (see there): their
violations are recorded, not raised.
"""

from __future__ import annotations

import functools
import tomllib
import weakref
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np
from manim import Circle, Mobject, Text, config
from manim.constants import DEFAULT_FONT_SIZE, SCALE_FACTOR_PER_FONT_POINT
from manim.mobject.text.tex_mobject import SingleStringMathTex
from manim.mobject.text.text_mobject import TEXT_MOB_SCALE_FACTOR

from scenes.kit import theme
from scenes.kit.lessons import DEFAULT_LESSONS_FILE
from scenes.kit.params import LessonError

__all__ = [
    "CLEARANCE",
    "EDGE_SLACK",
    "LAYOUT_PENDING",
    "SHOWN_CHARS",
    "SIZE_SLACK",
    "Glyphs",
    "LayoutError",
    "Violation",
    "crossings",
    "describe",
    "drawn_size",
    "glyphs_of",
    "is_pending",
    "texts_in",
    "violations",
]

#: Closest two glyphs of different texts (or a glyph and a body) may come, in scene units,
#: along both axes at once: about 2 px in a 640 px wide player (45 px a unit), closer than
#: which two glyphs read as one shape; the gaps the kit leaves between texts are twice that
#: and more (the lines of a takeaway, the rows of a table, a tick's number and its axis).
CLEARANCE = 0.05
#: How far a glyph may reach past an edge of the usable frame (scene units): rounding only (a
#: text aligned to the edge exactly).
EDGE_SLACK = 1e-6
#: A text is named in a message by its first characters.
SHOWN_CHARS = 40
#: How much under its least size a text may be drawn: rounding only.
SIZE_SLACK = 1e-3

#: Lessons whose frames are known to break the layout check: their violations are recorded in
#: ``scene.layout_violations`` instead of failing the render, so that the suite stays green
#: while their layouts are redone (``python tests/layout_report.py`` lists what each still
#: breaks; tests/scenes/test_layout.py fails when a listed lesson passes, so that it leaves
#: this set). A scene that draws a pending lesson's scene (a subclass of it) is pending too,
#: whatever its lesson. This set must end empty: it is the list of lessons still to fix, not an
#: exemption.
LAYOUT_PENDING: frozenset[str] = frozenset({
    "ball-stack-drop",
})


def is_pending(lesson: str, scene: type, *, own_scene: str | None = None) -> bool:
    """Whether faults of ``lesson`` drawn by ``scene`` are recorded instead of raised: the
    lesson is in :data:`LAYOUT_PENDING`, or ``scene`` draws a pending lesson's scene.

    ``own_scene``, the lesson's scene in the lessons file: when ``scene`` draws that scene and
    no other lesson's, the answer needs no lessons file, which a render then does not read (a
    file a render reads is one of its inputs: editing another lesson would render this one
    again)."""
    if lesson in LAYOUT_PENDING:
        return True
    if not LAYOUT_PENDING:
        return False
    drawn = {k.__name__ for k in scene.__mro__ if _is_lesson_scene(k)}
    if own_scene is not None and drawn <= {own_scene}:
        return False
    return bool({k.__name__ for k in scene.__mro__} & _scenes_of(LAYOUT_PENDING))


def _is_lesson_scene(cls: type) -> bool:
    """A class of a scene file (``scenes/<lesson>.py``), not of the kit or of a test."""
    module = cls.__module__
    return module.startswith("scenes.") and not module.startswith(("scenes.kit.",
                                                                    "scenes.speech."))


@functools.lru_cache(maxsize=4)
def _scenes_of(lessons: frozenset[str]) -> frozenset[str]:
    """The scenes of ``lessons`` in the lessons file (its tables read, nothing checked)."""
    tables = tomllib.loads(DEFAULT_LESSONS_FILE.read_text(encoding="utf-8"))["lessons"]
    return frozenset(tables[name]["scene"] for name in lessons if name in tables)


class LayoutError(LessonError):
    """A frame of a lesson that cannot be read: two texts overlap, a text covers a body or
    leaves the usable frame. The message names both, where and when, and the fix."""


@dataclass(frozen=True)
class Glyphs:
    """A text on screen as the layout check sees it: the mobject, the box of each glyph
    (``(n, 4)``: x0, y0, x1, y1) and the box of them all."""

    mobject: Mobject
    boxes: np.ndarray
    box: np.ndarray


@dataclass(frozen=True)
class Violation:
    """One broken rule in one frame: ``kind`` is "overlap" (``first`` and ``second`` texts),
    "crossfade" (``first`` fades out over ``second`` fading in, in the same play; ``edge`` says
    from when to when), "body" (``first`` a text, ``second`` a drawn body), "edge" (``first``
    a text, ``edge`` the band it leaves) or "size" (``first`` drawn too small); ``where`` is
    the scene point of the overlap or of the glyph farthest out; ``detail`` says by how much;
    ``at_s`` is the time in the video (a cross-fade's start)."""

    kind: str
    first: Mobject
    second: Mobject | None
    edge: str
    where: tuple[float, float]
    detail: str
    at_s: float

    @property
    def key(self) -> tuple[str, int, int, str]:
        """The same fault in later frames has the same key."""
        return (self.kind, id(self.first), id(self.second), self.edge)

    @property
    def pair(self) -> frozenset[int]:
        """The ids of the two mobjects that overlap (what a declaration names)."""
        return frozenset((id(self.first), id(self.second)))

    def message(self) -> str:
        """The fault in words, with the fix."""
        x, y = self.where
        place = f"at ({x:.2f}, {y:.2f})"
        when = f"at {self.at_s:.2f} s of the video"
        if self.kind == "crossfade":
            return (f"{self.edge} s of the video, {describe(self.first)} fades out over "
                    f"{describe(self.second)}, which fades in, {place}: {self.detail}; fade one "
                    "out before the other comes in, or, if the cross-fade is meant, declare it "
                    "where it is made: self.allow_overlap(a, b, why=...)")
        if self.kind == "edge":
            return (f"{when}, {describe(self.first)} leaves the usable frame: {self.detail} "
                    f"({place}); move it, or give it room")
        if self.kind == "size":
            return (f"{when}, {describe(self.first)} is too small to read on a phone "
                    f"({place}): {self.detail}; give it room instead of shrinking it")
        what = "the drawn body " + repr(self.second) if self.kind == "body" else \
            describe(self.second) if self.second is not None else "?"
        return (f"{when}, {describe(self.first)} overlaps {what} {place}: {self.detail}; move "
                "one of them, or, if the overlap is meant (a cross-fade), declare it where it is "
                "made: self.allow_overlap(a, b, why=...)")


def is_text(mobject: Mobject) -> bool:
    """Whether ``mobject`` is a text or a formula (a ``MathTex`` is a ``SingleStringMathTex``)."""
    return isinstance(mobject, Text | SingleStringMathTex)


def texts_in(mobjects: Iterable[Mobject], seen: set[int] | None = None) -> Iterator[Mobject]:
    """The texts and formulas in ``mobjects`` and their families, outermost only (a formula's
    parts are the formula), each once; ``seen`` collects the ids of every other mobject met."""
    seen = set() if seen is None else seen
    stack = list(mobjects)[::-1]
    while stack:
        mobject = stack.pop()
        if id(mobject) in seen:
            continue
        seen.add(id(mobject))
        if is_text(mobject):
            yield mobject
        else:
            stack.extend(reversed(mobject.submobjects))


def describe(mobject: Mobject | None) -> str:
    """A text named by its content ("formula 'v_1 = …'", "text 'm₁ = 0.1 kg'")."""
    if mobject is None:
        return "nothing"
    if isinstance(mobject, Text):
        kind, content = "text", mobject.original_text
    elif isinstance(mobject, SingleStringMathTex):
        kind, content = "formula", mobject.tex_string
    else:
        return repr(mobject)
    content = " ".join(content.split())
    if len(content) > SHOWN_CHARS:
        content = content[:SHOWN_CHARS - 1] + "…"
    return f"{kind} {content!r}"


#: The glyphs of each text last measured, with the point arrays they were measured from:
#: Manim replaces a mobject's point array whenever it moves or scales it, so the same arrays
#: mean the same glyphs (the check runs after every play, on texts that mostly stay put).
_MEASURED: weakref.WeakKeyDictionary[Mobject, tuple[tuple[np.ndarray, ...], Glyphs | None]] = \
    weakref.WeakKeyDictionary()


def glyphs_of(text: Mobject) -> Glyphs | None:
    """The glyph boxes of ``text`` (None if it has no glyph with points)."""
    # The family walked by hand: Manim's get_family also removes repeats, which a text has
    # none of, at several times the cost.
    parts, stack = [], [text]
    while stack:
        part = stack.pop()
        if len(part.points):
            parts.append(part.points)
        stack.extend(reversed(part.submobjects))
    known = _MEASURED.get(text)
    if known is not None and len(known[0]) == len(parts) and \
            all(a is b for a, b in zip(known[0], parts, strict=True)):
        return known[1]
    measured = _measure(text, parts)
    _MEASURED[text] = (tuple(parts), measured)
    return measured


def _measure(text: Mobject, parts: list[np.ndarray]) -> Glyphs | None:
    """The glyph boxes of ``text`` from the point arrays of its family."""
    if not parts:
        return None
    points = np.concatenate(parts)[:, :2]
    starts = np.cumsum([0] + [len(p) for p in parts[:-1]])
    lows = np.minimum.reduceat(points, starts, axis=0)
    highs = np.maximum.reduceat(points, starts, axis=0)
    # A text set without ligatures keeps an empty dot for each space: no glyph.
    drawn = np.any(highs > lows, axis=1)
    if not drawn.any():
        return None
    lows, highs = lows[drawn], highs[drawn]
    boxes = np.concatenate([lows, highs], axis=1)
    box = np.array([*lows.min(axis=0), *highs.max(axis=0)])
    return Glyphs(text, boxes, box)


def _visible(mobject: Mobject) -> bool:
    """Whether any part of ``mobject`` draws anything (fill or stroke not fully transparent)."""
    for part in mobject.get_family():
        fill = getattr(part, "fill_rgbas", None)
        stroke = getattr(part, "stroke_rgbas", None)
        if fill is not None and len(fill) and float(np.max(fill[:, 3])) > 0:
            return True
        width = getattr(part, "stroke_width", 0) or 0
        if stroke is not None and len(stroke) and width > 0 and float(np.max(stroke[:, 3])) > 0:
            return True
    return False


def _grown(boxes: np.ndarray, by: float) -> np.ndarray:
    grown: np.ndarray = boxes + np.array([-by, -by, by, by])
    return grown


def _box_overlaps(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``(len(a), len(b))``: whether boxes of ``a`` and ``b`` intersect (with area)."""
    return ((a[:, None, 0] < b[None, :, 2]) & (b[None, :, 0] < a[:, None, 2])
            & (a[:, None, 1] < b[None, :, 3]) & (b[None, :, 1] < a[:, None, 3]))


def _overlap_between(a: Glyphs, b: Glyphs) -> tuple[tuple[float, float], str] | None:
    """Where the glyphs of ``a`` and ``b`` come closer than the clearance, if they do."""
    hit = _box_overlaps(_grown(a.boxes, CLEARANCE / 2), _grown(b.boxes, CLEARANCE / 2))
    if not hit.any():
        return None
    i, j = np.argwhere(hit)[0]
    ga, gb = a.boxes[i], b.boxes[j]
    x0, y0 = max(ga[0], gb[0]), max(ga[1], gb[1])
    x1, y1 = min(ga[2], gb[2]), min(ga[3], gb[3])
    if x1 > x0 and y1 > y0:
        detail = f"glyphs cross by {x1 - x0:.3f} x {y1 - y0:.3f} units"
    else:
        detail = (f"glyphs {max(x0 - x1, y0 - y1, 0.0):.3f} units apart, closer than the "
                  f"{CLEARANCE} units a phone's screen needs between them")
    return ((x0 + x1) / 2, (y0 + y1) / 2), detail


def _body_shape(body: Mobject) -> tuple[str, np.ndarray, np.ndarray]:
    """("disc", [cx, cy, r], box) for a ball or marker, ("box", box, box) for a block; box is
    [x0, y0, x1, y1]."""
    # A body drawn as a group (a trolley with its bumper) is the box of its visible parts: an
    # invisible frame that centres it is not there to be hidden.
    drawn = [m for m in body.family_members_with_points() if _visible(m)] or \
        body.family_members_with_points()
    if not drawn:
        raise ValueError(f"a drawn body has no points to box: {body!r}")
    points = np.concatenate([m.points[:, :2] for m in drawn])
    box = np.array([*points.min(axis=0), *points.max(axis=0)])
    if isinstance(body, Circle):
        return "disc", np.array([(box[0] + box[2]) / 2, (box[1] + box[3]) / 2,
                                 (box[2] - box[0]) / 2]), box
    return "box", box, box


def _on_body(text: Glyphs, shape: str, geometry: np.ndarray
             ) -> tuple[tuple[float, float], str] | None:
    """Where a glyph of ``text`` comes closer than the clearance to a body (``_body_shape``),
    if it does."""
    if shape == "box":
        hit = _box_overlaps(_grown(text.boxes, CLEARANCE), geometry[None, :])[:, 0]
        if not hit.any():
            return None
        g = text.boxes[int(np.argmax(hit))]
        return (((max(g[0], geometry[0]) + min(g[2], geometry[2])) / 2,
                 (max(g[1], geometry[1]) + min(g[3], geometry[3])) / 2),
                "a glyph reaches into the body")
    cx, cy, r = geometry
    nearest = np.stack([np.clip(cx, text.boxes[:, 0], text.boxes[:, 2]),
                        np.clip(cy, text.boxes[:, 1], text.boxes[:, 3])], axis=1)
    distance = np.hypot(nearest[:, 0] - cx, nearest[:, 1] - cy)
    k = int(np.argmin(distance))
    if distance[k] >= r + CLEARANCE:
        return None
    return ((float(nearest[k, 0]), float(nearest[k, 1])),
            f"a glyph comes {distance[k] - r:+.2f} units from the ball's edge")


def _edges(text: Glyphs) -> Iterator[tuple[str, tuple[float, float], str]]:
    """The bands of the frame that ``text`` leaves: (edge, farthest point, how far)."""
    x0, y0, x1, y1 = text.box
    top = config.frame_height / 2
    centre_y = (y0 + y1) / 2
    centre_x = (x0 + x1) / 2
    if x0 < theme.FRAME_LEFT - EDGE_SLACK:
        yield ("left", (x0, centre_y),
               f"it reaches x = {x0:.2f}, left of the usable frame's edge x = {theme.FRAME_LEFT}")
    if x1 > theme.FRAME_RIGHT + EDGE_SLACK:
        yield ("right", (x1, centre_y), f"it reaches x = {x1:.2f}, right of the usable frame's "
                                        f"edge x = {theme.FRAME_RIGHT}")
    if y1 > top + EDGE_SLACK:
        yield ("top", (centre_x, y1), f"it reaches y = {y1:.2f}, above the frame's top y = {top}")
    if y0 < theme.CAPTION_SAFE_Y - EDGE_SLACK:
        yield ("bottom", (centre_x, y0),
               f"it reaches y = {y0:.2f}, into the bottom sixth kept for the player's captions "
               f"and controls (y < {theme.CAPTION_SAFE_Y:.2f})")


def drawn_size(glyphs: Glyphs) -> float:
    """The size a text or formula is drawn at: Manim's ``font_size`` (its made size times every
    scaling since), from the height of its glyphs, which is its height, instead of Manim's
    measure of the whole family again."""
    text = glyphs.mobject
    height = float(glyphs.box[3] - glyphs.box[1])
    if isinstance(text, Text):
        # Text.font_size, with the height known.
        return (height / text.initial_height / TEXT_MOB_SCALE_FACTOR * 2.4
                * text._font_size / DEFAULT_FONT_SIZE)
    # SingleStringMathTex.font_size, likewise.
    formula = cast(SingleStringMathTex, text)
    return height / formula.initial_height / SCALE_FACTOR_PER_FONT_POINT


def _too_small(glyphs: Glyphs) -> str | None:
    """How much smaller than legible a text is drawn, if it is."""
    text = glyphs.mobject
    size = drawn_size(glyphs)
    if isinstance(text, Text):
        least, what = theme.SMALL, "text"
    else:
        least, what = theme.MATH_SMALLEST, "formula"
    if size >= least * (1 - SIZE_SLACK):
        return None
    return (f"drawn at size {size:.1f}, under the smallest legible {what} size {least} "
            "(an x-height of 14 px in a 640 px wide player)")


def violations(texts: Sequence[Mobject], bodies: Sequence[Mobject], at_s: float
               ) -> list[Violation]:
    """Every broken rule of a frame showing ``texts`` and ``bodies`` (see the module
    docstring), at ``at_s`` seconds of the video (declared overlaps included: the scene
    knows them)."""
    found: list[Violation] = []
    shown = [g for g in (glyphs_of(t) for t in texts) if g is not None]
    for g in shown:
        small = _too_small(g)
        if small is not None:
            x0, y0, x1, y1 = g.box
            found.append(Violation("size", g.mobject, None, "", ((x0 + x1) / 2, (y0 + y1) / 2),
                                   small, at_s))
        for edge, where, detail in _edges(g):
            if _visible(g.mobject):
                found.append(Violation("edge", g.mobject, None, edge, where, detail, at_s))
    if len(shown) > 1:
        boxes = _grown(np.array([g.box for g in shown]), CLEARANCE / 2)
        near = np.triu(_box_overlaps(boxes, boxes), k=1)
        for i, j in np.argwhere(near):
            a, b = shown[i], shown[j]
            hit = _overlap_between(a, b)
            if hit is not None and _visible(a.mobject) and _visible(b.mobject):
                found.append(Violation("overlap", a.mobject, b.mobject, "", hit[0], hit[1],
                                       at_s))
    if bodies and shown:
        shapes = [_body_shape(body) for body in bodies]
        near = _box_overlaps(_grown(np.array([g.box for g in shown]), CLEARANCE),
                             np.array([box for _, _, box in shapes]))
        for i, k in np.argwhere(near):
            g, body = shown[i], bodies[k]
            hit = _on_body(g, shapes[k][0], shapes[k][1])
            if hit is not None and _visible(g.mobject):
                found.append(Violation("body", g.mobject, body, "", hit[0], hit[1], at_s))
    return found


def _twins(a: Glyphs, b: Glyphs) -> bool:
    """Whether ``a`` and ``b`` are the same words in the same place: one faded out where its
    twin fades in changes nothing on screen."""
    return (describe(a.mobject) == describe(b.mobject) and a.boxes.shape == b.boxes.shape
            and bool(np.allclose(a.boxes, b.boxes, atol=CLEARANCE)))


def crossings(leaving: Sequence[Glyphs], arriving: Sequence[Mobject], t0: float, t1: float
              ) -> list[Violation]:
    """Texts that one play fades out (``leaving``, their glyphs where they were) over texts it
    fades in (``arriving``, where they end): between ``t0`` and ``t1`` seconds of the video
    both are on screen, half drawn, one over the other (a cross-fade: to be declared)."""
    found = []
    ends = [g for g in (glyphs_of(t) for t in arriving) if g is not None]
    for a in leaving:
        for b in ends:
            if a.mobject is b.mobject or _twins(a, b):
                continue
            hit = _overlap_between(a, b)
            if hit is not None:
                found.append(Violation("crossfade", a.mobject, b.mobject,
                                       f"from {t0:.2f} s to {t1:.2f}", hit[0], hit[1], t0))
    return found
