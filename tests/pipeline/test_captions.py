"""The .srt Manim writes becomes a valid WebVTT file with the same cues."""

from __future__ import annotations

import datetime
import re

import pytest
import srt  # what Manim writes its subcaptions with
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples

from collision_lessons.pipeline.captions import (
    CaptionError,
    Cue,
    parse_srt,
    parse_vtt,
    srt_to_vtt,
    to_vtt,
)

MANIM_SRT = """1
00:00:00,000 --> 00:00:02,500
Two identical balls.

2
00:00:02,500 --> 00:01:05,042
They swap velocities: v1 = u2 & v2 = u1.
<b>Not</b> a tag --> an arrow.

"""

VTT_TIMING = re.compile(r"^\d{2,}:[0-5]\d:[0-5]\d\.\d{3} --> \d{2,}:[0-5]\d:[0-5]\d\.\d{3}$")


def test_a_manim_srt_becomes_webvtt_with_the_same_times_and_texts() -> None:
    vtt = srt_to_vtt(MANIM_SRT)
    assert vtt.startswith("WEBVTT\n\n")
    assert "00:00:02.500 --> 00:01:05.042" in vtt
    assert parse_vtt(vtt) == parse_srt(MANIM_SRT)
    assert [cue.start_ms for cue in parse_srt(MANIM_SRT)] == [0, 2500]


def test_markup_characters_are_escaped_so_a_browser_shows_them_as_text() -> None:
    vtt = srt_to_vtt(MANIM_SRT)
    assert "v1 = u2 &amp; v2 = u1." in vtt
    assert "&lt;b&gt;Not&lt;/b&gt; a tag --&gt; an arrow." in vtt
    assert "<b>" not in vtt


def test_every_timing_line_has_the_webvtt_form() -> None:
    lines = srt_to_vtt(MANIM_SRT).splitlines()
    timings = [line for line in lines if "-->" in line and not line.startswith("&")]
    assert len(timings) == 2
    assert all(VTT_TIMING.match(line) for line in timings)


def test_no_captions_give_a_valid_empty_webvtt_file() -> None:
    assert srt_to_vtt("") == "WEBVTT\n"
    assert parse_vtt(srt_to_vtt("")) == []


def test_a_broken_srt_names_its_line() -> None:
    with pytest.raises(CaptionError, match="SRT line 2"):
        parse_srt("1\n00:00:01 --> 00:00:02\nno milliseconds\n")


def test_a_webvtt_file_without_its_header_is_refused() -> None:
    with pytest.raises(CaptionError, match="starts with 'WEBVTT'"):
        parse_vtt("00:00.000 --> 00:01.000\nhi\n")


def test_a_cue_cannot_end_before_it_starts() -> None:
    with pytest.raises(CaptionError, match="start <= end"):
        Cue(2000, 1000, "backwards")


_text_line = st.text(
    alphabet=st.characters(blacklist_categories=("Cs", "Cc", "Zl", "Zp")), min_size=1,
    max_size=40,
).filter(lambda s: s.strip() != "")


@settings(max_examples=examples(60), deadline=None)
@given(st.lists(st.tuples(st.integers(0, 10_000_000), st.integers(0, 100_000),
                          st.lists(_text_line, min_size=1, max_size=3)),
                min_size=0, max_size=8))
@example([(0, 0, ["&amp; is already an entity"])])
@example([(3_599_999, 1, ["-->", "<i>x</i>"])])
def test_every_cue_of_an_srt_survives_the_conversion(
        cues: list[tuple[int, int, list[str]]]) -> None:
    subtitles = [
        srt.Subtitle(index=i + 1, start=datetime.timedelta(milliseconds=start),
                     end=datetime.timedelta(milliseconds=start + length),
                     content="\n".join(lines))
        for i, (start, length, lines) in enumerate(cues)
    ]
    text = srt.compose(subtitles, reindex=False)
    expected = [(s.start // datetime.timedelta(milliseconds=1),
                 s.end // datetime.timedelta(milliseconds=1),
                 "\n".join(line for line in s.content.split("\n") if line.strip()))
                for s in srt.parse(text)]
    got = [(c.start_ms, c.end_ms, c.text) for c in parse_vtt(srt_to_vtt(text))]
    assert got == expected


def test_identifiers_are_kept_as_cue_identifiers() -> None:
    vtt = to_vtt([Cue(0, 1000, "one", "7")])
    assert vtt == "WEBVTT\n\n7\n00:00:00.000 --> 00:00:01.000\none\n"
