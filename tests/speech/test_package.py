"""The speech is a package of its own: Manim-free, and imported by the drawing kit, never the
other way round (docs/ARCHITECTURE.md, "Who imports whom")."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

import pytest

SPEECH = Path(__file__).resolve().parents[2] / "scenes" / "speech"
KIT = SPEECH.parent / "kit"


def _imported(path: Path) -> set[str]:
    """Every module a file imports, anywhere in it (at import time or inside a function)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), filename=str(path))
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module:
            found.add(node.module if node.level == 0 else f"scenes.speech.{node.module}")
    return found


def test_no_speech_module_imports_manim_the_drawing_kit_or_the_pipeline() -> None:
    for path in sorted(SPEECH.glob("*.py")):
        for module in _imported(path):
            top = module.split(".")[0]
            assert top not in ("manim", "collision_lessons"), (path.name, module)
            assert not module.startswith("scenes.kit"), (path.name, module)


def test_importing_the_speech_package_loads_neither_manim_nor_the_kit() -> None:
    code = ("import sys, scenes.speech.spoken, scenes.speech.voice, scenes.speech.soundtrack; "
            "bad = sorted(m for m in sys.modules if m.split('.')[0] == 'manim' "
            "or m.startswith('scenes.kit')); print(bad)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, cwd=SPEECH.parents[1])
    assert done.stdout.strip() == "[]"


def test_the_drawing_kit_says_and_sounds_through_the_speech_package() -> None:
    # The timeline speaks every caption and the motion kit makes the collisions' clicks with it.
    assert {"scenes.speech.spoken", "scenes.speech.voice", "scenes.speech.soundtrack"} \
        <= _imported(KIT / "timeline.py")
    assert "scenes.speech.soundtrack" in _imported(KIT / "motion.py")


def test_every_collision_shown_is_heard_louder_for_a_larger_impulse_never_silent() -> None:
    from scenes.speech.soundtrack import CLICK_MIN_GAIN, clicks_from_contacts

    # The energy-transfer replays: 0.01 kg, 1 kg and 100 kg hitting 1 kg at rest, 2 m/s.
    contacts = [(10, 0.0396), (40, 2.0), (70, 3.96), (71, 0.0), (90, 1e-9)]
    clicks = clicks_from_contacts(contacts, 30.0)
    assert [c.time_s for c in clicks] == [10 / 30, 40 / 30, 70 / 30, 90 / 30]
    gains = [c.gain for c in clicks]
    assert gains[2] == 1.0 and gains[0] == pytest.approx(0.1, rel=1e-3)  # sqrt(0.01)
    assert gains[0] < gains[1] < gains[2] and min(gains) == CLICK_MIN_GAIN
