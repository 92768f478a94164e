"""The frame track: for every frame of a render, what the physics says it shows.

:func:`build_track` reads what a :class:`scenes.kit.motion.LessonScene` recorded while it rendered
(``track_segments``, ``track_holds``, ``track_runs``, ``track_bodies`` and its world-to-pixel
mapping) and evaluates the very ``Run`` the scene sampled at each frame's physical time, so the
track costs no extra physics and no stepping. :func:`write_track` writes it as
``<lesson>.track.json`` beside the MP4; :func:`read_track` loads it back.

Which physical time a frame shows
---------------------------------
Video frame ``k`` is shown at video time ``k / fps``. In a segment ``(video_t0, video_t1, phys_t0,
phys_t1)`` with ``k0 = video_t0 fps`` and ``k1 = video_t1 fps`` (whole numbers: the scene counts
frames), frame ``k0 <= k <= k1`` shows ``phys_t0 + (phys_t1 - phys_t0) (k - k0) / (k1 - k0)``; the
frame ``k1`` is the first one after the play, showing the state the play ended in. In a hold
``(video_t0, video_t1, phys_t)`` frames ``k0 <= k < k1`` show ``phys_t`` at rest. Segments and
holds are per run: a frame may show several runs at once (lanes side by side, one moving while
another rests), each at its own physical time. Frames that show no run have no tracked body
(titles, derivations, fades).

Markers on plots
----------------
A marker is a dot on a plot at ``(x, f(x))``, ``f`` a function of the core named in the track
(``plots``): the energy-transfer lesson's dot on the curve of ``energy_transfer_fraction``
against m1/m2. Its moves and rests are recorded like a run's, in x instead of physical time: in
a move ``(video_t0, video_t1, x0, x1)`` frame ``k0 <= k <= k1`` shows
``x0 (x1/x0)^((k - k0)/(k1 - k0))`` on a logarithmic axis (``x0 + (x1 - x0) (k - k0)/(k1 - k0)``
on a linear one), ``x1`` at ``k1``; in a rest frames ``k0 <= k < k1`` show ``x``. Every frame
lists the markers it shows with their ``x``, ``y = f(x)`` and pixel centre
(:func:`marker_frames` builds them).

Which part of the frame a run is drawn in
-----------------------------------------
Every run has a region, the rectangle of the frame its bodies stay in (the whole frame, unless
the scene drew it beside others): verify looks for a run's bodies inside its region only, so
that lanes drawn at once may reuse the ball colours. Regions of runs shown in the same frame
must not overlap.

Which model a run is
--------------------
A run is one of three closed forms of the core, named by its ``model``:

* ``"simulate"``: :func:`collision_core.simulate`, every collision instantaneous;
* ``"contact"``: :func:`collision_core.contact_run`, two bodies whose one contact lasts (a
  spring and dashpot between the surfaces, ``contact`` gives its stiffness and the restitution
  asked for): free flight, the contact, free flight; its one event is the touch, with the
  velocities before and after the whole contact;
* ``"swing"``: :func:`collision_core.swing_run`, a dart that sticks in a hanging block at
  ``t = 0`` and the pair's exact swing on strings of ``swing.length``; a body's ``x`` is its
  horizontal position and its drawing maps it onto the circle (``hang``, ``rest``).

Format (``FORMAT``, checked by :func:`check_format` against :data:`SCHEMA`)
--------------------------------------------------------------------------
One JSON object::

    format, lesson, scene            "collision-lessons-track/4", the lesson, the scene class
    width, height, fps, n_frames     the render: pixels, frames per second, frames in all
    background                       the background colour
    runs: {key: {                    every Run the scene drew, by its key
        model                        "simulate", "contact" or "swing" (above)
        bodies: [{name, mass, x, v, radius}]   the bodies at t = 0 (mass "inf": a wall)
        restitution: [e, ...]        e of each neighbour pair (k, k + 1), in pair order
        gravity, t_end, t_final      g (m/s^2), the stop time asked for (or null), the end
        events: [{time, i, j, u_i, u_j, v_i, v_j}]   every collision
        contact: null or {stiffness, t_touch, t_part, duration, max_overlap}
                                     a contact run's spring (N/m), when the surfaces touch and
                                     part (s), and the largest squeeze (m)
        swing: null or {length, speed, t_apex, height}}}
                                     a swing run's strings (m), the speed after the sticking
                                     (m/s), the time of the apex (s) and its height (m)
    bodies: {key: [{name, mass, radius, colour, index, origin, axis, scale, radius_px,
                    shape, across_px, bumper_px, hang, rest}]}
                                     every body drawn, its world-to-scene mapping, its shape
                                     ("disc", or "block" with half-size across_px across its
                                     line; a disc's across_px is its radius_px); bumper_px the
                                     spring bumper at each end of a block (its coloured faces
                                     are radius_px - bumper_px from its centre; 0: none); hang
                                     the strings' length of a hanging body (m; 0: it moves on
                                     its line) and rest the x of the bottom of its swing
    regions: {key: [x0, y0, x1, y1]} where each run is drawn, in pixels (x0 < x1, y0 < y1)
    faces: {key: [{index, neighbour, x, colour, px, py}]}   walls and floors as drawn
    pixels_per_unit, frame_center    the scene-to-pixel mapping
    segments: [[video_t0, video_t1, phys_t0, phys_t1, key]]   the pieces of motion
    holds: [[video_t0, video_t1, phys_t, key]]                the rests
    plots: {key: {function, x_log, x_min, x_max, y_min, y_max, origin_px, size_px, colour,
                  radius_px}}        every marker's plot: the core function f(x) it shows, its
                                     axes and where they are drawn (origin_px: the pixel of
                                     (x_min, y_min); size_px: the axes' width and height)
    marker_moves: [[video_t0, video_t1, x0, x1, key]]      the markers' moves
    marker_holds: [[video_t0, video_t1, x, key]]           and rests
    frames: [{frame, t_video,        per frame, every run it shows (none: an empty list),
              shown: [{run, kind, t_phys,                  "moving" or "hold",
                       bodies: [{name, mass, radius, colour, x, v, px, py}]}],
              markers: [{marker, x, y, px, py}]}]          and every marker

Lengths in metres, times in seconds, ``px, py`` in pixels (device coordinates, see
:mod:`collision_lessons.verify.detect`); an infinite mass (a wall or floor) is the string
``"inf"``.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

__all__ = [
    "FORMAT",
    "MODELS",
    "SCHEMA",
    "Nullable",
    "Track",
    "build_track",
    "check_format",
    "frame_times",
    "marker_frames",
    "marker_x",
    "plot_record",
    "read_track",
    "run_model",
    "track_path",
    "write_artefact",
    "write_track",
]

FORMAT = "collision-lessons-track/4"


_NUM = (int, float)
_MASS = (int, float, str)
#: The documented format as data: a type (or tuple of types) for a value, ``[item]`` for a list
#: of items, ``{"*": value}`` for an object keyed by anything, ``{key: value}`` for an object
#: with exactly these keys; ``None`` in a tuple allows null.
_BODY = {"name": str, "mass": _MASS, "radius": _NUM, "colour": str, "x": _NUM, "v": _NUM,
         "px": _NUM, "py": _NUM}
_SHOWN = {"run": str, "kind": str, "t_phys": _NUM, "bodies": [_BODY]}
MODELS = ("simulate", "contact", "swing")


@dataclass(frozen=True)
class Nullable:
    """In :data:`SCHEMA`: null, or a value of ``schema``."""

    schema: Any


SCHEMA: dict[str, Any] = {
    "format": str, "lesson": str, "scene": str, "width": int, "height": int, "fps": _NUM,
    "n_frames": int, "background": str,
    "runs": {"*": {
        "model": str,
        "bodies": [{"name": str, "mass": _MASS, "x": _NUM, "v": _NUM, "radius": _NUM}],
        "restitution": [_NUM], "gravity": _NUM, "t_end": (int, float, type(None)),
        "t_final": _NUM,
        "events": [{"time": _NUM, "i": int, "j": int, "u_i": _NUM, "u_j": _NUM, "v_i": _NUM,
                    "v_j": _NUM}],
        "contact": Nullable({"stiffness": _NUM, "t_touch": _NUM, "t_part": _NUM,
                             "duration": _NUM, "max_overlap": _NUM}),
        "swing": Nullable({"length": _NUM, "speed": _NUM, "t_apex": _NUM, "height": _NUM})}},
    "bodies": {"*": [{"name": str, "mass": _MASS, "radius": _NUM, "colour": str, "index": int,
                      "origin": [_NUM], "axis": [_NUM], "scale": _NUM, "radius_px": _NUM,
                      "shape": str, "across_px": _NUM, "bumper_px": _NUM, "hang": _NUM,
                      "rest": _NUM}]},
    "regions": {"*": [_NUM]},
    "faces": {"*": [{"index": int, "neighbour": str, "x": _NUM, "colour": str, "px": _NUM,
                     "py": _NUM}]},
    "pixels_per_unit": _NUM, "frame_center": [_NUM],
    "segments": [[(int, float, str)]], "holds": [[(int, float, str)]],
    "plots": {"*": {"function": str, "x_log": bool, "x_min": _NUM, "x_max": _NUM,
                    "y_min": _NUM, "y_max": _NUM, "origin_px": [_NUM], "size_px": [_NUM],
                    "colour": str, "radius_px": _NUM}},
    "marker_moves": [[(int, float, str)]], "marker_holds": [[(int, float, str)]],
    "frames": [{"frame": int, "t_video": _NUM, "shown": [_SHOWN],
                "markers": [{"marker": str, "x": _NUM, "y": _NUM, "px": _NUM, "py": _NUM}]}],
}


def check_format(data: Any, schema: Any = None, where: str = "track") -> None:
    """Raise ValueError naming the first place where ``data`` is not the documented format."""
    schema = SCHEMA if schema is None else schema
    if isinstance(schema, Nullable):
        if data is not None:
            check_format(data, schema.schema, where)
        return
    if isinstance(schema, dict):
        if not isinstance(data, dict):
            raise ValueError(f"{where} must be an object, got {type(data).__name__}")
        if set(schema) == {"*"}:
            for key, value in data.items():
                check_format(value, schema["*"], f"{where}[{key!r}]")
            return
        missing, extra = sorted(set(schema) - set(data)), sorted(set(data) - set(schema))
        if missing or extra:
            raise ValueError(f"{where} must have the keys {sorted(schema)}"
                             + (f"; missing {missing}" if missing else "")
                             + (f"; unknown {extra}" if extra else ""))
        for key, value in schema.items():
            check_format(data[key], value, f"{where}.{key}")
    elif isinstance(schema, list):
        if not isinstance(data, list):
            raise ValueError(f"{where} must be a list, got {type(data).__name__}")
        for k, item in enumerate(data):
            check_format(item, schema[0], f"{where}[{k}]")
    elif (isinstance(data, bool) and schema is not bool) or not isinstance(data, schema):
        raise ValueError(f"{where} must be {schema}, got {data!r}")


def _num(x: float) -> float | str:
    """JSON has no infinity: a wall's mass is written ``"inf"``."""
    x = float(x)
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def unnum(x: float | str) -> float:
    return float(x)


