"""``collision-lessons verify [LESSON ...] [--quality Q] [--json FILE]``.

Registered in :mod:`collision_lessons.cli` (``add_verify`` in its ``COMMANDS``). Prints each
lesson's figures (:func:`collision_lessons.verify.report.format_result`) and exits 1 when any lesson
misses a bound or has not been rendered at that quality, 2 for an unknown lesson.
"""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

__all__ = ["add_verify", "run_verify"]

EXIT_UNUSABLE = 2


def run_verify(args: argparse.Namespace) -> int:
    from collision_lessons.verify import format_result, verify_lessons

    try:
        results = verify_lessons(args.lessons, args.quality, args.media, root=args.root)
    except ValueError as error:
        print(f"collision-lessons verify: {error}", file=sys.stderr)
        return EXIT_UNUSABLE
    for result in results:
        print(format_result(result), flush=True)
    failed = [r.lesson for r in results if not r.ok]
    print(f"verify: {len(results) - len(failed)} of {len(results)} lessons pass at "
          f"{args.quality}" + (f"; failed: {', '.join(failed)}" if failed else ""))
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump([r.to_dict() for r in results], f, indent=1, default=str)
    return 1 if failed else 0


def add_verify(commands: Any) -> None:
    from collision_lessons.pipeline.project import DEFAULT_QUALITY, QUALITIES

    parser = commands.add_parser(
        "verify", help="check that each rendered video shows what the physics says "
                       "(positions, collision frames, contact, apex heights)")
    parser.add_argument("lessons", nargs="*", metavar="LESSON",
                        help="lessons to verify (default: every lesson in the lessons file)")
    parser.add_argument("--quality", choices=list(QUALITIES), default=DEFAULT_QUALITY,
                        help=f"which render to check (default {DEFAULT_QUALITY})")
    parser.add_argument("--json", metavar="FILE", help="also write every figure to FILE")
    parser.set_defaults(handler=run_verify)
