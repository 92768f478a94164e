"""The markers of the frame track: dots on plots (see "Markers on plots" in
:mod:`collision_lessons.track`), per frame and per plot, from a rendered ``MarkerScene``
(:mod:`scenes.kit.markers`)."""

from __future__ import annotations

from typing import Any

import numpy as np

from collision_lessons.track import frame_times

__all__ = ["marker_frames", "marker_x", "plot_record"]


def marker_x(move: Any, k: int, fps: float, x_log: bool) -> float:
    """The x a marker move shows at frame ``k`` (the module docstring's rule, the same
    expression as the scene's: so the floats agree bit for bit)."""
    k0, k1 = round(move[0] * fps), round(move[1] * fps)
    x0, x1 = float(move[2]), float(move[3])
    if k == k1:
        return x1
    fraction = int(k - k0) / (k1 - k0)
    return float(x0 * (x1 / x0) ** fraction) if x_log else float(x0 + (x1 - x0) * fraction)


def marker_frames(scene: Any, fps: float, n_frames: int) -> dict[int, list[dict[str, Any]]]:
    """frame -> every marker it shows: x, y = f(x) and its pixel centre."""
    markers = getattr(scene, "track_markers", {})
    shown: dict[tuple[int, str], float] = {}
    for move in getattr(scene, "track_marker_moves", []):
        plot = markers[move[4]].plot
        frames, _ = frame_times((move[0], move[1], 0.0, 1.0), False, fps, n_frames)
        for k in frames:
            shown.setdefault((int(k), move[4]), marker_x(move, int(k), fps, plot.x_log))
    for hold in getattr(scene, "track_marker_holds", []):
        frames, _ = frame_times((hold[0], hold[1], 0.0), True, fps, n_frames)
        for k in frames:
            shown.setdefault((int(k), hold[3]), float(hold[2]))
    out: dict[int, list[dict[str, Any]]] = {}
    for (k, key), x in sorted(shown.items()):
        marker = markers[key]
        y = float(marker.f(x))
        px, py = np.asarray(scene.scene_to_pixel(marker.plot.point(x, y)), dtype=float)
        out.setdefault(k, []).append({"marker": key, "x": x, "y": y, "px": float(px),
                                      "py": float(py)})
    return out


def plot_record(scene: Any, marker: Any, px_per_unit: float) -> dict[str, Any]:
    """The track's record of a marker's plot: its function, axes and where they are drawn."""
    plot = marker.plot
    origin = np.asarray(scene.scene_to_pixel(plot.point(plot.x_min, plot.y_min)), dtype=float)
    return {"function": marker.function, "x_log": bool(plot.x_log), "x_min": float(plot.x_min),
            "x_max": float(plot.x_max), "y_min": float(plot.y_min), "y_max": float(plot.y_max),
            "origin_px": [float(origin[0]), float(origin[1])],
            "size_px": [float(plot.width * px_per_unit), float(plot.height * px_per_unit)],
            "colour": marker.colour, "radius_px": float(marker.radius * px_per_unit)}
