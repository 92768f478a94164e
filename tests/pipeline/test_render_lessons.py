"""The course's own lessons, rendered at preview quality in a copy of this repository: what the
MOOC gets (checked with PyAV and in headless Chromium), and re-rendering only what changed,
checked against a run-time trace of what each lesson really calls."""

from __future__ import annotations

import json
import os
import tomllib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from browser_helpers import chromium, serve
from pipeline_helpers import REPO, copy_rendered, lessons_to_render, run_cli, run_cli_process

import collision_lessons.track as track_module
from collision_lessons.pipeline.captions import parse_srt, parse_vtt
from collision_lessons.pipeline.deps import ANALYSIS_CACHE, ModuleGraph
from collision_lessons.pipeline.manifest import read_manifest
from collision_lessons.pipeline.project import load_project
from collision_lessons.pipeline.webready import probe, problems
from collision_lessons.track import SCHEMA, check_format
from scenes.kit.lessons import load_lessons

pytestmark = pytest.mark.render

LESSONS = list(tomllib.loads((REPO / "scenes" / "lessons.toml").read_text("utf-8"))["lessons"])


def entry(root: Path, lesson: str) -> dict[str, Any]:
    manifest, _ = read_manifest(root / "media" / "manifest.json")
    return manifest["lessons"][lesson]["preview"]


@pytest.mark.parametrize("lesson", LESSONS)
def test_every_lesson_renders_a_web_ready_video_with_captions_poster_and_track(
        rendered_repo: Path, lesson: str) -> None:
    folder = rendered_repo / "media" / "lessons" / lesson / "preview"
    names = {p.name for p in folder.iterdir()}
    asks = load_lessons(rendered_repo / "scenes" / "lessons.toml")[lesson].question is not None
    assert names == {f"{lesson}{s}" for s in (".mp4", ".srt", ".vtt", ".png", ".track.json",
                                              ".transcript.txt", *[".question.json"] * asks)}
    info = probe(folder / f"{lesson}.mp4")
    assert problems(info) == []
    # Narrated (tests/pipeline/test_narration.py measures the sound).
    assert (info.codec, info.pix_fmt, info.audio, info.faststart) == ("h264", "yuv420p",
                                                                      ("aac",), True)
    assert (info.width, info.height, info.fps) == (854, 480, 15)
    item = entry(rendered_repo, lesson)
    assert item["duration"] == pytest.approx(info.duration)
    assert item["encoded_frames"] == info.frames  # each still picture once
    assert item["frames"] == round(info.duration * 15) > info.frames  # the timeline's frames
    assert item["frame_rate_mode"] == "variable"
    cues = parse_srt((folder / f"{lesson}.srt").read_text(encoding="utf-8"))
    assert len(cues) >= 3
    assert parse_vtt((folder / f"{lesson}.vtt").read_text(encoding="utf-8")) == cues
    assert cues[-1].end_ms <= info.duration * 1000 + 1


@pytest.mark.parametrize("lesson", LESSONS)
def test_every_track_written_is_the_documented_format_with_each_runs_restitution(
        rendered_repo: Path, lesson: str) -> None:
    path = rendered_repo / "media" / "lessons" / lesson / "preview" / f"{lesson}.track.json"
    data = json.loads(path.read_text(encoding="utf-8"))
    check_format(data)  # every key documented in collision_lessons/track.py, and no other
    for key in SCHEMA:
        assert key in (track_module.__doc__ or ""), f"{key} is written but not documented"
    params = load_lessons()[lesson].params
    for run in data["runs"].values():
        assert len(run["restitution"]) == len(run["bodies"]) - 1
    wanted = {want.e for want in params.expected_runs()}
    assert {e for run in data["runs"].values() for e in run["restitution"]} <= wanted | {1.0}


def _x264_settings(data: bytes) -> dict[str, str]:
    """The encoder settings x264 writes into every stream it makes ("options: cabac=1 ...")."""
    start = data.index(b"x264 - core")
    text = data[start:data.index(b"\x00", start)].decode("ascii", "replace")
    return dict(item.split("=", 1) for item in text.split("options: ", 1)[1].split()
                if "=" in item)


