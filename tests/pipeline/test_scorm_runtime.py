"""The lesson page of a package against a real SCORM 1.2 runtime: scorm-again (npm, installed by
tools/bootstrap.sh into tests/scorm/node_modules) as the LMS's window.API, the package's launch
file in a frame, everything served with byte ranges (tests/browser_helpers.py), driven in
headless Chromium. The tests read the CMI data scorm-again holds once the learner has left.

The lesson is the fixture's dot-b: a 4.5 s video that asks "Which way will the dot go?" (the
right answer "left", the first choice) at ask_s and tells at reveal_s.
"""

from __future__ import annotations

import json
import re
import shutil
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest
from browser_helpers import chromium, serve
from lxml import etree
from pipeline_helpers import REPO, copy_rendered, run_cli

from collision_lessons.question import read_question

pytestmark = [pytest.mark.browser, pytest.mark.render]

SCORM_AGAIN = REPO / "tests" / "scorm" / "node_modules" / "scorm-again" / "dist" / "scorm12.js"
HOST = REPO / "tests" / "scorm" / "host.html"
LESSON = "dot-b"
CP = "{http://www.imsproject.org/xsd/imscp_rootv1p1p2}"


class Site:
    """The served folder (host page, scorm-again, the unzipped package) and what the lesson
    asks."""

    def __init__(self, folder: Path, launch: str, question: Any, duration: float) -> None:
        self.folder, self.launch, self.question, self.duration = (folder, launch, question,
                                                                  duration)


@pytest.fixture(scope="module")
def site(rendered_fixture: Path, tmp_path_factory: pytest.TempPathFactory) -> Site:
    assert SCORM_AGAIN.is_file(), (f"{SCORM_AGAIN} is missing: run tools/bootstrap.sh (it runs "
                                   "npm ci in tests/scorm)")
    base = tmp_path_factory.mktemp("scorm-site")
    root = copy_rendered(rendered_fixture, base / "project")
    outcome = run_cli(root, "package", "--lesson", LESSON)
    assert outcome.code == 0, outcome.out + outcome.err
    served = base / "site"
    (served / "pkg").mkdir(parents=True)
    shutil.copy(HOST, served / "host.html")
    shutil.copy(SCORM_AGAIN, served / "scorm12.js")
    with zipfile.ZipFile(root / "media" / "packages" / f"{LESSON}.zip") as archive:
        archive.extractall(served / "pkg")
        manifest = etree.fromstring(archive.read("imsmanifest.xml"))
    launch = next(r.get("href") for r in manifest.iter(f"{CP}resource")
                  if r.get("{http://www.adlnet.org/xsd/adlcp_rootv1p2}scormtype") == "sco")
    folder = root / "media" / "lessons" / LESSON / "preview"
    entry = json.loads((root / "media" / "manifest.json").read_text())["lessons"][LESSON]
    question = read_question(folder / f"{LESSON}.question.json")
    assert question.keys[0] == question.answer == "left"
    return Site(served, f"pkg/{launch}", question, float(entry["preview"]["duration"]))


class Lms:
    """The host page on a served site, in one browser page."""

    def __init__(self, page: Any, problems: list[str], url: str) -> None:
        self.page, self.problems, self.url = page, problems, url
        self.frame: Any = None

    def launch(self, site: Site, prior: dict[str, str] | None = None) -> Any:
        self.page.goto(f"{self.url}/host.html")
        self.page.evaluate("([href, prior]) => window.launch(href, prior)",
                           [site.launch, prior])
        self.frame = self.page.query_selector("#sco").content_frame()
        self.frame.wait_for_function("document.querySelector('video').readyState >= 1")
        return self.frame

    def play(self, rate: float) -> None:
        self.frame.evaluate("""rate => { const v = document.querySelector('video');
                                 v.muted = true; v.playbackRate = rate; v.play(); }""", rate)

    def video(self, what: str) -> Any:
        return self.frame.evaluate(f"document.querySelector('video').{what}")

    def wait_asked(self) -> None:
        self.frame.wait_for_selector(".predict-choices:not([hidden])", timeout=20_000)
        self.frame.wait_for_function("document.querySelector('video').paused")

    def answer(self, key: str) -> None:
        self.frame.click(f".predict-choices button[data-key={key}]")

    def pause_at(self, seconds: float) -> float:
        """Pause as soon as playback reaches ``seconds`` (in the page: no round trip); where
        it stopped."""
        stopped: float = self.frame.evaluate("""at => new Promise(done => {
            const v = document.querySelector('video');
            const on = () => { if (v.currentTime >= at) {
                v.removeEventListener('timeupdate', on); v.pause(); done(v.currentTime); } };
            v.addEventListener('timeupdate', on); on(); })""", seconds)
        return stopped

    def wait_ended(self) -> None:
        self.frame.wait_for_function("document.querySelector('video').ended", timeout=30_000)

    def leave(self) -> dict[str, Any]:
        """The learner leaves (the frame shows another page): the CMI data the LMS holds."""
        self.page.evaluate("() => window.leave()")
        data: dict[str, Any] = self.page.evaluate(
            "() => JSON.parse(JSON.stringify(window.API.cmi))")
        assert self.problems == []
        return data

    def calls(self) -> list[list[str]]:
        """The SCO's calls of the API, in order (LMSSetValue with the values as sent)."""
        found: list[list[str]] = self.page.evaluate("window.calls")
        return found


