"""Variable-frame-rate lessons in a browser: headless Chromium plays them to their full length,
shows while playing the picture the constant-rate render shows at that time, and keeps the
captions on the pictures they belong to.

Pictures are sampled during playback (a seek while paused repaints nothing in headless
Chromium): at every frame the player presents (``requestVideoFrameCallback``, with the
frame's own media time) and every 100 ms (``currentTime``, so the stills are sampled while
they are held; each such picture is compared around the frame presented last, the clock the
picture itself keeps, since currentTime can drift more than a few frames from the picture on a
loaded machine). A short scripted video, written through both encoders as a render writes
them, is played both ways; a real lesson (the suite's render) is played over its end.
"""

from __future__ import annotations

import base64
import contextlib
import io
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from browser_helpers import chromium, serve
from manim.scene.video_segment_encoder import VideoSegmentEncoder
from PIL import Image
from video_helpers import Script, encode, spec

from collision_lessons.pipeline.captions import parse_vtt
from collision_lessons.pipeline.encoder import HoldingSegmentEncoder
from collision_lessons.pipeline.webready import probe
from collision_lessons.verify.detect import iter_frames

pytestmark = [pytest.mark.browser, pytest.mark.render]

W, H, FPS = 320, 180, 30
#: (what the caption says, frames, moving): holds and motion, as a lesson alternates them.
PARTS = (("A ball at rest.", 30, False), ("It moves.", 15, True),
         ("At rest again.", 30, False), ("And once more.", 10, True), ("The end.", 45, False))
FRAMES = sum(n for _, n, _ in PARTS)
#: How late (s) a player may show the cues of a time: the HTML spec's "time marches on" runs at
#: least every 250 ms while a video plays, later when the browser waits for a core (0.30 s seen
#: once, the suite's renders on both cores beside it); and how early (currentTime read before
#: the change). Cue times to the frame are checked against the scene's own timeline
#: (tests/scenes/test_narrated_scene.py, test_scene_render.py); this test finds a timeline the
#: browser reads differently from the file.
CUE_LAG_S, CUE_LEAD_S = 0.5, 0.1
#: Mean absolute difference (0-255) a sample may have from the constant-rate picture: the
#: browser's YUV -> RGB conversion against PyAV's, and the codec's noise.
SAME = 6.0


def picture(k: int) -> np.ndarray:
    """Frame ``k`` of the script: a square at a place and a bar of a colour that say which."""
    image = np.zeros((H, W, 4), dtype=np.uint8)
    image[..., :3] = (30, 34, 40)
    image[..., 3] = 255
    x = 8 + 2 * k
    image[70:110, x:x + 40, :3] = (90, 200, 220)
    image[0:24, :, :3] = (40 + (7 * k) % 200, 120, 200 - (5 * k) % 150)
    return image


def script() -> Script:
    out: Script = []
    start = 0
    for _, n, moving in PARTS:
        if moving:
            out += [(picture(start + i), 1) for i in range(n)]
        else:
            out.append((picture(start), n))  # a still: the picture it started with, held
        start += n
    return out


def cues() -> list[tuple[float, float, str]]:
    out, start = [], 0
    for text, n, _ in PARTS:
        out.append((start / FPS, (start + n) / FPS, text))
        start += n
    return out


def vtt_time(seconds: float) -> str:
    ms = round(seconds * 1000)
    return f"00:{ms // 60000:02d}:{ms // 1000 % 60:02d}.{ms % 1000:03d}"


_PLAY = """async ([src, vtt, seekTo]) => {
  const video = document.createElement('video');
  video.muted = true; video.preload = 'auto'; video.crossOrigin = 'anonymous';
  const element = document.createElement('track');
  element.kind = 'captions'; element.srclang = 'en'; element.src = vtt; element.default = true;
  video.appendChild(element);
  video.src = src;
  document.body.appendChild(video);
  await new Promise((ok, bad) => { video.addEventListener('loadeddata', ok, {once: true});
                                   video.addEventListener('error', () => bad(new Error('error')),
                                                          {once: true}); });
  element.track.mode = 'hidden';
  if (element.readyState !== 2) await new Promise(ok => element.addEventListener('load', ok,
                                                                                 {once: true}));
  const canvas = document.createElement('canvas');
  canvas.width = video.videoWidth; canvas.height = video.videoHeight;
  const context = canvas.getContext('2d', {willReadFrequently: true});
  const samples = [];
  const cue = () => [...element.track.activeCues].map(c => c.text).join(' | ');
  let presented = null;  // the media time of the last frame presented
  const grab = (kind, time) => {
    context.drawImage(video, 0, 0);
    samples.push({kind, time, presented, cue: cue(), png: canvas.toDataURL('image/png')});
  };
  const onFrame = (now, meta) => { presented = meta.mediaTime; grab('frame', meta.mediaTime);
                                   video.requestVideoFrameCallback(onFrame); };
  const ended = new Promise(ok => video.addEventListener('ended', ok, {once: true}));
  await video.play();
  if (seekTo > 0) {  // while playing: a paused seek would repaint nothing
    const seeked = new Promise(ok => video.addEventListener('seeked', ok, {once: true}));
    video.currentTime = seekTo;
    await seeked;
  }
  video.requestVideoFrameCallback(onFrame);
  const timer = setInterval(() => { if (!video.paused && !video.seeking)
                                      grab('tick', video.currentTime); }, 100);
  await ended;
  clearInterval(timer);
  return {duration: video.duration, currentTime: video.currentTime, samples,
          decoded: video.webkitDecodedFrameCount, dropped: video.webkitDroppedFrameCount};
}"""


