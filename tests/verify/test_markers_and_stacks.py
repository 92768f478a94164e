"""A dot on a plot (a marker) and a stack of balls landing together: the frame track records
them, the checker finds the dot by its colour and checks it against the core's function, and
times both contacts of the stack's landing (at one instant) from the pixels."""

from __future__ import annotations

import math

import numpy as np
import pytest
from verify_synth import (
    BACKGROUND,
    BALL_X,
    FLOOR_Y,
    FPS,
    Breakage,
    Disc,
    FakeScene,
    H,
    W,
    _rgb,
    draw,
    render_synthetic,
    write_mp4,
)

from collision_core import Body, energy_transfer_fraction, simulate
from collision_lessons.track import Track, build_track, marker_x, write_track
from collision_lessons.verify import format_result, verify_lesson
from collision_lessons.verify.physics import check_markers
from scenes.kit import theme
from scenes.kit.markers import MARKER_RADIUS, Marker, MarkerHold, MarkerMove
from scenes.kit.motion import DrawnBody
from scenes.kit.plot import PlotAxes

PLOT = PlotAxes(0.01, 100.0, 0.0, 1.0, -5.0, -1.6, 5.2, 2.4, x_log=True)


def fraction(ratio: float) -> float:
    return float(energy_transfer_fraction(ratio, 1.0))


def marker_scene(n_move: int = 30, hold: int = 6) -> FakeScene:
    """A scene that shows only a dot: held at 0.01, moved to 100 along the curve, held."""
    scene = FakeScene("plot", {}, {}, [], [], 2 * hold + n_move)
    marker = Marker("dot", theme.MARKER, MARKER_RADIUS, PLOT, "energy_transfer_fraction",
                    fraction, (-5.3, -1.9, 0.5, 1.1))
    scene.track_markers = {"dot": marker}  # type: ignore[attr-defined]
    scene.track_marker_moves = [  # type: ignore[attr-defined]
        MarkerMove(hold / FPS, (hold + n_move) / FPS, 0.01, 100.0, "dot")]
    scene.track_marker_holds = [  # type: ignore[attr-defined]
        MarkerHold(0.0, hold / FPS, 0.01, "dot"),
        MarkerHold((hold + n_move) / FPS, (2 * hold + n_move) / FPS, 100.0, "dot")]
    return scene


def test_a_marker_moves_along_its_axis_at_a_steady_pace_and_sits_on_the_cores_curve() -> None:
    data = build_track(marker_scene())
    xs = [f["markers"][0]["x"] for f in data["frames"]]
    assert xs[:6] == [0.01] * 6 and xs[36:] == [100.0] * 6
    # Geometric steps on the log axis: equal ratios from frame to frame.
    steps = np.diff(np.log10(xs[6:37]))
    assert np.allclose(steps, 4 / 30, rtol=1e-12)
    assert xs[6 + 15] == pytest.approx(1.0, rel=1e-12)
    for f in data["frames"]:
        (m,) = f["markers"]
        assert m["y"] == fraction(m["x"])
    assert check_markers(Track(data)) == []
    move = data["marker_moves"][0]
    assert marker_x(move, 6 + 30, FPS, True) == 100.0  # the last frame: exactly x1


def test_a_marker_off_its_curve_or_drawn_off_its_axes_or_of_an_unknown_function_fails(
) -> None:
    data = build_track(marker_scene())
    data["frames"][20]["markers"][0]["y"] *= 1.001  # and so its pixel is off its axes too
    problems = check_markers(Track(data))
    assert len(problems) == 2 and "y differs from energy_transfer_fraction" in problems[0]
    data = build_track(marker_scene())
    data["frames"][20]["markers"][0]["px"] += 0.5
    (problem,) = check_markers(Track(data))
    assert "drawn 0.5 px from where its axes put it" in problem
    data = build_track(marker_scene())
    data["plots"]["dot"]["function"] = "made_up"
    (problem,) = check_markers(Track(data))
    assert "not a function verify knows" in problem


def _render_marker(folder, name: str, offset_px: float = 0.0):
    scene = marker_scene()
    track = write_track(scene, folder / f"{name}.track.json")
    data = build_track(scene)
    r = MARKER_RADIUS * W / (8.0 * W / H)
    rgb = _rgb(theme.MARKER)

    def frame(k: int) -> np.ndarray:
        (m,) = data["frames"][k]["markers"]
        return draw(W, H, BACKGROUND, [Disc(m["px"] + offset_px, m["py"], r, rgb)])

    video = write_mp4(folder / f"{name}.mp4", (frame(k) for k in range(scene.frames)), FPS)
    return video, track


