"""Helpers of the pipeline tests: copies of a project, and the CLI run in or out of process."""

from __future__ import annotations

import contextlib
import io
import os
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

from collision_lessons.cli import main

__all__ = ["CLI", "CLI_COMMAND", "FIXTURE", "REPO", "Outcome", "checkout_env", "copy_rendered",
           "copy_tree", "lessons_to_render", "run_cli", "run_cli_process"]

REPO = Path(__file__).resolve().parents[1]
FIXTURE = Path(__file__).parent / "pipeline" / "fixtures" / "project"
CLI = Path(sys.executable).with_name("collision-lessons")
#: ``collision-lessons`` as a subprocess runs it in the tests: this checkout's package, by this
#: interpreter, with the checkout first on the path (:func:`checkout_env`). The console script
#: imports whichever checkout the environment was installed from, which is another one when the
#: tests run in a git worktree.
CLI_COMMAND = (sys.executable, "-m", "collision_lessons")
#: What a copy of the repository leaves out.
_NOT_COPIED = shutil.ignore_patterns(
    ".git", ".venv", "media", "__pycache__", ".pytest_cache", ".hypothesis", ".mypy_cache",
    ".ruff_cache", "*.egg-info", "build", "dist", "node_modules",
)


@dataclass
class Outcome:
    code: int
    out: str
    err: str


def run_cli(root: Path, *args: str) -> Outcome:
    """``collision-lessons --root <root> ARGS`` in this process (its workers are processes)."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["--root", str(root), *args])
    return Outcome(code, out.getvalue(), err.getvalue())


def checkout_env(env: dict[str, str] | None = None, **extra: str) -> dict[str, str]:
    """``env`` (default this process's environment) with this checkout first on PYTHONPATH, so
    that a subprocess, and every process it starts, imports this checkout's packages; plus
    ``extra``."""
    out = dict(os.environ if env is None else env)
    out["PYTHONPATH"] = os.pathsep.join(p for p in (str(REPO), out.get("PYTHONPATH", "")) if p)
    out.update(extra)
    return out


def run_cli_process(root: Path, *args: str, timeout: float = 300,
                    env: dict[str, str] | None = None) -> subprocess.CompletedProcess[str]:
    """The command in a process of its own, as a user runs it (start-up included)."""
    return subprocess.run([*CLI_COMMAND, "--root", str(root), *args], capture_output=True,
                          text=True, timeout=timeout, check=False, env=checkout_env(env))


def copy_tree(source: Path, target: Path) -> Path:
    shutil.copytree(source, target, ignore=_NOT_COPIED, symlinks=True)
    return target


def copy_rendered(source: Path, target: Path) -> Path:
    """A copy of a rendered project, its media included (minus caches)."""
    shutil.copytree(source, target, symlinks=True,
                    ignore=shutil.ignore_patterns("__pycache__", ".cache", ".tmp"))
    return target


def lessons_to_render(root: Path) -> set[str]:
    """The lessons a preview render of the project at ``root`` would render now (its plan)."""
    from collision_lessons.pipeline.manifest import read_manifest
    from collision_lessons.pipeline.plan import make_plan
    from collision_lessons.pipeline.project import load_project, read_lessons

    project = load_project(root)
    lessons = read_lessons(project)
    manifest, _ = read_manifest(project.manifest_path)
    plan = make_plan(project, lessons, list(lessons), "preview", manifest)
    return {item.lesson for item in plan.to_render}
