"""A module as top-level statements: what each binds, refers to and imports, and its side effects.

What :mod:`collision_lessons.pipeline.deps` follows is one top-level statement (one name, for
an import of several): a ``def``, a ``class``, an assignment, an import. :func:`analyse` parses
a module and returns its statements, which names they bind, the references each makes (loaded
names and attribute chains rooted at one, anywhere inside it), the imports it does (at import
time, or when the function it is in runs), and whether it is a *root*: a statement with a side
effect, run whenever the module is imported. Side effects: expressions other than docstrings,
assignments to attributes or items or ``_``, top-level ``if``/``for``/``while``/``with``/
``try``/``match`` (except ``if TYPE_CHECKING`` and ``if __name__ == "__main__"``), ``del``,
``assert``, ``raise``, and definitions with a decorator not known to be pure. A statement's
hash is ``ast.dump`` of its syntax tree: comments and formatting do not count. A module that
does not parse is one root statement hashed by its text.
"""

from __future__ import annotations

import ast
import hashlib
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

__all__ = ["PURE_DECORATORS", "Import", "Module", "Resolver", "Statement", "analyse"]


class Resolver(Protocol):
    """What the analysis asks about the project's other modules."""

    def is_project(self, module: str) -> bool: ...

    def exists(self, module: str) -> bool: ...

    def absolute(self, module: str, name: str | None, level: int) -> str | None: ...


#: Decorators that only wrap or describe the function or class they decorate (no registration).
PURE_DECORATORS = frozenset({
    "dataclass", "lru_cache", "cache", "cached_property", "wraps", "total_ordering",
    "overload", "final", "runtime_checkable", "singledispatch", "property", "staticmethod",
    "classmethod", "contextmanager", "abstractmethod", "override",
})
_COMPOUND = (ast.If, ast.For, ast.AsyncFor, ast.While, ast.With, ast.AsyncWith, ast.Try,
             ast.TryStar, ast.Match)
_DEFS = (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)

@dataclass(frozen=True)
class Import:
    """What an import binds: module ``target`` itself, or attribute ``attr`` of it."""

    target: str
    attr: str | None = None


@dataclass
class Statement:
    node: ast.AST | None
    """Its syntax tree (None when read back from the analysis cache: its digest is kept)."""
    binds: frozenset[str]
    chains: frozenset[tuple[str, ...]]
    imports: dict[str, list[Import]]
    on_import: tuple[str, ...]
    when_run: tuple[str, ...]
    root: bool
    digest: str = ""

    def hash(self) -> str:
        """SHA-256 of ``ast.dump`` of its syntax tree (computed once, when first needed)."""
        if not self.digest:
            if self.node is None:
                raise ValueError("a statement without its syntax tree must carry its digest")
            self.digest = hashlib.sha256(ast.dump(self.node).encode()).hexdigest()
        return self.digest

    def to_json(self) -> dict[str, Any]:
        return {"binds": sorted(self.binds), "chains": sorted(list(c) for c in self.chains),
                "imports": {name: [[i.target, i.attr] for i in found]
                            for name, found in self.imports.items()},
                "on_import": list(self.on_import), "when_run": list(self.when_run),
                "root": self.root, "digest": self.hash()}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Statement:
        return cls(None, frozenset(data["binds"]), frozenset(tuple(c) for c in data["chains"]),
                   {name: [Import(t, a) for t, a in found]
                    for name, found in data["imports"].items()},
                   tuple(data["on_import"]), tuple(data["when_run"]), bool(data["root"]),
                   str(data["digest"]))


@dataclass
class Module:
    name: str
    statements: list[Statement]
    bindings: dict[str, list[int]]
    stars: list[str]
    roots: list[int]
    checks: dict[str, bool] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return {"name": self.name, "statements": [u.to_json() for u in self.statements],
                "bindings": self.bindings, "stars": self.stars, "roots": self.roots,
                "checks": self.checks}

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> Module:
        return cls(str(data["name"]), [Statement.from_json(u) for u in data["statements"]],
                   {k: [int(i) for i in v] for k, v in data["bindings"].items()},
                   [str(x) for x in data["stars"]], [int(i) for i in data["roots"]],
                   {k: bool(v) for k, v in data["checks"].items()})


def _decorator_name(node: ast.expr) -> str:
    while isinstance(node, ast.Call):
        node = node.func
    if isinstance(node, ast.Attribute):
        return node.attr
    return node.id if isinstance(node, ast.Name) else ""


def _is_docstring(stmt: ast.stmt) -> bool:
    return isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant)


def _is_exempt_if(stmt: ast.If) -> bool:
    test = stmt.test
    if isinstance(test, ast.Name | ast.Attribute) and _decorator_name(test) == "TYPE_CHECKING":
        return True
    return (isinstance(test, ast.Compare) and isinstance(test.left, ast.Name)
            and test.left.id == "__name__")


