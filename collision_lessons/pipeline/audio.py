"""The soundtrack in the MP4: mixed, loudness-normalised, AAC, beside the untouched video.

A narrated scene ends with a soundtrack (``scene.soundtrack``, a
:class:`scenes.speech.soundtrack.Soundtrack`: speech at the video times of its caption cues, clicks
at the collisions). :func:`add_soundtrack` runs after the silent, web-ready MP4 exists:

1. the video's duration is read from the container (the video stream's own duration: frames
   may be of different lengths), and the soundtrack is mixed at :data:`SAMPLE_RATE` for exactly
   that long, so audio and video start and end together;
2. loudness: a gain brings the mix to :data:`TARGET_LUFS` integrated loudness (ITU-R BS.1770-4,
   ``pyloudnorm``), and a look-ahead limiter keeps the true peak (4x oversampled) at
   :data:`PEAK_CEILING_DBTP`, below the -1 dBTP that AAC's own overshoot must not cross; the
   two alternate until the mix's loudness is within :data:`MIX_TOLERANCE_LU`; if the decoded
   AAC still peaks at -1 dBTP or above, or its loudness is not within
   :data:`LOUDNESS_TOLERANCE_LU` of the target, it is made again (a lower ceiling, a target
   moved by what the encoder changed), at most :data:`MAX_ENCODES` times;
3. the mix is encoded as AAC-LC, mono, 48 kHz (:data:`AAC_BIT_RATE`), and muxed with the
   video's packets copied as they are (no re-encoding, timestamps kept), interleaved by time,
   ``moov`` first (faststart);
4. the result is checked: one AAC stream, its duration within one frame of the video's.

:func:`measure` reads any MP4's audio back (decoded) and gives its loudness and true peak: the
figures the manifest records and the tests check.
"""

from __future__ import annotations

import math
import os
import time
from dataclasses import asdict, dataclass
from fractions import Fraction
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

__all__ = [
    "AAC_BIT_RATE",
    "PEAK_CEILING_DBTP",
    "SAMPLE_RATE",
    "TARGET_LUFS",
    "AudioReport",
    "add_soundtrack",
    "decode_audio",
    "limit_true_peak",
    "limiter_gain",
    "loudness_lufs",
    "measure",
    "normalise",
    "peak_envelope",
    "publish_sound",
    "true_peak_dbtp",
]

SAMPLE_RATE = 48_000
TARGET_LUFS = -16.0
#: The true peak the published file must stay below (EBU R 128 for streaming, after decoding).
MAX_TRUE_PEAK_DBTP = -1.0
#: The limiter's ceiling: 1.5 dB under that, for the overshoot of AAC's transform (measured
#: here: up to 0.7 dB); if the decoded file still peaks too high, it is made again with the
#: ceiling a dB lower (:data:`CEILING_STEP_DB`, at most :data:`MAX_ENCODES` times).
PEAK_CEILING_DBTP = -2.5
CEILING_STEP_DB = 1.0
MAX_ENCODES = 3
LOUDNESS_TOLERANCE_LU = 0.2
#: How close the mix is brought to its target before AAC: half the published tolerance, so
#: that the encoder's own small change of loudness leaves the decoded file inside it.
MIX_TOLERANCE_LU = 0.1
#: Oversampling of the true-peak meter (BS.1770-4 annex 2 asks for at least 4x at 48 kHz) and
#: the length of its interpolation filter.
TRUE_PEAK_OVERSAMPLING = 4
TRUE_PEAK_TAPS = 48
#: The limiter's look-ahead and release: the gain is at its lowest this long on each side of a
#: peak, and moves smoothly over as long again.
LIMITER_WINDOW_S = 0.005
MAX_LOUDNESS_PASSES = 8
AAC_BIT_RATE = 128_000
#: FFmpeg's AAC encoder without temporal noise shaping: with it, the encoder put sporadic
#: bursts above 12 kHz into speech (where the voice, made at 22.05 kHz, has nothing), heard as
#: clicks where no collision is, and whether one came depended on the gain (docs/NARRATION.md).
AAC_OPTIONS = {"aac_tns": "0"}
#: The audio's end may differ from the video's by at most this many frames.
MAX_DURATION_MISMATCH_FRAMES = 1.0


@dataclass(frozen=True)
class AudioReport:
    """What was muxed: the manifest's ``audio`` entry."""

    codec: str
    sample_rate: int
    channels: int
    duration: float
    loudness_lufs: float
    true_peak_dbtp: float
    speech_seconds: float
    lines: int
    cues: int
    clicks: int

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _db(x: float) -> float:
    return 20 * math.log10(x) if x > 0 else -math.inf


