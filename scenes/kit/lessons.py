"""The lessons file and the scenes it names, read without importing Manim.

``scenes/lessons.toml`` holds one table per lesson::

    [lessons.<name>]          # name: letters, digits, '-', '_'
    scene = "EqualMassExchange"
    title = "..."
    description = "..."
    section = "9"             # the sections of the lesson module it follows (optional)
    teaches = ["restitution"] # the ideas it teaches, and those it uses (optional): the order
    uses = ["momentum"]       # of the lessons teaches each idea before a lesson uses it
    notes = ["..."]           # for the teaching team, on the course page (optional)
    [lessons.<name>.question] # asked before the lesson's key event (optional)
    prompt = "What will ball 1 do?"
    choices = { stops = "It stops", "bounces back" = "It bounces back" }
    [lessons.<name>.params]
    m = 1.0

``scene`` names a scene class defined in a scene file (``scenes/*.py``, beside the lessons
file).
That class is the one registration point: its ``Params`` attribute (its own or inherited) names
its parameter dataclass, and the parameter dataclass says what ``verify`` must find
(:mod:`scenes.kit.params`). Nothing else lists scenes: a new lesson is a scene file and a table.

How the scenes are found without importing them
-----------------------------------------------
Scene files import Manim, which costs a second and is not needed to check numbers. So the
files are read as source (:mod:`ast`): every top-level class, its bases (followed through the
file's imports to other scene files of the folder) and a ``Params = Name`` in its body. A class
whose own or inherited ``Params`` is found is a scene; a class whose name starts with ``_`` is
not. The parameter class is then *loaded from its file alone*: the top-level statements it
needs (its definition, the definitions and constants it refers to, and their imports) are
executed, nothing else. The imports a parameter class may need are the standard library,
NumPy, :mod:`collision_core`, the Manim-free kit modules (:data:`MANIM_FREE`) and other scene
files of the folder (read the same way); anything else is an error that says so. The scene's
own code, when the worker imports the scene file to render it, uses the same definitions.
"""

from __future__ import annotations

import ast
import builtins
import dataclasses
import difflib
import os
import re
import symtable
import sys
import tomllib
import types
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from scenes.kit.params import LessonError, LessonParams

__all__ = [
    "DEFAULT_LESSONS_FILE",
    "LESSONS_FILE_ENV",
    "LESSON_ENV",
    "MANIM_FREE",
    "Lesson",
    "Question",
    "SceneInfo",
    "check_order",
    "check_with_core",
    "find_scenes",
    "lesson_for_scene",
    "load_lessons",
    "make_params",
    "scene_modules",
]

DEFAULT_LESSONS_FILE = Path(__file__).resolve().parents[1] / "lessons.toml"
#: Names the lesson a plain ``manim`` render of a scene file uses.
LESSON_ENV = "COLLISION_LESSON"
#: Optional other lessons file for a plain ``manim`` render (tests, trying out numbers).
LESSONS_FILE_ENV = "COLLISION_LESSONS_FILE"
#: Modules (and packages) a parameter class may import besides the standard library.
MANIM_FREE = ("numpy", "collision_core", "scenes.kit.params", "scenes.kit.numbers")

_NAME = re.compile(r"^[A-Za-z0-9_-]+$")
_LESSON_KEYS = ("scene", "title", "description", "section", "teaches", "uses", "notes",
                "question", "params")
_QUESTION_KEYS = ("prompt", "choices")
#: A choice's key, as the course page and the LMS record it (collision_lessons.question).
_CHOICE_KEY = re.compile(r"[A-Za-z0-9_.-]{1,64}")
#: The module's sections a lesson follows: "7", or a range "8-9".
_SECTION = re.compile(r"^(\d+)(?:-(\d+))?$")
#: The package the scene files form (the lessons file's folder).
_PACKAGE = "scenes"


