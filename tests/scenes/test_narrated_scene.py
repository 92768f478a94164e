"""A narrated scene (scenes/kit/timeline.py): the picture waits for the voice, one cue per
sentence timed to its speech, a hand-written spoken text wins, and a caption the rule cannot say
stops the lesson where it comes, before a frame of it is drawn."""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

import pytest
from manim import FadeIn, tempconfig
from scene_support import QUIET

from collision_lessons.pipeline.narration import CACHE_ENV, DEFAULT_VOICE, resolve_voice
from scenes.heavy_on_light_twice_u import HeavyOnLightTwiceU
from scenes.kit.lessons import load_lessons
from scenes.kit.params import LessonError
from scenes.kit.timeline import (
    CAPTION_LEAD_S,
    CAPTION_MIN_S,
    NARRATION_PAUSE_S,
    READING_WORDS_PER_SECOND,
)

pytestmark = pytest.mark.render

LESSON = load_lessons()["heavy-on-light-twice-u"]


def narration(tmp_path: Path) -> dict[str, str]:
    voice = resolve_voice(DEFAULT_VOICE)
    cache = os.environ.get(CACHE_ENV, str(tmp_path / "speech"))
    return {"model": str(voice.model), "config": str(voice.config), "cache": cache}


class TwoCaptions(HeavyOnLightTwiceU):
    def construct(self) -> None:
        self.play(FadeIn(self.title_card()), run_time=0.5)
        self.say("So v₁ = +0.980 u₁. Watch again.")
        self.say("x^2 grows", spoken="x squared grows")
        self.finish_caption()


class Narrates(HeavyOnLightTwiceU):
    def construct(self) -> None:
        self.narrate(FadeIn(self.title_card()), caption="Watch again.", run_time=0.5, hold=0.5,
                     poster=True)
        self.played = self.frames


class EndsSpeaking(HeavyOnLightTwiceU):
    def construct(self) -> None:
        self.play(FadeIn(self.title_card()), run_time=0.5)
        self.say("The last words are never cut.")


class Unsayable(HeavyOnLightTwiceU):
    def construct(self) -> None:
        self.play(FadeIn(self.title_card()), run_time=0.5)
        self.fine_caption_ends = self.frames + round(self.say("This caption is fine.")
                                                     * self.frame_rate)
        self.say("But x^2 cannot be said.")


def build(cls: type, tmp_path: Path) -> Any:
    with tempconfig({**QUIET, "quality": "low_quality", "media_dir": str(tmp_path / "media"),
                     "dry_run": True}):
        scene = cls(lesson=LESSON, narration=narration(tmp_path), skip_animations=True)
        scene.render()
    return scene


def test_each_caption_lasts_its_speech_and_a_pause_with_a_cue_per_sentence(
        tmp_path: Path) -> None:
    scene = build(TwoCaptions, tmp_path)
    first, second = scene.soundtrack.lines
    assert [c.spoken for c in first.cues] == ["So v one equals plus 0.98 u one.",
                                              "Watch again."]
    assert [c.shown for c in first.cues] == ["So v₁ = +0.980 u₁.", "Watch again."]
    assert second.spoken == "x squared grows" and second.shown == "x^2 grows"
    fps = scene.frame_rate
    for line in (first, second):
        for cue, speech in zip(line.cues, line.speech, strict=True):
            # The cue is the sentence's speech, to the sample.
            assert cue.end_s - cue.start_s == pytest.approx(len(speech) / line.sample_rate)
    # The second caption starts once the first one's speech and the pause are over, on a frame.
    start = second.cues[0].start_s
    assert start * fps == pytest.approx(round(start * fps))
    assert start >= first.cues[-1].end_s + NARRATION_PAUSE_S - 1e-9
    assert start < first.cues[-1].end_s + NARRATION_PAUSE_S + 1 / fps
    assert scene.video_duration >= second.cues[-1].end_s + NARRATION_PAUSE_S - 1e-9
    assert scene.soundtrack.transcript() == [first.spoken, second.spoken]


def test_narrate_plays_while_the_voice_speaks_then_holds_until_it_is_done_and_a_little_more(
        tmp_path: Path) -> None:
    scene = build(Narrates, tmp_path)
    (line,) = scene.soundtrack.lines
    fps = scene.frame_rate
    # The fade starts with the caption, and the poster is the frame the fade ends on.
    assert line.cues[0].start_s == 0.0
    assert scene.poster_time == pytest.approx(round(0.5 * fps) / fps)
    # The picture holds until the voice and the pause after it are done (whole frames), then
    # half a second more.
    held = math.ceil((line.cues[-1].end_s + NARRATION_PAUSE_S) * fps - 1e-9)
    assert scene.played == held + round(0.5 * fps)
    assert scene.video_duration == pytest.approx(scene.played / fps)


def test_a_scene_ending_on_a_caption_holds_its_last_frame_until_the_voice_is_done(
        tmp_path: Path) -> None:
    scene = build(EndsSpeaking, tmp_path)
    (line,) = scene.soundtrack.lines
    assert scene.video_duration >= line.cues[-1].end_s + NARRATION_PAUSE_S - 1e-9


def test_a_caption_the_rule_cannot_say_fails_the_lesson_there_naming_it_and_writes_no_video(
        tmp_path: Path) -> None:
    with tempconfig({**QUIET, "quality": "low_quality", "media_dir": str(tmp_path / "media")}):
        scene = Unsayable(lesson=LESSON, narration=narration(tmp_path))
        with pytest.raises(LessonError) as caught:
            scene.render()
    message = str(caught.value)
    assert "lesson 'heavy-on-light-twice-u'" in message
    assert "'But x^2 cannot be said.'" in message and "'^'" in message
    # It stopped at that caption, once the caption before it was over: no frame of its own.
    assert scene.frames == scene.fine_caption_ends > 0
    assert not list((tmp_path / "media").rglob(f"{type(scene).__name__}.mp4"))


def test_without_narration_captions_keep_todays_reading_pace_and_no_sound(
        tmp_path: Path) -> None:
    with tempconfig({**QUIET, "quality": "low_quality", "media_dir": str(tmp_path / "media"),
                     "dry_run": True}):
        scene = TwoCaptions(lesson=LESSON, skip_animations=True)
        scene.render()
    assert scene.narrator is None and scene.soundtrack is None
    fps = scene.frame_rate
    first = max(CAPTION_MIN_S, CAPTION_LEAD_S + 7 / READING_WORDS_PER_SECOND)
    second = max(CAPTION_MIN_S, CAPTION_LEAD_S + 3 / READING_WORDS_PER_SECOND)
    title = round(0.5 * fps)
    assert scene.frames == title + round(first * fps) + round(second * fps)
