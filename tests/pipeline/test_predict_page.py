"""Predict, then watch, on the course page (media/index.html) in headless Chromium: the video
pauses at the question, the choices are buttons reached with Tab and drawn with a visible focus,
an answer plays the video on, and after the reveal the page says whether it was right. Without
JavaScript the video is there as it is."""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from browser_helpers import chromium, serve

from collision_lessons.question import Question, read_question

pytestmark = [pytest.mark.browser, pytest.mark.render]

LESSON = "dot-b"
VIDEO = f"#{LESSON} video"


@pytest.fixture(scope="module")
def question(rendered_fixture: Path) -> Question:
    folder = rendered_fixture / "media" / "lessons" / LESSON / "preview"
    return read_question(folder / f"{LESSON}.question.json")


@pytest.fixture(scope="module")
def course(rendered_fixture: Path) -> Iterator[tuple[Any, list[str]]]:
    problems: list[str] = []
    with serve(rendered_fixture / "media") as url, chromium(problems) as page:
        page.goto(f"{url}/index.html")
        yield page, problems


def focused(page: Any) -> dict[str, str]:
    found: dict[str, str] = page.evaluate("""() => { const e = document.activeElement;
        const s = getComputedStyle(e);
        return {tag: e.tagName, key: e.dataset.key || '', style: s.outlineStyle,
                width: s.outlineWidth, color: s.outlineColor}; }""")
    return found


def test_the_page_pauses_at_the_question_and_tells_after_the_reveal(
        course: tuple[Any, list[str]], question: Question) -> None:
    page, problems = course
    article = page.locator(f"#{LESSON}")
    assert article.locator(".predict-note").inner_text().startswith(
        "Predict, then watch: at 0:01 the video pauses")
    assert not article.locator(".predict-prompt").is_visible()
    assert page.locator("#dot-a .predict").count() == 0  # a lesson that asks nothing
    page.evaluate(f"""() => {{ const v = document.querySelector('{VIDEO}'); v.muted = true;
                               v.play(); }}""")
    article.locator(".predict-choices").wait_for(state="visible", timeout=20_000)
    page.wait_for_function(f"document.querySelector('{VIDEO}').paused")
    at = page.evaluate(f"document.querySelector('{VIDEO}').currentTime")
    assert question.ask_s <= at < question.ask_s + 0.5  # the picture holds for 1.5 s there
    assert article.locator(".predict-prompt").inner_text() == question.prompt
    assert [b.inner_text() for b in article.locator("button").all()] == [
        c.text for c in question.choices]
    status = article.locator(".predict-status")
    assert status.get_attribute("aria-live") == "polite"
    assert status.get_attribute("role") == "status"
    # The first choice has the focus; Tab and Shift+Tab go through the choices, each drawn
    # with the page's focus outline.
    assert focused(page)["key"] == question.keys[0]
    for key, keys in ((question.keys[1], "Tab"), (question.keys[2], "Tab"),
                      (question.keys[1], "Shift+Tab")):
        page.keyboard.press(keys)
        assert focused(page) == {"tag": "BUTTON", "key": key, "style": "solid",
                                 "width": "3px", "color": "rgb(11, 87, 208)"}
    page.keyboard.press("Enter")  # a wrong prediction, with the keyboard
    page.wait_for_function(f"!document.querySelector('{VIDEO}').paused")
    assert status.inner_text() == "You predicted: To the right. Watch what happens."
    assert article.locator("button[aria-pressed=true]").get_attribute("data-key") == "right"
    page.wait_for_function(f"document.querySelector('{VIDEO}').currentTime >= "
                           f"{question.reveal_s}", timeout=20_000)
    page.wait_for_function(f"document.querySelector('#{LESSON} .predict-status').textContent"
                           ".startsWith('Your prediction')")
    assert status.inner_text() == (
        f"Your prediction was not right: you chose To the right. {question.answer_text}")
    assert problems == []


def test_without_javascript_the_video_is_there_and_nothing_is_hidden(
        course: tuple[Any, list[str]], rendered_fixture: Path) -> None:
    page, _ = course
    context = page.context.browser.new_context(java_script_enabled=False)
    try:
        plain = context.new_page()
        plain.goto(page.url)
        assert plain.locator(VIDEO).is_visible()
        assert plain.locator(".predict").count() == 0
        assert plain.locator("[hidden]").count() == 0
    finally:
        context.close()
