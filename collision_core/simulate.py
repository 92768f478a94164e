"""Event-driven simulation of many bodies on a line: exact collision times, never a time step.

Bodies ``0 .. N-1`` are given in increasing ``x``; only neighbours can touch. Between collisions
every body moves in closed form (uniformly, or under a uniform gravity ``g`` along ``-x``), the
next collision of each neighbour pair is a closed-form root (:mod:`collision_core._roots`), and
the earliest one is resolved with the centre-of-mass form of the collision law,
``v = (1 + e) v_cm - e u`` (see ``PHYSICS_NOTES.md``). The result, a :class:`Run`, answers
positions and velocities at any times exactly (:meth:`Run.positions`), vectorised over times.

Rules that make every run well defined and finite (the details are on :func:`simulate`):

- *Contact*: neighbours whose gap is within 8 ulp of the largest ``|x| + radius`` at the start
  touch (``0.1 + 0.2`` and ``0.3`` are the same place).
- *Contacts at one instant* (bodies that start touching, Newton's cradle, balls dropped
  together onto a floor) are resolved one pair at a time, always the approaching touching pair
  of lowest index first, until no touching pair approaches. This sequential rule gives the
  textbook answers: one ball into a cradle of equal balls sends one ball out; a light ball
  falling on a heavy one onto a floor (elastic, point-like) rises to ``((3M - m)/(M + m))**2 h``.
- *Coming to rest* (infinitely many collisions in finite time): under gravity a body landing
  on a still support (a floor, or a body resting on one) too slowly to leave it again stays on
  it, and the infinitely many smaller bounces it skips are summed in closed form
  (``2 w/(g (1 - e))`` after a rebound at ``w``), so a bouncing ball ends exactly at
  ``t0 (1 + e)/(1 - e)``; bodies that would part slower than ``rest_speed`` after an inelastic
  collision stick together (:mod:`collision_core._stick`), which ends inelastic collapse, and
  so do contacts that keep cycling at one instant.
- *Bounded work*: more than ``max_events`` collisions raise :class:`MaxEventsExceeded`.
"""

from __future__ import annotations

import math
import sys
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field, fields
from fractions import Fraction
from functools import cached_property, partial
from itertools import pairwise, repeat

import numpy as np
import numpy.typing as npt

from ._engine import (
    ContactBeyondFloatRange,
    LoopState,
    MaxEventsExceeded,
    run_free,
    run_gravity,
)
from ._trajectory import Trajectory, build_trajectory
from ._validate import (
    FloatArray,
    check_count,
    check_mass,
    check_nonnegative,
    check_positive,
    check_restitution,
    check_velocity,
)
from .two_body import _weights

__all__ = [
    "DEFAULT_MAX_EVENTS",
    "REST_SPEED_FRACTION",
    "Body",
    "ContactBeyondFloatRange",
    "Event",
    "MaxEventsExceeded",
    "Run",
    "simulate",
]

DEFAULT_MAX_EVENTS = 100_000
"""Default bound on the number of collisions of one run."""

REST_SPEED_FRACTION = 1e-9
"""Default ``rest_speed`` as a fraction of the run's speed scale (see :func:`simulate`)."""

_TOUCH_ULPS = 4.0 * sys.float_info.epsilon  # a gap within this times the positions is contact
_INF = math.inf
_REAL = (int, float, Fraction, np.integer, np.floating)


def _check_real_scalar(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, _REAL):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    return float(value)


def _check_position(name: str, x: float) -> None:
    # _validate has no check for a finite coordinate of any sign; the message follows its style.
    if not (-_INF < x < _INF):
        raise ValueError(f"{name} must be finite (a position in m), got {x!r}")


