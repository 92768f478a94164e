"""``collision-lessons verify``: prove that what each video shows is what the physics says.

Every render writes a frame track beside its MP4 (:mod:`collision_lessons.track`, from the very
``Run`` the scene sampled). :func:`verify_lessons` decodes each MP4, finds every tracked ball in
every tracked frame from the pixels alone (:mod:`collision_lessons.verify.detect`), and compares
(:mod:`collision_lessons.verify.compare`): seen against tracked positions, the frame each collision
is shown in, the gap or overlap at contact; a contact that lasts, frame by frame, by the squeeze
of the surfaces (:mod:`collision_lessons.verify.squeeze`); the bounce lesson's apex heights
against ``e^(2n) h`` (:mod:`collision_lessons.verify.apex`) and a hanging block's apex against
``V^2/(2 g)`` (:mod:`collision_lessons.verify.swing`); and it checks that the track is
``collision_core``'s trajectory for the lesson's parameters
(:mod:`collision_lessons.verify.physics`). Bounds and the text report:
:mod:`collision_lessons.verify.report`.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from collision_lessons.verify.bounds import Bounds
from collision_lessons.verify.report import LessonResult, format_result

__all__ = ["LessonResult", "format_result", "verify_lesson", "verify_lessons"]

def verify_lesson(video: Path, track_file: Path, *, lesson: str, quality: str,
                  scene: str | None = None, params: Any = None) -> LessonResult:
    """Verify one rendered lesson: ``video`` against ``track_file`` (see the package docs).

    ``scene`` and ``params`` (the lesson's parameter dataclass) enable the physics check (the
    runs ``params.expected_runs()`` describes) and, when ``params.apexes()`` describes a
    bouncing ball, the apex check; without them only the pixel checks run.
    """
    import av

    from collision_lessons.track import read_track
    from collision_lessons.verify.apex import apex_checks
    from collision_lessons.verify.compare import collision_checks, position_stats
    from collision_lessons.verify.measure import observe, region_conflicts
    from collision_lessons.verify.physics import check_physics
    from collision_lessons.verify.squeeze import squeeze_checks
    from collision_lessons.verify.swing import swing_checks

    started = time.perf_counter()
    result = LessonResult(lesson, quality)
    if not video.is_file() or not track_file.is_file():
        missing = video if not video.is_file() else track_file
        result.failures.append(f"{missing} does not exist: render it first "
                               f"(collision-lessons render {lesson} --quality {quality})")
        return result
    track = read_track(track_file)
    with av.open(str(video)) as container:
        stream = container.streams.video[0]
        width, height = stream.codec_context.width, stream.codec_context.height
        rate = stream.guessed_rate or stream.average_rate  # average_rate is rounded by muxers
        fps = float(rate) if rate else math.nan
        # Frames of the timeline: a still picture of a variable-rate video lasts many.
        if stream.duration is not None and stream.time_base:
            n_frames = round(float(stream.duration * stream.time_base) * track.fps)
        else:
            n_frames = stream.frames
    result.width, result.height, result.fps, result.n_frames = width, height, fps, n_frames
    result.bounds = Bounds.for_height(height)
    same_rate = math.isclose(fps, track.fps, rel_tol=1e-3)
    if (width, height) != (track.width, track.height) or not same_rate:
        result.failures.append(f"the track is for {track.width}x{track.height} at {track.fps:g} "
                               f"fps, the video is {width}x{height} at {fps:g} fps: render again")
        return result
    if n_frames and n_frames != track.data["n_frames"]:
        result.failures.append(f"the video has {n_frames} frames, the track "
                               f"{track.data['n_frames']}: they are not from one render")
    result.failures.extend(region_conflicts(track))
    obs, faces = observe(video, track)
    result.positions = position_stats(obs)
    result.collisions = collision_checks(track, obs, faces)
    result.squeezes = squeeze_checks(track, obs)
    if scene is not None and params is not None:
        result.physics = check_physics(track, scene, params)
        result.swings = swing_checks(track, obs, params.swings())
        bounce = params.apexes()
        if bounce is not None:
            result.marked_apexes = bounce.marked
            for run, bodies in track.data["bodies"].items():
                if float(track.data["runs"][run].get("gravity", 0.0)) > 0:
                    for b in bodies:
                        result.apexes.extend(apex_checks(track, obs, faces, run, b["name"],
                                                         bounce.h, bounce.e2))
            if not result.apexes:
                result.failures.append("a bounce lesson without a bouncing ball in its track")
    result.judge()
    result.seconds = time.perf_counter() - started
    return result


def verify_lessons(names: Iterable[str] | None, quality: str,
                   media_dir: str | os.PathLike[str] | None = None, *,
                   root: str | os.PathLike[str] | None = None) -> list[LessonResult]:
    """Verify the named lessons (all lessons of the lessons file when ``names`` is empty or
    None) as rendered at ``quality`` under ``media_dir`` (default: the project's ``media/``);
    ``root`` is the project (default: this repository)."""
    from collision_lessons.pipeline.project import load_lessons_with, load_project

    project = load_project(root, media_dir)
    lessons = load_lessons_with(project)
    wanted = list(names or lessons)
    unknown = [n for n in wanted if n not in lessons]
    if unknown:
        raise ValueError(f"unknown lesson(s) {', '.join(unknown)}; the lessons are "
                         f"{', '.join(lessons)}")
    results = []
    for name in wanted:
        lesson = lessons[name]
        folder = project.lesson_dir(name, quality)
        results.append(verify_lesson(folder / f"{name}.mp4", folder / f"{name}.track.json",
                                     lesson=name, quality=quality, scene=lesson.scene,
                                     params=lesson.params))
    return results
