"""``python -m benchmarks`` (``make bench``): rerun every benchmark and write
``docs/BENCHMARKS.md``.

The harness is part of the repository, not of the installed package: it is run from a checkout,
whose root is on ``sys.path`` when run as ``python -m benchmarks`` from it.
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
import time
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path

from benchmarks.config import PRESETS, BenchConfig, preset
from benchmarks.machine import describe_machine
from benchmarks.report import Section, write_report

__all__ = ["DEFAULT_OUTPUT", "SECTIONS", "build_parser", "main", "run_bench"]

#: Section number -> (key, title).
SECTIONS = {
    1: ("core", "1. Core methods: run time against error"),
    2: ("render", "2. The render budget"),
    3: ("stress", "3. Numerical stress"),
    4: ("cluster", "4. Rendering on a Dask cluster"),
}
DEFAULT_OUTPUT = Path("docs/BENCHMARKS.md")


def _sections(text: str) -> list[int]:
    try:
        numbers = sorted({int(part) for part in text.split(",") if part.strip()})
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--sections must be numbers from {sorted(SECTIONS)} separated by commas, "
            f"got {text!r}") from None
    bad = [n for n in numbers if n not in SECTIONS]
    if bad or not numbers:
        raise argparse.ArgumentTypeError(
            f"--sections must be numbers from {sorted(SECTIONS)}, got {text!r}")
    return numbers


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m benchmarks", description=__doc__)
    parser.add_argument("--quick", action="store_true",
                        help="smaller sizes, preview renders only, no render experiments")
    parser.add_argument("--preset", choices=sorted(PRESETS), default=None,
                        help="sizes of the run (default: full, or quick with --quick)")
    parser.add_argument("--sections", type=_sections, default=sorted(SECTIONS),
                        help="which sections to run, e.g. 1,3 (default: all)")
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT,
                        help=f"the page to write (default: {DEFAULT_OUTPUT}); plots and "
                             "results.json go to benchmarks/ beside it")
    return parser


def _runner(number: int) -> Callable[..., Section]:
    if number == 1:
        from benchmarks.core_bench import run_core_section

        return run_core_section
    if number == 2:
        from benchmarks.render_bench import run_render_section

        return run_render_section
    if number == 3:
        from benchmarks.stress_bench import run_stress_section

        return run_stress_section
    from benchmarks.cluster_bench import run_cluster_section

    return run_cluster_section


def run_bench(cfg: BenchConfig, numbers: Sequence[int], output: Path, *, command: str,
              log: Callable[[str], None] = print) -> tuple[list[Section], bool]:
    """Run the chosen sections and write the report; returns the sections and whether all
    of them ran (a section that raised is written as not measured, with the error)."""
    machine = describe_machine()
    start = time.perf_counter()
    figures = output.parent / "benchmarks"
    sections: list[Section] = []
    ok = True
    for number in sorted(SECTIONS):
        key, title = SECTIONS[number]
        if number not in numbers:
            sections.append(Section(key, title, not_measured=(
                f"section {number} was not selected (--sections "
                f"{','.join(str(n) for n in numbers)})")))
            continue
        log(f"bench: section {title} ...")
        load = os.getloadavg()
        t0 = time.perf_counter()
        try:
            # Section 4's paper estimate reads section 2's per-lesson costs if it ran.
            section = (_runner(number)(cfg, figures, sections) if number == 4
                       else _runner(number)(cfg, figures))
        except Exception as exc:  # a failing section must not lose the others' results
            ok = False
            traceback.print_exc()
            section = Section(key, title, not_measured=f"it failed: {type(exc).__name__}: {exc}")
        section.seconds = time.perf_counter() - t0
        section.intro.insert(0, f"Load average when this section started: {load[0]:.2f} "
                                f"(1 min), {load[1]:.2f} (5 min) on {os.cpu_count()} cores.")
        log(f"bench: {title} done in {section.seconds:.1f} s")
        sections.append(section)
    total = time.perf_counter() - start
    page, raw = write_report(output, machine, cfg, sections, command=command,
                             total_seconds=total)
    log(f"bench: wrote {page} and {raw} ({total:.1f} s)")
    return sections, ok


def main(argv: Sequence[str] | None = None) -> int:
    given = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(given)
    cfg = preset(args.preset or ("quick" if args.quick else "full"))
    command = shlex.join(["python", "-m", "benchmarks", *given])
    _, ok = run_bench(cfg, args.sections, args.output, command=command)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
