"""Web-ready MP4s: moov atom first (faststart), and the checks a browser needs to pass.

Manim muxes its MP4 with the ``moov`` atom (the index) at the end, so a browser must fetch the
whole file, or make a range request to its end, before it can show the first frame.
:func:`faststart` remuxes it (packets copied, nothing re-encoded) with the MP4 muxer's
``movflags=faststart``, which moves ``moov`` before ``mdat``.

:func:`probe` reads what a player sees and :func:`problems` lists what is not web-ready:
H.264 video in yuv420p (what every browser decodes; Manim's 4:4:4 or alpha formats are not),
``moov`` before ``mdat``, and audio, if any, in AAC.
"""

from __future__ import annotations

import struct
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

__all__ = ["VideoInfo", "faststart", "probe", "problems", "top_level_boxes"]

WEB_CODEC = "h264"
WEB_PIXEL_FORMAT = "yuv420p"
WEB_AUDIO_CODEC = "aac"


def faststart(source: Path, target: Path) -> None:
    """Copy ``source`` to ``target`` with the ``moov`` atom first (no re-encoding).

    A silent video is also given exact constant-rate timestamps: Manim joins one segment per
    animation, and each join leaves the frame there a few ticks short or long (the frame rate
    then reads 15.002 instead of 15). Frame ``k`` in presentation order gets
    ``pts = k * ticks_per_frame``; decode times keep their order, shifted as little as the
    B-frame reordering needs (``dts <= pts``).
    """
    import av

    with av.open(str(source)) as inp, av.open(
        str(target), "w", format="mp4", options={"movflags": "faststart"}
    ) as out:
        streams = [*inp.streams.video, *inp.streams.audio]
        mapping = {s.index: out.add_stream_from_template(template=s) for s in streams}
        packets = [p for p in inp.demux(*streams) if p.dts is not None]  # drop flush packets
        video = inp.streams.video[0]
        if not inp.streams.audio:
            _constant_rate(packets, video)
        for packet in packets:
            packet.stream = mapping[packet.stream.index]
            out.mux(packet)


def _constant_rate(packets: list[Any], stream: Any) -> None:
    rate, base = stream.guessed_rate, stream.time_base
    if not rate or not base or any(p.pts is None for p in packets):
        return
    ticks = 1 / (rate * base)
    if ticks.denominator != 1:
        return
    step = int(ticks)
    rank = {pts: k for k, pts in enumerate(sorted(p.pts for p in packets))}
    delay = max((i - rank[p.pts] for i, p in enumerate(packets)), default=0)
    for i, packet in enumerate(packets):
        packet.pts = rank[packet.pts] * step
        packet.dts = (i - delay) * step
        packet.duration = step


def top_level_boxes(path: Path) -> list[str]:
    """The types of the MP4's top-level boxes, in file order (``ftyp``, ``moov``, ``mdat``...)."""
    boxes = []
    size_total = path.stat().st_size
    with path.open("rb") as stream:
        offset = 0
        while offset + 8 <= size_total:
            stream.seek(offset)
            size, kind = struct.unpack(">I4s", stream.read(8))
            if size == 1:
                (size,) = struct.unpack(">Q", stream.read(8))
            elif size == 0:
                size = size_total - offset
            if size < 8:
                raise ValueError(f"{path}: box {kind!r} at byte {offset} has size {size} < 8")
            boxes.append(kind.decode("latin-1"))
            offset += size
    return boxes


@dataclass(frozen=True)
class VideoInfo:
    """What a player sees in an MP4."""

    width: int
    height: int
    fps: float
    duration: float
    frames: int
    codec: str
    pix_fmt: str
    profile: str
    audio: tuple[str, ...]
    faststart: bool

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def probe(path: Path) -> VideoInfo:
    """Size, rate, duration (seconds), frame count and codecs of the MP4 at ``path``."""
    import av

    boxes = top_level_boxes(path)
    with av.open(str(path)) as container:
        video = container.streams.video[0]
        context = video.codec_context
        rate = video.average_rate or video.guessed_rate
        frames = video.frames
        if video.duration is not None and video.time_base is not None:
            duration = float(video.duration * video.time_base)
        else:
            duration = float(container.duration or 0) / 1e6
        return VideoInfo(
            width=context.width,
            height=context.height,
            fps=float(rate) if rate else 0.0,
            duration=duration,
            frames=frames,
            codec=context.name,
            pix_fmt=context.pix_fmt or "",
            profile=context.profile or "",
            audio=tuple(s.codec_context.name for s in container.streams.audio),
            faststart=("moov" in boxes and "mdat" in boxes
                       and boxes.index("moov") < boxes.index("mdat")),
        )


def problems(info: VideoInfo) -> list[str]:
    """What keeps the video from playing at once in every browser (empty: web-ready)."""
    found = []
    if info.codec != WEB_CODEC:
        found.append(f"video codec is {info.codec}, browsers need {WEB_CODEC}")
    if info.pix_fmt != WEB_PIXEL_FORMAT:
        found.append(f"pixel format is {info.pix_fmt}, browsers need {WEB_PIXEL_FORMAT}")
    if not info.faststart:
        found.append("the moov atom is not before mdat (not faststart)")
    found.extend(f"audio codec is {codec}, browsers need {WEB_AUDIO_CODEC}"
                 for codec in info.audio if codec != WEB_AUDIO_CODEC)
    if info.frames <= 0 or info.duration <= 0:
        found.append(f"the video is empty ({info.frames} frames, {info.duration} s)")
    return found
