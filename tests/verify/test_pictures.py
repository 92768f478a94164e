"""Same pictures: the comparison passes two encodings of the same frames and fails a video whose
ball is a quarter of its radius off, or whose caption lost a line, even for a few frames.

The frames are a lesson in miniature at half of 1080p (960x540: not a whole number of 8x8
blocks high, so partial blocks are exercised): a ball moving, then resting under a two-line
caption, then a hold with a new caption, written as Manim's file writer hands them over.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from manim.scene.video_segment_encoder import VideoSegmentEncoder
from PIL import Image, ImageDraw, ImageFont
from video_helpers import Script, encode, spec

from collision_lessons.pipeline.encoder import HoldingSegmentEncoder
from collision_lessons.verify.pictures import (
    MAX_BLOCK_DIFF,
    MIN_PSNR_DB,
    compare_pictures,
    frame_difference,
)

W, H, FPS = 960, 540, 30
RADIUS = 20  # px: the lessons' balls at this size
FLOOR, REST_X, TEXT_Y, LINE = 300, 600, 380, 48  # px
BACKGROUND, BALL, INK = (34, 40, 49), (88, 196, 221), (236, 236, 236)
FIRST = ("Equal masses, elastic collision:", "the velocities are exchanged.")
SECOND = ("Momentum before = momentum after", "m u1 + m u2 = m v1 + m v2")


def frame(x: float, lines: tuple[str, ...]) -> np.ndarray:
    image = Image.new("RGBA", (W, H), (*BACKGROUND, 255))
    draw = ImageDraw.Draw(image)
    draw.line([(40, FLOOR), (W - 40, FLOOR)], fill=INK, width=4)
    draw.ellipse([x - RADIUS, FLOOR - 2 * RADIUS, x + RADIUS, FLOOR], fill=(*BALL, 255))
    font = ImageFont.load_default(size=32)
    for row, text in enumerate(lines):
        draw.text((80, TEXT_Y + LINE * row), text, fill=(*INK, 255), font=font)
    return np.asarray(image).copy()


def script(x_rest: float = REST_X, lines_rest: tuple[str, ...] = FIRST) -> Script:
    """Motion (the ball from x = 120 to 580 in 24 frames), a 45-frame rest with ``lines_rest``
    under the ball resting at ``x_rest``, then a 60-frame hold with the second caption."""
    moving = [(frame(120 + 20 * k, FIRST), 1) for k in range(24)]
    return [*moving, (frame(x_rest, lines_rest), 45), (frame(REST_X, SECOND), 60)]


FRAMES = 24 + 45 + 60


@pytest.fixture(scope="module")
def videos(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Path]:
    settings = spec(W, H, FPS)
    folder = tmp_path_factory.mktemp("pictures")
    return {
        "constant": encode(script(), VideoSegmentEncoder, folder / "constant", settings),
        "variable": encode(script(), HoldingSegmentEncoder, folder / "variable", settings),
        "ball off": encode(script(x_rest=REST_X + RADIUS / 4), HoldingSegmentEncoder,
                           folder / "ball", settings),
        "line lost": encode(script(lines_rest=FIRST[:1]), HoldingSegmentEncoder,
                            folder / "line", settings),
    }


def test_two_encodings_of_the_same_frames_pass(videos: dict[str, Path]) -> None:
    result = compare_pictures(videos["constant"], videos["variable"], FPS)
    assert result.ok, result.describe()
    assert result.frames == FRAMES and result.missing == 0
    assert MIN_PSNR_DB <= result.min_psnr_db < math.inf  # codec noise, not identical
    assert result.max_block_diff <= MAX_BLOCK_DIFF


def test_a_video_compared_with_itself_is_identical_everywhere(videos: dict[str, Path]) -> None:
    result = compare_pictures(videos["variable"], videos["variable"], FPS)
    assert result.ok and result.identical == FRAMES
    assert math.isinf(result.min_psnr_db) and result.max_block_diff == 0


@pytest.mark.parametrize("damaged", ["ball off", "line lost"])
def test_a_misplaced_ball_or_a_missing_line_fails(videos: dict[str, Path], damaged: str) -> None:
    result = compare_pictures(videos["constant"], videos[damaged], FPS)
    assert not result.ok
    # Found by the block figure, in the rest where the damage is; the frame's PSNR alone
    # does not see the ball (0.1 % of the frame changed).
    assert result.max_block_diff > MAX_BLOCK_DIFF
    if damaged == "ball off":
        assert result.min_psnr_db >= MIN_PSNR_DB
    assert 24 <= result.worst_block_frame < 24 + 45
    x, y = result.worst_block_xy
    if damaged == "ball off":
        assert abs(x - REST_X) <= 2 * RADIUS and FLOOR - 3 * RADIUS <= y <= FLOOR
    else:
        assert y >= TEXT_Y + LINE - 8


def test_a_video_that_ends_early_fails(videos: dict[str, Path], tmp_path: Path) -> None:
    short = encode(script()[:-1], HoldingSegmentEncoder, tmp_path, spec(W, H, FPS))
    result = compare_pictures(videos["constant"], short, FPS)
    assert not result.ok and result.missing == 60


def test_frame_difference_of_known_pixels() -> None:
    a = np.zeros((12, 10, 3), dtype=np.uint8)  # partial blocks both ways
    b = a.copy()
    b[10, 9] = 120  # one pixel of the last, 4 x 2 block
    psnr, block, xy = frame_difference(a, b)
    assert block == pytest.approx(120 / (4 * 2))  # its three channels over the block's own 8 px
    assert xy == (8, 8)
    assert psnr == pytest.approx(10 * math.log10(255**2 / (120**2 * 3 / a.size)))
    with pytest.raises(ValueError, match="one shape"):
        frame_difference(a, b[:8])
    with pytest.raises(ValueError, match="fps must be > 0"):
        compare_pictures(Path("a.mp4"), Path("b.mp4"), 0)
