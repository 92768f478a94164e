"""Plots for the benchmark page (matplotlib, imported only when a plot is drawn)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

__all__ = ["ERROR_CEILING", "ERROR_FLOOR", "Point", "bar_chart", "pareto_plot"]

#: Exact answers (error 0) are drawn at the floor and missing ones (inf) at the ceiling.
ERROR_FLOOR = 1e-18
ERROR_CEILING = 1e4

_MARKERS = {"closed form": "o", "core": "*", "exact": "D", "spring": "s",
            "per-frame": "^", "pymunk": "v"}


@dataclass(frozen=True)
class Point:
    label: str
    family: str
    seconds: float
    error: float


def _agg() -> object:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def pareto_plot(points: list[Point], path: Path, *, title: str, error_label: str) -> Path:
    """Log time per case against log error; the Pareto front (nothing both faster and more
    accurate) is joined by a line."""
    plt = _agg()
    fig, ax = plt.subplots(figsize=(12, 6.5), dpi=110)  # type: ignore[attr-defined]
    shown = [p for p in points if math.isfinite(p.seconds) and p.seconds > 0
             and not math.isnan(p.error)]
    for number, p in enumerate(shown, start=1):
        y = min(max(p.error, ERROR_FLOOR), ERROR_CEILING)
        ax.scatter(p.seconds, y, marker=_MARKERS.get(p.family, "o"), s=60, zorder=3,
                   label=f"{number}. {p.label}")
        ax.annotate(str(number), (p.seconds, y), textcoords="offset points", xytext=(4, 4),
                    fontsize=8)
    front = []
    best = math.inf
    for p in sorted(shown, key=lambda q: (q.seconds, q.error)):
        if p.error < best:
            front.append(p)
            best = p.error
    if len(front) > 1:
        ax.plot([p.seconds for p in front], [max(p.error, ERROR_FLOOR) for p in front],
                color="grey", linewidth=1, zorder=1, label="Pareto front")
    ax.legend(loc="center left", bbox_to_anchor=(1.01, 0.5), fontsize=7, frameon=False)
    ax.axhline(ERROR_FLOOR, color="lightgrey", linestyle=":", linewidth=1)
    ax.axhline(ERROR_CEILING, color="lightgrey", linestyle=":", linewidth=1)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("time per case (s, median)")
    ax.set_ylabel(error_label + "\n(exact: bottom line; no answer: top line)")
    ax.set_title(title)
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)  # type: ignore[attr-defined]
    return path


def bar_chart(labels: list[str], values: list[float], path: Path, *, title: str,
              xlabel: str) -> Path:
    """Horizontal bars (for per-stage render profiles and render times)."""
    plt = _agg()
    fig, ax = plt.subplots(figsize=(9, 0.4 * len(labels) + 1.5), dpi=110)  # type: ignore[attr-defined]
    ax.barh(labels, values)
    ax.invert_yaxis()
    ax.set_xlabel(xlabel)
    ax.set_title(title)
    ax.grid(True, axis="x", alpha=0.3)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)  # type: ignore[attr-defined]
    return path