@dataclass(frozen=True)
class Question:
    """The question a lesson asks before its key event: the prompt and the choices (key, text)
    in the file's order. Which choice is right is worked out from the physics
    (:meth:`answer_for`, from the parameter class's
    :meth:`~scenes.kit.params.LessonParams.claims`), never typed."""

    prompt: str
    choices: tuple[tuple[str, str], ...]

    def __post_init__(self) -> None:
        if not self.prompt.strip():
            raise ValueError("a question needs a prompt")
        keys = [k for k, _ in self.choices]
        if len(keys) < 2 or len(set(keys)) != len(keys):
            raise ValueError(f"a question needs two or more distinct choices, got {keys}")

    def text_of(self, key: str) -> str:
        """The text of choice ``key``."""
        return dict(self.choices)[key]

    def answer_for(self, params: LessonParams, *, lesson: str | None = None,
                   scene: str | None = None) -> str:
        """The key of the one choice the physics makes right for ``params``.

        Raises
        ------
        LessonError
            If a choice is not one the parameter class can judge, or if none or more than one
            of the choices is right: the lesson cannot ask this question with these numbers.
        """
        choices = [k for k, _ in self.choices]
        try:
            claims = params.claims()
        except ValueError as error:
            raise LessonError(f"the question's answer cannot be worked out: {error}",
                              lesson=lesson, scene=scene) from error
        unknown = [key for key in choices if key not in claims]
        if unknown:
            raise LessonError(
                f"the question's choice {unknown[0]!r} is not one the physics of {scene} can "
                f"judge; its choices may be {', '.join(repr(k) for k in claims) or 'none'}",
                lesson=lesson, scene=scene)
        right = [key for key in choices if claims[key]]
        if len(right) != 1:
            said = "none of them is" if not right else \
                f"{' and '.join(map(repr, right))} all are"
            raise LessonError(f"the question's choices {', '.join(map(repr, choices))}: with "
                              f"these parameters {said} right; exactly one must be (change the "
                              "choices, or the parameters)", lesson=lesson, scene=scene)
        return right[0]


@dataclass(frozen=True)
class Lesson:
    """One lesson of ``lessons.toml``; ``params`` is its scene's checked parameter dataclass
    and ``values`` the table's parameters as written."""

    name: str
    scene: str
    title: str
    description: str
    params: Any
    values: Mapping[str, Any] = dataclasses.field(default_factory=dict)
    #: The sections of the lesson module it follows ("7", "8-9"), if it names them.
    section: str | None = None
    #: What the teaching team should know (where the lesson departs from the module, and why).
    notes: tuple[str, ...] = ()
    #: The ideas the lesson teaches, and the ideas it uses that earlier lessons teach.
    teaches: tuple[str, ...] = ()
    uses: tuple[str, ...] = ()
    #: The question it asks before its key event, if it asks one.
    question: Question | None = None

    def __post_init__(self) -> None:
        if self.section is not None:
            found = _SECTION.match(self.section)
            if found is None or (found[2] is not None and int(found[2]) <= int(found[1])):
                raise LessonError(f"section must be a section number of the lesson module "
                                  f"(\"7\") or a range (\"8-9\"), got {self.section!r}",
                                  lesson=self.name, scene=self.scene)
        if not _NAME.match(self.name):
            raise LessonError(
                f"lesson name {self.name!r} is not allowed: use letters, digits, '-' and '_'",
                lesson=self.name,
            )
        if not isinstance(self.params, LessonParams):
            raise LessonError(f"params must be a scene's parameters (a LessonParams), got "
                              f"{type(self.params).__name__}", lesson=self.name, scene=self.scene)


# -- finding the scenes ---------------------------------------------------------------------

@dataclass(frozen=True)
class SceneInfo:
    """A scene class found in a scene file: its module, and where its parameter class is."""

    name: str
    module: str
    path: Path
    params_module: str
    params_path: Path
    params_class: str


@dataclass
class _Class:
    name: str
    bases: list[tuple[str, str] | None]  # (module, class) of each base; None if not followed
    params: str | None  # the name bound by ``Params = <name>`` in the body


@dataclass
class _File:
    module: str
    path: Path
    tree: ast.Module
    classes: dict[str, _Class]
    imported: dict[str, tuple[str, str | None]]  # local name -> (module, attribute or None)
    symbols: symtable.SymbolTable  # the file's scopes, for the names each one needs


