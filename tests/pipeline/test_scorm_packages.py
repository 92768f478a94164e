"""``collision-lessons package``: a SCORM zip per lesson and the module's, from what is rendered;
the same bytes for the same inputs; rebuilt only when an input changed (also by a render);
failures that name the lesson and the command that renders it."""

from __future__ import annotations

import json
import zipfile
from pathlib import Path

import pytest
from lxml import etree
from pipeline_helpers import run_cli

pytestmark = pytest.mark.render

LESSONS = ("dot-a", "dot-b", "formula")
ZIPS = ("collision-lessons.zip", "dot-a.zip", "dot-b.zip", "formula.zip")
CP = "{http://www.imsproject.org/xsd/imscp_rootv1p1p2}"


def packages(root: Path) -> Path:
    return root / "media" / "packages"


def state(root: Path) -> dict[str, tuple[int, int, bytes]]:
    """Every file in media/packages: inode, modification time, content."""
    return {p.name: (p.stat().st_ino, p.stat().st_mtime_ns, p.read_bytes())
            for p in sorted(packages(root).iterdir())}


def edit(root: Path, path: str, old: str, new: str) -> None:
    file = root / path
    text = file.read_text(encoding="utf-8")
    assert old in text, (path, old)
    file.write_text(text.replace(old, new, 1), encoding="utf-8")


def built(root: Path) -> None:
    outcome = run_cli(root, "package")
    assert outcome.code == 0, outcome.out + outcome.err


def test_package_writes_one_zip_per_lesson_and_the_module_with_a_sco_per_lesson_in_order(
        fixture_copy: Path) -> None:
    outcome = run_cli(fixture_copy, "package")
    assert outcome.code == 0, outcome.out + outcome.err
    assert "packages: 4 to build: 4 new; 0 up to date" in outcome.out
    assert "[4/4] built collision-lessons.zip: 3 lessons" in outcome.out
    assert "built 4, up to date 0, failed 0" in outcome.out
    assert sorted(p.name for p in packages(fixture_copy).glob("*.zip")) == sorted(ZIPS)
    with zipfile.ZipFile(packages(fixture_copy) / "collision-lessons.zip") as archive:
        manifest = etree.fromstring(archive.read("imsmanifest.xml"))
        names = set(archive.namelist())
    items = manifest.findall(f"{CP}organizations/{CP}organization/{CP}item")
    assert [item.get("identifierref") for item in items] == [f"RES-{n}" for n in LESSONS]
    assert {f"{n}/index.html" for n in LESSONS} <= names
    with zipfile.ZipFile(packages(fixture_copy) / "dot-b.zip") as archive:
        assert sorted(archive.namelist()) == sorted([
            "imsmanifest.xml", "lesson-player.js", "adlcp_rootv1p2.xsd", "ims_xml.xsd",
            "imscp_rootv1p1p2.xsd", "imsmd_rootv1p2p1.xsd", "dot-b/index.html",
            "dot-b/dot-b.mp4", "dot-b/dot-b.vtt", "dot-b/dot-b.png"])
        video = archive.read("dot-b/dot-b.mp4")
        page = archive.read("dot-b/index.html").decode()
    source = fixture_copy / "media" / "lessons" / "dot-b" / "preview" / "dot-b.mp4"
    assert video == source.read_bytes()
    assert '"prompt": "Which way will the dot go?"' in page  # the question, in the page
    assert '<body data-scorm="1.2">' in page


def test_the_same_inputs_give_the_same_bytes(fixture_copy: Path) -> None:
    built(fixture_copy)
    first = {name: content for name, (_, _, content) in state(fixture_copy).items()}
    for path in packages(fixture_copy).iterdir():
        path.unlink()
    built(fixture_copy)
    again = {name: content for name, (_, _, content) in state(fixture_copy).items()}
    assert {n: again[n] for n in ZIPS} == {n: first[n] for n in ZIPS}
    with zipfile.ZipFile(packages(fixture_copy) / "collision-lessons.zip") as archive:
        infos = archive.infolist()
    assert [i.filename for i in infos] == sorted(i.filename for i in infos)
    assert {i.date_time for i in infos} == {(1980, 1, 1, 0, 0, 0)}
    assert {i.external_attr >> 16 for i in infos} == {0o100644}
    stored = {i.filename.rsplit(".", 1)[-1] for i in infos if i.compress_type == zipfile.ZIP_STORED}
    assert stored == {"mp4", "png"}


def test_a_second_package_with_nothing_changed_writes_nothing(fixture_copy: Path) -> None:
    built(fixture_copy)
    before = state(fixture_copy)
    outcome = run_cli(fixture_copy, "package")
    assert outcome.code == 0, outcome.out + outcome.err
    assert "packages: nothing to build; 4 up to date" in outcome.out
    assert "built 0, up to date 4, failed 0" in outcome.out
    assert state(fixture_copy) == before  # not even packages.json is written again


