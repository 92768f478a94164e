"""The plan: every lesson's inputs at a quality, their hashes, and whether it must render.

A lesson at a quality is up to date when its manifest entry's outputs are all there and the
inputs it was rendered from hash the same today. The inputs (all content hashes, never file
times):

``lesson``    its table in the lessons file: the scene's name, the parameters, the title and
              description (hashed separately so the plan can say which changed)
``quality``   frame size and rate, and whether the frame rate is constant or variable
``modules``   per project module, the hash of the definitions the render can reach
              (:mod:`collision_lessons.pipeline.deps`, from the roots the worker recorded)
``data``      project files other than Python that the render read
``system``    the font files, the TeX programs and format files, and the voice's model and
              config files the render used
``tools``     the versions of Manim, PyAV, ManimPango, pycairo and Python
``narration`` off, or the voice setting and the versions of the speech and sound packages
              (:mod:`collision_lessons.pipeline.narration`)
``pipeline``  the code of the worker, captions, poster, web-ready and audio steps, and the
              question file's checks

A lesson never rendered at the quality is ``new``. The reasons printed are the inputs that
changed, named for the course team: "parameters changed", "core changed", "theme changed",
"scene code changed" (the scene's own module), "shared code changed" (other project code).
"""

from __future__ import annotations

import hashlib
import json
import sys
from collections import Counter
from dataclasses import dataclass, field
from importlib import metadata
from pathlib import Path
from typing import Any

from collision_lessons.pipeline.deps import ModuleGraph
from collision_lessons.pipeline.manifest import entry as manifest_entry
from collision_lessons.pipeline.narration import Narration
from collision_lessons.pipeline.project import QUALITIES, Project, RawLesson, check_lesson

__all__ = [
    "REASONS",
    "TOOLS",
    "Hasher",
    "LessonPlan",
    "Plan",
    "compare",
    "inputs_for",
    "lesson_inputs",
    "make_plan",
    "new_inputs",
    "pipeline_hash",
    "plan_lesson",
    "sha256_file",
    "tool_versions",
]

#: The reasons, in the order a lesson's first reason is chosen for the plan's counts.
REASONS = (
    "new", "output missing", "scene changed", "parameters changed", "text changed",
    "quality settings changed", "scene code changed", "core changed", "theme changed",
    "shared code changed", "data changed", "pipeline changed", "manim changed",
    "tools changed", "narration changed", "fonts changed", "TeX changed", "voice changed",
    "forced",
)
#: Distributions whose versions are inputs of every render.
TOOLS = ("manim", "av", "manimpango", "pycairo")
#: Modules of collision_lessons whose code shapes what a render writes.
RENDER_MODULES = ("pipeline.worker", "pipeline.encoder", "pipeline.captions", "pipeline.poster",
                  "pipeline.webready", "pipeline.audio", "pipeline.transcript", "track",
                  "question")
#: The system files a render recorded, by kind, and the reason a change of them gives.
SYSTEM_KINDS = {"fonts": "fonts changed", "tex": "TeX changed", "voice": "voice changed"}


