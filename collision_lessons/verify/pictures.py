"""Same pictures: two encodings of one render compared at every frame instant.

The variable-frame-rate video (each still encoded once) must show, at every timestamp of the
constant-rate one, the picture the constant-rate one shows there: identical where the encoder
allows it, else different by codec noise only. Two figures say how far apart they are:

* the PSNR of each frame pair over all pixels and channels, ``10 log10(255^2 / MSE)``
  (infinite for identical frames): the smallest over the video must reach
  :data:`MIN_PSNR_DB`;
* the largest mean absolute difference over one 8x8 block of pixels (:data:`BLOCK` px, the
  three channels averaged), on the 0-255 scale: it must stay within :data:`MAX_BLOCK_DIFF`.

A frame's PSNR hides a small local change (a ball a few pixels off moves 0.1 % of a 1080p
frame), the block figure does not: a ball displaced by a quarter of its radius or a missing
line of caption text changes whole blocks by far more than the encoders' disagreement
(both measured in ``tests/verify/test_pictures.py`` and docs/BENCHMARKS.md).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from collision_lessons.verify.detect import iter_frames

__all__ = ["BLOCK", "MAX_BLOCK_DIFF", "MIN_PSNR_DB", "PictureComparison", "compare_pictures",
           "frame_difference"]

#: Side of the square blocks the local difference is averaged over (pixels): H.264's own
#: transform block, the scale codec noise lives at.
BLOCK = 8
#: Smallest acceptable PSNR of a frame pair (dB): x264 at crf 23 against its source is about
#: 40 dB; two encodings of the same pictures differ by less than either from its source.
MIN_PSNR_DB = 35.0
#: Largest acceptable mean absolute difference of one block (0-255): above the encoders'
#: disagreement (up to 20 measured, on the edge of a moving ball at 1080p), below a ball a
#: quarter of its radius off or a missing line of text (70 and more, tests/verify).
MAX_BLOCK_DIFF = 32.0


@dataclass(frozen=True)
class PictureComparison:
    """How far two videos' pictures are apart over their common frame instants."""

    frames: int
    """Frame instants compared (the reference's frames)."""
    identical: int
    """Frame instants where both decode to the same pixels."""
    min_psnr_db: float
    worst_psnr_frame: int
    max_block_diff: float
    worst_block_frame: int
    worst_block_xy: tuple[int, int]
    """Top-left pixel of the worst block (x, y)."""
    missing: int
    """Frame instants of the reference the other video does not show (it ends early)."""
    min_psnr_limit: float = MIN_PSNR_DB
    max_block_limit: float = MAX_BLOCK_DIFF

    @property
    def ok(self) -> bool:
        return (self.missing == 0 and self.frames > 0 and self.min_psnr_db >= self.min_psnr_limit
                and self.max_block_diff <= self.max_block_limit)

    def describe(self) -> str:
        psnr = "inf" if math.isinf(self.min_psnr_db) else f"{self.min_psnr_db:.1f}"
        text = (f"{self.frames} frame instants, {self.identical} identical; min PSNR {psnr} dB "
                f"(frame {self.worst_psnr_frame}) [bound >= {self.min_psnr_limit:g}]; largest "
                f"{BLOCK}x{BLOCK} block difference {self.max_block_diff:.1f} (frame "
                f"{self.worst_block_frame} at x={self.worst_block_xy[0]}, "
                f"y={self.worst_block_xy[1]}) [bound <= {self.max_block_limit:g}]")
        if self.missing:
            text += f"; {self.missing} frame(s) missing"
        return text

    def to_dict(self) -> dict[str, Any]:
        out = asdict(self)
        out["ok"] = self.ok
        return out


