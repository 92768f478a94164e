"""Which project functions a build ran: project code compiled again with a first statement that
records each call, swapped in for the build.

The lessons' builds make about 19 million Python calls, nearly all of them Manim's and
svgelements'; cProfile hooks every one of them, which doubled the builds' CPU (about 20 s for
the ten lessons here). Only calls of project functions matter (tests/scene_builds.py), so
:class:`CallRecorder` instruments those alone:

- each source file of the project's packages that holds a live function is parsed, and every
  ``def`` and ``lambda`` inside a top-level ``def`` or ``class`` gets a first statement (a
  ``lambda``, a first expression) ``__project_call__(module, top_level_name)``; the tree is
  compiled again under the file's own name, positions kept;
- the original and the instrumented module code hold their nested code objects in the same
  order, so walking both side by side maps each original code object to its instrumented one;
- every live function object of those files (found by the garbage collector: module functions,
  methods, closures, cached and decorated functions alike) gets the instrumented code for the
  recording, and its own back after it; a function that Numba compiles keeps its code (Numba
  compiles from it, and its machine code is no Python call either).

What is recorded is what the suite took from cProfile before (December 2026): ``called``,
every (module, top-level name) that ran; ``direct``, those that a function of another package,
in a file of the repository, called (the frame above the call). Functions at module level are
not recorded (import time), as before. One difference, measured on the ten lessons: a decorated
top-level function (``theme._made_text``, ``theme._made_formula``,
``collision_core.derivations.derivation``) is recorded now; cProfile names a function by the
line of its first decorator, which lay outside the ``def`` it was matched against. A function
that was not alive when the instrumenting was done (its module imported later) would be missed:
:meth:`CallRecorder.recording` fails if a project module was imported during it.
"""

from __future__ import annotations

import ast
import contextlib
import gc
import sys
import types
from collections.abc import Iterator
from pathlib import Path
from typing import Any

__all__ = ["CallRecorder", "module_of"]

HIT = "__project_call__"


def module_of(filename: str, root: Path) -> str:
    return ".".join(Path(filename).relative_to(root).with_suffix("").parts).removesuffix(
        ".__init__")


class _Insert(ast.NodeTransformer):
    """Puts ``__project_call__(module, top)`` first in every function under a top-level def
    or class."""

    def __init__(self, module: str) -> None:
        self.module = module
        self.top: str | None = None

    def visit_Module(self, node: ast.Module) -> ast.Module:
        for statement in node.body:
            if isinstance(statement, ast.FunctionDef | ast.AsyncFunctionDef | ast.ClassDef):
                self.top = statement.name
                self.visit(statement)
        self.top = None
        return node

    def _call(self, at: ast.AST) -> ast.Call:
        call = ast.Call(ast.Name(HIT, ast.Load()),
                        [ast.Constant(self.module), ast.Constant(self.top)], [])
        return ast.copy_location(call, at)

    def _function(self, node: ast.FunctionDef | ast.AsyncFunctionDef) -> ast.AST:
        self.generic_visit(node)
        body = node.body
        first = 1 if (isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant)
                      and isinstance(body[0].value.value, str)) else 0  # after a docstring
        at = body[min(first, len(body) - 1)]
        body.insert(first, ast.copy_location(ast.Expr(self._call(at)), at))
        return node

    visit_FunctionDef = visit_AsyncFunctionDef = _function

    def visit_Lambda(self, node: ast.Lambda) -> ast.AST:
        self.generic_visit(node)
        pair = ast.copy_location(ast.Tuple([self._call(node.body), node.body], ast.Load()),
                                 node.body)
        node.body = ast.copy_location(ast.Subscript(pair, ast.Constant(1), ast.Load()),
                                      node.body)
        return node


def _nested(code: types.CodeType) -> Iterator[types.CodeType]:
    for const in code.co_consts:
        if isinstance(const, types.CodeType):
            yield const


def _pair(original: types.CodeType, instrumented: types.CodeType,
          into: dict[types.CodeType, types.CodeType]) -> None:
    into[original] = instrumented
    inner, inner_new = list(_nested(original)), list(_nested(instrumented))
    if len(inner) != len(inner_new):
        raise RuntimeError(f"{original.co_filename}:{original.co_firstlineno}: the "
                           "instrumented code does not match the original")
    for a, b in zip(inner, inner_new, strict=True):
        _pair(a, b, into)


