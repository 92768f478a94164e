"""The frame track a scene records is what it draws: positions from the Run it sampled, drawn
radii equal to the physics radii, the video's pace as stated, contact without gap or overlap."""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from manim import Dot, tempconfig
from scene_support import LOW, changed_lessons_file, scene_class

from scenes.kit.lessons import Lesson, load_lessons
from scenes.kit.motion import LessonScene

LESSONS = list(load_lessons())


#: Every lesson with the course's parameters and with its oracle's changed ones.
BOTH = pytest.mark.parametrize("changed", [False, True], ids=["defaults", "changed"])
EACH = pytest.mark.parametrize("name", LESSONS)


def _scenes(built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
            ) -> list[LessonScene]:
    lessons = load_lessons(changed_lessons_file(tmp_path)) if changed else load_lessons()
    return [built(lessons[name])]


@BOTH
@EACH
def test_each_drawn_ball_ends_each_motion_where_the_run_puts_it(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    for scene in _scenes(built, tmp_path, name, changed):
        assert scene.test_advances, type(scene).__name__  # type: ignore[attr-defined]
        for adv in scene.test_advances:  # type: ignore[attr-defined]
            run = scene.track_runs[adv.key]
            row = run.positions([adv.t])[0]
            for body, centre, radius in zip(scene.track_bodies[adv.key], adv.centres, adv.radii,
                                            strict=True):
                expected = scene.world_to_scene(adv.key,
                                                scene.track_bodies[adv.key].index(body),
                                                row[body.index])
                assert np.allclose(centre, expected, rtol=0, atol=1e-9), (adv, body.name)
                assert math.isclose(radius, body.radius_scene, rel_tol=1e-9)


@BOTH
@EACH
def test_the_physics_radius_is_the_drawn_radius_so_contact_shows_no_gap_or_overlap(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    for scene in _scenes(built, tmp_path, name, changed):
        for key, run in scene.track_runs.items():
            tracked = {b.index: b for b in scene.track_bodies[key]}
            for index, body in tracked.items():
                assert run.bodies[index].radius == body.radius
                assert run.bodies[index].mass == body.mass
            assert run.events, key
            for event in run.events[:50]:
                x = run.positions([event.time])[0]
                a, b = run.bodies[event.i], run.bodies[event.j]
                gap = (x[event.j] - b.radius) - (x[event.i] + a.radius)
                scale = max(abs(x[event.i]), abs(x[event.j]), a.radius + b.radius, 1.0)
                assert abs(gap) <= 1e-12 * scale, (key, event)
                for index in (event.i, event.j):
                    if index in tracked:
                        # Drawn gap = scale x physical gap: zero at the same instant.
                        assert tracked[index].scale * abs(gap) <= 1e-9


@BOTH
@EACH
def test_the_track_is_on_the_frame_lattice_at_one_pace_per_run(
    built: Callable[[Lesson], LessonScene], tmp_path: Path, name: str, changed: bool
) -> None:
    for scene in _scenes(built, tmp_path, name, changed):
        fps = scene.frame_rate
        assert scene.track_segments
        paces: dict[str, set[float]] = {}
        last_end: dict[str, float] = {}
        for seg in scene.track_segments:
            for t in (seg.video_t0, seg.video_t1):
                assert abs(t * fps - round(t * fps)) < 1e-6
            assert seg.video_t1 > seg.video_t0 and seg.phys_t1 > seg.phys_t0
            paces.setdefault(seg.run_key, set()).add(
                round((seg.video_t1 - seg.video_t0) / (seg.phys_t1 - seg.phys_t0), 9))
            if seg.run_key in last_end:
                assert seg.phys_t0 == last_end[seg.run_key], "a run moves on from where it stopped"
            last_end[seg.run_key] = seg.phys_t1
            run = scene.track_runs[seg.run_key]
            if run.t_end is not None:
                assert seg.phys_t1 <= run.t_final
        assert all(len(p) == 1 for p in paces.values()), paces
        # Several runs may be on screen at once (lanes); each one is moving or resting.
        for key in scene.track_runs:
            pieces = sorted([(s.video_t0, s.video_t1) for s in scene.track_segments
                             if s.run_key == key]
                            + [(h.video_t0, h.video_t1) for h in scene.track_holds
                               if h.run_key == key])
            for (_, end), (start, _) in itertools.pairwise(pieces):
                assert start >= end - 1e-9, f"run {key}: moving and resting never overlap"
            assert pieces[-1][1] <= scene.video_duration + 1e-9


def test_the_frame_track_maps_metres_to_the_pixels_of_the_rendered_frame(
    built: Callable[[Lesson], LessonScene]
) -> None:
    scene = built(load_lessons()["equal-mass-exchange"])
    key = "first"
    px = scene.world_to_pixel(key, 0, np.array([0.0, 1.0]))
    body = scene.track_bodies[key][0]
    width, height = 854, 480
    per_metre = body.scale * width / scene.camera.frame_width
    assert np.allclose(px[1] - px[0], [per_metre, 0.0])
    centre = scene.scene_to_pixel(np.array([0.0, 0.0, 0.0]))
    assert np.allclose(centre, [width / 2, height / 2])


@pytest.mark.parametrize("name", LESSONS)
def test_captions_follow_each_other_without_overlap_and_fit_the_video(
    built: Callable[[Lesson], LessonScene], name: str
) -> None:
    scene = built(load_lessons()[name])
    cues = scene.renderer.file_writer.subcaptions
    assert len(cues) >= 5
    for a, b in itertools.pairwise(cues):
        assert a.end <= b.start
    for cue in cues:
        seconds = (cue.end - cue.start).total_seconds()
        words = len(cue.content.split())
        assert seconds >= 2.0 and words / seconds <= 3.0, (cue.content, seconds)
    # In skip mode Manim's clock drifts by half a frame per play; the frame count is exact.
    assert cues[-1].end.total_seconds() <= scene.video_duration + 0.5 * scene.renderer.num_plays \
        / scene.frame_rate


@pytest.mark.parametrize("name", LESSONS)
def test_each_lesson_is_short_and_its_slow_motion_is_stated(
    built: Callable[[Lesson], LessonScene], name: str
) -> None:
    scene = built(load_lessons()[name])
    # Short: a lesson read silently, its question and the time to think included, takes two
    # minutes at most.
    assert 30.0 <= scene.video_duration <= 120.0
    texts = " ".join(t.original_text for t in scene.shown_texts if hasattr(t, "original_text"))
    for seg in scene.track_segments:
        pace = (seg.video_t1 - seg.video_t0) / (seg.phys_t1 - seg.phys_t0)
        if abs(pace - 1) > 1e-9:
            assert f"slowed {round(pace)}×" in texts
            assert abs(pace - round(pace)) < 1e-9


def test_a_wait_with_an_updater_attached_is_refused(tmp_path: Path) -> None:
    base = scene_class("HeavyOnLightTwiceU")

    class Leaky(base):  # type: ignore[misc, valid-type]
        def construct(self) -> None:
            dot = Dot()
            dot.add_updater(lambda m: m.shift(0 * m.get_center()))
            self.add(dot)
            self.wait(1.0)

    with tempconfig({**LOW, "media_dir": str(tmp_path), "dry_run": True}):
        scene = Leaky(lesson=load_lessons()["heavy-on-light-twice-u"], skip_animations=True)
        with pytest.raises(RuntimeError, match="remove updaters before waiting"):
            scene.render()


def test_a_bad_lesson_fails_before_the_scene_exists(tmp_path: Path) -> None:
    from scenes.kit.params import LessonError

    path = tmp_path / "lessons.toml"
    path.write_text('[lessons.bad]\nscene = "HeavyOnLightTwiceU"\ntitle = "T"\n'
                    'description = "D"\n[lessons.bad.params]\nm1 = 10.0\nm2 = 0.1\nu1 = -1.0\n',
                    encoding="utf-8")
    with pytest.raises(LessonError, match="lesson 'bad' / scene HeavyOnLightTwiceU: parameter u1"):
        load_lessons(path)


def test_a_lesson_of_another_scene_is_refused(tmp_path: Path) -> None:
    from scenes.kit.params import LessonError

    with tempconfig({**LOW, "media_dir": str(tmp_path), "dry_run": True}), \
            pytest.raises(LessonError, match="belongs to scene"):
        scene_class("HeavyOnLightTwiceU")(lesson=load_lessons()["equal-mass-exchange"])


@pytest.mark.parametrize("name", LESSONS)
def test_each_scene_names_a_telling_poster_frame(
    built: Callable[[Lesson], LessonScene], name: str
) -> None:
    scene = built(load_lessons()[name])
    assert scene.poster_time is not None
    # After the first motion: the poster shows the outcome, not an empty start.
    assert scene.track_segments[0].video_t1 <= scene.poster_time < scene.video_duration
