"""Measuring a rendered lesson's sound, for the tests (nobody can listen on these machines).

* :func:`window_levels`: short-time RMS in dBFS over 20 ms windows;
* :func:`expected_contacts`: where the frame track says each collision is, as the frame that
  holds it (``[t_k - dt/2, t_k + dt/2)`` of the frames' physical times, verify's rule);
* :func:`click_onsets`: where the soundtrack has energy above :data:`CLICK_BAND_HZ` (speech
  from a 22 kHz voice has none there; the click's noise burst has), as onset times.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from collision_lessons.pipeline.captions import Cue

__all__ = [
    "CLICK_BAND_HZ",
    "WINDOW_S",
    "click_onsets",
    "cue_levels",
    "expected_contacts",
    "gaps_between",
    "read_cues",
    "window_levels",
]

WINDOW_S = 0.02
CLICK_BAND_HZ = 12_000.0
#: An onset: the high band rises above this level (dBFS, 2 ms envelope). Measured on the
#: normalised soundtracks: the loudest click of a lesson peaks at about -12 dBFS there, speech
#: (resampling images, AAC noise) at -36 dBFS at most.
CLICK_ONSET_DBFS = -30.0
#: Onsets closer than this are one click.
CLICK_MERGE_S = 0.03


def window_levels(samples: npt.NDArray[np.float64], rate: int) -> npt.NDArray[np.float64]:
    """RMS level of each whole 20 ms window, dBFS (window k covers ``[k, k + 1) * 20 ms``)."""
    n = round(WINDOW_S * rate)
    frames = samples[: len(samples) // n * n].reshape(-1, n)
    rms = np.sqrt(np.mean(frames**2, axis=1))
    return np.asarray(20 * np.log10(np.maximum(rms, 1e-12)))


def cue_levels(levels: npt.NDArray[np.float64], start_s: float, end_s: float
               ) -> npt.NDArray[np.float64]:
    """The windows lying wholly inside ``[start_s, end_s)``."""
    first, last = math.ceil(start_s / WINDOW_S), math.floor(end_s / WINDOW_S)
    return levels[first:last]


def gaps_between(cues: list[Cue], duration: float, margin_s: float) -> list[tuple[float, float]]:
    """The stretches with no cue, shrunk by ``margin_s`` at each end (empty ones dropped)."""
    edges = [0.0, *[x for c in cues for x in (c.start_ms / 1000, c.end_ms / 1000)], duration]
    gaps = []
    for a, b in zip(edges[::2], edges[1::2], strict=True):
        if b - a > 2 * margin_s + WINDOW_S:
            gaps.append((a + margin_s, b - margin_s))
    return gaps


def expected_contacts(track: Any) -> list[tuple[float, int, float]]:
    """``(video time, frame, impulse)`` of every collision the track's moving frames show."""
    data = track.data
    fps = float(data["fps"])
    out = []
    for key, run in data["runs"].items():
        # Each frame lists every run it shows (lanes side by side, a run resting while another
        # moves), each with its own physical time.
        moving = [(f["frame"], s["t_phys"]) for f in data["frames"] for s in f["shown"]
                  if s["run"] == key and s["kind"] == "moving"]
        if len(moving) < 2:
            continue
        times = np.array([t for _, t in moving])
        masses = [math.inf if b["mass"] == "inf" else float(b["mass"]) for b in run["bodies"]]
        for event in run["events"]:
            k = int(np.argmin(np.abs(times - event["time"])))
            step = np.diff(times)
            dt = float(step[min(k, len(step) - 1)])
            if abs(times[k] - event["time"]) > dt / 2 + 1e-12:
                continue  # between two segments, or outside the motion shown
            m_i = masses[event["i"]]
            impulse = (abs(m_i * (event["v_i"] - event["u_i"])) if math.isfinite(m_i)
                       else abs(masses[event["j"]] * (event["v_j"] - event["u_j"])))
            frame = int(moving[k][0])
            out.append((frame / fps, frame, impulse))
    return sorted(out)


def click_onsets(samples: npt.NDArray[np.float64], rate: int) -> list[float]:
    """Times (s) where energy above :data:`CLICK_BAND_HZ` starts."""
    from scipy.signal import butter, sosfilt

    sos = butter(8, CLICK_BAND_HZ, btype="highpass", fs=rate, output="sos")
    high = np.abs(sosfilt(sos, samples))
    n = max(1, round(0.002 * rate))
    env = high[: len(high) // n * n].reshape(-1, n).max(axis=1)
    above = 20 * np.log10(np.maximum(env, 1e-12)) > CLICK_ONSET_DBFS
    onsets: list[float] = []
    for index in np.flatnonzero(above & ~np.concatenate([[False], above[:-1]])):
        t = index * n / rate
        if not onsets or t - onsets[-1] > CLICK_MERGE_S:
            onsets.append(t)
    return onsets


def read_cues(path: Path) -> list[Cue]:
    from collision_lessons.pipeline.captions import parse_vtt

    return parse_vtt(path.read_text(encoding="utf-8"))
