"""The two-ball stage's labels (scenes/kit/two_ball.py) at the theme's sizes: the masses under
two bodies stand in one row and never meet, even when the bodies touch, and two velocity labels
that would meet are moved apart inside the usable frame."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from manim import tempconfig
from scene_support import LOW, scene_class

from scenes.kit import layout, theme
from scenes.kit.lessons import load_lessons
from scenes.kit.two_ball import VELOCITY_LABEL_GAP, TwoBallScene, plan_collision

LESSON = load_lessons()["heavy-on-light-twice-u"]


def scene(tmp_path: Path) -> Any:
    with tempconfig({**LOW, "media_dir": str(tmp_path), "dry_run": True}):
        return scene_class("HeavyOnLightTwiceU")(lesson=LESSON, skip_animations=True)


def test_the_mass_labels_stand_in_one_row_and_never_meet_even_at_contact(tmp_path: Path
                                                                          ) -> None:
    made = scene(tmp_path)
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        hit = plan_collision("touch", 10.0, 0.1, 2.0, 0.0)
        balls = [theme.ball(b.radius_scene, b.colour).move_to(b.to_scene(x))
                 for b, x in zip(hit.bodies, hit.run.positions(np.array([0.0]))[0],
                                 strict=True)]
        labels = made.mass_labels(hit, balls)
    touching = hit.run.positions(np.array([hit.t_contact]))[0]
    for ball, body in zip(balls, hit.bodies, strict=True):
        ball.move_to(body.to_scene(touching[body.index]))
    (first, a), (second, b) = labels
    first.move_to(balls[0].get_center() + a)
    second.move_to(balls[1].get_center() + b)
    assert abs(first.get_center()[1] - second.get_center()[1]) < 0.1  # one row
    assert layout.violations([first, second], [], 0.0) == []
    assert first.get_right()[0] < second.get_left()[0]


def test_velocity_labels_that_would_meet_are_moved_apart_inside_the_frame(tmp_path: Path
                                                                           ) -> None:
    with tempconfig({**LOW, "media_dir": str(tmp_path)}):
        a = theme.text("v₁ ≈ +1.96 m/s", theme.LABEL).move_to((-0.5, 2.0, 0.0))
        b = theme.text("v₂ ≈ +3.96 m/s", theme.LABEL).move_to((0.5, 2.0, 0.0))
    TwoBallScene._part_labels(a, b)
    assert np.isclose(b.get_left()[0] - a.get_right()[0], VELOCITY_LABEL_GAP)
    assert a.get_center()[1] == b.get_center()[1]  # still one row
    assert a.get_left()[0] >= theme.FRAME_LEFT and b.get_right()[0] <= theme.FRAME_RIGHT