def _sha(value: Any) -> str:
    text = json.dumps(value, sort_keys=True, ensure_ascii=False, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def tool_versions() -> dict[str, str]:
    versions = {"python": f"{sys.version_info.major}.{sys.version_info.minor}"}
    for name in TOOLS:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "absent"
    return versions


def pipeline_hash(project: Project, graph: ModuleGraph | None = None) -> str:
    """The code of the pipeline's render steps, and which other outputs the project writes."""
    digest = hashlib.sha256()
    # The pipeline the workers run: the project's own copy when it has one (workers put the
    # project root first on sys.path), else this one.
    here = project.root / "collision_lessons"
    if not (here / "pipeline" / "worker.py").is_file():
        here = Path(__file__).parents[1]
    for name in RENDER_MODULES:
        path = here.joinpath(*name.split(".")).with_suffix(".py")
        digest.update((graph or ModuleGraph(project, persist=False)).ast_digest(path).encode())
    digest.update(json.dumps(project.artefacts).encode())
    return digest.hexdigest()


def lesson_inputs(lesson: RawLesson) -> dict[str, str]:
    return {
        "scene": lesson.scene,
        "params": _sha(lesson.params),
        "text": _sha([lesson.title, lesson.description]),
    }


def sha256_file(path: Path) -> str:
    """The SHA-256 of the file at ``path``, read in blocks."""
    digest = hashlib.sha256()
    with path.open("rb") as stream:
        for block in iter(lambda: stream.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


#: File digests kept by this process, with the ``os.stat`` they were read under.
_DIGESTS: dict[Path, tuple[tuple[int, ...], str]] = {}
MAX_DIGESTS = 4096


def _stat_key(path: Path) -> tuple[int, ...]:
    st = path.stat()
    # Any write changes the ctime, which no tool can set back (unlike the mtime).
    return (st.st_dev, st.st_ino, st.st_size, st.st_mtime_ns, st.st_ctime_ns)


class Hasher:
    """SHA-256 of files, each read once per plan (``"missing"`` for a file that is gone); a file
    whose ``os.stat`` is what it was when this process last read it is not read again (the
    fonts and TeX files, hashed by every plan)."""

    def __init__(self) -> None:
        self._done: dict[Path, str] = {}

    def __call__(self, path: Path) -> str:
        if path not in self._done:
            try:
                self._done[path] = _digest(path)
            except OSError:
                self._done[path] = "missing"
        return self._done[path]


def _digest(path: Path) -> str:
    key = _stat_key(path)
    known = _DIGESTS.get(path)
    if known is not None and known[0] == key:
        return known[1]
    digest = sha256_file(path)
    if _stat_key(path) == key:  # not written to while it was read
        if len(_DIGESTS) >= MAX_DIGESTS:
            _DIGESTS.clear()
        _DIGESTS[path] = (key, digest)
    return digest


@dataclass(frozen=True)
class LessonPlan:
    """What happens to one lesson at one quality, and why."""

    lesson: str
    quality: str
    action: str  # "render", "up to date" or "invalid"
    reasons: tuple[str, ...] = ()
    error: str | None = None
    expected_duration: float | None = None


@dataclass
class Plan:
    quality: str
    items: list[LessonPlan] = field(default_factory=list)

    @property
    def to_render(self) -> list[LessonPlan]:
        return [item for item in self.items if item.action == "render"]

    @property
    def up_to_date(self) -> list[LessonPlan]:
        return [item for item in self.items if item.action == "up to date"]

    @property
    def invalid(self) -> list[LessonPlan]:
        return [item for item in self.items if item.action == "invalid"]

    def summary(self) -> str:
        """``3 to render: 1 parameters changed, 2 core changed; 6 up to date``."""
        counts = Counter(item.reasons[0] for item in self.to_render)
        parts = []
        if counts:
            why = ", ".join(f"{counts[r]} {r}" for r in REASONS if counts[r])
            parts.append(f"{len(self.to_render)} to render: {why}")
        else:
            parts.append("nothing to render")
        parts.append(f"{len(self.up_to_date)} up to date")
        if self.invalid:
            parts.append(f"{len(self.invalid)} invalid")
        return "; ".join(parts)


class _Context:
    """What every lesson of one plan shares: the module graph, file hashes, tool versions."""

    def __init__(self, project: Project, graph: ModuleGraph | None,
                 narration: Narration | None = None, constant_frame_rate: bool = False
                 ) -> None:
        self.project = project
        self.narration = (narration or Narration(voice=project.voice)).inputs()
        self.constant_frame_rate = constant_frame_rate
        self.graph = graph or ModuleGraph(project)
        self.hash = Hasher()
        self.tools = tool_versions()
        self.pipeline = pipeline_hash(project, self.graph)
        self._problems: dict[str, str | None] = {}

    def problem(self, lesson: RawLesson) -> str | None:
        """What is wrong with ``lesson`` (the project's loader's message), None if nothing:
        checked once per plan, without Manim."""
        if lesson.name not in self._problems:
            self._problems[lesson.name] = check_lesson(self.project, lesson)
        return self._problems[lesson.name]


def inputs_for(context: _Context, lesson: RawLesson, quality: str, deps: dict[str, Any]
               ) -> dict[str, Any]:
    """The inputs of ``lesson`` at ``quality`` today, with the depfile ``deps`` of its render."""
    project, graph = context.project, context.graph
    roots = [(str(m), str(n)) for m, n in deps.get("roots", [])]
    closure = graph.closure(roots)
    dynamic = [m for m in deps.get("imported", [])
               if graph.is_project(m) and m not in closure.digests]
    if dynamic:
        closure = graph.closure([*roots, *((m, None) for m in dynamic)])
    q = QUALITIES[quality]
    system = deps.get("system", {})
    return {
        "lesson": lesson_inputs(lesson),
        "quality": {"name": q.name, "width": q.width, "height": q.height, "fps": q.fps,
                    "frames": "constant" if context.constant_frame_rate else "variable"},
        "modules": closure.digests,
        "data": {rel: context.hash(project.root / rel) for rel in deps.get("data", [])},
        "system": {kind: {p: context.hash(Path(p)) for p in system.get(kind, [])}
                   for kind in SYSTEM_KINDS},
        "tools": context.tools,
        "narration": context.narration,
        "pipeline": context.pipeline,
    }


def compare(project: Project, old: dict[str, Any], new: dict[str, Any], scene_module: str
            ) -> list[str]:
    """The reasons ``new`` inputs differ from ``old`` ones, in :data:`REASONS` order."""
    found: list[str] = []
    old_lesson, new_lesson = old.get("lesson", {}), new["lesson"]
    for key, reason in (("scene", "scene changed"), ("params", "parameters changed"),
                        ("text", "text changed")):
        if old_lesson.get(key) != new_lesson[key]:
            found.append(reason)
    if old.get("quality") != new["quality"]:
        found.append("quality settings changed")
    old_modules, new_modules = old.get("modules", {}), new["modules"]
    for module in sorted(set(old_modules) | set(new_modules)):
        if old_modules.get(module) != new_modules.get(module):
            category = project.category(module)
            found.append("scene code changed" if module == scene_module else
                         f"{category} changed" if category else "shared code changed")
    if old.get("data") != new["data"]:
        found.append("data changed")
    if old.get("pipeline") != new["pipeline"]:
        found.append("pipeline changed")
    old_tools = old.get("tools", {})
    if old_tools.get("manim") != new["tools"]["manim"]:
        found.append("manim changed")
    elif old_tools != new["tools"]:
        found.append("tools changed")
    if old.get("narration") != new["narration"]:
        found.append("narration changed")
    old_system = old.get("system", {})
    for kind, reason in SYSTEM_KINDS.items():
        # A render from before the voice was an input recorded no voice files: none used.
        if old_system.get(kind, {} if kind == "voice" else None) != new["system"][kind]:
            found.append(reason)
    order = {reason: i for i, reason in enumerate(REASONS)}
    return sorted(dict.fromkeys(found), key=lambda r: order.get(r, len(order)))


def _outputs_present(project: Project, lesson: str, quality: str, old: dict[str, Any]) -> bool:
    folder = project.lesson_dir(lesson, quality)
    sizes = old.get("bytes", {})
    if not sizes:
        return False
    for name, size in sizes.items():
        path = folder / name
        try:
            if path.stat().st_size != size:
                return False
        except OSError:
            return False
    return True


def plan_lesson(context: _Context, lesson: RawLesson, quality: str,
                manifest: dict[str, Any], force: bool) -> LessonPlan:
    problem = context.problem(lesson)
    if problem is not None:
        return LessonPlan(lesson.name, quality, "invalid", error=problem)
    old = manifest_entry(manifest, lesson.name, quality)
    if old is None or "inputs" not in old or "deps" not in old:
        return LessonPlan(lesson.name, quality, "render", ("new",))
    reasons = []
    if not _outputs_present(context.project, lesson.name, quality, old):
        reasons.append("output missing")
    new = inputs_for(context, lesson, quality, old["deps"])
    roots = old["deps"].get("roots") or [[""]]
    reasons.extend(compare(context.project, old["inputs"], new, roots[0][0]))
    if force and not reasons:
        reasons.append("forced")
    duration = old.get("duration")
    expected = float(duration) if isinstance(duration, int | float) else None
    if reasons:
        return LessonPlan(lesson.name, quality, "render", tuple(reasons),
                          expected_duration=expected)
    return LessonPlan(lesson.name, quality, "up to date", expected_duration=expected)


def make_plan(project: Project, lessons: dict[str, RawLesson], names: list[str], quality: str,
              manifest: dict[str, Any], *, force: bool = False,
              graph: ModuleGraph | None = None, narration: Narration | None = None,
              constant_frame_rate: bool = False) -> Plan:
    """The plan for lessons ``names`` (in that order) at ``quality``, narrated as
    ``narration`` says (default: with the project's voice), at variable frame rate unless
    ``constant_frame_rate``."""
    context = _Context(project, graph, narration, constant_frame_rate)
    plan = Plan(quality)
    for name in names:
        plan.items.append(plan_lesson(context, lessons[name], quality, manifest, force))
    context.graph.save()
    return plan


def new_inputs(project: Project, lesson: RawLesson, quality: str, deps: dict[str, Any],
               graph: ModuleGraph | None = None, narration: Narration | None = None,
               constant_frame_rate: bool = False) -> dict[str, Any]:
    """The inputs to record for a finished render of ``lesson`` (with the deps it reported)."""
    return inputs_for(_Context(project, graph, narration, constant_frame_rate), lesson,
                      quality, deps)
