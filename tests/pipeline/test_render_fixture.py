"""Rendering the fixture project: outputs, re-rendering only what changed, and failures that
lose nothing. Every test works on its own copy of a project rendered once per session."""

from __future__ import annotations

import contextlib
import datetime
import hashlib
import json
import os
import resource
import signal
import subprocess
import sys
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path
from typing import Any

import av
import numpy as np
import pytest
from PIL import Image
from pipeline_helpers import CLI, CLI_COMMAND, checkout_env, run_cli, run_cli_process
from waiting import EVENT_TIMEOUT_S, Lines, group_members, wait_for_group_exit, wait_until

from collision_lessons.pipeline.captions import parse_srt, parse_vtt
from collision_lessons.pipeline.lock import MediaLock
from collision_lessons.pipeline.poster import frame_at, ink
from collision_lessons.pipeline.project import load_project
from collision_lessons.pipeline.webready import top_level_boxes

pytestmark = pytest.mark.render

LESSONS = ("dot-a", "dot-b", "formula")
#: How long dot-a pauses in the tests that stop a render inside it: far longer than any of
#: their waits, so the render cannot end by itself while they wait.
HOLD_S = 3600.0


def output(root: Path, lesson: str, suffix: str, quality: str = "preview") -> Path:
    return root / "media" / "lessons" / lesson / quality / f"{lesson}{suffix}"


def sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def manifest(root: Path) -> dict[str, Any]:
    return json.loads((root / "media" / "manifest.json").read_text(encoding="utf-8"))


def snapshot(root: Path) -> dict[str, tuple[str, int]]:
    """Every published file: its hash and its modification time."""
    return {str(p.relative_to(root)): (sha(p), p.stat().st_mtime_ns)
            for p in sorted((root / "media" / "lessons").rglob("*")) if p.is_file()}


def edit(root: Path, path: str, old: str, new: str) -> None:
    file = root / path
    text = file.read_text(encoding="utf-8")
    assert old in text, (path, old)
    file.write_text(text.replace(old, new), encoding="utf-8")


def changed_lessons(before: dict[str, tuple[str, int]], after: dict[str, tuple[str, int]]
                    ) -> set[str]:
    return {Path(name).parts[2] for name in set(before) | set(after)
            if before.get(name) != after.get(name)}


# -- what a render writes -----------------------------------------------------------------------

@pytest.mark.parametrize("lesson", LESSONS)
def test_a_render_writes_a_web_ready_video_captions_a_poster_and_its_manifest_entry(
        rendered_fixture: Path, lesson: str) -> None:
    folder = output(rendered_fixture, lesson, ".mp4").parent
    asks = (".question.json",) if lesson == "dot-b" else ()  # the fixture's one question
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        f"{lesson}{s}" for s in (".mp4", ".png", ".srt", ".vtt", *asks))
    video = output(rendered_fixture, lesson, ".mp4")
    with av.open(str(video)) as container:
        stream = container.streams.video[0]
        assert stream.codec_context.name == "h264"
        assert stream.codec_context.pix_fmt == "yuv420p"
        assert (stream.codec_context.width, stream.codec_context.height) == (854, 480)
        assert stream.guessed_rate == 15  # the nominal rate (stills last several frames)
        assert len(container.streams.audio) == 0  # no sound, so no audio track at all
        inks = [ink(frame.to_ndarray(format="rgb24")) for frame in container.decode(video=0)]
    frames = len(inks)
    boxes = top_level_boxes(video)
    assert boxes.index("moov") < boxes.index("mdat")  # faststart

    item = manifest(rendered_fixture)["lessons"][lesson]["preview"]
    assert item["scene"] == {"dot-a": "DotA", "dot-b": "DotB", "formula": "Formula"}[lesson]
    assert (item["width"], item["height"], item["fps"], item["quality"]) == (854, 480, 15,
                                                                             "preview")
    assert item["encoded_frames"] == frames  # each still picture encoded once
    assert item["frames"] == round(item["duration"] * 15) >= frames
    assert item["sha256"]["video"] == sha(video)
    assert item["manim_version"] == metadata.version("manim")
    assert datetime.datetime.fromisoformat(item["rendered_at"]).tzinfo is not None
    assert set(item["inputs"]) == {"lesson", "quality", "modules", "data", "system", "tools",
                                   "narration", "pipeline"}
    assert item["parameters"] == {"dot-a": {"x": 1.0, "pause_s": 0.0},
                                  "dot-b": {"x": 2.0, "explode": False},
                                  "formula": {"tex": r"e = \sqrt{h^\prime / h}"}}[lesson]

    srt_cues = parse_srt(output(rendered_fixture, lesson, ".srt").read_text(encoding="utf-8"))
    assert srt_cues and parse_vtt(output(rendered_fixture, lesson, ".vtt").read_text(
        encoding="utf-8")) == srt_cues

    poster = np.asarray(Image.open(output(rendered_fixture, lesson, ".png")).convert("RGB"))
    assert poster.shape == (480, 854, 3)
    # Every fixture scene starts on an empty frame; the poster is the fullest one instead.
    assert inks[0] < 0.0005 and ink(frame_at(video, 0.0)) == inks[0]
    assert ink(poster) > 0.002 and ink(poster) >= max(inks) - 0.0005