def test_the_dot_is_found_where_the_track_puts_it_and_a_dot_drawn_off_fails(tmp_path) -> None:
    video, track = _render_marker(tmp_path, "dot")
    result = verify_lesson(video, track, lesson="dot", quality="preview")
    print(format_result(result))
    assert result.ok, result.failures
    assert result.positions.n_seen == result.positions.n_tracked == 42
    assert result.positions.max_px <= result.bounds.position_px / 2
    assert math.isnan(result.positions.max_m)  # a dot on a plot has no metres
    video, track = _render_marker(tmp_path, "off", offset_px=3.0)
    result = verify_lesson(video, track, lesson="off", quality="preview")
    assert not result.ok and result.positions.max_px == pytest.approx(3.0, abs=0.3)


#: Scene units per metre of the stack: the light ball leaves at about 7 m/s and stays in view.
STACK_SCALE = 1.2


def stack_lesson(e: float = 1.0):
    """A light ball resting on a heavy one, dropped together onto the floor."""
    R, r = theme.ball_radius(0.6) / STACK_SCALE, theme.ball_radius(0.057) / STACK_SCALE
    bodies = [Body(math.inf, 0.0, 0.0, radius=0.0, name="floor"),
              Body(0.6, 0.4 + R, 0.0, radius=R, name="heavy"),
              Body(0.057, 0.4 + 2 * R + r, 0.0, radius=r, name="light")]
    run = simulate(bodies, restitution=e, gravity=9.8, t_end=0.55)
    tracked = [DrawnBody("heavy", 0.6, R, theme.BALL_COLOURS[0], 1, (BALL_X, FLOOR_Y, 0.0),
                         (0.0, 1.0, 0.0), STACK_SCALE),
               DrawnBody("light", 0.057, r, theme.BALL_COLOURS[1], 2, (BALL_X, FLOOR_Y, 0.0),
                         (0.0, 1.0, 0.0), STACK_SCALE)]
    face = (BALL_X - 0.8, FLOOR_Y, BALL_X + 0.8, FLOOR_Y)
    return run, tracked, face


@pytest.mark.parametrize("e", [1.0, 0.7])
def test_both_contacts_of_a_stack_landing_at_one_instant_are_timed(tmp_path, e: float) -> None:
    run, tracked, face = stack_lesson(e)
    first, second = run.events[:2]
    assert first.time == second.time and (second.i, second.j) == (1, 2)
    video, track, _ = render_synthetic(tmp_path, "stack", run, tracked, slowdown=4.0, face=face)
    result = verify_lesson(video, track, lesson="stack", quality="preview")
    print(format_result(result))
    assert result.ok, result.failures
    landing = [c for c in result.collisions if c.event in (0, 1)]
    assert [c.bodies for c in landing] == [("fixed body 0", "heavy"), ("heavy", "light")]
    assert all(c.timed and c.right_frame for c in landing)


def test_a_stack_drawn_one_frame_late_is_seen_late_at_both_contacts(tmp_path) -> None:
    run, tracked, face = stack_lesson()
    video, track, _ = render_synthetic(tmp_path, "late", run, tracked, slowdown=4.0, face=face,
                                       breakage=Breakage(delay_frames=1))
    result = verify_lesson(video, track, lesson="late", quality="preview")
    landing = [c for c in result.collisions if c.event in (0, 1)]
    assert all(c.timed for c in landing)
    assert all(c.offset_frames == pytest.approx(1.0, abs=0.2) for c in landing)
    assert not any(c.right_frame for c in landing) and not result.ok


def test_a_block_on_the_floor_is_measured_from_its_other_faces() -> None:
    # The landing lesson's person: a block standing on the floor line, whose grey mixes into
    # its bottom face; that face is not measured (BlockSpec.skip), the top face and the
    # block's height give the centre.
    from verify_synth import FLOOR_RGB, Box

    from collision_lessons.verify.blocks import BlockSpec, detect_blocks

    orange = _rgb(theme.BALL_COLOURS[0])
    x, y, hw, hh = 300.3, 250.6, 20.0, 33.0
    floor = Box(200.0, y + hh - 1.2, 400.0, y + hh + 1.2, FLOOR_RGB)
    img = draw(W, H, BACKGROUND, [], boxes=[Box(x - hw, y - hh, x + hw, y + hh, orange)],
               under=[floor])
    (seen,) = detect_blocks(img, [BlockSpec("person", orange, hw, hh, along_x=False,
                                            skip=(0.0, 1.0))])
    assert seen.status == "seen"
    assert abs(seen.x - x) < 0.05 and abs(seen.y - y) < 0.05
