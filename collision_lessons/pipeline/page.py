"""``media/index.html``: one static page with every lesson, to copy to a course's file storage.

Each rendered lesson gets its title, its description, a ``<video controls preload="metadata"
poster=...>`` with a ``<track kind="captions" srclang="en" default>``, its length, whether it
has sound ("narrated, with sound" and a link to its transcript, or "no sound"), and links to its
other qualities. The page shows the first quality of :data:`PAGE_QUALITIES` that was
rendered. Every link is relative to ``media/`` (so the folder works wherever it is copied) and
every text from the lessons file is HTML-escaped; names are also percent-encoded in URLs.

A lesson that asks a predict-then-watch question (``<lesson>.question.json``, read and checked
by :mod:`collision_lessons.question`) carries it in the page as JSON data beside its video; the
player script (``lesson-player.js``, inlined here; a file of its own in a SCORM package, whose
lesson page :func:`lesson_page_html` writes) pauses at the question and asks it. Without
JavaScript nothing is hidden and the video plays as it is (the video asks the question too).
"""

from __future__ import annotations

import html
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any
from urllib.parse import quote

from collision_lessons.pipeline.manifest import write_text_atomic
from collision_lessons.pipeline.project import QUALITIES, Project, RawLesson
from collision_lessons.question import QUESTION_SUFFIX, Question, read_question

__all__ = [
    "PAGE_INTRO",
    "PAGE_QUALITIES",
    "PAGE_TITLE",
    "PLAYER_SCRIPT",
    "lesson_page_html",
    "page_html",
    "page_quality",
    "page_questions",
    "player_script",
    "write_page",
]

PAGE_TITLE = "Collisions in one dimension"
PAGE_INTRO = ("Lesson videos for NCERT Class XI Physics, Unit 4: collisions in one dimension. "
              "Every video has English captions; a narrated video has sound (an English "
              "voice and a click at each collision) and a transcript of what the voice says.")
#: The quality the page shows, first available wins.
PAGE_QUALITIES = ("1080p", "1080p60", "720p", "4k", "preview")
_STYLE = """
body { font-family: "DejaVu Sans", Arial, sans-serif; margin: 0; background: #f6f7f8;
       color: #1b1f23; }
main { max-width: 60rem; margin: 0 auto; padding: 1rem 1.5rem 3rem; }
article { background: #fff; border-radius: 8px; padding: 1rem 1.25rem; margin: 1.5rem 0;
          box-shadow: 0 1px 3px rgba(0, 0, 0, .12); }
video { width: 100%; height: auto; background: #111418; border-radius: 4px; }
.meta { color: #57606a; font-size: .9rem; }
.teachers { margin-top: .75rem; border-top: 1px solid #d0d7de; padding-top: .5rem; }
.teachers summary { cursor: pointer; font-weight: bold; }
.teachers li { margin: .35rem 0; }
[hidden] { display: none !important; }
.predict { margin: .75rem 0 0; }
.predict-prompt { font-weight: bold; margin: .5rem 0; }
.predict-choices { display: flex; flex-wrap: wrap; gap: .5rem; }
.predict-choices button { font: inherit; padding: .45rem .9rem; border-radius: 6px;
                          border: 2px solid #1b1f23; background: #fff; color: #1b1f23;
                          cursor: pointer; }
.predict-choices button[aria-pressed="true"] { background: #1b1f23; color: #fff; }
.predict-choices button:disabled { cursor: default; }
.predict-choices button:focus-visible, video:focus-visible { outline: 3px solid #0b57d0;
                                                             outline-offset: 2px; }
.predict-status { min-height: 1.4em; margin: .5rem 0 0; }
.predict-right .predict-status { color: #116329; font-weight: bold; }
.predict-wrong .predict-status { color: #a40e26; font-weight: bold; }
""".strip()
#: The player script both pages run: the question, and SCORM 1.2 in a package.
PLAYER_SCRIPT = Path(__file__).with_name("lesson-player.js")


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _url(*parts: str) -> str:
    return "/".join(quote(part, safe="") for part in parts)


def _length(seconds: float) -> str:
    whole = round(seconds)
    return f"{whole // 60} min {whole % 60:02d} s" if whole >= 60 else f"{whole} s"


def player_script() -> str:
    """The player script (:data:`PLAYER_SCRIPT`), safe to inline in a ``<script>`` element."""
    text = PLAYER_SCRIPT.read_text(encoding="utf-8")
    if "</script" in text.lower() or "<!--" in text:
        raise ValueError(f"{PLAYER_SCRIPT} must not contain '</script' or '<!--' (it is inlined "
                         "in the course page)")
    return text


def _data(name: str, duration: float, question: Question | None) -> str:
    """The lesson's data for the player, as JSON that cannot end its ``<script>`` element."""
    text = json.dumps({"lesson": name, "duration": round(duration, 3),
                       "question": question.to_dict() if question else None},
                      ensure_ascii=False, sort_keys=True)
    return text.replace("&", "\\u0026").replace("<", "\\u003c").replace(">", "\\u003e")


def _meta(name: str, quality: str, item: dict[str, Any], src: Callable[[str], str],
          others: list[str]) -> str:
    q = QUALITIES[quality]
    files = set(item.get("bytes", {}))
    meta = [_length(float(item.get("duration", 0.0))), f"{quality} ({q.describe()})"]
    if item.get("audio"):
        meta.append("narrated, with sound" + (
            f' (<a href="{_e(src(".transcript.txt"))}">transcript</a>)'
            if f"{name}.transcript.txt" in files else ""))
    else:
        meta.append("no sound")
    if others:
        meta.append("also: " + ", ".join(others))
    return " · ".join(meta)


