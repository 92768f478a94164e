"""Captions: parse the ``.srt`` Manim writes and convert it to WebVTT, the browsers' format.

SRT (what ``add_subcaption`` produces)::

    1
    00:00:01,000 --> 00:00:03,500
    Two identical balls.

WebVTT (W3C, https://www.w3.org/TR/webvtt1/) differs in what matters here: the file starts with
``WEBVTT``, the decimal separator of a timestamp is ``.``, and cue text is markup, so ``&``, ``<``
and ``>`` are written ``&amp;``, ``&lt;`` and ``&gt;`` (which also keeps a literal ``-->`` out of
a cue). A cue ends at a blank line, so blank lines inside a cue's text are dropped. The SRT index
becomes the cue's identifier. Times are kept in whole milliseconds, exactly.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

__all__ = ["CaptionError", "Cue", "parse_srt", "parse_vtt", "srt_to_vtt", "to_vtt"]

_SRT_TIME = r"(\d{1,}):([0-5]\d):([0-5]\d)[,.](\d{3})"
_SRT_TIMING = re.compile(rf"^\s*{_SRT_TIME}\s*-->\s*{_SRT_TIME}\s*$")
_VTT_TIME = r"(?:(\d{2,}):)?([0-5]\d):([0-5]\d)\.(\d{3})"
_VTT_TIMING = re.compile(rf"^{_VTT_TIME}[ \t]+-->[ \t]+{_VTT_TIME}(?:[ \t].*)?$")
_ESCAPES = {"&": "&amp;", "<": "&lt;", ">": "&gt;"}
_UNESCAPES = {"amp": "&", "lt": "<", "gt": ">", "nbsp": "\u00a0", "lrm": "\u200e", "rlm": "\u200f"}
_ENTITY = re.compile(r"&(amp|lt|gt|nbsp|lrm|rlm);")


class CaptionError(ValueError):
    """A caption file that cannot be read; the message gives the line."""


@dataclass(frozen=True)
class Cue:
    """One caption: shown from ``start_ms`` to ``end_ms`` (milliseconds into the video)."""

    start_ms: int
    end_ms: int
    text: str
    identifier: str = ""

    def __post_init__(self) -> None:
        if not 0 <= self.start_ms <= self.end_ms:
            raise CaptionError(
                f"a cue must satisfy 0 <= start <= end, got {self.start_ms} ms -> {self.end_ms} ms"
            )


def _ms(hours: str | None, minutes: str, seconds: str, millis: str) -> int:
    return ((int(hours or 0) * 60 + int(minutes)) * 60 + int(seconds)) * 1000 + int(millis)


def _blocks(text: str) -> list[list[tuple[int, str]]]:
    """Numbered lines grouped into blocks separated by blank lines."""
    blocks: list[list[tuple[int, str]]] = [[]]
    lines = text.lstrip("\ufeff").replace("\r\n", "\n").replace("\r", "\n").split("\n")
    for number, line in enumerate(lines, start=1):
        if line.strip():
            blocks[-1].append((number, line))
        elif blocks[-1]:
            blocks.append([])
    return [block for block in blocks if block]


def parse_srt(text: str) -> list[Cue]:
    """Every cue of an SRT file, in file order."""
    cues = []
    for block in _blocks(text):
        lines = list(block)
        identifier = ""
        if not _SRT_TIMING.match(lines[0][1]):
            identifier = lines.pop(0)[1].strip()
        if not lines or not (timing := _SRT_TIMING.match(lines[0][1])):
            number = lines[0][0] if lines else block[0][0]
            raise CaptionError(f"SRT line {number}: expected 'HH:MM:SS,mmm --> HH:MM:SS,mmm'")
        g = timing.groups()
        cues.append(Cue(_ms(*g[:4]), _ms(*g[4:]), "\n".join(line for _, line in lines[1:]),
                        identifier))
    return cues


def _timestamp(ms: int) -> str:
    hours, rest = divmod(ms, 3_600_000)
    minutes, rest = divmod(rest, 60_000)
    seconds, millis = divmod(rest, 1000)
    return f"{hours:02d}:{minutes:02d}:{seconds:02d}.{millis:03d}"


def _escape(line: str) -> str:
    return "".join(_ESCAPES.get(ch, ch) for ch in line)


def to_vtt(cues: list[Cue]) -> str:
    """A WebVTT file with ``cues`` (their text escaped, identifiers kept)."""
    parts = ["WEBVTT", ""]
    for cue in cues:
        if cue.identifier and "-->" not in cue.identifier:
            parts.append(cue.identifier)
        parts.append(f"{_timestamp(cue.start_ms)} --> {_timestamp(cue.end_ms)}")
        parts.extend(_escape(line) for line in cue.text.split("\n") if line.strip())
        parts.append("")
    return "\n".join(parts)


def srt_to_vtt(text: str) -> str:
    """Convert an SRT file's text to WebVTT (same cues, same times)."""
    return to_vtt(parse_srt(text))


def parse_vtt(text: str) -> list[Cue]:
    """Every cue of a WebVTT file (cue text unescaped): the reader the tests check against."""
    blocks = _blocks(text)
    if not blocks or not re.match(r"^WEBVTT([ \t].*)?$", blocks[0][0][1].lstrip("\ufeff")):
        raise CaptionError("WebVTT line 1: a WebVTT file starts with 'WEBVTT'")
    cues = []
    for block in blocks[1:]:
        lines = list(block)
        if lines[0][1].startswith(("NOTE", "STYLE", "REGION")):
            continue
        identifier = ""
        if not _VTT_TIMING.match(lines[0][1]):
            identifier = lines.pop(0)[1]
        if not lines or not (timing := _VTT_TIMING.match(lines[0][1])):
            number = lines[0][0] if lines else block[0][0]
            raise CaptionError(f"WebVTT line {number}: expected 'HH:MM:SS.mmm --> HH:MM:SS.mmm'")
        g = timing.groups()
        body = "\n".join(line for _, line in lines[1:])
        body = _ENTITY.sub(lambda m: _UNESCAPES[m.group(1)], body)
        cues.append(Cue(_ms(*g[:4]), _ms(*g[4:]), body, identifier))
    return cues
