"""Timing a contact from seen positions: what the video cannot time to a frame is not timed.

Pinned from a real render: the bounce lesson at 1080p (60 fps, slowed 2x, so 1/120 s of
physical time per frame), seen positions of the ball around its floor contacts 10 and 11 (px
along the upward axis), read by the detector from the MP4 of commit b72a901. Contact 11 was
once seen 0.49 frames early and passed as "5.8 sigma but in its own frame": the ball barely
moves there and every frame is within a few pixels of the floor, where the seen positions
are 0.18 px off (the edge mixes with the floor line).
"""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from collision_lessons.verify.compare import (
    MAX_UNCERTAINTY_FRAMES,
    NOISE_FLOOR_PX,
    _split_fit,
)

DT = 1 / 120  # physical seconds per frame
#: (time from the exact contact in s, seen position in px) of each frame in the fit windows.
CONTACT_10 = [
    (-0.0652145, -827.876), (-0.0568812, -826.801), (-0.0485478, -825.908),
    (-0.0402145, -825.594), (-0.0318812, -825.376), (-0.0235478, -825.916),
    (-0.0152145, -826.506), (-0.0068812, -827.475), (0.0014522, -828.602),
    (0.0097855, -827.553), (0.0181188, -826.943), (0.0264522, -826.919),
    (0.0347855, -826.975), (0.0431188, -827.666), (0.0514522, -828.42),
]
CONTACT_11 = [
    (-0.0529685, -828.602), (-0.0446352, -827.553), (-0.0363018, -826.943),
    (-0.0279685, -826.919), (-0.0196352, -826.975), (-0.0113018, -827.666),
    (-0.0029685, -828.42), (0.0053648, -828.12), (0.0136982, -827.782),
    (0.0220315, -827.835), (0.0303648, -827.906), (0.0386982, -828.362),
]
PARABOLA = 2  # under gravity both sides of a contact are parabolas
NEED = 4  # seen frames a side


def fit(points):  # type: ignore[no-untyped-def]
    win = [SimpleNamespace(t_phys=t, seen_along=y) for t, y in points]
    return _split_fit(win, PARABOLA, NEED)  # type: ignore[arg-type]


def uncertainty_frames(points) -> float:  # type: ignore[no-untyped-def]
    """As the checker has it, with this fit's own scatter (the lesson's pooled one can only
    be larger)."""
    f = fit(points)
    scatter = max(f.scatter, NOISE_FLOOR_PX)
    return (3 * f.sigma_t(scatter) + f.spread(scatter)) / DT


def test_a_contact_the_video_cannot_time_to_a_frame_is_reported_untimed() -> None:
    f = fit(CONTACT_11)
    assert f.t_meet / DT == pytest.approx(-0.49, abs=0.01)  # what the old gate passed
    # The frames near the floor and two equally good splits of the frames (0.21 frames apart)
    # leave more than half a frame of doubt.
    assert f.spread(f.scatter) / DT == pytest.approx(0.21, abs=0.01)
    assert uncertainty_frames(CONTACT_11) >= MAX_UNCERTAINTY_FRAMES


def test_a_slow_contact_that_can_be_timed_is_timed_and_within_its_uncertainty() -> None:
    f = fit(CONTACT_10)
    doubt = uncertainty_frames(CONTACT_10)
    assert doubt < MAX_UNCERTAINTY_FRAMES
    assert abs(f.t_meet / DT) <= doubt


def test_the_same_contact_a_frame_late_is_seen_a_frame_late_and_cannot_pass() -> None:
    late = [(t + DT, y) for t, y in CONTACT_10]
    f = fit(late)
    doubt = uncertainty_frames(late)
    assert doubt < MAX_UNCERTAINTY_FRAMES  # still timed, so it is judged
    assert f.t_meet / DT == pytest.approx(1.0, abs=doubt)
    assert f.t_meet / DT - doubt > 0.5  # outside the exact contact's frame by more than doubt
