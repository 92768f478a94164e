"""Running the real pipeline for section 2, always in a throw-away copy of the project.

The copy holds the code, the lessons file and the pyproject, not ``.git``, ``.venv`` or
``media/``; commands run with the copy first on ``PYTHONPATH`` and ``--root`` pointing at it, so
its renders, its manifest and any edit made to it (the one-formula change) never touch the real
tree.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

__all__ = ["ROOT", "CliRun", "ProjectCopy", "missing_tex", "video_bytes"]

ROOT = Path(__file__).resolve().parents[1]
_IGNORE = shutil.ignore_patterns(".git", ".venv", "media", "__pycache__", ".pytest_cache",
                                 ".ruff_cache", ".mypy_cache", ".hypothesis", "*.egg-info")
#: Longest a single command may run (s): a hung render must not hang the benchmark.
COMMAND_TIMEOUT = 4 * 3600


@dataclass(frozen=True)
class CliRun:
    args: tuple[str, ...]
    seconds: float
    returncode: int
    stdout: str
    stderr: str

    @property
    def ok(self) -> bool:
        return self.returncode == 0

    def tail(self, lines: int = 6) -> str:
        text = (self.stdout + "\n" + self.stderr).strip().splitlines()
        return " / ".join(text[-lines:])

    def failure(self) -> str:
        """The exit code and the last lines of output, for a note saying a command failed."""
        return f"exit code {self.returncode}: {self.tail()}"


def missing_tex() -> str | None:
    """Why the lessons cannot render here (LaTeX or dvisvgm missing), or None."""
    if shutil.which("latex") is None or shutil.which("dvisvgm") is None:
        return "LaTeX or dvisvgm is not installed (apt-get install texlive dvisvgm)"
    return None


def video_bytes(entry: dict[str, Any]) -> int:
    """The size of the video among a manifest entry's files."""
    files = entry.get("bytes", {})
    return int(next((v for k, v in files.items() if k.endswith(".mp4")), 0))


class ProjectCopy:
    """A copy of the project under ``folder``, with its own ``media/``."""

    def __init__(self, folder: Path, source: Path = ROOT) -> None:
        self.root = folder / "project"
        if self.root.exists():
            shutil.rmtree(self.root)
        shutil.copytree(source, self.root, ignore=_IGNORE)
        self.media = self.root / "media"
        #: More environment for the commands run in the copy (a speech cache, say).
        self.extra_env: dict[str, str] = {}

    def settings(self) -> dict[str, str]:
        """The variables that make a process import and render this copy."""
        path = os.pathsep.join(p for p in (str(self.root), os.environ.get("PYTHONPATH")) if p)
        return {"PYTHONPATH": path, "COLLISION_LESSONS_ROOT": str(self.root)}

    def env(self) -> dict[str, str]:
        env = {**os.environ, **self.settings(), **self.extra_env}
        env.pop("CI", None)  # plain progress lines either way; CI mode must not change timings
        return env

    def python(self, *args: str, timeout: float = COMMAND_TIMEOUT) -> CliRun:
        start = time.perf_counter()
        proc = subprocess.run([sys.executable, *args], cwd=self.root, env=self.env(),
                              capture_output=True, text=True, timeout=timeout, check=False)
        return CliRun(tuple(args), time.perf_counter() - start, proc.returncode, proc.stdout,
                      proc.stderr)

    def cli(self, *args: str) -> CliRun:
        """``collision-lessons --root <copy> <args>`` in a fresh interpreter (as a user runs it)."""
        return self.python("-m", "collision_lessons", "--root", str(self.root), *args)

    def manifest(self) -> dict[str, Any]:
        path = self.media / "manifest.json"
        return json.loads(path.read_text(encoding="utf-8")) if path.is_file() else {}

    def entries(self, quality: str) -> dict[str, dict[str, Any]]:
        """Manifest entries of every lesson rendered at ``quality``."""
        lessons = self.manifest().get("lessons", {})
        return {name: by_quality[quality] for name, by_quality in lessons.items()
                if isinstance(by_quality, dict) and quality in by_quality}

    def video(self, lesson: str, quality: str) -> Path:
        return self.media / "lessons" / lesson / quality / f"{lesson}.mp4"

    def verify(self, quality: str) -> tuple[list[dict[str, Any]], CliRun]:
        code = ("import json, sys; from collision_lessons.verify import verify_lessons; "
                "print(json.dumps([r.to_dict() for r in verify_lessons(None, sys.argv[1])], "
                "default=str))")
        run = self.python("-c", code, quality)
        if not run.ok:
            return [], run
        return json.loads(run.stdout.strip().splitlines()[-1]), run

    def probe(self, lesson: str, quality: str, *extra: str) -> tuple[dict[str, Any] | None,
                                                                    CliRun]:
        run = self.python("-m", "benchmarks.render_probe", lesson, "--quality", quality,
                          *extra)
        if not run.ok:
            return None, run
        return json.loads(run.stdout.strip().splitlines()[-1]), run

    def edit(self, relative: str, old: str, new: str) -> bool:
        """Replace ``old`` by ``new`` once in a file of the copy; False if ``old`` is absent."""
        path = self.root / relative
        if not path.is_file():
            return False
        text = path.read_text(encoding="utf-8")
        if old not in text:
            return False
        path.write_text(text.replace(old, new, 1), encoding="utf-8")
        return True
