"""The speech is a package of its own: Manim-free, and imported by the drawing kit, never the
other way round (docs/ARCHITECTURE.md, "Who imports whom")."""

from __future__ import annotations

import ast
import subprocess
import sys
from pathlib import Path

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
