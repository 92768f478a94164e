"""The options of ``collision-lessons bench``, importable at no cost by the main command line.

Only the standard library is imported here; :func:`run` imports the benchmark itself when the
command actually runs, so ``collision-lessons list`` and a no-op ``render`` stay fast.
"""

from __future__ import annotations

import argparse
from pathlib import Path

__all__ = ["DEFAULT_OUTPUT", "PRESET_NAMES", "SECTIONS", "add_arguments", "run"]

#: Section number -> (key, title).
SECTIONS = {
    1: ("core", "1. Core methods: run time against error"),
    2: ("render", "2. The render budget"),
    3: ("stress", "3. Numerical stress"),
}
#: The presets of :mod:`scenes.benchmarks.config` (checked against it by the tests).
PRESET_NAMES = ("full", "quick", "tiny")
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


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true",
                        help="smaller sizes, preview renders only, no render experiments")
    parser.add_argument("--preset", choices=PRESET_NAMES, default=None,
                        help="sizes of the run (default: full, or quick with --quick)")
    parser.add_argument("--sections", type=_sections, default=sorted(SECTIONS),
                        help="which sections to run, e.g. 1,3 (default: 1,2,3)")
    parser.add_argument("--output", type=Path, default=DEFAULT_OUTPUT,
                        help=f"the page to write (default: {DEFAULT_OUTPUT}); plots and "
                             "results.json go to benchmarks/ beside it")


def run(args: argparse.Namespace) -> int:
    from scenes.benchmarks.cli import run as run_bench_command

    return run_bench_command(args)