def frame_times(segment: Any, holds: bool, fps: float, n_frames: int
                ) -> tuple[np.ndarray, np.ndarray]:
    """Frames covered by a segment (``holds=False``) or a hold, and the physical time each shows.

    Returns ``(frames, t_phys)``; see the module docstring for the rule.
    """
    k0 = round(segment[0] * fps)
    k1 = round(segment[1] * fps)
    if holds:
        frames = np.arange(k0, min(k1, n_frames))
        return frames, np.full(len(frames), float(segment[2]))
    frames = np.arange(k0, min(k1 + 1, n_frames))
    t0, t1 = float(segment[2]), float(segment[3])
    # The same expression as the scene's time tracker, so the floats agree bit for bit; the
    # frame after the play shows the state the play ended in, exactly t1.
    return frames, np.array([t1 if k == k1 else t0 + (t1 - t0) * int(k - k0) / (k1 - k0)
                             for k in frames])


def run_model(run: Any) -> str:
    """Which closed form of the core ``run`` is (the module docstring): a contact run carries
    its ``contact``, a swing run its ``swing``."""
    if getattr(run, "contact", None) is not None:
        return "contact"
    if getattr(run, "swing", None) is not None:
        return "swing"
    return "simulate"


def _run_record(run: Any) -> dict[str, Any]:
    bodies = [{"name": b.name, "mass": _num(b.mass), "x": float(b.x), "v": float(b.v),
               "radius": float(b.radius)} for b in run.bodies]
    events = [{"time": float(e.time), "i": int(e.i), "j": int(e.j), "u_i": float(e.u_i),
               "u_j": float(e.u_j), "v_i": float(e.v_i), "v_j": float(e.v_j)}
              for e in run.events]
    model = run_model(run)
    contact = swing = None
    if model == "contact":
        c = run.contact
        contact = {"stiffness": float(c.stiffness), "t_touch": float(run.t_touch),
                   "t_part": float(run.t_part), "duration": float(c.duration),
                   "max_overlap": float(c.max_overlap)}
    elif model == "swing":
        sw = run.swing
        swing = {"length": float(run.length), "speed": float(sw.speed),
                 "t_apex": float(sw.t_apex), "height": float(sw.height)}
    return {"model": model, "bodies": bodies, "restitution": [float(e) for e in run.restitution],
            "gravity": float(run.gravity), "t_end": None if run.t_end is None else float(run.t_end),
            "t_final": float(run.t_final), "events": events, "contact": contact, "swing": swing}


