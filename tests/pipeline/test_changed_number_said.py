"""A number changed in lessons.toml is written and said as given: the dart of 0.015 kg is
"0.015 kg" in the captions and "zero point zero one five kilograms" in the voice.

In a copy of the repository the dart's mass is changed and the lesson rendered by the real
command, narrated; the captions file and the transcript are read back, and what the voice was
given to say is turned into Piper's own phonemes (espeak-ng, as the voice reads it) and
compared with the phonemes of the number said in words.
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from pipeline_helpers import REPO, copy_tree, run_cli

from collision_lessons.pipeline.narration import DEFAULT_VOICE, resolve_voice
from scenes.speech.voice import Voice, VoiceSettings

pytestmark = pytest.mark.render

LESSON = "dart-and-block"
THIN = "\u2009"


def _phonemes(voice: Voice, text: str) -> str:
    """Piper's phonemes of ``text``, without stress marks (where a stress falls is the
    voice's choice, not a different word)."""
    return re.sub("[ˈˌ]", "", " ".join("".join(s) for s in voice.phonemes(text)))


def test_a_changed_mass_is_written_and_said_as_given(tmp_path: Path) -> None:
    root = copy_tree(REPO, tmp_path / "repo")
    lessons = root / "scenes" / "lessons.toml"
    text = lessons.read_text(encoding="utf-8")
    assert "m = 0.02  # kg, the dart" in text
    lessons.write_text(text.replace("m = 0.02  # kg, the dart", "m = 0.015  # kg, the dart"),
                       encoding="utf-8")
    done = run_cli(root, "render", "--quality", "preview", LESSON)
    assert done.code == 0, done.out + done.err
    folder = root / "media" / "lessons" / LESSON / "preview"
    captions = (folder / f"{LESSON}.srt").read_text(encoding="utf-8")
    assert f"A 0.015{THIN}kg dart flies at +15{THIN}m/s" in captions
    assert "0.0150" not in captions
    said = (folder / f"{LESSON}.transcript.txt").read_text(encoding="utf-8")
    line = next(line for line in said.splitlines() if "dart flies" in line)
    assert line.startswith("A 0.015-kilogram dart flies at plus 15 metres per second")
    voice_files = resolve_voice(DEFAULT_VOICE)
    voice = Voice(VoiceSettings(model=voice_files.model, config=voice_files.config))
    assert _phonemes(voice, "0.015-kilogram dart") == \
        _phonemes(voice, "zero point zero one five-kilogram dart")
    assert _phonemes(voice, line).startswith(
        _phonemes(voice, "A zero point zero one five-kilogram dart flies at plus fifteen"))
