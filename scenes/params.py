"""Load and check ``scenes/lessons.toml``: every lesson, its scene and its parameters.

This module imports neither manim nor the core, so listing lessons is fast. Each scene has a
frozen parameter dataclass, checked when it is created: a lesson with a bad value, a missing
parameter or an unknown key (a typo such as ``m_1``) raises :class:`LessonError` naming the lesson,
the scene, the parameter, the value and the allowed range, before any frame is drawn.

File format::

    [lessons.<name>]          # name: letters, digits, '-', '_'
    scene = "EqualMassExchange"
    title = "..."
    description = "..."
    [lessons.<name>.params]
    m = 1.0

All parameters are required: ``lessons.toml`` is the only place their values live.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, ClassVar

__all__ = [
    "DEFAULT_LESSONS_FILE",
    "LESSONS_FILE_ENV",
    "LESSON_ENV",
    "PARAMS",
    "SCENES",
    "EqualMassExchangeParams",
    "HeavyOnLightTwiceUParams",
    "Lesson",
    "LessonError",
    "LightOnHeavyReboundParams",
    "ReboundHeightDerivationParams",
    "lesson_for_scene",
    "load_lessons",
    "make_params",
]

DEFAULT_LESSONS_FILE = Path(__file__).with_name("lessons.toml")
#: Names the lesson a plain ``manim`` render of a scene file uses.
LESSON_ENV = "COLLISION_LESSON"
#: Optional other lessons file for a plain ``manim`` render (tests, trying out numbers).
LESSONS_FILE_ENV = "COLLISION_LESSONS_FILE"

#: Scene class name -> module that defines it.
SCENES: dict[str, str] = {
    "EqualMassExchange": "scenes.equal_mass_exchange",
    "LightOnHeavyRebound": "scenes.light_on_heavy_rebound",
    "HeavyOnLightTwiceU": "scenes.heavy_on_light_twice_u",
    "ReboundHeightDerivation": "scenes.rebound_height_derivation",
}

_NAME = re.compile(r"^[A-Za-z0-9_-]+$")
_LESSON_KEYS = ("scene", "title", "description", "params")
MAX_BOUNCES = 6


class LessonError(ValueError):
    """A lesson that cannot be rendered; the message names lesson, scene, parameter and range."""

    def __init__(
        self,
        message: str,
        *,
        lesson: str | None = None,
        scene: str | None = None,
        parameter: str | None = None,
    ) -> None:
        self.lesson = lesson
        self.scene = scene
        self.parameter = parameter
        self.detail = message
        where = []
        if lesson is not None:
            where.append(f"lesson '{lesson}'")
        if scene is not None:
            where.append(f"scene {scene}")
        prefix = " / ".join(where)
        super().__init__(f"{prefix}: {message}" if prefix else message)

    def within(self, *, lesson: str | None = None, scene: str | None = None) -> LessonError:
        """The same error, with the lesson (and scene) that it belongs to named."""
        return LessonError(
            self.detail,
            lesson=lesson if lesson is not None else self.lesson,
            scene=scene if scene is not None else self.scene,
            parameter=self.parameter,
        )


def _param(unit: str, doc: str) -> Any:
    return field(metadata={"unit": unit, "doc": doc})


class _Params:
    """Shared checks for the parameter dataclasses (each check names parameter and range)."""

    scene: ClassVar[str]

    def _fail(self, name: str, allowed: str) -> LessonError:
        value = getattr(self, name)
        unit = _unit(type(self), name)
        return LessonError(
            f"parameter {name} = {value!r}{' ' + unit if unit else ''} is not allowed: "
            f"{name} must be {allowed}",
            scene=self.scene,
            parameter=name,
        )

    def _number(self, name: str) -> float:
        value = getattr(self, name)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self._fail(name, "a number")
        if not math.isfinite(value):
            raise self._fail(name, "a finite number")
        return float(value)

    def _positive(self, name: str) -> None:
        unit = _unit(type(self), name)
        if self._number(name) <= 0:
            raise self._fail(name, f"> 0 {unit}".rstrip())


def _unit(cls: type, name: str) -> str:
    for f in dataclasses.fields(cls):
        if f.name == name:
            return str(f.metadata.get("unit", ""))
    return ""


@dataclass(frozen=True)
class EqualMassExchangeParams(_Params):
    """Two identical balls, elastic: first with ball 2 at rest, then with both moving."""

    scene: ClassVar[str] = "EqualMassExchange"
    m: float = _param("kg", "mass of each ball")
    u1: float = _param("m/s", "velocity of ball 1 before the first collision")
    u2: float = _param("m/s", "velocity of ball 2 before the first collision")
    second_u1: float = _param("m/s", "velocity of ball 1 before the second collision")
    second_u2: float = _param("m/s", "velocity of ball 2 before the second collision")

    def __post_init__(self) -> None:
        self._positive("m")
        for first, second in (("u1", "u2"), ("second_u1", "second_u2")):
            u1, u2 = self._number(first), self._number(second)
            if not u1 > u2:
                raise self._fail(
                    first,
                    f"greater than {second} = {u2!r} m/s (ball 1 starts on the left; "
                    "otherwise the balls never meet)",
                )


@dataclass(frozen=True)
class _OneMovingParams(_Params):
    """Ball 1 moves at u1 towards ball 2 at rest (u2 = 0), elastic."""

    m1: float = _param("kg", "mass of the moving ball")
    m2: float = _param("kg", "mass of the ball at rest")
    u1: float = _param("m/s", "velocity of ball 1 before the collision (ball 2 is at rest)")

    def _check_common(self) -> None:
        self._positive("m1")
        self._positive("m2")
        if self._number("u1") <= 0:
            raise self._fail("u1", "> 0 m/s (ball 2 is at rest on its right; otherwise they "
                                   "never meet)")


@dataclass(frozen=True)
class LightOnHeavyReboundParams(_OneMovingParams):
    """A light ball on a heavy one at rest; then a wall, the limit of infinite mass."""

    scene: ClassVar[str] = "LightOnHeavyRebound"

    def __post_init__(self) -> None:
        self._check_common()
        if not self.m1 < self.m2:
            raise self._fail("m1", f"less than m2 = {self.m2!r} kg (a light ball on a heavy one)")


@dataclass(frozen=True)
class HeavyOnLightTwiceUParams(_OneMovingParams):
    """A heavy ball on a light one at rest."""

    scene: ClassVar[str] = "HeavyOnLightTwiceU"

    def __post_init__(self) -> None:
        self._check_common()
        if not self.m1 > self.m2:
            raise self._fail("m1", f"greater than m2 = {self.m2!r} kg (a heavy ball on a "
                                   "light one)")


@dataclass(frozen=True)
class ReboundHeightDerivationParams(_Params):
    """A ball dropped from h onto a floor rebounds to h_rebound; e = sqrt(h_rebound / h)."""

    scene: ClassVar[str] = "ReboundHeightDerivation"
    h: float = _param("m", "height the ball is dropped from")
    h_rebound: float = _param("m", "height of the first rebound")
    g: float = _param("m/s²", "gravitational acceleration")
    bounces: int = _param("", "number of bounces shown")

    def __post_init__(self) -> None:
        self._positive("h")
        self._positive("g")
        h_rebound = self._number("h_rebound")
        if not 0 < h_rebound <= self.h:
            raise self._fail("h_rebound", f"in (0, h] = (0, {self.h!r}] m, so that "
                                          "e = √(h_rebound/h) is in (0, 1] (a ball cannot "
                                          "rebound higher than it fell)")
        n = self.bounces
        if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_BOUNCES:
            raise self._fail("bounces", f"a whole number from 1 to {MAX_BOUNCES}")


#: Scene class name -> its parameter dataclass.
PARAMS: dict[str, type[_Params]] = {
    cls.scene: cls
    for cls in (
        EqualMassExchangeParams,
        LightOnHeavyReboundParams,
        HeavyOnLightTwiceUParams,
        ReboundHeightDerivationParams,
    )
}


@dataclass(frozen=True)
class Lesson:
    """One lesson of ``lessons.toml``; ``params`` is the scene's checked parameter dataclass."""

    name: str
    scene: str
    title: str
    description: str
    params: Any

    def __post_init__(self) -> None:
        if not _NAME.match(self.name):
            raise LessonError(
                f"lesson name {self.name!r} is not allowed: use letters, digits, '-' and '_'",
                lesson=self.name,
            )
        expected = PARAMS.get(self.scene)
        if expected is None or not isinstance(self.params, expected):
            raise LessonError(
                f"params must be a {expected.__name__ if expected else 'known scene'}'s "
                f"parameters, got {type(self.params).__name__}",
                lesson=self.name,
                scene=self.scene,
            )