def _imports(tree: ast.Module, module: str) -> dict[str, tuple[str, str | None]]:
    package = module.rpartition(".")[0]
    out: dict[str, tuple[str, str | None]] = {}
    for node in tree.body:
        if isinstance(node, ast.Import):
            for alias in node.names:
                out[alias.asname or alias.name.split(".")[0]] = (
                    alias.name if alias.asname else alias.name.split(".")[0], None)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")
                parts = parts[: len(parts) - (node.level - 1)]
                base = ".".join([*parts, *([node.module] if node.module else [])])
            for alias in node.names:
                out[alias.asname or alias.name] = (base, alias.name)
    return out


def _dotted(node: ast.expr) -> list[str] | None:
    if isinstance(node, ast.Name):
        return [node.id]
    if isinstance(node, ast.Attribute):
        head = _dotted(node.value)
        return None if head is None else [*head, node.attr]
    return None


_READ: dict[tuple[str, str, int, int], _File] = {}


def _read_file(module: str, path: Path) -> _File:
    """The file parsed (once per content: keyed by its path, size and modification time)."""
    stat = path.stat()
    key = (module, str(path), stat.st_size, stat.st_mtime_ns)
    if key not in _READ:
        _READ[key] = _parse_file(module, path)
    return _READ[key]


def _parse_file(module: str, path: Path) -> _File:
    source = path.read_text(encoding="utf-8")
    try:
        tree = ast.parse(source, filename=str(path))
    except SyntaxError as error:
        raise LessonError(f"scene file {path} does not parse: {error}") from None
    imported = _imports(tree, module)
    classes: dict[str, _Class] = {}
    for node in tree.body:
        if not isinstance(node, ast.ClassDef):
            continue
        bases: list[tuple[str, str] | None] = []
        for base in node.bases:
            parts = _dotted(base)
            if parts is None:
                bases.append(None)
            elif len(parts) == 1 and parts[0] in imported and imported[parts[0]][1]:
                where, attr = imported[parts[0]]
                bases.append((where, attr or ""))
            elif len(parts) == 1:
                bases.append((module, parts[0]))
            elif parts[0] in imported and imported[parts[0]][1] is None:
                bases.append((".".join([imported[parts[0]][0], *parts[1:-1]]), parts[-1]))
            else:
                bases.append(None)
        params = None
        for stmt in node.body:
            if (isinstance(stmt, ast.Assign) and len(stmt.targets) == 1
                    and isinstance(stmt.targets[0], ast.Name) and stmt.targets[0].id == "Params"
                    and isinstance(stmt.value, ast.Name)):
                params = stmt.value.id
        classes[node.name] = _Class(node.name, bases, params)
    return _File(module, path, tree, classes, imported,
                 symtable.symtable(source, str(path), "exec"))


class _Folder:
    """The scene files of one folder, read on demand."""

    def __init__(self, folder: Path) -> None:
        self.folder = folder
        self.files: dict[str, _File] = {}

    def module_path(self, module: str) -> Path | None:
        if not module.startswith(_PACKAGE + "."):
            return None
        rest = module[len(_PACKAGE) + 1:]
        if "." in rest:
            return None  # scene files are the folder's own modules, not the kit's
        path = self.folder / f"{rest}.py"
        return path if path.is_file() else None

    def file(self, module: str) -> _File | None:
        if module not in self.files:
            path = self.module_path(module)
            if path is None:
                return None
            self.files[module] = _read_file(module, path)
        return self.files[module]

    def params_of(self, module: str, name: str, seen: frozenset[tuple[str, str]] = frozenset()
                  ) -> tuple[str, str] | None:
        """``(module, name)`` of the parameter class declared by class ``name`` of ``module``
        or its nearest base that declares one; None if none does."""
        if (module, name) in seen:
            return None
        found = self.file(module)
        if found is None or name not in found.classes:
            return None
        cls = found.classes[name]
        if cls.params is not None:
            where = found.imported.get(cls.params)
            if where is not None and where[1] is not None:
                return where[0], where[1]
            return module, cls.params
        for base in cls.bases:
            if base is not None:
                hit = self.params_of(*base, seen | {(module, name)})
                if hit is not None:
                    return hit
        return None


