"""Derivations on screen: the core's checked steps (``collision_core.derivations``), page by
page, each written from its own LaTeX (never typed in a scene) with its equation number beside
it.

A derivation is shown as pages of beats; a beat is written at once with one caption and is a
list of rows, each row the keys of the steps shown side by side. A beat without a caption
repeats, faded in at once, steps of an earlier page that this page builds on. Numbers put into
a step come from :func:`collision_core.derivations.substitute` (a NUMERIC step the checker
verifies), with the lesson's parameters taken as the decimals they were written as
(:func:`as_given`); they are shown in the highlight colour, under their own keys. Each page is
centred in the area it is given.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from manim import DOWN, LEFT, RIGHT, UP, FadeIn, FadeOut, VGroup, VMobject, Write

from collision_core.derivations import Rule
from scenes.kit import theme
from scenes.kit.timeline import TimelineScene

__all__ = [
    "LABEL_GAP",
    "STEP_GAP",
    "WHOLE_PAGE",
    "Area",
    "Beat",
    "as_given",
    "play_pages",
    "sides",
    "step_row",
]

#: Between steps shown side by side, between a step and its equation number, between rows.
STEP_GAP = 0.9
LABEL_GAP = 0.3
ROW_GAP = 0.34
#: How far the second line of a step broken at its "=" is set in from the first line's left
#: edge, and the gap between its two lines (closer than rows: one step).
BROKEN_INDENT = 0.9
BROKEN_GAP = 0.2
#: How long writing one beat takes, and fading a page out (seconds of video).
WRITE_S = 1.5
TURN_S = 0.6
RECALL_S = 0.6


@dataclass(frozen=True)
class Area:
    """A rectangle of the frame a page is centred in (scene units): its left edge, its width,
    and its top and bottom."""

    left: float
    top: float
    bottom: float
    width: float

    def __post_init__(self) -> None:
        if not (self.width > 0 and self.top > self.bottom):
            raise ValueError(f"an area needs width > 0 and top > bottom, got {self!r}")

    @property
    def centre(self) -> tuple[float, float, float]:
        """The scene point at the middle of the area."""
        return (self.left + self.width / 2, (self.top + self.bottom) / 2, 0.0)


#: The whole frame under the title and above the captions' band: a derivation's page.
WHOLE_PAGE = Area(left=-6.7, top=theme.TITLE_BOTTOM - 0.25, bottom=theme.CAPTION_SAFE_Y + 0.2,
                  width=13.4)


@dataclass(frozen=True)
class Beat:
    """Rows of step keys written at once, and the caption said meanwhile ("": steps shown
    before, faded in again as the start of a new page)."""

    rows: tuple[tuple[str, ...], ...]
    caption: str = ""


def as_given(x: float) -> Fraction:
    """A parameter as the decimal it was written as in lessons.toml (``0.01`` is 1/100, not
    the nearest binary fraction), for putting into a formula: what the screen shows as
    "0.0100" is then exactly the number the step computes with."""
    return Fraction(repr(float(x)))


def sides(latex: str) -> tuple[str, str] | None:
    """A step's LaTeX cut before its first "=" outside any braces, as its left side and the
    rest ("= ..."), or None if it has no such "="."""
    depth = 0
    for i, ch in enumerate(latex):
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "=" and depth == 0:
            left, right = latex[:i].strip(), latex[i:].strip()
            return (left, right) if left and right != "=" else None
    return None


def step_row(steps: Sequence[Any], *, width: float, colour: str = theme.TEXT,
             size: int = theme.MATH, broken: bool = False) -> VGroup:
    """``steps`` (of a derivation, or numeric steps) side by side, each followed by its
    equation number ("(3)") if it has one; if wider than ``width``, its formulas are shrunk
    until it fits (the equation numbers and gaps keep their size: they are text already at the
    smallest size).

    ``broken`` writes a single step too wide for one line on two: its left side over the rest
    from its "=" (:func:`sides`), the second line set in; shrunk too if it must be."""
    if broken:
        if len(steps) != 1:
            raise ValueError(f"only a row of one step can be broken, got {len(steps)} steps")
        return _broken_step(steps[0], width=width, colour=colour, size=size)
    formulas = [theme.formula(step.latex, _colour_of(step, colour), size) for step in steps]
    labels = [_label_of(step) for step in steps]
    fixed = sum(LABEL_GAP + label.width for label in labels if label is not None) + \
        STEP_GAP * (len(steps) - 1)
    wide = sum(tex.width for tex in formulas)
    if fixed + wide > width:
        factor = max(width - fixed, 0.0) / wide
        for tex in formulas:
            tex.scale(factor)
    parts: list[VMobject] = []
    for tex, label in zip(formulas, labels, strict=True):
        if label is not None:
            label.next_to(tex, RIGHT, buff=LABEL_GAP)
            parts.append(VGroup(tex, label))
        else:
            parts.append(tex)
    return VGroup(*parts).arrange(RIGHT, buff=STEP_GAP)


def _colour_of(step: Any, colour: str) -> str:
    """A numeric step in the highlight colour, any other in ``colour``."""
    return theme.HIGHLIGHT if step.rule is Rule.NUMERIC else colour


def _label_of(step: Any) -> VMobject | None:
    """The step's equation number ("(3)") as text, if it has one."""
    return theme.text(step.label, theme.SMALL, theme.MUTED) if step.label else None


