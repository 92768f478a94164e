"""Does the track hold the core's trajectory for the lesson's parameters?

Two checks, both independent of the scene's code:

1. **The runs' inputs are the lesson's parameters.** The collisions the lesson describes
   (its parameters' ``expected_runs()``: masses, velocities before, coefficient of restitution,
   gravity, drop height, computed from ``scenes/lessons.toml`` alone) must each be one of the
   track's runs: masses and velocities exactly (they are passed through, never computed), ``e``
   (the run's recorded restitution, and the one its collisions show,
   ``e = (v_j - v_i) / (u_i - u_j)``) and the drop height to ``PARAM_RTOL``.
2. **The track's positions are ``collision_core``'s.** Each run is made again by the core from
   the bodies and restitution recorded in the track, with the closed form its ``model`` names
   (:func:`collision_core.simulate`; :func:`collision_core.contact_run` with the recorded
   stiffness; :func:`collision_core.swing_run` with the recorded strings and g), and the
   positions and velocities at every tracked frame's physical time are compared with the
   track's: they must agree to ``POSITION_TOL_M`` (1e-9 m). A contact run's touch, parting and
   largest squeeze, and a swing run's speed, apex time and height, must be the core's to
   ``PARAM_RTOL``.
3. **A marker is on its curve.** Each marker's ``y`` in each frame is the core function its plot
   names (``PLOT_FUNCTIONS``) at its ``x``, to ``MARKER_RTOL``, and its pixel centre is where the
   plot's recorded axes put ``(x, y)``, to ``MARKER_PX``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from collision_core import (
    Body,
    contact_run,
    energy_transfer_fraction,
    simulate,
    swing_run,
)
from collision_lessons.track import Track
from collision_lessons.verify.bounds import POSITION_TOL_M

__all__ = [
    "MARKER_PX",
    "MARKER_RTOL",
    "PARAM_RTOL",
    "PLOT_FUNCTIONS",
    "POSITION_TOL_M",
    "ExpectedRun",
    "PhysicsCheck",
    "check_physics",
]

PARAM_RTOL = 1e-12
MARKER_RTOL = 1e-12
MARKER_PX = 1e-6


def _energy_transfer(ratio: float) -> float:
    return float(energy_transfer_fraction(ratio, 1.0))


#: The core functions a plot may show, as functions of the plot's x.
PLOT_FUNCTIONS: dict[str, Callable[[float], float]] = {
    # x is m1/m2: the fraction for m1 = x, m2 = 1 (it depends on the ratio alone).
    "energy_transfer_fraction": _energy_transfer,
}


class ExpectedRun(Protocol):
    """A collision a lesson describes (``scenes.kit.params.ExpectedRun`` has this shape):
    masses (``inf`` a wall or floor, None any finite mass) and velocities in body order."""

    what: str
    masses: tuple[float | None, ...]
    velocities: tuple[float, ...]
    e: float
    gravity: float
    drop_height: float | None


@dataclass(frozen=True)
class PhysicsCheck:
    max_dx_m: float
    max_dv_mps: float
    n_compared: int
    problems: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.problems and self.max_dx_m <= POSITION_TOL_M


def _inf(x: float | str) -> float:
    return float(x)


def _bodies(record: dict[str, Any]) -> list[Body]:
    return [Body(_inf(b["mass"]), float(b["x"]), float(b["v"]), radius=float(b["radius"]),
                 name=b["name"]) for b in record["bodies"]]


def _recorded_e(record: dict[str, Any]) -> dict[tuple[int, int], float]:
    """The restitution the run was simulated with, per neighbour pair."""
    return {(k, k + 1): float(e) for k, e in enumerate(record["restitution"])}


def _pair_e(record: dict[str, Any]) -> dict[tuple[int, int], float]:
    """The restitution each pair's first collision shows (1 for a pair that never collides)."""
    n = len(record["bodies"])
    e = {(i, i + 1): 1.0 for i in range(n - 1)}
    seen: set[tuple[int, int]] = set()
    for ev in record["events"]:
        pair = (int(ev["i"]), int(ev["j"]))
        closing = float(ev["u_i"]) - float(ev["u_j"])
        if pair in seen or closing == 0:
            continue
        e[pair] = min(max((float(ev["v_j"]) - float(ev["v_i"])) / closing, 0.0), 1.0)
        seen.add(pair)
    return e


