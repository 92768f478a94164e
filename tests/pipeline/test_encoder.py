"""Still pictures encoded once: the variable-frame-rate encoder shows, at every frame instant,
the picture the constant-rate encoding shows, in a fraction of the encoded frames.

Each test writes the same frames through Manim's own segment encoder (one picture per frame)
and through HoldingSegmentEncoder (each still once), joins them as the pipeline does
(faststart onto the frame lattice) and compares what a player decodes at each frame instant.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from manim.scene.video_segment_encoder import VideoSegmentEncoder
from video_helpers import encode, spec

from collision_lessons.pipeline.encoder import KEYFRAME_INTERVAL_S, HoldingSegmentEncoder
from collision_lessons.pipeline.webready import probe, problems
from collision_lessons.verify.detect import iter_frames

W, H, FPS = 96, 64, 30


def picture(shade: int, x: int = 0) -> np.ndarray:
    image = np.zeros((H, W, 4), dtype=np.uint8)
    image[..., 3] = 255
    image[..., 2] = shade
    image[20:40, x:x + 16, :3] = 230  # a bright square
    return image


#: (picture, repeat) as Manim's file writer hands them over: a hold, motion, a hold with the same
#: picture handed over again (a caption hold after a wait), motion, short holds, a long still
#: (the picture decoded last is then not the one shown last: the video must still end on time).
SCRIPT = ([(picture(40), 45)] + [(picture(40, 4 * k), 1) for k in range(1, 12)]
          + [(picture(40, 44), 30), (picture(40, 44), 20)]
          + [(picture(40 + 3 * k, 44), 1) for k in range(10)]
          + [(picture(60, 8), 5), (picture(60, 16), 7), (picture(70, 0), 150)])
FRAMES = sum(repeat for _, repeat in SCRIPT)
#: The frame each distinct picture starts at (a picture equal to the one before extends it).
STARTS = [start for start, (image, _), before in zip(
    np.cumsum([0] + [repeat for _, repeat in SCRIPT])[:-1], SCRIPT, [None, *SCRIPT[:-1]],
    strict=True) if before is None or not np.array_equal(image, before[0])]


@pytest.fixture(scope="module")
def both(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    out = {}
    for name, cls in (("constant", VideoSegmentEncoder), ("variable", HoldingSegmentEncoder)):
        out[name] = encode(SCRIPT, cls, tmp_path_factory.mktemp(name), spec(W, H, FPS))
    return out


def test_each_still_is_encoded_once_and_the_video_lasts_as_long(both: dict[str, Path]) -> None:
    constant, variable = probe(both["constant"]), probe(both["variable"])
    assert constant.frames == FRAMES
    # The hold repeats the last picture of the motion, and so does the first of the next
    # motion: 24 pictures for 283 frames, and the last still once more on the last frame.
    assert len(STARTS) == 24 and variable.frames == len(STARTS) + 1
    assert variable.duration == pytest.approx(FRAMES / FPS, abs=1e-9)
    assert constant.duration == pytest.approx(FRAMES / FPS, abs=1e-9)
    assert variable.fps == FPS  # the nominal rate: the lattice the pictures start on
    assert problems(variable) == []


def test_at_every_frame_instant_the_player_shows_the_constant_rate_picture(
        both: dict[str, Path]) -> None:
    constant = {k: image for k, _, image in iter_frames(both["constant"], fps=FPS)}
    variable = {k: image for k, _, image in iter_frames(both["variable"], fps=FPS)}
    assert sorted(constant) == sorted(variable) == list(range(FRAMES))
    expected = [image for image, repeat in SCRIPT for _ in range(repeat)]
    for k in range(FRAMES):
        for got in (constant[k], variable[k]):
            # The codec's noise only: the bright square is where the script put it.
            diff = np.abs(got.astype(int) - expected[k][..., :3].astype(int))
            assert diff.mean() < 3 and np.percentile(diff, 99.5) < 40, k


def test_a_keyframe_comes_at_least_every_interval_for_seeking(both: dict[str, Path]) -> None:
    import av

    with av.open(str(both["variable"])) as container:
        stream = container.streams.video[0]
        keys = sorted(float(p.pts * stream.time_base) for p in container.demux(stream)
                      if p.is_keyframe and p.pts is not None)
    assert keys[0] == 0.0
    # Between two keyframes there is at most one picture started after the interval passed
    # (a still can last longer than the interval: nothing new to seek to inside it).
    starts = [k / FPS for k in STARTS]
    for a, b in zip(keys, [*keys[1:], FRAMES / FPS], strict=True):
        inside = [s for s in starts if a + KEYFRAME_INTERVAL_S <= s < b]
        assert len(inside) <= 1, (a, b, inside)


def test_the_last_still_is_shown_again_on_the_last_frame(both: dict[str, Path]) -> None:
    import av

    # A player seeking into a last frame that lasts long may jump to the end (Chromium does):
    # the last frame period has a picture of its own.
    with av.open(str(both["variable"])) as container:
        stream = container.streams.video[0]
        starts = sorted(round(p.pts * stream.time_base * FPS) for p in container.demux(stream)
                        if p.pts is not None)
    assert starts == [*STARTS, FRAMES - 1]


def test_decode_order_is_presentation_order_so_stored_durations_are_shown_durations(
        both: dict[str, Path]) -> None:
    import av

    with av.open(str(both["variable"])) as container:
        packets = [p for p in container.demux(container.streams.video[0]) if p.dts is not None]
    assert [p.pts for p in packets] == sorted(p.pts for p in packets)
    assert all(p.dts == p.pts for p in packets)


def test_variable_rate_options_keep_what_was_given() -> None:
    from collision_lessons.pipeline.encoder import variable_rate_options

    got = dict(variable_rate_options((("crf", "23"), ("bf", "3"), ("x264-params", "ref=2"))))
    assert got == {"crf": "23", "bf": "0", "x264-params": "ref=2:force-cfr=1"}
    assert dict(variable_rate_options(())) == {"bf": "0", "x264-params": "force-cfr=1"}
