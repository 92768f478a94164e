"""``media/manifest.json``: every rendered lesson and quality, and atomic JSON writes.

Shape::

    {
      "schema": 1,
      "generator": "collision-lessons",
      "lessons": {
        "<lesson>": {
          "<quality>": {
            "lesson", "scene", "title", "description", "parameters",
            "quality", "width", "height", "fps", "duration", "frames",
            "files": {"video": "lessons/<lesson>/<quality>/<lesson>.mp4", "srt", "vtt", "poster"},
            "bytes": {kind: size}, "sha256": {"video": ...},
            "video": {"codec", "pix_fmt", "profile", "faststart", "audio"},
            "inputs": {...}   what the render depended on, hashed (see
            collision_lessons.pipeline.plan) "deps": {...}     the depfile: roots, modules imported,
            data and system files "manim_version", "rendered_at" (UTC, ISO 8601), "render_seconds"
          }
        }
      }
    }

Writes go to a temporary file in the same folder, are flushed to disk, then renamed over the old
file: a reader (or a crash) sees the old manifest or the new one, never half of one.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

__all__ = [
    "SCHEMA",
    "empty_manifest",
    "entry",
    "read_manifest",
    "write_json_atomic",
    "write_text_atomic",
]

SCHEMA = 1
#: Mode of the files written here (those a web server or a course's storage will read).
FILE_MODE = 0o644


def empty_manifest() -> dict[str, Any]:
    return {"schema": SCHEMA, "generator": "collision-lessons", "lessons": {}}


def read_manifest(path: Path) -> tuple[dict[str, Any], str | None]:
    """The manifest at ``path`` (empty if there is none) and a warning if it had to be ignored."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return empty_manifest(), None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as error:
        return empty_manifest(), f"{path} is not valid JSON ({error}); every lesson will render"
    if not isinstance(data, dict) or data.get("schema") != SCHEMA:
        return empty_manifest(), (f"{path} has another schema than {SCHEMA}; every lesson will "
                                  "render")
    if not isinstance(data.get("lessons"), dict):
        data["lessons"] = {}
    return data, None


def entry(manifest: dict[str, Any], lesson: str, quality: str) -> dict[str, Any] | None:
    found = manifest["lessons"].get(lesson, {}).get(quality)
    return found if isinstance(found, dict) else None


def write_json_atomic(path: Path, data: Any) -> None:
    """Write ``data`` as JSON to ``path`` so that ``path`` is always either old or new, whole."""
    write_text_atomic(path, json.dumps(data, indent=2, ensure_ascii=False) + "\n")


def write_text_atomic(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a flushed temporary file and a rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, FILE_MODE)  # mkstemp makes it private; the page must stay readable
        with os.fdopen(fd, "w", encoding="utf-8") as stream:
            stream.write(text)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    _fsync_dir(path.parent)


def _fsync_dir(folder: Path) -> None:
    fd = os.open(folder, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)
