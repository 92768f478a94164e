"""Still pictures encoded once: a variable-frame-rate segment encoder for Manim's file writer.

Why: x264 costs about as much for a picture identical to the one before as for a new one
(21 ms against 19-25 ms per 1080p frame at veryfast, measured), and two thirds of a lesson's
frames repeat the frame before (caption holds, derivation steps, pauses). Manim hands every
frozen ``wait`` over as one frame with a repeat count and then encodes that many copies.

:class:`HoldingSegmentEncoder` replaces Manim's :class:`VideoSegmentEncoder` for a render: a
picture is encoded once, with the duration of all the frames that show it (a repeat count, or
following frames whose pixels are identical), so the MP4 carries frame durations in its
container (variable frame rate). Timestamps stay on the lattice of the nominal frame rate
(``pts`` in units of one frame period), so every picture starts at a frame instant ``k / fps``
of the scene's own timeline and shows exactly what the constant-rate render shows from then
until the next picture; :func:`collision_lessons.pipeline.webready.faststart` then makes the
timestamps exact across Manim's segment joins.

What players need (found in headless Chromium, tests/pipeline/test_vfr_playback.py): a keyframe
at least every :data:`KEYFRAME_INTERVAL_S` of video, to seek; no B-frames, so that the
duration MP4 stores for each picture (decode time to the next decode time) is how long it is
shown; and a segment's last still shown again on its last frame. Without the last two, a seek
into the lesson's final hold jumps to the end, and the hold and its caption are skipped.

:func:`holding_frames` installs it for the duration of a render (the worker does, unless
``render --constant-frame-rate``).
"""

from __future__ import annotations

import contextlib
import dataclasses
from collections.abc import Iterator
from fractions import Fraction
from pathlib import Path
from typing import Any, cast

import av
import numpy as np
from manim._config.video_encoder import VideoEncoderSpec
from manim.scene import scene_file_writer
from manim.scene.video_segment_encoder import VideoSegmentEncoder

__all__ = ["KEYFRAME_INTERVAL_S", "VARIABLE_RATE_OPTIONS", "HoldingSegmentEncoder",
           "holding_frames",
           "variable_rate_options"]

#: Longest stretch of video without a keyframe (seconds): how far back a seek may have to go.
KEYFRAME_INTERVAL_S = 2.0
#: Encoder options for stills encoded once. ``bf 0``, no B-frames: decode order is presentation
#: order (players, module docstring). x264's ``force-cfr``: its rate control counts each
#: picture as one frame period instead of weighing it by how long it lasts (a 10 s still
#: would get the bits of 10 s of video); the timestamps written are still the pictures' own.
#: The sizes with and without force-cfr: docs/BENCHMARKS.md, section 2, "Measured once".
VARIABLE_RATE_OPTIONS = (("bf", "0"), ("x264-params", "force-cfr=1"))


class HoldingSegmentEncoder(VideoSegmentEncoder):
    """Encodes each distinct picture of a segment once, lasting as many frame periods as the
    frames that show it (module docstring)."""

    def __init__(self, *, target: Path, spec: VideoEncoderSpec) -> None:
        # No B-frames: decode order is then presentation order, so the durations MP4 stores
        # are how long each picture is shown. With reordering a still's stored duration is a
        # neighbour's, and a player that trusts it (Chromium, seeking) skips the still.
        options = variable_rate_options(spec.options)
        super().__init__(target=target, spec=dataclasses.replace(spec, options=options))
        self._time_base = Fraction(spec.frame_rate.denominator, spec.frame_rate.numerator)
        self._keyframe_every = max(1, round(KEYFRAME_INTERVAL_S * float(spec.frame_rate)))
        self._held: np.ndarray | None = None
        self._held_from = 0  # the frame period the held picture starts at
        self._last_key = -self._keyframe_every
        # Duration (frame periods) of each picture, by its pts: the encoder's own packet
        # durations do not follow B-frame reordering, so each packet is given its own.
        self._durations: dict[int, int] = {}
        self._video = cast(av.VideoStream, self._stream)

    def write_frame(self, pixels: Any, *, repeat: int = 1) -> None:
        """Hold ``pixels`` for ``repeat`` more frame periods: extend the picture held now if it
        is the same, else encode that one and hold this."""
        self._validate_frame(pixels, repeat)
        held = self._held
        if held is not None and (pixels is held or np.array_equal(pixels, held)):
            self._next_pts += repeat
            return
        self._encode_held()
        self._held, self._held_from = pixels, self._next_pts
        self._next_pts += repeat

    def _encode_held(self, *, last: bool = False) -> None:
        held = self._held
        if held is None:
            return
        start, end = self._held_from, self._next_pts
        try:
            if last and end - start > 1:
                # The segment's last still is shown again on its last frame: a player does not
                # always honour the last frame's duration (seeking into it, Chromium jumps to
                # the end and the rest of the hold, and its caption, are skipped).
                self._encode(held, start, end - 1)
                self._encode(held, end - 1, end, key=False)  # a copy: never a keyframe
            else:
                self._encode(held, start, end)
        except BaseException as error:
            raise self._operation_error("encode", error) from error
        self._held = None

    def _encode(self, picture: np.ndarray, start: int, end: int, *, key: bool = True) -> None:
        frame = av.VideoFrame.from_ndarray(picture, format="rgba")
        frame.pts = start
        frame.time_base = self._time_base
        frame.duration = end - start
        self._durations[start] = end - start
        if key and start - self._last_key >= self._keyframe_every:
            frame.pict_type = av.video.frame.PictureType.I
            self._last_key = start
        self._mux(self._video.encode(frame))

    def _mux(self, packets: Any) -> None:
        for packet in packets:
            packet.duration = self._durations.pop(packet.pts)
            self._container.mux(packet)

    def finish(self) -> None:
        """Encode the picture still held, flush the encoder, close the segment."""
        if self._closed:
            return
        try:
            self._encode_held(last=True)
            self._mux(self._video.encode())
        except BaseException:
            with contextlib.suppress(BaseException):
                self._closed = True
                self._container.close()
            raise
        self._closed = True
        try:
            self._container.close()
        except Exception as error:
            raise self._operation_error("finish", error) from error


def variable_rate_options(options: tuple[tuple[str, str], ...]) -> tuple[tuple[str, str], ...]:
    """``options`` with :data:`VARIABLE_RATE_OPTIONS` added; ``x264-params`` already there are
    kept (ours appended after a ``:``), any ``bf`` replaced."""
    ours = dict(VARIABLE_RATE_OPTIONS)
    out = [(k, v) for k, v in options if k not in ours]
    given = dict(options).get("x264-params")
    out.append(("bf", ours["bf"]))
    out.append(("x264-params", f"{given}:{ours['x264-params']}" if given else ours["x264-params"]))
    return tuple(out)


@contextlib.contextmanager
def holding_frames() -> Iterator[None]:
    """Manim's file writer uses :class:`HoldingSegmentEncoder` inside the block."""
    # The name the file writer builds its segment encoders with (a module global it imported).
    original = scene_file_writer.__dict__["VideoSegmentEncoder"]
    setattr(scene_file_writer, "VideoSegmentEncoder", HoldingSegmentEncoder)  # noqa: B010
    try:
        yield
    finally:
        setattr(scene_file_writer, "VideoSegmentEncoder", original)  # noqa: B010
