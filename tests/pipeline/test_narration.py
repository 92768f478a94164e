"""Every lesson, rendered narrated at preview quality by the real command (``rendered_repo``):
what its sound measures, since nobody can listen here. An AAC track as long as the video;
speech inside every caption cue and silence between them; loudness at -16 LUFS within the
design's 0.2 LU (collision_lessons/pipeline/audio.py) with the true peak under -1 dBTP; a click
within one frame of every collision of the frame track; Piper's phonemes of every spoken line
free of symbol names; and the narration as a render input."""

from __future__ import annotations

import json
import math
import tomllib
from pathlib import Path
from typing import Any

import av
import numpy as np
import pytest
from audio_checks import (
    WINDOW_S,
    click_onsets,
    cue_levels,
    expected_contacts,
    gaps_between,
    read_cues,
    window_levels,
)
from pipeline_helpers import REPO, copy_rendered, run_cli

from collision_lessons.pipeline.audio import (
    LOUDNESS_TOLERANCE_LU,
    MAX_TRUE_PEAK_DBTP,
    TARGET_LUFS,
    decode_audio,
    measure,
)
from collision_lessons.pipeline.manifest import read_manifest
from collision_lessons.pipeline.transcript import read_transcript
from collision_lessons.track import read_track
from scenes.speech.soundtrack import CLICK_MIN_GAIN

pytestmark = pytest.mark.render

LESSONS = list(tomllib.loads((REPO / "scenes" / "lessons.toml").read_text("utf-8"))["lessons"])
#: Speech: inside a cue, most 20 ms windows are above this (dBFS); between cues every window is
#: below SILENCE_DBFS (the voice's own pauses are quieter than -40 dBFS but not digital silence).
SPEECH_DBFS = -40.0
SPEECH_SHARE = 0.5
SILENCE_DBFS = -60.0
#: Windows this close to a cue's edges, or after a click, are not judged.
EDGE_S = 0.05
CLICK_RING_S = 0.08
#: A click this loud (of the lesson's loudest) must be found; quieter ones may hide in speech.
AUDIBLE_CLICK_GAIN = 0.3
#: Words Piper says for symbols it is handed as they are.
SYMBOL_NAMES = ("slash", "arrow", "caret", "backslash", "underscore", "asterisk", "bracket",
                "parenthesis", "subscript", "superscript", "tilde", "approximately")


def folder(root: Path, lesson: str) -> Path:
    return root / "media" / "lessons" / lesson / "preview"


def entry(root: Path, lesson: str) -> dict[str, Any]:
    manifest, _ = read_manifest(root / "media" / "manifest.json")
    return manifest["lessons"][lesson]["preview"]


@pytest.fixture(scope="module")
def sound(rendered_repo: Path) -> dict[str, tuple[np.ndarray, int]]:
    return {lesson: decode_audio(folder(rendered_repo, lesson) / f"{lesson}.mp4")
            for lesson in LESSONS}


@pytest.fixture(scope="module")
def measured(rendered_repo: Path) -> dict[str, dict[str, float]]:
    """Each lesson's decoded sound measured once (loudness, true peak, duration)."""
    return {lesson: measure(folder(rendered_repo, lesson) / f"{lesson}.mp4") for lesson in LESSONS}


@pytest.mark.parametrize("lesson", LESSONS)
def test_the_mp4_carries_aac_at_48_khz_as_long_as_the_video(
        rendered_repo: Path, measured: dict[str, dict[str, float]], lesson: str) -> None:
    path = folder(rendered_repo, lesson) / f"{lesson}.mp4"
    with av.open(str(path)) as container:
        (video,), (audio,) = container.streams.video, container.streams.audio
        video_s = float(video.duration * video.time_base)
        audio_s = float(audio.duration * audio.time_base)
        assert (audio.codec_context.name, audio.codec_context.sample_rate) == ("aac", 48_000)
        assert audio.codec_context.channels in (1, 2)
        assert float(audio.start_time * audio.time_base) == pytest.approx(0.0, abs=1e-3)
    fps = entry(rendered_repo, lesson)["fps"]
    assert abs(audio_s - video_s) <= 1 / fps
    assert abs(measured[lesson]["duration"] - video_s) <= 1 / fps