def test_the_depfile_names_what_each_render_used(rendered_fixture: Path) -> None:
    lessons = manifest(rendered_fixture)["lessons"]
    dot_a, formula = lessons["dot-a"]["preview"], lessons["formula"]["preview"]
    assert ["fixture_scenes.dot_a", "DotA"] in dot_a["deps"]["roots"]
    assert "fixture_core.alpha" in dot_a["inputs"]["modules"]
    assert dot_a["deps"]["font_families"] == ["DejaVu Sans"]
    assert any(p.endswith(".ttf") for p in dot_a["deps"]["system"]["fonts"])
    assert dot_a["deps"]["system"]["tex"] == []  # no formula, no TeX
    assert any(p.endswith("latex.fmt") for p in formula["deps"]["system"]["tex"])


def test_nothing_left_behind_but_the_outputs(rendered_fixture: Path) -> None:
    media = rendered_fixture / "media"
    assert not (media / ".tmp").exists() or not any((media / ".tmp").iterdir())
    assert (media / "index.html").is_file()


# -- only what changed --------------------------------------------------------------------------

def test_nothing_changed_renders_nothing_in_under_a_second_of_cpu_without_importing_manim(
        fixture_copy: Path) -> None:
    before = snapshot(fixture_copy)
    env = {**os.environ, "PYTHONPROFILEIMPORTTIME": "1"}
    cpu_before = resource.getrusage(resource.RUSAGE_CHILDREN)
    result = run_cli_process(fixture_copy, "render", "--quality", "preview", env=env)
    cpu_after = resource.getrusage(resource.RUSAGE_CHILDREN)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "nothing to render; 3 up to date" in result.stdout
    # The process's own CPU time (user and system), not the wall clock, which depends on what
    # else the machine runs.
    cpu = (cpu_after.ru_utime - cpu_before.ru_utime) + (cpu_after.ru_stime - cpu_before.ru_stime)
    assert cpu < 1.0, cpu
    # What keeps it short, counted: no worker started, nothing heavy imported.
    assert "worker" not in result.stdout
    imported = {line.rsplit("|", 1)[-1].strip() for line in result.stderr.splitlines()
                if line.startswith("import time:")}
    assert "collision_lessons.cli" in imported
    heavy = {"manim", "numpy", "av", "sympy", "scipy", "cairo", "fixture_core"}
    assert {m.split(".")[0] for m in imported} & heavy == set()
    assert snapshot(fixture_copy) == before


def test_editing_a_core_function_re_renders_exactly_the_lesson_that_uses_it(
        fixture_copy: Path) -> None:
    before = snapshot(fixture_copy)
    edit(fixture_copy, "fixture_core/alpha.py", "return SCALE_A * x", "return SCALE_A * x + 1")
    dry = run_cli(fixture_copy, "render", "--quality", "preview", "--dry-run")
    assert "1 to render: 1 core changed; 2 up to date" in dry.out
    assert "render      dot-a: core changed" in dry.out
    result = run_cli(fixture_copy, "render", "--quality", "preview")
    assert result.code == 0, result.out
    assert "rendered 1, up to date 2, failed 0" in result.out
    after = snapshot(fixture_copy)
    assert changed_lessons(before, after) == {"dot-a"}
    assert before["media/lessons/dot-a/preview/dot-a.mp4"][0] != after[
        "media/lessons/dot-a/preview/dot-a.mp4"][0]  # the picture changed with the formula


