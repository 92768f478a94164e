"""What a lesson's render depends on: the definitions of project modules it can reach.

A render depends on more than its scene file: the scene calls the core, the theme, shared
helpers. A compiler's depfile lists the headers a translation unit included; this module lists,
for one lesson, the *top-level definitions* of project modules that its render can reach, and
hashes them. A lesson re-renders when one of those hashes changes, and only then.

Why definitions and not whole modules
-------------------------------------
``collision_core/__init__.py`` imports every core module, so every scene imports every core
module. At module granularity, editing ``rebound_height`` would re-render the equal-mass lesson,
which never calls it. Here what is followed is a top-level statement: a ``def``, a ``class``, an
assignment, one name of an import. A lesson depends on a statement when a chain of name references
leads to it from the lesson's roots.

Why static, and what the worker adds
------------------------------------
One worker renders several lessons; a module imported by an earlier lesson is already in
``sys.modules``, so watching imports at run time would credit it to the first lesson only. The
graph is therefore built from the source (``ast``), which is the same whatever was imported
before. The worker records what only a run can show, and the plan adds it here: the roots (the
scene class, the lesson and parameter classes, the lesson loader), and any project module imported
during the render that the static graph does not reach (an ``importlib.import_module`` of a
computed name), which then counts as a whole.

The rules, all conservative (in doubt, depend on more)
-------------------------------------------------------
* A reference is a loaded name or an attribute chain rooted at one (``theme.text``,
  ``collision_core.bounce.rebound_height``). Names bound in the module lead to the statements that
  bind them (every one, if several); import bindings lead on to the imported module's name, or,
  for a submodule, to the module; the rest of an attribute chain is followed through modules.
* A module used as a value (passed around, ``getattr``-ed) counts as a whole.
* Imports inside functions count when the function is reached; ``from m import *`` makes a name
  not found locally be looked up in ``m``; a module ``__getattr__`` is reached when a name is
  missing.
* Importing a module runs its top-level code, so every module a reached module imports at top
  level (and every parent package) is *touched*: its statements with side effects are reached
  (what counts as one: :mod:`collision_lessons.pipeline.statements`).
* A statement's hash is the SHA-256 of ``ast.dump`` of its syntax tree: comments and formatting do
  not count; docstrings and the code do. A module that does not parse counts as a whole, by
  its text. Analyses are kept between runs in ``media/.cache/analysis.json``, by content.

Not seen: registration through ``__init_subclass__`` or metaclasses of project classes, and
names reached only through ``globals()``/``vars()`` of a module; project code here uses neither.
"""

from __future__ import annotations

import ast
import contextlib
import hashlib
import json
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from collision_lessons.pipeline.manifest import write_text_atomic
from collision_lessons.pipeline.statements import Module, analyse

if TYPE_CHECKING:
    from collision_lessons.pipeline.project import Project

__all__ = ["MISSING", "Closure", "ModuleGraph", "Target"]

#: ``(module, name)``: a top-level name of a module; ``(module, None)``: the whole module.
Target = tuple[str, str | None]

#: The hash of a project module that is gone (deleted or renamed).
MISSING = "missing"
#: Modules analysed in this process, by name, file, project packages and content hash: an
#: unchanged file is parsed once however many plans are made (the tests make hundreds).
_ANALYSED: dict[tuple[str, str, tuple[str, ...], tuple[str, ...], bytes], Module] = {}
MAX_ANALYSED = 2048
#: The same analyses kept between runs (``media/.cache/analysis.json``): without it a no-op
#: render parses and dumps every project module again, most of its second (profiled).
ANALYSIS_CACHE = "analysis.json"
ANALYSIS_SCHEMA = "collision-lessons-analysis/2"


@dataclass
class Closure:
    """A lesson's dependencies: module -> hash of the statements it reaches, and their names."""

    digests: dict[str, str] = field(default_factory=dict)
    names: dict[str, list[str]] = field(default_factory=dict)


