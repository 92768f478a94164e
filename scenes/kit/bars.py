"""Bars for a total before and after a collision: momentum and kinetic energy as pictures.

A totals chart is a small chart with a header (the quantity and its unit) and one row per
moment ("before", "after"). In each row every body's share is its own bar from the zero line,
ball 1's on top, ball 2's under it, each in its ball's share colour; under them the total, the
sum, is a bar of its own in the highlight colour, from the same zero, and its value is written
beside the row, in the column on the right. A share of the other sign (a ball moving left)
points the other way from zero, so opposite momenta are seen as such instead of being added
tip to tail, and totals that are equal have bars of one length. Kinetic energy lost in a
collision is a last row, "lost": one grey bar from the same zero, as long as the "before" total
is longer than the "after" one, its amount beside it.

Every number comes from the caller (the core's momentum and kinetic energy) and is written by
:mod:`scenes.kit.numbers`; the bars only draw them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from manim import DOWN, LEFT, UP, Line, Mobject, Rectangle, VGroup, VMobject

from scenes.kit import theme
from scenes.kit.numbers import UNITS, fmt, marked

__all__ = [
    "BAR_HEIGHT",
    "CHART_WIDTH",
    "MIN_BAR",
    "TotalsChart",
    "TotalsRow",
    "kept_bar",
    "totals_chart",
]

#: Height of one bar, the gap between the bars of a row, and between rows (scene units).
BAR_HEIGHT = 0.14
SUB_ROW_GAP = 0.04
ROW_GAP = 0.15
HEADER_GAP = 0.1
#: Width of a whole chart, and of its row-label column ("before" at ``theme.SMALL``).
CHART_WIDTH = 6.7
LABEL_WIDTH = 1.9
COLUMN_GAP = 0.2
#: The zero line sticks out this far above and below the bars.
TICK_OVERHANG = 0.06
ZERO_STROKE = 2
#: A bar shorter than this (scene units) is not drawn: its share is zero on screen.
MIN_BAR = 1e-3


@dataclass(frozen=True)
class TotalsRow:
    """One moment of a chart: its label and each body's share, in body order."""

    label: str
    shares: tuple[float, ...]

    @property
    def total(self) -> float:
        return math.fsum(self.shares)


class TotalsChart(VGroup):
    """A chart as drawn: ``header`` and one group per row in ``rows`` (fade them in one by
    one); ``lost`` is the row of what the last row lacks of the first, if drawn."""

    def __init__(self, header: VMobject, rows: Sequence[VGroup], zero: VMobject,
                 lost: VGroup | None) -> None:
        super().__init__(header, zero, *rows, *([lost] if lost is not None else []))
        self.header = header
        self.zero = zero
        self.rows = list(rows)
        self.lost = lost

    def first(self) -> list[Mobject]:
        """The header, the zero line and the first row: what is shown before the collision."""
        return [self.header, self.zero, self.rows[0]]


