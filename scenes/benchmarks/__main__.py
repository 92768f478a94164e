"""``python -m scenes.benchmarks``: the same as ``collision-lessons bench``."""

from __future__ import annotations

import sys

from scenes.benchmarks.cli import main

sys.exit(main())
