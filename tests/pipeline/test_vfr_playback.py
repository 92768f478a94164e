"""Variable-frame-rate lessons in a browser: headless Chromium plays them to their full length,
showing the pictures the constant-rate render shows at those times and the captions of the
media timeline the file and its WebVTT describe.

The page records, in the order its scripts run, the frames the player presents as
``requestVideoFrameCallback`` reports them, a sample every 100 ms (``setInterval``), every cue's
``enter`` and ``exit`` event, the seek, and ``ended`` with the picture then; each with
``currentTime`` and the active cues, the frames and samples with the picture drawn. What each
check allows comes from the rules below and from the video's own frame timestamps, none from how
fast the machine is: how many samples a loaded machine takes, and how late, changes nothing.

Rules (HTML Living Standard, "Media elements"; WICG "HTMLVideoElement.requestVideoFrameCallback()"
and its explainer):

1. ``currentTime`` returns the *official playback position*, which "is kept stable while scripts
   are running" and is set to the *current playback position* "any time the user agent provides a
   stable state", as the event loop does between two tasks; during playback with no seek the
   current position only increases. So the ``currentTime`` values of the log never decrease (a
   forward seek jumps them on), and what a task sees happened no later than the position the next
   task reads.
2. A ``requestVideoFrameCallback`` callback gets the ``mediaTime`` (the timestamp on the
   ``currentTime`` timeline) of the latest frame presented, and a ``drawImage`` inside it draws
   that very frame: each frame sample is exactly the picture at its ``mediaTime``.
3. Outside a callback, ``drawImage`` draws the frame the element shows then. Frames are presented
   in timestamp order, so it is no earlier than the frame the previous callback reported and no
   later than the one the next callback reports: a 100 ms sample is one of the pictures between
   those two timestamps (before the first callback, from the frame at the position playback
   started from; after the last, up to the video's last frame). Once ``ended`` has fired, the
   element shows the frame at the end of the timeline: the last one.
4. ``activeCues`` is the set of cues whose active flag "was set when the script started", and the
   flags are set by the "time marches on" steps to the cues with ``start <= P < end`` for the
   position ``P`` at which they last ran (step 1, step 17). ``P`` never decreases during forward
   playback, is no later than the ``currentTime`` a later task reads (1), and no earlier than the
   time of every ``enter`` (its cue's start) and ``exit`` (its cue's end) event already
   dispatched, and than a seek's target once ``seeked`` has fired (the seek runs the steps at its
   new position before it queues ``seeked``). The spec asks the steps to run "as often as
   possible", ideally within 20 ms, but bounds no lag: the checks bound a caption from above
   by the timeline (never early) and from below by the cue events, not by a time window.
5. Every cue gets one ``enter`` and one ``exit`` when the position passes it, even one missed
   between two runs (step 4), dispatched in the order of their times, a cue earlier in cue order
   first at the same time, ``enter`` before ``exit`` for one cue (step 13); a seek runs the steps
   once at its target, with no missed cues. In the handler, ``currentTime`` (1) is at or past the
   event's time.
6. ``played`` holds the ranges of the timeline "reached through the usual monotonic increase of
   the current playback position during normal playback", so a play to the end from a position
   ends in one range from there to the duration.

The browser reports media times in whole microseconds (13/3 s as 4.333333): the file's times are
compared to those to the microsecond. A short scripted video, written through both encoders as a
render writes them, is played both ways and with a seek into its last still; a real lesson (the
suite's render) is played over its end.
"""

from __future__ import annotations

import base64
import contextlib
import io
import itertools
import math
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import Any

