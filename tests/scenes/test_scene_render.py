"""Each lesson renders at preview quality (854x480, 15 fps) to an MP4 of the length its own
timeline says, with a timed .srt beside it, and the balls in its frames are where its track
says. The renders are the session's render of the repository by the real command
(``rendered_repo``); the frame track holds what the scene counted and drew."""

from __future__ import annotations

import itertools
import json
import os
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import av
import numpy as np
import pytest
import srt
from scene_support import changed_lessons_file

from collision_lessons.verify.detect import iter_frames
from scenes.kit.lessons import LESSON_ENV, LESSONS_FILE_ENV, load_lessons

pytestmark = pytest.mark.render

LESSONS = list(load_lessons())
ROOT = Path(__file__).resolve().parents[2]
#: The MP4 holds exactly the frames the scene counted; one frame of slack is the stated bound.
FRAME_TOLERANCE = 1
#: A ball's colour-centroid in a decoded 480p frame within this of its track position (pixels).
CENTROID_TOLERANCE_PX = 1.0
COLOUR_DISTANCE = 60.0


def _outputs(root: Path, name: str) -> tuple[Path, dict[str, Any]]:
    folder = root / "media" / "lessons" / name / "preview"
    track = json.loads((folder / f"{name}.track.json").read_text(encoding="utf-8"))
    return folder, track


def _frames(mp4: Path) -> tuple[list[np.ndarray], float, tuple[int, int]]:
    """The picture a player shows at every frame instant k / fps (a still picture, encoded once,
    is shown at every frame of its hold)."""
    with av.open(str(mp4)) as container:
        stream = container.streams.video[0]
        fps = float(stream.guessed_rate)
        size = (stream.width, stream.height)
    frames = [image for _, _, image in iter_frames(mp4, fps=fps)]
    return frames, fps, size


@pytest.fixture(scope="module")
def decoded(rendered_repo: Path) -> dict[str, tuple[list[np.ndarray], float, tuple[int, int]]]:
    return {name: _frames(_outputs(rendered_repo, name)[0] / f"{name}.mp4") for name in LESSONS}


@pytest.mark.parametrize("name", LESSONS)
def test_the_mp4_lasts_as_long_as_the_scenes_own_timeline(
    rendered_repo: Path, decoded: dict[str, tuple[list[np.ndarray], float, tuple[int, int]]],
    name: str
) -> None:
    frames, fps, size = decoded[name]
    _, track = _outputs(rendered_repo, name)
    assert size == (854, 480) and fps == pytest.approx(15.0, rel=1e-3)
    counted = track["n_frames"]  # the scene's own frame count
    assert abs(len(frames) - counted) <= FRAME_TOLERANCE, (len(frames), counted)
    assert abs(len(frames) / fps - counted / track["fps"]) <= FRAME_TOLERANCE / fps


@pytest.mark.parametrize("name", LESSONS)
def test_an_srt_with_timed_cues_is_written_beside_the_mp4(rendered_repo: Path, name: str
                                                          ) -> None:
    folder, track = _outputs(rendered_repo, name)
    cues = list(srt.parse((folder / f"{name}.srt").read_text(encoding="utf-8")))
    assert len(cues) >= 5
    for a, b in itertools.pairwise(cues):
        assert a.start < a.end <= b.start < b.end
    assert cues[-1].end.total_seconds() <= track["n_frames"] / track["fps"] + 1 / 15
    assert all(c.content.strip() for c in cues)


def _centroid(frame: np.ndarray, colour: str, region: list[float]) -> tuple[np.ndarray, int]:
    """Centroid (pixel indices) and count of the pixels near ``colour`` inside ``region``."""
    rgb = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)], dtype=float)
    c0, r0 = max(int(region[0]), 0), max(int(region[1]), 0)
    part = frame[r0:int(np.ceil(region[3])), c0:int(np.ceil(region[2]))]
    close = np.linalg.norm(part.astype(float) - rgb, axis=2) < COLOUR_DISTANCE
    ys, xs = np.nonzero(close)
    if not len(xs):
        return np.array([np.nan, np.nan]), 0
    return np.array([xs.mean() + c0, ys.mean() + r0]), len(xs)


