"""The plan says which lessons render and why, from content hashes alone (nothing rendered here)."""

from __future__ import annotations

import os
import tomllib
from pathlib import Path
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples
from pipeline_helpers import FIXTURE, REPO, copy_tree

from collision_lessons.pipeline import plan as plan_module
from collision_lessons.pipeline.manifest import empty_manifest
from collision_lessons.pipeline.plan import LessonPlan, Plan, make_plan, new_inputs
from collision_lessons.pipeline.project import (
    Project,
    ProjectError,
    check_name,
    lesson_toml,
    load_project,
    read_lessons,
)

DOT_A_DEPS: dict[str, Any] = {
    "roots": [["fixture_scenes.dot_a", "DotA"], ["fixture_scenes.params", "DotAParams"]],
    "imported": [], "data": [], "system": {"fonts": [], "tex": []},
}


@pytest.mark.parametrize("name", ["dot-a", "Lesson_2", "x", "A" * 100])
def test_names_of_letters_digits_dashes_and_underscores_are_allowed(name: str) -> None:
    assert check_name(name) is None


@pytest.mark.parametrize("name", ["", "../evil", "a/b", "a.b", "..", "é", "a b", "A" * 101,
                                  "x\n", "/abs"])
def test_any_other_name_is_refused_with_what_is_allowed(name: str) -> None:
    assert "letters, digits, '-' and '_'" in (check_name(name) or "")


def test_a_name_that_could_leave_media_never_becomes_a_path(tmp_path: Path) -> None:
    project = load_project(copy_tree(FIXTURE, tmp_path / "p"))
    with pytest.raises(ProjectError, match="not allowed"):
        project.lesson_dir("../../etc", "preview")
    with pytest.raises(ProjectError, match="unknown quality"):
        project.lesson_dir("dot-a", "../x")


def test_a_bad_lesson_is_kept_with_its_problem_and_the_others_are_read(tmp_path: Path) -> None:
    root = copy_tree(FIXTURE, tmp_path / "p")
    lessons_file = root / "lessons.toml"
    lessons_file.write_text(lessons_file.read_text() + '\n[lessons."../evil"]\nscene = "DotA"\n'
                            'title = 3\ndescription = ""\n', encoding="utf-8")
    lessons = read_lessons(load_project(root))
    assert "not allowed" in (lessons["../evil"].error or "")
    assert lessons["dot-a"].error is None


def test_a_lessons_file_that_is_not_toml_is_one_clear_error(tmp_path: Path) -> None:
    root = copy_tree(FIXTURE, tmp_path / "p")
    (root / "lessons.toml").write_text("[lessons.x\n", encoding="utf-8")
    with pytest.raises(ProjectError, match="not valid TOML"):
        read_lessons(load_project(root))


def test_a_project_names_its_own_parts_or_is_refused_naming_what_is_missing(
        tmp_path: Path) -> None:
    root = copy_tree(FIXTURE, tmp_path / "p")
    settings = root / "pyproject.toml"
    full = settings.read_text(encoding="utf-8")
    settings.write_text(full.replace('loader = "fixture_scenes.params:load_lessons"\n', ""),
                        encoding="utf-8")
    with pytest.raises(ProjectError, match=r"\[tool.collision-lessons\] must name loader"):
        load_project(root)
    settings.write_text('[project]\nname = "p"\n', encoding="utf-8")
    with pytest.raises(ProjectError, match=r"has no \[tool.collision-lessons\] table"):
        load_project(root)
    settings.write_text(full.replace("[tool.collision-lessons]\n",
                                     '[tool.collision-lessons]\nlesons = "x"\n'), encoding="utf-8")
    with pytest.raises(ProjectError, match=r"unknown key\(s\) lesons"):
        load_project(root)
    settings.unlink()
    with pytest.raises(ProjectError, match=r"has no readable pyproject\.toml"):
        load_project(root)


def test_this_repository_names_its_parts_in_its_own_pyproject() -> None:
    project = load_project(REPO)
    assert project.lessons_file == REPO / "scenes" / "lessons.toml"
    assert project.loader == "scenes.kit.lessons:load_lessons"
    assert project.packages == ("collision_core", "scenes")
    assert project.artefacts == ("collision_lessons.track:write_artefact",)