def _matches(want: ExpectedRun, record: dict[str, Any]) -> str | None:
    """None when ``record`` is the run ``want`` describes, else what differs."""
    bodies = record["bodies"]
    masses = tuple(_inf(b["mass"]) for b in bodies)
    finite = [i for i, m in enumerate(masses) if not math.isinf(m)]
    if len(masses) != len(want.masses):
        return f"{len(masses)} bodies, not {len(want.masses)}"
    for i, (m, w) in enumerate(zip(masses, want.masses, strict=True)):
        if (math.isinf(m) if w is None else m != w):
            return f"body {i} has mass {m} kg, the lesson says {w or 'a finite mass'} kg"
    for i, (b, w) in enumerate(zip(bodies, want.velocities, strict=True)):
        if float(b["v"]) != w:
            return f"body {i} starts at {b['v']} m/s, the lesson says {w} m/s"
    if not math.isclose(float(record.get("gravity", 0.0)), want.gravity, rel_tol=PARAM_RTOL):
        return f"g = {record.get('gravity')} m/s², the lesson says {want.gravity}"
    stiffness = getattr(want, "stiffness", None)
    contact = record.get("contact")
    if (stiffness is None) != (contact is None):
        return ("a contact that lasts (a spring between the bodies), the lesson describes an "
                "instant collision" if stiffness is None else
                "an instant collision, the lesson describes a contact that lasts")
    if contact is not None and stiffness is not None and not math.isclose(
            float(contact["stiffness"]), float(stiffness), rel_tol=PARAM_RTOL):
        return f"a spring of {contact['stiffness']} N/m, the lesson says {stiffness} N/m"
    shown = _pair_e(record)
    for pair, e in _recorded_e(record).items():
        if not math.isclose(e, want.e, rel_tol=PARAM_RTOL, abs_tol=1e-15):
            return f"e = {e} for bodies {pair}, the lesson says {want.e}"
        collided = any((int(ev["i"]), int(ev["j"])) == pair for ev in record["events"])
        if collided and not math.isclose(shown[pair], e, rel_tol=PARAM_RTOL, abs_tol=1e-15):
            return (f"the collisions of bodies {pair} show e = {shown[pair]}, the run records "
                    f"{e}")
    if want.drop_height is not None:
        ball = finite[0]
        floor = ball - 1
        x_contact = (float(bodies[floor]["x"]) + float(bodies[floor]["radius"])
                     + float(bodies[ball]["radius"]))
        h = float(bodies[ball]["x"]) - x_contact
        if not math.isclose(h, want.drop_height, rel_tol=PARAM_RTOL):
            return f"drop height {h} m, the lesson says {want.drop_height} m"
    return None


def _core_run(record: dict[str, Any]) -> tuple[Any, list[str]]:
    """The run made again by the core from the track's record (its model's closed form), and
    what of the record's own figures differs from the core's."""
    t_end = record.get("t_end")
    t_end = None if t_end is None else float(t_end)
    model = record.get("model", "simulate")
    bodies = _bodies(record)
    gravity = float(record.get("gravity", 0.0))
    problems = []
    run: Any
    if model == "contact":
        spring = record["contact"]
        run = contact_run(bodies, stiffness=float(spring["stiffness"]),
                          restitution=float(record["restitution"][0]), t_end=t_end)
        figures = {"t_touch": run.t_touch, "t_part": run.t_part,
                   "duration": run.contact.duration, "max_overlap": run.contact.max_overlap}
    elif model == "swing":
        hang = record["swing"]
        run = swing_run(bodies, length=float(hang["length"]), gravity=gravity, t_end=t_end)
        figures = {"speed": run.swing.speed, "t_apex": run.swing.t_apex,
                   "height": run.swing.height}
    else:
        run = simulate(bodies, restitution=_recorded_e(record), gravity=gravity, t_end=t_end)
        figures = {}
    recorded = record.get(model, {}) or {}
    for name, value in figures.items():
        if not math.isclose(float(recorded[name]), value, rel_tol=PARAM_RTOL, abs_tol=1e-300):
            problems.append(f"its {name} is {recorded[name]}, the core's {value}")
    return run, problems