class _Scan(ast.NodeVisitor):
    """Names bound, references made and imports done by one top-level statement."""

    def __init__(self, graph: Resolver, module: str) -> None:
        self.graph, self.module = graph, module
        self.binds: set[str] = set()
        self.chains: set[tuple[str, ...]] = set()
        self.imports: dict[str, list[Import]] = {}
        self.on_import: list[str] = []
        self.when_run: list[str] = []
        self.depth = 0  # > 0 inside a function body: imports there run only when it is called
        self.side_effect = False

    def _bind(self, name: str) -> None:
        if self.depth == 0:
            self.binds.add(name)

    def _executes(self, modules: Iterable[str]) -> None:
        (self.when_run if self.depth else self.on_import).extend(modules)

    def visit_Name(self, node: ast.Name) -> None:
        if isinstance(node.ctx, ast.Store):
            self._bind(node.id)
        else:
            self.chains.add((node.id,))

    def visit_Attribute(self, node: ast.Attribute) -> None:
        parts: list[str] = []
        base: ast.expr = node
        while isinstance(base, ast.Attribute):
            parts.append(base.attr)
            base = base.value
        if isinstance(base, ast.Name) and not isinstance(node.ctx, ast.Store):
            self.chains.add((base.id, *reversed(parts)))
        else:
            if isinstance(node.ctx, ast.Store) and self.depth == 0:
                self.side_effect = True
            self.visit(base)

    def visit_Subscript(self, node: ast.Subscript) -> None:
        if isinstance(node.ctx, ast.Store) and self.depth == 0:
            self.side_effect = True
        self.generic_visit(node)

    def _function(self, node: ast.FunctionDef | ast.AsyncFunctionDef | ast.Lambda) -> None:
        if not isinstance(node, ast.Lambda):
            self._bind(node.name)
            for decorator in node.decorator_list:
                self.visit(decorator)
            if node.returns is not None:
                self.visit(node.returns)
        self.visit(node.args)
        self.depth += 1
        body = node.body if isinstance(node.body, list) else [node.body]
        for stmt in body:
            self.visit(stmt)
        self.depth -= 1

    visit_FunctionDef = visit_AsyncFunctionDef = visit_Lambda = _function

    def visit_ClassDef(self, node: ast.ClassDef) -> None:
        self._bind(node.name)
        for expr in (*node.decorator_list, *node.bases, *node.keywords):
            self.visit(expr)
        # A class body runs when the class statement does; its names are not module names.
        self.depth += 1
        for stmt in node.body:
            self.visit(stmt)
        self.depth -= 1

    def visit_Import(self, node: ast.Import) -> None:
        for alias in node.names:
            if not self.graph.is_project(alias.name):
                continue
            parts = alias.name.split(".")
            self._executes([alias.name])
            bound = alias.asname or parts[0]
            target = alias.name if alias.asname else parts[0]
            self.imports.setdefault(bound, []).append(Import(target))
            self._bind(bound)

    def visit_ImportFrom(self, node: ast.ImportFrom) -> None:
        target = self.graph.absolute(self.module, node.module, node.level)
        if target is None or not self.graph.is_project(target):
            for alias in node.names:
                self._bind(alias.asname or alias.name)
            return
        executed = [target]
        for alias in node.names:
            if alias.name == "*":
                self.imports.setdefault("*", []).append(Import(target))
                continue
            if self.graph.exists(f"{target}.{alias.name}"):
                executed.append(f"{target}.{alias.name}")
            bound = alias.asname or alias.name
            self.imports.setdefault(bound, []).append(Import(target, alias.name))
            self._bind(bound)
        self._executes(executed)


def analyse(graph: Resolver, name: str, path: Path, source: bytes) -> Module:
    """The statements of module ``name`` (its file ``path`` holds ``source``)."""
    try:
        tree = ast.parse(source, filename=str(path))
    except (SyntaxError, ValueError):
        # Counts as a whole, by its text: the render will fail and report the error.
        whole = Statement(None, frozenset(), frozenset(), {}, (), (), True,
                     digest=hashlib.sha256(b"unparsable " + source).hexdigest())
        return Module(name, [whole], {}, [], [0])
    statements: list[Statement] = []
    for stmt in tree.body:
        statements.extend(_statements(graph, name, stmt))
    bindings: dict[str, list[int]] = {}
    stars: list[str] = []
    for index, statement in enumerate(statements):
        for bound in statement.binds:
            bindings.setdefault(bound, []).append(index)
        stars.extend(imp.target for imp in statement.imports.get("*", []))
    roots = [i for i, statement in enumerate(statements) if statement.root]
    return Module(name, statements, bindings, stars, roots)


def _statements(graph: Resolver, module: str, stmt: ast.stmt) -> Iterator[Statement]:
    if isinstance(stmt, ast.Import | ast.ImportFrom) and len(stmt.names) > 1:
        # One statement per imported name, so that using one name does not depend on the others.
        for alias in stmt.names:
            single = (ast.Import(names=[alias]) if isinstance(stmt, ast.Import) else
                      ast.ImportFrom(module=stmt.module, names=[alias], level=stmt.level))
            yield from _statements(graph, module, single)
        return
    scan = _Scan(graph, module)
    scan.visit(stmt)
    root = scan.side_effect
    if isinstance(stmt, ast.Expr):
        root = not _is_docstring(stmt)
    elif isinstance(stmt, ast.If) and _is_exempt_if(stmt):
        root = False
    elif isinstance(stmt, _COMPOUND):
        root = True
    elif isinstance(stmt, _DEFS):
        root = any(_decorator_name(d) not in PURE_DECORATORS for d in stmt.decorator_list)
    elif isinstance(stmt, ast.Assign | ast.AnnAssign | ast.AugAssign):
        root = root or "_" in scan.binds
    elif not isinstance(stmt, ast.Import | ast.ImportFrom | ast.Pass):
        root = True  # del, assert, raise, ...: run on import, so count them
    yield Statement(
        node=stmt,
        binds=frozenset(scan.binds),
        chains=frozenset(scan.chains),
        imports=scan.imports,
        on_import=tuple(scan.on_import),
        when_run=tuple(scan.when_run),
        root=root,
    )
