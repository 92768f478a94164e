"""A lesson's sound: the narration placed on the timeline, and a click at every collision.

Manim-free. A narrated scene (:mod:`scenes.kit.timeline`) ends with a :class:`Soundtrack`: its
spoken lines (each sentence's speech at the video time its caption cue starts) and its
:class:`Click` es (from the core's collision times, :mod:`scenes.kit.motion`).
:meth:`Soundtrack.mix` renders it at any sample rate for the render pipeline, which normalises
the loudness and encodes it beside the video.

The collision click
-------------------
Synthesised, no sample file: a 2.2 kHz tone dying away in 8 ms (the "tock" of two hard balls)
over a 1.5 ms burst of white noise (the contact itself, broadband up to the top of the band,
where speech from a 22 kHz voice has nothing: so a click can be found in the soundtrack next to
speech). It starts on the first sample of the video frame that holds the contact (the frame
whose physical interval ``[t_k - dt/2, t_k + dt/2)`` holds the contact time, the same rule as
``collision-lessons verify``). Every collision shown is heard: its amplitude grows with the
impulse ``|m Δv|`` of the collision as its square root (a ten times smaller impulse sounds
about a third as loud, as the ear hears it, not a tenth), the lesson's largest impulse at
:data:`CLICK_PEAK`, and never falls below :data:`CLICK_MIN_GAIN` of it (a light ball's tap
is quiet, never silent); contacts in the same frame are one click with their impulses added.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

__all__ = [
    "CLICK_MIN_GAIN",
    "CLICK_PEAK",
    "Click",
    "NarratedLine",
    "Soundtrack",
    "SpokenCue",
    "click_samples",
    "clicks_from_contacts",
]

#: Peak of the loudest click of a lesson, on the scale of the voice's samples (Piper's speech
#: peaks at about 0.5 to 0.7): heard clearly, never louder than the voice.
CLICK_PEAK = 0.35
#: The quietest click, relative to the lesson's loudest: still heard beside the voice.
CLICK_MIN_GAIN = 0.1
CLICK_TONE_HZ = 2200.0
CLICK_TONE_DECAY_S = 0.008
CLICK_NOISE_DECAY_S = 0.0015
CLICK_LENGTH_S = 0.05
#: Share of the click's peak in its noise burst (the rest is the tone).
CLICK_NOISE_SHARE = 0.5
#: Seed of the click's noise: every click is the same sound, scaled.
CLICK_SEED = 1770


@dataclass(frozen=True)
class SpokenCue:
    """One sentence of a caption: shown and spoken text, and when its speech plays (s)."""

    start_s: float
    end_s: float
    shown: str
    spoken: str

    def __post_init__(self) -> None:
        if not 0.0 <= self.start_s < self.end_s:
            raise ValueError(f"a cue must have 0 <= start < end, got {self.start_s!r} -> "
                             f"{self.end_s!r} s")


@dataclass(frozen=True)
class NarratedLine:
    """A caption as narrated: its cues and the speech of each (mono, ``sample_rate`` Hz)."""

    cues: tuple[SpokenCue, ...]
    speech: tuple[npt.NDArray[np.float32], ...] = field(repr=False)
    sample_rate: int

    def __post_init__(self) -> None:
        if not self.cues or len(self.cues) != len(self.speech):
            raise ValueError("a narrated line has one speech per cue, and at least one cue")

    @property
    def spoken(self) -> str:
        return " ".join(cue.spoken for cue in self.cues)

    @property
    def shown(self) -> str:
        return " ".join(cue.shown for cue in self.cues)


@dataclass(frozen=True)
class Click:
    """A collision heard at ``time_s`` into the video, ``gain`` times :data:`CLICK_PEAK`."""

    time_s: float
    impulse: float
    gain: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.time_s) and self.time_s >= 0):
            raise ValueError(f"a click's time must be >= 0 s, got {self.time_s!r}")
        if not 0.0 < self.gain <= 1.0:
            raise ValueError(f"a click's gain must be in (0, 1], got {self.gain!r}")


def clicks_from_contacts(contacts: Sequence[tuple[int, float]], fps: float) -> list[Click]:
    """Clicks for ``(frame, impulse)`` contacts: one per frame (impulses added), at the frame's
    time, louder for a larger impulse, never silent (see the module docstring)."""
    per_frame: dict[int, float] = {}
    for frame, impulse in contacts:
        if frame < 0 or not (math.isfinite(impulse) and impulse >= 0):
            raise ValueError(f"a contact needs a frame >= 0 and an impulse >= 0 N s, got "
                             f"{frame!r}, {impulse!r}")
        per_frame[frame] = per_frame.get(frame, 0.0) + impulse
    strongest = max(per_frame.values(), default=0.0)
    if strongest <= 0:
        return []
    return [Click(frame / fps, impulse, max(CLICK_MIN_GAIN, math.sqrt(impulse / strongest)))
            for frame, impulse in sorted(per_frame.items()) if impulse > 0]


def click_samples(sample_rate: int) -> npt.NDArray[np.float64]:
    """The click at full scale (peak 1) at ``sample_rate`` Hz."""
    t = np.arange(round(CLICK_LENGTH_S * sample_rate)) / sample_rate
    tone = np.sin(2 * np.pi * CLICK_TONE_HZ * t) * np.exp(-t / CLICK_TONE_DECAY_S)
    noise = np.random.default_rng(CLICK_SEED).standard_normal(len(t))
    burst = noise * np.exp(-t / CLICK_NOISE_DECAY_S)
    click = ((1 - CLICK_NOISE_SHARE) * tone / np.abs(tone).max()
             + CLICK_NOISE_SHARE * burst / np.abs(burst).max())
    # Fade the last millisecond so that the click ends on silence.
    fade = min(len(t), max(1, sample_rate // 1000))
    click[-fade:] *= np.linspace(1.0, 0.0, fade)
    out: npt.NDArray[np.float64] = click / np.abs(click).max()
    return out


def _resample(samples: npt.NDArray[np.float32], rate_in: int, rate_out: int
              ) -> npt.NDArray[np.float64]:
    from scipy.signal import resample_poly

    if rate_in == rate_out:
        return samples.astype(np.float64)
    g = math.gcd(rate_in, rate_out)
    out: npt.NDArray[np.float64] = resample_poly(samples.astype(np.float64), rate_out // g,
                                                 rate_in // g)
    return out


@dataclass
class Soundtrack:
    """Everything a lesson's video says and sounds, on its timeline."""

    lines: list[NarratedLine] = field(default_factory=list)
    clicks: list[Click] = field(default_factory=list)

    @property
    def cues(self) -> list[SpokenCue]:
        return [cue for line in self.lines for cue in line.cues]

    def transcript(self) -> list[str]:
        """What the voice says, line by line, in order."""
        return [line.spoken for line in self.lines]

    def speech_seconds(self) -> float:
        return sum(len(s) / line.sample_rate for line in self.lines for s in line.speech)

    def mix(self, sample_rate: int, duration_s: float) -> npt.NDArray[np.float64]:
        """The soundtrack as mono samples at ``sample_rate`` Hz, ``duration_s`` long (speech and
        clicks added; nothing is cut: a sound past the end is an error)."""
        if sample_rate <= 0 or not duration_s > 0:
            raise ValueError(f"need a sample rate > 0 and a duration > 0, got {sample_rate!r} "
                             f"Hz, {duration_s!r} s")
        n = round(duration_s * sample_rate)
        out = np.zeros(n)
        for line in self.lines:
            for cue, speech in zip(line.cues, line.speech, strict=True):
                self._add(out, round(cue.start_s * sample_rate),
                          _resample(speech, line.sample_rate, sample_rate), cue.spoken)
        if self.clicks:
            click = click_samples(sample_rate) * CLICK_PEAK
            for c in self.clicks:
                # A click near the very end is the only sound allowed to be cut short.
                start = round(c.time_s * sample_rate)
                self._add(out, start, (click * c.gain)[: max(0, n - start)],
                          f"click at {c.time_s:.3f} s")
        return out

    @staticmethod
    def _add(out: npt.NDArray[np.float64], start: int, sound: npt.NDArray[np.float64],
             what: str) -> None:
        end = start + len(sound)
        if start < 0 or end > len(out) + 1:
            raise ValueError(f"{what!r} plays from sample {start} to {end}, outside the "
                             f"soundtrack's {len(out)} samples")
        end = min(end, len(out))
        out[start:end] += sound[: end - start]
