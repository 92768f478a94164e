"""SCORM 1.2 packages of the rendered lessons: ``media/packages/<lesson>.zip`` and the module.

``collision-lessons package`` writes, from what ``media/manifest.json`` says is rendered, one
package per lesson and one module package, ``collision-lessons.zip``, with one SCO per lesson
in the lessons file's order. Each zip holds::

    imsmanifest.xml                       (collision_lessons.scorm.manifest)
    adlcp_rootv1p2.xsd, ims_xml.xsd, imscp_rootv1p1p2.xsd, imsmd_rootv1p2p1.xsd
    lesson-player.js                      the player script, shared by the SCOs
    <lesson>/index.html                   the launch file: the lesson's page, SCORM on
    <lesson>/<lesson>.mp4, .vtt, .png     video, captions, poster
    <lesson>/<lesson>.transcript.txt      (narrated lessons)

Every path is relative and inside the zip. The quality of a lesson is the page's (the first
rendered of :data:`collision_lessons.pipeline.page.PAGE_QUALITIES`) unless one is asked for.

Only what changed is rebuilt: a package's inputs are the SHA-256 of every entry it would hold
(the copied files, and the page and manifest as generated: so the lessons' texts, questions and
the generator code all count) and the code of this module (how the zip is written). They are
recorded in ``media/packages/packages.json``; a package whose inputs hash the same and whose
zip is there as written is up to date and is not touched. A file's SHA-256 is kept there too
with its ``os.stat`` (size, inode, mtime, ctime: any write changes the ctime), so an unchanged
video is not read again.

A zip is the same bytes for the same inputs: entries sorted by name, fixed timestamps
(:data:`ZIP_TIME`) and modes, stored (video, poster) or deflated (text). It is written to a
temporary file beside it, flushed, then renamed over the old one.
"""

from __future__ import annotations

import ast
import hashlib
import json
import os
import tempfile
import time
import zipfile
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from collision_lessons.pipeline.lock import MediaLock
from collision_lessons.pipeline.manifest import read_manifest, write_json_atomic
from collision_lessons.pipeline.page import (
    PAGE_INTRO,
    PAGE_QUALITIES,
    PAGE_TITLE,
    lesson_page_html,
    page_quality,
    player_script,
)
from collision_lessons.pipeline.project import (
    QUALITIES,
    Project,
    ProjectError,
    RawLesson,
    read_lessons,
)
from collision_lessons.pipeline.transcript import TRANSCRIPT_SUFFIX
from collision_lessons.question import QUESTION_SUFFIX, Question, QuestionError, read_question
from collision_lessons.scorm.manifest import SCHEMA_DIR, SCHEMA_FILES, Sco, manifest_xml

__all__ = [
    "MODULE_PACKAGE",
    "RECORD_FORMAT",
    "ZIP_TIME",
    "PackageOptions",
    "PackagePlan",
    "PackageResult",
    "Planned",
    "package",
    "packages_dir",
    "plan_packages",
    "refresh_packages",
]

#: The module package's name (``media/packages/collision-lessons.zip``).
MODULE_PACKAGE = "collision-lessons"
RECORD_NAME = "packages.json"
RECORD_FORMAT = "collision-lessons-packages/1"
#: The time of every zip entry: the earliest a zip can hold, so that no build time shows.
ZIP_TIME = (1980, 1, 1, 0, 0, 0)
#: Entries already compressed: stored as they are.
_STORED = (".mp4", ".png")
#: A lesson's files that go into its SCO, by kind: the suffix, and whether it must exist.
_LESSON_FILES = ((".mp4", True), (".vtt", False), (".png", False), (TRANSCRIPT_SUFFIX, False))
#: What a changed entry is called in the plan's reasons.
_KINDS = ((".mp4", "video changed"), (".vtt", "captions changed"), (".png", "poster changed"),
          (TRANSCRIPT_SUFFIX, "transcript changed"), ("index.html", "page changed"),
          ("imsmanifest.xml", "package manifest changed"),
          ("lesson-player.js", "player script changed"), (".xsd", "schemas changed"))
_SHARED_SCRIPT = "lesson-player.js"


def packages_dir(project: Project) -> Path:
    """``media/packages``."""
    return project.media / "packages"


def _code_digest() -> str:
    """This module's code (its syntax tree: comments and formatting do not count)."""
    source = Path(__file__).read_bytes()
    return hashlib.sha256(ast.dump(ast.parse(source)).encode()).hexdigest()


