"""The real lessons (the suite's preview render, narrated) as SCORM packages: every lesson's
package and the module are valid SCORM 1.2, carry the transcript the page links, and reference
nothing outside the zip."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from lxml import etree
from pipeline_helpers import copy_rendered, run_cli
from scorm_checks import CP, check_zip, scorm_schema

from collision_lessons.pipeline.project import load_project, read_lessons

pytestmark = pytest.mark.render


def test_the_real_lessons_make_valid_packages_with_their_transcripts(
        rendered_repo: Path, tmp_path: Path) -> None:
    root = copy_rendered(rendered_repo, tmp_path / "repo")
    outcome = run_cli(root, "package")
    assert outcome.code == 0, outcome.out + outcome.err
    lessons = list(read_lessons(load_project(root)))
    folder = root / "media" / "packages"
    assert sorted(p.name for p in folder.glob("*.zip")) == sorted(
        [f"{name}.zip" for name in lessons] + ["collision-lessons.zip"])
    schema = scorm_schema()
    for path in sorted(folder.glob("*.zip")):
        check_zip(path, schema)
    with zipfile.ZipFile(folder / "collision-lessons.zip") as archive:
        manifest = etree.fromstring(archive.read("imsmanifest.xml"))
        names = set(archive.namelist())
    items = manifest.findall(f"{CP}organizations/{CP}organization/{CP}item")
    assert [item.get("identifierref") for item in items] == [f"RES-{n}" for n in lessons]
    assert {f"{n}/{n}.transcript.txt" for n in lessons} <= names  # narrated, every one