def test_editing_one_lessons_parameters_re_renders_that_lesson_alone(fixture_copy: Path) -> None:
    before = snapshot(fixture_copy)
    edit(fixture_copy, "lessons.toml", "x = 2.0", "x = 4.0")
    result = run_cli(fixture_copy, "render", "--quality", "preview")
    assert result.code == 0, result.out
    assert "1 to render: 1 parameters changed; 2 up to date" in result.out
    assert changed_lessons(before, snapshot(fixture_copy)) == {"dot-b"}
    assert manifest(fixture_copy)["lessons"]["dot-b"]["preview"]["parameters"]["x"] == 4.0


def test_comments_and_unused_code_re_render_nothing(fixture_copy: Path) -> None:
    edit(fixture_copy, "fixture_core/alpha.py", "SCALE_A = 0.5", "SCALE_A = 0.5  # why: half")
    edit(fixture_copy, "fixture_scenes/theme.py", 'FONT = "DejaVu Sans"',
         '# The one font of every label.\nFONT = "DejaVu Sans"')
    edit(fixture_copy, "fixture_core/alpha.py", "return x + 1.0", "return x + 2.0")
    result = run_cli(fixture_copy, "render", "--quality", "preview", "--dry-run")
    assert "nothing to render; 3 up to date" in result.out


def test_a_change_to_the_theme_re_renders_the_lessons_that_draw_with_it(
        fixture_copy: Path) -> None:
    edit(fixture_copy, "fixture_scenes/theme.py", 'DOT = "#E69F00"', 'DOT = "#56B4E9"')
    result = run_cli(fixture_copy, "render", "--quality", "preview", "--dry-run")
    # formula only uses the background colour, not the dot's.
    assert "2 to render: 2 theme changed; 1 up to date" in result.out


def test_qualities_are_kept_side_by_side(fixture_copy: Path) -> None:
    before = snapshot(fixture_copy)
    result = run_cli(fixture_copy, "render", "dot-b", "--quality", "720p")
    assert result.code == 0, result.out
    assert snapshot(fixture_copy).items() >= before.items()  # preview untouched
    with av.open(str(output(fixture_copy, "dot-b", ".mp4", "720p"))) as container:
        assert container.streams.video[0].codec_context.height == 720
    assert set(manifest(fixture_copy)["lessons"]["dot-b"]) == {"preview", "720p"}
    page = (fixture_copy / "media" / "index.html").read_text(encoding="utf-8")
    assert 'src="lessons/dot-b/720p/dot-b.mp4"' in page


# -- failures -----------------------------------------------------------------------------------

def test_each_failure_is_one_line_with_its_cause_and_the_last_good_output_stays(
        fixture_copy: Path) -> None:
    before, entries = snapshot(fixture_copy), manifest(fixture_copy)["lessons"]
    edit(fixture_copy, "lessons.toml", "x = 1.0", "x = -1.0")            # bad parameter
    edit(fixture_copy, "lessons.toml", "explode = false", "explode = true")  # an exception
    edit(fixture_copy, "lessons.toml", r"e = \sqrt{h^\prime / h}", r"\nosuchmacro{x}")  # LaTeX
    with (fixture_copy / "lessons.toml").open("a", encoding="utf-8") as lessons:
        lessons.write('\n[lessons.dot-c]\nscene = "DotA"\ntitle = "C"\ndescription = "C"\n'
                      "[lessons.dot-c.params]\nx = 3.0\npause_s = 0.0\n")
    result = run_cli(fixture_copy, "render", "--quality", "preview")
    assert result.code == 1
    failed = {line.split(":", 1)[0].removeprefix("failed "): line.split(": ", 1)[1]
              for line in result.out.splitlines() if line.startswith("failed ")}
    assert failed == {
        "dot-a": "lesson 'dot-a' / scene DotA: parameter x = -1.0 is not allowed: x must be > 0",
        "dot-b": failed["dot-b"],
        "formula": failed["formula"],
    }
    assert failed["dot-b"].startswith("RuntimeError: dot B was asked to fail "
                                      "(fixture_scenes/dot_b.py:")
    assert failed["formula"].startswith("LaTeX error: Undefined control sequence. (")
    assert r"\nosuchmacro" in failed["formula"]
    assert "Traceback" not in result.out
    assert "rendered 1, up to date 0, failed 3" in result.out
    after = snapshot(fixture_copy)
    assert {k: v for k, v in after.items() if "dot-c" not in k} == before
    assert all(manifest(fixture_copy)["lessons"][name] == entries[name] for name in LESSONS)


