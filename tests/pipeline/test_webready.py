"""The checks that make an MP4 web-ready catch what a browser would stumble on, and the remux
fixes the moov position without touching the pictures."""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import av
import numpy as np

from collision_lessons.pipeline.poster import frame_at, ink
from collision_lessons.pipeline.webready import faststart, probe, problems, top_level_boxes

W, H, FPS, N = 64, 48, 15, 12


def encode(path: Path, *, pix_fmt: str = "yuv420p", codec: str = "libx264") -> Path:
    """``N`` frames, frame k a bright square at column 4 k on black, muxed like Manim does."""
    with av.open(str(path), "w") as container:
        stream = container.add_stream(codec, rate=FPS)
        stream.width, stream.height, stream.pix_fmt = W, H, pix_fmt
        for k in range(N):
            image = np.zeros((H, W, 3), dtype=np.uint8)
            image[16:32, 4 * k:4 * k + 16] = 255
            frame = av.VideoFrame.from_ndarray(image, format="rgb24")
            frame.pts = k
            frame.time_base = Fraction(1, FPS)
            for packet in stream.encode(frame):
                container.mux(packet)
        for packet in stream.encode():
            container.mux(packet)
    return path


def test_a_plain_mp4_has_its_index_at_the_end_and_is_not_web_ready(tmp_path: Path) -> None:
    video = encode(tmp_path / "plain.mp4")
    assert top_level_boxes(video).index("moov") > top_level_boxes(video).index("mdat")
    assert problems(probe(video)) == ["the moov atom is not before mdat (not faststart)"]


def test_faststart_moves_the_index_first_and_keeps_every_frame(tmp_path: Path) -> None:
    plain = encode(tmp_path / "plain.mp4")
    fast = tmp_path / "fast.mp4"
    faststart(plain, fast)
    boxes = top_level_boxes(fast)
    assert boxes.index("moov") < boxes.index("mdat")
    info = probe(fast)
    assert problems(info) == []
    assert (info.width, info.height, info.fps, info.frames) == (W, H, FPS, N)
    assert info.codec == "h264" and info.pix_fmt == "yuv420p" and info.audio == ()
    assert abs(info.duration - N / FPS) < 1.5 / FPS
    with av.open(str(plain)) as a, av.open(str(fast)) as b:
        for fa, fb in zip(a.decode(video=0), b.decode(video=0), strict=True):
            assert np.array_equal(fa.to_ndarray(format="rgb24"), fb.to_ndarray(format="rgb24"))


def test_a_pixel_format_browsers_cannot_decode_is_named(tmp_path: Path) -> None:
    video = encode(tmp_path / "444.mp4", pix_fmt="yuv444p")
    fast = tmp_path / "fast.mp4"
    faststart(video, fast)
    assert problems(probe(fast)) == ["pixel format is yuv444p, browsers need yuv420p"]


def test_another_codec_is_named(tmp_path: Path) -> None:
    video = encode(tmp_path / "mpeg4.mp4", codec="mpeg4")
    fast = tmp_path / "fast.mp4"
    faststart(video, fast)
    assert problems(probe(fast)) == ["video codec is mpeg4, browsers need h264"]


def test_the_frame_at_a_time_is_the_one_shown_then(tmp_path: Path) -> None:
    fast = tmp_path / "fast.mp4"
    faststart(encode(tmp_path / "plain.mp4"), fast)
    for k in (0, 5, N - 1):
        image = frame_at(fast, k / FPS)
        columns = np.nonzero(image[24, :, 0] > 128)[0]
        assert abs(int(columns[0]) - 4 * k) <= 1, (k, columns[:3])


def test_ink_counts_what_is_drawn_on_the_background() -> None:
    frame = np.zeros((40, 40, 3), dtype=np.uint8)
    assert ink(frame) == 0.0
    frame[:20] = 200
    # The corners are half drawn here, so the background is given rather than guessed.
    assert ink(frame, background=np.zeros(3)) == 0.5
