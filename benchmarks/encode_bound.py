"""The encode-only lower bound of a render: PyAV encoding the same frames with no drawing.

Same container, codec, pixel format, size, rate and options as Manim's segment encoder
(mp4, libx264, yuv420p, crf 23, x264's default preset unless one is given), fed RGBA frames
the way Manim feeds them (``VideoFrame.from_ndarray(..., format="rgba")`` per frame).
"""

from __future__ import annotations

import tempfile
import time
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np

__all__ = ["BACKGROUND_RGBA", "conversion_cost", "encode_only", "sample_frames"]

#: A frame of one colour: the bound's "no drawing at all" (Manim's default background, black,
#: unless the caller passes the theme's colour).
BACKGROUND_RGBA = (0, 0, 0, 255)


def encode_only(width: int, height: int, fps: int, frames: int, *,
                preset: str | None = None, content: list[np.ndarray] | None = None,
                background: tuple[int, int, int, int] = BACKGROUND_RGBA) -> dict[str, Any]:
    """Encode ``frames`` frames; returns seconds, bytes and seconds per frame.

    ``content``: frames (RGBA uint8, height x width x 4) cycled instead of one blank frame, to
    see what the pictures themselves cost the encoder.
    """
    import av

    if frames < 1:
        raise ValueError(f"frames must be >= 1, got {frames}")
    from collision_lessons.pipeline.worker import ENCODER_PRESET

    preset = preset or ENCODER_PRESET  # the settings the pipeline renders with
    options = {"crf": "23", "preset": preset}
    blank = np.empty((height, width, 4), dtype=np.uint8)
    blank[:] = background
    pictures = content or [blank]
    with tempfile.TemporaryDirectory(prefix="encode-bound-") as folder:
        target = Path(folder) / "bound.mp4"
        start = time.perf_counter()
        with av.open(str(target), mode="w", format="mp4") as container:
            stream = container.add_stream("libx264", rate=fps, options=options)
            stream.pix_fmt = "yuv420p"
            stream.width, stream.height = width, height
            time_base = Fraction(1, fps)
            for k in range(frames):
                frame = av.VideoFrame.from_ndarray(pictures[k % len(pictures)], format="rgba")
                frame.pts = k
                frame.time_base = time_base
                for packet in stream.encode(frame):
                    container.mux(packet)
            for packet in stream.encode():
                container.mux(packet)
        seconds = time.perf_counter() - start
        size = target.stat().st_size
    return {"seconds": seconds, "bytes": size, "frames": frames,
            "per_frame": seconds / frames, "preset": preset, "width": width,
            "height": height, "fps": fps, "content": bool(content)}


def sample_frames(video: Path, count: int) -> list[np.ndarray]:
    """``count`` RGBA frames spread evenly over a video (for the content variant)."""
    import av

    with av.open(str(video)) as container:
        stream = container.streams.video[0]
        total = stream.frames or 0
        step = max(1, total // max(count, 1))
        out = []
        for k, frame in enumerate(container.decode(stream)):
            if k % step == 0:
                out.append(frame.to_ndarray(format="rgba"))
            if len(out) >= count:
                break
    return out


def conversion_cost(width: int, height: int, *, frames: int = 30) -> dict[str, float]:
    """Seconds per frame of the two steps before x264 sees a frame: wrapping the RGBA array in
    a VideoFrame (a copy) and swscale's RGBA -> yuv420p conversion."""
    import av

    rgba = np.zeros((height, width, 4), dtype=np.uint8)
    rgba[..., 3] = 255
    av.VideoFrame.from_ndarray(rgba, format="rgba").reformat(format="yuv420p")  # warm-up
    start = time.perf_counter()
    wrapped = [av.VideoFrame.from_ndarray(rgba, format="rgba") for _ in range(frames)]
    wrap = (time.perf_counter() - start) / frames
    start = time.perf_counter()
    for frame in wrapped:
        frame.reformat(format="yuv420p")
    convert = (time.perf_counter() - start) / frames
    return {"wrap_per_frame": wrap, "convert_per_frame": convert}
