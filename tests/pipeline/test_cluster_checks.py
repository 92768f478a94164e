"""What the client checks before it publishes a worker's answer: the files are whole and the
ones reported, the worker's fingerprint is this machine's, and the lesson's inputs hash the
same here. Built from the fixture project's real outputs; no cluster is started."""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import pytest

from collision_lessons.cluster.engine import ClusterRun
from collision_lessons.cluster.fingerprint import fingerprint
from collision_lessons.cluster.settings import ClusterSettings
from collision_lessons.pipeline.deps import ModuleGraph
from collision_lessons.pipeline.manifest import read_manifest
from collision_lessons.pipeline.plan import make_plan
from collision_lessons.pipeline.pool import Interrupts
from collision_lessons.pipeline.progress import PlainReporter
from collision_lessons.pipeline.project import load_project, read_lessons
from collision_lessons.pipeline.publish import Publisher, RenderResult

LESSON = "dot-a"


@pytest.fixture
def run_and_answer(fixture_copy: Path) -> tuple[ClusterRun, Any, dict[str, Any]]:
    """A cluster run of the fixture copy (not connected) and the answer an honest worker
    would give for dot-a: its published files, as the manifest describes them."""
    project = load_project(fixture_copy)
    lessons = read_lessons(project)
    manifest, _ = read_manifest(project.manifest_path)
    graph = ModuleGraph(project)
    graph.freeze()
    plan = make_plan(project, lessons, list(lessons), "preview", manifest, force=True,
                     graph=graph)
    result = RenderResult(plan)
    publisher = Publisher(project, lessons, manifest, graph, PlainReporter(), result,
                          project.tmp_dir / "run-test")
    run = ClusterRun(publisher, plan, ClusterSettings("tcp://127.0.0.1:8786"),
                     PlainReporter(), Interrupts(), verbose=False)
    entry = manifest["lessons"][LESSON]["preview"]
    folder = project.lesson_dir(LESSON, "preview")
    names = sorted(entry["bytes"])
    answer = {
        "status": "done", "worker": "tcp://127.0.0.1:1",
        "result": {"files": names, "bytes": entry["bytes"], "sha256": entry["sha256"],
                   "deps": entry["deps"]},
        "files": {name: (folder / name).read_bytes() for name in names},
        "inputs": publisher.inputs(LESSON, "preview", entry["deps"]),
        "fingerprint": fingerprint(project, graph).to_wire(),
    }
    item = next(i for i in plan.items if i.lesson == LESSON)
    return run, item, answer


def test_an_honest_answer_is_published(run_and_answer: tuple[ClusterRun, Any, dict[str, Any]]
                                       ) -> None:
    run, item, answer = run_and_answer
    problem, inputs = run._check(item, answer)
    assert problem is None and inputs == answer["inputs"]


def test_a_changed_byte_a_missing_file_or_a_stray_name_is_refused(
        run_and_answer: tuple[ClusterRun, Any, dict[str, Any]]) -> None:
    run, item, answer = run_and_answer
    flipped = copy.deepcopy(answer)
    video = bytearray(flipped["files"]["dot-a.mp4"])
    video[-1] ^= 1
    flipped["files"]["dot-a.mp4"] = bytes(video)
    assert run._check(item, flipped)[0] == ("dot-a.mp4 came back with another SHA-256 than "
                                           "the worker reported")
    short = copy.deepcopy(answer)
    short["files"]["dot-a.srt"] = short["files"]["dot-a.srt"][:-1]
    assert run._check(item, short)[0].startswith("dot-a.srt came back with")
    stray = copy.deepcopy(answer)
    stray["files"]["../../index.html"] = b"<script>"
    stray["result"]["files"] = sorted(stray["files"])
    assert "not the ones it reported" in run._check(item, stray)[0]


def test_another_fingerprint_or_other_inputs_are_refused_in_the_plans_words(
        run_and_answer: tuple[ClusterRun, Any, dict[str, Any]]) -> None:
    run, item, answer = run_and_answer
    other = copy.deepcopy(answer)
    other["fingerprint"]["tools"]["manim"] = "0.19.0"
    assert "manim" in run._check(item, other)[0] and "0.19.0 on the worker" in \
        run._check(item, other)[0]
    fonts = copy.deepcopy(answer)
    fonts["inputs"]["system"]["fonts"] = {path: "0" * 64
                                          for path in fonts["inputs"]["system"]["fonts"]}
    assert fonts["inputs"]["system"]["fonts"], "dot-a uses a font file"
    assert run._check(item, fonts)[0] == ("the inputs of dot-a it rendered from differ from "
                                         "this machine's (fonts changed)")
    old = copy.deepcopy(answer)
    old["fingerprint"]["schema"] = "collision-lessons-fingerprint/0"
    assert "runs another version of collision-lessons" in run._check(item, old)[0]