def _faces(scene: Any, key: str) -> list[dict[str, Any]]:
    """The fixed bodies (walls, floors) of a run: where their contact face is drawn.

    A fixed body touches its neighbour ``n`` with the face at ``x_fixed -+ radius``; that world
    point is mapped with the neighbour's mapping (every body of a run is on one line). The face
    is drawn in the theme's floor colour (``theme.wall`` / ``theme.floor``).
    """
    from scenes.kit import theme

    run = scene.track_runs[key]
    tracked = {b.index: (pos, b) for pos, b in enumerate(scene.track_bodies[key])}
    out = []
    for col, body in enumerate(run.bodies):
        if not math.isinf(body.mass):
            continue
        for neighbour, side in ((col - 1, -1.0), (col + 1, 1.0)):
            if neighbour not in tracked:
                continue
            pos, tb = tracked[neighbour]
            face_x = float(body.x) + side * float(body.radius)
            point = np.asarray(scene.world_to_pixel(key, pos, face_x), dtype=float)
            out.append({"index": col, "neighbour": tb.name, "x": face_x,
                        "colour": theme.FLOOR, "px": float(point[0]), "py": float(point[1])})
    return out


def _rect_px(scene: Any, region: Any) -> list[float]:
    """A rectangle of scene units ``(x0, y0, x1, y1)`` in pixels, ``[x0, y0, x1, y1]`` with
    ``x0 < x1`` and ``y0 < y1`` (the whole frame for None)."""
    camera = scene.camera
    if region is None:
        return [0.0, 0.0, float(camera.pixel_width), float(camera.pixel_height)]
    corners = np.asarray(scene.scene_to_pixel(np.array([[region[0], region[1], 0.0],
                                                        [region[2], region[3], 0.0]])))
    xs, ys = sorted(corners[:, 0]), sorted(corners[:, 1])
    return [float(xs[0]), float(ys[0]), float(xs[1]), float(ys[1])]


