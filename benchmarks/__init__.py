"""Benchmarks of run time against error, the render budget and numerical stress.

Run with ``collision-lessons bench``; the result is ``docs/BENCHMARKS.md`` and the plots in
``docs/benchmarks/``. Nothing here is imported by ``scenes`` itself, and the heavy comparison
libraries (manim, sympy, pymunk, matplotlib) are imported inside the functions that use them.
The comparison methods in :mod:`benchmarks.methods` live here and never in the core.
"""

from __future__ import annotations

__all__: list[str] = []
