"""Writing a scripted sequence of pictures through Manim's segment encoders, as a render does.

A script is a list of ``(picture, repeat)`` pairs, the way Manim's file writer hands frames to
its encoder (a frozen ``wait`` is one picture with a repeat count). :func:`encode` writes it with
an encoder class (Manim's own, one picture per frame, or the pipeline's
:class:`~collision_lessons.pipeline.encoder.HoldingSegmentEncoder`) and joins it onto the frame
lattice as the pipeline does (:func:`~collision_lessons.pipeline.webready.faststart`).
"""

from __future__ import annotations

from fractions import Fraction
from pathlib import Path

import numpy as np
from manim._config.video_encoder import VideoEncoderSpec
from manim.scene.video_segment_encoder import VideoSegmentEncoder

from collision_lessons.pipeline.webready import faststart

Script = list[tuple[np.ndarray, int]]


def spec(width: int, height: int, fps: int) -> VideoEncoderSpec:
    """What the pipeline encodes with (libx264, yuv420p, crf 23, veryfast)."""
    return VideoEncoderSpec("mp4", "libx264", "yuv420p", width, height, Fraction(fps),
                            (("crf", "23"), ("preset", "veryfast")))


def encode(script: Script, encoder_class: type[VideoSegmentEncoder], folder: Path,
           settings: VideoEncoderSpec) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    raw = folder / "raw.mp4"
    encoder = encoder_class(target=raw, spec=settings)
    for image, repeat in script:
        encoder.write_frame(image.copy(), repeat=repeat)
    encoder.finish()
    out = folder / "out.mp4"
    faststart(raw, out, sum(repeat for _, repeat in script))
    return out