import av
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
#: Mean absolute difference (0-255) a picture may have from the constant-rate one it is: the
#: browser's YUV -> RGB conversion against PyAV's, and the codec's noise.
SAME = 6.0
#: The resolution of the browser's media times.
MICROSECOND = 1e-6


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
    """Each part's caption over its frames; the last one to the end of the video and past it (a
    cue that ends with the video would be due an ``exit`` at the very end)."""
    out, start = [], 0
    for text, n, _ in PARTS:
        out.append((start / FPS, (start + n) / FPS, text))
        start += n
    out[-1] = (out[-1][0], math.ceil(FRAMES / FPS * 1000) / 1000, out[-1][2])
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
  const log = [];
  const active = () => [...element.track.activeCues].map(c => c.text);
  const note = entry => log.push({...entry, now: video.currentTime, cues: active()});
  const grab = entry => { context.drawImage(video, 0, 0);
                          note({...entry, png: canvas.toDataURL('image/png')}); };
  const timeline = [...element.track.cues].map(c => [c.startTime, c.endTime, c.text]);
  for (const c of element.track.cues) {
    for (const kind of ['enter', 'exit']) {
      c.addEventListener(kind, () => note({kind, text: c.text,
                                           time: kind === 'enter' ? c.startTime : c.endTime}));
    }
  }
  let ended = false;
  const onFrame = (now, meta) => { if (ended) return;
                                   grab({kind: 'frame', mediaTime: meta.mediaTime});
                                   video.requestVideoFrameCallback(onFrame); };
  const end = new Promise(ok => video.addEventListener('ended', () => {
    ended = true; note({kind: 'ended'}); grab({kind: 'end'}); ok(); }, {once: true}));
  await video.play();
  if (seekTo > 0) {  // while playing: a paused seek would repaint nothing
    const seeked = new Promise(ok => video.addEventListener('seeked', ok, {once: true}));
    note({kind: 'before seek'});
    video.currentTime = seekTo;
    await seeked;
    note({kind: 'seeked', target: seekTo});
  }
  video.requestVideoFrameCallback(onFrame);
  const timer = setInterval(() => { if (!ended && !video.seeking) grab({kind: 'tick'}); }, 100);
  await end;
  clearInterval(timer);
  const played = [...Array(video.played.length).keys()].map(
    i => [video.played.start(i), video.played.end(i)]);
  return {duration: video.duration, currentTime: video.currentTime, played, timeline, log};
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


def reference_frames(video: Path, fps: float, first: int = 0) -> dict[int, np.ndarray]:
    """The constant-rate pictures of ``video`` from frame ``first`` on: frame ``k`` is the
    picture shown at ``k / fps``."""
    frames = probe(video)
    wanted = set(range(first, round(frames.duration * fps)))
    return {k: image for k, _, image in iter_frames(video, wanted, fps=fps)}


def frame_at(video: Path, position: float, fps: float) -> int:
    """The constant-rate frame number of the picture ``video`` shows at ``position``: the one with
    the last timestamp at or before it (its own timestamps; a still's is where it starts)."""
    with av.open(str(video)) as container:
        stream = container.streams.video[0]
        times = sorted(float(packet.pts * stream.time_base) for packet in container.demux(stream)
                       if packet.pts is not None)
    return round(max(t for t in times if t <= position + MICROSECOND) * fps)


Cue = tuple[float, float, str]


def check_timeline(played: dict[str, Any], file_cues: Sequence[Cue]) -> list[Cue]:
    """The cues as the browser read them, the file's to the millisecond (WebVTT's resolution);
    the ``currentTime`` of the log never decreasing (rule 1)."""
    timeline = [(float(a), float(b), text) for a, b, text in played["timeline"]]
    assert [(round(a * 1000), round(b * 1000), t) for a, b, t in timeline] == [
        (round(a * 1000), round(b * 1000), t) for a, b, t in file_cues]
    times = [entry["now"] for entry in played["log"]]
    assert times == sorted(times), times
    assert played["currentTime"] == played["duration"]
    return timeline


def active_at(timeline: Sequence[Cue], position: float) -> list[str]:
    return [text for start, end, text in timeline if start <= position < end]


def check_pictures(played: dict[str, Any], expected: dict[int, np.ndarray], fps: float,
                   start_frame: int, name: str) -> None:
    """Every picture drawn against the constant-rate pictures ``expected`` (rules 2 and 3), from
    frame ``start_frame`` on: the frame shown where playback started, or its seek landed
    (:func:`frame_at`)."""
    log = played["log"]
    presented = [(i, round(e["mediaTime"] * fps)) for i, e in enumerate(log)
                 if e["kind"] == "frame"]
    last = max(expected)
    for i, entry in enumerate(log):
        if "png" not in entry:
            continue
        image = rgb(entry)
        if entry["kind"] == "frame":
            k = round(entry["mediaTime"] * fps)
            assert difference(image, expected[k]) < SAME, (name, entry["mediaTime"])
        elif entry["kind"] == "end":
            # Ended: the element shows the frame at the end of the timeline, the last one.
            assert difference(image, expected[last]) < SAME, (name, "end")
        else:
            lo = max([k for j, k in presented if j < i], default=start_frame)
            hi = min([k for j, k in presented if j > i], default=last)
            near = [difference(image, expected[k]) for k in range(lo, hi + 1)]
            assert min(near) < SAME, (name, entry["now"], lo, hi, near)


