"""The poster: the still a player shows before the video starts.

A first frame is usually an empty background, so the poster is

1. the frame at ``scene.poster_time`` (seconds into the video) when the scene designates one
   (read from the finished MP4), else
2. among the frames the scene holds still for at least :data:`MIN_HOLD_S` (its waits: a
   settled state meant to be read, never a cross-fade where two texts overlap), the one with
   the most drawn content: the share of pixels (on a grid every :data:`GRID` px) that differ
   from the background colour by more than :data:`INK_THRESHOLD` in some channel. Ties go to
   the later frame (the balls after the collision, the readouts, the takeaway). A scene that
   never holds still gets its fullest frame.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

__all__ = ["GRID", "INK_THRESHOLD", "MIN_HOLD_S", "PosterPicker", "frame_at", "ink", "save_png"]

#: Sampling step of the content measure, in pixels.
GRID = 4
#: A channel difference from the background (0..255) above which a pixel counts as drawn.
INK_THRESHOLD = 24
#: A frame shown this long without change (seconds) is a settled state.
MIN_HOLD_S = 0.5


def _background(frame: np.ndarray) -> np.ndarray:
    corners = np.stack([frame[0, 0, :3], frame[0, -1, :3], frame[-1, 0, :3], frame[-1, -1, :3]])
    background: np.ndarray = np.median(corners, axis=0)
    return background


def ink(frame: np.ndarray, background: np.ndarray | None = None) -> float:
    """Share of grid pixels of ``frame`` (h x w x 3 or 4, uint8) that are not background."""
    grid = frame[::GRID, ::GRID, :3].astype(np.int16)
    bg = _background(frame) if background is None else background
    drawn = np.abs(grid - bg.astype(np.int16)).max(axis=2) > INK_THRESHOLD
    return float(drawn.mean())


class PosterPicker:
    """Keeps the best poster among the frames offered: held still first, then most content."""

    def __init__(self) -> None:
        self.best: np.ndarray | None = None
        self.best_time = 0.0
        self._best_key: tuple[bool, float] = (False, -1.0)

    def offer(self, frame: np.ndarray, time: float, held_s: float) -> None:
        """``frame`` is shown from ``time`` for ``held_s`` seconds (both in video time)."""
        key = (held_s >= MIN_HOLD_S, ink(frame))
        if key >= self._best_key:
            # Kept by reference, not copied: Manim hands every frame over as a new array that
            # nobody writes to again (the renderer copies its canvas for each frame).
            self.best, self.best_time, self._best_key = frame, time, key


def frame_at(video: Path, time: float) -> np.ndarray:
    """The frame of ``video`` shown at ``time`` seconds (RGB, h x w x 3)."""
    import av

    with av.open(str(video)) as container:
        stream = container.streams.video[0]
        assert stream.time_base is not None
        target = max(0.0, time)
        container.seek(int(target / stream.time_base), stream=stream, backward=True,
                       any_frame=False)
        last = None
        for frame in container.decode(stream):
            if frame.time is not None and frame.time > target + 1e-9 and last is not None:
                break
            last = frame
        if last is None:
            raise ValueError(f"{video} has no frame at {time} s")
        return last.to_ndarray(format="rgb24")


def save_png(frame: np.ndarray, path: Path) -> None:
    from PIL import Image

    Image.fromarray(np.ascontiguousarray(frame[:, :, :3])).save(path, format="PNG",
                                                                 optimize=False)