def _instrumented(filename: str, module: str) -> dict[types.CodeType, types.CodeType]:
    """Each code object of ``filename`` -> its instrumented twin."""
    source = Path(filename).read_bytes()
    original = compile(source, filename, "exec", dont_inherit=True)
    tree = _Insert(module).visit(ast.parse(source, filename))
    ast.fix_missing_locations(tree)
    pairs: dict[types.CodeType, types.CodeType] = {}
    _pair(original, compile(tree, filename, "exec", dont_inherit=True), pairs)
    return pairs


class CallRecorder:
    """``with CallRecorder(root, packages) as recorder:`` instruments the project's live
    functions (``root`` is the repository, ``packages`` the top-level packages whose functions
    are recorded); inside it, each ``with recorder.recording():`` records the calls made in it,
    which :meth:`take` then hands over."""

    def __init__(self, root: Path, packages: tuple[str, ...]) -> None:
        self.root = root
        self.packages = packages
        self._prefix = str(root) + "/"
        self._package_of: dict[str, str | None] = {}
        self._swapped: list[tuple[types.FunctionType, types.CodeType]] = []
        self.called: set[tuple[str, str]] = set()
        self.direct: set[tuple[str, str]] = set()
        self.active = False

    @contextlib.contextmanager
    def recording(self) -> Iterator[None]:
        """Record the calls made inside; fails if a project module was imported meanwhile (its
        functions were not instrumented)."""
        if not self._swapped:
            raise RuntimeError("recording() outside `with CallRecorder(...)`: nothing is "
                               "instrumented")
        before = self._loaded()
        self.active = True
        try:
            yield
        finally:
            self.active = False
        late = self._loaded() - before
        if late:
            raise RuntimeError(f"project modules imported during the recording, whose calls "
                               f"were not recorded: {sorted(late)}; import them before it")

    def take(self) -> dict[str, set[tuple[str, str]]]:
        """The calls recorded so far, and a new record."""
        calls = {"called": self.called, "direct": self.direct}
        self.called, self.direct = set(), set()
        return calls

    def _caller_package(self, filename: str) -> str | None:
        if filename not in self._package_of:
            self._package_of[filename] = (
                module_of(filename, self.root).split(".")[0]
                if filename.startswith(self._prefix) else None)
        return self._package_of[filename]

    def hit(self, module: str, top: str) -> None:
        if not self.active:
            return
        key = (module, top)
        self.called.add(key)
        if key not in self.direct:
            # Frame 1 is the recorded function, frame 2 its caller.
            package = self._caller_package(sys._getframe(2).f_code.co_filename)
            if package is not None and package != module.split(".")[0]:
                self.direct.add(key)

    def _project_module(self, filename: str) -> str | None:
        if not filename.startswith(self._prefix) or not filename.endswith(".py"):
            return None
        module = module_of(filename, self.root)
        return module if module.split(".")[0] in self.packages else None

    def _loaded(self) -> set[str]:
        return {name for name in sys.modules if name.split(".")[0] in self.packages}

    def __enter__(self) -> CallRecorder:
        numba_compiled = {id(getattr(value, "py_func", None))
                          for name in self._loaded() for value in vars(sys.modules[name]).values()
                          if isinstance(getattr(value, "py_func", None), types.FunctionType)}
        functions: dict[str, list[types.FunctionType]] = {}
        for obj in gc.get_objects():
            if isinstance(obj, types.FunctionType) and id(obj) not in numba_compiled:
                filename = obj.__code__.co_filename
                if self._project_module(filename) is not None:
                    functions.setdefault(filename, []).append(obj)
        for filename, found in functions.items():
            module = self._project_module(filename)
            assert module is not None
            pairs = _instrumented(filename, module)
            for function in found:
                twin = pairs.get(function.__code__)
                if twin is None:
                    continue  # made from other source (the file changed since its import)
                function.__globals__[HIT] = self.hit
                self._swapped.append((function, function.__code__))
                function.__code__ = twin
        return self

    def __exit__(self, *exc: Any) -> None:
        # Instrumented functions made meanwhile (closures) may outlive this: their name stays
        # bound, to a recorder that is no longer active.
        self.active = False
        for function, code in self._swapped:
            function.__code__ = code
        self._swapped.clear()