@dataclass(frozen=True)
class Body:
    """A body on the line, checked on creation.

    Parameters
    ----------
    mass : float
        kg, ``> 0``; ``math.inf`` makes a fixed wall or floor, which never moves (so its ``v``
        must be 0).
    x : float
        Position of its centre, m, finite.
    v : float
        Velocity, m/s, finite.
    radius : float
        Half its length along the line, m, ``>= 0`` (0: a point body).
    name : str
        A label for messages and scenes.
    """

    mass: float
    x: float
    v: float
    radius: float = 0.0
    name: str = ""

    def __post_init__(self) -> None:
        for attr in ("mass", "x", "v", "radius"):
            object.__setattr__(self, attr, _check_real_scalar(attr, getattr(self, attr)))
        check_mass("mass", self.mass)
        _check_position("x", self.x)
        check_velocity("v", self.v)
        check_nonnegative("radius", self.radius, what="a radius in m")
        if not isinstance(self.name, str):
            raise TypeError(f"name must be a str, got {type(self.name).__name__} {self.name!r}")
        if self.mass == _INF and self.v != 0.0:
            raise ValueError(
                f"v must be 0 for a body of infinite mass (a fixed wall or floor never moves), "
                f"got {self.v!r}; give it a finite mass to let it move"
            )

    @property
    def fixed(self) -> bool:
        """Whether this is a fixed wall or floor (infinite mass)."""
        return self.mass == _INF


@dataclass(frozen=True, slots=True)
class Event:
    """One collision: at ``time`` (s) bodies ``i`` and ``j = i + 1`` go from velocities
    ``u_i, u_j`` to ``v_i, v_j`` (m/s). ``v`` is what the run does after the rules of
    :func:`simulate` (a body coming to rest gets ``v = 0``; a cluster that sticks is a chain of
    such events)."""

    time: float
    i: int
    j: int
    u_i: float
    u_j: float
    v_i: float
    v_j: float


# The slots of Event in field order, set directly as a frozen dataclass's __init__ does (but
# with no Python-level call per field and per event).
_EVENT_SETTERS = tuple(vars(Event)[f.name].__set__ for f in fields(Event))


def _engine_events(columns: Sequence[npt.NDArray[np.generic]]) -> tuple[Event, ...]:
    """Events from the engine's records: one array per field of :class:`Event`, in field order.

    A run has up to ``max_events`` collisions. ``Event(...)`` costs ~1 us each, setting the
    slots column by column in C-level ``map`` calls ~0.5 us (measured on the clacks run with
    the garbage collector off; with it on, its passes over the new objects add ~1.5 us either
    way). The values are the engine's own floats and ints, converted by ``tolist`` as before.
    Only one column is a list at a time: the collector traverses every live list at each pass.
    """
    events = tuple(map(Event.__new__, repeat(Event, len(columns[0]))))
    for set_field, column in zip(_EVENT_SETTERS, columns, strict=True):
        deque(map(set_field, events, column.tolist()), maxlen=0)
    return events


