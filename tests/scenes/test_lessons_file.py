"""lessons.toml is the one source of parameters, and a bad one is refused with a clear message.

The scenes and their parameter classes are found in the scene files without importing Manim;
each scene's oracle (tests/scenes/oracles/) pins its lessons' defaults and the bad values its
parameters must refuse.
"""

from __future__ import annotations

import dataclasses
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest
from oracles import oracle_for

from scenes.kit.lessons import (
    DEFAULT_LESSONS_FILE,
    LESSON_ENV,
    LESSONS_FILE_ENV,
    Lesson,
    check_order,
    check_with_core,
    find_scenes,
    lesson_for_scene,
    load_lessons,
)
from scenes.kit.params import LessonError

SCENES = find_scenes()
BAD_CASES = [(scene, *case) for scene in SCENES for case in oracle_for(scene).BAD]


def write_lessons(tmp_path: Path, name: str, scene: str, params: dict[str, object],
                  extra: str = "") -> Path:
    lines = [f"[lessons.{name}]", f'scene = "{scene}"', 'title = "T"', 'description = "D"', extra,
             f"[lessons.{name}.params]"]
    for key, value in params.items():
        lines.append(f"{key} = {value!r}".replace("'", '"'))
    path = tmp_path / "lessons.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_the_checked_in_file_holds_the_courses_numbers_for_every_lesson() -> None:
    lessons = load_lessons()
    pinned = {name: values for scene in SCENES for name, values in
              oracle_for(scene).DEFAULTS.items()}
    assert {n: dataclasses.asdict(lesson.params) for n, lesson in lessons.items()} == pinned
    assert {lesson.scene for lesson in lessons.values()} == set(SCENES)


def test_each_scene_is_a_class_naming_its_parameters_in_the_file_named_after_it() -> None:
    # EqualMassExchange lives in scenes/equal_mass_exchange.py: the file a reader looks in.
    for name, info in SCENES.items():
        snake = re.sub(r"(?<=[a-z0-9])(?=[A-Z])", "_", name).lower()
        assert info.module == f"scenes.{snake}", name
        assert info.path.name == f"{snake}.py", name
    # A class whose name starts with "_" is a helper, never a scene.
    assert not any(name.startswith("_") for name in SCENES)


def test_the_lessons_are_listed_in_an_order_that_teaches_each_idea_before_it_is_used() -> None:
    # The course page and the manifest show them in this order.
    lessons = load_lessons()
    check_order(lessons.values())
    assert all(lesson.teaches for lesson in lessons.values()), "every lesson teaches something"


def test_an_idea_used_before_it_is_taught_or_taught_twice_is_refused_naming_both() -> None:
    lessons = list(load_lessons().values())
    user = next(i for i, lesson in enumerate(lessons) if lesson.uses)
    teacher = next(i for i, lesson in enumerate(lessons) if lessons[user].uses[0] in
                   lesson.teaches)
    swapped = lessons.copy()
    swapped[user], swapped[teacher] = swapped[teacher], swapped[user]
    with pytest.raises(LessonError, match=rf"lesson '{lessons[user].name}'.*uses "
                                          rf"'{lessons[user].uses[0]}' before it is taught "
                                          rf"\(lesson '{lessons[teacher].name}' teaches it later"):
        check_order(swapped)
    twice = [*lessons, dataclasses.replace(lessons[teacher], name="again")]
    with pytest.raises(LessonError, match=rf"lesson 'again'.*teaches "
                                          rf"'{lessons[teacher].teaches[0]}', which lesson "
                                          rf"'{lessons[teacher].name}' teaches already"):
        check_order(twice)


def test_every_lesson_names_the_sections_of_the_module_it_follows() -> None:
    for lesson in load_lessons().values():
        assert lesson.section is not None, lesson.name


def test_a_section_that_is_not_a_section_number_or_range_is_refused(tmp_path: Path) -> None:
    for bad in ('"nine"', '"9-8"', "9"):
        path = write_lessons(tmp_path, "x", "HeavyOnLightTwiceU",
                             {"m1": 10.0, "m2": 0.1, "u1": 2.0}, extra=f"section = {bad}")
        with pytest.raises(LessonError, match="section must be"):
            load_lessons(path)