def _did_you_mean(key: str, allowed: list[str]) -> str:
    close = difflib.get_close_matches(key, allowed, n=1)
    return f" (did you mean '{close[0]}'?)" if close else ""


def make_params(scene: str, values: Mapping[str, Any], *, lesson: str | None = None) -> Any:
    """Build the parameter dataclass of ``scene`` from ``values``; unknown or missing keys are
    errors, and so is any value outside its range."""
    cls = PARAMS.get(scene)
    if cls is None:
        raise LessonError(
            f"unknown scene {scene!r}; known scenes: {', '.join(SCENES)}", lesson=lesson
        )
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
            f"missing parameter(s) {', '.join(missing)}; every parameter of {scene} must be "
            f"given: {', '.join(allowed)}",
            lesson=lesson, scene=scene, parameter=missing[0],
        )
    try:
        return cls(**values)
    except LessonError as error:
        raise error.within(lesson=lesson, scene=scene) from None


def _lesson(name: str, table: Any) -> Lesson:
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
    params = table.get("params")
    if not isinstance(params, dict):
        raise LessonError("[params] table is missing", lesson=name, scene=table["scene"])
    return Lesson(
        name=name,
        scene=table["scene"],
        title=table["title"],
        description=table["description"],
        params=make_params(table["scene"], params, lesson=name),
    )


def load_lessons(path: str | os.PathLike[str] | None = None) -> dict[str, Lesson]:
    """Every lesson of the lessons file (default ``scenes/lessons.toml``), in file order.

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
    return {name: _lesson(name, table) for name, table in lessons.items()}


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