def totals_chart(title: str, rows: Sequence[TotalsRow], unit: str, *, signed: bool,
                 lost: float | None = None, width: float = CHART_WIDTH) -> TotalsChart:
    """A chart of ``rows`` (see the module docstring), its top-left corner at the origin.

    ``title`` names the quantity and ``unit`` (a key of :data:`scenes.kit.numbers.UNITS`) is
    written after it, once: the totals are numbers in it, so that the bars keep the width.
    ``signed`` writes the totals with their sign (momentum). With ``lost`` (the core's kinetic
    energy lost) a last row shows it, in grey.
    """
    if not rows or any(len(r.shares) != len(rows[0].shares) for r in rows):
        raise ValueError("a chart needs rows with one share per body each")
    n_bodies = len(rows[0].shares)
    if n_bodies > len(theme.BALL_SHARE_COLOURS):
        raise ValueError(f"a chart draws at most {len(theme.BALL_SHARE_COLOURS)} bodies")
    # Values smaller than a billionth of the largest are rounding residue (numbers rule 4).
    scale = max(max(abs(x) for r in rows for x in r.shares), 1e-300)
    totals = [r.total for r in rows]
    written = [marked(t, signed=signed, scale=scale) for t in totals]
    lost_text = None
    if lost is not None and fmt(lost, scale=scale) != "0":
        lost_text = marked(lost, scale=scale)
    numbers = [theme.text(w, theme.SMALL, theme.HIGHLIGHT) for w in written]
    total_width = max(m.width for m in numbers)
    if lost_text is not None:
        total_width = max(total_width, theme.text(lost_text, theme.SMALL).width)
    bar_width = width - LABEL_WIDTH - total_width - 2 * COLUMN_GAP
    if bar_width <= 1.0:
        raise ValueError(f"chart {title!r} is too narrow for its totals")
    # The axis covers 0, every share and every total: each bar starts at zero.
    ends = [0.0, *(x for r in rows for x in r.shares), *totals]
    lo, hi = min(ends), max(ends)
    per_unit = bar_width / (hi - lo) if hi > lo else 0.0
    x_zero = LABEL_WIDTH + COLUMN_GAP - lo * per_unit
    x_total = LABEL_WIDTH + bar_width + 2 * COLUMN_GAP

    header = theme.text(f"{title}, {UNITS[unit]}", theme.SMALL, theme.MUTED)
    header.move_to((0.0, 0.0, 0.0), aligned_edge=UP + LEFT)
    # One bar per body, then the total's; a row as tall as its words.
    n_bars = n_bodies + 1
    bars_height = n_bars * BAR_HEIGHT + (n_bars - 1) * SUB_ROW_GAP
    labels = [theme.text(r.label, theme.SMALL) for r in rows]
    row_height = max(bars_height, *(m.height for m in (*labels, *numbers)))
    top = -header.height - HEADER_GAP
    drawn_rows = []
    for k, (r, label, total) in enumerate(zip(rows, labels, numbers, strict=True)):
        centre = top - k * (row_height + ROW_GAP) - row_height / 2
        y_first = centre + bars_height / 2 - BAR_HEIGHT / 2
        parts: list[VMobject] = []
        label.move_to((0.0, centre, 0.0), aligned_edge=LEFT)
        parts.append(label)
        values = [*r.shares, r.total]
        colours = [*theme.BALL_SHARE_COLOURS[:n_bodies], theme.HIGHLIGHT]
        for i, (x, colour) in enumerate(zip(values, colours, strict=True)):
            y = y_first - i * (BAR_HEIGHT + SUB_ROW_GAP)
            if abs(x) * per_unit > MIN_BAR:
                bar = Rectangle(width=abs(x) * per_unit, height=BAR_HEIGHT, stroke_width=0,
                                fill_color=colour, fill_opacity=1.0)
                bar.move_to((x_zero + x / 2 * per_unit, y, 0.0))
                parts.append(bar)
        total.move_to((x_total, centre, 0.0), aligned_edge=LEFT)
        parts.append(total)
        drawn_rows.append(VGroup(*parts))
    n_rows = len(rows) + (lost_text is not None)
    bottom = top - n_rows * row_height - (n_rows - 1) * ROW_GAP
    zero = Line((x_zero, top + TICK_OVERHANG, 0.0), (x_zero, bottom - TICK_OVERHANG, 0.0),
                color=theme.MUTED, stroke_width=ZERO_STROKE)
    lost_row = None
    if lost_text is not None and lost is not None:
        centre = bottom + row_height / 2
        name = theme.text("lost", theme.SMALL, theme.MUTED)
        name.move_to((0.0, centre, 0.0), aligned_edge=LEFT)
        lost_parts: list[VMobject] = [name]
        # As long as the first total is longer than the last (the core's amount, the same).
        if lost * per_unit > MIN_BAR:
            grey = Rectangle(width=lost * per_unit, height=BAR_HEIGHT, stroke_width=0,
                             fill_color=theme.LOST, fill_opacity=1.0)
            grey.move_to((x_zero + lost / 2 * per_unit, centre, 0.0))
            lost_parts.append(grey)
        amount = theme.text(lost_text, theme.SMALL, theme.MUTED)
        amount.move_to((x_total, centre, 0.0), aligned_edge=LEFT)
        lost_parts.append(amount)
        lost_row = VGroup(*lost_parts)
    return TotalsChart(header, drawn_rows, zero, lost_row)


def kept_bar(before: float, after: float, unit: str, *, width: float,
             scale: float | None = None) -> VGroup:
    """How much of a total is kept: a grey bar for ``before`` (``width`` long), the part
    kept, ``after``, in green over it from the left, and "0.125 J of 0.5 J kept" under them."""
    if not (before > 0 and 0 <= after <= before * (1 + 1e-12)):
        raise ValueError(f"kept_bar needs 0 <= after <= before and before > 0, got "
                         f"{after!r} of {before!r}")
    scale = before if scale is None else scale
    whole = Rectangle(width=width, height=BAR_HEIGHT, stroke_width=0,
                      fill_color=theme.LOST, fill_opacity=1.0)
    whole.move_to((width / 2, 0.0, 0.0))
    parts: list[VMobject] = [whole]
    kept_width = width * min(after / before, 1.0)
    if kept_width > 1e-3:
        kept = Rectangle(width=kept_width, height=BAR_HEIGHT, stroke_width=0,
                         fill_color=theme.HIGHLIGHT, fill_opacity=1.0)
        kept.move_to((kept_width / 2, 0.0, 0.0))
        parts.append(kept)
    words = theme.text(f"{marked(after, unit, scale=scale)} of "
                       f"{marked(before, unit, scale=scale)} kept", theme.SMALL)
    words.next_to(whole, DOWN, buff=0.12).align_to(whole, LEFT)
    parts.append(words)
    return VGroup(*parts)
