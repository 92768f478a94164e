"""The page: every rendered lesson with its video, poster and captions; texts escaped; links
relative (so media/ can be copied anywhere)."""

from __future__ import annotations

import json
import re
from html.parser import HTMLParser
from typing import Any

from collision_lessons.pipeline.manifest import empty_manifest
from collision_lessons.pipeline.page import lesson_page_html, page_html, player_script
from collision_lessons.pipeline.project import RawLesson
from collision_lessons.question import question_from

EVIL = '<script>alert("x")</script> & "quotes"'


def lesson(name: str, title: str = "Title", description: str = "Description") -> RawLesson:
    return RawLesson(name, "DotA", title, description, {}, {})


def rendered(name: str, *qualities: str) -> dict[str, Any]:
    files = {f"{name}.mp4": 1, f"{name}.png": 1, f"{name}.vtt": 1, f"{name}.srt": 1}
    return {q: {"width": 854, "height": 480, "duration": 61.2, "bytes": files} for q in qualities}


class Elements(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.found: list[tuple[str, dict[str, str | None]]] = []
        self.text: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.found.append((tag, dict(attrs)))

    def handle_data(self, data: str) -> None:
        self.text.append(data)


def parse(html: str) -> Elements:
    elements = Elements()
    elements.feed(html)
    return elements


def test_every_rendered_lesson_has_a_video_with_poster_and_default_english_captions() -> None:
    manifest = empty_manifest()
    manifest["lessons"] = {"a": rendered("a", "preview"), "b": rendered("b", "1080p", "preview")}
    page = parse(page_html({"a": lesson("a"), "b": lesson("b")}, manifest))
    videos = [attrs for tag, attrs in page.found if tag == "video"]
    tracks = [attrs for tag, attrs in page.found if tag == "track"]
    sources = [attrs["src"] for tag, attrs in page.found if tag == "source"]
    assert len(videos) == 2 and len(tracks) == 2
    assert all("controls" in v and v["preload"] == "metadata" for v in videos)
    assert [v["poster"] for v in videos] == ["lessons/a/preview/a.png", "lessons/b/1080p/b.png"]
    assert sources == ["lessons/a/preview/a.mp4", "lessons/b/1080p/b.mp4"]
    assert all(t["kind"] == "captions" and t["srclang"] == "en" and "default" in t
               for t in tracks)
    assert "1 min 01 s" in "".join(page.text)


def test_the_page_prefers_1080p_and_links_the_other_qualities() -> None:
    manifest = empty_manifest()
    manifest["lessons"] = {"b": rendered("b", "preview", "1080p")}
    html = page_html({"b": lesson("b")}, manifest)
    assert 'src="lessons/b/1080p/b.mp4"' in html
    assert '<a href="lessons/b/preview/b.mp4">preview</a>' in html


def test_texts_from_the_lessons_file_are_escaped() -> None:
    manifest = empty_manifest()
    manifest["lessons"] = {"a": rendered("a", "preview")}
    html = page_html({"a": lesson("a", title=EVIL, description=EVIL)}, manifest)
    assert '<script>alert' not in html  # the page's own <script> runs the player
    assert html.count("&lt;script&gt;alert(&quot;x&quot;)&lt;/script&gt; &amp; &quot;quotes"
                      "&quot;") == 2


def test_every_link_is_relative() -> None:
    manifest = empty_manifest()
    manifest["lessons"] = {"a": rendered("a", "preview", "720p")}
    html = page_html({"a": lesson("a")}, manifest)
    links = re.findall(r'(?:src|href|poster)="([^"]*)"', html)
    assert links and all(not re.match(r"^(/|[a-z]+:)", link) or link == "data:,"
                         for link in links)


def test_a_lesson_not_rendered_yet_is_named_without_a_video() -> None:
    manifest = empty_manifest()
    html = page_html({"a": lesson("a", title="Lesson <A>")}, manifest)
    assert "<video" not in html
    assert "Not rendered yet: Lesson &lt;A&gt;." in html


def test_the_page_says_which_videos_have_sound_and_links_their_transcripts() -> None:
    manifest = empty_manifest()
    narrated = rendered("a", "preview")
    narrated["preview"]["audio"] = {"codec": "aac", "loudness_lufs": -16.2}
    narrated["preview"]["bytes"]["a.transcript.txt"] = 1
    manifest["lessons"] = {"a": narrated, "b": rendered("b", "preview")}
    html = page_html({"a": lesson("a"), "b": lesson("b")}, manifest)
    a, b = (html.split(f'<article id="{n}">')[1].split("</article>")[0] for n in "ab")
    assert "narrated, with sound" in a and 'href="lessons/a/preview/a.transcript.txt"' in a
    assert "no sound" in b and "transcript" not in b


ASKED = {"prompt": 'Which way? </script><b>"&"</b>',
         "choices": [{"key": "left", "text": "Left <"}, {"key": "right", "text": "Right"}],
         "answer": "left", "ask_s": 1.0, "reveal_s": 2.0, "answer_text": "Left, </script>."}


def lesson_data(html: str) -> list[dict[str, Any]]:
    found = re.findall(r'<script type="application/json" class="lesson-data">(.*?)</script>',
                       html, re.S)
    return [json.loads(text) for text in found]


def test_a_question_is_data_beside_its_video_that_cannot_end_its_script() -> None:
    manifest = empty_manifest()
    manifest["lessons"] = {"a": rendered("a", "preview"), "b": rendered("b", "preview")}
    question = question_from(ASKED, 61.2)
    html = page_html({"a": lesson("a"), "b": lesson("b")}, manifest, {"a": question})
    assert lesson_data(html) == [
        {"lesson": "a", "duration": 61.2, "question": ASKED},
        {"lesson": "b", "duration": 61.2, "question": None}]
    assert ASKED["prompt"] not in html and "Left, </script>" not in html
    assert player_script() in html  # the player, inline: the page works from file:// too


def test_without_javascript_nothing_is_hidden_and_the_video_plays_as_it_is() -> None:
    manifest = empty_manifest()
    manifest["lessons"] = {"a": rendered("a", "preview")}
    html = page_html({"a": lesson("a")}, manifest, {"a": question_from(ASKED, 61.2)})
    page = parse(html)
    assert not [tag for tag, attrs in page.found if "hidden" in attrs or "style" in attrs]
    assert [tag for tag, _ in page.found].count("video") == 1
    assert ASKED["choices"][0]["text"] not in "".join(page.text).replace(player_script(), "")


def test_a_lesson_page_of_a_package_links_its_files_beside_it_and_turns_scorm_on() -> None:
    item = rendered("a", "preview")["preview"]
    item["quality"] = "preview"
    html = lesson_page_html(lesson("a"), item, question_from(ASKED, 61.2),
                            script_href="../lesson-player.js")
    found = parse(html).found
    assert ("body", {"data-scorm": "1.2"}) in found
    assert [a["src"] for t, a in found if t in ("source", "track")] == ["a.mp4", "a.vtt"]
    assert ("script", {"src": "../lesson-player.js"}) in found
    assert lesson_data(html)[0]["question"] == ASKED


def test_the_notes_for_teachers_are_under_their_lesson_on_the_course_page_not_in_a_package(
        ) -> None:
    noted = RawLesson("a", "DotA", "Title", "Description", {}, {},
                      notes=("The module misprints a step.", EVIL))
    manifest = empty_manifest()
    manifest["lessons"] = {"a": rendered("a", "1080p"), "b": rendered("b", "1080p")}
    html = page_html({"a": noted, "b": lesson("b")}, manifest)
    article_a = html[html.index('<article id="a">'):html.index('<article id="b">')]
    assert "<summary>Notes for teachers</summary>" in article_a
    assert "<li>The module misprints a step.</li>" in article_a
    assert EVIL not in html and "&lt;script&gt;" in article_a  # escaped like every text
    assert "Notes for teachers" not in html[html.index('<article id="b">'):]
    item = rendered("a", "preview")["preview"]
    item["quality"] = "preview"
    package_page = lesson_page_html(noted, item, None, script_href="lesson-player.js")
    assert "Notes for teachers" not in package_page and "misprints" not in package_page