def test_a_changed_input_rebuilds_the_packages_that_hold_it_and_no_other(
        fixture_copy: Path) -> None:
    built(fixture_copy)
    before = state(fixture_copy)
    edit(fixture_copy, "lessons.toml", "A dot placed by formula_b.", "A dot placed by beta.")
    dry = run_cli(fixture_copy, "package", "--dry-run")
    assert "packages: 2 to build: 2 page changed; 2 up to date" in dry.out
    assert "  build       dot-b.zip: page changed" in dry.out
    assert "  build       collision-lessons.zip: page changed" in dry.out
    assert state(fixture_copy) == before  # a dry run writes nothing
    outcome = run_cli(fixture_copy, "package")
    assert outcome.code == 0, outcome.out + outcome.err
    after = state(fixture_copy)
    assert {n for n in ZIPS if after[n] != before[n]} == {"dot-b.zip", "collision-lessons.zip"}
    with zipfile.ZipFile(packages(fixture_copy) / "dot-b.zip") as archive:
        assert "A dot placed by beta." in archive.read("dot-b/index.html").decode()


def test_a_render_rebuilds_the_packages_of_the_lessons_it_rendered(fixture_copy: Path) -> None:
    built(fixture_copy)
    before = state(fixture_copy)
    edit(fixture_copy, "lessons.toml", "x = 1.0", "x = 2.0")  # dot-a's parameter
    outcome = run_cli(fixture_copy, "render", "--quality", "preview")
    assert outcome.code == 0, outcome.out + outcome.err
    assert "package: [1/1] built dot-a.zip" in outcome.out
    assert "package: [1/1] built collision-lessons.zip" in outcome.out
    after = state(fixture_copy)
    assert {n for n in ZIPS if after[n] != before[n]} == {"dot-a.zip", "collision-lessons.zip"}
    again = run_cli(fixture_copy, "package")
    assert "packages: nothing to build; 4 up to date" in again.out


def test_a_lesson_not_rendered_fails_its_packages_naming_the_command_that_renders_it(
        fixture_copy: Path) -> None:
    with (fixture_copy / "lessons.toml").open("a", encoding="utf-8") as lessons:
        lessons.write('\n[lessons.dot-c]\nscene = "DotA"\ntitle = "C"\ndescription = "C"\n'
                      "[lessons.dot-c.params]\nx = 3.0\npause_s = 0.0\n")
    outcome = run_cli(fixture_copy, "package")
    assert outcome.code == 1
    hint = ("dot-c is not rendered at any of 1080p, 1080p60, 720p, 4k, preview: render it "
            "with `collision-lessons render dot-c`")
    assert f"failed dot-c.zip: {hint}" in outcome.out
    assert f"failed collision-lessons.zip: {hint}" in outcome.out
    assert "built 3, up to date 0, failed 2" in outcome.out
    assert sorted(p.name for p in packages(fixture_copy).glob("*.zip")) == [
        "dot-a.zip", "dot-b.zip", "formula.zip"]
    at = run_cli(fixture_copy, "package", "--lesson", "dot-a", "--quality", "720p")
    assert at.code == 1
    assert ("failed dot-a.zip: dot-a is not rendered at 720p: render it with "
            "`collision-lessons render dot-a --quality 720p`") in at.out


def test_lesson_packages_only_the_lessons_named(fixture_copy: Path) -> None:
    outcome = run_cli(fixture_copy, "package", "--lesson", "formula", "--lesson", "dot-a")
    assert outcome.code == 0, outcome.out + outcome.err
    assert sorted(p.name for p in packages(fixture_copy).glob("*.zip")) == [
        "dot-a.zip", "formula.zip"]
    record = json.loads((packages(fixture_copy) / "packages.json").read_text(encoding="utf-8"))
    assert record["packages"]["dot-a.zip"]["lessons"] == {"dot-a": "preview"}
    unknown = run_cli(fixture_copy, "package", "--lesson", "nope")
    assert unknown.code == 2
    assert "unknown lesson(s) 'nope'; lessons: dot-a, dot-b, formula" in unknown.err


def test_a_lesson_gone_from_the_lessons_file_loses_its_package(fixture_copy: Path) -> None:
    built(fixture_copy)
    text = (fixture_copy / "lessons.toml").read_text(encoding="utf-8")
    start = text.index("[lessons.formula]")
    (fixture_copy / "lessons.toml").write_text(text[:start], encoding="utf-8")
    outcome = run_cli(fixture_copy, "package")
    assert outcome.code == 0, outcome.out + outcome.err
    assert "removed formula.zip: its lesson is no longer in lessons.toml" in outcome.out
    assert sorted(p.name for p in packages(fixture_copy).glob("*.zip")) == [
        "collision-lessons.zip", "dot-a.zip", "dot-b.zip"]