def test_every_lesson_is_checked_without_importing_manim() -> None:
    code = ("import sys; from scenes.kit.lessons import load_lessons; n = len(load_lessons()); "
            "assert 'manim' not in sys.modules, sorted(m for m in sys.modules if 'manim' in m); "
            "print(n)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=False, cwd=DEFAULT_LESSONS_FILE.parents[1])
    assert done.returncode == 0, done.stderr
    assert int(done.stdout) == len(load_lessons())


def test_a_parameter_class_that_needs_manim_is_refused_naming_what_it_needs(tmp_path: Path
                                                                           ) -> None:
    (tmp_path / "drawn.py").write_text(
        "from dataclasses import dataclass\n"
        "from manim import RIGHT\n"
        "from scenes.kit.params import LessonParams, param\n"
        "from scenes.kit.motion import LessonScene\n\n"
        "@dataclass(frozen=True)\n"
        "class DrawnParams(LessonParams):\n"
        "    x: float = param('m', 'where')\n"
        "    def __post_init__(self) -> None:\n"
        "        print(RIGHT)\n\n"
        "class Drawn(LessonScene):\n"
        "    Params = DrawnParams\n", encoding="utf-8")
    lessons = write_lessons(tmp_path, "d", "Drawn", {"x": 1.0})
    with pytest.raises(LessonError, match=r"drawn\.py:10: parameter class DrawnParams needs "
                                          r"'RIGHT' from manim \(imported at drawn\.py:2\), "
                                          r"which is not Manim-free"):
        load_lessons(lessons, scenes_dir=tmp_path)


def test_a_constant_the_parameter_class_cannot_see_is_refused_at_the_line_that_uses_it(
        tmp_path: Path) -> None:
    (tmp_path / "hidden.py").write_text(
        "from dataclasses import dataclass\n"
        "from scenes.kit.params import LessonParams, param\n"
        "from scenes.kit.motion import LessonScene\n"
        "try:\n"
        "    LIMIT = 3.0\n"
        "except ImportError:\n"
        "    LIMIT = 4.0\n\n"
        "@dataclass(frozen=True)\n"
        "class HiddenParams(LessonParams):\n"
        "    x: float = param('m', 'where')\n"
        "    def __post_init__(self) -> None:\n"
        "        if self.x > LIMIT:\n"
        "            raise self.fail('x', 'small')\n\n"
        "class Hidden(LessonScene):\n"
        "    Params = HiddenParams\n", encoding="utf-8")
    lessons = write_lessons(tmp_path, "h", "Hidden", {"x": 1.0})
    with pytest.raises(LessonError, match=r"hidden\.py:13: parameter class HiddenParams needs "
                                          r"'LIMIT', which is not an import, definition or "
                                          r"constant at the top level of hidden\.py"):
        load_lessons(lessons, scenes_dir=tmp_path)


def test_a_constant_taken_from_another_scene_file_is_refused_naming_both_files(
        tmp_path: Path) -> None:
    (tmp_path / "first.py").write_text("LANES = 3\n", encoding="utf-8")
    (tmp_path / "second.py").write_text(
        "from dataclasses import dataclass\n"
        "from scenes.kit.params import LessonParams, param\n"
        "from scenes.kit.motion import LessonScene\n"
        "from scenes.first import LANES\n\n"
        "@dataclass(frozen=True)\n"
        "class SecondParams(LessonParams):\n"
        "    x: float = param('m', 'where')\n"
        "    def __post_init__(self) -> None:\n"
        "        assert LANES\n\n"
        "class Second(LessonScene):\n"
        "    Params = SecondParams\n", encoding="utf-8")
    lessons = write_lessons(tmp_path, "s", "Second", {"x": 1.0})
    with pytest.raises(LessonError, match=r"second\.py: parameter class SecondParams needs "
                                          r"'LANES' from the scene file scenes\.first, which is "
                                          r"not a parameter class it can read: first\.py "
                                          r"defines no class LANES"):
        load_lessons(lessons, scenes_dir=tmp_path)


def test_a_parameter_given_as_a_whole_number_arrives_as_a_float(tmp_path: Path) -> None:
    path = write_lessons(tmp_path, "w", "HeavyOnLightTwiceU", {"m1": 10, "m2": 0.1, "u1": 2})
    params = load_lessons(path)["w"].params
    assert type(params.m1) is float and type(params.u1) is float
    assert (params.m1, params.u1) == (10.0, 2.0)


def test_every_lesson_has_a_title_and_a_description() -> None:
    for lesson in load_lessons().values():
        assert lesson.title.strip() and lesson.description.strip()


def test_params_are_frozen() -> None:
    lesson = load_lessons()["light-on-heavy-rebound"]
    with pytest.raises(dataclasses.FrozenInstanceError):
        lesson.params.m1 = 2.0  # type: ignore[misc]


def test_a_typo_in_a_parameter_name_is_an_error_naming_lesson_scene_and_key(tmp_path: Path) \
        -> None:
    path = write_lessons(tmp_path, "typo", "LightOnHeavyRebound",
                         {"m_1": 0.1, "m2": 10.0, "u1": 2.0})
    with pytest.raises(LessonError) as info:
        load_lessons(path)
    message = str(info.value)
    for part in ("lesson 'typo'", "LightOnHeavyRebound", "'m_1'", "did you mean 'm1'"):
        assert part in message
    assert info.value.parameter == "m_1"


def test_an_unknown_key_of_a_lesson_is_an_error(tmp_path: Path) -> None:
    path = write_lessons(tmp_path, "x", "HeavyOnLightTwiceU",
                         {"m1": 10.0, "m2": 0.1, "u1": 2.0}, extra='titel = "oops"')
    with pytest.raises(LessonError, match=r"unknown key 'titel'.*did you mean 'title'"):
        load_lessons(path)


def test_a_missing_parameter_is_an_error(tmp_path: Path) -> None:
    path = write_lessons(tmp_path, "x", "HeavyOnLightTwiceU", {"m1": 10.0, "m2": 0.1})
    with pytest.raises(LessonError, match=r"missing parameter.*u1"):
        load_lessons(path)


@pytest.mark.parametrize(("scene", "params", "parameter", "allowed"), BAD_CASES)
def test_a_bad_value_names_lesson_scene_parameter_value_and_range(
    tmp_path: Path, scene: str, params: dict[str, object], parameter: str, allowed: str
) -> None:
    text = "\n".join(f"{k} = {_toml(v)}" for k, v in params.items())
    path = tmp_path / "lessons.toml"
    path.write_text(f'[lessons.bad]\nscene = "{scene}"\ntitle = "T"\ndescription = "D"\n'
                    f"[lessons.bad.params]\n{text}\n", encoding="utf-8")
    with pytest.raises(LessonError) as info:
        # Checks that need the core are made before the first frame, not when the file is read.
        lesson = load_lessons(path)["bad"]
        check_with_core(lesson.params, lesson.question, lesson="bad", scene=scene)
    message = str(info.value)
    assert message.startswith(f"lesson 'bad' / scene {scene}: parameter {parameter} = ")
    assert allowed in message
    assert info.value.parameter == parameter


def _toml(value: object) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float) and value != value:
        return "nan"
    if value == float("inf"):
        return "inf"
    return repr(value)