@dataclass(frozen=True, eq=False)
class Run:
    """The outcome of :func:`simulate`: every collision, and the motion at any time.

    Attributes
    ----------
    bodies : tuple of Body
        The bodies as given (their start state).
    restitution : tuple of float
        ``e`` of each neighbour pair ``(k, k + 1)``, in pair order (``len(bodies) - 1``).
    gravity : float
        ``g``, m/s^2, along ``-x``.
    t_end : float or None
        The stop time asked for.
    t_final : float
        ``t_end`` when given; otherwise the time after which no collision happens any more
        (the last collision, or the closed-form end of a summed bounce sequence, or 0). From
        then on every body moves freely (or rests) forever, so :meth:`positions` extends
        exactly to any later time.
    n_events : int
        How many collisions there were (``len(events)`` without building them).
    """

    bodies: tuple[Body, ...]
    restitution: tuple[float, ...]
    gravity: float
    t_end: float | None
    t_final: float
    n_events: int
    _build: Callable[[], Trajectory] = field(repr=False)

    @cached_property
    def _trajectory(self) -> Trajectory:
        # Built on first use: simulate's cost is the event loop alone (the clacks benchmark),
        # and a run that is only counted never pays for its trajectories.
        return self._build()

    @cached_property
    def events(self) -> tuple[Event, ...]:
        """Every collision in time order (built on first access: long runs have many)."""
        tr = self._trajectory
        return _engine_events((tr.event_t, tr.event_pair, tr.event_pair + 1, tr.event_u_i,
                               tr.event_u_j, tr.event_v_i, tr.event_v_j))

    @property
    def event_times(self) -> FloatArray:
        """The collision times, s, as a read-only array."""
        view = self._trajectory.event_t.view()
        view.flags.writeable = False
        return view

    def _times(self, times: npt.ArrayLike) -> FloatArray:
        array = np.atleast_1d(np.asarray(times, dtype=np.float64))
        if array.ndim != 1:
            raise ValueError(f"times must be a 1-D array of times in s, got shape {array.shape}")
        bad = ~(array >= 0.0) | ~(array < _INF)
        if self.t_end is not None:
            bad |= array > self.t_final
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            allowed = (
                f"in [0, t_final={self.t_final!r}] (the run stopped at t_end; later is unknown)"
                if self.t_end is not None
                else "finite and >= 0 (any later time is exact: no collision follows t_final)"
            )
            raise ValueError(f"times must be {allowed}, got {array[k]!r} at index {k}")
        return array

    def positions(self, times: npt.ArrayLike) -> FloatArray:
        """Positions of the body centres (m) at ``times`` (s): shape ``(len(times), N)``.

        Exact piecewise closed form, vectorised over times (a search per body, no loop over
        times). ``times`` must be ``>= 0``, and ``<= t_final`` when the run had a ``t_end``.
        """
        return self._trajectory.sample(self._times(times))[0]

    def velocities(self, times: npt.ArrayLike) -> FloatArray:
        """Velocities (m/s) at ``times`` (s), shape ``(len(times), N)``; at a collision instant
        the velocity after it. Same rules as :meth:`positions`."""
        return self._trajectory.sample(self._times(times))[1]


def _pair_restitution(restitution: object, bodies: Sequence[Body]) -> list[float]:
    n_pairs = len(bodies) - 1
    if not isinstance(restitution, Mapping):
        e = _check_real_scalar("restitution", restitution)
        check_restitution("restitution", e)
        return [e] * n_pairs
    values: dict[int, float] = {}
    for key, value in restitution.items():
        if not (
            isinstance(key, tuple) and len(key) == 2
            and all(isinstance(k, int) and not isinstance(k, bool) for k in key)
            and 0 <= key[0] < n_pairs and key[1] == key[0] + 1
        ):
            raise ValueError(
                f"restitution keys must be neighbour pairs (i, i + 1) with 0 <= i < {n_pairs} "
                f"(only neighbours collide on a line), got {key!r}"
            )
        name = f"restitution[{key!r}]"
        e = _check_real_scalar(name, value)
        check_restitution(name, e)
        values[key[0]] = e
    missing = [(k, k + 1) for k in range(n_pairs) if k not in values]
    if missing:
        raise ValueError(
            f"restitution must give e for every neighbour pair, missing {missing}; "
            "pass a number to use one e for all pairs"
        )
    return [values[k] for k in range(n_pairs)]


def _check_bodies(bodies: object) -> tuple[Body, ...]:
    if not isinstance(bodies, Sequence) or isinstance(bodies, str):
        raise TypeError(f"bodies must be a sequence of Body, got {type(bodies).__name__}")
    for k, body in enumerate(bodies):
        if not isinstance(body, Body):
            raise TypeError(f"bodies[{k}] must be a Body, got {type(body).__name__} {body!r}")
    if not bodies:
        raise ValueError("bodies must hold at least one Body, got an empty sequence")
    for k in range(len(bodies) - 1):
        a, b = bodies[k], bodies[k + 1]
        gap = (b.x - b.radius) - (a.x + a.radius)
        if gap < -_TOUCH_ULPS * (abs(a.x) + abs(b.x) + a.radius + b.radius):
            raise ValueError(
                f"bodies must be in increasing x without overlap (x[k+1] - radius[k+1] >= "
                f"x[k] + radius[k]), but bodies[{k}] {a.name!r} (x={a.x!r}, radius={a.radius!r})"
                f" and bodies[{k + 1}] {b.name!r} (x={b.x!r}, radius={b.radius!r}) "
                f"{'overlap' if b.x >= a.x else 'are out of order'} by {-gap!r} m"
            )
    return tuple(bodies)