def find_scenes(scenes_dir: str | os.PathLike[str] | None = None) -> dict[str, SceneInfo]:
    """Every scene class of the scene files in ``scenes_dir`` (default: the folder of
    ``scenes/lessons.toml``), by class name, read from source (see the module docstring)."""
    folder = Path(scenes_dir).resolve() if scenes_dir else DEFAULT_LESSONS_FILE.parent
    scenes = _Folder(folder)
    found: dict[str, SceneInfo] = {}
    for path in sorted(folder.glob("*.py")):
        if path.name == "__init__.py":
            continue
        module = f"{_PACKAGE}.{path.stem}"
        info = scenes.file(module)
        assert info is not None
        for name in info.classes:
            if name.startswith("_"):
                continue
            where = scenes.params_of(module, name)
            if where is None:
                continue
            params_path = scenes.module_path(where[0])
            if params_path is None:
                raise LessonError(f"scene {name} ({path}) takes its parameters {where[1]} from "
                                  f"{where[0]}: a parameter class must be defined in a scene "
                                  f"file of {folder}", scene=name)
            if name in found:
                raise LessonError(f"scene {name} is defined twice, in {found[name].path.name} "
                                  f"and {path.name}: scene class names must be unique",
                                  scene=name)
            found[name] = SceneInfo(name, module, path, where[0], params_path, where[1])
    return found


def scene_modules(scenes_dir: str | os.PathLike[str] | None = None) -> dict[str, str]:
    """Scene class name -> the module defining it (what the render pipeline imports)."""
    return {name: info.module for name, info in find_scenes(scenes_dir).items()}


# -- loading a parameter class from its file alone ------------------------------------------

def _allowed(module: str) -> bool:
    top = module.split(".")[0]
    return (top in sys.stdlib_module_names or top == "__future__"
            or any(module == m or module.startswith(m + ".") for m in MANIM_FREE))


def _binds(stmt: ast.stmt) -> set[str]:
    if isinstance(stmt, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
        return {stmt.name}
    if isinstance(stmt, ast.Import | ast.ImportFrom):
        return {a.asname or a.name.split(".")[0] for a in stmt.names}
    if isinstance(stmt, ast.Assign):
        return {n.id for t in stmt.targets for n in ast.walk(t) if isinstance(n, ast.Name)}
    if isinstance(stmt, ast.AnnAssign | ast.AugAssign) and isinstance(stmt.target, ast.Name):
        return {stmt.target.id}
    return set()


def _first_use(stmt: ast.stmt, name: str) -> int:
    """The line of ``stmt`` where ``name`` is first loaded (the statement's line if nowhere)."""
    lines = [n.lineno for n in ast.walk(stmt)
             if isinstance(n, ast.Name) and n.id == name and isinstance(n.ctx, ast.Load)]
    return min(lines) if lines else stmt.lineno


def _outer_loads(node: ast.AST) -> set[str]:
    """Names ``node`` loads in the scope it stands in: not inside the bodies of the functions,
    classes, lambdas and comprehensions it holds (those are scopes of their own; their
    decorators, bases, defaults and first iterables are evaluated here)."""
    out: set[str] = set()
    work: list[ast.AST] = [node]
    while work:
        n = work.pop()
        if isinstance(n, ast.Name) and isinstance(n.ctx, ast.Load):
            out.add(n.id)
        if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef):
            work += [*n.decorator_list, *n.args.defaults,
                     *(d for d in n.args.kw_defaults if d is not None)]
        elif isinstance(n, ast.ClassDef):
            work += [*n.decorator_list, *n.bases, *(k.value for k in n.keywords)]
        elif isinstance(n, ast.Lambda):
            work += [*n.args.defaults, *(d for d in n.args.kw_defaults if d is not None)]
        elif isinstance(n, ast.ListComp | ast.SetComp | ast.GeneratorExp | ast.DictComp):
            work.append(n.generators[0].iter)
        else:
            work.extend(ast.iter_child_nodes(n))
    return out


