"""Plots: a function of the core drawn against a linear or logarithmic axis, and a marker (a
dot) that moves along it and that the frame track records (verify finds it by its colour).

:class:`PlotAxes` maps data to the scene (x on a log10 or linear axis, y linear) and draws its
axes; :func:`curve` draws the core's values as a line through them. The dot's position is
always ``(x, f(x))`` with ``f`` the core function the plot shows, mapped by the axes: the scene
moves only ``x`` (:class:`scenes.kit.markers.MarkerScene`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from manim import DOWN, LEFT, RIGHT, UP, Line, VGroup, VMobject

from scenes.kit import theme
from scenes.kit.numbers import fmt

__all__ = ["AXIS_STROKE", "CURVE_STROKE", "PlotAxes", "curve"]

AXIS_STROKE = 3
CURVE_STROKE = 6
TICK = 0.1
#: Between a tick and its number: a marker's dot at the axis (``markers.MARKER_RADIUS``)
#: stays clear of the numbers beside it.
TICK_GAP = 0.15
#: The x axis's name sits this far under its tick labels.
X_LABEL_GAP = 0.1


@dataclass(frozen=True)
class PlotAxes:
    """A plot's frame: data ``[x_min, x_max] x [y_min, y_max]`` drawn in the scene rectangle
    with bottom-left corner ``(left, bottom)``, ``width`` by ``height`` scene units; x on a
    log10 axis if ``x_log``."""

    x_min: float
    x_max: float
    y_min: float
    y_max: float
    left: float
    bottom: float
    width: float
    height: float
    x_log: bool = False

    def __post_init__(self) -> None:
        if not (self.x_max > self.x_min and self.y_max > self.y_min):
            raise ValueError("a plot needs x_max > x_min and y_max > y_min")
        if self.x_log and not self.x_min > 0:
            raise ValueError(f"a logarithmic axis needs x_min > 0, got {self.x_min!r}")
        if not (self.width > 0 and self.height > 0):
            raise ValueError("a plot needs a positive width and height")

    def u(self, x: float | np.ndarray) -> np.ndarray:
        """Where ``x`` lies along the x axis, from 0 (x_min) to 1 (x_max)."""
        x = np.asarray(x, dtype=float)
        if self.x_log:
            out: np.ndarray = (np.log10(x) - math.log10(self.x_min)) / (
                math.log10(self.x_max) - math.log10(self.x_min))
            return out
        return (x - self.x_min) / (self.x_max - self.x_min)

    def point(self, x: float | np.ndarray, y: float | np.ndarray) -> np.ndarray:
        """Scene point(s) of data ``(x, y)``: shape ``(3,)`` or ``(n, 3)``."""
        u = self.u(x)
        v = (np.asarray(y, dtype=float) - self.y_min) / (self.y_max - self.y_min)
        px = self.left + u * self.width
        py = self.bottom + v * self.height
        return np.stack([px, py, np.zeros_like(px)], axis=-1)

    def x_between(self, x0: float, x1: float, fraction: float) -> float:
        """The x a fraction of the way from ``x0`` to ``x1`` along the axis (geometric on a
        log axis, so a dot moving along it moves at a steady pace on screen)."""
        if self.x_log:
            return float(x0 * (x1 / x0) ** fraction)
        return float(x0 + (x1 - x0) * fraction)

    def axes(self, *, x_ticks: Sequence[float], y_ticks: Sequence[float], x_label: str,
             y_label: str) -> VGroup:
        """The two axes, their ticks written by the number rule, and their labels."""
        x0, y0 = self.left, self.bottom
        x_axis = Line((x0, y0, 0.0), (x0 + self.width, y0, 0.0), color=theme.MUTED,
                      stroke_width=AXIS_STROKE)
        y_axis = Line((x0, y0, 0.0), (x0, y0 + self.height, 0.0), color=theme.MUTED,
                      stroke_width=AXIS_STROKE)
        group = VGroup(x_axis, y_axis)
        under_x = VGroup(x_axis)
        for x in x_ticks:
            px = self.point(x, self.y_min)[0]
            tick = Line((px, y0, 0.0), (px, y0 - TICK, 0.0), color=theme.MUTED,
                        stroke_width=AXIS_STROKE)
            label = theme.text(fmt(x), theme.SMALL, theme.MUTED)
            label.next_to(tick, DOWN, buff=TICK_GAP)
            group.add(tick, label)
            under_x.add(label)
        for y in y_ticks:
            py = self.point(self.x_min, y)[1]
            tick = Line((x0, py, 0.0), (x0 - TICK, py, 0.0), color=theme.MUTED,
                        stroke_width=AXIS_STROKE)
            label = theme.text(fmt(y), theme.SMALL, theme.MUTED)
            label.next_to(tick, LEFT, buff=TICK_GAP)
            if py <= y0 and x_ticks:
                # At the corner, the number of the lowest tick stands on the x axis, clear
                # of the x axis's numbers under it.
                label.align_to(x_axis, DOWN)
            group.add(tick, label)
        xl = theme.text(x_label, theme.SMALL, theme.MUTED)
        xl.next_to(under_x, DOWN, buff=X_LABEL_GAP).align_to(x_axis, RIGHT)
        yl = theme.text(y_label, theme.SMALL, theme.MUTED)
        yl.next_to(y_axis, UP, buff=TICK_GAP).align_to(y_axis, LEFT)
        group.add(xl, yl)
        return group


def curve(plot: PlotAxes, xs: np.ndarray, ys: np.ndarray, colour: str = theme.HIGHLIGHT
          ) -> VMobject:
    """A line through the points ``(xs, ys)`` (the core's values), as the plot maps them."""
    line = VMobject(stroke_color=colour, stroke_width=CURVE_STROKE)
    line.set_points_as_corners(plot.point(xs, ys))
    return line
