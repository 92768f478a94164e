"""``imsmanifest.xml`` of a SCORM 1.2 package (IMS Content Packaging 1.1.2, ADL SCORM 1.2).

One organization with one item per lesson, in the series' order; each item launches one SCO (a
resource of ``adlcp:scormtype="sco"``: the lesson's page and every file it uses, all paths
relative to the package's root), and every SCO depends on the shared player script (a resource
of ``adlcp:scormtype="asset"``). The metadata says ``ADL SCORM`` / ``1.2`` and carries an IMS
meta-data 1.2.1 record (title, language, description). The schema files the manifest names in
``xsi:schemaLocation`` sit beside it in the package (:data:`SCHEMA_FILES`).

Identifiers are XML IDs: a prefix, then the lesson name (letters, digits, ``-``, ``_``).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

__all__ = ["SCHEMA_DIR", "SCHEMA_FILES", "Sco", "manifest_xml"]

#: The SCORM 1.2 schema files, shipped in every package at its root (schemas/README.md).
SCHEMA_DIR = Path(__file__).with_name("schemas")
SCHEMA_FILES = ("adlcp_rootv1p2.xsd", "ims_xml.xsd", "imscp_rootv1p1p2.xsd",
                "imsmd_rootv1p2p1.xsd")
_NS_CP = "http://www.imsproject.org/xsd/imscp_rootv1p1p2"
_NS_ADLCP = "http://www.adlnet.org/xsd/adlcp_rootv1p2"
_NS_MD = "http://www.imsglobal.org/xsd/imsmd_rootv1p2p1"
_LOCATIONS = (f"{_NS_CP} imscp_rootv1p1p2.xsd {_NS_MD} imsmd_rootv1p2p1.xsd "
              f"{_NS_ADLCP} adlcp_rootv1p2.xsd")
#: The resource of the shared player script.
PLAYER_RESOURCE = "RES-player"


@dataclass(frozen=True)
class Sco:
    """One lesson as a SCO: its name, title, launch file and every file it uses (paths
    relative to the package's root, the launch file among them)."""

    lesson: str
    title: str
    launch: str
    files: tuple[str, ...]

    def __post_init__(self) -> None:
        if self.launch not in self.files:
            raise ValueError(f"SCO {self.lesson!r}: its launch file {self.launch!r} must be one "
                             f"of its files ({', '.join(self.files)})")
        for path in self.files:
            if path.startswith("/") or ".." in path.split("/") or ":" in path:
                raise ValueError(f"SCO {self.lesson!r}: file {path!r} must be a relative path "
                                 "inside the package")


def _langstring(tag: str, text: str, indent: str) -> str:
    return (f"{indent}<imsmd:{tag}><imsmd:langstring xml:lang=\"en\">{escape(text)}"
            f"</imsmd:langstring></imsmd:{tag}>")


def manifest_xml(identifier: str, title: str, description: str, scos: Sequence[Sco],
                 shared: Sequence[str]) -> str:
    """The manifest of a package ``identifier`` titled ``title`` holding ``scos`` (in that
    order) and the ``shared`` files every SCO depends on."""
    if not scos:
        raise ValueError(f"package {identifier!r}: a package needs at least one lesson")
    items, resources = [], []
    for sco in scos:
        items.append(f'      <item identifier="ITEM-{sco.lesson}" identifierref="RES-{sco.lesson}" '
                     f'isvisible="true">\n        <title>{escape(sco.title)}</title>\n'
                     "      </item>")
        files = "\n".join(f"      <file href={quoteattr(path)}/>" for path in sco.files)
        resources.append(
            f'    <resource identifier="RES-{sco.lesson}" type="webcontent" '
            f'adlcp:scormtype="sco" href={quoteattr(sco.launch)}>\n{files}\n'
            f'      <dependency identifierref="{PLAYER_RESOURCE}"/>\n    </resource>')
    shared_files = "\n".join(f"      <file href={quoteattr(path)}/>" for path in shared)
    resources.append(f'    <resource identifier="{PLAYER_RESOURCE}" type="webcontent" '
                     f'adlcp:scormtype="asset">\n{shared_files}\n    </resource>')
    organization = f"ORG-{identifier}"
    newline = "\n"
    return f"""<?xml version="1.0" encoding="UTF-8"?>
<manifest identifier="MANIFEST-{identifier}"
          xmlns="{_NS_CP}"
          xmlns:adlcp="{_NS_ADLCP}"
          xmlns:imsmd="{_NS_MD}"
          xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
          xsi:schemaLocation="{_LOCATIONS}">
  <metadata>
    <schema>ADL SCORM</schema>
    <schemaversion>1.2</schemaversion>
    <imsmd:lom>
      <imsmd:general>
{_langstring("title", title, "        ")}
        <imsmd:language>en</imsmd:language>
{_langstring("description", description, "        ")}
      </imsmd:general>
    </imsmd:lom>
  </metadata>
  <organizations default="{organization}">
    <organization identifier="{organization}">
      <title>{escape(title)}</title>
{newline.join(items)}
    </organization>
  </organizations>
  <resources>
{newline.join(resources)}
  </resources>
</manifest>
"""