def frame_difference(a: np.ndarray, b: np.ndarray) -> tuple[float, float, tuple[int, int]]:
    """PSNR (dB) and the largest 8x8-block mean absolute difference of two RGB frames, with
    that block's top-left corner ``(x, y)``.

    Frames whose sides are not multiples of :data:`BLOCK` have their last partial row and
    column of blocks averaged over the pixels they hold.
    """
    if a.shape != b.shape or a.ndim != 3:
        raise ValueError(f"frames must be two H x W x C arrays of one shape, got {a.shape} "
                         f"and {b.shape}")
    # |a - b| in uint8 without a wider copy (max - min cannot wrap): this runs on every frame
    # of two 1080p videos, and the wide version is 8x slower.
    diff = np.maximum(a, b)
    diff -= np.minimum(a, b)
    flat = diff.reshape(-1).astype(np.float32)
    mse = float(np.dot(flat, flat)) / flat.size
    if mse == 0:
        return math.inf, 0.0, (0, 0)
    psnr = 10 * math.log10(255.0**2 / mse)
    h, w, channels = diff.shape
    rows, cols = -(-h // BLOCK), -(-w // BLOCK)
    held = np.full((rows, cols), BLOCK * BLOCK * channels)
    if (rows * BLOCK, cols * BLOCK) != (h, w):  # partial blocks: averaged over what they hold
        padded = np.zeros((rows * BLOCK, cols * BLOCK, channels), dtype=np.uint8)
        padded[:h, :w] = diff
        diff = padded
        tall = np.full(rows, BLOCK)
        tall[-1] = h - (rows - 1) * BLOCK
        wide = np.full(cols, BLOCK)
        wide[-1] = w - (cols - 1) * BLOCK
        held = np.outer(tall, wide) * channels
    # Rows of a block first (8 values of at most 255 fit uint16), then its 8 pixels x channels.
    sums = (diff.reshape(rows, BLOCK, cols * BLOCK * channels).sum(axis=1, dtype=np.uint16)
            .reshape(rows, cols, BLOCK * channels).sum(axis=2, dtype=np.int32))
    means = sums / held
    r, c = np.unravel_index(int(np.argmax(means)), means.shape)
    return psnr, float(means[r, c]), (int(c) * BLOCK, int(r) * BLOCK)


def compare_pictures(reference: Path, other: Path, fps: float, *,
                     min_psnr_db: float = MIN_PSNR_DB, max_block_diff: float = MAX_BLOCK_DIFF
                     ) -> PictureComparison:
    """Compare what a player shows of ``other`` at every frame instant ``k / fps`` of
    ``reference`` (module docstring). Both are decoded once, side by side."""
    if not fps > 0:
        raise ValueError(f"fps must be > 0, got {fps}")
    theirs = iter_frames(other, fps=fps)
    frames = identical = missing = 0
    worst_psnr, worst_psnr_frame = math.inf, 0
    worst_block, worst_block_frame, worst_xy = 0.0, 0, (0, 0)
    last: tuple[np.ndarray, np.ndarray, tuple[float, float, tuple[int, int]]] | None = None
    pending: tuple[int, float, np.ndarray] | None = None
    for k, _, mine in iter_frames(reference, fps=fps):
        frames += 1
        while pending is None or pending[0] < k:
            pending = next(theirs, None)
            if pending is None:
                break
        if pending is None or pending[0] != k:
            missing += 1
            continue
        image = pending[2]
        # A still yields one array for all its frames: the pair repeats, so does its figure.
        if last is not None and last[0] is mine and last[1] is image:
            psnr, block, xy = last[2]
        else:
            psnr, block, xy = frame_difference(mine, image)
            last = (mine, image, (psnr, block, xy))
        if math.isinf(psnr):
            identical += 1
        if psnr < worst_psnr:
            worst_psnr, worst_psnr_frame = psnr, k
        if block > worst_block:
            worst_block, worst_block_frame, worst_xy = block, k, xy
    return PictureComparison(frames, identical, worst_psnr, worst_psnr_frame, worst_block,
                             worst_block_frame, worst_xy, missing, min_psnr_db, max_block_diff)