def _scope_globals(table: symtable.SymbolTable) -> set[str]:
    """Module names a scope and the scopes inside it refer to."""
    names = {s.get_name() for s in table.get_symbols() if s.is_global() and s.is_referenced()}
    for child in table.get_children():
        names |= _scope_globals(child)
    return names


def _module_names(found: _File, stmt: ast.stmt) -> set[str]:
    """Every module-level name top-level statement ``stmt`` needs when it runs, and when the
    functions and classes it defines run."""
    names = _outer_loads(stmt)
    if isinstance(stmt, ast.ClassDef):
        # A dataclass reads its fields' annotations (ClassVar, InitVar) in the module.
        names |= {n.id for f in stmt.body if isinstance(f, ast.AnnAssign)
                  for n in ast.walk(f.annotation) if isinstance(n, ast.Name)}
    first, last = stmt.lineno, getattr(stmt, "end_lineno", None) or stmt.lineno
    for child in found.symbols.get_children():
        if first <= child.get_lineno() <= last:
            names |= _scope_globals(child)
    return names


_LOADED: dict[tuple[str, str, int], type] = {}
#: Names every module has without binding them.
_MODULE_DUNDERS = frozenset({"__name__", "__file__", "__doc__", "__builtins__", "__spec__"})


def _load_params_class(folder: _Folder, module: str, name: str) -> type:
    """The parameter class ``name`` of scene file ``module``, executed from its file alone.

    The rules a parameter class follows are checked here, each an error naming the file and
    line that breaks it: what it uses must be a top-level import, definition or constant of
    its file; an import must be of the standard library or of :data:`MANIM_FREE`; from another
    scene file it may take only a parameter class."""
    found = folder.file(module)
    if found is None:
        raise LessonError(f"no scene file for module {module} in {folder.folder}")
    key = (str(found.path), name, found.path.stat().st_mtime_ns)
    if key in _LOADED:
        return _LOADED[key]
    file = found.path.name
    by_name: dict[str, ast.stmt] = {}
    for stmt in found.tree.body:
        for bound in _binds(stmt):
            by_name[bound] = stmt
    if name not in by_name or not isinstance(by_name[name], ast.ClassDef):
        raise LessonError(f"{file} defines no class {name}")
    needed: list[ast.stmt] = []
    work: list[tuple[str, ast.stmt | None]] = [(name, None)]
    seen: set[str] = set()
    sibling_imports: dict[str, tuple[str, str]] = {}
    while work:
        wanted, user = work.pop()
        if wanted in seen:
            continue
        seen.add(wanted)
        if wanted not in by_name:
            if wanted in _MODULE_DUNDERS or hasattr(builtins, wanted):
                continue
            assert user is not None  # the class itself is bound (checked above)
            raise LessonError(
                f"{file}:{_first_use(user, wanted)}: parameter class {name} needs "
                f"{wanted!r}, which is not an import, definition or constant at the top level "
                f"of {file}. The lessons are checked without running the scene files: a "
                "parameter class sees only what its file binds at the top level, outside any "
                f"if, for, with or try. Define {wanted} there, or import it")
        stmt = by_name[wanted]
        if isinstance(stmt, ast.Import | ast.ImportFrom):
            where = found.imported[wanted]
            used = f"{file}:{_first_use(user, wanted)}" if user is not None else file
            if folder.module_path(where[0]) is not None:
                if where[1] is None:
                    raise LessonError(
                        f"{used}: parameter class {name} needs the scene file {where[0]} "
                        f"(imported at {file}:{stmt.lineno}); from another scene file a "
                        "parameter class may import only a parameter class by name")
                sibling_imports[wanted] = (where[0], where[1])  # another scene file: read it
                continue
            if not _allowed(where[0]):
                raise LessonError(
                    f"{used}: parameter class {name} needs {wanted!r} from {where[0]} "
                    f"(imported at {file}:{stmt.lineno}), which is not Manim-free: a parameter "
                    f"class may use only the standard library and {', '.join(MANIM_FREE)} (so "
                    "that lessons are checked without Manim). Move what it needs into the "
                    "parameter class's file or one of those modules")
        if stmt not in needed:
            needed.append(stmt)
        work.extend((n, stmt) for n in _module_names(found, stmt))
    future = [s for s in found.tree.body if isinstance(s, ast.ImportFrom)
              and s.module == "__future__"]
    body = future + [s for s in found.tree.body if s in needed and s not in future]
    namespace = types.ModuleType(f"_collision_lesson_params.{module}")
    namespace.__file__ = str(found.path)
    for local, (other, attr) in sibling_imports.items():
        try:
            setattr(namespace, local, _load_params_class(folder, other, attr))
        except LessonError as error:
            raise LessonError(
                f"{file}: parameter class {name} needs {local!r} from the scene file {other}, "
                f"which is not a parameter class it can read: {error.detail}") from None
    # Registered while it runs: dataclasses resolves string annotations (ClassVar) through it.
    sys.modules[namespace.__name__] = namespace
    code = compile(ast.Module(body=body, type_ignores=[]), str(found.path), "exec")
    exec(code, namespace.__dict__)
    cls = getattr(namespace, name)
    if not (isinstance(cls, type) and issubclass(cls, LessonParams)
            and dataclasses.is_dataclass(cls)):
        raise LessonError(f"{name} in {file} must be a dataclass deriving from "
                          "scenes.kit.params.LessonParams")
    _LOADED[key] = cls
    return cls


