"""``<lesson>.transcript.txt``: what the voice says, in order, beside the captions.

A text alternative of the narration (WCAG 1.2): the lesson's title, then every spoken line as
its own paragraph, in the words the voice says them (``scenes.speech.spoken``: "v one equals minus
0.980 u one"), UTF-8, one blank line between paragraphs. The captions (``.srt``, ``.vtt``) keep
the text as it is shown.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

__all__ = ["TRANSCRIPT_SUFFIX", "read_transcript", "transcript_text", "write_transcript"]

TRANSCRIPT_SUFFIX = ".transcript.txt"


def transcript_text(title: str, lines: Sequence[str]) -> str:
    """The transcript of a lesson titled ``title`` whose voice says ``lines``."""
    for line in lines:
        if not line.strip() or "\n" in line:
            raise ValueError(f"a spoken line must be one non-empty line, got {line!r}")
    return "\n\n".join([f"Transcript: {title}", *lines]) + "\n"


def write_transcript(path: Path, title: str, lines: Sequence[str]) -> None:
    path.write_text(transcript_text(title, lines), encoding="utf-8")


def read_transcript(path: Path) -> tuple[str, list[str]]:
    """The title and spoken lines of a transcript written by :func:`write_transcript`."""
    head, *lines = path.read_text(encoding="utf-8").strip().split("\n\n")
    return head.removeprefix("Transcript: "), lines
