"""Checks of a SCORM 1.2 package, shared by the package tests: its manifest against the SCORM
1.2 schemas (lxml), and its files (everything named is there, nothing outside is referenced)."""

from __future__ import annotations

import posixpath
import re
import zipfile
from collections.abc import Iterator
from html.parser import HTMLParser
from pathlib import Path
from typing import Any

from lxml import etree

from collision_lessons.scorm.manifest import SCHEMA_DIR, SCHEMA_FILES

__all__ = ["ADLCP", "CORRECTIONS", "CP", "check_files", "check_manifest", "check_zip",
           "scorm_schema"]

CP = "{http://www.imsproject.org/xsd/imscp_rootv1p1p2}"
ADLCP = "{http://www.adlnet.org/xsd/adlcp_rootv1p2}"
#: The two defects of the 2001 schema files that libxml2 refuses (schemas/README.md),
#: corrected in memory: each replacement must match exactly once.
CORRECTIONS = {
    "ims_xml.xsd": ('xmlns="http://www.w3.org/XML/1998/namespace"', ""),
    "imsmd_rootv1p2p1.xsd": ('namespace="##any"', 'namespace="##other"'),
}
_DRIVER = b"""<xsd:schema xmlns:xsd="http://www.w3.org/2001/XMLSchema">
  <xsd:import namespace="http://www.imsproject.org/xsd/imscp_rootv1p1p2"
              schemaLocation="imscp_rootv1p1p2.xsd"/>
  <xsd:import namespace="http://www.adlnet.org/xsd/adlcp_rootv1p2"
              schemaLocation="adlcp_rootv1p2.xsd"/>
  <xsd:import namespace="http://www.imsglobal.org/xsd/imsmd_rootv1p2p1"
              schemaLocation="imsmd_rootv1p2p1.xsd"/>
</xsd:schema>"""


class _Corrected(etree.Resolver):  # type: ignore[misc]
    def resolve(self, url: str, pubid: str, context: Any) -> Any:
        name = posixpath.basename(url)
        if name not in SCHEMA_FILES:
            raise AssertionError(f"the schemas reach for a file outside them: {url}")
        text = (SCHEMA_DIR / name).read_text(encoding="utf-8")
        if name in CORRECTIONS:
            old, new = CORRECTIONS[name]
            assert text.count(old) == 1, (name, old)
            text = text.replace(old, new)
        return self.resolve_string(text, context)


def scorm_schema() -> etree.XMLSchema:
    """The SCORM 1.2 schemas (IMS CP 1.1.2 with ADL's extensions, IMS meta-data 1.2.1)."""
    parser = etree.XMLParser(no_network=True)
    parser.resolvers.add(_Corrected())
    driver = etree.fromstring(_DRIVER, parser, base_url=str(SCHEMA_DIR / "driver.xsd"))
    return etree.XMLSchema(driver)


def check_manifest(path: Path, manifest: etree._Element, schema: etree.XMLSchema) -> None:
    """``manifest`` (of the zip at ``path``) is valid SCORM 1.2 with a SCO per item."""
    assert schema.validate(manifest), (path.name, schema.error_log)
    metadata = manifest.find(f"{CP}metadata")
    assert metadata is not None
    assert metadata.findtext(f"{CP}schema") == "ADL SCORM"
    assert metadata.findtext(f"{CP}schemaversion") == "1.2"
    resources = manifest.findall(f"{CP}resources/{CP}resource")
    scos = [r for r in resources if r.get(f"{ADLCP}scormtype") == "sco"]
    items = manifest.findall(f".//{CP}item")
    assert len(scos) == len(items) >= 1, path.name
    assert {i.get("identifierref") for i in items} == {r.get("identifier") for r in scos}


def _manifest_files(manifest: etree._Element) -> Iterator[str]:
    for resource in manifest.iter(f"{CP}resource"):
        if resource.get("href"):
            yield resource.get("href")
        for file in resource.iter(f"{CP}file"):
            yield file.get("href")


class _Links(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.links: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.links += [value for name, value in attrs
                       if name in ("src", "href", "poster", "data") and value is not None]


def check_files(path: Path) -> None:
    """Every file the manifest of the zip at ``path`` names is in it, every entry is named (or
    is a control file), and no page links anything outside the zip."""
    with zipfile.ZipFile(path) as archive:
        names = set(archive.namelist())
        manifest = etree.fromstring(archive.read("imsmanifest.xml"))
        named = set(_manifest_files(manifest))
        assert named <= names, (path.name, named - names)
        control = {"imsmanifest.xml", *SCHEMA_FILES}
        assert names - named == control, path.name  # every other entry is in a resource
        for location in manifest.get(
                "{http://www.w3.org/2001/XMLSchema-instance}schemaLocation").split()[1::2]:
            assert location in names
        pages = [n for n in names if n.endswith(".html")]
        assert pages
        for page in pages:
            parser = _Links()
            parser.feed(archive.read(page).decode())
            assert parser.links, page
            for link in parser.links:
                if link == "data:,":  # the page's empty icon, not a file
                    continue
                assert not re.match(r"^([a-z][a-z0-9+.-]*:|/|#)", link, re.I), (page, link)
                target = posixpath.normpath(posixpath.join(posixpath.dirname(page), link))
                assert not target.startswith(".."), (page, link)
                assert target in names, (path.name, page, link)


def check_zip(path: Path, schema: etree.XMLSchema) -> None:
    """Both checks of this file on the package at ``path``."""
    with zipfile.ZipFile(path) as archive:
        check_manifest(path, etree.fromstring(archive.read("imsmanifest.xml")), schema)
    check_files(path)
