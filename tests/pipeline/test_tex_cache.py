"""A worker's formula cache (collision_lessons/pipeline/tex_cache.py): each formula compiled once,
in a private folder, and renamed into place whole; a compile stopped half-way leaves nothing
under the formula's name."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from manim import MathTex, tempconfig
from manim.mobject.text import tex_mobject

from collision_lessons.pipeline import tex_cache

pytestmark = pytest.mark.render

FORMULA = r"v_1 = \frac{(m_1 - e m_2) u_1}{m_1 + m_2}"


@pytest.fixture
def compiles(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[tuple[str, str | None]]]:
    """The formulas Manim itself compiles (the code and environment MathTex gives it), with the
    cache installed over it (undone after)."""
    made: list[tuple[str, str | None]] = []
    manim_own = tex_mobject.tex_to_svg_file  # type: ignore[attr-defined]

    def counted(expression: str, environment: str | None = None, tex_template: Any = None
                ) -> Any:
        made.append((expression, environment))
        return manim_own(expression, environment, tex_template)

    monkeypatch.setattr(tex_mobject, "tex_to_svg_file", counted)
    tex_cache.install()
    yield made


def test_a_formula_is_compiled_once_and_only_its_svg_is_left_in_the_tex_folder(
        compiles: list[tuple[str, str | None]], tmp_path: Path) -> None:
    tex_dir = tmp_path / "Tex"
    with tempconfig({"tex_dir": str(tex_dir)}):
        first = MathTex(FORMULA)
        second = MathTex(FORMULA)
        assert len(compiles) == 1 and FORMULA in compiles[0][0]
        expected = tex_cache.svg_path(*compiles[0], None)
    assert [p.name for p in tex_dir.iterdir()] == [expected.name]
    assert expected.read_text(encoding="utf-8").rstrip().endswith("</svg>")
    assert len(first.submobjects[0]) == len(second.submobjects[0]) > 10  # glyphs drawn


def test_a_compile_stopped_half_way_leaves_nothing_under_the_formulas_name(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    from manim import config

    def killed(expression: str, environment: str | None = None, tex_template: Any = None
               ) -> Any:
        half = tex_cache.svg_path(expression, environment, tex_template)
        assert half.parent != tex_dir and half.parent.parent == tex_dir  # a private folder
        half.write_text("<svg><path d='M 0 0", encoding="utf-8")  # dvisvgm, interrupted
        raise KeyboardInterrupt

    tex_dir = tmp_path / "Tex"
    monkeypatch.setattr(tex_mobject, "tex_to_svg_file", killed)
    tex_cache.install()
    with tempconfig({"tex_dir": str(tex_dir)}), pytest.raises(KeyboardInterrupt):
        MathTex(FORMULA)
    assert list(tex_dir.iterdir()) == []
    assert Path(config.get_dir("tex_dir")) != tex_dir  # the private folder's setting undone


def test_a_formula_latex_refuses_leaves_its_log_where_the_error_says(
        monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    tex_dir = tmp_path / "Tex"
    # Manim's own compile under the cache, put back after the test.
    monkeypatch.setattr(tex_mobject, "tex_to_svg_file", tex_mobject.tex_to_svg_file)
    tex_cache.install()
    with tempconfig({"tex_dir": str(tex_dir)}), pytest.raises(ValueError) as caught:
        MathTex(r"\notacommand{x}")
    log = Path(str(caught.value).split("the log file: ", 1)[1].strip())
    assert log.parent == tex_dir and "Undefined control sequence" in log.read_text("utf-8")
    assert [p for p in tex_dir.iterdir() if p.suffix != ".log"] == []
