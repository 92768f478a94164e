"""Each lesson renders at -ql (854x480, 15 fps) to an MP4 of the length its own timeline says,
with a timed .srt beside it, and the balls in its frames are where its track says."""

from __future__ import annotations

import itertools
import os
import re
import subprocess
import sys
from pathlib import Path

import av
import numpy as np
import pytest
import srt
from scene_support import Rendered, changed_lessons_file

from scenes.kit.lessons import LESSON_ENV, LESSONS_FILE_ENV, load_lessons

pytestmark = pytest.mark.render

LESSONS = list(load_lessons())
ROOT = Path(__file__).resolve().parents[2]
#: The MP4 holds exactly the frames the scene counted; one frame of slack is the stated bound.
FRAME_TOLERANCE = 1
#: A ball's colour-centroid in a decoded 480p frame within this of its track position (pixels).
CENTROID_TOLERANCE_PX = 1.0
COLOUR_DISTANCE = 60.0


def _frames(mp4: Path) -> tuple[list[np.ndarray], float, tuple[int, int]]:
    with av.open(str(mp4)) as container:
        stream = container.streams.video[0]
        fps = float(stream.average_rate)
        frames = [f.to_ndarray(format="rgb24") for f in container.decode(stream)]
        return frames, fps, (stream.width, stream.height)


@pytest.fixture(scope="module")
def decoded(rendered: dict[str, Rendered]) -> dict[str, tuple[list[np.ndarray], float,
                                                                 tuple[int, int]]]:
    return {name: _frames(r.mp4) for name, r in rendered.items()}


@pytest.mark.parametrize("name", LESSONS)
def test_the_mp4_lasts_as_long_as_the_scenes_own_timeline(
    rendered: dict[str, Rendered], decoded: dict[str, tuple[list[np.ndarray], float,
                                                                tuple[int, int]]], name: str
) -> None:
    frames, fps, size = decoded[name]
    scene = rendered[name].scene
    assert size == (854, 480) and fps == pytest.approx(15.0, rel=1e-3)
    assert abs(len(frames) - scene.frames) <= FRAME_TOLERANCE, (len(frames), scene.frames)
    assert abs(len(frames) / fps - scene.video_duration) <= FRAME_TOLERANCE / fps
    print(f"{name}: {len(frames) / fps:.2f} s, rendered in {rendered[name].seconds:.1f} s")


@pytest.mark.parametrize("name", LESSONS)
def test_an_srt_with_timed_cues_is_written_beside_the_mp4(
    rendered: dict[str, Rendered], name: str
) -> None:
    r = rendered[name]
    cues = list(srt.parse(r.srt.read_text(encoding="utf-8")))
    assert len(cues) >= 5
    made = r.scene.renderer.file_writer.subcaptions
    assert [c.content for c in cues] == [c.content for c in made]
    for a, b in itertools.pairwise(cues):
        assert a.start < a.end <= b.start < b.end
    assert cues[-1].end.total_seconds() <= r.scene.video_duration + 1 / 15
    assert all(c.content.strip() for c in cues)


def _centroid(frame: np.ndarray, colour: str) -> tuple[np.ndarray, int]:
    rgb = np.array([int(colour[i:i + 2], 16) for i in (1, 3, 5)], dtype=float)
    close = np.linalg.norm(frame.astype(float) - rgb, axis=2) < COLOUR_DISTANCE
    ys, xs = np.nonzero(close)
    return np.array([xs.mean(), ys.mean()]) if len(xs) else np.array([np.nan, np.nan]), len(xs)


@pytest.mark.parametrize("name", LESSONS)
def test_each_ball_in_the_video_is_where_the_track_puts_it(
    rendered: dict[str, Rendered], decoded: dict[str, tuple[list[np.ndarray], float,
                                                                tuple[int, int]]], name: str
) -> None:
    frames, fps, _ = decoded[name]
    scene = rendered[name].scene
    checked = 0
    pieces = [(s.video_t0, s.video_t1, s.phys_t0, s.phys_t1, s.run_key)
              for s in scene.track_segments]
    pieces += [(h.video_t0, h.video_t1, h.phys_t, h.phys_t, h.run_key) for h in scene.track_holds]
    for v0, v1, p0, p1, key in pieces:
        for k in sorted({round(v0 * fps) + 1, round((v0 + v1) / 2 * fps), round(v1 * fps) - 1}):
            t_video = k / fps
            if not v0 <= t_video <= v1:
                continue
            phys = p0 + (t_video - v0) * (p1 - p0) / (v1 - v0)
            row = scene.track_runs[key].positions([phys])[0]
            bodies = scene.track_bodies[key]
            for position, body in enumerate(bodies):
                if sum(b.colour == body.colour for b in bodies) > 1:
                    continue
                expected = scene.world_to_pixel(key, position, row[body.index]) - 0.5
                seen, count = _centroid(frames[k], body.colour)
                area = np.pi * (body.radius_scene * 854 / scene.camera.frame_width) ** 2
                assert 0.6 * area <= count <= 1.2 * area, (name, k, body.name, count, area)
                assert np.hypot(*(seen - expected)) <= CENTROID_TOLERANCE_PX, \
                    (name, k, body.name, seen, expected)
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
    # The first animations only (-n): the full render is tested in-process above.
    result = _manim(media, {LESSONS_FILE_ENV: str(lessons), LESSON_ENV: "heavy-on-light-twice-u"},
                    "heavy_on_light_twice_u.py", "HeavyOnLightTwiceU", "-n", "0,3")
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    mp4 = next(media.rglob("HeavyOnLightTwiceU.mp4"))
    captions = mp4.with_suffix(".srt").read_text(encoding="utf-8")
    assert "3.00\u2009kg" in captions and "0.200\u2009kg" in captions  # the changed masses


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
