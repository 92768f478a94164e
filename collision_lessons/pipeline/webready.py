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

import itertools
import struct
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

__all__ = ["VideoInfo", "faststart", "probe", "problems", "top_level_boxes"]

WEB_CODEC = "h264"
WEB_PIXEL_FORMAT = "yuv420p"
WEB_AUDIO_CODEC = "aac"


def faststart(source: Path, target: Path, frames: int | None = None) -> None:
    """Copy ``source`` to ``target`` with the ``moov`` atom first (no re-encoding).

    A silent video is also given exact timestamps on the lattice of its frame rate: Manim joins
    one segment per animation, and each join leaves the pictures after it a few ticks early or
    late (the frame rate then reads 15.002 instead of 15). Each picture is put on the frame
    instant nearest its timestamp, ``pts = k * ticks_per_frame``, and lasts until the next
    picture (the last one until frame ``frames``, the scene's own frame count, when given, else
    for as long as it lasts in ``source``): a
    constant-rate video has ``k = 0, 1, 2, ...``; a variable-rate one (still pictures encoded
    once, :mod:`collision_lessons.pipeline.encoder`) the frame each picture starts at. Decode
    times keep their order, shifted as little as the B-frame reordering needs (``dts <= pts``).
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
            _on_the_frame_lattice(packets, video, frames)
        for packet in packets:
            packet.stream = mapping[packet.stream.index]
            out.mux(packet)


def _on_the_frame_lattice(packets: list[Any], stream: Any, frames: int | None) -> None:
    rate, base = stream.guessed_rate, stream.time_base
    if not rate or not base or not packets or any(p.pts is None for p in packets):
        return
    ticks = 1 / (rate * base)
    if ticks.denominator != 1:
        return
    step = int(ticks)
    starts = sorted(p.pts for p in packets)
    frame_of = {pts: round(pts / step) for pts in starts}
    order = [frame_of[pts] for pts in starts]
    if any(b <= a for a, b in itertools.pairwise(order)):
        return  # two pictures nearer one frame instant than to any other: leave them be
    if frames is None:  # where the source's last picture ends (its duration is in the file)
        last = max(starts)
        tail = next((p.duration for p in packets if p.pts == last and p.duration), step)
        frames = round((last + tail) / step)
    end = max(frames, order[-1] + 1)
    lasts = dict(zip(order, [*order[1:], end], strict=True))
    rank = {pts: k for k, pts in enumerate(starts)}
    delay = max((i - rank[p.pts] for i, p in enumerate(packets)), default=0)
    for i, packet in enumerate(packets):
        k = frame_of[packet.pts]
        shown = order[i - delay] if i >= delay else order[0] - (delay - i)
        packet.pts = k * step
        packet.dts = shown * step
        packet.duration = (lasts[k] - k) * step
    # MP4 keeps decode durations (dts to next dts) and the track lasts from the first dts to
    # the last packet's dts plus its duration: with stills, the packet decoded last is not
    # the one shown last, so it is given what makes the track end at frame ``end``.
    first, final = packets[0], packets[-1]
    final.duration = (end - order[0]) * step - (final.dts - first.dts)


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
    """The nominal frame rate (the lattice pictures start on)."""
    duration: float
    frames: int
    """Pictures in the file: a still picture is one, however long it lasts."""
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
        # The nominal rate: a variable-rate video's average rate is lower (its stills last many
        # frame periods), its base rate (what libavformat guesses) is the frame lattice.
        rate = video.guessed_rate or video.average_rate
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