def test_verbose_shows_the_traceback_of_a_failure(fixture_copy: Path) -> None:
    edit(fixture_copy, "lessons.toml", "explode = false", "explode = true")
    result = run_cli(fixture_copy, "render", "dot-b", "--quality", "preview", "--verbose")
    assert result.code == 1
    assert "Traceback (most recent call last)" in result.out
    assert 'raise RuntimeError("dot B was asked to fail")' in result.out


@contextlib.contextmanager
def render_held_in_dot_a(root: Path, hold: Path) -> Iterator[tuple[subprocess.Popen[str], Lines]]:
    """``render --quality preview`` of ``root`` in a process group of its own, with dot-a's
    pause a handshake in the folder ``hold`` (tests/pipeline/fixtures/project/fixture_scenes/
    dot_a.py) lasting HOLD_S; whatever is left of the group is killed at the end."""
    edit(root, "lessons.toml", "pause_s = 0.0", f"pause_s = {HOLD_S}")
    hold.mkdir()
    process = subprocess.Popen(
        [*CLI_COMMAND, "--root", str(root), "render", "--quality", "preview"],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, start_new_session=True,
        env=checkout_env(FIXTURE_HOLD=str(hold)))
    try:
        yield process, Lines(process)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(process.pid, signal.SIGKILL)
        process.wait()


def inside_dot_a(hold: Path, process: subprocess.Popen[str], lines: Lines) -> int:
    """The pid of the worker rendering dot-a, once it is inside the scene's construct."""

    def exited() -> str | None:
        return None if process.poll() is None else f"the render exited:\n{lines.rest()}"

    (marker,) = wait_until(lambda: list(hold.glob("inside-*")),
                           "dot-a's worker reaching the pause in its scene", unless=exited)
    return int(marker.name.removeprefix("inside-"))


def test_ctrl_c_stops_the_workers_and_leaves_the_outputs_as_they_were(
        fixture_copy: Path, tmp_path: Path) -> None:
    before, entries = snapshot(fixture_copy), manifest(fixture_copy)
    with render_held_in_dot_a(fixture_copy, tmp_path / "hold") as (process, lines):
        inside_dot_a(tmp_path / "hold", process, lines)
        os.killpg(process.pid, signal.SIGINT)  # what a terminal's Ctrl-C does: the whole group
        # dot-a holds for an hour, so the render ends within the wait only if Ctrl-C stops it.
        lines.rest()
        assert process.returncode == 130, lines.text
        with pytest.raises(ProcessLookupError):
            os.killpg(process.pid, 0)  # no worker is left running: it stopped them before exiting
    assert snapshot(fixture_copy) == before
    assert manifest(fixture_copy) == entries
    tmp = fixture_copy / "media" / ".tmp"
    assert not tmp.exists() or not any(tmp.iterdir())
    MediaLock(load_project(fixture_copy)).acquire(wait=False).release()  # the lock is free


def test_workers_stop_after_the_main_process_is_killed_and_leave_no_half_files(
        fixture_copy: Path, tmp_path: Path) -> None:
    before, entries = snapshot(fixture_copy), manifest(fixture_copy)
    tmp = fixture_copy / "media" / ".tmp"
    with render_held_in_dot_a(fixture_copy, tmp_path / "hold") as (process, lines):
        worker = inside_dot_a(tmp_path / "hold", process, lines)
        assert list(tmp.glob("run-*/dot-a.preview")), "the worker's work folder"
        assert worker in group_members(process.pid)
        process.kill()  # SIGKILL: the main process cannot stop its workers itself
        process.wait(timeout=EVENT_TIMEOUT_S)
        # Each worker stops by itself (PR_SET_PDEATHSIG, or its watchdog): dot-a's would hold
        # for an hour otherwise.
        wait_for_group_exit(process.pid, "the workers of a render whose main process was killed")
    assert not list(tmp.glob("run-*/dot-a.preview")), "half a render was left behind"
    assert snapshot(fixture_copy) == before and manifest(fixture_copy) == entries
    edit(fixture_copy, "lessons.toml", f"pause_s = {HOLD_S}", "pause_s = 0.0")
    again = run_cli(fixture_copy, "render", "--quality", "preview")
    assert again.code == 0, again.out + again.err
    assert not tmp.exists() or not any(tmp.iterdir())  # what was left is cleaned up


