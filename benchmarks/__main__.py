"""``python -m benchmarks``: rerun the benchmarks and write docs/BENCHMARKS.md."""

from __future__ import annotations

import sys

from benchmarks.cli import main

sys.exit(main())