def simulate(
    bodies: Sequence[Body],
    *,
    restitution: float | Mapping[tuple[int, int], float] = 1.0,
    gravity: float = 0.0,
    t_end: float | None = None,
    max_events: int = DEFAULT_MAX_EVENTS,
    rest_speed: float | None = None,
) -> Run:
    """Simulate bodies on a line, collision by collision, with exact collision times.

    Parameters
    ----------
    bodies : sequence of Body
        In increasing ``x``; neighbours may touch but not overlap (a gap down to ``-4 ulp`` of
        the two positions is rounding and counts as touching).
    restitution : float or mapping
        ``e`` in [0, 1] for every pair, or ``{(i, i + 1): e}`` for every neighbour pair.
    gravity : float
        ``g >= 0``, m/s^2, along ``-x``: the line is vertical, floors are fixed bodies below.
    t_end : float or None
        Stop time, s, ``>= 0`` (collisions at ``t_end`` are included). ``None``: run until no
        collision can happen any more.
    max_events : int
        Most collisions allowed; one more due raises :class:`MaxEventsExceeded`.
    rest_speed : float or None
        m/s, ``> 0``: below it an inelastic pair stops parting and sticks, and a body landing on
        a still support stays on it (rules 3 and 4 below). ``None``: ``REST_SPEED_FRACTION``
        (1e-9) of the speed scale ``max_k |v_k| + sqrt(2 g (x_max - x_min))``. Separation
        speeds at rounding level (32 ulp of the velocities) count as zero in any case.

    Returns
    -------
    Run
        Events, ``t_final`` and the exact motion.

    Raises
    ------
    ValueError
        For out-of-range parameters, naming the parameter, the value and what is allowed.
    TypeError
        For a parameter of the wrong type (a body that is not a :class:`Body`, a bool mass).
    MaxEventsExceeded
        When more than ``max_events`` collisions are due before the run ends.
    ContactBeyondFloatRange
        Without ``t_end``, when two bodies approach but would touch only after the largest
        float time (rule 7).

    Notes
    -----
    The rules, in the order the event loop applies them:

    1. *Contact.* Neighbours touch when their gap is at most ``8 ulp`` of the largest
       ``|x| + radius`` at the start (rounding of the positions); a touching pair that
       approaches collides at once.
    2. *One instant.* Collisions due at the same time are resolved one at a time, the pair of
       lowest index first, each with the velocities the previous ones left, until no touching
       pair approaches (Newton's cradle: one ball in, one ball out; ``k`` in, ``k`` out).
    3. *Resting* (``g > 0``). A body landing on a still support (a fixed body, or a body at
       rest on one) stays on it, put exactly in contact, when its rebound speed ``e s`` is at
       most ``rest_speed`` (on a fixed body) or its landing speed ``s`` is (on a resting body:
       a harder impact still goes down the stack, collision by collision). The bounces it
       skips, lower than ``rest_speed**2/(2 g)``, last ``2 e s/(g (1 - e))`` in all (a
       geometric series, exact for a fixed floor), and ``t_final`` includes them; the body is
       shown at rest during them.
    4. *Sticking.* When the bodies of an inelastic collision (``e < 1``) would part slower
       than ``rest_speed`` (or an elastic rebound rounds to no separation at all), they stick:
       they and every touching neighbour that closes in so slowly that its own rebound would be
       slower than ``rest_speed`` (with ``e = 0``: any neighbour that closes in) move on
       together at their centre-of-mass velocity, which is 0 if a fixed body is among them
       (under gravity the members then resting on a still body rest on it). Forming the
       cluster ``a .. b`` is recorded as collisions of the pairs ``(a, a+1) .. (b-1, b)`` at
       one instant, each leaving both bodies at the cluster velocity (momentum is kept by the
       chain, not by each link). This is what ends inelastic collapse, where the gaps shrink to
       nothing in finite time while the bodies keep colliding.
    5. *Cycles at one instant.* Contacts resolved one at a time can cycle for ever at one
       instant (a light ball squeezed between a floor and a heavy ball loses only ``~m/M`` of
       the speed per cycle). When an inelastic pair collides more than ``INSTANT_REPEATS``
       (64) times at one instant, the touching run of pairs that collided at that instant
       sticks as in rule 4: the limit the cycle converges to. Elastic cycles at one instant
       always end by themselves and are never cut (the clacks with no gaps still count 314).
    6. *Bounded.* The ``max_events + 1``-th collision due raises, with ``t_end`` or without.
    7. *Beyond the float range.* Two bodies closing so slowly, or from so far, that they would
       touch after the largest float time (``1 m`` apart at ``2e-313 m/s``: ``4.5e312 s``)
       never touch at any time a float can name. With ``t_end`` that is exact and the run
       goes on; without it the run cannot reach "no collision any more" and raises
       :class:`ContactBeyondFloatRange` naming the bodies.

    Precision. Positions are absolute float64 coordinates, so after a time ``t`` a body's
    position is known to about ``eps (|x| + |v| t)`` (``eps = 2^-52``): a run whose bodies
    travel far compared with their gaps keeps the order of events but not gaps smaller than
    that; contact times are floats of relative resolution ``eps`` too. Both are the rounding
    of the coordinates, not an accumulated drift (the motion between collisions is exact).

    Between collisions the motion is exact; :meth:`Run.velocities` at a collision instant
    gives the velocities after it (after the last one at that instant).
    """
    chain = _check_bodies(bodies)
    e = _pair_restitution(restitution, chain)
    g = _check_real_scalar("gravity", gravity)
    check_nonnegative("gravity", g, what="an acceleration in m/s^2 along -x")
    if t_end is not None:
        t_end = _check_real_scalar("t_end", t_end)
        check_nonnegative("t_end", t_end, what="a time in s; None runs until nothing collides")
    check_count("max_events", max_events, minimum=0)
    x = [b.x for b in chain]
    v = [b.v for b in chain]
    mass = [b.mass for b in chain]
    if rest_speed is None:
        scale = max(abs(vk) for vk in v) + math.sqrt(2.0 * g * (max(x) - min(x)))
        rest = REST_SPEED_FRACTION * scale
    else:
        rest = _check_real_scalar("rest_speed", rest_speed)
        check_positive("rest_speed", rest, what="a speed in m/s")

    reach: list[float] = []
    w_left: list[float] = []
    w_right: list[float] = []
    for a, b in pairwise(chain):
        reach.append(a.radius + b.radius)
        # collide's own weights (1 and 0 beside a fixed body), so the loop's law is its bits.
        w_a, w_b = _weights("float", a.mass, b.mass)
        w_left.append(w_a)
        w_right.append(w_b)
    tol = 2.0 * _TOUCH_ULPS * max(abs(b.x) + b.radius for b in chain)
    h_free = [0.0 if b.fixed else 0.5 * g for b in chain]
    h0 = list(h_free)
    for k in range(1, len(chain)):
        # A body that starts at rest touching a still support rests on it.
        if (h0[k] and v[k] == 0.0 and h0[k - 1] == 0.0
                and x[k] - x[k - 1] - reach[k - 1] <= tol):
            h0[k] = 0.0
    state = LoopState.start(x, v, mass, h0, h_free, reach, w_left, w_right, e, tol=tol,
                            rest_speed=rest)
    if g == 0.0:
        raw = run_free(state, t_end=t_end, max_events=max_events)
    else:
        raw = run_gravity(state, g=g, t_end=t_end, max_events=max_events)
    if raw.beyond is not None:
        pair, gap, closing, t_at = raw.beyond
        raise ContactBeyondFloatRange(pair, (chain[pair].name, chain[pair + 1].name), gap,
                                      closing, t_at)
    if t_end is not None:
        t_final = t_end
    else:
        t_final = max(raw.times[-1] if raw.times else 0.0, raw.rest_time)
    return Run(bodies=chain, restitution=tuple(e), gravity=g, t_end=t_end, t_final=t_final,
               n_events=len(raw.times), _build=partial(build_trajectory, raw, x, v, h0, h_free))
