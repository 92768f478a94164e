"""``collision-lessons package [--lesson NAME ...] [--quality Q] [--dry-run] [--no-wait]``.

Registered in :mod:`collision_lessons.cli` (``add_package`` in its ``COMMANDS``). Prints the
plan, a line per package built and the summary; exits 1 when a package could not be built (a
lesson not rendered, say: the line names it and the command that renders it), 2 for an unknown
lesson or a locked ``media/`` with ``--no-wait``.
"""

from __future__ import annotations

import argparse
import os
from typing import Any

__all__ = ["add_package", "run_package"]


def run_package(args: argparse.Namespace) -> int:
    from collision_lessons.pipeline.project import load_project
    from collision_lessons.scorm.packages import PackageOptions, package, packages_dir

    project = load_project(args.root, args.media)
    options = PackageOptions(lessons=tuple(args.lesson or ()), quality=args.quality,
                             dry_run=args.dry_run, wait=not args.no_wait)
    result = package(project, options, lambda text: print(text, flush=True))
    if args.dry_run:
        return result.exit_code
    for file, error in result.failed.items():
        print(f"failed {file}: {error}")
    print(result.summary())
    folder = packages_dir(project)
    if folder.is_dir():
        try:
            shown = os.path.relpath(folder)
        except ValueError:
            shown = str(folder)
        print(f"packages: {shown}")
    return result.exit_code


def add_package(commands: Any) -> None:
    from collision_lessons.pipeline.page import PAGE_QUALITIES
    from collision_lessons.pipeline.project import QUALITIES

    parser = commands.add_parser(
        "package", help="SCORM 1.2 packages of the rendered lessons, for an LMS "
                        "(media/packages/: one per lesson and collision-lessons.zip)")
    parser.add_argument("--lesson", action="append", metavar="NAME",
                        help="package this lesson (repeatable); without it every lesson is "
                             "packaged, and the module package collision-lessons.zip too")
    parser.add_argument("--quality", choices=list(QUALITIES), default=None,
                        help="the videos' quality (default: the page's, the first rendered of "
                             f"{', '.join(PAGE_QUALITIES)})")
    parser.add_argument("--dry-run", action="store_true",
                        help="print what would be built and why; write nothing")
    parser.add_argument("--no-wait", action="store_true",
                        help="if a render holds media/, stop at once instead of waiting")
    parser.set_defaults(handler=run_package)