def _sha(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def _file_sha(path: Path) -> str:
    with path.open("rb") as stream:
        return hashlib.file_digest(stream, "sha256").hexdigest()


class _Files:
    """SHA-256 of source files, reusing those recorded under the same ``os.stat``."""

    def __init__(self, known: dict[str, Any]) -> None:
        self.known = known
        self.seen: dict[str, Any] = {}

    def __call__(self, path: Path) -> str:
        key = str(path)
        st = path.stat()
        stat = [st.st_size, st.st_ino, st.st_mtime_ns, st.st_ctime_ns]
        old = self.known.get(key)
        if isinstance(old, dict) and old.get("stat") == stat and isinstance(old.get("sha256"), str):
            digest: str = old["sha256"]
        else:
            digest = _file_sha(path)
        self.seen[key] = {"stat": stat, "sha256": digest}
        return digest


@dataclass(frozen=True)
class _Entry:
    """One entry of a zip: generated ``data``, or a copy of the file at ``source``."""

    name: str
    sha256: str
    data: bytes | None = None
    source: Path | None = None


@dataclass(frozen=True)
class Planned:
    """One package: its file name, lessons, what happens to it and why."""

    name: str
    lessons: tuple[str, ...]
    action: str  # "build", "up to date" or "failed"
    reasons: tuple[str, ...] = ()
    error: str | None = None
    entries: tuple[_Entry, ...] = ()
    inputs: dict[str, Any] = field(default_factory=dict)
    #: The quality asked for (None: the page's), and each lesson's quality in the package.
    quality: str | None = None
    qualities: tuple[str, ...] = ()

    @property
    def file(self) -> str:
        return f"{self.name}.zip"


@dataclass
class PackagePlan:
    quality: str | None
    items: list[Planned] = field(default_factory=list)
    removed: list[str] = field(default_factory=list)
    hashes: dict[str, Any] = field(default_factory=dict)

    def of(self, action: str) -> list[Planned]:
        return [item for item in self.items if item.action == action]

    def summary(self) -> str:
        """``2 to build: 1 new, 1 video changed; 9 up to date; 1 failed``."""
        build = self.of("build")
        if build:
            counts: dict[str, int] = {}
            for item in build:
                counts[item.reasons[0]] = counts.get(item.reasons[0], 0) + 1
            parts = [f"{len(build)} to build: "
                     + ", ".join(f"{n} {reason}" for reason, n in counts.items())]
        else:
            parts = ["nothing to build"]
        parts.append(f"{len(self.of('up to date'))} up to date")
        if self.of("failed"):
            parts.append(f"{len(self.of('failed'))} failed")
        return "; ".join(parts)


@dataclass(frozen=True)
class PackageOptions:
    """What ``collision-lessons package`` was asked: the lessons (none: all of them, and the
    module package), the quality (None: the page's), a dry run, waiting for the lock."""

    lessons: tuple[str, ...] = ()
    quality: str | None = None
    dry_run: bool = False
    wait: bool = True

    def __post_init__(self) -> None:
        if self.quality is not None and self.quality not in QUALITIES:
            raise ProjectError(f"--quality {self.quality!r} is not a quality; choose one of "
                               f"{', '.join(QUALITIES)}")


@dataclass
class PackageResult:
    plan: PackagePlan
    built: list[str] = field(default_factory=list)
    failed: dict[str, str] = field(default_factory=dict)
    seconds: float = 0.0

    @property
    def exit_code(self) -> int:
        return 1 if self.failed else 0

    def summary(self) -> str:
        return (f"built {len(self.built)}, up to date {len(self.plan.of('up to date'))}, "
                f"failed {len(self.failed)} in {self.seconds:.1f} s")


def _read_record(project: Project) -> dict[str, Any]:
    path = packages_dir(project) / RECORD_NAME
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        return {"format": RECORD_FORMAT, "packages": {}, "files": {}}
    if not isinstance(data, dict) or data.get("format") != RECORD_FORMAT:
        return {"format": RECORD_FORMAT, "packages": {}, "files": {}}
    for key in ("packages", "files"):
        if not isinstance(data.get(key), dict):
            data[key] = {}
    return data


def _render_hint(name: str, quality: str | None) -> str:
    at = f" --quality {quality}" if quality else ""
    return f"render it with `collision-lessons render {name}{at}`"


@dataclass(frozen=True)
class _Lesson:
    lesson: RawLesson
    quality: str
    item: dict[str, Any]
    folder: Path
    question: Question | None


def _source(project: Project, manifest: dict[str, Any], lesson: RawLesson,
            quality: str | None) -> _Lesson:
    """What lesson ``lesson`` brings into a package; :class:`ValueError` says what is missing
    and how to make it."""
    name = lesson.name
    if lesson.error is not None:
        raise ValueError(f"lesson {name} is invalid ({lesson.error}); fix it in the lessons file")
    rendered = {q: item for q, item in manifest["lessons"].get(name, {}).items()
                if isinstance(item, dict)}
    if quality is None:
        chosen = page_quality({q: i for q, i in rendered.items() if q in PAGE_QUALITIES})
        if chosen is None:
            raise ValueError(f"{name} is not rendered at any of {', '.join(PAGE_QUALITIES)}: "
                             + _render_hint(name, None))
    else:
        if quality not in rendered:
            raise ValueError(f"{name} is not rendered at {quality}: "
                             + _render_hint(name, quality))
        chosen = quality
    item = rendered[chosen]
    folder = project.lesson_dir(name, chosen)
    sizes = item.get("bytes", {})
    for file, size in sizes.items():
        path = folder / file
        try:
            if path.stat().st_size != size:
                raise ValueError(f"{name}: {project.relative(path)} is not the file the render "
                                 f"wrote (its size changed): " + _render_hint(name, chosen))
        except FileNotFoundError:
            raise ValueError(f"{name}: {project.relative(path)} is missing: "
                             + _render_hint(name, chosen)) from None
    question = None
    if f"{name}{QUESTION_SUFFIX}" in sizes:
        try:
            question = read_question(folder / f"{name}{QUESTION_SUFFIX}",
                                     float(item.get("duration", 0.0)) or None)
        except QuestionError as error:
            raise ValueError(f"{name}: {error}") from None
    return _Lesson(lesson, chosen, item, folder, question)


def _entries(project: Project, name: str, title: str, description: str,
             sources: list[_Lesson], digest: Callable[[Path], str]) -> list[_Entry]:
    script = player_script().encode()
    entries = [_Entry(_SHARED_SCRIPT, _sha(script), data=script)]
    for schema in SCHEMA_FILES:
        data = (SCHEMA_DIR / schema).read_bytes()
        entries.append(_Entry(schema, _sha(data), data=data))
    scos = []
    for source in sources:
        lesson = source.lesson.name
        files = []
        page = lesson_page_html(source.lesson, source.item, source.question,
                                script_href=f"../{_SHARED_SCRIPT}").encode()
        files.append(_Entry(f"{lesson}/index.html", _sha(page), data=page))
        for suffix, required in _LESSON_FILES:
            path = source.folder / f"{lesson}{suffix}"
            if f"{lesson}{suffix}" not in source.item.get("bytes", {}):
                if required:
                    raise ValueError(f"{lesson}: the manifest records no {lesson}{suffix}: "
                                     + _render_hint(lesson, source.quality))
                continue
            files.append(_Entry(f"{lesson}/{lesson}{suffix}", digest(path), source=path))
        entries.extend(files)
        scos.append(Sco(lesson, source.lesson.title, f"{lesson}/index.html",
                        tuple(entry.name for entry in files)))
    xml = manifest_xml(name, title, description, scos, [_SHARED_SCRIPT]).encode()
    entries.append(_Entry("imsmanifest.xml", _sha(xml), data=xml))
    return sorted(entries, key=lambda entry: entry.name)


def _reasons(old: dict[str, Any] | None, inputs: dict[str, Any], zip_path: Path) -> list[str]:
    if old is None:
        return ["new"]
    reasons = []
    try:
        if zip_path.stat().st_size != old.get("bytes"):
            reasons.append("package changed on disk")
    except FileNotFoundError:
        reasons.append("package missing")
    old_inputs = old.get("inputs", {})
    if old_inputs.get("code") != inputs["code"]:
        reasons.append("packager changed")
    old_entries, new_entries = old_inputs.get("entries", {}), inputs["entries"]
    if set(old_entries) != set(new_entries):
        reasons.append("files added or removed")
    for entry in sorted(set(old_entries) & set(new_entries)):
        if old_entries[entry] != new_entries[entry]:
            reasons.append(next((why for end, why in _KINDS if entry.endswith(end)),
                                "files changed"))
    return list(dict.fromkeys(reasons))


def plan_packages(project: Project, lessons: dict[str, RawLesson], manifest: dict[str, Any],
                  names: tuple[str, ...] = (), quality: str | None = None) -> PackagePlan:
    """What to build for ``names`` (none: every lesson, and the module package)."""
    unknown = [name for name in names if name not in lessons]
    if unknown:
        raise ProjectError(f"unknown lesson(s) {', '.join(map(repr, unknown))}; lessons: "
                           f"{', '.join(lessons)}")
    record = _read_record(project)
    digest = _Files(record["files"])
    plan = PackagePlan(quality)
    wanted = list(dict.fromkeys(names)) if names else list(lessons)
    sources: dict[str, _Lesson | str] = {}
    for name in (lessons if not names else wanted):
        try:
            sources[name] = _source(project, manifest, lessons[name], quality)
        except ValueError as error:
            sources[name] = str(error)
    groups: list[tuple[str, tuple[str, ...], str, str]] = [
        (name, (name,), lessons[name].title, lessons[name].description) for name in wanted]
    if not names:
        groups.append((MODULE_PACKAGE, tuple(lessons), PAGE_TITLE, PAGE_INTRO))
    code = _code_digest()
    for package_name, members, title, description in groups:
        problems = [s for s in (sources[m] for m in members) if isinstance(s, str)]
        if problems:
            plan.items.append(Planned(package_name, members, "failed",
                                      error="; ".join(problems), quality=quality))
            continue
        found = [s for s in (sources[m] for m in members) if isinstance(s, _Lesson)]
        try:
            entries = _entries(project, package_name, title, description, found, digest)
        except ValueError as error:
            plan.items.append(Planned(package_name, members, "failed", error=str(error),
                                      quality=quality))
            continue
        inputs = {"code": code, "entries": {e.name: e.sha256 for e in entries}}
        zip_path = packages_dir(project) / f"{package_name}.zip"
        reasons = _reasons(record["packages"].get(f"{package_name}.zip"), inputs, zip_path)
        plan.items.append(Planned(package_name, members, "build" if reasons else "up to date",
                                  tuple(reasons), entries=tuple(entries), inputs=inputs,
                                  quality=quality, qualities=tuple(s.quality for s in found)))
    if not names:
        plan.removed = sorted(
            file for file in record["packages"]
            if file.removesuffix(".zip") not in lessons
            and file != f"{MODULE_PACKAGE}.zip")
    plan.hashes = digest.seen
    return plan


def _write_zip(path: Path, entries: tuple[_Entry, ...]) -> None:
    """The zip of ``entries`` at ``path``, whole or not at all (temporary file, then rename)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        os.fchmod(fd, 0o644)  # an LMS's upload form or a web server must be able to read it
        with os.fdopen(fd, "wb") as stream:
            with zipfile.ZipFile(stream, "w") as archive:
                for entry in entries:
                    info = zipfile.ZipInfo(entry.name, date_time=ZIP_TIME)
                    info.create_system = 3  # Unix, so the mode below is read
                    info.external_attr = 0o100644 << 16
                    info.compress_type = (zipfile.ZIP_STORED if entry.name.endswith(_STORED)
                                          else zipfile.ZIP_DEFLATED)
                    if entry.data is not None:
                        archive.writestr(info, entry.data, compresslevel=9)
                        continue
                    assert entry.source is not None
                    info.file_size = entry.source.stat().st_size
                    with entry.source.open("rb") as source, archive.open(info, "w") as target:
                        while block := source.read(1 << 20):
                            target.write(block)
            stream.flush()
            os.fsync(stream.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    folder = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(folder)
    finally:
        os.close(folder)


def _size(size: int) -> str:
    return f"{size / 1e6:.1f} MB" if size >= 100_000 else f"{size / 1e3:.0f} kB"


def _describe(plan: PackagePlan) -> str:
    rule = (f"quality {plan.quality}" if plan.quality
            else f"the page's quality: the first rendered of {', '.join(PAGE_QUALITIES)}")
    return f"packages: {plan.summary()} ({rule})"


def _build(project: Project, plan: PackagePlan, line: Callable[[str], None],
           result: PackageResult, *, prefix: str = "") -> None:
    """Build the plan's packages, record each as it is written, delete the removed ones."""
    folder = packages_dir(project)
    record = _read_record(project)
    before = json.dumps(record, sort_keys=True)
    record["files"].update(plan.hashes)
    record["files"] = {path: seen for path, seen in record["files"].items()
                       if Path(path).is_file()}  # the files of lessons gone or re-rendered
    for file in plan.removed:
        (folder / file).unlink(missing_ok=True)
        record["packages"].pop(file, None)
        line(f"{prefix}removed {file}: its lesson is no longer in {project.lessons_file.name}")
    todo = plan.of("build")
    for number, item in enumerate(todo, 1):
        started = time.perf_counter()
        path = folder / item.file
        _write_zip(path, item.entries)
        size = path.stat().st_size
        record["packages"][item.file] = {
            "lessons": dict(zip(item.lessons, item.qualities, strict=True)),
            "quality": item.quality,
            "bytes": size,
            "sha256": _file_sha(path),
            "inputs": item.inputs,
        }
        write_json_atomic(folder / RECORD_NAME, record)
        result.built.append(item.file)
        count = len(item.lessons)
        line(f"{prefix}[{number}/{len(todo)}] built {item.file}: {count} "
             f"lesson{'s' if count != 1 else ''}, {_size(size)} in "
             f"{time.perf_counter() - started:.1f} s")
    for item in plan.of("up to date"):
        entry = record["packages"].get(item.file)
        if isinstance(entry, dict):
            entry["quality"] = item.quality
    if json.dumps(record, sort_keys=True) != before:
        write_json_atomic(folder / RECORD_NAME, record)


def package(project: Project, options: PackageOptions, line: Callable[[str], None]
            ) -> PackageResult:
    """``collision-lessons package``: plan, then (unless a dry run) build what is out of date,
    with the lock on ``media/`` held (a render cannot change the files while they are read)."""
    started = time.perf_counter()
    lessons = read_lessons(project)
    if options.dry_run:
        manifest, warning = read_manifest(project.manifest_path)
        if warning:
            line(f"warning: {warning}")
        plan = plan_packages(project, lessons, manifest, options.lessons, options.quality)
        _report(plan, line, detailed=True)
        result = PackageResult(plan, failed={i.file: i.error or "" for i in plan.of("failed")})
        result.seconds = time.perf_counter() - started
        return result
    with MediaLock(project).acquire(wait=options.wait, on_wait=line):
        manifest, warning = read_manifest(project.manifest_path)
        if warning:
            line(f"warning: {warning}")
        plan = plan_packages(project, lessons, manifest, options.lessons, options.quality)
        _report(plan, line, detailed=False)
        result = PackageResult(plan, failed={i.file: i.error or "" for i in plan.of("failed")})
        _build(project, plan, line, result)
    result.seconds = time.perf_counter() - started
    return result


def _report(plan: PackagePlan, line: Callable[[str], None], *, detailed: bool) -> None:
    line(_describe(plan))
    for item in plan.items:
        if item.action == "build" and detailed:
            line(f"  build       {item.file}: {', '.join(item.reasons)}")
        elif item.action == "up to date" and detailed:
            line(f"  up to date  {item.file}")
        elif item.action == "failed":
            line(f"  failed      {item.file}: {item.error}")
    for file in plan.removed:
        if detailed:
            line(f"  remove      {file}: its lesson is no longer in the lessons file")


def refresh_packages(project: Project, lessons: dict[str, RawLesson], manifest: dict[str, Any],
                     line: Callable[[str], None]) -> None:
    """After a render that published something (its caller holds the lock): rebuild the
    packages ``package`` built before whose inputs changed, at the quality each was built
    with. A package that cannot be rebuilt is reported and left as it was."""
    record = _read_record(project)
    if not record["packages"]:
        return
    by_quality: dict[str | None, list[str]] = {}
    module_quality: tuple[bool, str | None] = (False, None)
    for file, entry in record["packages"].items():
        name = file.removesuffix(".zip")
        quality = entry.get("quality") if isinstance(entry, dict) else None
        quality = quality if quality in QUALITIES else None
        if name == MODULE_PACKAGE:
            module_quality = (True, quality)
        elif name in lessons:
            by_quality.setdefault(quality, []).append(name)
    result = PackageResult(PackagePlan(None))
    for quality, names in by_quality.items():
        plan = plan_packages(project, lessons, manifest, tuple(names), quality)
        _refresh(project, plan, line, result)
    if module_quality[0]:
        plan = plan_packages(project, lessons, manifest, (), module_quality[1])
        plan.items = [item for item in plan.items if item.name == MODULE_PACKAGE]
        _refresh(project, plan, line, result)


def _refresh(project: Project, plan: PackagePlan, line: Callable[[str], None],
             result: PackageResult) -> None:
    for item in plan.of("failed"):
        line(f"package: could not rebuild {item.file} ({item.error}); it is left as it was")
    if plan.of("build") or plan.removed:
        _build(project, plan, line, result, prefix="package: ")
