"""Editing a core function re-renders the lessons that call it: every function of the core a
lesson ran, edited one at a time in a copy of the rendered repository, against the plan.

The lessons' own calls are recorded in their builds (``lesson_calls``,
tests/call_recorder.py). The functions are edited in PARTS tests, each its own xdist unit
(``ONE_UNIT_PER_TEST``, tests/xdist_groups.py): a hundred plans in one test were the longest
unit of the run.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest
from call_recorder import module_of
from pipeline_helpers import REPO, copy_rendered, lessons_to_render

pytestmark = pytest.mark.render

#: Each test of this file is a unit of its own (tests/xdist_groups.py).
ONE_UNIT_PER_TEST = True

Calls = dict[str, dict[str, set[tuple[str, str]]]]
CORE_FILES = sorted(p.relative_to(REPO).as_posix() for p in (REPO / "collision_core").rglob("*.py"))
#: The core's functions are edited in this many parts, each a test (a function in every PARTS-th).
PARTS = 8


def core_functions(path: Path) -> Iterator[tuple[str, int, int]]:
    """Every top-level function of ``path`` with a body of its own lines: (name, line where its
    body ends, indentation of its body). Overload stubs (``def f(...): ...``, on one line or
    with the signature over several) have none and are left out: a statement after a stub's
    ``...`` would not parse."""
    for node in ast.parse(path.read_bytes()).body:
        if not isinstance(node, ast.FunctionDef) or node.end_lineno is None:
            continue
        first = node.body[0]
        stub = (len(node.body) == 1 and isinstance(first, ast.Expr)
                and isinstance(first.value, ast.Constant) and first.value.value is Ellipsis)
        if not stub and first.lineno > node.lineno:
            yield node.name, node.end_lineno, node.body[0].col_offset


def all_core_functions() -> Iterator[tuple[str, str, int, int]]:
    """:func:`core_functions` of every core file, with the file (relative to the repository)."""
    for relative in CORE_FILES:
        for name, end, indent in core_functions(REPO / relative):
            yield relative, name, end, indent


def callers_of(calls: Calls, module: str, name: str) -> tuple[set[str], bool]:
    """The lessons that ran ``module.name``, and whether a scene called it itself."""
    callers = {lesson for lesson, sets in calls.items() if (module, name) in sets["called"]}
    direct = any((module, name) in sets["direct"] for sets in calls.values())
    return callers, direct


@pytest.fixture(scope="module")
def edited_copy(rendered_repo: Path, tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A copy of the rendered repository, one per worker; each test restores what it edits."""
    return copy_rendered(rendered_repo, tmp_path_factory.mktemp("core-edits") / "repo")


def test_the_edits_cover_the_core_the_lessons_run(lesson_calls: Calls) -> None:
    """The tests below are not vacuous: at least ten core functions that lessons run, four of
    them called by one scene itself."""
    ran = exact = 0
    for relative, name, _, _ in all_core_functions():
        callers, direct = callers_of(lesson_calls, module_of(str(REPO / relative), REPO), name)
        ran += bool(callers)
        exact += direct and len(callers) == 1
    assert ran >= 10 and exact >= 4


@pytest.mark.parametrize("part", range(PARTS))
def test_editing_a_core_function_re_renders_the_lessons_that_call_it(
        edited_copy: Path, lesson_calls: Calls, part: int) -> None:
    """Every core function a lesson ran (this part of them): editing it re-renders at least the
    lessons that ran it (never fewer: a stale video), and exactly that lesson for a function one
    scene calls itself (the bounce lesson's ``bounce_schedule``). What the code of several
    lessons can reach re-renders all of them even if their parameters never take that branch
    today (the floor in ``simulate`` can reach ``collide``): definitions are what is hashed, not
    runs."""
    root, edited = edited_copy, False
    for i, (relative, name, end, indent) in enumerate(all_core_functions()):
        module = module_of(str(REPO / relative), REPO)
        callers, direct = callers_of(lesson_calls, module, name)
        if i % PARTS != part or not callers:
            continue
        edited = True
        path = root / relative
        original = path.read_text(encoding="utf-8")
        lines = original.splitlines(keepends=True)
        # One more statement at the end of the function: its code (and AST) changes.
        lines.insert(end, " " * indent + "pass\n")
        path.write_text("".join(lines), encoding="utf-8")
        try:
            rendered = lessons_to_render(root)
        finally:
            path.write_text(original, encoding="utf-8")
        assert rendered >= callers, f"editing {module}.{name}"
        if direct and len(callers) == 1:
            assert rendered == callers, f"editing {module}.{name}, which one scene calls"
    if edited:
        assert lessons_to_render(root) == set()
