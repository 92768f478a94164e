"""The benchmark page: what a section hands to it, and ``docs/BENCHMARKS.md`` and
``docs/benchmarks/results.json`` written from one run.

Tables hold formatted text (what the page shows); a section's ``data`` holds the raw numbers,
which go to ``results.json`` so every figure on the page can be traced to the run. Findings
measured once, outside this harness, are static text here (:data:`FINDINGS`): the page is
generated, so text written into it by hand would be lost at the next run.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

from benchmarks.config import BenchConfig
from benchmarks.machine import Machine

__all__ = [
    "FINDINGS",
    "Section",
    "Table",
    "Target",
    "fmt_bytes",
    "fmt_err",
    "fmt_ratio",
    "fmt_time",
    "render_markdown",
    "write_report",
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


#: Where the findings below were measured.
_BUILD_MACHINE = "the 2-core build machine (AMD EPYC)"

#: Per section key: findings measured once, with their date and machine, that no run of this
#: harness measures again (a rejected alternative the harness does not carry, or a change to
#: the lessons' code, measured when it was made). The code they explain points here.
FINDINGS: dict[str, tuple[str, ...]] = {
    "core": (
        "The impulse form, blocked, an alternative for collide on large arrays, was not "
        "adopted. With d = u1 − u2, s = m1 + m2 and q = (1 + e) d / s it gives v1 = u1 − m2 q "
        "and v2 = u2 + m1 q, computed in slices of 8,192 elements with scratch buffers reused "
        "so that its temporaries stay in the L2 cache. Why not: at e = 0 it gives the two "
        "bodies velocities that differ by a rounding (in about half of 10^5 random cases, found "
        "2026-12-13), so bodies that must move on together drift apart; collide's "
        "centre-of-mass form gives both the same bits. What it would still buy, from the full "
        f"run of commit cd696e7 on 2026-12-16 on {_BUILD_MACHINE}: nothing where collide's "
        "compiled pass applies (1,000,000 cases: 7.95 ms, 3.92x the memory-bandwidth bound, "
        "minima 3.89x, against collide's 1.6 ms, 0.79x; 20,000,000 cases: 3.05x against "
        "1.00x); where collide takes its general array path (arrays too small for the compiled "
        "pass, or outside its common case), 3.5 times the speed (1,000,000 cases: 7.95 ms "
        "against 28.2 ms, 3.92x the bound against 14x; 20,000,000 cases: 3.05x against 22x, "
        "minima 2.99x against 12x) "
        "with a quarter of the temporaries (15.4 MiB against 61 MiB). On problem (a) it took "
        "8.92 ns per case [7.52 ns – 11 ns], with a max velocity error of 7.6e-16 (median "
        "6.4e-17): as accurate as the other closed forms.",
    ),
    "render": (
        "Stills encoded once need x264's force-cfr "
        "(collision_lessons.pipeline.encoder.VARIABLE_RATE_OPTIONS): without it x264's rate "
        "control weighs each picture by how long it is shown, so a long still gets the bits of "
        f"its whole duration. Measured 2026-12-16 on {_BUILD_MACHINE}, on the rebound lesson "
        "at 1080p (30 fps) and equal-mass-exchange at preview: 1.12 MB and 582 KB with "
        "force-cfr, 1.31 MB and 634 KB without it, 1.17 MB and 599 KB at constant frame rate.",
        "Text and formulas drop the SVG paths Manim keeps after making their points "
        "(scenes.kit.theme): every copy of a mobject (each Transform, FadeIn and FadeOut makes "
        f"some) deep-copied them. Measured 2026-12-16 on {_BUILD_MACHINE}: for a line of text "
        "the paths were 88 % of the time of copying it, and copies were over half of a "
        "lesson's build; the ten lessons' builds (dry run, low quality, in one process, one "
        "run each) took 21.4 s of CPU without the paths against 37.3 s with them.",
        "A build that skips its animations draws nothing (scenes.kit.skipping."
        "SkippingRenderer): Manim's renderer draws every play while skipping too, and throws "
        f"the pictures away. Measured 2026-12-16 on {_BUILD_MACHINE}: that drawing was a third "
        "of a skipped build's CPU; building the ten lessons a second time in one process took "
        "11.5 s with Manim's renderer and 7.5 s with this one.",
        "Lessons are checked by reading their parameter classes from the scene files' source "
        "(scenes.kit.lessons), not by importing the scene files, which import Manim and sympy: "
        "`list`, `render --dry-run` and a no-op render each check every lesson. Measured "
        f"2026-12-22 on {_BUILD_MACHINE}, each in its own process, five runs alternating, "
        "medians: load_lessons() of the ten lessons 0.123 s of wall time (0.122 s of CPU) "
        "against 1.66 s (1.90 s of CPU) for importing the ten scene modules; the no-op render's "
        "breakdown below times both again.",
        "The soundtrack is encoded without the AAC encoder's temporal noise shaping "
        "(collision_lessons.pipeline.audio.AAC_OPTIONS): with it, FFmpeg's encoder put "
        "sporadic bursts above 12 kHz into speech, where the voice (made at 22.05 kHz) has "
        "nothing, and whether one came depended on the gain. Measured 2026-12-22 on "
        f"{_BUILD_MACHINE}: the ten lessons' mixes, each normalised at three gains (-0.4, 0 "
        "and +0.3 dB before normalising) and encoded at 128 kbit/s, 30 encodes: 3 had a burst "
        "(heavy-on-light-twice-u at 46.75 s, at all three gains) with temporal noise shaping, "
        "none without it; with perceptual noise substitution also off, the burst stayed.",
    ),
    "cluster": (
        "A render process on a Dask worker runs without the environment the nanny sets for the "
        "worker process (collision_lessons.cluster.task.render_environment): its "
        "MALLOC_TRIM_THRESHOLD_=65536 makes glibc give the frames' buffers back to the kernel, "
        f"and they fault in again. Measured 2026-12-16 on {_BUILD_MACHINE}: with it a preview "
        "render took 27 % more CPU time, its system time three times as much.",
    ),
}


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


def _escape(cell: str) -> str:
    return cell.replace("|", "\\|").replace("\n", " ")


def _table(t: Table) -> list[str]:
    lines = [f"**{t.title}**", ""]
    lines.append("| " + " | ".join(_escape(c) for c in t.columns) + " |")
    lines.append("|" + "|".join("---" for _ in t.columns) + "|")
    lines += ["| " + " | ".join(_escape(c) for c in row) + " |" for row in t.rows]
    lines.append("")
    lines += t.notes
    if t.notes:
        lines.append("")
    return lines


def _machine(m: Machine, cfg: BenchConfig, command: str, total: float,
             load_end: tuple[float, float, float]) -> list[str]:
    rows = [
        ("CPU", m.cpu_model),
        ("cores", f"{m.logical_cores} logical, {m.usable_cores} usable by this process"),
        ("caches", m.cache),
        ("memory", f"{m.ram_gib} GiB"),
        ("OS", m.os),
        ("Python", m.python),
        *((name, version) for name, version in m.packages.items()),
        ("load average at start (1, 5, 15 min)", ", ".join(f"{x:g}" for x in
                                                          m.load_average_at_start)),
        ("load average at end", ", ".join(f"{x:g}" for x in load_end)),
        ("started", m.started),
        ("commit", m.git_commit),
        ("command", f"`{command}`"),
        ("preset", f"{cfg.name} (repeats: {cfg.repeats}; medians, minima and maxima over them)"),
        ("run time of the whole benchmark", fmt_time(total)),
    ]
    lines = ["## The machine and the run", "", "| | |", "|---|---|"]
    lines += [f"| {k} | {_escape(str(v))} |" for k, v in rows]
    lines.append("")
    return lines


def _targets(sections: Sequence[Section]) -> list[str]:
    lines = ["## Targets", "",
             "| target | measured | bound | ratio | limit | met | notes |",
             "|---|---|---|---|---|---|---|"]
    any_target = False
    for s in sections:
        for t in s.targets:
            any_target = True
            lines.append(
                f"| {_escape(t.name)} | {_escape(t.measured)} | {_escape(t.bound)} | "
                f"{fmt_ratio(t.ratio)} | {t.limit:g}x | {'yes' if t.met else '**no**'} | "
                f"{_escape(t.explanation)} |"
            )
        if s.not_measured:
            reason = _escape(f"not measured in this run: {s.not_measured}")
            lines.append(f"| {_escape(s.title)} | {reason} | | | | | |")
    if not any_target:
        lines.append("| (none measured in this run) | | | | | | |")
    lines.append("")
    return lines


def _findings(key: str) -> list[str]:
    found = FINDINGS.get(key, ())
    if not found:
        return []
    lines = ["**Measured once, not re-measured by this run**", ""]
    for finding in found:
        lines += [finding, ""]
    return lines


def _section(s: Section, docs: Path) -> list[str]:
    lines = [f"## {s.title}", ""]
    if s.not_measured:
        return [*lines, f"Not measured in this run: {s.not_measured}", "", *_findings(s.key)]
    if math.isfinite(s.seconds):
        lines += [f"This section took {fmt_time(s.seconds)}.", ""]
    for paragraph in s.intro:
        lines += [paragraph, ""]
    for t in s.tables:
        lines += _table(t)
    for caption, path in s.figures:
        rel = os.path.relpath(path, docs)
        lines += [f"![{caption}]({rel})", "", f"*{caption}.*", ""]
    for note in s.notes:
        lines += [note, ""]
    return lines + _findings(s.key)


def render_markdown(machine: Machine, cfg: BenchConfig, sections: Sequence[Section], *,
                    command: str, total_seconds: float, load_end: tuple[float, float, float],
                    docs: Path) -> str:
    lines = [
        "# Benchmarks: run time against error, the render budget, numerical stress",
        "",
        f"Written by `{command}` in one run ({fmt_time(total_seconds)}); do not edit by hand, "
        "rerun the command. Raw numbers: [benchmarks/results.json](benchmarks/results.json). "
        "Every time is a median over repeats with the minimum and maximum beside it unless a "
        "table says otherwise; errors are measured against exact answers.",
        "",
    ]
    lines += _machine(machine, cfg, command, total_seconds, load_end)
    lines += _targets(sections)
    for s in sections:
        lines += _section(s, docs)
    return "\n".join(lines).rstrip() + "\n"


def write_report(output: Path, machine: Machine, cfg: BenchConfig, sections: Sequence[Section],
                 *, command: str, total_seconds: float) -> tuple[Path, Path]:
    """Write the page and the raw results next to its figures; returns both paths."""
    load_end = os.getloadavg()
    load = (round(load_end[0], 2), round(load_end[1], 2), round(load_end[2], 2))
    docs = output.parent
    text = render_markdown(machine, cfg, sections, command=command, total_seconds=total_seconds,
                           load_end=load, docs=docs)
    output.parent.mkdir(parents=True, exist_ok=True)
    output.write_text(text, encoding="utf-8")
    raw: dict[str, Any] = {
        "command": command,
        "total_seconds": total_seconds,
        "machine": machine.as_dict(),
        "load_average_at_end": load,
        "config": cfg.__dict__,
        "sections": [s.as_dict() for s in sections],
    }
    results = docs / "benchmarks" / "results.json"
    results.parent.mkdir(parents=True, exist_ok=True)
    results.write_text(json.dumps(_finite(raw), indent=1, default=_jsonable), encoding="utf-8")
    return output, results


def _finite(value: Any) -> Any:
    """JSON has no inf or NaN: write them as the strings "inf", "-inf" and "nan"."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {str(k): _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    return value


def _jsonable(value: object) -> object:
    if hasattr(value, "item"):
        return value.item()  # numpy scalars
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    return repr(value)
