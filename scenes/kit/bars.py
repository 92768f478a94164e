"""Bars for a total before and after a collision: momentum and kinetic energy as pictures.

A totals chart is a small chart with a header and one row per moment ("before", "after"). Each row
draws the bodies' shares of the total tip to tail on one axis, ball 1's share on the upper
sub-row and ball 2's on the lower one starting where ball 1's ends, so that a negative share
(a ball moving left) points back; a green tick across the row marks where the shares end, the
total, written in the column on the right. Totals that are equal line up; kinetic energy
lost in a collision is the grey gap between the "after" total and the "before" one, and its
amount is written at the right end of the header.

Every number comes from the caller (the core's momentum and kinetic energy) and is written by
:mod:`scenes.kit.numbers`; the bars only draw them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from manim import DOWN, LEFT, RIGHT, UP, Line, Mobject, Rectangle, VGroup, VMobject

from scenes.kit import theme
from scenes.kit.numbers import fmt, marked

__all__ = [
    "BAR_HEIGHT",
    "CHART_WIDTH",
    "TotalsChart",
    "TotalsRow",
    "kept_bar",
    "totals_chart",
]

#: Height of one share's bar, the gap between the two sub-rows and between rows (scene units).
BAR_HEIGHT = 0.17
SUB_ROW_GAP = 0.05
ROW_GAP = 0.2
HEADER_GAP = 0.14
#: Width of a whole chart, and of its row-label column.
CHART_WIDTH = 6.7
LABEL_WIDTH = 1.25
COLUMN_GAP = 0.2
#: The total's tick sticks out this far above and below the row.
TICK_OVERHANG = 0.06
TICK_STROKE = 5
ZERO_STROKE = 2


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
    one); ``lost`` is the grey bar of what the last row lacks of the first, if drawn."""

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

    ``unit`` is a key of :data:`scenes.kit.numbers.UNITS`; ``signed`` writes the totals with
    their sign (momentum). With ``lost`` (the core's kinetic energy lost) the last row shows in
    grey how much less its total is than the first row's, and the header writes it.
    """
    if not rows or any(len(r.shares) != len(rows[0].shares) for r in rows):
        raise ValueError("a chart needs rows with one share per body each")
    n_bodies = len(rows[0].shares)
    if n_bodies > len(theme.BALL_SHARE_COLOURS):
        raise ValueError(f"a chart draws at most {len(theme.BALL_SHARE_COLOURS)} bodies")
    # Values smaller than a billionth of the largest are rounding residue (numbers rule 4).
    scale = max(max(abs(x) for r in rows for x in r.shares), 1e-300)
    totals = [r.total for r in rows]
    written = [marked(t, unit, signed=signed, scale=scale) for t in totals]
    lost_text = None
    if lost is not None and fmt(lost, scale=scale) != "0":
        lost_text = f"lost {marked(lost, unit, scale=scale)}"
    total_width = max(theme.text(w, theme.SMALL).width for w in written)
    bar_width = width - LABEL_WIDTH - total_width - 2 * COLUMN_GAP
    if bar_width <= 1.0:
        raise ValueError(f"chart {title!r} is too narrow for its totals")
    # The axis covers 0 and every partial sum of every row.
    ends = [0.0]
    for r in rows:
        running = 0.0
        for x in r.shares:
            running += x
            ends.append(running)
    lo, hi = min(ends), max(ends)
    per_unit = bar_width / (hi - lo) if hi > lo else 0.0
    x_zero = LABEL_WIDTH + COLUMN_GAP - lo * per_unit
    x_total = LABEL_WIDTH + bar_width + 2 * COLUMN_GAP

    header = theme.text(title, theme.SMALL, theme.MUTED)
    header.move_to((0.0, 0.0, 0.0), aligned_edge=UP + LEFT)
    row_height = n_bodies * BAR_HEIGHT + (n_bodies - 1) * SUB_ROW_GAP
    top = -header.height - HEADER_GAP
    drawn_rows = []
    centres = []
    for k, (r, total_text) in enumerate(zip(rows, written, strict=True)):
        y_top = top - k * (row_height + ROW_GAP)
        centre = y_top - row_height / 2
        centres.append(centre)
        parts: list[VMobject] = []
        label = theme.text(r.label, theme.SMALL)
        label.move_to((0.0, centre, 0.0), aligned_edge=LEFT)
        parts.append(label)
        running = 0.0
        for i, x in enumerate(r.shares):
            y = y_top - i * (BAR_HEIGHT + SUB_ROW_GAP) - BAR_HEIGHT / 2
            if abs(x) * per_unit > 1e-3:
                bar = Rectangle(width=abs(x) * per_unit, height=BAR_HEIGHT, stroke_width=0,
                                fill_color=theme.BALL_SHARE_COLOURS[i], fill_opacity=1.0)
                bar.move_to((x_zero + (running + x / 2) * per_unit, y, 0.0))
                parts.append(bar)
            running += x
        x_end = x_zero + running * per_unit
        tick = Line((x_end, y_top + TICK_OVERHANG, 0.0),
                    (x_end, y_top - row_height - TICK_OVERHANG, 0.0),
                    color=theme.HIGHLIGHT, stroke_width=TICK_STROKE)
        parts.append(tick)
        total = theme.text(total_text, theme.SMALL, theme.HIGHLIGHT)
        total.move_to((x_total, centre, 0.0), aligned_edge=LEFT)
        parts.append(total)
        drawn_rows.append(VGroup(*parts))
    bottom = top - len(rows) * row_height - (len(rows) - 1) * ROW_GAP
    zero = Line((x_zero, top + TICK_OVERHANG, 0.0), (x_zero, bottom - TICK_OVERHANG, 0.0),
                color=theme.MUTED, stroke_width=ZERO_STROKE)
    lost_bar = None
    if lost_text is not None:
        x_after = x_zero + totals[-1] * per_unit
        x_before = x_zero + totals[0] * per_unit
        gap = Rectangle(width=abs(x_before - x_after), height=row_height, stroke_width=0,
                        fill_color=theme.LOST, fill_opacity=1.0)
        gap.move_to(((x_before + x_after) / 2, centres[-1], 0.0))
        # At the end of the header, in the gap's grey: the difference of the two totals.
        words = theme.text(lost_text, theme.SMALL, theme.MUTED)
        words.move_to((width, 0.0, 0.0), aligned_edge=UP + RIGHT)
        if words.get_left()[0] < header.get_right()[0] + COLUMN_GAP:
            raise ValueError(f"chart {title!r}: no room for {lost_text!r} beside the header")
        lost_bar = VGroup(gap, words)
    return TotalsChart(header, drawn_rows, zero, lost_bar)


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