def check_captions(played: dict[str, Any], timeline: Sequence[Cue]) -> None:
    """Every entry's active cues are those at one position ``P`` of the timeline, ``P`` never
    decreasing, at or after the times of the cue events and seeks already dispatched and at or
    before the ``currentTime`` of the next entry (rule 4); each cue event's ``currentTime`` at or
    past its time (rule 5)."""
    log = played["log"]
    edges = sorted({0.0, *(a for a, _, _ in timeline), *(b for _, b, _ in timeline)})
    position = 0.0
    for i, entry in enumerate(log):
        if entry["kind"] in ("enter", "exit"):
            assert entry["now"] >= entry["time"], entry
            position = max(position, entry["time"])
        if entry["kind"] == "seeked":
            position = max(position, entry["target"])
        latest = log[i + 1]["now"] if i + 1 < len(log) else played["currentTime"]
        # The first position from ``position`` on whose active cues are these: each stretch
        # between two edges has one set of active cues.
        starts = [position] + [e for e in edges if e > position]
        found = next((p for p in starts if sorted(active_at(timeline, p)) == sorted(entry["cues"])),
                     None)
        assert found is not None and found <= latest, (entry, position, latest)
        position = found


def expected_events(timeline: Sequence[Cue], runs: Sequence[tuple[float, bool]]
                    ) -> list[tuple[str, str]]:
    """The cue events of "time marches on" run at each ``(position, monotonic)`` of ``runs``
    (rule 5): missed cues, exits, enters, sorted by time, cue order, enter first."""
    order = {cue: k for k, cue in enumerate(timeline)}
    active: set[Cue] = set()
    events: list[tuple[str, str]] = []
    last: float | None = None
    for position, monotonic in runs:
        current = {c for c in timeline if c[0] <= position < c[1]}
        other = set(timeline) - current
        missed = ({c for c in other if last is not None and c[0] >= last and c[1] <= position}
                  if monotonic else set())
        tasks = [(c[0], order[c], 0, "enter", c) for c in missed]
        tasks += [(max(c[1], c[0]), order[c], 1, "exit", c) for c in other
                  if c in active or c in missed]
        tasks += [(c[0], order[c], 0, "enter", c) for c in current - active]
        events += [(kind, cue[2]) for *_, kind, cue in sorted(tasks)]
        active, last = current, position
    return events


def forward(timeline: Sequence[Cue], start: float, end: float) -> list[tuple[float, bool]]:
    """Runs of the steps in every stretch between two edges of the timeline within
    ``(start, end)``, and at ``end``: what a forward play gives, however often the browser runs
    them (a cue passed between two runs is a missed cue, with the same events)."""
    edges = sorted({start, end, *(b for c in timeline for b in c[:2] if start < b < end)})
    return [((a + b) / 2, True) for a, b in itertools.pairwise(edges)] + [(end, True)]


def cue_events(played: dict[str, Any]) -> list[tuple[str, str]]:
    return [(e["kind"], e["text"]) for e in played["log"] if e["kind"] in ("enter", "exit")]


def check_played(played: dict[str, Any], start: float, duration: float) -> None:
    """The last range of ``played`` runs from ``start`` to the end of the timeline (rule 6)."""
    assert played["duration"] == pytest.approx(duration, abs=MICROSECOND)
    first, last = played["played"][-1]
    assert first == pytest.approx(start, abs=MICROSECOND), played["played"]
    assert last == played["duration"], played["played"]