@pytest.mark.parametrize("lesson", LESSONS)
def test_every_lesson_is_encoded_with_the_pipelines_x264_preset(
        rendered_repo: Path, lesson: str, tmp_path: Path) -> None:
    import av
    import numpy as np

    from collision_lessons.pipeline.worker import ENCODER_PRESET

    reference = tmp_path / "reference.mp4"  # one frame from x264 at that preset, crf 23
    with av.open(str(reference), mode="w") as container:
        stream = container.add_stream("libx264", rate=15,
                                      options={"crf": "23", "preset": ENCODER_PRESET})
        stream.width, stream.height, stream.pix_fmt = 854, 480, "yuv420p"
        frame = av.VideoFrame.from_ndarray(np.zeros((480, 854, 3), np.uint8), format="rgb24")
        for packet in [*stream.encode(frame), *stream.encode()]:
            container.mux(packet)
    video = rendered_repo / "media" / "lessons" / lesson / "preview" / f"{lesson}.mp4"
    got, expected = _x264_settings(video.read_bytes()), _x264_settings(reference.read_bytes())
    # The fields a speed preset sets (the search effort), and the rate factor.
    for key in ("ref", "subme", "me", "trellis", "rc_lookahead", "crf"):
        assert got[key] == expected[key], (key, got[key], expected[key])


# -- the page in a browser ----------------------------------------------------------------------

@pytest.fixture
def served(rendered_repo: Path) -> Iterator[str]:
    with serve(rendered_repo / "media") as url:
        yield f"{url}/index.html"


_CHECK_EVERY_VIDEO = """async (posterTimes) => {
  const wait = (target, ok, bad) => new Promise((resolve, reject) => {
    target.addEventListener(ok, resolve, {once: true});
    if (bad) target.addEventListener(bad, () => reject(new Error(bad)), {once: true});
  });
  const out = [];
  const videos = [...document.querySelectorAll('video')];
  for (const [index, video] of videos.entries()) {
    if (video.readyState < 1) { const loaded = wait(video, 'loadedmetadata', 'error');
                                video.load(); await loaded; }
    const element = video.querySelector('track');
    element.track.mode = 'hidden';
    if (element.readyState !== 2) await wait(element, 'load', 'error');
    // Play from the poster's frame (one with much drawn), so that a decoded frame is shown.
    const seeked = wait(video, 'seeked');
    video.currentTime = posterTimes[index];
    await seeked;
    video.muted = true;
    await video.play();
    await new Promise(resolve => setTimeout(resolve, 600));
    video.pause();
    const canvas = document.createElement('canvas');
    canvas.width = video.videoWidth; canvas.height = video.videoHeight;
    const context = canvas.getContext('2d', {willReadFrequently: true});
    context.drawImage(video, 0, 0);
    const pixels = context.getImageData(0, 0, canvas.width, canvas.height).data;
    let lit = 0;
    for (let i = 0; i < pixels.length; i += 4) {
      if (pixels[i] + pixels[i + 1] + pixels[i + 2] > 300) lit++;
    }
    out.push({src: video.currentSrc, duration: video.duration, width: video.videoWidth,
              cues: element.track.cues.length, decoded: video.webkitDecodedFrameCount,
              audio: video.webkitAudioDecodedByteCount,
              lit: lit, poster: video.poster, kind: element.kind, lang: element.srclang});
  }
  return out;
}"""


@pytest.mark.browser
def test_the_page_plays_every_video_with_its_captions_in_chromium(rendered_repo: Path,
                                                                  served: str) -> None:
    problems_seen: list[str] = []
    with chromium(problems_seen) as page:
        page.goto(served)
        videos = page.evaluate(_CHECK_EVERY_VIDEO,
                               [entry(rendered_repo, name)["poster_time"] for name in LESSONS])
        can_play = page.evaluate(
            "document.createElement('video').canPlayType('video/mp4; codecs=\"avc1.640028\"')")
    assert can_play == "probably"  # Debian's Chromium decodes H.264
    assert [v["src"].split("/lessons/", 1)[1] for v in videos] == [
        f"{name}/preview/{name}.mp4" for name in LESSONS]
    for name, video in zip(LESSONS, videos, strict=True):
        item = entry(rendered_repo, name)
        assert video["duration"] == pytest.approx(item["duration"], abs=0.1)
        assert video["width"] == 854
        vtt = (rendered_repo / "media" / "lessons" / name / "preview" / f"{name}.vtt")
        assert video["cues"] == len(parse_vtt(vtt.read_text(encoding="utf-8"))) > 0
        assert video["decoded"] > 0 and video["lit"] > 0  # frames really decode and show
        assert video["audio"] > 0  # and so does the narration
        assert video["poster"].endswith(f"/lessons/{name}/preview/{name}.png")
        assert (video["kind"], video["lang"]) == ("captions", "en")
    assert problems_seen == []


