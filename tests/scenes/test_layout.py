"""The layout check (scenes/kit/layout.py): after every animation no two texts or formulas on
screen overlap, none covers a drawn body, all lie inside the usable frame, and no text fades out
over another fading in unless the scene declares it; a scene that breaks it fails where it
does, naming both texts and the time. Every lesson passes it or is listed as still to fix."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from manim import RIGHT, UP, FadeIn, FadeOut, VGroup, tempconfig
from scene_support import LOW, changed_lessons_file, scene_class

from scenes.kit import layout, theme
from scenes.kit.lessons import Lesson, load_lessons
from scenes.kit.motion import LessonScene

LESSONS = list(load_lessons())
#: A lesson of the base scene under a name that is not pending: its faults fail it.
LESSON = dataclasses.replace(load_lessons()["heavy-on-light-twice-u"], name="layout-check")
BASE: Any = scene_class("HeavyOnLightTwiceU")


@pytest.fixture(autouse=True)
def nothing_pending(monkeypatch: pytest.MonkeyPatch, request: pytest.FixtureRequest) -> None:
    """The broken scenes below draw a lesson's scene: with no lesson pending, their faults
    fail them (the tests of every lesson keep the real list)."""
    if "built" not in request.fixturenames:
        monkeypatch.setattr(layout, "LAYOUT_PENDING", frozenset())


def build(cls: type, tmp_path: Path) -> Any:
    with tempconfig({**LOW, "media_dir": str(tmp_path), "dry_run": True}):
        scene = cls(lesson=LESSON, skip_animations=True)
        scene.render()
    return scene


def fails(cls: type, tmp_path: Path) -> str:
    with pytest.raises(layout.LayoutError) as caught:
        build(cls, tmp_path)
    return str(caught.value)


class Crowded(BASE):
    """A second text put over the first: the play that shows it fails."""

    def construct(self) -> None:
        first = theme.text("first words", theme.BODY)
        second = theme.text("second words", theme.BODY).move_to(first.get_center() + 0.1 * UP)
        self.play(FadeIn(first), run_time=1.0)
        self.play(FadeIn(second), run_time=0.6)


def test_two_texts_that_overlap_fail_the_lesson_naming_both_and_the_time(tmp_path: Path
                                                                          ) -> None:
    message = fails(Crowded, tmp_path)
    assert message.startswith("lesson 'layout-check' / scene Crowded: at 1.60 s of the video,")
    assert "text 'first words'" in message and "text 'second words'" in message
    assert "self.allow_overlap(a, b, why=...)" in message


class Stacked(BASE):
    """Lines with the kit's gap, and a letter set in the space between two words: their loose
    boxes overlap, their glyphs do not."""

    def construct(self) -> None:
        lines = theme.lines(["Typography: glyphs", "quietly stacked"], theme.BODY)
        wide = theme.text("T          T", theme.BODY).move_to((0.0, -1.5, 0.0))
        inner = theme.text("o", theme.BODY).move_to(wide.get_center())
        self.boxes = [m.get_corner(-RIGHT - UP)[:2].tolist() + m.get_corner(RIGHT + UP)[:2]
                      .tolist() for m in (wide, inner)]
        self.play(FadeIn(lines), FadeIn(wide), FadeIn(inner), run_time=0.5)


def test_texts_that_only_share_their_loose_boxes_pass(tmp_path: Path) -> None:
    scene = build(Stacked, tmp_path)
    (ax0, ay0, ax1, ay1), (bx0, by0, bx1, by1) = scene.boxes
    assert ax0 < bx0 < bx1 < ax1 and ay0 < by1 and by0 < ay1  # the "o" is inside the box
    assert scene.layout_violations == []


@pytest.mark.parametrize(("edge", "shift", "words"), [
    ("right", (theme.FRAME_RIGHT + 0.1, 0.0), "right of the usable frame's edge x = 7.0"),
    ("left", (theme.FRAME_LEFT - 0.1, 0.0), "left of the usable frame's edge x = -7.0"),
    ("top", (0.0, 4.1), "above the frame's top y = 4.0"),
    ("bottom", (0.0, theme.CAPTION_SAFE_Y - 0.1), "into the bottom sixth kept for the player's"),
])
def test_a_text_past_an_edge_of_the_usable_frame_fails_naming_the_edge(
    tmp_path: Path, edge: str, shift: tuple[float, float], words: str
) -> None:
    class Cut(BASE):  # type: ignore[misc]
        def construct(self) -> None:
            label = theme.text("≈ 7.04 m", theme.SMALL)
            corner = {"right": -RIGHT, "left": RIGHT, "top": -UP, "bottom": UP}[edge]
            label.move_to((*shift, 0.0), aligned_edge=corner)
            self.play(FadeIn(label), run_time=0.5)

    message = fails(Cut, tmp_path)
    assert "text '≈ 7.04 m' leaves the usable frame" in message and words in message


@pytest.mark.parametrize(("make", "words"), [
    (lambda: theme.fit_width(theme.text("a takeaway far too long for one line of the frame "
                                        "at the smallest size", theme.SMALL), 10.0),
     "text 'a takeaway far too long for one line of…' is too small to read on a phone"),
    (lambda: theme.formula(r"v_1 = u_1 \frac{m_1 - m_2}{m_1 + m_2}", size=theme.MATH_SMALLEST - 6),
     "formula 'v_1 = u_1 \\\\frac{m_1 - m_2}{m_1 + m_2}' is too small to read on a phone"),
], ids=["text shrunk to fit", "formula set small"])
def test_a_text_or_formula_drawn_smaller_than_legible_fails(tmp_path: Path, make: Any,
                                                            words: str) -> None:
    class Tiny(BASE):  # type: ignore[misc]
        def construct(self) -> None:
            self.play(FadeIn(make()), run_time=0.6)

    message = fails(Tiny, tmp_path)
    assert words in message and "under the smallest legible" in message


class Covering(BASE):
    """A label put on ball 1 where the collision leaves it: the advance's end fails."""

    def construct(self) -> None:
        balls = self.balls_for(self.hit)
        self.play(*[FadeIn(b) for b in balls], run_time=0.5)
        end = self.positions(self.hit.key, self.hit.t_end)[0]
        self.label = theme.text("m₁", theme.SMALL).move_to(end)
        self.play(FadeIn(self.label), run_time=0.5)  # the ball is elsewhere: no fault yet
        self.advance(self.hit.key, self.hit.t_end)


