"""The system pieces a render needs, checked before anything renders.

Without them Manim fails halfway through a lesson with a traceback; here each missing piece is
one line that says what to install (Debian/Ubuntu package names; ``tools/bootstrap.sh`` installs
them all):

* ``latex`` and ``dvisvgm``, which typeset every formula and number shown as TeX;
* the LaTeX files Manim's default template loads (``standalone``, ``preview``, ``amsmath``,
  ``amssymb``, ``babel`` with English);
* ``fc-match`` (fontconfig) and every font family the project names: string constants called
  ``FONT`` or ``*_FONT`` in the project's modules, and the families its last renders used.
"""

from __future__ import annotations

import ast
import shutil
import subprocess
from collections.abc import Iterable

from collision_lessons.pipeline.project import Project

__all__ = ["LATEX_FILES", "SystemPiecesMissing", "missing_pieces", "project_fonts"]


class SystemPiecesMissing(Exception):
    """LaTeX, dvisvgm or a font is missing; the message says what to install (a line each)."""


#: File kpsewhich must find -> the Debian package that has it.
LATEX_FILES = {
    "standalone.cls": "texlive-latex-extra",
    "preview.sty": "preview-latex-style (or texlive-latex-extra)",
    "amsmath.sty": "texlive-latex-base",
    "amssymb.sty": "texlive-base",
    "babel.sty": "texlive-latex-base",
    "english.ldf": "texlive-lang-english",
}
_PROGRAMS = {
    "latex": "texlive-latex-base (TeX Live's latex)",
    "dvisvgm": "dvisvgm",
}


def project_fonts(project: Project) -> set[str]:
    """Font families named by ``FONT`` / ``*_FONT`` string constants in the project's code."""
    families = set()
    for package in project.packages:
        for path in (project.root / package).rglob("*.py"):
            module = ".".join(path.relative_to(project.root).with_suffix("").parts)
            if not project.is_project_module(module.removesuffix(".__init__")):
                continue
            try:
                tree = ast.parse(path.read_bytes())
            except (SyntaxError, ValueError):
                continue
            for stmt in tree.body:
                if (isinstance(stmt, ast.Assign) and isinstance(stmt.value, ast.Constant)
                        and isinstance(stmt.value.value, str)):
                    for target in stmt.targets:
                        if isinstance(target, ast.Name) and (
                                target.id == "FONT" or target.id.endswith("_FONT")):
                            families.add(stmt.value.value)
    return families


def _font_family_found(family: str) -> bool:
    result = subprocess.run(["fc-match", "-f", "%{family}", family], capture_output=True,
                            text=True, check=False)
    names = {name.strip().lower() for name in result.stdout.split(",")}
    return result.returncode == 0 and family.lower() in names


def missing_pieces(project: Project, fonts: Iterable[str] = ()) -> list[str]:
    """One line per missing piece, saying what to install; empty when all is there."""
    missing = [f"{program} not found on PATH: install {package}"
               for program, package in _PROGRAMS.items() if shutil.which(program) is None]
    if shutil.which("kpsewhich") is not None:
        result = subprocess.run(["kpsewhich", *LATEX_FILES], capture_output=True, text=True,
                                check=False)
        found = {line.rsplit("/", 1)[-1] for line in result.stdout.splitlines()}
        missing.extend(f"LaTeX file {name} not found: install {package}"
                       for name, package in LATEX_FILES.items() if name not in found)
    elif shutil.which("latex") is not None:
        missing.append("kpsewhich not found on PATH: install texlive-binaries")
    families = sorted(set(fonts) | project_fonts(project))
    if shutil.which("fc-match") is None:
        missing.append("fc-match not found on PATH: install fontconfig")
    else:
        missing.extend(
            f"font {family!r} not found by fontconfig: install it (DejaVu: fonts-dejavu-core)"
            for family in families if family and not _font_family_found(family))
    return missing
