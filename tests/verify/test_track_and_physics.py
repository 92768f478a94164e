"""The frame track: built from the scene's own record and run, and equal to the core's physics."""

from __future__ import annotations

import dataclasses
import json
import math

import numpy as np
import pytest
from manim import ValueTracker
from verify_synth import FPS, FakeScene, bounce_lesson, two_ball_lesson, wall_lesson

from collision_lessons.track import Track, build_track, frame_times, read_track, write_track
from collision_lessons.verify.physics import check_physics
from scenes.kit.motion import TrackHold, TrackSegment, _AdvancePhysicalTime
from scenes.rebound_height_derivation import ReboundHeightDerivationParams


def fake(run, tracked, n_move: int = 30, hold: int = 5) -> FakeScene:
    t1 = n_move / FPS
    segs = [TrackSegment(hold / FPS, (hold + n_move) / FPS, 0.0, t1, "r")]
    holds = [TrackHold(0.0, hold / FPS, 0.0, "r"),
             TrackHold((hold + n_move) / FPS, (2 * hold + n_move) / FPS, t1, "r")]
    return FakeScene("x", {"r": run}, {"r": tuple(tracked)}, segs, holds, 2 * hold + n_move)


@pytest.mark.parametrize(("t0", "t1", "n"), [(0.0, 1.2, 36), (0.3, 0.9511, 17), (1.0, 1.1, 1)])
def test_each_frame_shows_exactly_the_time_the_scene_tracker_is_set_to(t0, t1, n):
    tracker = ValueTracker(t0)
    play = _AdvancePhysicalTime(tracker, t0, t1, n, float(FPS))
    seg = TrackSegment(2.0, 2.0 + n / FPS, t0, t1, "r")
    frames, times = frame_times(seg, False, FPS, 10_000)
    assert len(frames) == n + 1  # the n frames of the play and the first one after it
    for j in range(n):  # Manim draws frame j of a play at alpha = (j / fps) / run_time
        play.interpolate_mobject((j / FPS) / play.run_time)
        assert tracker.get_value() == times[j]  # bit for bit
    play.interpolate_mobject(1.0)
    assert tracker.get_value() == times[n] == t1


def test_every_frame_is_in_the_track_and_a_held_frame_shows_the_state_at_rest():
    run, tracked, _ = two_ball_lesson()
    data = build_track(fake(run, tracked))
    frames = data["frames"]
    assert [f["frame"] for f in frames] == list(range(40))
    assert all(len(f["shown"]) == 1 and f["shown"][0]["run"] == "r" for f in frames)
    shown = [f["shown"][0] for f in frames]
    assert [s["kind"] for s in shown] == ["hold"] * 5 + ["moving"] * 31 + ["hold"] * 4
    assert shown[35]["t_phys"] == shown[36]["t_phys"] == 2.0
    x = run.positions(np.array([s["t_phys"] for s in shown]))
    for s, row in zip(shown, x, strict=True):
        assert [b["x"] for b in s["bodies"]] == [row[0], row[1]]
        assert [b["colour"] for b in s["bodies"]] == ["#E69F00", "#56B4E9"]
    assert data["regions"]["r"] == [0.0, 0.0, 854.0, 480.0]  # the whole frame by default


def test_a_wall_is_written_as_infinite_mass_and_its_face_where_the_ball_touches_it(tmp_path):
    run, tracked, _ = wall_lesson()
    path = write_track(fake(run, tracked, n_move=27), tmp_path / "w.track.json")
    data = read_track(path).data
    assert data["runs"]["r"]["bodies"][1]["mass"] == "inf"
    (face,) = data["faces"]["r"]
    assert face["neighbour"] == "ball 1" and face["x"] == 0.0
    assert face["px"] == pytest.approx(854 / 2)  # world 0 is the scene origin's x


def test_a_file_that_is_not_a_track_is_refused(tmp_path):
    path = tmp_path / "old.track.json"
    path.write_text(json.dumps({"format": "something else"}))
    with pytest.raises(ValueError, match="is not a frame track"):
        read_track(path)


def test_the_track_is_the_cores_trajectory_for_the_lessons_parameters():
    run, tracked, params = two_ball_lesson()
    check = check_physics(Track(build_track(fake(run, tracked))), "HeavyOnLightTwiceU", params)
    assert check.ok, check.problems
    assert check.max_dx_m == 0.0 and check.n_compared == 80
    run, tracked, _face, params = bounce_lesson()
    check = check_physics(Track(build_track(fake(run, tracked))), "ReboundHeightDerivation",
                          params)
    assert check.ok, check.problems
    assert check.max_dx_m <= 1e-9


def test_a_run_that_is_not_the_lessons_is_reported():
    run, tracked, params = two_ball_lesson(u1=1.0)
    other = dataclasses.replace(params, u1=1.25)
    check = check_physics(Track(build_track(fake(run, tracked))), "HeavyOnLightTwiceU", other)
    assert not check.ok
    assert "body 0 starts at 1.0 m/s, the lesson says 1.25 m/s" in check.problems[0]
    run, tracked, _face, params = bounce_lesson(h_rebound=0.6)
    wrong_e = ReboundHeightDerivationParams(h=1.0, h_rebound=0.5, g=9.8, bounces=3)
    check = check_physics(Track(build_track(fake(run, tracked))), "ReboundHeightDerivation",
                          wrong_e)
    assert any("e = 0.7745" in p for p in check.problems)


def test_track_positions_a_micrometre_off_the_core_are_reported():
    run, tracked, params = two_ball_lesson()
    data = build_track(fake(run, tracked))
    data["frames"][17]["shown"][0]["bodies"][1]["x"] += 1e-6
    check = check_physics(Track(data), "HeavyOnLightTwiceU", params)
    assert not check.ok
    assert check.max_dx_m == pytest.approx(1e-6, rel=1e-6)
    assert math.isfinite(check.max_dv_mps)


def test_a_track_without_a_documented_key_is_refused_naming_it(tmp_path):
    run, tracked, _ = two_ball_lesson(u1=1.0)
    data = build_track(fake(run, tracked))
    del data["runs"]["r"]["restitution"]
    path = tmp_path / "old.track.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    with pytest.raises(ValueError, match=r"runs\['r'\] must have the keys .*missing "
                                         r"\['restitution'\].*render the lesson again"):
        read_track(path)