_keys = st.text(alphabet=st.characters(blacklist_categories=("Cs",)), min_size=1, max_size=12)
_scalars = (st.booleans() | st.integers(-(2**63), 2**63 - 1)
            | st.floats(allow_nan=False) | st.text(alphabet=st.characters(
                blacklist_categories=("Cs",)), max_size=30))


@settings(max_examples=examples(80), deadline=None)
@given(st.dictionaries(_keys, _scalars | st.lists(_scalars, max_size=3)
                       | st.dictionaries(_keys, _scalars, max_size=3), max_size=6))
def test_a_lesson_written_back_as_toml_reads_the_same(table: dict[str, Any]) -> None:
    assert tomllib.loads(lesson_toml("dot-a", table)) == {"lessons": {"dot-a": table}}


# -- reasons ------------------------------------------------------------------------------------

def rendered_state(root: Path, quality: str = "preview") -> tuple[Project, dict[str, Any]]:
    """A manifest that says dot-a was rendered at ``quality`` from today's inputs."""
    project = load_project(root)
    lessons = read_lessons(project)
    folder = project.lesson_dir("dot-a", quality)
    folder.mkdir(parents=True)
    (folder / "dot-a.mp4").write_bytes(b"video")
    manifest = empty_manifest()
    manifest["lessons"]["dot-a"] = {quality: {
        "bytes": {"dot-a.mp4": 5}, "duration": 1.5, "deps": DOT_A_DEPS,
        "inputs": new_inputs(project, lessons["dot-a"], quality, DOT_A_DEPS),
    }}
    return project, manifest


def plan_dot_a(project: Project, manifest: dict[str, Any], quality: str = "preview",
               force: bool = False) -> LessonPlan:
    lessons = read_lessons(project)
    return make_plan(project, lessons, ["dot-a"], quality, manifest, force=force).items[0]


@pytest.fixture
def state(tmp_path: Path) -> tuple[Project, dict[str, Any]]:
    return rendered_state(copy_tree(FIXTURE, tmp_path / "p"))


def test_unchanged_inputs_are_up_to_date(state: tuple[Project, dict[str, Any]]) -> None:
    item = plan_dot_a(*state)
    assert (item.action, item.reasons) == ("up to date", ())
    assert item.expected_duration == 1.5


def test_another_quality_is_new(state: tuple[Project, dict[str, Any]]) -> None:
    assert plan_dot_a(*state, quality="720p").reasons == ("new",)


def test_force_renders_what_is_up_to_date(state: tuple[Project, dict[str, Any]]) -> None:
    assert plan_dot_a(*state, force=True).reasons == ("forced",)


def test_a_missing_output_renders_again(state: tuple[Project, dict[str, Any]]) -> None:
    project, manifest = state
    (project.lesson_dir("dot-a", "preview") / "dot-a.mp4").unlink()
    assert plan_dot_a(project, manifest).reasons == ("output missing",)


def edit(project: Project, path: str, old: str, new: str) -> None:
    file = project.root / path
    text = file.read_text(encoding="utf-8")
    assert old in text
    file.write_text(text.replace(old, new), encoding="utf-8")


@pytest.mark.parametrize(("path", "old", "new", "reasons"), [
    ("lessons.toml", "x = 1.0", "x = 1.5", ("parameters changed",)),
    ("lessons.toml", 'title = "Dot A"', 'title = "Dot A!"', ("text changed",)),
    ("fixture_core/alpha.py", "SCALE_A = 0.5", "SCALE_A = 0.6", ("core changed",)),
    ("fixture_scenes/theme.py", '"#E69F00"', '"#0072B2"', ("theme changed",)),
    ("fixture_scenes/dot_a.py", "run_time=1", "run_time=2", ("scene code changed",)),
    ("fixture_scenes/params.py", "x: float\n    pause_s", "x: float = 1.0\n    pause_s",
     ("shared code changed",)),
    ("fixture_core/alpha.py", "return x + 1.0", "return x + 2.0", ()),
    ("fixture_core/beta.py", "return -0.5 * x", "return -0.25 * x", ()),
    ("fixture_core/alpha.py", "SCALE_A = 0.5", "SCALE_A = 0.5  # a comment only", ()),
])
def test_each_change_names_its_reason(state: tuple[Project, dict[str, Any]], path: str,
                                      old: str, new: str, reasons: tuple[str, ...]) -> None:
    project, manifest = state
    edit(project, path, old, new)
    assert plan_dot_a(project, manifest).reasons == reasons


