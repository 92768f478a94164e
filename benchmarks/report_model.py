"""What a benchmark section hands to the report: tables, targets, figures and notes.

Tables hold formatted text (what the page shows); ``data`` holds the raw numbers, which go to
``docs/benchmarks/results.json`` so every figure on the page can be traced to the run.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field
from typing import Any

__all__ = [
    "Section",
    "Table",
    "Target",
    "fmt_bytes",
    "fmt_err",
    "fmt_ratio",
    "fmt_time",
]


@dataclass
class Table:
    title: str
    columns: list[str]
    rows: list[list[str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    def add(self, *cells: object) -> None:
        if len(cells) != len(self.columns):
            raise ValueError(
                f"a row of {self.title!r} must have {len(self.columns)} cells, got {len(cells)}"
            )
        self.rows.append([str(c) for c in cells])


@dataclass
class Target:
    """A target from the issue: measured against a bound, met when ratio <= limit."""

    name: str
    measured: str
    bound: str
    ratio: float
    limit: float
    explanation: str = ""

    @property
    def met(self) -> bool:
        return math.isfinite(self.ratio) and self.ratio <= self.limit


@dataclass
class Section:
    key: str
    title: str
    not_measured: str | None = None
    intro: list[str] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    targets: list[Target] = field(default_factory=list)
    figures: list[tuple[str, str]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    seconds: float = math.nan

    def as_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["targets"] = [dict(asdict(t), met=t.met) for t in self.targets]
        return out


def fmt_time(seconds: float) -> str:
    """A duration with a unit that keeps 3 significant digits: 412 ns, 3.05 ms, 12.4 s."""
    if not math.isfinite(seconds):
        return "n/a"
    for scale, unit in ((1.0, "s"), (1e-3, "ms"), (1e-6, "µs"), (1e-9, "ns")):
        if abs(seconds) >= scale or unit == "ns":
            value = seconds / scale
            return f"{value:.3g} {unit}" if value < 1000 else f"{value:.0f} {unit}"
    return f"{seconds:.3g} s"  # pragma: no cover - the loop always returns


def fmt_err(x: float) -> str:
    """An error: 0 when exactly zero, inf when an answer is missing, else 2 significant digits."""
    if x == 0:
        return "0"
    if math.isnan(x):
        return "n/a"
    if math.isinf(x):
        return "inf"
    return f"{x:.2g}" if 1e-3 <= abs(x) < 1e3 else f"{x:.1e}"


def fmt_ratio(x: float) -> str:
    return "n/a" if not math.isfinite(x) else f"{x:.2f}x" if x < 10 else f"{x:.0f}x"


def fmt_bytes(n: float) -> str:
    for scale, unit in ((2**30, "GiB"), (2**20, "MiB"), (2**10, "KiB")):
        if n >= scale:
            return f"{n / scale:.3g} {unit}"
    return f"{n:.0f} B"