def test_a_lesson_name_outside_letters_digits_dash_underscore_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "lessons.toml"
    path.write_text('[lessons."../evil"]\nscene = "HeavyOnLightTwiceU"\ntitle = "T"\n'
                    'description = "D"\n[lessons."../evil".params]\nm1 = 10.0\nm2 = 0.1\n'
                    "u1 = 2.0\n", encoding="utf-8")
    with pytest.raises(LessonError, match="letters, digits"):
        load_lessons(path)


def test_an_unknown_scene_is_refused(tmp_path: Path) -> None:
    path = write_lessons(tmp_path, "x", "NoSuchScene", {"m": 1.0})
    with pytest.raises(LessonError, match="unknown scene 'NoSuchScene'"):
        load_lessons(path)


def test_a_file_that_is_not_toml_is_refused_with_its_path(tmp_path: Path) -> None:
    path = tmp_path / "lessons.toml"
    path.write_text("[lessons.x\n", encoding="utf-8")
    with pytest.raises(LessonError, match="not valid TOML"):
        load_lessons(path)


def test_lesson_for_scene_takes_the_first_lesson_of_the_scene_or_the_one_named(tmp_path: Path) \
        -> None:
    assert lesson_for_scene("HeavyOnLightTwiceU", env={}).name == "heavy-on-light-twice-u"
    data = DEFAULT_LESSONS_FILE.read_text(encoding="utf-8")
    data += ('\n[lessons.heavier]\nscene = "HeavyOnLightTwiceU"\ntitle = "T"\ndescription = "D"\n'
             "[lessons.heavier.params]\nm1 = 50.0\nm2 = 0.1\nu1 = 2.0\n")
    path = tmp_path / "lessons.toml"
    path.write_text(data, encoding="utf-8")
    env = {LESSONS_FILE_ENV: str(path), LESSON_ENV: "heavier"}
    lesson = lesson_for_scene("HeavyOnLightTwiceU", env=env)
    assert lesson.name == "heavier" and lesson.params.m1 == 50.0
    with pytest.raises(LessonError, match="names a lesson of scene HeavyOnLightTwiceU"):
        lesson_for_scene("EqualMassExchange", env=env)
    with pytest.raises(LessonError, match="names no lesson"):
        lesson_for_scene("EqualMassExchange", env={LESSON_ENV: "nope"})


def test_a_lesson_refuses_parameters_that_are_not_a_scenes() -> None:
    with pytest.raises(LessonError, match="a scene's parameters"):
        Lesson("x", "LightOnHeavyRebound", "T", "D", {"m1": 1.0})


def test_the_checked_in_file_parses_as_plain_toml() -> None:
    data = tomllib.loads(DEFAULT_LESSONS_FILE.read_text(encoding="utf-8"))
    assert list(data) == ["lessons"]


def test_the_notes_for_teachers_are_in_the_physics_page_as_the_lessons_file_writes_them() -> None:
    page = (DEFAULT_LESSONS_FILE.parents[1] / "docs" / "PHYSICS.md").read_text(encoding="utf-8")
    for lesson in load_lessons().values():
        for note in lesson.notes:
            assert f"- {note}\n" in page, (lesson.name, note)