def rgb(sample: dict[str, Any]) -> np.ndarray:
    data = base64.b64decode(sample["png"].split(",", 1)[1])
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"))


def difference(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.abs(a.astype(np.int16) - b.astype(np.int16)).mean())


class Browser:
    """One page of headless Chromium for the module (starting one costs seconds); what went
    wrong on it is in ``problems``."""

    def __init__(self, page: Any, problems: list[str]) -> None:
        self.page, self.problems, self.url = page, problems, ""

    @contextlib.contextmanager
    def on(self, folder: Path) -> Iterator[Browser]:
        """The page on ``folder``, served for the block."""
        with serve(folder) as url:
            self.url = url
            self.page.goto(f"{url}/index.html")
            yield self

    def play(self, video: str, vtt: str, seek_to: float = 0.0) -> dict[str, Any]:
        played: dict[str, Any] = self.page.evaluate(
            _PLAY, [f"{self.url}/{video}", f"{self.url}/{vtt}", seek_to])
        assert self.problems == []
        return played


@pytest.fixture(scope="module")
def browser() -> Iterator[Browser]:
    problems: list[str] = []
    with chromium(problems) as page:
        yield Browser(page, problems)


@pytest.fixture(scope="module")
def scripted(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("playback")
    for name, cls in (("constant", VideoSegmentEncoder), ("variable", HoldingSegmentEncoder)):
        encode(script(), cls, folder / "work" / name, spec(W, H, FPS)).replace(
            folder / f"{name}.mp4")
    lines = ["WEBVTT", ""]
    for k, (start, end, text) in enumerate(cues(), 1):
        lines += [str(k), f"{vtt_time(start)} --> {vtt_time(end)}", text, ""]
    (folder / "captions.vtt").write_text("\n".join(lines), encoding="utf-8")
    (folder / "index.html").write_text(
        '<!doctype html><title>t</title><link rel="icon" href="data:,">', encoding="utf-8")
    return folder


def reference_frames(video: Path) -> Iterator[np.ndarray]:
    for _, _, image in iter_frames(video, fps=FPS):
        yield image


@pytest.mark.parametrize("name", ["variable", "constant"])
def test_the_video_plays_to_its_end_showing_the_constant_rate_pictures_in_time(
        scripted: Path, browser: Browser, name: str) -> None:
    # The stills once each, the last again on the last frame.
    assert probe(scripted / "variable.mp4").frames == 3 + 15 + 10 + 1
    expected = list(reference_frames(scripted / "constant.mp4"))
    assert len(expected) == FRAMES
    with browser.on(scripted):
        played = browser.play(f"{name}.mp4", "captions.vtt")
    assert played["duration"] == pytest.approx(FRAMES / FPS, abs=1e-3)
    assert played["currentTime"] == pytest.approx(FRAMES / FPS, abs=1e-3)
    frames = [s for s in played["samples"] if s["kind"] == "frame"]
    ticks = [s for s in played["samples"] if s["kind"] == "tick"]
    assert len(frames) >= 10 and len(ticks) >= 0.7 * FRAMES / FPS / 0.1
    for sample in frames:
        # The frame the player presents, at its own media time: exactly the picture there.
        k = min(round(sample["time"] * FPS), FRAMES - 1)
        assert difference(rgb(sample), expected[k]) < SAME, (name, sample["time"])
    boundaries = [start for start, _, _ in cues()][1:]
    for sample in ticks:
        # The picture drawn is the frame presented last (or one presented since): three frames
        # of slack either way around it. On a loaded machine currentTime can be further from
        # the picture than that; before the first frame is presented, it is all there is.
        t, image = sample["time"], rgb(sample)
        # (A frame's media time is its start; currentTime lies inside the frame shown.)
        k = min(math.floor(t * FPS) if sample["presented"] is None
                else round(sample["presented"] * FPS), FRAMES - 1)
        near = [difference(image, expected[j])
                for j in range(max(0, k - 3), min(FRAMES, k + 4))]
        assert min(near) < SAME, (name, t, near)
        # The player updates its active cues when "time marches on" (at most CUE_LAG_S late
        # while playing), and currentTime may be read a little before the cues change: what
        # is shown must be cues active within that window.
        shown = set(sample["cue"].split(" | ")) if sample["cue"] else set()
        allowed = {text for start, end, text in cues()
                   if start <= t + CUE_LEAD_S and end > t - CUE_LAG_S}
        assert shown and shown <= allowed, (name, t, shown, allowed)
        if all(abs(t - b) > CUE_LAG_S for b in boundaries):
            assert shown == {next(text for start, end, text in cues() if start <= t < end)}
    # Every still was on screen while it was held (sampled by the ticks inside it).
    for start, end, text in cues():
        if end - start >= 0.5:
            assert any(start < s["time"] < end for s in ticks), text


_SEEK = """async ([src, t]) => {
  const video = document.createElement('video');
  video.muted = true; video.src = src;
  document.body.appendChild(video);
  await new Promise(ok => video.addEventListener('loadeddata', ok, {once: true}));
  await video.play();
  await new Promise(ok => setTimeout(ok, 200));
  const seeked = new Promise(ok => video.addEventListener('seeked', ok, {once: true}));
  video.currentTime = t;
  await seeked;
  const landed = video.currentTime, started = performance.now();
  if (!video.ended) await new Promise(ok => video.addEventListener('ended', ok, {once: true}));
  return {landed, played: (performance.now() - started) / 1000, duration: video.duration};
}"""


@pytest.mark.parametrize("name", ["variable", "constant"])
def test_a_seek_into_the_last_still_plays_the_rest_of_it(scripted: Path, browser: Browser,
                                                         name: str) -> None:
    # Found with the first VFR renders: the final still, encoded once, was skipped to the end.
    end = FRAMES / FPS
    target = end - 0.5 * PARTS[-1][1] / FPS
    with browser.on(scripted):
        got = browser.page.evaluate(_SEEK, [f"{browser.url}/{name}.mp4", target])
    assert browser.problems == []
    assert got["landed"] == pytest.approx(target, abs=0.05)
    assert got["played"] == pytest.approx(end - target, abs=0.25)


def test_a_rendered_lesson_plays_over_its_end_with_its_last_caption(rendered_repo: Path,
                                                                     browser: Browser) -> None:
    lesson = "equal-mass-exchange"
    folder = rendered_repo / "media" / "lessons" / lesson / "preview"
    info = probe(folder / f"{lesson}.mp4")
    assert info.frames < info.duration * info.fps  # stills encoded once: a VFR render
    vtt = parse_vtt((folder / f"{lesson}.vtt").read_text(encoding="utf-8"))
    with browser.on(rendered_repo / "media"):
        played = browser.play(f"lessons/{lesson}/preview/{lesson}.mp4",
                             f"lessons/{lesson}/preview/{lesson}.vtt", seek_to=info.duration - 2.5)
    assert played["duration"] == pytest.approx(info.duration, abs=1e-3)
    assert played["currentTime"] == pytest.approx(info.duration, abs=1e-3)
    last = None
    for _, _, image in iter_frames(folder / f"{lesson}.mp4", fps=info.fps):
        last = image
    assert last is not None
    ticks = [s for s in played["samples"] if s["kind"] == "tick"]
    assert ticks and difference(rgb(ticks[-1]), last) < SAME
    for sample in ticks:
        t = sample["time"]
        active = [c for c in vtt if c.start_ms <= 1000 * t < c.end_ms]
        edges = [c.start_ms / 1000 for c in vtt] + [c.end_ms / 1000 for c in vtt]
        shown = set(sample["cue"].split(" | ")) if sample["cue"] else set()
        assert shown <= {c.text for c in vtt if c.start_ms / 1000 <= t + CUE_LEAD_S
                         and c.end_ms / 1000 > t - CUE_LAG_S}, t
        if active and all(abs(t - edge) > CUE_LAG_S for edge in edges):
            assert sample["cue"] == " | ".join(c.text for c in active), t
