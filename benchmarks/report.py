"""Write ``docs/BENCHMARKS.md`` and ``docs/benchmarks/results.json`` from one benchmark run."""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from benchmarks.config import BenchConfig
from benchmarks.machine import Machine
from benchmarks.report_model import Section, Table, fmt_ratio, fmt_time

__all__ = ["render_markdown", "write_report"]


def _escape(cell: str) -> str:
    return cell.replace("|", "\\|").replace("\n", " ")


def _table(t: Table) -> list[str]:
    lines = [f"**{t.title}**", ""]
    lines.append("| " + " | ".join(_escape(c) for c in t.columns) + " |")
    lines.append("|" + "|".join("---" for _ in t.columns) + "|")
    lines += ["| " + " | ".join(_escape(c) for c in row) + " |" for row in t.rows]
    lines.append("")
    lines += [f"{note}" for note in t.notes]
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


def _section(s: Section, docs: Path) -> list[str]:
    lines = [f"## {s.title}", ""]
    if s.not_measured:
        return [*lines, f"Not measured in this run: {s.not_measured}", ""]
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
    return lines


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