# -- only what changed --------------------------------------------------------------------------

def test_a_render_with_nothing_changed_does_no_heavy_work(rendered_repo: Path,
                                                          tmp_path: Path) -> None:
    # Its time is measured by the benchmark (no timing here); what keeps it short is checked:
    # no worker, no Manim or numpy imported, the module analyses read from the cache.
    # A copy: other xdist workers read the shared render while this test writes.
    root = copy_rendered(rendered_repo, tmp_path / "repo")
    run_cli_process(root, "list", "--quality", "preview")  # the cache is written
    cache = root / "media" / ".cache" / ANALYSIS_CACHE
    assert cache.is_file()
    env = {**os.environ, "PYTHONPROFILEIMPORTTIME": "1"}
    result = run_cli_process(root, "render", "--quality", "preview", env=env)
    assert result.returncode == 0, result.stdout + result.stderr
    assert f"nothing to render; {len(LESSONS)} up to date" in result.stdout
    assert "worker" not in result.stdout
    imported = {line.rsplit("|", 1)[1].strip() for line in result.stderr.splitlines()
                if line.startswith("import time:")}
    heavy = {"manim", "numpy", "av", "sympy", "scipy", "collision_core", "cairo"}
    assert "collision_lessons.pipeline.plan" in imported
    assert imported & heavy == set()


Calls = dict[str, dict[str, set[tuple[str, str]]]]


@pytest.fixture(scope="module")
def calls(lesson_calls: Calls) -> Calls:
    """lesson -> {"called": every (module, top-level name) of project code its scene ran,
    "direct": those called from another package (core functions a scene calls itself)}: from
    the session's builds of the lessons, with their calls recorded (tests/call_recorder.py)."""
    return lesson_calls


def test_every_function_a_lesson_calls_is_in_its_depfile(rendered_repo: Path,
                                                         calls: Calls) -> None:
    graph = ModuleGraph(load_project(rendered_repo))
    for lesson in LESSONS:
        roots = [tuple(root) for root in entry(rendered_repo, lesson)["deps"]["roots"]]
        names = graph.closure(roots).names
        called = calls[lesson]["called"]
        missing = sorted((m, n) for m, n in called if n not in names.get(m, []))
        assert missing == [], f"{lesson} calls code its depfile does not list"
        assert any(m.startswith("collision_core") for m, _ in called)


def test_editing_one_lessons_parameters_re_renders_that_lesson_alone(rendered_repo: Path,
                                                                     tmp_path: Path) -> None:
    root = copy_rendered(rendered_repo, tmp_path / "repo")
    lessons = root / "scenes" / "lessons.toml"
    text = lessons.read_text(encoding="utf-8")
    assert "h_rebound = 0.6" in text
    lessons.write_text(text.replace("h_rebound = 0.6", "h_rebound = 0.5"), encoding="utf-8")
    result = run_cli(root, "render", "--quality", "preview", "--dry-run")
    assert f"1 to render: 1 parameters changed; {len(LESSONS) - 1} up to date" in result.out
    assert "render      rebound-height-derivation: parameters changed" in result.out


def test_comments_in_the_core_and_the_theme_re_render_nothing(rendered_repo: Path,
                                                              tmp_path: Path) -> None:
    root = copy_rendered(rendered_repo, tmp_path / "repo")
    theme = root / "scenes" / "kit" / "theme.py"
    for path in [*sorted((root / "collision_core").glob("*.py")), theme]:
        text = path.read_text(encoding="utf-8")
        path.write_text("# A comment changes no video.\n" + text.replace(
            "\n\n\ndef ", "\n\n\n# Nor does this one.\ndef "), encoding="utf-8")
    assert lessons_to_render(root) == set()
