"""The checker on synthetic renders: it passes a faithful video and fails a broken one.

Each synthetic lesson is a real ``collision_core`` run drawn frame by frame with exact
anti-aliasing, encoded as Manim encodes (H.264, yuv420p, crf 23), with the frame track written
by the real track builder. Bounds are the preview ones (854 x 480).
"""

from __future__ import annotations

import pytest
from verify_synth import FAITHFUL, Breakage

from collision_lessons.verify import format_result, verify_lesson
from collision_lessons.verify.bounds import Bounds
from collision_lessons.verify.compare import CollisionCheck


def check(synthetic, kind: str, breakage: Breakage = FAITHFUL, scene: str | None = None):
    video, track, params = synthetic(kind, breakage)
    result = verify_lesson(video, track, lesson=kind, quality="preview",
                           scene=scene, params=params if scene else None)
    print(format_result(result))
    return result


BOUNDS = Bounds.for_height(480)


@pytest.mark.parametrize(("kind", "scene"), [("two-ball", "HeavyOnLightTwiceU"),
                                             ("wall", None),
                                             ("bounce", "ReboundHeightDerivation")])
def test_a_faithful_render_passes_with_a_margin(synthetic, kind, scene):
    r = check(synthetic, kind, scene=scene)
    assert r.ok, r.failures
    assert r.positions.n_missing == 0 and r.positions.n_covered == 0
    assert r.positions.max_px < BOUNDS.position_px / 2
    timed = [c for c in r.collisions if c.timed]
    assert timed and all(c.right_frame for c in timed)
    assert all(abs(c.gap_px) < BOUNDS.contact_px / 2 for c in timed)
    assert all(abs(c.offset_frames) < 0.1 for c in timed)


def test_the_bounce_apexes_are_read_as_e_to_the_2n_times_h(synthetic):
    r = check(synthetic, "bounce", scene="ReboundHeightDerivation")
    read = [a for a in r.apexes if a.diff_px is not None]
    assert [a.n for a in read][:4] == [0, 1, 2, 3]
    for a in read:
        assert abs(a.diff_px) < BOUNDS.apex_px / 2
        assert a.expected_m == pytest.approx(0.6**a.n)
        assert a.seen_m == pytest.approx(a.expected_m, abs=0.5 / 258)  # half a pixel
    assert r.physics is not None and r.physics.ok and r.physics.max_dx_m <= 1e-9


@pytest.mark.parametrize("kind", ["two-ball", "wall", "bounce"])
def test_a_render_drawn_5_px_off_fails(synthetic, kind):
    r = check(synthetic, kind, Breakage(offset_px=(5.0, 0.0) if kind != "bounce" else (0, 5.0)))
    assert not r.ok
    assert r.positions.max_px == pytest.approx(5.0, abs=0.3)
    assert any("from the track" in f for f in r.failures)


@pytest.mark.parametrize("kind", ["two-ball", "wall", "bounce"])
def test_a_render_one_frame_late_shows_its_collisions_one_frame_late(synthetic, kind):
    r = check(synthetic, kind, Breakage(delay_frames=1))
    assert not r.ok
    timed = [c for c in r.collisions if c.timed]
    assert timed
    assert not any(c.right_frame for c in timed)
    # Every collision with whole fits on both sides is seen exactly one frame late (one near
    # the end of the motion may have too few frames after it to say by how much).
    whole = [c for c in timed if c.t_exact < timed[-1].t_exact or len(timed) == 1]
    for c in whole:
        assert c.frame_seen == c.frame_expected + 1
        assert c.offset_frames == pytest.approx(1.0, abs=0.1)
    assert any("shown at frame" in f for f in r.failures)


def test_balls_drawn_a_pixel_small_leave_a_visible_gap_at_contact(synthetic):
    r = check(synthetic, "two-ball", Breakage(radius_px=-1.0))
    timed = [c for c in r.collisions if c.timed]
    assert [round(c.gap_px, 1) for c in timed] == [pytest.approx(2.0, abs=0.2)]
    assert any("gap of" in f for f in r.failures)


def test_frames_where_a_label_covers_the_ball_are_skipped_and_counted(synthetic):
    covered = (2, 3, 20)
    r = check(synthetic, "two-ball", Breakage(label_frames=covered))
    assert r.positions.n_covered == len(covered)
    assert r.positions.n_seen == r.positions.n_tracked - len(covered)
    assert r.ok, r.failures  # 3 of ~70 body-frames: under the allowed fraction


def test_too_many_covered_frames_fail(synthetic):
    r = check(synthetic, "two-ball", Breakage(label_frames=tuple(range(0, 60))))
    assert any("covered by overlays" in f for f in r.failures)


def collision(offset: float, sigma: float, frac: float) -> CollisionCheck:
    """A collision whose exact contact is ``frac`` frames after its frame's instant and whose
    seen contact is ``offset`` frames after the exact one."""
    k = 100
    seen = k + round(frac + offset)
    edge = 0.5 - frac if offset >= 0 else 0.5 + frac
    return CollisionCheck("r", 0, ("a", "b"), 1.0, k, 1.0, seen, offset, sigma, 0.0, "", edge)


def test_a_collision_seen_a_frame_late_is_never_at_the_right_frame():
    assert collision(0.02, 0.01, 0.1).right_frame
    assert not collision(1.0, 0.01, 0.1).right_frame
    assert not collision(1.0, 0.1, 0.45).right_frame
    assert not collision(-1.0, 0.1, -0.45).right_frame
    # Exact contact 0.05 frames before its interval's edge, seen 0.05 frames past it: within
    # three standard deviations of 0.03 frames, so not a wrong frame; with 0.01, it is.
    assert collision(0.1, 0.03, 0.45).right_frame
    assert not collision(0.1, 0.01, 0.45).right_frame
