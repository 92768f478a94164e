"""What narration costs: Piper's synthesis speed, and renders with and without the voice.

Part of section 2 (:mod:`benchmarks.render_bench`), in the same copy of the project:

* synthesis: every sentence the lessons say (their transcripts), synthesised by a freshly
  loaded voice with no cache (:class:`scenes.speech.voice.Voice`), one thread as in the render
  workers; the real-time factor is synthesis seconds per second of speech;
* renders: all lessons with ``--no-narration`` (silent videos), narrated with an empty
  speech cache (every sentence synthesised), and narrated again with the cache warm (what a
  re-render of a changed lesson costs), each ``--force --jobs 1``; the ratios are to the
  silent render.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Sequence
from typing import Any

from benchmarks.render_runs import CliRun, ProjectCopy
from benchmarks.report import Section, Table, fmt_ratio, fmt_time

__all__ = ["SAMPLE_SENTENCES", "narration_renders", "run_narration", "synthesis_rtf"]

#: Sentences timed when no lesson has been narrated yet (the tiny preset of the tests).
SAMPLE_SENTENCES = (
    "Ball 1 moves at plus 2.00 metres per second.",
    "So v one equals minus 0.980 u one: close to minus u one, but not equal.",
)
CACHE_ENV = "COLLISION_SPEECH_CACHE"


def synthesis_rtf(sentences: Sequence[str]) -> dict[str, Any]:
    """Load the default voice and synthesise ``sentences`` with no cache: load seconds,
    synthesis seconds, speech seconds and the real-time factor."""
    from collision_lessons.pipeline.narration import DEFAULT_VOICE, resolve_voice
    from scenes.speech.voice import Voice, VoiceSettings

    files = resolve_voice(DEFAULT_VOICE)
    start = time.perf_counter()
    voice = Voice(VoiceSettings(model=files.model, config=files.config))
    load = time.perf_counter() - start
    speech = 0.0
    start = time.perf_counter()
    for sentence in sentences:
        speech += len(voice.synthesize(sentence)) / voice.sample_rate
    seconds = time.perf_counter() - start
    return {"sentences": len(sentences), "load_seconds": load, "synthesis_seconds": seconds,
            "speech_seconds": speech, "rtf": seconds / speech if speech else float("nan")}


def narration_renders(copy: ProjectCopy, quality: str
                      ) -> tuple[dict[str, CliRun], dict[str, dict[str, Any]]]:
    """All lessons at ``quality``: silent, narrated from an empty speech cache, narrated with
    the cache warm (each ``render --force --jobs 1``); and, per lesson, the manifest's figures
    of each run (duration, render seconds, the narrated renders' breakdown)."""
    runs: dict[str, CliRun] = {}
    lessons: dict[str, dict[str, Any]] = {}
    base = ("render", "--quality", quality, "--force", "--jobs", "1")
    with tempfile.TemporaryDirectory(prefix="bench-speech-") as cache:
        saved = copy.extra_env.get(CACHE_ENV)
        copy.extra_env[CACHE_ENV] = cache
        try:
            for label, extra in (("silent", ("--no-narration",)),
                                 ("narrated, empty speech cache", ()),
                                 ("narrated, speech cached", ())):
                runs[label] = copy.cli(*base, *extra)
                for name, e in copy.entries(quality).items():
                    lessons.setdefault(name, {})[label] = {
                        "duration": e["duration"], "render_seconds": e["render_seconds"],
                        "seconds": (e.get("audio") or {}).get("seconds", {})}
        finally:
            if saved is None:
                copy.extra_env.pop(CACHE_ENV, None)
            else:
                copy.extra_env[CACHE_ENV] = saved
    return runs, lessons


def _breakdown(quality: str, lessons: dict[str, dict[str, Any]]) -> Table:
    table = Table(f"Where a narrated render's time goes, per lesson at {quality}",
                  ["lesson", "video silent / narrated", "render silent", "render narrated "
                   "(empty cache)", "synthesis", "sound (mix, AAC)",
                   "render narrated (cached)"])
    cold, warm = "narrated, empty speech cache", "narrated, speech cached"
    for name, runs in sorted(lessons.items()):
        if not {"silent", cold, warm} <= set(runs):
            continue
        parts = runs[cold]["seconds"]
        table.add(name, f"{fmt_time(runs['silent']['duration'])} / "
                        f"{fmt_time(runs[cold]['duration'])}",
                  fmt_time(runs["silent"]["render_seconds"]),
                  fmt_time(runs[cold]["render_seconds"]),
                  fmt_time(parts.get("synthesis", 0.0)),
                  fmt_time(parts.get("sound", 0.0)), fmt_time(runs[warm]["render_seconds"]))
    table.notes.append("From the manifests: the worker's time per lesson, and the parts of a "
                       "narrated render the kit and the sound step record (audio.seconds).")
    return table


def _sentences(copy: ProjectCopy, quality: str) -> list[str]:
    from collision_lessons.pipeline.transcript import read_transcript
    from scenes.speech.spoken import sentences

    found = []
    for path in sorted((copy.media / "lessons").glob(f"*/{quality}/*.transcript.txt")):
        for line in read_transcript(path)[1]:
            found.extend(sentences(line))
    return found


def run_narration(copy: ProjectCopy, quality: str, section: Section) -> dict[str, Any]:
    """The narration tables of section 2 (see the module docstring)."""
    runs, lessons = narration_renders(copy, quality)
    table = Table(f"All lessons at {quality}, with and without narration "
                  "(`render --force --jobs 1`)", ["render", "wall time", "exit",
                                                  "ratio to silent"])
    silent = runs["silent"].seconds
    for label, run in runs.items():
        table.add(label, fmt_time(run.seconds), run.returncode,
                  fmt_ratio(run.seconds / silent) if silent > 0 else "n/a")
    table.notes.append("Narrated renders also synthesise every caption the speech cache "
                       "does not have, mix and normalise the sound and encode it as AAC; "
                       "their videos are longer (the picture waits for the voice).")
    section.tables += [table, _breakdown(quality, lessons)]
    said = _sentences(copy, quality) or list(SAMPLE_SENTENCES)
    figures = synthesis_rtf(said)
    synthesis = Table("Piper synthesis (default voice, one thread, no cache)",
                      ["sentences", "speech", "synthesis", "real-time factor", "voice load"])
    synthesis.add(figures["sentences"], fmt_time(figures["speech_seconds"]),
                  fmt_time(figures["synthesis_seconds"]), f"{figures['rtf']:.3f}",
                  fmt_time(figures["load_seconds"]))
    synthesis.notes.append("Real-time factor: synthesis seconds per second of speech. Voice "
                           "load: reading the model, making its noise deterministic and "
                           "starting onnxruntime (once per worker).")
    section.tables.append(synthesis)
    return {"renders": {k: {"seconds": r.seconds, "returncode": r.returncode}
                        for k, r in runs.items()},
            "lessons": lessons, "synthesis": figures}