def test_a_text_on_a_drawn_body_fails_after_the_motion_that_puts_it_there(tmp_path: Path
                                                                          ) -> None:
    message = fails(Covering, tmp_path)
    assert "text 'm₁' overlaps the drawn body Circle" in message
    assert "at 1.00 s" not in message  # not the play before the motion: the advance's end


class CrossFade(BASE):
    """One text fades out where another fades in, in the same play."""

    declare = False

    def construct(self) -> None:
        old = theme.text("v₂ − v₁ = 10 m/s", theme.SMALL)
        new = theme.text("e = 1", theme.SMALL).move_to(old)
        self.play(FadeIn(old), run_time=1.0)
        if self.declare:
            self.allow_overlap(old, new, why="the readout turns into e")
        self.play(FadeOut(old), FadeIn(new), run_time=0.6)


class DeclaredCrossFade(CrossFade):
    declare = True


def test_a_cross_fade_fails_unless_it_is_declared_where_it_is_made(tmp_path: Path) -> None:
    message = fails(CrossFade, tmp_path / "undeclared")
    assert "from 1.00 s to 1.60 s of the video, text 'v₂ − v₁ = 10 m/s' fades out over " \
           "text 'e = 1', which fades in" in message
    assert build(DeclaredCrossFade, tmp_path / "declared").layout_violations == []


class Twins(BASE):
    """A text faded out where its twin (the same words, in the same place) fades in."""

    def construct(self) -> None:
        old = theme.text("e = 1", theme.BODY)
        self.play(FadeIn(old), run_time=0.5)
        self.play(FadeOut(old), FadeIn(theme.text("e = 1", theme.BODY)), run_time=0.5)


def test_a_text_replaced_by_its_twin_is_no_cross_fade(tmp_path: Path) -> None:
    assert build(Twins, tmp_path).layout_violations == []


class Stale(BASE):
    """An overlap declared that no frame shows."""

    def construct(self) -> None:
        a, b = theme.text("apart", theme.SMALL), theme.text("far", theme.SMALL).shift(2 * UP)
        self.allow_overlap(a, b, why="they were to cross-fade")
        self.play(FadeIn(a), FadeIn(b), run_time=0.5)