@pytest.mark.parametrize("name", ["variable", "constant"])
def test_the_video_plays_to_its_end_showing_the_constant_rate_pictures_and_captions(
        scripted: Path, browser: Browser, name: str) -> None:
    # The stills once each, the last again on the last frame.
    assert probe(scripted / "variable.mp4").frames == 3 + 15 + 10 + 1
    expected = reference_frames(scripted / "constant.mp4", FPS)
    assert len(expected) == FRAMES
    with browser.on(scripted):
        played = browser.play(f"{name}.mp4", "captions.vtt")
    timeline = check_timeline(played, cues())
    check_played(played, 0.0, FRAMES / FPS)
    assert played["played"] == [[0, played["duration"]]]  # no part skipped
    kinds = {e["kind"] for e in played["log"]}
    assert {"frame", "tick", "end"} <= kinds, kinds
    check_pictures(played, expected, FPS, frame_at(scripted / f"{name}.mp4", 0.0, FPS), name)
    check_captions(played, timeline)
    # Each caption entered at its start and left at its end, in order; the last lasts past the
    # end of the video.
    assert cue_events(played) == expected_events(
        timeline, [(0.0, True), *forward(timeline, 0.0, played["duration"])])


def seek_events(played: dict[str, Any], timeline: Sequence[Cue]) -> list[list[tuple[str, str]]]:
    """The cue event sequences a forward seek from where playback had got to allows: the steps
    ran last at some position from 0 to the ``currentTime`` read before the seek (each stretch
    between edges gives one sequence), once at the target, then forward to the end."""
    before = next(e["now"] for e in played["log"] if e["kind"] == "before seek")
    target = next(e["target"] for e in played["log"] if e["kind"] == "seeked")
    lasts = [0.0, *(b for c in timeline for b in c[:2] if 0.0 < b <= before)]
    return [expected_events(timeline, [(0.0, True), *forward(timeline, 0.0, last),
                                       (target, False),
                                       *forward(timeline, target, played["duration"])])
            for last in lasts]


@pytest.mark.parametrize("name", ["variable", "constant"])
def test_a_seek_into_the_last_still_plays_the_rest_of_it(scripted: Path, browser: Browser,
                                                         name: str) -> None:
    # Found with the first VFR renders: the final still, encoded once, was skipped to the end.
    end = FRAMES / FPS
    target = end - 0.5 * PARTS[-1][1] / FPS
    expected = reference_frames(scripted / "constant.mp4", FPS)
    with browser.on(scripted):
        played = browser.play(f"{name}.mp4", "captions.vtt", seek_to=target)
    timeline = check_timeline(played, cues())
    # Played from the seek's target to the end by the usual increase of the position.
    check_played(played, target, end)
    last_still = FRAMES - PARTS[-1][1]
    check_pictures(played, expected, FPS, frame_at(scripted / f"{name}.mp4", target, FPS), name)
    after = [e for e in played["log"] if "png" in e]
    assert after and all(difference(rgb(e), expected[last_still]) < SAME for e in after)
    check_captions(played, timeline)
    assert cue_events(played) in seek_events(played, timeline)


def test_a_rendered_lesson_plays_over_its_end_with_its_last_caption(rendered_repo: Path,
                                                                     browser: Browser) -> None:
    lesson = "equal-mass-exchange"
    folder = rendered_repo / "media" / "lessons" / lesson / "preview"
    info = probe(folder / f"{lesson}.mp4")
    assert info.frames < info.duration * info.fps  # stills encoded once: a VFR render
    vtt = parse_vtt((folder / f"{lesson}.vtt").read_text(encoding="utf-8"))
    file_cues = [(c.start_ms / 1000, c.end_ms / 1000, c.text) for c in vtt]
    target = info.duration - 2.5
    # The seek lands inside the last caption, which ends before the video does.
    assert file_cues[-1][0] < target < file_cues[-1][1] < info.duration
    with browser.on(rendered_repo / "media"):
        played = browser.play(f"lessons/{lesson}/preview/{lesson}.mp4",
                              f"lessons/{lesson}/preview/{lesson}.vtt", seek_to=target)
    timeline = check_timeline(played, file_cues)
    check_played(played, target, info.duration)
    first = frame_at(folder / f"{lesson}.mp4", target, info.fps)
    expected = reference_frames(folder / f"{lesson}.mp4", info.fps, first)
    check_pictures(played, expected, info.fps, first, lesson)
    check_captions(played, timeline)
    events = cue_events(played)
    assert events in seek_events(played, timeline)
    # The last caption came on with the seek and went off at its end, before the video's.
    last = file_cues[-1][2]
    assert events[-2:] == [("enter", last), ("exit", last)]
