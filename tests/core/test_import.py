"""``import collision_core`` is light: neither manim nor sympy comes with it."""

from __future__ import annotations

import subprocess
import sys

import collision_core

HEAVY = ("manim", "sympy", "mpmath")


def test_importing_the_core_imports_neither_manim_nor_sympy() -> None:
    # A fresh interpreter: this test process may already hold sympy for other tests.
    code = (
        "import sys, collision_core\n"
        f"heavy = sorted(m for m in sys.modules if m.split('.')[0] in {HEAVY!r})\n"
        "print(' '.join(heavy))\n"
    )
    result = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=False, timeout=60
    )
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "", f"importing collision_core imported {result.stdout}"


def test_every_exported_name_exists_once_and_is_documented() -> None:
    names = collision_core.__all__
    assert len(names) == len(set(names))
    assert names == sorted(names)
    for name in names:
        value = getattr(collision_core, name)
        assert value.__doc__, f"collision_core.{name} has no docstring"


def test_the_issue_api_is_at_the_top_level() -> None:
    required = {
        "collide", "restitution", "restitution_from_heights", "rebound_height",
        "bounce_schedule", "bounce_totals", "momentum", "kinetic_energy", "kinetic_energy_lost",
        "energy_transfer_fraction", "perfectly_inelastic", "fractional_energy_loss", "impulse",
        "average_force", "landing_speed",
    }  # fmt: skip
    assert required <= set(collision_core.__all__)
