"""What a machine would render with: its project code, tools and pipeline, hashed.

A cluster worker renders from its own checkout of the project (workers share no file system
with the client). Before a worker renders a lesson it computes its :class:`Fingerprint`; the
client's must be the same, else the worker is refused (:func:`differences` says in what way,
in the plan's words: ``core: collision_core.two_body differs``). After the render the worker
also hashes the lesson's inputs exactly as the plan does (:func:`collision_lessons.pipeline.
plan.new_inputs`: the definitions reached, data, fonts and TeX files, tools), and the client
publishes the video only if its own hashes of the same depfile agree.

The fingerprint is stricter than a lesson's inputs: every project module counts, whether or not
the lesson reaches it (comments and formatting do not: a module is hashed by its syntax tree,
as :mod:`collision_lessons.pipeline.deps` hashes definitions). It travels as plain data
(:meth:`Fingerprint.to_wire`), so that a worker with other code can still say what it has.
"""

from __future__ import annotations

import ast
import hashlib
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from collision_lessons.pipeline.deps import ModuleGraph
from collision_lessons.pipeline.plan import pipeline_hash, tool_versions
from collision_lessons.pipeline.project import Project

__all__ = ["SCHEMA", "Fingerprint", "differences", "fingerprint", "project_modules"]

#: Format of :meth:`Fingerprint.to_wire`.
SCHEMA = "collision-lessons-fingerprint/1"
#: Modules named in one line of :func:`differences` before "and N more".
MAX_NAMED = 4


@dataclass(frozen=True)
class Fingerprint:
    """A machine's tools, pipeline, project settings and project modules, hashed."""

    tools: tuple[tuple[str, str], ...]
    pipeline: str
    settings: str
    modules: tuple[tuple[str, str], ...]

    def __post_init__(self) -> None:
        for field_name in ("tools", "modules"):
            pairs = getattr(self, field_name)
            if not all(isinstance(p, tuple) and len(p) == 2 and all(isinstance(v, str) for v in p)
                       for p in pairs):
                raise ValueError(f"Fingerprint.{field_name} must be (name, value) string "
                                 f"pairs, got {pairs!r}")
            if list(pairs) != sorted(pairs) or len({n for n, _ in pairs}) != len(pairs):
                raise ValueError(f"Fingerprint.{field_name} must be sorted by name, each name "
                                 "once")
        for field_name in ("pipeline", "settings"):
            value = getattr(self, field_name)
            if not isinstance(value, str) or len(value) != 64:
                raise ValueError(f"Fingerprint.{field_name} must be a SHA-256 hex digest, got "
                                 f"{value!r}")

    def to_wire(self) -> dict[str, Any]:
        return {"schema": SCHEMA, "tools": dict(self.tools), "pipeline": self.pipeline,
                "settings": self.settings, "modules": dict(self.modules)}

    @classmethod
    def from_wire(cls, data: Mapping[str, Any]) -> Fingerprint:
        if not isinstance(data, Mapping) or data.get("schema") != SCHEMA:
            found = data.get("schema") if isinstance(data, Mapping) else type(data).__name__
            raise ValueError(f"not a {SCHEMA} fingerprint (schema {found!r}): the other side "
                             "runs another version of collision-lessons")
        return cls(tools=tuple(sorted(dict(data["tools"]).items())),
                   pipeline=data["pipeline"], settings=data["settings"],
                   modules=tuple(sorted(dict(data["modules"]).items())))


def project_modules(project: Project) -> dict[str, Path]:
    """Every module of the project's packages that counts (``exclude`` left out), by name."""
    found: dict[str, Path] = {}
    for package in project.packages:
        for path in sorted((project.root / package).rglob("*.py")):
            parts = path.relative_to(project.root).with_suffix("").parts
            name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
            if project.is_project_module(name):
                found[name] = path
    return found


def _module_digest(source: bytes) -> str:
    try:
        text = ast.dump(ast.parse(source)).encode()
    except (SyntaxError, ValueError):
        text = source  # a module that does not parse counts by its bytes
    return hashlib.sha256(text).hexdigest()


def fingerprint(project: Project, graph: ModuleGraph | None = None) -> Fingerprint:
    """This machine's fingerprint for ``project`` (the sources as ``graph`` froze them)."""
    graph = graph or ModuleGraph(project)
    settings = {"packages": project.packages, "exclude": project.exclude,
                "loader": project.loader, "scenes": project.scenes,
                "artefacts": project.artefacts, "categories": project.categories}
    return Fingerprint(
        tools=tuple(sorted(tool_versions().items())),
        pipeline=pipeline_hash(project),
        settings=hashlib.sha256(json.dumps(settings, sort_keys=True).encode()).hexdigest(),
        modules=tuple(sorted((name, _module_digest(graph.source(path)))
                             for name, path in project_modules(project).items())),
    )


def _named(names: list[str]) -> str:
    shown = ", ".join(names[:MAX_NAMED])
    return shown + (f" and {len(names) - MAX_NAMED} more" if len(names) > MAX_NAMED else "")


def differences(here: Fingerprint, there: Fingerprint,
                category: Callable[[str], str | None] = lambda module: None) -> list[str]:
    """How ``there`` (a worker) differs from ``here`` (the client), a phrase each; empty when
    they are the same. ``category`` names a module's part (``core``, ``theme``)."""
    found: list[str] = []
    ours, theirs = dict(here.tools), dict(there.tools)
    for tool in sorted(set(ours) | set(theirs)):
        if ours.get(tool) != theirs.get(tool):
            found.append(f"{tool} {ours.get(tool, 'absent')} here, "
                         f"{theirs.get(tool, 'absent')} on the worker")
    if here.pipeline != there.pipeline:
        found.append("the render pipeline's code (collision_lessons) differs")
    if here.settings != there.settings:
        found.append("the project's settings ([tool.collision-lessons] in pyproject.toml) "
                     "differ")
    ours, theirs = dict(here.modules), dict(there.modules)
    changed: dict[str, list[str]] = {}
    for module in sorted(set(ours) | set(theirs)):
        if ours.get(module) == theirs.get(module):
            continue
        what = ("missing on the worker" if module not in theirs else
                "only on the worker" if module not in ours else "differs")
        part = category(module) or "project code"
        changed.setdefault(part, []).append(module if what == "differs" else
                                            f"{module} ({what})")
    for part, modules in changed.items():
        found.append(f"{part} differs: {_named(modules)}")
    return found
