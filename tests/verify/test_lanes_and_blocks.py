"""Several runs in one frame (lanes that reuse the ball colours), bodies that stick together,
and blocks: the checker finds each body in its run's region and times every collision."""

from __future__ import annotations

import numpy as np
import pytest
from verify_synth import BACKGROUND, Box, draw, lane_of, render_lanes

from collision_lessons.track import read_track
from collision_lessons.verify import format_result, verify_lesson
from collision_lessons.verify.blocks import BlockSpec, detect_blocks
from collision_lessons.verify.measure import region_conflicts

ORANGE, BLUE = (230, 159, 0), (86, 180, 233)


@pytest.fixture(scope="module")
def lanes(tmp_path_factory: pytest.TempPathFactory):
    """Three lanes at once, e = 1, 0.5 and 0 (the last two balls stick), the same colours."""
    folder = tmp_path_factory.mktemp("lanes")
    runs = [lane_of(f"e={e}", y, 1.0, 0.5, 1.2, -0.4, e)
            for e, y in ((1.0, 2.4), (0.5, 0.0), (0.0, -2.4))]
    video, track = render_lanes(folder, "lanes", runs, t_end=1.8)
    return video, track, runs


def test_three_lanes_at_once_are_each_found_in_their_own_region_and_timed(lanes) -> None:
    video, track, runs = lanes
    result = verify_lesson(video, track, lesson="lanes", quality="preview")
    print(format_result(result))
    assert result.ok, result.failures
    assert result.positions.n_missing == 0 and result.positions.n_covered == 0
    assert result.positions.max_px <= result.bounds.position_px
    timed = {c.run for c in result.collisions if c.timed and c.right_frame}
    assert timed == {lane.key for lane in runs}
    # Every frame shows the three runs, each with both bodies.
    shown = read_track(track).tracked_frames()
    assert all(len(f["shown"]) == 3 for f in shown)


def test_balls_that_stick_move_on_together_and_are_both_tracked(lanes) -> None:
    _, track, _ = lanes
    data = read_track(track).data
    (event,) = data["runs"]["e=0.0"]["events"]
    assert event["v_i"] == event["v_j"]  # e = 0: one velocity after
    last = data["frames"][-1]["shown"][2]
    assert last["run"] == "e=0.0" and len(last["bodies"]) == 2


def test_lanes_drawn_over_each_other_are_refused(tmp_path) -> None:
    runs = [lane_of("a", 0.0, 1.0, 0.5, 1.2, 0.0, 1.0), lane_of("b", 1.0, 1.0, 0.5, 1.2, 0.0, 1.0)]
    _, track = render_lanes(tmp_path, "overlap", runs, t_end=0.4, hold_frames=1)
    (problem,) = region_conflicts(read_track(track))
    assert "runs a and b" in problem and "overlapping regions" in problem


@pytest.mark.parametrize(("dx", "dy"), [(0.0, 0.0), (0.31, -0.27), (0.5, 0.77)])
def test_a_block_is_found_to_a_few_hundredths_of_a_pixel(dx: float, dy: float) -> None:
    x, y, hw, hh = 300.0 + dx, 200.0 + dy, 30.0, 45.0
    img = draw(854, 480, BACKGROUND, [], under=[Box(x - hw, y - hh, x + hw, y + hh, BLUE)])
    (seen,) = detect_blocks(img, [BlockSpec("block", BLUE, 28.0, 47.0)])
    assert seen.status == "seen"
    assert abs(seen.x - x) < 0.05 and abs(seen.y - y) < 0.05 and abs(seen.radius - hw) < 0.05


#: A block of half-size 30 x 45 px at (300, 200), and the white of a label drawn over it.
BLOCK = Box(270.0, 155.0, 330.0, 245.0, BLUE)
LABEL_WHITE = (242, 242, 242)


@pytest.mark.parametrize("label", [
    # Over its left half: most of its colour shows, but too few lines across its faces are
    # clean of the label's white to place it.
    Box(250.0, 140.0, 300.0, 260.0, LABEL_WHITE),
    # Over all but a 10 px strip at each end: too little of its colour shows to measure.
    Box(250.0, 165.0, 350.0, 235.0, LABEL_WHITE),
], ids=["over-its-left-half", "over-all-but-two-strips"])
def test_a_block_under_a_label_is_covered_and_one_not_drawn_is_missing(label: Box) -> None:
    img = draw(854, 480, BACKGROUND, [], boxes=[label], under=[BLOCK])
    (covered, missing) = detect_blocks(img, [BlockSpec("block", BLUE, 30.0, 45.0),
                                             BlockSpec("other", ORANGE, 30.0, 45.0)])
    assert covered.status == "covered"
    assert missing.status == "missing"


def test_a_block_wholly_under_a_label_is_missing_since_no_pixel_of_its_colour_shows() -> None:
    """The rule of collision_lessons/verify/blocks.py: covered needs some of the block's colour
    in view; a label over all of it leaves none, as if it were not drawn."""
    label = Box(250.0, 140.0, 350.0, 260.0, LABEL_WHITE)
    img = draw(854, 480, BACKGROUND, [], boxes=[label], under=[BLOCK])
    (hidden,) = detect_blocks(img, [BlockSpec("block", BLUE, 30.0, 45.0)])
    assert hidden.status == "missing"


def test_a_dart_that_sticks_in_a_block_is_tracked_and_its_contact_timed(tmp_path) -> None:
    lane = lane_of("dart", 0.0, 0.05, 1.0, 2.0, 0.0, 0.0, block=True)
    video, track = render_lanes(tmp_path, "dart", [lane], t_end=1.8)
    result = verify_lesson(video, track, lesson="dart", quality="preview")
    print(format_result(result))
    assert result.ok, result.failures
    (collision,) = result.collisions
    assert collision.timed and collision.right_frame
    assert abs(collision.gap_px) <= result.bounds.contact_px
    assert np.isfinite(result.positions.max_px)


@pytest.mark.parametrize("x", [1284.3, 1290.0, 1295.7])
def test_a_block_as_large_as_at_1080p_is_found_wherever_the_coarse_search_samples_it(
        x: float) -> None:
    """dart-and-block at 1080p: a block of half-size 84 px, which the coarse colour search
    samples every 20 px; its centroid was 6 px off, outside the faces' search window, and the
    block read as covered in every frame."""
    y, half = 418.5, 83.7
    img = draw(1920, 1080, BACKGROUND, [], under=[Box(x - half, y - half, x + half, y + half,
                                                      BLUE)])
    (seen,) = detect_blocks(img, [BlockSpec("block", BLUE, half, half)])
    assert seen.status == "seen"
    assert abs(seen.x - x) < 0.05 and abs(seen.y - y) < 0.05 and abs(seen.radius - half) < 0.05