@pytest.fixture(scope="module")
def browser(site: Site) -> Iterator[tuple[Any, list[str], str]]:
    problems: list[str] = []
    with serve(site.folder) as url, chromium(problems) as page:
        yield page, problems, url


@pytest.fixture
def lms(browser: tuple[Any, list[str], str]) -> Lms:
    page, problems, url = browser
    problems.clear()
    return Lms(page, problems, url)


def played(cmi: dict[str, Any]) -> float:
    ranges = json.loads(cmi["suspend_data"])["played"]
    return sum(end - start for start, end in ranges)


def test_playing_to_the_end_with_a_right_answer_completes_and_scores_100(
        site: Site, lms: Lms) -> None:
    lms.launch(site)
    lms.play(4.0)
    lms.wait_asked()
    # Paused at the question, before the event (test_predict_page.py times it at rate 1).
    assert site.question.ask_s <= lms.video("currentTime") < site.question.reveal_s
    lms.answer("left")
    lms.wait_ended()
    cmi = lms.leave()
    core = cmi["core"]
    assert core["lesson_status"] == "completed"
    assert core["score"] == {"raw": "100", "min": "0", "max": "100"}
    assert core["exit"] == ""
    calls = lms.calls()
    assert calls[0] == ["LMSInitialize"] and calls[-1] == ["LMSFinish"]
    assert calls.count(["LMSFinish"]) == 1 and calls[-2] == ["LMSCommit"]
    sent = {call[1]: call[2] for call in calls if call[0] == "LMSSetValue"}
    assert re.fullmatch(r"\d{4}:\d{2}:\d{2}\.\d{2}", sent["cmi.core.session_time"])
    assert sent["cmi.core.exit"] == ""
    assert [c[2] for c in calls if c[:2] == ["LMSSetValue", "cmi.core.lesson_status"]] == [
        "incomplete", "completed"]
    assert float(core["lesson_location"]) == pytest.approx(site.duration, abs=0.1)
    assert played(cmi) == pytest.approx(site.duration, abs=0.02)
    (interaction,) = cmi["interactions"].values()
    assert {k: interaction[k] for k in ("id", "type", "student_response", "result")} == {
        "id": f"predict-{LESSON}", "type": "choice", "student_response": "a",
        "result": "correct"}
    assert interaction["correct_responses"] == {"0": {"pattern": "a"}}
    assert re.fullmatch(r"\d{2}:\d{2}:\d{2}", interaction["time"])


def test_half_of_it_is_incomplete_and_a_wrong_answer_scores_0(site: Site, lms: Lms) -> None:
    lms.launch(site)
    lms.play(1.5)
    lms.wait_asked()
    lms.answer("right")
    stopped = lms.pause_at(site.duration / 2)
    cmi = lms.leave()
    core = cmi["core"]
    assert core["lesson_status"] == "incomplete"
    assert core["exit"] == "suspend"  # left incomplete: the LMS keeps the attempt open
    assert core["score"] == {"raw": "0", "min": "0", "max": "100"}
    assert float(core["lesson_location"]) == pytest.approx(stopped, abs=0.06)
    assert 0.45 * site.duration < played(cmi) < 0.7 * site.duration
    (interaction,) = cmi["interactions"].values()
    assert interaction["student_response"] == "b" and interaction["result"] == "wrong"
    assert interaction["correct_responses"] == {"0": {"pattern": "a"}}