def _broken_step(step: Any, *, width: float, colour: str, size: int) -> VGroup:
    """``step`` on two lines (see :func:`step_row`), its equation number after the second."""
    cut = sides(step.latex)
    if cut is None:
        raise ValueError(f"step {step.key!r} has no \"=\" outside braces to break it at: "
                         f"{step.latex!r}; write it on one line")
    first, second = (theme.formula(part, _colour_of(step, colour), size) for part in cut)
    second.next_to(first, DOWN, buff=BROKEN_GAP)
    second.align_to(first, LEFT).shift(RIGHT * BROKEN_INDENT)
    formulas = VGroup(first, second)
    label = _label_of(step)
    fixed = LABEL_GAP + label.width if label is not None else 0.0
    if formulas.width + fixed > width:
        formulas.scale(max(width - fixed, 0.0) / formulas.width, about_edge=LEFT)
    if label is None:
        return formulas
    label.next_to(second, RIGHT, buff=LABEL_GAP)
    return VGroup(formulas, label)


def play_pages(scene: TimelineScene, d: Any, pages: Sequence[Sequence[Beat]], *,
               area: Area = WHOLE_PAGE, keep_last: bool = True, size: int = theme.MATH,
               extra: Mapping[str, Any] | None = None, broken: Collection[str] = ()) -> VGroup:
    """Write ``pages`` of derivation ``d`` in ``scene``: each beat's rows with its caption, a
    page faded out before the next; each page centred in ``area``.
    ``extra`` holds steps made outside ``d`` (numeric steps) by key; a row of one step whose
    key is in ``broken`` is written on two lines (:func:`step_row`). Returns the last page
    (still on screen if ``keep_last``)."""
    extra = extra or {}
    left, top, bottom, width = area.left, area.top, area.bottom, area.width
    page = VGroup()
    for n, beats in enumerate(pages):
        rows = [[step_row([extra[k] if k in extra else d.step(k) for k in keys], width=width,
                          size=size, broken=len(keys) == 1 and keys[0] in broken)
                 for keys in beat.rows]
                for beat in beats]
        page = VGroup(*[row for beat_rows in rows for row in beat_rows])
        page.arrange(DOWN, aligned_edge=LEFT, buff=ROW_GAP)
        # Centred in the area (its rows aligned left); a page taller than the area starts at
        # its top.
        page_top = min(top, (top + bottom) / 2 + page.height / 2)
        page.move_to((left + (width - page.width) / 2, page_top, 0.0), aligned_edge=UP + LEFT)
        for beat, beat_rows in zip(beats, rows, strict=True):
            if not beat.caption:
                scene.play(*[FadeIn(row) for row in beat_rows], run_time=RECALL_S)
                continue
            scene.narrate(*[Write(row) for row in beat_rows], run_time=WRITE_S,
                          caption=beat.caption)
        if n < len(pages) - 1 or not keep_last:
            scene.play(FadeOut(page), run_time=TURN_S)
    return page