def test_a_second_render_waits_for_the_lock_or_stops_with_no_wait(fixture_copy: Path) -> None:
    lock = MediaLock(load_project(fixture_copy)).acquire()
    try:
        busy = run_cli_process(fixture_copy, "render", "--quality", "preview", "--no-wait")
        assert busy.returncode == 2
        assert "another collision-lessons render holds" in busy.stderr
        assert f"pid {os.getpid()}" in busy.stderr
        waiting = subprocess.Popen(
            [*CLI_COMMAND, "--root", str(fixture_copy), "render", "--quality", "preview"],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, env=checkout_env())
        lines = Lines(waiting)
        lines.wait_for("waiting for it to finish")
        assert waiting.poll() is None  # it waits for the lock
    finally:
        lock.release()
    rest = lines.rest()
    assert waiting.returncode == 0, lines.text
    assert "nothing to render; 3 up to date" in rest


def test_a_commit_cut_between_its_two_renames_is_put_back(fixture_copy: Path) -> None:
    folder = output(fixture_copy, "dot-a", ".mp4").parent
    before = snapshot(fixture_copy)
    folder.rename(folder.with_name(".preview.old"))  # a crash right after moving the old aside
    result = run_cli(fixture_copy, "render", "--quality", "preview")
    assert result.code == 0 and "nothing to render; 3 up to date" in result.out
    assert snapshot(fixture_copy) == before


def test_a_lesson_name_that_could_leave_media_is_refused_and_its_texts_are_escaped(
        fixture_copy: Path) -> None:
    outside = {p for p in fixture_copy.parent.rglob("*") if "media" not in p.parts}
    with (fixture_copy / "lessons.toml").open("a", encoding="utf-8") as lessons:
        lessons.write('\n[lessons."../../escape"]\nscene = "DotA"\n'
                      'title = "<script>alert(1)</script>"\ndescription = "&"\n'
                      "[lessons.\"../../escape\".params]\nx = 1.0\npause_s = 0.0\n")
    result = run_cli(fixture_copy, "render", "--quality", "preview")
    assert result.code == 1
    assert ("invalid     ../../escape: lesson name '../../escape' is not allowed" in result.out)
    assert {p for p in fixture_copy.parent.rglob("*") if "media" not in p.parts} == outside
    page = (fixture_copy / "media" / "index.html").read_text(encoding="utf-8")
    assert "<script>alert" not in page and "&lt;script&gt;alert(1)&lt;/script&gt;" in page


def test_missing_latex_and_fonts_are_named_with_what_to_install_before_anything_renders(
        fixture_copy: Path, tmp_path: Path) -> None:
    before = snapshot(fixture_copy)
    edit(fixture_copy, "fixture_scenes/theme.py", 'FONT = "DejaVu Sans"',
         'FONT = "No Such Font Family"')
    bin_dir = tmp_path / "bin"
    bin_dir.mkdir()
    (bin_dir / "fc-match").symlink_to("/usr/bin/fc-match")
    env = {**os.environ, "PATH": str(bin_dir)}
    result = run_cli_process(fixture_copy, "render", "--quality", "preview", "--force", env=env)
    assert result.returncode == 2, result.stdout + result.stderr
    assert "latex not found on PATH: install texlive-latex-base" in result.stderr
    assert "dvisvgm not found on PATH: install dvisvgm" in result.stderr
    assert "font 'No Such Font Family' not found by fontconfig" in result.stderr
    assert "Traceback" not in result.stderr
    assert snapshot(fixture_copy) == before


def test_an_unknown_lesson_on_the_command_line_is_named(fixture_copy: Path) -> None:
    result = run_cli(fixture_copy, "render", "nope")
    assert result.code == 2
    assert "unknown lesson(s) 'nope'; lessons: dot-a, dot-b, formula" in result.err


def test_the_console_script_is_installed() -> None:
    assert CLI.is_file(), f"{CLI} missing: pip install -e . in {sys.prefix}"
