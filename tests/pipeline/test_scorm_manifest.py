"""Every package's imsmanifest.xml is valid SCORM 1.2 (IMS Content Packaging 1.1.2, the ADL
extensions, IMS meta-data 1.2.1: their own XSDs, with lxml), names only files the zip holds,
and the zip references nothing outside itself (tests/scorm_checks.py)."""

from __future__ import annotations

import hashlib
import zipfile
from pathlib import Path

import pytest
from lxml import etree
from pipeline_helpers import copy_rendered, run_cli
from scorm_checks import check_files, check_manifest, scorm_schema

from collision_lessons.scorm.manifest import SCHEMA_DIR, SCHEMA_FILES

pytestmark = pytest.mark.render


@pytest.fixture(scope="module")
def schema() -> etree.XMLSchema:
    return scorm_schema()


@pytest.fixture(scope="module")
def zips(rendered_fixture: Path, tmp_path_factory: pytest.TempPathFactory) -> list[Path]:
    root = copy_rendered(rendered_fixture, tmp_path_factory.mktemp("scorm") / "project")
    outcome = run_cli(root, "package")
    assert outcome.code == 0, outcome.out + outcome.err
    found = sorted((root / "media" / "packages").glob("*.zip"))
    assert [p.name for p in found] == ["collision-lessons.zip", "dot-a.zip", "dot-b.zip",
                                       "formula.zip"]
    return found


def test_the_schema_files_are_the_ones_their_readme_names() -> None:
    readme = (SCHEMA_DIR / "README.md").read_text(encoding="utf-8")
    for name in SCHEMA_FILES:
        digest = hashlib.sha256((SCHEMA_DIR / name).read_bytes()).hexdigest()
        assert f"| `{name}` |" in readme and f"`{digest}`" in readme, name


def test_every_manifest_is_valid_scorm_1_2(zips: list[Path], schema: etree.XMLSchema) -> None:
    for path in zips:
        with zipfile.ZipFile(path) as archive:
            check_manifest(path, etree.fromstring(archive.read("imsmanifest.xml")), schema)


@pytest.mark.parametrize(("old", "new"), [
    ('adlcp:scormtype="sco"', 'adlcp:scormtype="lesson"'),
    ('<organizations default="ORG-dot-a">', '<organizations>\n<foo/>'),
    ("<schemaversion>1.2</schemaversion>", "<schemaversion>1.2</schemaversion><extra/>"),
    ('xml:lang="en"', 'xml:lang="not a language"'),
])
def test_the_schemas_refuse_a_manifest_that_breaks_them(zips: list[Path], schema: etree.XMLSchema,
                                                        old: str, new: str) -> None:
    with zipfile.ZipFile(zips[1]) as archive:  # dot-a.zip
        text = archive.read("imsmanifest.xml").decode()
    assert old in text
    broken = etree.fromstring(text.replace(old, new, 1).encode())
    assert not schema.validate(broken)


def test_every_file_the_manifest_names_is_in_the_zip_and_nothing_outside_is_referenced(
        zips: list[Path]) -> None:
    for path in zips:
        check_files(path)
