"""The ball finder on frames whose truth is known to the last bit."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples
from verify_synth import BACKGROUND, FLOOR_RGB, FPS, Box, Disc, draw, write_mp4

from collision_lessons.verify.detect import DiscSpec, detect_discs, iter_frames
from collision_lessons.verify.measure import find_face

ORANGE, SKY_BLUE = (230, 159, 0), (86, 180, 233)
TRACK_GREY, YELLOW, WHITE = (110, 118, 129), (240, 228, 66), (242, 242, 242)
W, H = 480, 270


def frame(x: float, y: float, r: float, *, boxes=(), neighbour: bool = True) -> np.ndarray:
    discs = [Disc(x, y, r, ORANGE)]
    if neighbour:  # the other ball, touching
        discs.append(Disc(x + 2.2 * r, y, 1.2 * r, SKY_BLUE))
    return draw(W, H, BACKGROUND, discs, boxes, [Box(0, y - 1.0, W, y + 1.0, TRACK_GREY)])


def specs(r: float) -> list[DiscSpec]:
    return [DiscSpec("ball 1", ORANGE, r), DiscSpec("ball 2", SKY_BLUE, 1.2 * r)]


# On exact frames both balls are found to a few hundredths of a pixel. The bounds were first set
# from 600 random frames (0.043 px for the first ball, 0.052 px for the second, whose edge meets
# the first's where the anti-aliased pixels mix both colours); make stress then found 0.059 px
# for the first ball (2026-12-17, pinned below), and 3000 more frames (1500 at random, 1500 on
# quarter pixels, seed 20261217) gave at most 0.057 px and 0.055 px, radii within 0.044 px.
# Both are held to 0.07 px, the radius to 0.05 px.
FIRST_BALL_PX = 0.07
TOUCHING_BALL_PX = 0.07


@settings(max_examples=examples(40), deadline=None)
@given(dx=st.floats(-8, 8), dy=st.floats(-8, 8), r=st.floats(9.0, 40.0))
@example(dx=-1.25, dy=0.0, r=28.4375)  # 0.0514 px for the second ball: found by hypothesis
@example(dx=0.25, dy=1.5, r=23.75)  # 0.0592 px for the first ball: make stress, 2026-12-17
def test_a_ball_is_found_to_a_few_hundredths_of_a_pixel_wherever_it_is(dx, dy, r):
    x, y = W / 2 + dx, H / 2 + dy
    seen = detect_discs(frame(x, y, r), specs(r))
    assert seen[0].status == "seen" and seen[1].status == "seen"
    assert math.hypot(seen[0].x - x, seen[0].y - y) < FIRST_BALL_PX
    assert math.hypot(seen[1].x - x - 2.2 * r, seen[1].y - y) < TOUCHING_BALL_PX
    assert seen[0].radius == pytest.approx(r, abs=0.05)


def test_after_h264_encoding_a_ball_is_still_found_to_a_fifth_of_a_pixel(tmp_path):
    rng = np.random.default_rng(7)
    truth = [(W / 2 + rng.uniform(-9, 9), H / 2 + rng.uniform(-9, 9), rng.uniform(10, 30))
             for _ in range(12)]
    video = write_mp4(tmp_path / "balls.mp4", (frame(*t) for t in truth), FPS)
    for k, _pts, img in iter_frames(video):
        x, y, r = truth[k]
        seen = detect_discs(img, specs(r))
        assert math.hypot(seen[0].x - x, seen[0].y - y) < 0.2
        assert math.hypot(seen[1].x - x - 2.2 * r, seen[1].y - y) < 0.2
        assert seen[0].radius == pytest.approx(r, abs=0.2)


@pytest.mark.parametrize("colour", [YELLOW, WHITE], ids=["arrow", "label"])
def test_an_overlay_over_part_of_the_edge_is_masked_not_measured(colour):
    x, y, r = 200.3, 140.7, 24.0
    over = Box(x - 0.3 * r, y - 1.3 * r, x + 0.6 * r, y - 0.55 * r, colour)
    seen = detect_discs(frame(x, y, r, boxes=[over]), specs(r))[0]
    assert seen.status == "seen"
    assert seen.edge_fraction < 0.9  # the covered rays were dropped ...
    assert math.hypot(seen.x - x, seen.y - y) < 0.1  # ... and the centre did not move


def test_a_ball_mostly_under_a_label_is_covered_and_one_not_drawn_is_missing():
    x, y, r = 200.0, 140.0, 24.0
    label = Box(x - 1.3 * r, y - 1.3 * r, x + 1.3 * r, y + 0.6 * r, WHITE)
    covered, other = detect_discs(frame(x, y, r, boxes=[label]), specs(r))
    assert covered.status == "covered" and math.isnan(covered.x)
    assert other.status == "seen"
    empty = draw(W, H, BACKGROUND, [Disc(x, y, r, SKY_BLUE)])
    assert detect_discs(empty, specs(r))[0].status == "missing"


def test_two_balls_of_one_colour_are_refused():
    with pytest.raises(ValueError, match="its own colour"):
        detect_discs(frame(200, 140, 20), [DiscSpec("a", ORANGE, 20), DiscSpec("b", ORANGE, 20)])


def test_a_spec_too_small_to_measure_is_refused():
    with pytest.raises(ValueError, match="radius_px of 'tiny' must be >= 2 px"):
        DiscSpec("tiny", ORANGE, 1.0)


@pytest.mark.parametrize("x_face", [300.0, 300.37, 300.81])
def test_a_wall_face_is_found_at_the_centre_of_its_stroke(x_face):
    half = 1.2  # a 2.4 px stroke, as Manim's stroke_width 4 at 480p
    img = draw(W, H, BACKGROUND, [Disc(x_face - 20.0, 135.0, 20.0, ORANGE)],
               # as theme.wall draws it: the body (floor colour at 25 %), then the face
               under=[Box(x_face, 60, x_face + 18, 210, (47, 52, 57)),
                      Box(x_face - half, 60, x_face + half, 210, FLOOR_RGB)])
    offsets = [s * (20.0 + 3.0 + 3.0 * k) for k in range(4) for s in (-1, 1)]
    shift = find_face(img, "#8B949E", (301.0, 135.0), (1.0, 0.0), offsets)
    assert shift == pytest.approx(x_face - 301.0, abs=0.05)
