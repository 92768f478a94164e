"""Benchmarks of run time against error, the render budget, numerical stress and the cluster.

Run with ``python -m benchmarks`` (``make bench``) from a checkout; the result is
``docs/BENCHMARKS.md`` and the plots and raw numbers in ``docs/benchmarks/``. Nothing here is
imported by the lessons or the pipeline, and the heavy comparison libraries (manim, sympy,
pymunk, matplotlib) are imported inside the functions that use them. The comparison methods
(:mod:`benchmarks.problem_a`, :mod:`benchmarks.problem_b`) live here and never in the core.
"""

from __future__ import annotations

__all__: list[str] = []