def check_physics(track: Track, scene: str, params: Any) -> PhysicsCheck:
    """Both checks of the module docstring for one lesson's track."""
    problems: list[str] = []
    runs = track.data["runs"]
    wanted: list[ExpectedRun] = list(params.expected_runs())
    if not wanted and runs:
        problems.append(f"scene {scene}'s parameters describe no run (expected_runs()), but its "
                        "track has runs: say what the lesson shows")
    else:
        for want in wanted:
            reasons = [_matches(want, r) for r in runs.values()]
            if all(why is not None for why in reasons):
                problems.append(f"{want.what}: no run of the track matches the lesson "
                                f"({'; '.join(str(r) for r in reasons)})")
    max_dx = max_dv = 0.0
    n = 0
    for key, record in runs.items():
        frames = [entry for _, entry in track.shown(key)]
        if not frames:
            continue
        run, mismatch = _core_run(record)
        problems.extend(f"run {key}: {why}" for why in mismatch)
        for tb in track.data["bodies"][key]:
            hang = float(tb["hang"])
            swing = record.get("swing")
            length = float(swing["length"]) if swing else 0.0
            if hang != length:
                problems.append(f"run {key}: {tb['name']} is drawn hanging from strings of "
                                f"{hang} m, the run swings on {length} m")
        times = np.array([f["t_phys"] for f in frames], dtype=float)
        x, v = run.positions(times), run.velocities(times)
        for row, f in enumerate(frames):
            for b in f["bodies"]:
                col = next(tb["index"] for tb in track.data["bodies"][key]
                           if tb["name"] == b["name"])
                max_dx = max(max_dx, abs(float(b["x"]) - float(x[row, col])))
                max_dv = max(max_dv, abs(float(b["v"]) - float(v[row, col])))
                n += 1
        core_times = [e.time for e in run.events]
        track_times = [float(e["time"]) for e in record["events"]]
        if len(core_times) != len(track_times) or any(
                abs(a - b) > 1e-12 for a, b in zip(core_times, track_times, strict=False)):
            problems.append(f"run {key}: collision times differ from the core's")
    if max_dx > POSITION_TOL_M:
        problems.append(f"track positions differ from the core's by {max_dx:.3g} m "
                        f"(allowed {POSITION_TOL_M:g} m)")
    problems.extend(check_markers(track))
    return PhysicsCheck(max_dx, max_dv, n, problems)


def _plot_pixel(plot: dict[str, Any], x: float, y: float) -> tuple[float, float]:
    """Where the plot's recorded axes put ``(x, y)``, in pixels (y down)."""
    if plot["x_log"]:
        u = (math.log10(x) - math.log10(plot["x_min"])) / (
            math.log10(plot["x_max"]) - math.log10(plot["x_min"]))
    else:
        u = (x - plot["x_min"]) / (plot["x_max"] - plot["x_min"])
    v = (y - plot["y_min"]) / (plot["y_max"] - plot["y_min"])
    return (float(plot["origin_px"][0]) + u * float(plot["size_px"][0]),
            float(plot["origin_px"][1]) - v * float(plot["size_px"][1]))


def check_markers(track: Track) -> list[str]:
    """Check 3 of the module docstring: one message per marker that is off its curve."""
    problems = []
    for key, plot in track.data.get("plots", {}).items():
        f = PLOT_FUNCTIONS.get(plot["function"])
        if f is None:
            problems.append(f"marker {key}: its plot shows {plot['function']!r}, not a function "
                            f"verify knows ({', '.join(sorted(PLOT_FUNCTIONS))})")
            continue
        worst_y = worst_px = 0.0
        for frame in track.data["frames"]:
            for m in frame["markers"]:
                if m["marker"] != key:
                    continue
                x, y = float(m["x"]), float(m["y"])
                core_y = f(x)
                worst_y = max(worst_y, abs(y - core_y) / max(abs(core_y), 1e-300))
                px, py = _plot_pixel(plot, x, y)
                worst_px = max(worst_px, math.hypot(px - float(m["px"]), py - float(m["py"])))
        if worst_y > MARKER_RTOL:
            problems.append(f"marker {key}: y differs from {plot['function']} by {worst_y:.3g} "
                            f"(relative; allowed {MARKER_RTOL:g})")
        if worst_px > MARKER_PX:
            problems.append(f"marker {key}: drawn {worst_px:.3g} px from where its axes put it")
    return problems
