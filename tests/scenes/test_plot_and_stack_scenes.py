"""What the three lessons of issue #16 draw beyond their numbers: the energy-transfer curve is
the core's function through the plot's axes and its dot a marker of that function; the landing's
graphs have equal areas, the impulse; the ball stack's runs are the core's simulation with
gravity and the floor, and the rise each column marks is where its light ball really turns."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from manim import Rectangle

from collision_core import energy_transfer_fraction, impulse
from scenes.kit.lessons import Lesson, load_lessons
from scenes.kit.motion import LessonScene
from scenes.kit.numbers import fmt


def test_the_curve_is_the_cores_fraction_and_the_dot_a_marker_of_it(
    built: Callable[[Lesson], LessonScene]
) -> None:
    scene = built(load_lessons()["energy-transfer"])
    core = energy_transfer_fraction(scene.curve_x, np.ones_like(scene.curve_x))
    assert np.array_equal(scene.curve_y, core)
    assert scene.curve_x[0] == scene.lo == 0.01 and scene.curve_x[-1] == scene.hi == 100.0
    (marker,) = scene.track_markers.values()
    assert marker.function == "energy_transfer_fraction" and marker.plot is scene.plot
    for x in (0.01, 0.37, 1.0, 100.0):
        assert marker.f(x) == float(energy_transfer_fraction(x, 1.0))
    # The dot went along the whole axis and stopped at each replayed ratio.
    moves = [(m.x0, m.x1) for m in scene.track_marker_moves]
    assert moves == [(0.01, 100.0), (100.0, 0.01), (0.01, 1.0), (1.0, 100.0)]


def test_the_landings_shaded_areas_are_the_same_impulse(
    built: Callable[[Lesson], LessonScene]
) -> None:
    lesson = load_lessons()["impulse-landing"]
    scene = built(lesson)
    p = lesson.params
    J = impulse(p.m, -scene.v, 0.0)
    assert J == 500.0 and scene.forces == (5000.0, 500.0)
    shades = scene.shades  # type: ignore[attr-defined]
    assert len(shades) == 2 and all(isinstance(s, Rectangle) for s in shades)
    for shade, plot, dt, force in zip(shades, scene.graphs, scene.stops, scene.forces,
                                      strict=True):
        # Width and height back through the graph's axes: time and force, their product J.
        t = shade.width / plot.width * (plot.x_max - plot.x_min)
        f = shade.height / plot.height * (plot.y_max - plot.y_min)
        assert math.isclose(t, dt, rel_tol=1e-9) and math.isclose(f, force, rel_tol=1e-9)
        assert math.isclose(t * f, J, rel_tol=1e-9)


def test_the_stack_is_the_cores_run_and_each_rise_is_where_its_light_ball_turns(
    built: Callable[[Lesson], LessonScene]
) -> None:
    lesson = load_lessons()["ball-stack-drop"]
    scene = built(lesson)
    p = lesson.params
    rises = (float(scene.ideal_step.value), float(scene.real_steps[0].value))
    for run, e, bounce, rise, marked in zip(scene.runs, (1.0, p.e), scene.bounce_x, rises,
                                            scene.top_x, strict=True):
        assert run.gravity == p.g and list(run.restitution) == [e, e]
        assert math.isinf(run.bodies[0].mass) and run.bodies[0].v == 0.0
        first, second = run.events[:2]
        assert first.time == second.time == math.sqrt(2 * p.h / p.g)
        # The light ball's highest point in the run, found from its sampled trajectory: the
        # mark is drawn there, and the rise written beside it is the derivation's, the same
        # number under the rule.
        times = np.linspace(second.time, min(run.t_final, second.time + 2 * second.v_j / p.g),
                            20_001)
        light = run.positions(times)[:, 2]
        assert math.isclose(light.max(), marked, rel_tol=0, abs_tol=1e-6)
        assert fmt(marked - bounce) == fmt(rise)
        assert math.isclose(marked - bounce, second.v_j**2 / (2 * p.g), rel_tol=1e-9)
