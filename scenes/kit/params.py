"""What a lesson's parameters are: checked values, and what the lesson promises to show.

This module imports neither manim nor the core, so that ``collision-lessons list`` and
``render --dry-run`` can check every lesson's parameters in a fraction of a second.

A scene declares its parameters as a frozen dataclass deriving from :class:`LessonParams`,
defined in the scene's own file (above the scene class, using only this module, the standard
library and :mod:`collision_core`; :mod:`scenes.kit.lessons` reads it from the file without
importing Manim) and named by the scene class::

    @dataclass(frozen=True)
    class DropParams(LessonParams):
        h: float = param("m", "height the ball is dropped from")

        def __post_init__(self) -> None:
            self.require_positive("h")

    class Drop(LessonScene):
        Params = DropParams

Every field is required (``lessons.toml`` is the only place values live); the checks raise
:class:`LessonError` naming the lesson, the scene, the parameter, the value and the allowed
range, before any frame is drawn. Besides its values, a parameter class says what
``collision-lessons verify`` must find in the video: :meth:`LessonParams.expected_runs` (the
collisions the lesson describes, from its parameters alone) and :meth:`LessonParams.apexes` (for
a bouncing ball, the heights marked on screen).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Any, ClassVar

__all__ = [
    "MOTIONS",
    "Apexes",
    "ExpectedRun",
    "HeadOnParams",
    "LessonError",
    "LessonParams",
    "OneBallOnAnotherParams",
    "SwingApex",
    "motion_claims",
    "param",
]


#: What a body may do in a collision, as a question's choices name it (:func:`motion_claims`).
MOTIONS = ("stops", "bounces-back", "keeps-going", "stays-at-rest", "moves-off")
#: A velocity this small beside the collision's others is a rounding residue: zero.
_RESIDUE = 1e-9


def motion_claims(u: float, v: float, scale: float) -> dict[str, bool]:
    """Which of :data:`MOTIONS` a body does, moving at ``u`` before the collision and ``v``
    after it (``scale``: the size of the collision's velocities): exactly one is true."""
    before_zero, after_zero = abs(u) <= _RESIDUE * scale, abs(v) <= _RESIDUE * scale
    does = ("stays-at-rest" if after_zero else "moves-off") if before_zero else \
        "stops" if after_zero else "bounces-back" if (u > 0) != (v > 0) else "keeps-going"
    return {motion: motion == does for motion in MOTIONS}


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


def param(unit: str, doc: str) -> Any:
    """A parameter field: its SI unit (as written on screen) and what it is."""
    return field(metadata={"unit": unit, "doc": doc})


@dataclass(frozen=True)
class ExpectedRun:
    """A collision the lesson describes, for ``verify``: masses (``inf`` a wall or floor, None
    any finite mass) and velocities before, in body order; ``e``, ``g`` and, for a drop, the
    height."""

    what: str
    masses: tuple[float | None, ...]
    velocities: tuple[float, ...]
    e: float = 1.0
    gravity: float = 0.0
    drop_height: float | None = None
    #: A contact that lasts (a spring bumper between the bodies): its spring constant, N/m.
    stiffness: float | None = None


@dataclass(frozen=True)
class Apexes:
    """A bouncing ball's apexes, for ``verify``: dropped from ``h`` (m), each apex ``e2`` times
    the one before, apexes ``0 .. marked`` marked on screen (each must be read)."""

    h: float
    e2: float
    marked: int


@dataclass(frozen=True)
class SwingApex:
    """A ballistic pendulum the lesson swings, for ``verify``: a dart of mass ``m`` (kg) at
    ``v`` (m/s) sticks in a block of mass ``M`` hanging at rest, and the pair swings up; verify
    reads the apex from the video against ``H = V^2/(2 g)`` with ``V = m v/(m + M)``, worked out
    by the core from these values alone."""

    what: str
    m: float
    v: float
    M: float
    g: float


class LessonParams:
    """Base of the parameter dataclasses: the checks (each names parameter and range; the loader
    adds the lesson and the scene) and what the lesson shows."""

    def fail(self, name: str, allowed: str) -> LessonError:
        """The error for parameter ``name``: its value and unit, and what is ``allowed``."""
        value = getattr(self, name)
        unit = unit_of(type(self), name)
        return LessonError(
            f"parameter {name} = {value!r}{' ' + unit if unit else ''} is not allowed: "
            f"{name} must be {allowed}",
            parameter=name,
        )

    def require_number(self, name: str) -> float:
        value = getattr(self, name)
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(name, "a number")
        if not math.isfinite(value):
            raise self.fail(name, "a finite number")
        return float(value)

    def require_positive(self, name: str) -> float:
        value = self.require_number(name)
        if value <= 0:
            raise self.fail(name, f"> 0 {unit_of(type(self), name)}".rstrip())
        return value

    def require_count(self, name: str, lo: int, hi: int) -> int:
        n = getattr(self, name)
        if isinstance(n, bool) or not isinstance(n, int) or not lo <= n <= hi:
            raise self.fail(name, f"a whole number from {lo} to {hi}")
        return int(n)

    def require_meeting(self, left: str, right: str | None = None) -> None:
        """The body whose velocity is ``left`` starts on the left of the other one, whose
        velocity is ``right`` (None: it is at rest): it must be the faster towards the right,
        or they never meet."""
        u_left = self.require_number(left)
        if right is None:
            if not u_left > 0:
                raise self.fail(left, "> 0 m/s (the body on its right is at rest; otherwise "
                                      "they never meet)")
            return
        u_right = self.require_number(right)
        if not u_left > u_right:
            raise self.fail(left, f"greater than {right} = {u_right!r} m/s (this body starts "
                                  "on the left; otherwise the two never meet)")

    def require_restitution(self, name: str) -> float:
        e = self.require_number(name)
        if not 0.0 <= e <= 1.0:
            raise self.fail(name, "in [0, 1] (0: the balls stick together, 1: elastic)")
        return e

    def expected_runs(self) -> list[ExpectedRun]:
        """The collisions the lesson's video shows, from the parameters alone (for verify)."""
        return []

    def apexes(self) -> Apexes | None:
        """The apexes of a bouncing ball the video marks, or None (no bouncing ball)."""
        return None

    def claims(self) -> dict[str, bool]:
        """What the lesson's question may offer as choices, by key, each true or false for
        these parameters (worked out from the core): the lessons file's question names some
        of them, and exactly one of those must be true (:mod:`scenes.kit.lessons`).

        A subclass imports the core functions it calls inside this method, not at the top of
        its file: the lessons file is read, and a render with nothing changed decided, without
        importing the core (the loader runs only what a parameter class's definition needs)."""
        return {}

    def check_physics(self) -> None:
        """The checks of these parameters that need the core's physics (raise
        :meth:`fail` naming the parameter). They run where the lesson renders, before its first
        frame (:func:`scenes.kit.lessons.check_with_core`), not when the lessons file is read;
        as in :meth:`claims`, a subclass imports the core functions it calls inside this
        method."""

    def swings(self) -> list[SwingApex]:
        """The ballistic pendulums the video swings to their apex (for verify)."""
        return []


def unit_of(cls: type, name: str) -> str:
    """The unit a parameter field was declared with (``""`` if none)."""
    for f in dataclasses.fields(cls):
        if f.name == name:
            return str(f.metadata.get("unit", ""))
    return ""


@dataclass(frozen=True)
class HeadOnParams(LessonParams):
    """Two balls on a line, ball 1 on the left, each with its own velocity: the shape of every
    lesson that collides two given balls. A subclass adds its own parameters and checks (and
    calls ``super().__post_init__()``)."""

    #: What verify calls the collision (a subclass that draws it otherwise says so).
    collision: ClassVar[str] = "the collision of the two balls"

    m1: float = param("kg", "mass of ball 1 (on the left)")
    m2: float = param("kg", "mass of ball 2")
    u1: float = param("m/s", "velocity of ball 1 before the collision")
    u2: float = param("m/s", "velocity of ball 2 before the collision")

    def __post_init__(self) -> None:
        self.require_positive("m1")
        self.require_positive("m2")
        self.require_meeting("u1", "u2")

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun(self.collision, (self.m1, self.m2), (self.u1, self.u2))]


@dataclass(frozen=True)
class OneBallOnAnotherParams(LessonParams):
    """Ball 1 moves at ``u1`` towards ball 2 at rest (``u2 = 0``), elastically: the shape of the
    light-on-heavy and heavy-on-light lessons."""

    m1: float = param("kg", "mass of the moving ball")
    m2: float = param("kg", "mass of the ball at rest")
    u1: float = param("m/s", "velocity of ball 1 before the collision (ball 2 is at rest)")

    def __post_init__(self) -> None:
        self.require_positive("m1")
        self.require_positive("m2")
        self.require_meeting("u1")

    def expected_runs(self) -> list[ExpectedRun]:
        return [ExpectedRun("the collision of the two balls", (self.m1, self.m2), (self.u1, 0.0))]
