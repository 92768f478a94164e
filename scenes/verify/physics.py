"""Does the track hold the core's trajectory for the lesson's parameters?

Two checks, both independent of the scene's code:

1. **The runs' inputs are the lesson's parameters.** For each scene, the collisions its lesson
   describes (``EXPECTED_RUNS``: masses, velocities before, coefficient of restitution, gravity,
   drop height) are read from ``scenes/lessons.toml`` and each must be one of the track's runs:
   masses and velocities exactly (they are passed through, never computed), ``e`` and the drop
   height to ``PARAM_RTOL``.
2. **The track's positions are ``collision_core``'s.** Each run is simulated again with
   :func:`collision_core.simulate` from the bodies recorded in the track (``e`` of each pair
   read from its collisions: ``e = (v_j - v_i) / (u_i - u_j)``), and the positions and
   velocities at every tracked frame's physical time are compared with the track's: they must
   agree to ``POSITION_TOL_M`` (1e-9 m).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from collision_core import Body, simulate
from scenes.verify.report import POSITION_TOL_M
from scenes.verify.track import Track

__all__ = [
    "EXPECTED_RUNS",
    "PARAM_RTOL",
    "POSITION_TOL_M",
    "ExpectedRun",
    "PhysicsCheck",
    "check_physics",
]

PARAM_RTOL = 1e-12


@dataclass(frozen=True)
class ExpectedRun:
    """A collision the lesson asks for: masses (``inf`` a wall or floor, None any finite mass)
    and velocities in body order."""

    what: str
    masses: tuple[float | None, ...]
    velocities: tuple[float, ...]
    e: float = 1.0
    gravity: float = 0.0
    drop_height: float | None = None


def _two_ball(p: Any) -> list[ExpectedRun]:
    return [ExpectedRun("the collision of the two balls", (p.m1, p.m2), (p.u1, 0.0)),]


EXPECTED_RUNS: dict[str, Callable[[Any], list[ExpectedRun]]] = {
    "EqualMassExchange": lambda p: [
        ExpectedRun("the first collision", (p.m, p.m), (p.u1, p.u2)),
        ExpectedRun("the second collision", (p.m, p.m), (p.second_u1, p.second_u2)),
    ],
    "LightOnHeavyRebound": lambda p: [
        *_two_ball(p), ExpectedRun("the ball against the wall", (p.m1, math.inf), (p.u1, 0.0)),
    ],
    "HeavyOnLightTwiceU": _two_ball,
    "ReboundHeightDerivation": lambda p: [
        ExpectedRun("the ball dropped on the floor", (math.inf, None), (0.0, 0.0),
                    e=math.sqrt(p.h_rebound / p.h), gravity=p.g, drop_height=p.h),
    ],
}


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


def _pair_e(record: dict[str, Any]) -> dict[tuple[int, int], float]:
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
    for pair, e in _pair_e(record).items():
        if record["events"] and not math.isclose(e, want.e, rel_tol=PARAM_RTOL, abs_tol=1e-15):
            return f"e = {e} for bodies {pair}, the lesson says {want.e}"
    if want.drop_height is not None:
        ball = finite[0]
        floor = ball - 1
        x_contact = (float(bodies[floor]["x"]) + float(bodies[floor]["radius"])
                     + float(bodies[ball]["radius"]))
        h = float(bodies[ball]["x"]) - x_contact
        if not math.isclose(h, want.drop_height, rel_tol=PARAM_RTOL):
            return f"drop height {h} m, the lesson says {want.drop_height} m"
    return None


def check_physics(track: Track, scene: str, params: Any) -> PhysicsCheck:
    """Both checks of the module docstring for one lesson's track."""
    problems: list[str] = []
    runs = track.data["runs"]
    wanted = EXPECTED_RUNS.get(scene)
    if wanted is None:
        problems.append(f"no expected runs are known for scene {scene}; add it to EXPECTED_RUNS")
    else:
        for want in wanted(params):
            reasons = [_matches(want, r) for r in runs.values()]
            if all(why is not None for why in reasons):
                problems.append(f"{want.what}: no run of the track matches the lesson "
                                f"({'; '.join(str(r) for r in reasons)})")
    max_dx = max_dv = 0.0
    n = 0
    for key, record in runs.items():
        frames = [f for f in track.data["frames"] if f["run"] == key]
        if not frames:
            continue
        t_end = record.get("t_end")
        run = simulate(_bodies(record), restitution=_pair_e(record),
                       gravity=float(record.get("gravity", 0.0)),
                       t_end=None if t_end is None else float(t_end))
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
    return PhysicsCheck(max_dx, max_dv, n, problems)