@pytest.mark.parametrize("lesson", LESSONS)
def test_inside_every_cue_there_is_speech_and_between_cues_silence(
        rendered_repo: Path, sound: dict[str, tuple[np.ndarray, int]], lesson: str) -> None:
    samples, rate = sound[lesson]
    levels = window_levels(samples, rate)
    cues = read_cues(folder(rendered_repo, lesson) / f"{lesson}.vtt")
    assert len(cues) >= 5
    for cue in cues:
        inside = cue_levels(levels, cue.start_ms / 1000 + EDGE_S, cue.end_ms / 1000 - EDGE_S)
        assert len(inside) and np.mean(inside > SPEECH_DBFS) >= SPEECH_SHARE, cue.text
    # Collisions click between cues too: their frames (from the track) are not judged.
    track = read_track(folder(rendered_repo, lesson) / f"{lesson}.track.json")
    clicks = [t for t, _, _ in expected_contacts(track)]
    for a, b in gaps_between(cues, len(samples) / rate, EDGE_S):
        first = math.ceil(a / WINDOW_S)
        quiet = [lv for k, lv in enumerate(cue_levels(levels, a, b))
                 if not any(-WINDOW_S <= (first + k) * WINDOW_S - t < CLICK_RING_S
                            for t in clicks)]
        assert max(quiet, default=-300.0) < SILENCE_DBFS, (lesson, a, b)


@pytest.mark.parametrize("lesson", LESSONS)
def test_loudness_is_minus_16_lufs_within_0_2_lu_with_the_true_peak_under_minus_1_dbtp(
        rendered_repo: Path, measured: dict[str, dict[str, float]], lesson: str) -> None:
    """The decoded sound of the published file, as a player plays it, held to the design's
    figures (audio.py: TARGET_LUFS, LOUDNESS_TOLERANCE_LU, MAX_TRUE_PEAK_DBTP)."""
    figures = measured[lesson]
    loudness = figures["loudness_lufs"]
    assert abs(loudness - TARGET_LUFS) <= LOUDNESS_TOLERANCE_LU, (
        f"{lesson}: {loudness:.3f} LUFS, {loudness - TARGET_LUFS:+.3f} LU from {TARGET_LUFS}")
    assert figures["true_peak_dbtp"] < MAX_TRUE_PEAK_DBTP
    # The manifest records the same measurement, to two decimals.
    recorded = entry(rendered_repo, lesson)["audio"]
    assert recorded["loudness_lufs"] == round(loudness, 2)
    assert recorded["true_peak_dbtp"] == round(figures["true_peak_dbtp"], 2)


@pytest.mark.parametrize("lesson", LESSONS)
def test_each_collision_click_lies_within_one_frame_of_its_contact_in_the_track(
        rendered_repo: Path, sound: dict[str, tuple[np.ndarray, int]], lesson: str) -> None:
    samples, rate = sound[lesson]
    track = read_track(folder(rendered_repo, lesson) / f"{lesson}.track.json")
    contacts = expected_contacts(track)
    assert contacts, "every lesson shows a collision"
    fps = track.fps
    onsets = click_onsets(samples, rate)
    # Contacts in one frame (lanes side by side, a stack landing) make one click of their
    # summed impulse, as the kit mixes them.
    per_frame: dict[float, float] = {}
    for t, _, impulse in contacts:
        per_frame[t] = per_frame.get(t, 0.0) + impulse
    strongest = max(per_frame.values())
    # The kit's law: louder with the square root of the impulse, never below a tenth.
    audible = [t for t, impulse in per_frame.items()
               if max(CLICK_MIN_GAIN, math.sqrt(impulse / strongest)) >= AUDIBLE_CLICK_GAIN]
    for t in audible:
        assert any(abs(onset - t) <= 1 / fps for onset in onsets), (lesson, t, onsets)
    # And nothing clicks where there is no contact.
    times = [t for t, _, _ in contacts]
    for onset in onsets:
        assert any(abs(onset - t) <= 1 / fps for t in times), (lesson, onset)
    # Every collision shown is heard: one click per frame that shows a contact.
    assert entry(rendered_repo, lesson)["audio"]["clicks"] == len(per_frame)


@pytest.fixture(scope="module")
def espeak() -> Any:
    from piper.phonemize_espeak import ESPEAK_DATA_DIR, EspeakPhonemizer

    return EspeakPhonemizer(ESPEAK_DATA_DIR)


def _phonemes(espeak: Any, text: str) -> str:
    sentences = espeak.phonemize("en-us", text)
    # Stress and length marks do not change which word it is.
    return " ".join("".join(s) for s in sentences).translate(str.maketrans("", "", "ˈˌː"))


