"""A worker's formula cache written whole: an ``.svg`` in the Tex folder is always complete.

Manim keeps each compiled formula as ``<tex_dir>/<hash of its .tex code>.svg`` and uses any file
it finds under that name. It makes one where the reader looks: LaTeX and dvisvgm write into
the Tex folder itself, and ``dvisvgm`` writes the ``.svg`` in place. A worker stopped in the
middle (Ctrl-C, SIGTERM when its parent dies) can leave half an ``.svg`` behind, which every
later render of that worker would then take for the formula.

:func:`install` makes the worker compile each formula the cache does not have in a private
folder inside the Tex folder, then rename the finished ``.svg`` into place (one rename on one
file system): a file under a formula's name is always the whole of it, and two processes
sharing a Tex folder never see each other's half-made files (Manim also deletes every file of
its Tex folder that is not ``.svg`` or ``.tex`` after a compile, which would remove another
compile's ``.dvi``). A formula that does not compile leaves its TeX log in the Tex folder, as
Manim's own compile does, and the error names it there.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

__all__ = ["COMPILING_PREFIX", "install", "svg_path"]

#: The private folders compiles run in, inside the Tex folder (removed after each compile).
COMPILING_PREFIX = ".compiling-"


def svg_path(expression: str, environment: str | None, tex_template: Any) -> Path:
    """Where Manim looks for the compiled ``expression`` (its name is the hash of the whole
    ``.tex`` code: the template and the expression, as ``generate_tex_file`` names it)."""
    from manim import config
    from manim.utils.tex_file_writing import tex_hash

    template = tex_template if tex_template is not None else config.tex_template
    code = (template.get_texcode_for_expression_in_env(expression, environment)
            if environment is not None else template.get_texcode_for_expression(expression))
    return Path(config.get_dir("tex_dir")) / f"{tex_hash(code)}.svg"


def install() -> None:
    """Make ``MathTex`` and ``Tex`` of this process compile formulas as the module docstring
    says (Manim's ``tex_to_svg_file``, as ``tex_mobject`` calls it, is wrapped)."""
    from manim import tempconfig
    from manim.mobject.text import tex_mobject

    original = tex_mobject.tex_to_svg_file  # type: ignore[attr-defined]
    if getattr(original, "compiles_whole", False):
        return

    def tex_to_svg_file(expression: str, environment: str | None = None,
                        tex_template: Any = None) -> Path:
        final = svg_path(expression, environment, tex_template)
        if final.exists():
            return final
        final.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryDirectory(dir=final.parent, prefix=COMPILING_PREFIX) as private:
            try:
                with tempconfig({"tex_dir": private}):
                    made = Path(original(expression, environment, tex_template))
            except Exception as error:
                # Manim's message names the TeX log, which stays in the Tex folder as it does
                # in Manim's own compiles (the worker reads the first error from it).
                for log in Path(private).glob("*.log"):
                    os.replace(log, final.parent / log.name)
                if isinstance(error, ValueError) and private in str(error):
                    raise ValueError(str(error).replace(private, str(final.parent))) from error
                raise
            if made.name != final.name:
                raise RuntimeError(f"Manim named the formula {made.name}, not {final.name}: "
                                   "this Manim names compiled formulas another way")
            os.replace(made, final)
        return final

    tex_to_svg_file.compiles_whole = True  # type: ignore[attr-defined]
    tex_mobject.tex_to_svg_file = tex_to_svg_file  # type: ignore[attr-defined]
