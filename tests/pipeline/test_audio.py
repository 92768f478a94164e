"""The sound step (collision_lessons/pipeline/audio.py) on synthetic inputs: loudness and true
peak on target, and the video's packets copied untouched, whatever their timestamps (a
variable-frame-rate video keeps its own)."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import av
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from collision_lessons.pipeline.audio import (
    LOUDNESS_TOLERANCE_LU,
    MAX_TRUE_PEAK_DBTP,
    PEAK_CEILING_DBTP,
    SAMPLE_RATE,
    TARGET_LUFS,
    add_soundtrack,
    loudness_lufs,
    measure,
    normalise,
    true_peak_dbtp,
)
from scenes.speech.soundtrack import Click, NarratedLine, Soundtrack, SpokenCue

VOICE_RATE = 22_050


def speech_like(seconds: float, seed: int, rate: int = VOICE_RATE) -> np.ndarray:
    """Noise shaped into syllables (4 a second), with a few sharp peaks."""
    rng = np.random.default_rng(seed)
    t = np.arange(round(seconds * rate)) / rate
    envelope = np.clip(np.sin(2 * np.pi * 4 * t), 0, None) ** 2
    x = 0.2 * rng.standard_normal(len(t)) * envelope
    x[rng.integers(0, len(t), 5)] = 0.9
    return x.astype(np.float32)


@settings(max_examples=5, deadline=None)
@given(st.floats(min_value=-40.0, max_value=0.0), st.integers(0, 1000))
def test_any_level_of_speech_comes_out_at_the_target_with_its_peak_under_the_ceiling(
        level_db: float, seed: int) -> None:
    x = speech_like(1.5, seed, SAMPLE_RATE).astype(np.float64) * 10 ** (level_db / 20)
    y = normalise(x, SAMPLE_RATE)
    assert abs(loudness_lufs(y, SAMPLE_RATE) - TARGET_LUFS) <= LOUDNESS_TOLERANCE_LU
    assert true_peak_dbtp(y) <= PEAK_CEILING_DBTP + 1e-6


def test_a_silent_soundtrack_is_an_error_not_a_gain_to_infinity() -> None:
    with pytest.raises(ValueError, match="silent"):
        normalise(np.zeros(SAMPLE_RATE), SAMPLE_RATE)


def silent_vfr_video(path: Path, frames: int = 30) -> list[int]:
    """An H.264 MP4 whose frames last 1, 2 or 3 ticks of 1/15 s (variable frame rate); returns
    the presentation times written."""
    pts, times = 0, []
    with av.open(str(path), "w", format="mp4") as out:
        stream = out.add_stream("libx264", rate=15)
        stream.width, stream.height, stream.pix_fmt = 64, 48, "yuv420p"
        stream.codec_context.time_base = Fraction(1, 15)
        for k in range(frames):
            image = np.full((48, 64, 3), (k * 8) % 256, dtype=np.uint8)
            frame = av.VideoFrame.from_ndarray(image, format="rgb24")
            frame.pts, frame.time_base = pts, Fraction(1, 15)
            times.append(pts)
            pts += 1 + k % 3
            for packet in stream.encode(frame):
                out.mux(packet)
        for packet in stream.encode():
            out.mux(packet)
    return times


def packets(path: Path) -> list[tuple[float, bytes]]:
    with av.open(str(path)) as container:
        stream = container.streams.video[0]
        return [(float(p.pts * p.time_base), bytes(p)) for p in container.demux(stream)
                if p.dts is not None]


def test_the_soundtrack_is_muxed_beside_the_videos_own_packets_and_ends_with_it(
        tmp_path: Path) -> None:
    video = tmp_path / "lesson.mp4"
    silent_vfr_video(video)
    before = packets(video)
    cue = SpokenCue(0.5, 2.5, "Hello.", "Hello.")
    line = NarratedLine((cue,), (speech_like(2.0, 7),), VOICE_RATE)
    track = Soundtrack([line], [Click(3.0, 1.0, 1.0)])
    report = add_soundtrack(video, track)
    assert packets(video) == before  # not re-encoded, timestamps kept
    with av.open(str(video)) as container:
        (v,), (a,) = container.streams.video, container.streams.audio
        video_s = float(v.duration * v.time_base)
        assert a.codec_context.name == "aac" and a.codec_context.sample_rate == SAMPLE_RATE
    figures = measure(video)
    assert abs(figures["duration"] - video_s) <= 1 / 15
    assert report.duration == pytest.approx(figures["duration"], abs=1e-3)
    assert figures["true_peak_dbtp"] < MAX_TRUE_PEAK_DBTP
    assert abs(figures["loudness_lufs"] - TARGET_LUFS) <= LOUDNESS_TOLERANCE_LU, figures
    assert (report.lines, report.cues, report.clicks) == (1, 1, 1)
    assert [p.name for p in tmp_path.iterdir()] == ["lesson.mp4"]  # nothing left beside it


def test_a_sound_past_the_end_of_the_video_is_an_error_not_cut(tmp_path: Path) -> None:
    video = tmp_path / "lesson.mp4"
    silent_vfr_video(video, frames=6)
    cue = SpokenCue(0.2, 2.2, "Too long.", "Too long.")
    line = NarratedLine((cue,), (speech_like(2.0, 3),), VOICE_RATE)
    before = video.read_bytes()
    with pytest.raises(ValueError, match="outside the soundtrack"):
        add_soundtrack(video, Soundtrack([line]))
    assert video.read_bytes() == before