def test_seeking_to_the_end_does_not_complete_and_asks_first(site: Site, lms: Lms) -> None:
    frame = lms.launch(site)
    frame.evaluate(f"""() => new Promise(done => {{ const v = document.querySelector('video');
        v.addEventListener('seeked', done, {{once: true}}); v.currentTime = {site.duration - 0.4};
        }})""")
    lms.play(1.0)
    lms.wait_asked()  # past ask_s, not answered: asked before it plays on
    lms.answer("left")
    # Past reveal_s already: the page tells at once.
    assert "Your prediction was right." in frame.inner_text(".predict-status")
    lms.wait_ended()
    cmi = lms.leave()
    assert cmi["core"]["lesson_status"] == "incomplete"
    assert played(cmi) < 0.5


def test_reopening_with_the_saved_data_resumes_where_the_learner_stopped(
        site: Site, lms: Lms) -> None:
    lms.launch(site)
    lms.play(2.0)
    lms.wait_asked()
    lms.answer("right")
    lms.pause_at(2.0)
    first = lms.leave()
    assert first["core"]["exit"] == "suspend"
    # What an LMS keeps of a suspended attempt, and entry "resume" for the next launch.
    prior = {"cmi.core.lesson_location": first["core"]["lesson_location"],
             "cmi.core.lesson_status": first["core"]["lesson_status"],
             "cmi.core.score.raw": first["core"]["score"]["raw"],
             "cmi.suspend_data": first["suspend_data"], "cmi.core.entry": "resume"}
    frame = lms.launch(site, prior)
    frame.wait_for_function(f"Math.abs(document.querySelector('video').currentTime - "
                            f"{float(prior['cmi.core.lesson_location'])}) < 0.05")
    pressed = frame.eval_on_selector_all(
        ".predict-choices button", "bs => bs.map(b => [b.dataset.key, b.disabled, "
                                   "b.getAttribute('aria-pressed')])")
    assert pressed == [["left", True, "false"], ["right", True, "true"],
                       ["stay", True, "false"]]  # the prediction made before, not asked again
    lms.play(4.0)
    lms.wait_ended()
    second = lms.leave()
    # The two sessions together played it all.
    assert second["core"]["lesson_status"] == "completed"
    assert second["core"]["score"]["raw"] == "0"
    assert second["interactions"] == {}  # no second answer was recorded


def test_the_launch_file_with_no_lms_plays_and_asks_without_errors(
        site: Site, browser: tuple[Any, list[str], str]) -> None:
    page, problems, url = browser
    problems.clear()
    page.goto(f"{url}/{site.launch}")
    page.wait_for_function("document.querySelector('video').readyState >= 1")
    assert page.evaluate("window.collisionLessonPlayers[0].lms.api") is None
    page.evaluate("() => { const v = document.querySelector('video'); v.muted = true; "
                  "v.playbackRate = 4; v.play(); }")
    page.wait_for_selector(".predict-choices:not([hidden])", timeout=20_000)
    page.click(".predict-choices button[data-key=stay]")
    page.wait_for_function("document.querySelector('video').ended", timeout=30_000)
    status = page.inner_text(".predict-status")
    assert status.startswith("Your prediction was not right: you chose It stays.")
    assert site.question.answer_text in status
    assert problems == []


def test_the_launch_file_works_from_a_file_url(site: Site,
                                               browser: tuple[Any, list[str], str]) -> None:
    page, problems, _ = browser
    problems.clear()
    page.goto((site.folder / site.launch).as_uri())
    page.wait_for_selector(".predict-note")
    assert page.inner_text(".predict-note").startswith("Predict, then watch: at 0:01")
    assert page.evaluate("window.collisionLessonPlayers[0].question.prompt") == (
        site.question.prompt)
    # Chromium loads no <track> from a file: URL (each file is an origin of its own there);
    # nothing else may go wrong.
    assert [p for p in problems if f"{LESSON}.vtt" not in p] == []
