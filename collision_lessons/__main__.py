"""``python -m collision_lessons``: the collision-lessons command, run by this interpreter from
wherever ``collision_lessons`` is imported (a checkout, without its console script)."""

from __future__ import annotations

import sys

from collision_lessons.cli import main

if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