def _area(body: dict[str, Any]) -> float:
    """Drawn area in pixels of a tracked body: a disc, or a block (its coloured faces: a
    bumper beyond them is not of its colour)."""
    if body["shape"] == "block":
        return 4.0 * (body["radius_px"] - body["bumper_px"]) * body["across_px"]
    return float(np.pi * body["radius_px"] ** 2)


@pytest.mark.parametrize("name", LESSONS)
def test_each_ball_in_the_video_is_where_the_track_puts_it(
    rendered_repo: Path, decoded: dict[str, tuple[list[np.ndarray], float, tuple[int, int]]],
    name: str
) -> None:
    frames, _, _ = decoded[name]
    _, track = _outputs(rendered_repo, name)
    # The first, middle and last frame of every piece of motion and of every rest, per run.
    pieces: dict[tuple[str, int], list[tuple[int, dict[str, Any]]]] = {}
    open_piece: dict[str, tuple[int, str, tuple[str, int]]] = {}
    for frame in track["frames"]:
        for entry in frame["shown"]:
            run, k = entry["run"], frame["frame"]
            current = open_piece.get(run)
            if current is None or current[:2] != (k - 1, entry["kind"]):
                piece = (run, len(pieces))
            else:
                piece = current[2]
            pieces.setdefault(piece, []).append((k, entry))
            open_piece[run] = (k, entry["kind"], piece)
    checked = 0
    for (run, _), run_frames in pieces.items():
        meta = {b["name"]: b for b in track["bodies"][run]}
        region = track["regions"][run]
        for k, entry in {f: e for f, e in (run_frames[0], run_frames[len(run_frames) // 2],
                                           run_frames[-1])}.items():
            for body in entry["bodies"]:
                seen, n = _centroid(frames[k], body["colour"], region)
                area = _area(meta[body["name"]])
                assert 0.6 * area <= n <= 1.2 * area, (name, k, body, n)
                expected = np.array([body["px"], body["py"]]) - 0.5
                assert np.hypot(*(seen - expected)) <= CENTROID_TOLERANCE_PX, \
                    (name, k, body["name"], seen, expected)
                checked += 1
    assert checked >= 6


def _manim(media: Path, env: dict[str, str], scene_file: str, scene: str, *extra: str) \
        -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "manim", "render", "-ql", "--media_dir", str(media),
         "--progress_bar", "none", *extra, str(ROOT / "scenes" / scene_file), scene],
        cwd=media.parent, env={**os.environ, **env}, capture_output=True, text=True,
        check=False, timeout=600,
    )


def test_plain_manim_renders_the_lesson_named_by_the_environment(tmp_path: Path) -> None:
    lessons = changed_lessons_file(tmp_path)
    media = tmp_path / "media"
    # The first animations only (-n): the full render is the pipeline's, above.
    result = _manim(media, {LESSONS_FILE_ENV: str(lessons), LESSON_ENV: "heavy-on-light-twice-u"},
                    "heavy_on_light_twice_u.py", "HeavyOnLightTwiceU", "-n", "0,3")
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    mp4 = next(media.rglob("HeavyOnLightTwiceU.mp4"))
    captions = mp4.with_suffix(".srt").read_text(encoding="utf-8")
    assert "3\u2009kg" in captions and "0.2\u2009kg" in captions  # the changed masses, as given


def test_plain_manim_refuses_a_bad_lesson_before_drawing_a_frame(tmp_path: Path) -> None:
    bad = tmp_path / "lessons.toml"
    bad.write_text('[lessons.heavy-on-light-twice-u]\nscene = "HeavyOnLightTwiceU"\n'
                   'title = "T"\ndescription = "D"\n[lessons.heavy-on-light-twice-u.params]\n'
                   "m1 = 10.0\nm2 = 0.1\nm_1 = 2.0\n", encoding="utf-8")
    media = tmp_path / "media"
    result = _manim(media, {LESSONS_FILE_ENV: str(bad)}, "heavy_on_light_twice_u.py",
                    "HeavyOnLightTwiceU")
    assert result.returncode != 0
    output = re.sub(r"\s+", " ", result.stdout + result.stderr)
    assert "lesson 'heavy-on-light-twice-u' / scene HeavyOnLightTwiceU: unknown parameter " \
           "'m_1' (did you mean 'm1'?)" in output
    assert not list(media.rglob("*.mp4")) and not list(media.rglob("*.png"))
