"""What fails a lesson in verify's report when nothing can be timed at an instant: a lesson
must show the video keeps time, by an instant collision timed or by a lasting contact seen
squeezing frame by frame."""

from __future__ import annotations

from collision_lessons.verify.bounds import Bounds
from collision_lessons.verify.compare import CollisionCheck
from collision_lessons.verify.report import LessonResult
from collision_lessons.verify.squeeze import SqueezeCheck

UNTIMED = CollisionCheck(run="stick", event=0, bodies=("trolley 1", "trolley 2"), t_exact=0.1,
                         frame_expected=1624, t_seen=None, frame_seen=None, offset_frames=None,
                         sigma_frames=None, gap_px=None, note="too little motion to time")


def _squeeze(worst_px: float | None) -> SqueezeCheck:
    seen = None if worst_px is None else 37.0
    return SqueezeCheck(run="elastic", bodies=("trolley 1", "trolley 2"), n_frames=77,
                        worst_px=worst_px, worst_frame=None if worst_px is None else 1012,
                        max_seen_px=seen, max_track_px=seen, max_core_px=37.1, px_per_m=1500.0)


def _judged(squeezes: list[SqueezeCheck]) -> list[str]:
    result = LessonResult(lesson="inside", quality="720p", bounds=Bounds.for_height(720),
                          collisions=[UNTIMED], squeezes=squeezes)
    result.judge()
    return result.failures


def test_an_untimed_collision_passes_when_a_lasting_contact_was_seen_squeezing() -> None:
    assert _judged([_squeeze(0.226)]) == []


def test_an_untimed_collision_with_no_squeeze_seen_fails_saying_both() -> None:
    assert _judged([]) == ["no collision could be timed from the video, and no lasting "
                           "contact was seen squeezing"]


def test_a_squeeze_that_could_not_be_measured_does_not_stand_for_timing() -> None:
    failures = _judged([_squeeze(None)])
    assert "no collision could be timed from the video, and no lasting contact was seen " \
           "squeezing" in failures
