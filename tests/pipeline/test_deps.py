"""A lesson depends on the definitions its render can reach, and on nothing else."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import pytest

from collision_lessons.pipeline.deps import ANALYSIS_CACHE, MISSING, Closure, ModuleGraph
from collision_lessons.pipeline.project import load_project

EMPTY = "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855"  # sha256 of nothing

def code(text: str) -> str:
    return textwrap.dedent(text).lstrip("\n")


CORE = {
    "core/__init__.py": '''
        """Re-exports, as collision_core does."""
        from core.a import f
        from core.b import g
        ''',
    "core/a.py": '''
        """Module a."""
        K = 2.0


        def f(x):
            """Doubles."""
            return K * x


        def unused(x):
            return x
        ''',
    "core/b.py": '''
        def g(x):
            return -x
        ''',
}
CORE = {name: code(text) for name, text in CORE.items()}


def closure(tmp_path: Path, files: dict[str, str], *roots: tuple[str, str | None],
            exclude: tuple[str, ...] = ()) -> Closure:
    for name, text in files.items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        for parent in path.relative_to(tmp_path).parents:
            if parent != Path(".") and not (tmp_path / parent / "__init__.py").exists():
                (tmp_path / parent / "__init__.py").write_text("", encoding="utf-8")
    (tmp_path / "pyproject.toml").write_text(
        '[tool.collision-lessons]\nlessons = "lessons.toml"\nloader = "app:load"\n'
        'scenes = "app:SCENES"\npackages = ["core", "app"]\n'
        f"exclude = {list(exclude)!r}\n".replace("'", '"'), encoding="utf-8")
    return ModuleGraph(load_project(tmp_path)).closure(list(roots))


def scene(body: str) -> dict[str, str]:
    return {**CORE, "app/scene.py": code(body)}


USES_F = scene('''
    from core import f


    class Scene:
        def construct(self):
            return f(1.0)
    ''')


def test_a_function_reached_through_a_package_reexport_is_a_dependency(tmp_path: Path) -> None:
    deps = closure(tmp_path, USES_F, ("app.scene", "Scene"))
    assert deps.names["core.a"] == ["K", "f"]
    assert deps.names["app.scene"] == ["Scene", "f"]
    assert deps.names["core"] == ["f"]


def test_a_module_that_is_only_imported_contributes_no_definition(tmp_path: Path) -> None:
    deps = closure(tmp_path, USES_F, ("app.scene", "Scene"))
    assert deps.digests["core.b"] == EMPTY  # imported by core/__init__, never used


def edited(tmp_path: Path, files: dict[str, str], path: str, old: str, new: str,
           root: tuple[str, str | None] = ("app.scene", "Scene")) -> tuple[Closure, Closure]:
    before = closure(tmp_path / "before", files, root)
    changed = dict(files)
    assert old in changed[path]
    changed[path] = changed[path].replace(old, new)
    return before, closure(tmp_path / "after", changed, root)


def test_editing_the_function_used_changes_the_hash(tmp_path: Path) -> None:
    before, after = edited(tmp_path, USES_F, "core/a.py", "return K * x", "return K * x + 1")
    assert before.digests["core.a"] != after.digests["core.a"]


def test_editing_a_constant_the_function_reads_changes_the_hash(tmp_path: Path) -> None:
    before, after = edited(tmp_path, USES_F, "core/a.py", "K = 2.0", "K = 3.0")
    assert before.digests["core.a"] != after.digests["core.a"]


def test_editing_an_unused_function_of_the_same_module_changes_nothing(tmp_path: Path) -> None:
    before, after = edited(tmp_path, USES_F, "core/a.py", "return x\n", "return x + 1\n")
    assert before.digests == after.digests


def test_editing_a_function_of_another_module_changes_nothing(tmp_path: Path) -> None:
    before, after = edited(tmp_path, USES_F, "core/b.py", "return -x", "return -2 * x")
    assert before.digests == after.digests


def test_comments_and_formatting_do_not_count(tmp_path: Path) -> None:
    before, after = edited(tmp_path, USES_F, "core/a.py", "    return K * x",
                           "    # why: twice\n    return (K\n            * x)  # see notes\n\n")
    assert before.digests == after.digests


def test_a_docstring_counts_as_code(tmp_path: Path) -> None:
    # A scene could show a docstring; only comments are certainly never seen.
    before, after = edited(tmp_path, USES_F, "core/a.py", '"""Doubles."""', '"""Twice."""')
    assert before.digests["core.a"] != after.digests["core.a"]


def test_an_attribute_chain_through_modules_reaches_the_function(tmp_path: Path) -> None:
    deps = closure(tmp_path, scene('''
        import core.a
        from core import b


        class Scene:
            def construct(self):
                return core.a.f(1.0) + b.g(2.0)
        '''), ("app.scene", "Scene"))
    assert deps.names["core.a"] == ["K", "f"]
    assert deps.names["core.b"] == ["g"]


def test_a_module_passed_around_as_a_value_counts_whole(tmp_path: Path) -> None:
    deps = closure(tmp_path, scene('''
        from core import a


        class Scene:
            def construct(self):
                return getattr(a, "unused")(1.0)
        '''), ("app.scene", "Scene"))
    assert deps.names["core.a"] == ["K", "f", "unused"]


def test_an_import_inside_a_function_counts_when_the_function_is_reached(tmp_path: Path) -> None:
    files = scene('''
        class Scene:
            def construct(self):
                from core.b import g
                return g(1.0)


        def never_called():
            from core.a import unused
            return unused(1.0)
        ''')
    deps = closure(tmp_path, files, ("app.scene", "Scene"))
    assert deps.names["core.b"] == ["g"]
    assert deps.digests.get("core.a", EMPTY) == EMPTY


def test_a_star_import_is_followed_for_the_names_used(tmp_path: Path) -> None:
    deps = closure(tmp_path, scene('''
        from core.a import *


        class Scene:
            def construct(self):
                return f(1.0)
        '''), ("app.scene", "Scene"))
    assert "f" in deps.names["core.a"]


def test_a_relative_import_is_resolved(tmp_path: Path) -> None:
    files = {**CORE, "app/helpers.py": "def h():\n    return 1\n",
             "app/scene.py": "from .helpers import h\n\n\nclass Scene:\n    x = h()\n"}
    deps = closure(tmp_path, files, ("app.scene", "Scene"))
    assert deps.names["app.helpers"] == ["h"]


def test_a_base_class_in_another_module_and_what_its_methods_use_are_reached(
        tmp_path: Path) -> None:
    files = {**CORE,
             "app/base.py": "from core import g\n\n\nclass Base:\n    def m(self):\n"
                            "        return g(1)\n",
             "app/scene.py": "from app.base import Base\n\n\nclass Scene(Base):\n    pass\n"}
    deps = closure(tmp_path, files, ("app.scene", "Scene"))
    assert deps.names["app.base"] == ["Base", "g"]
    assert deps.names["core.b"] == ["g"]


def test_top_level_side_effects_of_every_imported_module_count(tmp_path: Path) -> None:
    files = {**CORE,
             "core/b.py": "SEEN = []\nSEEN.append(1)\n\n\ndef g(x):\n    return -x\n\n\n"
                          "if __name__ == '__main__':\n    print(g(1))\n",
             "app/scene.py": "from core import f\n\n\nclass Scene:\n    pass\n"}
    before = closure(tmp_path / "1", files, ("app.scene", "Scene"))
    # The call at top level runs on import; the main block never does.
    assert before.names["core.b"] == ["SEEN"]
    changed = {**files, "core/b.py": files["core/b.py"].replace("print(g(1))", "print(2)")}
    assert closure(tmp_path / "2", changed, ("app.scene", "Scene")).digests == before.digests
    changed = {**files, "core/b.py": files["core/b.py"].replace("append(1)", "append(2)")}
    assert closure(tmp_path / "3", changed, ("app.scene", "Scene")).digests != before.digests


def test_a_definition_with_an_unknown_decorator_counts_as_a_side_effect(tmp_path: Path) -> None:
    files = {**CORE,
             "core/b.py": "REGISTRY = {}\n\n\ndef register(fn):\n    REGISTRY[fn.__name__] = fn\n"
                          "    return fn\n\n\n@register\ndef g(x):\n    return -x\n",
             "app/scene.py": "import core\n\n\nclass Scene:\n    pass\n"}
    deps = closure(tmp_path, files, ("app.scene", "Scene"))
    assert deps.names["core.b"] == ["REGISTRY", "g", "register"]


def test_a_module_that_does_not_parse_counts_whole_by_its_text(tmp_path: Path) -> None:
    files = {**CORE, "core/b.py": "def g(x:\n    return -x\n"}
    before = closure(tmp_path / "1", files, ("core", "f"))
    after = closure(tmp_path / "2", {**files, "core/b.py": files["core/b.py"] + "# more\n"},
                    ("core", "f"))
    assert before.digests["core.b"] != after.digests["core.b"]


def test_a_missing_module_is_recorded_as_missing(tmp_path: Path) -> None:
    deps = closure(tmp_path, USES_F, ("app.gone", "Scene"))
    assert deps.digests["app.gone"] == MISSING


def test_excluded_packages_are_not_dependencies(tmp_path: Path) -> None:
    files = {**CORE, "app/tools/__init__.py": "", "app/tools/x.py": "def t():\n    return 1\n",
             "app/scene.py": "from app.tools.x import t\n\n\nclass Scene:\n    y = t()\n"}
    deps = closure(tmp_path, files, ("app.scene", "Scene"), exclude=("app.tools",))
    assert not any(module.startswith("app.tools") for module in deps.digests)


def test_the_real_scenes_depend_on_the_core_functions_they_call() -> None:
    repo = Path(__file__).resolve().parents[2]
    graph = ModuleGraph(load_project(repo))
    deps = graph.closure([("scenes.kit.motion", "LessonScene")])
    assert "scenes.kit.theme" in deps.digests
    assert deps.names["scenes.kit.motion"]  # the machinery every lesson shares


# -- the analyses kept between runs ----------------------------------------------------------

def _project_with_media(tmp_path: Path) -> Path:
    closure(tmp_path, USES_F, ("app.scene", "Scene"))
    (tmp_path / "media").mkdir()
    return tmp_path


class Analyses:
    """Counts the modules parsed; ``new_process()`` forgets what this process analysed."""

    def __init__(self, monkeypatch: pytest.MonkeyPatch) -> None:
        import collision_lessons.pipeline.deps as deps_module

        self.seen: list[str] = []
        self._monkeypatch, self._module = monkeypatch, deps_module
        real = deps_module.analyse

        def counting(graph: object, name: str, path: Path, source: bytes) -> object:
            self.seen.append(name)
            return real(graph, name, path, source)  # type: ignore[arg-type]

        monkeypatch.setattr(deps_module, "analyse", counting)
        self.new_process()

    def new_process(self) -> None:
        self._monkeypatch.setattr(self._module, "_ANALYSED", {})
        self.seen.clear()


def first_run(root: Path) -> Closure:
    graph = ModuleGraph(load_project(root))
    found = graph.closure([("app.scene", "Scene")])
    graph.save()
    return found


def test_a_second_run_reads_the_analyses_instead_of_parsing_again(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    root = _project_with_media(tmp_path)
    analyses = Analyses(monkeypatch)
    expected = first_run(root)
    assert "core.a" in analyses.seen and (root / "media" / ".cache" / ANALYSIS_CACHE).is_file()
    analyses.new_process()
    again = ModuleGraph(load_project(root)).closure([("app.scene", "Scene")])
    assert analyses.seen == [] and again == expected  # the same digests, from the file


def test_an_edited_module_is_analysed_again_and_the_others_are_not(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    root = _project_with_media(tmp_path)
    analyses = Analyses(monkeypatch)
    before = first_run(root)
    (root / "core" / "a.py").write_text(CORE["core/a.py"].replace("K * x", "x * K"))
    analyses.new_process()
    after = ModuleGraph(load_project(root)).closure([("app.scene", "Scene")])
    assert analyses.seen == ["core.a"]
    assert after.digests["core.a"] != before.digests["core.a"]
    assert after.digests["app.scene"] == before.digests["app.scene"]


def test_the_cache_is_written_only_for_new_analyses_one_entry_per_file(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    root = _project_with_media(tmp_path)
    analyses = Analyses(monkeypatch)
    first_run(root)
    cache = root / "media" / ".cache" / ANALYSIS_CACHE
    before, written = json.loads(cache.read_text())["modules"], cache.stat().st_ino
    analyses.new_process()
    first_run(root)
    assert cache.stat().st_ino == written  # nothing new: not written again
    (root / "core" / "a.py").write_text(CORE["core/a.py"].replace("K * x", "x * K"))
    analyses.new_process()
    first_run(root)
    after = json.loads(cache.read_text())["modules"]
    assert {tuple(json.loads(key)[:2]) for key in after.keys() ^ before.keys()} == {
        ("core.a", "core/a.py")}
    assert len(after) == len(before)
    assert {k: v for k, v in after.items() if k in before} == {
        k: v for k, v in before.items() if k in after}
    analyses.new_process()
    ModuleGraph(load_project(root)).closure([("app.scene", "Scene")])
    assert analyses.seen == []


def test_a_damaged_or_foreign_cache_is_ignored(tmp_path: Path,
                                               monkeypatch: pytest.MonkeyPatch) -> None:
    root = _project_with_media(tmp_path)
    expected = ModuleGraph(load_project(root), persist=False).closure([("app.scene", "Scene")])
    cache = root / "media" / ".cache" / ANALYSIS_CACHE
    cache.parent.mkdir(parents=True)
    for text in ("{not json", '{"schema": "something-else/9", "modules": {}}', "[]"):
        cache.write_text(text)
        Analyses(monkeypatch)
        graph = ModuleGraph(load_project(root))
        assert graph.closure([("app.scene", "Scene")]) == expected
        graph.save()  # replaced by a good one
    assert ModuleGraph(load_project(root))._stored_entries()
