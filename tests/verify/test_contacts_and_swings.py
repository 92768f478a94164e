"""A contact that lasts and a hanging block's swing, seen by verify on synthetic renders.

The runs are the core's (``contact_run``, ``swing_run``), drawn frame by frame with numpy as a
lesson scene draws them (a trolley with spring bumpers drawn as its coloured block, a dart and
its hanging block on the circle of their strings), encoded as Manim encodes, and tracked by the
real track builder. A faithful render passes with room to spare; a render one frame late, or a
squeeze drawn short, fails the squeeze check; a swing drawn 5 % low fails the apex check.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pytest
from verify_synth import (
    BACKGROUND,
    FPS,
    FRAME_WIDTH,
    Box,
    Disc,
    FakeScene,
    W,
    _rgb,
    draw,
    write_mp4,
)

from collision_core import Body, contact_run, perfectly_inelastic, swing_height, swing_run
from collision_lessons.track import frame_times, read_track, write_track
from collision_lessons.verify import verify_lesson
from collision_lessons.verify.bounds import Bounds
from collision_lessons.verify.measure import observe
from collision_lessons.verify.swing import swing_checks
from scenes.kit import theme
from scenes.kit.motion import DrawnBody, TrackHold, TrackSegment
from scenes.kit.params import SwingApex

PPU = W / FRAME_WIDTH
BOUNDS = Bounds.for_height(480)


def _render(folder: Path, name: str, run: Any, bodies: tuple[DrawnBody, ...], *, slowdown: float,
            delay: int = 0, squeeze_scale: float = 1.0, rise_scale: float = 1.0,
            t0: float = 0.0) -> tuple[Path, Path]:
    """``run`` from ``t0`` to its end at ``slowdown``, held 4 frames before and after; blocks
    drawn as their coloured faces (``radius - bumper``), discs as discs. ``delay`` draws each
    frame with the state of ``delay`` frames before; ``squeeze_scale`` draws trolley 1 that
    share of its overlap into trolley 2; ``rise_scale`` that share of a hanging body's rise."""
    hold = 4
    n_move = int((run.t_final - t0) * slowdown * FPS)
    k0, k1 = hold, hold + n_move
    t1 = t0 + n_move / (FPS * slowdown)
    segments = [TrackSegment(k0 / FPS, k1 / FPS, t0, t1, "r")]
    holds = [TrackHold(0.0, k0 / FPS, t0, "r"), TrackHold(k1 / FPS, (k1 + hold) / FPS, t1, "r")]
    n_frames = k1 + hold
    scene = FakeScene(name, {"r": run}, {"r": bodies}, segments, holds, n_frames)
    t_of: dict[int, float] = {}
    for piece, is_hold in ((holds[0], True), (segments[0], False), (holds[1], True)):
        frames, times = frame_times(piece, is_hold, FPS, n_frames)
        for k, t in zip(frames, times, strict=True):
            t_of.setdefault(int(k), float(t))

    def frame(k: int) -> np.ndarray:
        t = t_of[max(k - delay, 0)]
        row = run.positions(np.array([t]))[0]
        if squeeze_scale != 1.0:
            row = row.copy()
            row[0] -= (1.0 - squeeze_scale) * float(run.overlap([t])[0])
        discs, boxes = [], []
        for pos, b in enumerate(bodies):
            px, py = scene.world_to_pixel("r", pos, row[b.index])
            if b.hang and rise_scale != 1.0:
                flat = scene.scene_to_pixel(np.asarray(b.origin) + np.asarray(b.axis) * b.scale
                                            * row[b.index])
                py = flat[1] + rise_scale * (py - flat[1])
            if b.shape == "block":
                hw, hh = b.face * b.scale * PPU, b.half_across * b.scale * PPU
                boxes.append(Box(px - hw, py - hh, px + hw, py + hh, _rgb(b.colour)))
            else:
                discs.append(Disc(px, py, b.radius_scene * PPU, _rgb(b.colour)))
        return draw(W, H_PX, BACKGROUND, discs, under=boxes)

    video = write_mp4(folder / f"{name}.mp4", (frame(k) for k in range(n_frames)), FPS)
    return video, write_track(scene, folder / f"{name}.track.json")


H_PX = 480
SCALE = 16.0  # scene units per metre: the opening lesson's is about 16


def _contact(e: float = 1.0) -> tuple[Any, tuple[DrawnBody, ...]]:
    """Trolley 1 (a bumper of 0.75 units at each end) catches trolley 2 at rest."""
    bumper, half_1, half_2 = 0.75 / SCALE, 0.5 / SCALE, 0.6 / SCALE
    r1 = half_1 + bumper
    bodies = [Body(0.5, -r1 - 0.6 * 0.1, 0.6, radius=r1, name="trolley 1"),
              Body(1.0, half_2, 0.0, radius=half_2, name="trolley 2")]
    probe = contact_run(bodies, stiffness=200.0, restitution=e)
    run = contact_run(bodies, stiffness=200.0, restitution=e, t_end=probe.t_part + 0.1)
    drawn = (DrawnBody("trolley 1", 0.5, r1, theme.BALL_COLOURS[0], 0, (-0.5, 0.5, 0.0),
                       (1.0, 0.0, 0.0), SCALE, shape="block", across=0.4 / SCALE,
                       bumper=bumper),
             DrawnBody("trolley 2", 1.0, half_2, theme.BALL_COLOURS[1], 1, (-0.5, 0.5, 0.0),
                       (1.0, 0.0, 0.0), SCALE, shape="block", across=0.4 / SCALE))
    return run, drawn