def params_class(scene: str, scenes_dir: str | os.PathLike[str] | None = None,
                 scenes: Mapping[str, SceneInfo] | None = None) -> type:
    """The parameter dataclass of ``scene``, loaded without Manim."""
    found = scenes if scenes is not None else find_scenes(scenes_dir)
    info = found.get(scene)
    if info is None:
        close = difflib.get_close_matches(scene, list(found), n=1)
        hint = f" (did you mean {close[0]!r}?)" if close else ""
        raise LessonError(f"unknown scene {scene!r}{hint}; the scenes are "
                          f"{', '.join(found) or 'none'} (classes with a Params attribute in "
                          f"the scene files beside the lessons file)")
    return _load_params_class(_Folder(info.path.parent), info.params_module, info.params_class)


# -- the lessons file -----------------------------------------------------------------------

def _did_you_mean(key: str, allowed: list[str]) -> str:
    close = difflib.get_close_matches(key, allowed, n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


def make_params(cls: type, values: Mapping[str, Any], *, lesson: str | None = None,
                scene: str | None = None) -> Any:
    """Build parameter dataclass ``cls`` from ``values``; unknown or missing keys are errors,
    and so is any value outside its range."""
    allowed = [f.name for f in dataclasses.fields(cls)]
    for key in values:
        if key not in allowed:
            raise LessonError(
                f"unknown parameter {key!r}{_did_you_mean(key, allowed)}; "
                f"allowed parameters: {', '.join(allowed)}",
                lesson=lesson, scene=scene, parameter=key,
            )
    missing = [name for name in allowed if name not in values]
    if missing:
        raise LessonError(
            f"missing parameter(s) {', '.join(missing)}; every parameter of {scene or cls.__name__}"
            f" must be given: {', '.join(allowed)}",
            lesson=lesson, scene=scene, parameter=missing[0],
        )
    # A parameter declared float arrives as a float, whether the table wrote 2 or 2.0; a bool
    # stays a bool, for the checks to refuse it.
    floats = {f.name for f in dataclasses.fields(cls) if f.type in (float, "float")}
    values = {key: float(value) if key in floats and type(value) is int else value
              for key, value in values.items()}
    try:
        return cls(**values)
    except LessonError as error:
        raise error.within(lesson=lesson, scene=scene) from None


def _lesson(name: str, table: Any, scenes: Mapping[str, SceneInfo]) -> Lesson:
    if not _NAME.match(name):
        raise LessonError(
            f"lesson name {name!r} is not allowed: use letters, digits, '-' and '_'", lesson=name
        )
    if not isinstance(table, dict):
        raise LessonError("must be a table with scene, title, description and params",
                          lesson=name)
    for key in table:
        if key not in _LESSON_KEYS:
            raise LessonError(
                f"unknown key {key!r}{_did_you_mean(key, list(_LESSON_KEYS))}; "
                f"allowed keys: {', '.join(_LESSON_KEYS)}",
                lesson=name,
            )
    for key in ("scene", "title", "description"):
        if not isinstance(table.get(key), str) or not table[key].strip():
            raise LessonError(f"{key} must be a non-empty string", lesson=name)
    notes = table.get("notes", [])
    if not (isinstance(notes, list) and all(isinstance(n, str) and n.strip() for n in notes)):
        raise LessonError(f"notes must be a list of sentences for the teaching team, got "
                          f"{notes!r}", lesson=name)
    ideas = {}
    for key in ("teaches", "uses"):
        ideas[key] = table.get(key, [])
        if not (isinstance(ideas[key], list)
                and all(isinstance(i, str) and i.strip() for i in ideas[key])):
            raise LessonError(f"{key} must be a list of ideas (words), got {ideas[key]!r}",
                              lesson=name)
    if "section" in table and not isinstance(table["section"], str):
        raise LessonError(f"section must be a string such as \"8-9\", got {table['section']!r}",
                          lesson=name)
    params = table.get("params")
    if not isinstance(params, dict):
        raise LessonError("[params] table is missing", lesson=name, scene=table["scene"])
    try:
        cls = params_class(table["scene"], scenes=scenes)
    except LessonError as error:
        raise error.within(lesson=name) from None
    made = make_params(cls, params, lesson=name, scene=table["scene"])
    return Lesson(
        name=name,
        scene=table["scene"],
        title=table["title"],
        description=table["description"],
        params=made,
        values=dict(params),
        section=table.get("section"),
        notes=tuple(notes),
        teaches=tuple(ideas["teaches"]),
        uses=tuple(ideas["uses"]),
        question=_question(table.get("question"), lesson=name, scene=table["scene"]),
    )


def _question(table: Any, *, lesson: str, scene: str) -> Question | None:
    """The lesson's question as the file writes it (its answer is worked out where the lesson
    renders: :meth:`Question.answer_for`, which needs the core)."""
    if table is None:
        return None
    if not isinstance(table, dict):
        raise LessonError("[question] must be a table with prompt and choices", lesson=lesson,
                          scene=scene)
    for key in table:
        if key not in _QUESTION_KEYS:
            raise LessonError(f"unknown key {key!r} in [question]"
                              f"{_did_you_mean(key, list(_QUESTION_KEYS))}; allowed keys: "
                              f"{', '.join(_QUESTION_KEYS)}", lesson=lesson, scene=scene)
    prompt, choices = table.get("prompt"), table.get("choices")
    if not isinstance(prompt, str) or not prompt.strip():
        raise LessonError("[question] prompt must be a non-empty string", lesson=lesson,
                          scene=scene)
    if not (isinstance(choices, dict) and len(choices) >= 2
            and all(isinstance(t, str) and t.strip() for t in choices.values())):
        raise LessonError("[question] choices must be a table of two or more choices, "
                          "key = \"text\"", lesson=lesson, scene=scene)
    for key in choices:
        if not _CHOICE_KEY.fullmatch(key):
            raise LessonError(f"the question's choice key {key!r} is not allowed: use letters, "
                              "digits, '-', '_' and '.' (it names the answer in the course's "
                              "records)", lesson=lesson, scene=scene)
    return Question(prompt, tuple(choices.items()))


def check_with_core(params: LessonParams, question: Question | None, *,
                    lesson: str | None = None, scene: str | None = None) -> str | None:
    """The checks of a lesson that need the core, made before its first frame: its
    parameters' :meth:`~scenes.kit.params.LessonParams.check_physics`, then its question's
    answer, returned (None: it asks nothing).

    Raises
    ------
    LessonError
        Naming the lesson, the scene and the parameter or the question's choices.
    """
    try:
        params.check_physics()
    except LessonError as error:
        raise error.within(lesson=lesson, scene=scene) from None
    return None if question is None else question.answer_for(params, lesson=lesson, scene=scene)


def load_lessons(path: str | os.PathLike[str] | None = None,
                 scenes_dir: str | os.PathLike[str] | None = None) -> dict[str, Lesson]:
    """Every lesson of the lessons file (default ``scenes/lessons.toml``), in file order, its
    parameters checked (without importing Manim) by the scene files in ``scenes_dir`` (default:
    the folder of this ``scenes`` package; the render pipeline passes its project's).

    Raises
    ------
    LessonError
        If the file cannot be read or parsed, or any lesson is invalid (the first one found).
    """
    file = Path(path) if path is not None else DEFAULT_LESSONS_FILE
    try:
        data = tomllib.loads(file.read_text(encoding="utf-8"))
    except OSError as error:
        raise LessonError(f"cannot read lessons file {file}: {error}") from error
    except tomllib.TOMLDecodeError as error:
        raise LessonError(f"lessons file {file} is not valid TOML: {error}") from error
    for key in data:
        if key != "lessons":
            raise LessonError(f"{file}: unknown top-level key {key!r}; only [lessons.<name>] "
                              "tables are allowed")
    lessons = data.get("lessons")
    if not isinstance(lessons, dict) or not lessons:
        raise LessonError(f"{file}: no [lessons.<name>] tables")
    scenes = find_scenes(scenes_dir)
    return {name: _lesson(name, table, scenes) for name, table in lessons.items()}


def check_order(lessons: Iterable[Lesson]) -> None:
    """The lessons, in their order, teach every idea once and before any lesson uses it.

    Raises
    ------
    LessonError
        Naming the lesson that uses an idea no earlier lesson teaches (and the lesson that
        teaches it later, if one does), or the second lesson that teaches an idea.
    """
    ordered = list(lessons)
    taught: dict[str, str] = {}
    for lesson in ordered:
        for idea in lesson.uses:
            if idea not in taught:
                later = next((other.name for other in ordered if idea in other.teaches), None)
                where = (f"lesson '{later}' teaches it later: put that lesson first"
                         if later else "no lesson teaches it")
                raise LessonError(f"uses {idea!r} before it is taught ({where})",
                                  lesson=lesson.name, scene=lesson.scene)
        for idea in lesson.teaches:
            if idea in taught:
                raise LessonError(f"teaches {idea!r}, which lesson '{taught[idea]}' teaches "
                                  "already", lesson=lesson.name, scene=lesson.scene)
            taught[idea] = lesson.name


def lesson_for_scene(
    scene: str,
    *,
    env: Mapping[str, str] | None = None,
    path: str | os.PathLike[str] | None = None,
) -> Lesson:
    """The lesson a plain ``manim`` render of ``scene`` uses.

    The lesson named by ``$COLLISION_LESSON`` if set (it must use this scene), else the first
    lesson in the file whose scene is ``scene``. The file is ``path``, else
    ``$COLLISION_LESSONS_FILE``, else ``scenes/lessons.toml``.
    """
    env = os.environ if env is None else env
    if path is None and env.get(LESSONS_FILE_ENV):
        path = env[LESSONS_FILE_ENV]
    lessons = load_lessons(path)
    wanted = env.get(LESSON_ENV)
    if wanted:
        lesson = lessons.get(wanted)
        if lesson is None:
            raise LessonError(
                f"${LESSON_ENV} names no lesson; lessons: {', '.join(lessons)}",
                lesson=wanted, scene=scene,
            )
        if lesson.scene != scene:
            raise LessonError(
                f"${LESSON_ENV} names a lesson of scene {lesson.scene}, not of {scene}",
                lesson=wanted, scene=scene,
            )
        return lesson
    for lesson in lessons.values():
        if lesson.scene == scene:
            return lesson
    raise LessonError("no lesson in the lessons file uses this scene", scene=scene)