def test_every_spoken_line_of_every_lesson_names_no_symbol_in_pipers_phonemes(
        rendered_repo: Path, espeak: Any) -> None:
    forbidden = {name: _phonemes(espeak, name).strip(" .") for name in SYMBOL_NAMES}
    lines = 0
    for lesson in LESSONS:
        _, spoken = read_transcript(folder(rendered_repo, lesson) /
                                    f"{lesson}.transcript.txt")
        assert spoken, lesson
        for line in spoken:
            phonemes = _phonemes(espeak, line)
            said = [name for name, ph in forbidden.items() if ph in phonemes]
            assert not said, (lesson, line, said)
            assert line.isascii() and "/" not in line, (lesson, line)
            lines += 1
    assert lines >= 4 * len(LESSONS)


@pytest.mark.parametrize("lesson", LESSONS)
def test_the_transcript_says_each_caption_in_order_and_the_manifest_and_page_say_sound(
        rendered_repo: Path, lesson: str) -> None:
    here = folder(rendered_repo, lesson)
    title, spoken = read_transcript(here / f"{lesson}.transcript.txt")
    item = entry(rendered_repo, lesson)
    assert title == item["title"]
    assert item["audio"]["lines"] == len(spoken)
    assert item["audio"]["cues"] == len(read_cues(here / f"{lesson}.vtt"))
    assert item["video"]["audio"] == ["aac"]
    assert item["files"]["transcript.txt"].endswith(f"{lesson}.transcript.txt")
    page = (rendered_repo / "media" / "index.html").read_text(encoding="utf-8")
    article = page.split(f'<article id="{lesson}">')[1].split("</article>")[0]
    assert "narrated, with sound" in article and f"{lesson}.transcript.txt" in article


def _plan(root: Path, *args: str) -> str:
    result = run_cli(root, "render", "--quality", "preview", "--dry-run", *args)
    assert result.code == 0, result.out + result.err
    return result.out


def test_a_changed_caption_re_renders_its_lesson_only(rendered_repo: Path,
                                                      tmp_path: Path) -> None:
    root = copy_rendered(rendered_repo, tmp_path / "repo")
    scene = root / "scenes" / "heavy_on_light_twice_u.py"
    text = scene.read_text(encoding="utf-8")
    assert '"Watch both balls after they touch."' in text
    scene.write_text(text.replace('"Watch both balls after they touch."',
                                  '"Watch both balls once they touch."'), encoding="utf-8")
    out = _plan(root)
    assert f"1 to render: 1 scene code changed; {len(LESSONS) - 1} up to date" in out
    assert "render      heavy-on-light-twice-u: scene code changed" in out


def test_the_voice_and_narration_are_inputs_of_every_lesson(rendered_repo: Path,
                                                            tmp_path: Path) -> None:
    root = copy_rendered(rendered_repo, tmp_path / "repo")
    n = len(LESSONS)
    assert "nothing to render" in _plan(root)
    assert f"{n} to render: {n} narration changed" in _plan(root, "--no-narration")
    # Another voice file (here the same model, one byte longer) is another input.
    voice = json.loads((root / "media" / "manifest.json").read_text("utf-8"))["lessons"][
        LESSONS[0]]["preview"]["audio"]["voice_files"]
    model = next(Path(p) for p in voice if p.endswith(".onnx"))
    other = tmp_path / "other.onnx"
    other.write_bytes(model.read_bytes() + b"\0")
    (tmp_path / "other.onnx.json").write_bytes(Path(f"{model}.json").read_bytes())
    assert f"{n} to render: {n} narration changed" in _plan(root, "--voice", str(other))


def test_a_missing_voice_stops_the_render_before_any_work_with_the_fix(
        rendered_repo: Path, tmp_path: Path) -> None:
    root = copy_rendered(rendered_repo, tmp_path / "repo")
    result = run_cli(root, "render", "--quality", "preview", "--force", "--voice",
                     str(tmp_path / "nowhere.onnx"))
    assert result.code == 2
    assert "voice file" in result.err and "nowhere.onnx does not exist" in result.err
    assert "--no-narration" in result.err or "--voice" in result.err
    result = run_cli(root, "render", "--quality", "preview", "--force", "--voice",
                     "no_such_voice_package")
    assert result.code == 2
    assert "neither an .onnx file nor an installed Python package" in result.err
    assert "install the package 'no_such_voice_package'" in result.err
