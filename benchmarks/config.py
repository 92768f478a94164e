"""Sizes of one benchmark run: ``full`` (the published run), ``quick`` and ``tiny`` (the tests).

Only the sizes change between presets, never the methods, so a quick run exercises the same code
as the published one.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

__all__ = ["PRESETS", "BenchConfig", "preset"]


@dataclass(frozen=True)
class BenchConfig:
    name: str
    repeats: int
    #: Problem (a): all cases, the exactly checked subsample, and the slow methods' subsamples.
    n_cases: int
    n_exact: int
    n_scalar: int
    n_sympy: int
    n_simulate: int
    n_pymunk: int
    #: Stiff-spring steps (s) for problems (a) and (b).
    spring_dts_two_body: tuple[float, ...]
    spring_dts_bounce: tuple[float, ...]
    #: Rates (steps per second) of the per-frame methods.
    frame_rates: tuple[float, ...]
    #: Clacks: heavy/light mass ratio 100**clacks_digits (pi's first digits + 1 collisions).
    clacks_digits: int
    #: Bandwidth: array length for the bound beyond the last-level cache.
    n_beyond_cache: int
    #: Stress: cases per (mass ratio, e) cell, checked exactly; bounce lengths; many-body events.
    stress_cases_per_cell: int
    stress_bounce_n: int
    stress_bodies: int
    stress_events: tuple[int, ...]
    #: Hypothesis examples per test when the stress suite runs (CI: 200); 0 skips the suite.
    stress_examples: int
    clacks_stress_digits: int
    #: Renders: qualities measured and whether the long experiments run.
    qualities: tuple[str, ...]
    render_experiments: bool

    def __post_init__(self) -> None:
        for name in ("repeats", "n_cases", "n_exact", "n_scalar", "n_sympy", "n_simulate",
                     "n_pymunk", "stress_cases_per_cell", "stress_bounce_n", "stress_bodies"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        for name in ("n_exact", "n_scalar", "n_sympy", "n_simulate", "n_pymunk"):
            if getattr(self, name) > self.n_cases:
                raise ValueError(
                    f"{name} must be <= n_cases={self.n_cases}, got {getattr(self, name)}"
                )


PRESETS: dict[str, BenchConfig] = {
    "full": BenchConfig(
        name="full",
        repeats=5,
        n_cases=1_000_000,
        n_exact=20_000,
        n_scalar=100_000,
        n_sympy=200,
        n_simulate=5_000,
        n_pymunk=2_000,
        spring_dts_two_body=(1e-4, 1e-5, 1e-6),
        spring_dts_bounce=(1e-3, 3e-4, 1e-4, 1e-5, 1e-6),
        frame_rates=(15.0, 30.0, 60.0),
        clacks_digits=5,
        n_beyond_cache=20_000_000,
        stress_cases_per_cell=1_000,
        stress_bounce_n=10_000_000,
        stress_bodies=100,
        stress_events=(10_000, 100_000, 1_000_000),
        stress_examples=5_000,
        clacks_stress_digits=6,
        qualities=("preview", "720p", "1080p", "4k"),
        render_experiments=True,
    ),
    "quick": BenchConfig(
        name="quick",
        repeats=3,
        n_cases=100_000,
        n_exact=5_000,
        n_scalar=10_000,
        n_sympy=40,
        n_simulate=1_000,
        n_pymunk=300,
        spring_dts_two_body=(1e-4, 1e-5),
        spring_dts_bounce=(1e-3, 1e-4, 1e-5),
        frame_rates=(15.0, 30.0, 60.0),
        clacks_digits=4,
        n_beyond_cache=0,
        stress_cases_per_cell=100,
        stress_bounce_n=1_000_000,
        stress_bodies=50,
        stress_events=(10_000,),
        stress_examples=500,
        clacks_stress_digits=4,
        qualities=("preview",),
        render_experiments=False,
    ),
    "tiny": BenchConfig(
        name="tiny",
        repeats=1,
        n_cases=400,
        n_exact=200,
        n_scalar=200,
        n_sympy=3,
        n_simulate=20,
        n_pymunk=10,
        spring_dts_two_body=(1e-4,),
        spring_dts_bounce=(1e-3, 1e-4),
        frame_rates=(15.0, 60.0),
        clacks_digits=2,
        n_beyond_cache=0,
        stress_cases_per_cell=3,
        stress_bounce_n=2_000,
        stress_bodies=6,
        stress_events=(200,),
        stress_examples=0,
        clacks_stress_digits=2,
        qualities=("preview",),
        render_experiments=False,
    ),
}


def preset(name: str, **overrides: object) -> BenchConfig:
    """A preset by name, optionally with some sizes replaced."""
    if name not in PRESETS:
        raise ValueError(f"preset must be one of {sorted(PRESETS)}, got {name!r}")
    return replace(PRESETS[name], **overrides)  # type: ignore[arg-type]
