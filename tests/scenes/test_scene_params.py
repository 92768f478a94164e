"""lessons.toml is the one source of parameters, and a bad one is refused with a clear message."""

from __future__ import annotations

import dataclasses
import tomllib
from pathlib import Path

import pytest

from scenes.params import (
    DEFAULT_LESSONS_FILE,
    LESSON_ENV,
    LESSONS_FILE_ENV,
    PARAMS,
    SCENES,
    Lesson,
    LessonError,
    lesson_for_scene,
    load_lessons,
)

# The defaults the issue asks for (lesson module numbers).
ISSUE_DEFAULTS = {
    "equal-mass-exchange": ("EqualMassExchange",
                            {"m": 1.0, "u1": 2.0, "u2": 0.0, "second_u1": 2.0, "second_u2": -1.0}),
    "light-on-heavy-rebound": ("LightOnHeavyRebound", {"m1": 0.1, "m2": 10.0, "u1": 2.0}),
    "heavy-on-light-twice-u": ("HeavyOnLightTwiceU", {"m1": 10.0, "m2": 0.1, "u1": 2.0}),
    "rebound-height-derivation": ("ReboundHeightDerivation",
                                  {"h": 1.0, "h_rebound": 0.6, "g": 9.8, "bounces": 4}),
}


def write_lessons(tmp_path: Path, name: str, scene: str, params: dict[str, object],
                  extra: str = "") -> Path:
    lines = [f"[lessons.{name}]", f'scene = "{scene}"', 'title = "T"', 'description = "D"', extra,
             f"[lessons.{name}.params]"]
    for key, value in params.items():
        lines.append(f"{key} = {value!r}".replace("'", '"'))
    path = tmp_path / "lessons.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def test_the_checked_in_file_holds_the_issue_defaults_for_every_scene() -> None:
    lessons = load_lessons()
    assert {n: (lesson.scene, dataclasses.asdict(lesson.params)) for n, lesson in lessons.items()} \
        == ISSUE_DEFAULTS
    assert set(SCENES) == set(PARAMS) == {scene for scene, _ in ISSUE_DEFAULTS.values()}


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


@pytest.mark.parametrize(
    ("scene", "params", "parameter", "allowed"),
    [
        ("LightOnHeavyRebound", {"m1": 0.0, "m2": 10.0, "u1": 2.0}, "m1", "must be > 0 kg"),
        ("LightOnHeavyRebound", {"m1": 0.1, "m2": -1.0, "u1": 2.0}, "m2", "must be > 0 kg"),
        ("LightOnHeavyRebound", {"m1": 0.1, "m2": 10.0, "u1": -2.0}, "u1",
         "never meet"),
        ("LightOnHeavyRebound", {"m1": 20.0, "m2": 10.0, "u1": 2.0}, "m1",
         "less than m2"),
        ("HeavyOnLightTwiceU", {"m1": 0.1, "m2": 10.0, "u1": 2.0}, "m1", "greater than m2"),
        ("HeavyOnLightTwiceU", {"m1": 10.0, "m2": 0.1, "u1": 0.0}, "u1", "never meet"),
        ("EqualMassExchange", {"m": 1.0, "u1": 1.0, "u2": 2.0, "second_u1": 2.0,
                               "second_u2": -1.0}, "u1", "greater than u2"),
        ("EqualMassExchange", {"m": 1.0, "u1": 2.0, "u2": 0.0, "second_u1": -1.0,
                               "second_u2": -1.0}, "second_u1", "never meet"),
        ("EqualMassExchange", {"m": -1.0, "u1": 2.0, "u2": 0.0, "second_u1": 2.0,
                               "second_u2": -1.0}, "m", "must be > 0 kg"),
        ("ReboundHeightDerivation", {"h": 0.0, "h_rebound": 0.6, "g": 9.8, "bounces": 4}, "h",
         "must be > 0 m"),
        ("ReboundHeightDerivation", {"h": 1.0, "h_rebound": 1.2, "g": 9.8, "bounces": 4},
         "h_rebound", "in (0, h]"),
        ("ReboundHeightDerivation", {"h": 1.0, "h_rebound": 0.0, "g": 9.8, "bounces": 4},
         "h_rebound", "e = √(h_rebound/h) is in (0, 1]"),
        ("ReboundHeightDerivation", {"h": 1.0, "h_rebound": 0.6, "g": 0.0, "bounces": 4}, "g",
         "must be > 0"),
        ("ReboundHeightDerivation", {"h": 1.0, "h_rebound": 0.6, "g": 9.8, "bounces": 0},
         "bounces", "whole number from 1"),
        ("ReboundHeightDerivation", {"h": 1.0, "h_rebound": 0.6, "g": 9.8, "bounces": 2.5},
         "bounces", "whole number from 1"),
        ("LightOnHeavyRebound", {"m1": float("nan"), "m2": 10.0, "u1": 2.0}, "m1",
         "finite number"),
        ("LightOnHeavyRebound", {"m1": float("inf"), "m2": 10.0, "u1": 2.0}, "m1",
         "finite number"),
        ("LightOnHeavyRebound", {"m1": True, "m2": 10.0, "u1": 2.0}, "m1", "a number"),
    ],
)
def test_a_bad_value_names_lesson_scene_parameter_value_and_range(
    tmp_path: Path, scene: str, params: dict[str, object], parameter: str, allowed: str
) -> None:
    text = "\n".join(f"{k} = {_toml(v)}" for k, v in params.items())
    path = tmp_path / "lessons.toml"
    path.write_text(f'[lessons.bad]\nscene = "{scene}"\ntitle = "T"\ndescription = "D"\n'
                    f"[lessons.bad.params]\n{text}\n", encoding="utf-8")
    with pytest.raises(LessonError) as info:
        load_lessons(path)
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


def test_a_lesson_refuses_parameters_of_another_scene() -> None:
    params = load_lessons()["heavy-on-light-twice-u"].params
    with pytest.raises(LessonError, match="LightOnHeavyReboundParams"):
        Lesson("x", "LightOnHeavyRebound", "T", "D", params)


def test_the_checked_in_file_parses_as_plain_toml() -> None:
    data = tomllib.loads(DEFAULT_LESSONS_FILE.read_text(encoding="utf-8"))
    assert list(data) == ["lessons"]
