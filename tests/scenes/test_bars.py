"""The momentum and kinetic-energy charts (scenes/kit/bars.py): each body's share is its own bar
from the zero line, the total a bar of its own from the same zero with its value beside it, the
energy lost the grey rest of the "after" total up to the "before" one."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
from manim import Rectangle, Text, tempconfig
from scene_support import LOW

from scenes.kit import theme
from scenes.kit.bars import TotalsRow, totals_chart

#: The module's worked example: 0.01 kg at +5 m/s meets 0.03 kg at -5 m/s; after, ball 1
#: goes back at -10 m/s and ball 2 stops.
MOMENTA = (TotalsRow("before", (0.05, -0.15)), TotalsRow("after", (-0.1, 0.0)))


def chart(tmp_path: Path, rows: tuple[TotalsRow, ...], **kwargs: Any) -> Any:
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        return totals_chart("momentum", rows, "momentum", **kwargs)


def bars(row: Any) -> list[tuple[str, float, float, float]]:
    """(colour, left, right, y) of every bar in a drawn row, top to bottom."""
    found = [(m.get_fill_color().to_hex().upper(), m.get_left()[0], m.get_right()[0],
              m.get_center()[1]) for m in row if isinstance(m, Rectangle)]
    return sorted(found, key=lambda b: -b[3])


def test_each_bodys_share_and_the_total_are_bars_from_one_zero_line(tmp_path: Path) -> None:
    drawn = chart(tmp_path, MOMENTA, signed=True)
    x_zero = drawn.zero.get_center()[0]
    per_unit = None
    for row, shown in zip(MOMENTA, drawn.rows, strict=True):
        values = [x for x in (*row.shares, row.total) if x != 0.0]
        colours = [c for c, x in zip((*theme.BALL_SHARE_COLOURS, theme.HIGHLIGHT),
                                     (*row.shares, row.total), strict=True) if x != 0.0]
        found = bars(shown)
        assert [c for c, *_ in found] == [c.upper() for c in colours]  # ball 1, ball 2, total
        for (_, left, right, _), x in zip(found, values, strict=True):
            # From zero, to the right for a positive share, to the left for a negative one.
            assert math.isclose(left if x > 0 else right, x_zero, abs_tol=1e-9)
            length = (right - left) / abs(x)
            per_unit = per_unit or length
            assert math.isclose(length, per_unit, rel_tol=1e-9)  # one scale for all


def test_the_total_is_written_beside_each_row_in_the_highlight_colour_its_unit_once(
    tmp_path: Path
) -> None:
    drawn = chart(tmp_path, MOMENTA, signed=True)
    assert drawn.header.original_text == "momentum, kg·m/s"
    for shown in drawn.rows:
        texts = [m for m in shown if isinstance(m, Text)]
        total = max(texts, key=lambda t: t.get_left()[0])
        assert total.original_text == "−0.1"
        assert total.get_color().to_hex().upper() == theme.HIGHLIGHT.upper()
        assert total.get_left()[0] > max(right for _, _, right, _ in bars(shown))


def test_the_energy_lost_is_a_grey_bar_of_its_own_from_zero_as_long_as_the_totals_differ(
    tmp_path: Path
) -> None:
    rows = (TotalsRow("before", (2.25, 0.0)), TotalsRow("after", (0.000864, 0.0432)))
    lost = 2.25 - 0.000864 - 0.0432
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        drawn = totals_chart("kinetic energy", rows, "energy", signed=False, lost=lost)
    x_zero = drawn.zero.get_center()[0]
    ((colour, left, right, y),) = bars(drawn.lost)
    (_, _, before_end, _) = bars(drawn.rows[0])[-1]
    (_, _, after_end, after_y) = bars(drawn.rows[1])[-1]
    assert colour == theme.LOST.upper() and math.isclose(left, x_zero, abs_tol=1e-9)
    assert math.isclose(right - left, before_end - after_end, rel_tol=1e-9)
    assert y < after_y  # under the rows it compares
    assert sorted(m.original_text for m in drawn.lost if isinstance(m, Text)) == \
        ["lost", "≈ 2.21"]


def test_a_chart_needs_one_share_per_body_in_every_row(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="one share per body"):
        chart(tmp_path, (TotalsRow("before", (1.0, 2.0)), TotalsRow("after", (3.0,))),
              signed=True)