def test_a_declared_overlap_that_no_frame_needs_fails_at_the_end(tmp_path: Path) -> None:
    message = fails(Stale, tmp_path)
    assert "the overlap declared between text 'apart' and text 'far' (they were to " \
           "cross-fade) never happened: remove the allow_overlap call" in message


class NoText(BASE):
    def construct(self) -> None:
        self.allow_overlap(VGroup(), theme.text("a", theme.SMALL), why="nothing")


def test_a_declaration_must_name_a_text_formula_or_drawn_body(tmp_path: Path) -> None:
    assert "allow_overlap(a=VGroup()) names no text, formula or drawn body" in \
        fails(NoText, tmp_path)


def test_a_pending_lesson_records_its_faults_instead_of_failing(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(layout, "LAYOUT_PENDING", frozenset({"layout-check"}))
    found = build(Crowded, tmp_path).layout_violations
    assert [(v.kind, layout.describe(v.first), layout.describe(v.second), v.at_s)
            for v in found] == [("overlap", "text 'first words'", "text 'second words'", 1.6)]


def test_a_scene_that_draws_a_pending_lessons_scene_is_pending_whatever_its_lesson(
    monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(layout, "LAYOUT_PENDING", frozenset({"heavy-on-light-twice-u"}))
    assert layout.is_pending("heavy-on-light-twice-u", BASE)
    assert layout.is_pending("another-lesson", Crowded)  # a subclass of its scene
    assert not layout.is_pending("equal-mass-exchange", scene_class("EqualMassExchange"))


def test_a_lesson_drawn_by_its_own_scene_is_found_not_pending_without_the_lessons_file(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    # A render reads no lessons file for this (a file it read would be one of its inputs).
    monkeypatch.setattr(layout, "LAYOUT_PENDING", frozenset({"heavy-on-light-twice-u", "x"}))
    monkeypatch.setattr(layout, "DEFAULT_LESSONS_FILE", tmp_path / "no-such-lessons.toml")
    assert not layout.is_pending("equal-mass-exchange", scene_class("EqualMassExchange"),
                                 own_scene="EqualMassExchange")
    with pytest.raises(FileNotFoundError):  # a subclass: only the lessons file can tell
        layout.is_pending("another-lesson", Crowded, own_scene="Crowded")


@pytest.mark.parametrize("name", LESSONS)
def test_every_title_is_drawn_at_title_size_without_shrinking(name: str) -> None:
    # The title card shrinks a title wider than the usable frame: keep every one narrower.
    title = load_lessons()[name].title
    assert theme.text(title, theme.TITLE).width <= theme.FRAME_RIGHT - theme.FRAME_LEFT, title


def test_every_pending_lesson_is_a_lesson_of_the_lessons_file() -> None:
    assert set(LESSONS) >= layout.LAYOUT_PENDING


def test_the_size_the_check_reads_is_manims_font_size_however_scaled(tmp_path: Path) -> None:
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        shown = [theme.text("m₁ = 0.1 kg", theme.SMALL).scale(0.8),
                 theme.formula(r"\frac{1}{2} m_1 u_1^{2}").scale(1.3)]
    for mobject in shown:
        glyphs = layout.glyphs_of(mobject)
        assert glyphs is not None
        assert layout.drawn_size(glyphs) == pytest.approx(mobject.font_size, rel=1e-6)


def test_the_check_compares_glyph_boxes_not_loose_ones(tmp_path: Path) -> None:
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        fraction = theme.formula(r"\frac{1}{2}")
    glyphs = layout.glyphs_of(fraction)
    assert glyphs is not None and len(glyphs.boxes) == 3  # 1, the bar, 2
    bar = glyphs.boxes[np.argmax(glyphs.boxes[:, 2] - glyphs.boxes[:, 0])]
    assert bar[3] - bar[1] < 0.1  # the bar's box is the thin bar, not the formula's height


@pytest.mark.parametrize("name", LESSONS)
def test_every_lesson_passes_the_layout_check_or_is_listed_as_still_failing(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str
) -> None:
    # A lesson that is not pending has passed: a fault would have failed its build.
    scenes = [built(load_lessons()[name]), built(load_lessons(changed_lessons_file(tmp_path))
                                                 [name])]
    found = [v.message() for scene in scenes for v in scene.layout_violations]
    if name in layout.LAYOUT_PENDING:
        assert found, f"{name} now passes the layout check: remove it from LAYOUT_PENDING"
    else:
        assert found == []
