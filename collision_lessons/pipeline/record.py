"""What a lesson's render touched that the static depfile cannot see (see
collision_lessons.pipeline.deps).

:class:`Recorder` watches one lesson at a time, inside a worker, and records:

* ``imported``: project modules imported during the lesson (new in ``sys.modules``, or asked for
  by an import statement or ``importlib.import_module``, even when already loaded);
* ``data``: project files other than Python opened for reading;
* ``fonts``: each font family a ``Text`` or ``MarkupText`` asked for; :func:`font_file` turns a
  family into the file fontconfig picks for Pango;
* ``tex_compilers``: the TeX programs a formula went through; :func:`tex_files` turns them into
  the programs and format files to hash.

The hooks (``builtins.__import__``, ``importlib.import_module``, ``open``, ``Text.__init__``,
Manim's ``tex_to_svg_file``) are installed once per worker and record only while a lesson
renders; they cost a function call each.
"""

from __future__ import annotations

import builtins
import importlib
import io
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from collision_lessons.pipeline.project import Project

__all__ = ["Recorder", "font_file", "tex_files"]

#: TeX compiler -> the engine whose format file it loads.
_TEX_ENGINES = {"latex": "pdftex", "pdflatex": "pdftex", "xelatex": "xetex",
                "lualatex": "luahbtex"}


class Recorder:
    """Watches one lesson's render for what the static graph cannot see (see module docs)."""

    def __init__(self, project: Project) -> None:
        self.project = project
        self.active = False
        self.imported: set[str] = set()
        self.data: set[str] = set()
        self.fonts: set[str] = set()
        self.tex_compilers: set[str] = set()
        self._root = str(project.root) + os.sep
        self._media = str(project.media) + os.sep
        self._install()

    def _install(self) -> None:
        original_import = builtins.__import__
        original_open = builtins.open
        original_import_module = importlib.import_module

        def hooked_import(name: str, globals: Any = None, locals: Any = None,
                          fromlist: Any = (), level: int = 0) -> Any:
            module = original_import(name, globals, locals, fromlist, level)
            if self.active:
                absolute = name
                if level and globals:
                    package = globals.get("__package__") or ""
                    base = package.rsplit(".", level - 1)[0] if level > 1 else package
                    absolute = f"{base}.{name}" if name else base
                self._note_module(absolute)
                for item in fromlist or ():
                    if f"{absolute}.{item}" in sys.modules:  # a submodule, not a name in it
                        self._note_module(f"{absolute}.{item}")
            return module

        def hooked_import_module(name: str, package: str | None = None) -> Any:
            module = original_import_module(name, package)
            if self.active:
                self._note_module(module.__name__)
            return module

        def hooked_open(file: Any, mode: str = "r", *args: Any, **kwargs: Any) -> Any:
            if self.active and isinstance(file, str | os.PathLike) and not (
                set(mode) & set("wax+")
            ):
                self._note_file(os.fspath(file))
            return original_open(file, mode, *args, **kwargs)

        builtins.__import__ = hooked_import
        importlib.import_module = hooked_import_module
        builtins.open = hooked_open
        io.open = hooked_open

    def install_manim_hooks(self) -> None:
        from manim.mobject.text import tex_mobject, text_mobject

        for cls in (text_mobject.Text, text_mobject.MarkupText):
            self._wrap_init(cls)
        original = tex_mobject.tex_to_svg_file  # type: ignore[attr-defined]

        def hooked_tex(expression: str, environment: str | None = None,
                       tex_template: Any = None) -> Any:
            if self.active:
                from manim import config

                template = tex_template if tex_template is not None else config.tex_template
                compiler = template.tex_compiler
                self.tex_compilers.update([compiler] if isinstance(compiler, str) else compiler)
            return original(expression, environment, tex_template)

        tex_mobject.tex_to_svg_file = hooked_tex  # type: ignore[attr-defined]

    def _wrap_init(self, cls: type) -> None:
        original = cls.__init__  # type: ignore[misc]

        def init(obj: Any, *args: Any, **kwargs: Any) -> None:
            original(obj, *args, **kwargs)
            if self.active:
                self.fonts.add(getattr(obj, "font", "") or "")

        cls.__init__ = init  # type: ignore[misc]

    def _note_module(self, name: str) -> None:
        if self.project.is_project_module(name):
            self.imported.add(name)

    def _note_file(self, file: str) -> None:
        path = os.path.realpath(file)
        if (path.startswith(self._root) and not path.startswith(self._media)
                and not path.endswith((".py", ".pyc")) and os.path.isfile(path)):
            self.data.add(os.path.relpath(path, self.project.root))

    @contextmanager
    def lesson(self) -> Iterator[None]:
        before = {name for name in sys.modules if self.project.is_project_module(name)}
        self.imported, self.data, self.fonts, self.tex_compilers = set(), set(), set(), set()
        self.active = True
        try:
            yield
        finally:
            self.active = False
            after = {name for name in sys.modules if self.project.is_project_module(name)}
            self.imported |= after - before


_FONT_FILES: dict[str, str | None] = {}


def font_file(family: str) -> str | None:
    """The file fontconfig picks for ``family`` (Pango's default family for an empty name)."""
    if family not in _FONT_FILES:
        try:
            found = subprocess.run(["fc-match", "-f", "%{file}", family or "sans-serif"],
                                   capture_output=True, text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            found = ""
        _FONT_FILES[family] = os.path.realpath(found) if found else None
    return _FONT_FILES[family]


def tex_files(compilers: set[str]) -> list[str]:
    """The TeX programs and format files a formula went through (none if none was typeset)."""
    if not compilers:
        return []
    files = set()
    for program in (*compilers, "dvisvgm"):
        found = shutil.which(program)
        if found:
            files.add(os.path.realpath(found))
    for compiler in compilers:
        engine = _TEX_ENGINES.get(compiler)
        if engine is None:
            continue
        try:
            fmt = subprocess.run(
                ["kpsewhich", f"-engine={engine}", f"-progname={compiler}", f"{compiler}.fmt"],
                capture_output=True, text=True, check=True).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            continue
        if fmt:
            files.add(os.path.realpath(fmt))
    return sorted(files)