def _player(name: str, item: dict[str, Any], src: Callable[[str], str],
            question: Question | None) -> str:
    files = set(item.get("bytes", {}))
    width, height = item.get("width"), item.get("height")
    size = f' width="{int(width)}" height="{int(height)}"' if width and height else ""
    poster = f' poster="{_e(src(".png"))}"' if f"{name}.png" in files else ""
    track = (f'\n    <track kind="captions" srclang="en" label="English" src="{_e(src(".vtt"))}"'
             " default>" if f"{name}.vtt" in files else "")
    data = _data(name, float(item.get("duration", 0.0)), question)
    return f"""<div class="lesson-player">
  <video controls preload="metadata"{size}{poster}>
    <source src="{_e(src(".mp4"))}" type="video/mp4">{track}
    Your browser cannot play this video: <a href="{_e(src(".mp4"))}">download it</a>.
  </video>
  <script type="application/json" class="lesson-data">{data}</script>
  </div>"""


def page_quality(rendered: dict[str, Any]) -> str | None:
    """The quality the page shows among those ``rendered``: the first of
    :data:`PAGE_QUALITIES`."""
    return next((q for q in PAGE_QUALITIES if q in rendered), None)


def _article(lesson: RawLesson, rendered: dict[str, Any], question: Question | None) -> str:
    quality = page_quality(rendered)
    assert quality is not None
    item = rendered[quality]
    name = lesson.name

    def src(suffix: str, q: str = quality) -> str:
        return _url("lessons", name, q, f"{name}{suffix}")

    others = [f'<a href="{_e(src(".mp4", q))}">{_e(q)}</a>' for q in QUALITIES
              if q in rendered and q != quality]
    return f"""<article id="{_e(name)}">
  <h2>{_e(lesson.title)}</h2>
  <p>{_e(lesson.description)}</p>
  {_player(name, item, src, question)}
  <p class="meta">{_meta(name, quality, item, src, others)}</p>{_notes(lesson)}
</article>"""


def _notes(lesson: RawLesson) -> str:
    """The lesson's notes for the teaching team: on the course page, never in the video."""
    if not lesson.notes:
        return ""
    items = "\n".join(f"      <li>{_e(note)}</li>" for note in lesson.notes)
    return f"""
  <details class="teachers">
    <summary>Notes for teachers</summary>
    <ul>
{items}
    </ul>
  </details>"""


def _head(title: str) -> str:
    return f"""<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{_e(title)}</title>
<link rel="icon" href="data:,">
<style>
{_STYLE}
</style>
</head>"""


def page_html(lessons: dict[str, RawLesson], manifest: dict[str, Any],
              questions: dict[str, Question] | None = None) -> str:
    """The page for ``lessons`` (in file order) with the outputs ``manifest`` records and the
    ``questions`` of the lessons that ask one (by lesson name)."""
    articles, missing = [], []
    for name, lesson in lessons.items():
        rendered = {q: item for q, item in manifest["lessons"].get(name, {}).items()
                    if q in PAGE_QUALITIES and isinstance(item, dict)}
        if rendered and lesson.error is None:
            articles.append(_article(lesson, rendered, (questions or {}).get(name)))
        else:
            missing.append(_e(lesson.title or name))
    body = "\n".join(articles)
    if missing:
        body += f'\n<p class="meta">Not rendered yet: {", ".join(missing)}.</p>'
    script = f"\n<script>\n{player_script()}</script>" if articles else ""
    return f"""{_head(PAGE_TITLE)}
<body>
<main>
<h1>{_e(PAGE_TITLE)}</h1>
<p>{_e(PAGE_INTRO)}</p>
{body}
</main>{script}
</body>
</html>
"""


def lesson_page_html(lesson: RawLesson, item: dict[str, Any], question: Question | None, *,
                     script_href: str) -> str:
    """The page of one lesson inside a SCORM package (its launch file): the lesson's files
    beside it, the player script at ``script_href``, SCORM 1.2 reporting on."""
    name = lesson.name

    def src(suffix: str) -> str:
        return quote(f"{name}{suffix}", safe="")

    quality = str(item.get("quality", ""))
    meta = _meta(name, quality, item, src, []) if quality in QUALITIES else ""
    return f"""{_head(lesson.title)}
<body data-scorm="1.2">
<main>
<h1>{_e(lesson.title)}</h1>
<p>{_e(lesson.description)}</p>
{_player(name, item, src, question)}
<p class="meta">{meta}</p>
</main>
<script src="{_e(script_href)}"></script>
</body>
</html>
"""


def page_questions(project: Project, lessons: dict[str, RawLesson], manifest: dict[str, Any]
                   ) -> dict[str, Question]:
    """The question of every lesson the page shows that asks one, read from the quality the
    page shows (checked: :class:`collision_lessons.question.QuestionError` if a file is bad)."""
    found = {}
    for name in lessons:
        rendered = {q: item for q, item in manifest["lessons"].get(name, {}).items()
                    if q in PAGE_QUALITIES and isinstance(item, dict)}
        quality = page_quality(rendered)
        if quality is None:
            continue
        item = rendered[quality]
        if f"{name}{QUESTION_SUFFIX}" in item.get("bytes", {}):
            path = project.lesson_dir(name, quality) / f"{name}{QUESTION_SUFFIX}"
            found[name] = read_question(path, float(item.get("duration", 0.0)) or None)
    return found


def write_page(project: Project, lessons: dict[str, RawLesson], manifest: dict[str, Any]
               ) -> bool:
    """Write ``media/index.html`` if its content changed; True if it was written."""
    text = page_html(lessons, manifest, page_questions(project, lessons, manifest))
    path = project.page_path
    try:
        if path.read_text(encoding="utf-8") == text:
            return False
    except OSError:
        pass
    write_text_atomic(path, text)
    return True