class ModuleGraph:
    """The project's modules, parsed on first use, and the closure of a set of roots."""

    def __init__(self, project: Project, *, persist: bool = True) -> None:
        self.project = project
        self._modules: dict[str, Module | None] = {}
        self._paths: dict[str, Path | None] = {}
        self._sources: dict[Path, bytes] = {}
        self._checks: dict[str, bool] | None = None  # existence answers of the analysis running
        self._cache_path = project.cache_dir / ANALYSIS_CACHE if persist else None
        self._stored: dict[str, Any] | None = None  # the file's contents, read on first need
        self._used: dict[str, Module] = {}  # what this graph analysed or read, by cache key
        self._fresh: set[str] = set()  # the keys of _used analysed here, not read from the file
        self._dumps: dict[str, str] = {}  # ast_digest results, by SHA-256 of the source

    def _stored_entries(self, kind: str = "modules") -> dict[str, Any]:
        if self._stored is None:
            self._stored = {}
            if self._cache_path is not None:
                try:
                    data = json.loads(self._cache_path.read_text(encoding="utf-8"))
                except (OSError, ValueError):
                    data = None  # no cache yet, or a damaged one: analyse again
                if isinstance(data, dict) and data.get("schema") == ANALYSIS_SCHEMA:
                    self._stored = data
        found = self._stored.get(kind, {})
        return found if isinstance(found, dict) else {}

    def ast_digest(self, path: Path) -> str:
        """SHA-256 of ``ast.dump`` of the file at ``path`` (kept in the cache by content)."""
        source = path.read_bytes()
        key = hashlib.sha256(source).hexdigest()
        if key not in self._dumps:
            stored = self._stored_entries("ast").get(key)
            self._dumps[key] = stored if isinstance(stored, str) else hashlib.sha256(
                ast.dump(ast.parse(source, filename=str(path))).encode()).hexdigest()
        return self._dumps[key]

    def save(self) -> None:
        """Keep the analyses this graph used for the next run. A cache: a failure to write is
        not an error; an entry for a file whose content changed is replaced."""
        if self._cache_path is None or not self.project.media.is_dir():
            return
        if not self._used and not self._dumps:
            return
        stored = self._stored_entries()
        used_files = {tuple(json.loads(key)[:2]) for key in self._used}
        # An entry the file holds for a key this graph used is what the analysis makes (the key
        # holds the source's digest); only new analyses are serialised.
        new = {key for key in self._used if key not in stored or key in self._fresh}
        modules = {key: value for key, value in stored.items()
                   if key in self._used or tuple(json.loads(key)[:2]) not in used_files}
        modules.update((key, self._used[key].to_json()) for key in new)
        dumps = {**self._stored_entries("ast"), **self._dumps}
        if modules.keys() == stored.keys() and not new and dumps == self._stored_entries("ast"):
            return
        with contextlib.suppress(OSError):
            write_text_atomic(self._cache_path, json.dumps(
                {"schema": ANALYSIS_SCHEMA, "modules": dict(sorted(modules.items())),
                 "ast": dict(sorted(dumps.items()))}, separators=(",", ":")))

    def freeze(self) -> None:
        """Read every project module now, so that later closures hash the code as it was at
        this moment (a file edited during a render then re-renders next time)."""
        for package in self.project.packages:
            for path in (self.project.root / package).rglob("*.py"):
                self._sources.setdefault(path, path.read_bytes())

    def source(self, path: Path) -> bytes:
        """The bytes of project file ``path``: as :meth:`freeze` read them, if it did."""
        return self._sources[path] if path in self._sources else path.read_bytes()

    # -- modules ------------------------------------------------------------------------------

    def is_project(self, module: str) -> bool:
        return self.project.is_project_module(module)

    def path(self, module: str) -> Path | None:
        if module not in self._paths:
            base = self.project.root.joinpath(*module.split("."))
            found = None
            if self.is_project(module):
                for candidate in (base / "__init__.py", base.with_suffix(".py")):
                    if candidate.is_file():
                        found = candidate
                        break
            self._paths[module] = found
        return self._paths[module]

    def exists(self, module: str) -> bool:
        found = self.path(module) is not None
        if self._checks is not None:
            self._checks[module] = found
        return found

    def absolute(self, module: str, name: str | None, level: int) -> str | None:
        """The absolute module name of ``from <level dots><name> import ...`` in ``module``."""
        if level == 0:
            return name
        path = self.path(module)
        package = module if path is not None and path.name == "__init__.py" else (
            module.rpartition(".")[0])
        parts = package.split(".") if package else []
        if level - 1 > len(parts):
            return None
        base = parts[: len(parts) - (level - 1)]
        if name:
            base.append(name)
        return ".".join(base) or None

    def module(self, name: str) -> Module | None:
        if name not in self._modules:
            self._modules[name] = self._parse(name)
        return self._modules[name]

    def _parse(self, name: str) -> Module | None:
        path = self.path(name)
        if path is None:
            return None
        source = self.source(path)
        digest = hashlib.sha256(source).digest()
        key = (name, str(path), self.project.packages, self.project.exclude, digest)
        stored_key = json.dumps([name, str(path.relative_to(self.project.root)),
                                 self.project.packages, self.project.exclude, digest.hex()])
        cached = _ANALYSED.get(key)
        if cached is None and stored_key in self._stored_entries():
            try:
                cached = Module.from_json(self._stored_entries()[stored_key])
            except (KeyError, TypeError, ValueError):
                cached = None
        # The analysis also asked which submodules exist; it holds while the answers do.
        if cached is None or any(self.exists(m) != there for m, there in cached.checks.items()):
            if len(_ANALYSED) >= MAX_ANALYSED:
                _ANALYSED.clear()
            self._checks = {}
            try:
                cached = analyse(self, name, path, source)
                cached.checks = self._checks
            finally:
                self._checks = None
            self._fresh.add(stored_key)
        _ANALYSED[key] = cached
        self._used[stored_key] = cached
        return cached

    # -- closure ------------------------------------------------------------------------------

    def _attribute(self, module: str, name: str, seen: frozenset[str] = frozenset()
                   ) -> list[Target]:
        """What ``<module>.<name>`` may be: a name bound in it, else a submodule, else a star
        import's name or the module's ``__getattr__``."""
        info = self.module(module)
        if info is None:
            return []
        if name in info.bindings:
            return [(module, name)]
        if self.exists(f"{module}.{name}"):
            return [(f"{module}.{name}", None)]
        found: list[Target] = []
        for star in info.stars:
            if star not in seen:
                found.extend(self._attribute(star, name, seen | {module}))
        if not found and "__getattr__" in info.bindings:
            found.append((module, "__getattr__"))
        return found

    def closure(self, roots: Iterable[Target]) -> Closure:
        """Every statement reachable from ``roots``, hashed per module (see the module
        docstring)."""
        reached: dict[str, set[int]] = {}
        touched: set[str] = set()
        # Work items: (value, rest of an attribute chain). A value is a module's name (None) or
        # the module itself (name None and empty rest means: all of it).
        work: list[tuple[Target, tuple[str, ...]]] = [(root, ()) for root in roots]
        done: set[tuple[Target, tuple[str, ...]]] = set()
        missing: set[str] = set()
        # This walk visits each statement of a lesson's modules about once and asks for modules tens
        # of thousands of times (a hundred plans in the tests): the answers are looked up here.
        project_names: dict[str, bool] = {}

        def is_project(name: str) -> bool:
            found = project_names.get(name)
            if found is None:
                found = project_names[name] = self.is_project(name)
            return found

        def touch(module: str) -> None:
            if module in touched:  # its packages were touched before it
                return
            parts = module.split(".")
            for i in range(1, len(parts) + 1):
                name = ".".join(parts[:i])
                if name in touched or not is_project(name):
                    continue
                touched.add(name)
                info = self.module(name)
                if info is None:
                    continue
                for index in info.roots:
                    reach(name, index, info)
                for statement in info.statements:
                    for executed in statement.on_import:
                        touch(executed)

        def reach(module: str, index: int, info: Module) -> None:
            indices = reached.setdefault(module, set())
            if index in indices:
                return
            indices.add(index)
            statement = info.statements[index]
            for executed in statement.when_run:
                touch(executed)
            for chain in statement.chains:
                head, rest = chain[0], chain[1:]
                work.extend(((imp.target, imp.attr), rest)
                            for imp in statement.imports.get(head, []))
                if head in info.bindings or info.stars:  # a name not bound here may be a star's
                    work.append(((module, head), rest))

        while work:
            item = work.pop()
            if item in done:
                continue
            done.add(item)
            (module, name), rest = item
            info = self.module(module)
            if info is None:
                if self.is_project(module):
                    missing.add(module)  # deleted or renamed: its lessons must render again
                continue
            touch(module)
            if name is None:
                if rest:
                    work.extend((target, rest[1:]) for target in self._attribute(module, rest[0]))
                    continue
                # The module as a value: every name in it may be used.
                for index in range(len(info.statements)):
                    reach(module, index, info)
                work.extend(((module, bound), ()) for bound in info.bindings)
                work.extend(((star, None), ()) for star in info.stars)
                continue
            for target in self._attribute(module, name):
                if target != (module, name):
                    work.append((target, rest))
                    continue
                for index in info.bindings[name]:
                    reach(module, index, info)
                    work.extend(((imp.target, imp.attr), rest)
                                for imp in info.statements[index].imports.get(name, []))

        closure = Closure()
        for module in sorted(touched | set(reached) | missing):
            info = self.module(module)
            if info is None:
                closure.digests[module] = MISSING
                continue
            indices = sorted(reached.get(module, ()))
            digest = hashlib.sha256()
            for index in indices:
                digest.update(info.statements[index].hash().encode())
                digest.update(b"\0")
            closure.digests[module] = digest.hexdigest()
            closure.names[module] = sorted({n for i in indices for n in info.statements[i].binds})
        return closure