def _region_px(scene: Any, key: str) -> list[float]:
    """The run's region in pixels (the whole frame when the scene gave none)."""
    return _rect_px(scene, getattr(scene, "track_regions", {}).get(key))


def build_track(scene: Any, *, lesson: str | None = None) -> dict[str, Any]:
    """The frame track of a rendered ``LessonScene`` (call after ``construct``/``render``)."""
    camera = scene.camera
    fps = float(scene.frame_rate)
    n_frames = int(scene.frames)
    # (frame, run) -> what that frame shows of that run.
    shown: dict[tuple[int, str], dict[str, Any]] = {}

    def add(frames: np.ndarray, times: np.ndarray, key: str, kind: str) -> None:
        # Segments are added first; a hold's frame already claimed (a segment's last frame is
        # also the next hold's first, showing the same state) keeps its segment entry.
        free = np.array([(int(k), key) not in shown for k in frames], dtype=bool)
        frames, times = frames[free], times[free]
        if len(frames) == 0:
            return
        run = scene.track_runs[key]
        x = run.positions(times)
        v = run.velocities(times)
        entries: list[dict[str, Any]] = [
            {"run": key, "kind": kind, "t_phys": float(t), "bodies": []} for t in times]
        for position, body in enumerate(scene.track_bodies[key]):
            pix = np.atleast_2d(scene.world_to_pixel(key, position, x[:, body.index]))
            for row, entry in enumerate(entries):
                entry["bodies"].append({
                    "name": body.name, "mass": _num(body.mass), "radius": float(body.radius),
                    "colour": body.colour, "x": float(x[row, body.index]),
                    "v": float(v[row, body.index]), "px": float(pix[row, 0]),
                    "py": float(pix[row, 1]),
                })
        for k, entry in zip(frames, entries, strict=True):
            shown[(int(k), key)] = entry

    for seg in scene.track_segments:
        frames, times = frame_times(seg, False, fps, n_frames)
        add(frames, times, seg.run_key, "moving")
    for hold in scene.track_holds:
        frames, times = frame_times(hold, True, fps, n_frames)
        add(frames, times, hold.run_key, "hold")

    px_per_unit = camera.pixel_width / camera.frame_width
    faces = {key: _faces(scene, key) for key in scene.track_runs}
    order = {key: n for n, key in enumerate(scene.track_runs)}
    per_frame: dict[int, list[dict[str, Any]]] = {}
    for (k, _), entry in sorted(shown.items(), key=lambda item: (item[0][0],
                                                                  order[item[0][1]])):
        per_frame.setdefault(k, []).append(entry)
    marked = marker_frames(scene, fps, n_frames)
    frames_out = [{"frame": k, "t_video": k / fps, "shown": per_frame.get(k, []),
                   "markers": marked.get(k, [])} for k in range(n_frames)]
    markers = getattr(scene, "track_markers", {})
    return {
        "format": FORMAT,
        "lesson": lesson if lesson is not None else scene.lesson.name,
        "scene": type(scene).__name__,
        "width": int(camera.pixel_width),
        "height": int(camera.pixel_height),
        "fps": fps,
        "n_frames": n_frames,
        "background": str(getattr(camera, "background_color", "")),
        "runs": {key: _run_record(run) for key, run in scene.track_runs.items()},
        "bodies": {key: [{"name": b.name, "mass": _num(b.mass), "radius": float(b.radius),
                          "colour": b.colour, "index": int(b.index),
                          "origin": [float(c) for c in b.origin],
                          "axis": [float(c) for c in b.axis], "scale": float(b.scale),
                          "radius_px": float(b.radius * b.scale * px_per_unit),
                          "shape": str(getattr(b, "shape", "disc")),
                          "across_px": float(getattr(b, "half_across", b.radius) * b.scale
                                             * px_per_unit),
                          "bumper_px": float(getattr(b, "bumper", 0.0) * b.scale * px_per_unit),
                          "hang": float(getattr(b, "hang", 0.0)),
                          "rest": float(getattr(b, "rest", 0.0))}
                         for b in bodies]
                   for key, bodies in scene.track_bodies.items()},
        "regions": {**{key: _region_px(scene, key) for key in scene.track_runs},
                    **{key: _rect_px(scene, m.region) for key, m in markers.items()}},
        "pixels_per_unit": float(px_per_unit),
        "frame_center": [float(c) for c in camera.frame_center],
        "faces": {key: value for key, value in faces.items() if value},
        "segments": [list(s) for s in scene.track_segments],
        "holds": [list(h) for h in scene.track_holds],
        "plots": {key: plot_record(scene, m, px_per_unit) for key, m in markers.items()},
        "marker_moves": [list(mv) for mv in getattr(scene, "track_marker_moves", [])],
        "marker_holds": [list(mh) for mh in getattr(scene, "track_marker_holds", [])],
        "frames": frames_out,
    }