def test_a_new_manim_version_renders_again(state: tuple[Project, dict[str, Any]],
                                           monkeypatch: pytest.MonkeyPatch) -> None:
    real = plan_module.tool_versions
    monkeypatch.setattr(plan_module, "tool_versions", lambda: {**real(), "manim": "0.99.0"})
    assert plan_dot_a(*state).reasons == ("manim changed",)


def test_a_changed_font_file_renders_again(state: tuple[Project, dict[str, Any]]) -> None:
    project, manifest = state
    font = project.root / "font.ttf"
    font.write_bytes(b"glyphs")
    item = manifest["lessons"]["dot-a"]["preview"]
    item["deps"] = {**DOT_A_DEPS, "system": {"fonts": [str(font)], "tex": []}}
    item["inputs"] = new_inputs(project, read_lessons(project)["dot-a"], "preview", item["deps"])
    assert plan_dot_a(project, manifest).reasons == ()
    font.write_bytes(b"other glyphs")
    assert plan_dot_a(project, manifest).reasons == ("fonts changed",)


def test_a_changed_voice_file_renders_again(state: tuple[Project, dict[str, Any]]) -> None:
    project, manifest = state
    model = project.root / "voice.onnx"
    model.write_bytes(b"weights")
    item = manifest["lessons"]["dot-a"]["preview"]
    item["deps"] = {**DOT_A_DEPS, "system": {"fonts": [], "tex": [], "voice": [str(model)]}}
    item["inputs"] = new_inputs(project, read_lessons(project)["dot-a"], "preview", item["deps"])
    assert plan_dot_a(project, manifest).reasons == ()
    model.write_bytes(b"other weights")
    assert plan_dot_a(project, manifest).reasons == ("voice changed",)


def test_narrated_or_silent_and_the_voice_setting_are_inputs(
        state: tuple[Project, dict[str, Any]]) -> None:
    from collision_lessons.pipeline.narration import Narration

    project, manifest = state
    lessons = read_lessons(project)

    def reasons(narration: Narration) -> tuple[str, ...]:
        plan = make_plan(project, lessons, ["dot-a"], "preview", manifest, narration=narration)
        return plan.items[0].reasons

    assert reasons(Narration(voice=project.voice)) == ()
    assert reasons(Narration(enabled=False)) == ("narration changed",)
    assert reasons(Narration(voice="/voices/other.onnx")) == ("narration changed",)


def test_the_summary_counts_lessons_by_their_first_reason() -> None:
    plan = Plan("1080p", [
        LessonPlan("a", "1080p", "render", ("parameters changed", "core changed")),
        LessonPlan("b", "1080p", "render", ("core changed",)),
        LessonPlan("c", "1080p", "render", ("core changed", "theme changed")),
        *(LessonPlan(f"u{i}", "1080p", "up to date") for i in range(6)),
    ])
    assert plan.summary() == "3 to render: 1 parameters changed, 2 core changed; 6 up to date"
    assert Plan("1080p", [LessonPlan("u", "1080p", "up to date")]).summary() == (
        "nothing to render; 1 up to date")


def test_a_file_is_hashed_once_per_process_while_its_stat_is_unchanged(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    font = tmp_path / "font.ttf"
    font.write_bytes(b"a" * 100)
    reads: list[Path] = []
    real = plan_module.sha256_file
    monkeypatch.setattr(plan_module, "sha256_file", lambda p: reads.append(p) or real(p))
    first = plan_module.Hasher()(font)
    assert plan_module.Hasher()(font) == first and reads == [font]  # a second plan: no read
    # Rewritten with its old size and modification time: the change time gives it away.
    st = font.stat()
    font.write_bytes(b"b" * 100)
    os.utime(font, ns=(st.st_atime_ns, st.st_mtime_ns))
    assert plan_module.Hasher()(font) == real(font) != first
    font.unlink()
    assert plan_module.Hasher()(font) == "missing"