def _true_peak_filter() -> npt.NDArray[np.float64]:
    """The interpolation filter of the true-peak meter: 48 taps, 12 per phase of the 4x
    oversampling (the size of BS.1770-4 annex 2's example filter), windowed sinc."""
    from scipy.signal import firwin

    taps: npt.NDArray[np.float64] = firwin(TRUE_PEAK_TAPS, 1 / TRUE_PEAK_OVERSAMPLING,
                                           window=("kaiser", 8.0)) * TRUE_PEAK_OVERSAMPLING
    return taps


def _oversampled(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    from scipy.signal import upfirdn

    out: npt.NDArray[np.float64] = upfirdn(_true_peak_filter(), x, TRUE_PEAK_OVERSAMPLING)
    return out


def peak_envelope(x: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Per sample of ``x``, the largest magnitude of the 4x oversampled signal around it."""
    if len(x) == 0:
        return np.zeros(0)
    over = np.abs(_oversampled(x))
    # upfirdn delays by half the filter; the oversampled sample 4 n + delay is sample n.
    delay = (TRUE_PEAK_TAPS - 1) // 2
    over = over[delay:delay + len(x) * TRUE_PEAK_OVERSAMPLING]
    over = np.pad(over, (0, len(x) * TRUE_PEAK_OVERSAMPLING - len(over)))
    envelope = np.abs(x)
    for phase in range(TRUE_PEAK_OVERSAMPLING):  # one strided pass per phase: fast in NumPy
        envelope = np.maximum(envelope, over[phase::TRUE_PEAK_OVERSAMPLING])
    return envelope


def true_peak_dbtp(x: npt.NDArray[np.float64]) -> float:
    """The true peak of ``x`` in dBTP (4x oversampled)."""
    if len(x) == 0:
        return -math.inf
    return _db(float(np.max(peak_envelope(x))))


def loudness_lufs(x: npt.NDArray[np.float64], rate: int) -> float:
    """Integrated loudness (BS.1770-4, gated) of mono ``x`` in LUFS."""
    import pyloudnorm

    return float(pyloudnorm.Meter(rate).integrated_loudness(x))


def limiter_gain(envelope: npt.NDArray[np.float64], rate: int, ceiling_dbtp: float
                 ) -> npt.NDArray[np.float64]:
    """The gain (at most 1) that keeps a signal with true-peak ``envelope`` at ``ceiling_dbtp``:
    a minimum filter of the needed gain over the look-ahead window, smoothed by a moving average
    no wider, so the gain is down before each peak arrives and never above what it needs."""
    from scipy.ndimage import minimum_filter1d, uniform_filter1d

    ceiling = 10 ** (ceiling_dbtp / 20)
    needed = np.minimum(1.0, ceiling / np.maximum(envelope, 1e-12))
    if needed.min() >= 1.0:
        return needed
    size = 2 * max(1, round(LIMITER_WINDOW_S * rate)) + 1
    gain: npt.NDArray[np.float64] = np.minimum(
        uniform_filter1d(minimum_filter1d(needed, size=size), size=size), needed)
    return gain


def limit_true_peak(x: npt.NDArray[np.float64], rate: int, ceiling_dbtp: float
                    ) -> npt.NDArray[np.float64]:
    """``x`` with its gain lowered around every peak above ``ceiling_dbtp`` (true peak), and
    only there (:func:`limiter_gain`)."""
    out: npt.NDArray[np.float64] = x * limiter_gain(peak_envelope(x), rate, ceiling_dbtp)
    return out


def normalise(x: npt.NDArray[np.float64], rate: int, *, target_lufs: float = TARGET_LUFS,
              ceiling_dbtp: float = PEAK_CEILING_DBTP,
              tolerance_lu: float = MIX_TOLERANCE_LU) -> npt.NDArray[np.float64]:
    """``x`` within ``tolerance_lu`` of ``target_lufs`` integrated loudness with its true peak
    at most ``ceiling_dbtp`` (see the module docstring).

    The oversampled envelope is computed once: it scales with the gain, and the limiter's gain
    moves slowly (over :data:`LIMITER_WINDOW_S`), so each pass only rescales it. Each pass
    measures the loudness of what it made, peak trimmed included: the result is the one
    measured.

    Raises
    ------
    RuntimeError
        If :data:`MAX_LOUDNESS_PASSES` passes do not bring the loudness within the tolerance.
    """
    level = loudness_lufs(x, rate)
    if not math.isfinite(level):
        raise ValueError("the soundtrack is silent (no block above the loudness gate): "
                         "nothing to normalise")
    envelope = peak_envelope(x)
    gain_db = target_lufs - level
    aim = ceiling_dbtp
    previous: tuple[float, float] | None = None
    for _ in range(MAX_LOUDNESS_PASSES):
        gain = 10 ** (gain_db / 20)
        y = x * gain * limiter_gain(gain * envelope, rate, aim)
        # The limiter's gain varies, so the rescaled envelope is not quite the result's: its
        # own peak is measured, and the limiter aims a tenth of a dB lower until it is under.
        while true_peak_dbtp(y) > ceiling_dbtp:
            aim -= 0.1
            y = x * gain * limiter_gain(gain * envelope, rate, aim)
        level = loudness_lufs(y, rate)
        if abs(level - target_lufs) <= tolerance_lu:
            return y
        # The limiter takes back part of each dB of gain: the next step follows the loudness
        # the last step bought (a secant), at least a fifth of a dB per dB, at most one.
        slope = 1.0
        if previous is not None and gain_db != previous[0]:
            slope = min(1.0, max(0.2, (level - previous[1]) / (gain_db - previous[0])))
        previous = (gain_db, level)
        gain_db += (target_lufs - level) / slope
    raise RuntimeError(f"the soundtrack's loudness is {level:.2f} LUFS after "
                       f"{MAX_LOUDNESS_PASSES} passes, not within {tolerance_lu} LU of "
                       f"{target_lufs} LUFS")


def _encode_aac(samples: npt.NDArray[np.float64], stream: Any) -> list[Any]:
    import av

    data = samples.astype(np.float32).reshape(1, -1)
    packets: list[Any] = []
    step = 1024 * 16
    for start in range(0, data.shape[1], step):
        frame = av.AudioFrame.from_ndarray(np.ascontiguousarray(data[:, start:start + step]),
                                           format="fltp", layout="mono")
        frame.sample_rate = SAMPLE_RATE
        frame.pts = start
        frame.time_base = Fraction(1, SAMPLE_RATE)
        packets.extend(stream.encode(frame))
    packets.extend(stream.encode(None))
    return packets


def _seconds(packet: Any) -> float:
    ts = packet.dts if packet.dts is not None else packet.pts
    return float(ts * packet.time_base) if ts is not None else 0.0


def _video_duration(container: Any) -> tuple[float, float]:
    video = container.streams.video[0]
    rate = video.average_rate or video.guessed_rate
    if video.duration is not None and video.time_base is not None:
        duration = float(video.duration * video.time_base)
    else:
        duration = float(container.duration or 0) / 1e6
    return duration, float(rate) if rate else 0.0


def add_soundtrack(video: Path, soundtrack: Any) -> AudioReport:
    """Give the silent MP4 ``video`` the scene's ``soundtrack`` as AAC (replaced in place, by a
    rename: a failure leaves the silent file as it was)."""
    import av

    with av.open(str(video)) as source:
        if source.streams.audio:
            raise ValueError(f"{video} already has an audio stream")
        duration, fps = _video_duration(source)
    if not duration > 0:
        raise ValueError(f"{video} has no duration to put sound under")
    mix = soundtrack.mix(SAMPLE_RATE, duration)
    ceiling, target = PEAK_CEILING_DBTP, TARGET_LUFS
    for attempt in range(MAX_ENCODES):
        report, decoded = _encode(video, normalise(mix, SAMPLE_RATE, target_lufs=target,
                                                   ceiling_dbtp=ceiling),
                                  duration, fps, soundtrack)
        peaks = decoded["true_peak_dbtp"] >= MAX_TRUE_PEAK_DBTP
        off = decoded["loudness_lufs"] - TARGET_LUFS
        if (not peaks and abs(off) <= LOUDNESS_TOLERANCE_LU) or attempt == MAX_ENCODES - 1:
            break
        # Made again: the limiter a dB lower if AAC's overshoot crossed the ceiling, the mix's
        # target moved by what AAC changed if the decoded loudness left the tolerance.
        if peaks:
            ceiling -= CEILING_STEP_DB
        if abs(off) > LOUDNESS_TOLERANCE_LU:
            target -= off
    problem = (f"peaks at {decoded['true_peak_dbtp']:.2f} dBTP" if peaks else
               f"measures {decoded['loudness_lufs']:.2f} LUFS, not within "
               f"{LOUDNESS_TOLERANCE_LU} LU of {TARGET_LUFS}" if abs(off) > LOUDNESS_TOLERANCE_LU
               else "")
    if problem:
        _pending(video).unlink(missing_ok=True)
        raise RuntimeError(f"{video}: the AAC soundtrack {problem} after {MAX_ENCODES} "
                           f"encodes (the limiter at {ceiling} dBTP)")
    os.replace(_pending(video), video)
    return report


def _pending(video: Path) -> Path:
    """Where the MP4 with sound is made, beside the silent one (same folder: one rename)."""
    return video.with_name(f".{video.stem}.with-sound.mp4")


def _encode(video: Path, mix: npt.NDArray[np.float64], duration: float, fps: float,
            soundtrack: Any) -> tuple[AudioReport, dict[str, float]]:
    """Mux ``mix`` as AAC beside the video packets of ``video`` into its pending file; its
    report, and the decoded audio's figures unrounded."""
    import av

    tmp = _pending(video)
    try:
        with av.open(str(video)) as source, av.open(
            str(tmp), "w", format="mp4", options={"movflags": "faststart"}
        ) as out:
            video_in = source.streams.video[0]
            video_out = out.add_stream_from_template(template=video_in)
            audio_out = out.add_stream("aac", rate=SAMPLE_RATE, layout="mono",
                                       options=AAC_OPTIONS)
            audio_out.bit_rate = AAC_BIT_RATE
            audio_out.time_base = Fraction(1, SAMPLE_RATE)
            packets = [(p, video_out) for p in source.demux(video_in) if p.dts is not None]
            audio = _encode_aac(mix, audio_out)
            merged = sorted([*packets, *((p, audio_out) for p in audio)],
                            key=lambda item: _seconds(item[0]))
            for packet, stream in merged:
                if stream is video_out:
                    packet.stream = video_out
                out.mux(packet)
        report, figures = _check(tmp, duration, fps, soundtrack)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return report, figures


def decode_audio(path: Path) -> tuple[npt.NDArray[np.float64], int]:
    """The first audio stream of ``path`` decoded to mono float samples, and its rate: the
    samples a player plays (the encoder's priming is cut by the container's edit list, and the
    padding of the last AAC frame at the stream's duration)."""
    import av

    with av.open(str(path)) as container:
        if not container.streams.audio:
            raise ValueError(f"{path} has no audio stream")
        stream = container.streams.audio[0]
        chunks = [frame.to_ndarray().astype(np.float64).mean(axis=0)
                  for frame in container.decode(stream)]
        rate = int(stream.codec_context.sample_rate)
        samples = np.concatenate(chunks) if chunks else np.zeros(0)
        if stream.duration is not None and stream.time_base is not None:
            samples = samples[: round(float(stream.duration * stream.time_base) * rate)]
    return samples, rate


def measure(path: Path) -> dict[str, float]:
    """Loudness (LUFS), true peak (dBTP) and duration (s) of the decoded audio of ``path``."""
    samples, rate = decode_audio(path)
    return {"loudness_lufs": loudness_lufs(samples, rate),
            "true_peak_dbtp": true_peak_dbtp(samples),
            "duration": len(samples) / rate}


def _check(path: Path, video_duration: float, fps: float, soundtrack: Any
           ) -> tuple[AudioReport, dict[str, float]]:
    import av

    with av.open(str(path)) as container:
        streams = container.streams.audio
        if len(streams) != 1 or streams[0].codec_context.name != "aac":
            raise RuntimeError(f"{path}: expected one AAC audio stream, found "
                               f"{[s.codec_context.name for s in streams]}")
        stream = streams[0]
        channels = stream.codec_context.channels
    figures = measure(path)
    mismatch = abs(figures["duration"] - video_duration) * fps
    if mismatch > MAX_DURATION_MISMATCH_FRAMES:
        raise RuntimeError(f"{path}: the audio lasts {figures['duration']:.4f} s, the video "
                           f"{video_duration:.4f} s ({mismatch:.2f} frames apart)")
    report = AudioReport(
        codec="aac", sample_rate=SAMPLE_RATE, channels=int(channels),
        duration=round(figures["duration"], 4),
        loudness_lufs=round(figures["loudness_lufs"], 2),
        true_peak_dbtp=round(figures["true_peak_dbtp"], 2),
        speech_seconds=round(float(soundtrack.speech_seconds()), 3),
        lines=len(soundtrack.lines), cues=len(soundtrack.cues), clicks=len(soundtrack.clicks),
    )
    return report, figures


def publish_sound(scene: Any, video: Path, out: Path, stem: str, title: str
                  ) -> dict[str, Any] | None:
    """The worker's sound step: if the rendered ``scene`` ends with a soundtrack, mux it into
    ``video`` and write ``<stem>.transcript.txt`` into ``out``; returns the manifest's
    ``audio`` entry (None for a silent scene)."""
    from collision_lessons.pipeline.transcript import TRANSCRIPT_SUFFIX, write_transcript

    soundtrack = getattr(scene, "soundtrack", None)
    if soundtrack is None:
        return None
    started = time.perf_counter()
    report = add_soundtrack(video, soundtrack).as_dict()
    write_transcript(out / f"{stem}{TRANSCRIPT_SUFFIX}", title, soundtrack.transcript())
    settings = scene.narrator.settings
    report["voice_files"] = sorted(os.path.realpath(p) for p in (settings.model, settings.config))
    # Where a narrated render's extra time went (the benchmark reads these).
    report["seconds"] = {**{k: round(v, 3) for k, v in
                            getattr(scene, "narration_seconds", {}).items()},
                         "sound": round(time.perf_counter() - started, 3)}
    return report