def write_track(scene: Any, path: str | os.PathLike[str], *, lesson: str | None = None) -> Path:
    """Write the scene's frame track to ``path`` atomically (temporary file, then rename)."""
    path = Path(path)
    data = build_track(scene, lesson=lesson)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=path.name, suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(data, f, separators=(",", ":"))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path


def track_path(folder: str | os.PathLike[str], stem: str) -> Path:
    """``<folder>/<stem>.track.json``: the track beside ``<stem>.mp4``."""
    return Path(folder) / f"{stem}.track.json"


def write_artefact(scene: Any, out_dir: str | os.PathLike[str], stem: str) -> Path | None:
    """The pipeline's artefact writer (the ``artefacts`` setting of the project): the
    track of the scene just rendered, beside its video. A scene that keeps no frame track (not
    a ``LessonScene``) gets none."""
    if not hasattr(scene, "track_segments"):
        return None
    return write_track(scene, track_path(out_dir, stem), lesson=stem)


@dataclass(frozen=True)
class Track:
    """A loaded frame track (the JSON document, see the module docstring)."""

    data: dict[str, Any]

    @property
    def width(self) -> int:
        return int(self.data["width"])

    @property
    def height(self) -> int:
        return int(self.data["height"])

    @property
    def fps(self) -> float:
        return float(self.data["fps"])

    @property
    def frames(self) -> list[dict[str, Any]]:
        return list(self.data["frames"])

    def tracked_frames(self) -> list[dict[str, Any]]:
        """The frames that show at least one run or marker."""
        return [f for f in self.data["frames"] if f["shown"] or f["markers"]]

    def shown(self, run: str | None = None) -> list[tuple[int, dict[str, Any]]]:
        """``(frame, entry)`` for every run shown in every frame (of ``run`` only, if given),
        in frame order."""
        return [(f["frame"], entry) for f in self.data["frames"] for entry in f["shown"]
                if run is None or entry["run"] == run]


def read_track(path: str | os.PathLike[str]) -> Track:
    """Load a track written by :func:`write_track`, refusing another format."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    if data.get("format") != FORMAT:
        raise ValueError(f"{path} is not a frame track of format {FORMAT!r} "
                         f"(got {data.get('format')!r}); render the lesson again")
    try:
        check_format(data)
        for key, run in data["runs"].items():
            model = run["model"]
            if model not in MODELS:
                raise ValueError(f"track.runs[{key!r}].model must be one of {MODELS}, got "
                                 f"{model!r}")
            for part in ("contact", "swing"):
                if (run[part] is not None) != (model == part):
                    raise ValueError(f"track.runs[{key!r}].{part} must be "
                                     f"{'an object' if model == part else 'null'} for a "
                                     f"{model} run")
    except ValueError as error:
        raise ValueError(f"{path} is not a valid frame track ({error}); render the lesson "
                         "again") from None
    return Track(data)


# -- markers on plots ------------------------------------------------------------------------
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
