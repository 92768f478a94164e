"""``media/index.html``: one static page with every lesson, to copy to a course's file storage.

Each rendered lesson gets its title, its description, a ``<video controls preload="metadata"
poster=...>`` with a ``<track kind="captions" srclang="en" default>``, its length, whether it
has sound ("narrated, with sound" and a link to its transcript, or "no sound"), and links to its
other qualities. The page shows the first quality of :data:`PAGE_QUALITIES` that was
rendered. Every link is relative to ``media/`` (so the folder works wherever it is copied) and
every text from the lessons file is HTML-escaped; names are also percent-encoded in URLs.
"""

from __future__ import annotations

import html
from typing import Any
from urllib.parse import quote

from collision_lessons.pipeline.manifest import write_text_atomic
from collision_lessons.pipeline.project import QUALITIES, Project, RawLesson

__all__ = ["PAGE_QUALITIES", "PAGE_TITLE", "page_html", "write_page"]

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
""".strip()


def _e(text: object) -> str:
    return html.escape(str(text), quote=True)


def _url(*parts: str) -> str:
    return "/".join(quote(part, safe="") for part in parts)


def _length(seconds: float) -> str:
    whole = round(seconds)
    return f"{whole // 60} min {whole % 60:02d} s" if whole >= 60 else f"{whole} s"


def _article(lesson: RawLesson, rendered: dict[str, Any]) -> str:
    quality = next(q for q in PAGE_QUALITIES if q in rendered)
    item = rendered[quality]
    name = lesson.name
    files = set(item.get("bytes", {}))

    def src(suffix: str, q: str = quality) -> str:
        return _url("lessons", name, q, f"{name}{suffix}")

    width, height = item.get("width"), item.get("height")
    size = f' width="{int(width)}" height="{int(height)}"' if width and height else ""
    poster = f' poster="{_e(src(".png"))}"' if f"{name}.png" in files else ""
    track = (f'\n    <track kind="captions" srclang="en" label="English" src="{_e(src(".vtt"))}"'
             " default>" if f"{name}.vtt" in files else "")
    others = [f'<a href="{_e(src(".mp4", q))}">{_e(q)}</a>' for q in QUALITIES
              if q in rendered and q != quality]
    q = QUALITIES[quality]
    meta = [_length(float(item.get("duration", 0.0))), f"{quality} ({q.describe()})"]
    if item.get("audio"):
        transcript = f"{name}.transcript.txt"
        meta.append("narrated, with sound" + (
            f' (<a href="{_e(src(".transcript.txt"))}">transcript</a>)'
            if transcript in files else ""))
    else:
        meta.append("no sound")
    if others:
        meta.append("also: " + ", ".join(others))
    return f"""<article id="{_e(name)}">
  <h2>{_e(lesson.title)}</h2>
  <p>{_e(lesson.description)}</p>
  <video controls preload="metadata"{size}{poster}>
    <source src="{_e(src(".mp4"))}" type="video/mp4">{track}
    Your browser cannot play this video: <a href="{_e(src(".mp4"))}">download it</a>.
  </video>
  <p class="meta">{" · ".join(meta)}</p>
</article>"""


def page_html(lessons: dict[str, RawLesson], manifest: dict[str, Any]) -> str:
    """The page for ``lessons`` (in file order) with the outputs ``manifest`` records."""
    articles, missing = [], []
    for name, lesson in lessons.items():
        rendered = {q: item for q, item in manifest["lessons"].get(name, {}).items()
                    if q in PAGE_QUALITIES and isinstance(item, dict)}
        if rendered and lesson.error is None:
            articles.append(_article(lesson, rendered))
        else:
            missing.append(_e(lesson.title or name))
    body = "\n".join(articles)
    if missing:
        body += f'\n<p class="meta">Not rendered yet: {", ".join(missing)}.</p>'
    return f"""<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{_e(PAGE_TITLE)}</title>
<link rel="icon" href="data:,">
<style>
{_STYLE}
</style>
</head>
<body>
<main>
<h1>{_e(PAGE_TITLE)}</h1>
<p>{_e(PAGE_INTRO)}</p>
{body}
</main>
</body>
</html>
"""


def write_page(project: Project, lessons: dict[str, RawLesson], manifest: dict[str, Any]
               ) -> bool:
    """Write ``media/index.html`` if its content changed; True if it was written."""
    text = page_html(lessons, manifest)
    path = project.page_path
    try:
        if path.read_text(encoding="utf-8") == text:
            return False
    except OSError:
        pass
    write_text_atomic(path, text)
    return True