@pytest.fixture(scope="module")
def contacts(tmp_path_factory: pytest.TempPathFactory) -> dict[str, Any]:
    folder = tmp_path_factory.mktemp("contacts")
    out = {}
    for name, kwargs in (("faithful", {}), ("late", {"delay": 1}),
                         ("short", {"squeeze_scale": 0.9})):
        run, drawn = _contact(0.5)
        video, track = _render(folder, name, run, drawn, slowdown=20.0, **kwargs)
        out[name] = verify_lesson(video, track, lesson=name, quality="preview")
    return out


def test_a_lasting_contact_is_seen_squeezing_as_the_core_says(contacts: dict[str, Any]) -> None:
    result = contacts["faithful"]
    assert result.ok, result.failures
    (squeeze,) = result.squeezes
    assert squeeze.n_frames >= 30
    assert squeeze.worst_px is not None and abs(squeeze.worst_px) < BOUNDS.contact_px / 2
    assert squeeze.max_offset_px is not None and abs(squeeze.max_offset_px) < BOUNDS.contact_px / 2
    # The largest squeeze is the core's (the contact's max_overlap), to well under a pixel.
    assert squeeze.max_seen_px == pytest.approx(squeeze.max_core_px, abs=0.3)
    # The contact is no instant: it is not timed as one, and the blocks are found throughout.
    assert result.collisions == []
    assert result.positions is not None and result.positions.n_missing == 0


def test_a_contact_shown_a_frame_late_or_squeezed_short_fails(contacts: dict[str, Any]) -> None:
    for name in ("late", "short"):
        result = contacts[name]
        assert not result.ok
        assert any("squeeze seen in frame" in f for f in result.failures), result.failures


def _swing(length: float = 0.5) -> tuple[Any, tuple[DrawnBody, ...]]:
    """A 10 g pellet at 300 m/s has just stuck in a 2 kg block hanging from strings."""
    scale = 3.6
    r_dart, r_block = 0.2 / scale, 0.62 / scale
    bodies = [Body(0.01, -r_block - r_dart, 300.0, radius=r_dart, name="dart"),
              Body(2.0, 0.0, 0.0, radius=r_block, name="block")]
    probe = swing_run(bodies, length=length, gravity=9.8)
    run = swing_run(bodies, length=length, gravity=9.8, t_end=probe.swing.period / 2)
    drawn = tuple(DrawnBody(b.name, b.mass, b.radius, theme.BALL_COLOURS[i], i,
                            (0.0, 0.0, 0.0), (1.0, 0.0, 0.0), scale,
                            **({"shape": "block", "across": 0.4 / scale} if i else {}),
                            hang=length, rest=b.x)
                  for i, b in enumerate(bodies))
    return run, drawn


@pytest.mark.parametrize(("rise", "passes"), [(1.0, True), (0.95, False)])
def test_the_swing_is_read_to_its_apex_against_v_squared_over_2g(
        tmp_path: Path, rise: float, passes: bool) -> None:
    run, drawn = _swing()
    video, track_file = _render(tmp_path, "swing", run, drawn, slowdown=5.0, rise_scale=rise,
                                t0=0.002)
    track = read_track(track_file)
    assert track.data["runs"]["r"]["model"] == "swing"
    obs, _ = observe(video, track)
    (check,) = swing_checks(track, obs, [SwingApex("the block", 0.01, 300.0, 2.0, 9.8)])
    H = swing_height(perfectly_inelastic(0.01, 2.0, 300.0, 0.0), 9.8)
    assert check.expected_m == H and check.n_frames >= 20
    assert check.diff_px is not None
    if passes:
        assert abs(check.diff_px) < BOUNDS.apex_px / 4
        assert check.seen_m == pytest.approx(H, abs=0.0005)
        assert check.angle_deg == pytest.approx(39.40, abs=0.2)
    else:  # 5 % of H low: about 1.2 px at 480p
        assert check.diff_px < -BOUNDS.apex_px
    # The seen positions follow the circle: within the position bound of the track throughout.
    result = verify_lesson(video, track_file, lesson="swing", quality="preview")
    assert result.positions is not None and result.positions.n_missing == 0
    assert (result.positions.max_px <= BOUNDS.position_px) == passes


def test_a_swing_the_lesson_does_not_have_is_reported(tmp_path: Path) -> None:
    run, drawn = _swing()
    video, track_file = _render(tmp_path, "swing", run, drawn, slowdown=5.0, t0=0.002)
    track = read_track(track_file)
    obs, _ = observe(video, track)
    (check,) = swing_checks(track, obs, [SwingApex("another block", 0.01, 300.0, 3.0, 9.8)])
    assert check.diff_px is None and "no swing run" in check.note
