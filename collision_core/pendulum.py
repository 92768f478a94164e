r"""A block hanging from strings that a dart sticks in: the ballistic pendulum (module, section 11).

The module's block "freely suspended from a string" swings up after the dart sticks in it.
Momentum is conserved in the sticking (:func:`perfectly_inelastic`: ``V = m v/(m + M)``);
during the swing only gravity does work (the string pulls at right angles to the motion), so
mechanical energy is conserved and the pair rises to

.. math::

    H = \frac{V^2}{2g},\qquad\text{so}\qquad v = \frac{m + M}{m}\sqrt{2 g H}

(:func:`swing_height`, :func:`ballistic_speed`), whatever the length of the string.

The motion along the arc
------------------------
The block hangs from two parallel strings of length ``L`` (a bifilar suspension, as in the
laboratory's ballistic pendulum), so it swings without turning: every point of it, its centre
and the dart stuck in it, moves on a circle of radius ``L``. The angle ``theta`` of the strings
obeys the pendulum equation ``theta'' = -(g/L) sin(theta)``, leaving the bottom at
``theta'(0) = V/L``. Its exact solution at any amplitude is a Jacobi elliptic function
(``omega0 = sqrt(g/L)``, ``u = omega0 t``, parameter ``m = k^2``):

.. math::

    \sin\frac{\theta}{2} = k\,\mathrm{sn}(u \mid k^2),\qquad
    k = \sin\frac{\theta_{max}}{2} = \frac{|V|}{2\sqrt{g L}},\qquad
    \cos\frac{\theta}{2} = \mathrm{dn}(u \mid k^2),

so the horizontal displacement and the height above the bottom are

.. math::

    X = L\sin\theta = 2 L k\,\mathrm{sn}\,\mathrm{dn},\qquad
    Y = L(1 - \cos\theta) = 2 L k^2\,\mathrm{sn}^2 = H\,\mathrm{sn}^2,

with velocities ``X' = V cn (1 - 2 k^2 sn^2)`` and ``Y' = 2 H omega0 sn cn dn``. The apex is
reached at a quarter period, ``t_apex = K(k^2)/omega0`` (``K`` the complete elliptic integral of
the first kind), where ``sn = 1``: ``Y = H`` exactly as energy says, and the angle is
``theta_max = 2 arcsin(k) = arccos(1 - H/L)``, computed, never assumed small. The period is
``4 K(k^2)/omega0``, longer than the small-swing ``2 pi sqrt(L/g)`` (by 3.0 % at 39 degrees).

The amplitude must be at most 90 degrees (``H <= L``, ``|V| <= sqrt(2 g L)``): above the pivot's
height a string would go slack and the block would leave the circle.

Numerics: ``sn, cn, dn`` and ``K`` come from :func:`scipy.special.ellipj` and
:func:`scipy.special.ellipk` (the AGM method), imported on first use, so ``import
collision_core`` does not import SciPy. ``H`` and ``theta_max`` are closed forms of ``V``, ``g``,
``L`` alone. The error bounds are on :class:`Swing`.

:func:`swing_run` makes the swing a run the lessons' kit can sample, like :class:`Run`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ._validate import FloatArray, check_positive, check_velocity
from .simulate import Body, Event
from .two_body import perfectly_inelastic

__all__ = [
    "Swing",
    "SwingRun",
    "ballistic_speed",
    "swing",
    "swing_height",
    "swing_run",
]

_TOUCH_ULPS = 8.0 * 2.0**-53  # a gap within this times |x| + radius is contact (as simulate)


def _real(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise TypeError(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    return float(value)


def swing_height(speed: float, gravity: float) -> float:
    """How high a pendulum leaving the bottom at ``speed`` (m/s) rises: ``H = V^2/(2 g)``, m.

    Energy alone: the string does no work, so ``(1/2) V^2 = g H`` for any length of string
    (the rise must stay below the pivot's height, which :func:`swing` checks).
    """
    v = _real("speed", speed)
    g = _real("gravity", gravity)
    check_velocity("speed", v)
    check_positive("gravity", g, what="an acceleration in m/s^2")
    return v * v / (2.0 * g)


def ballistic_speed(m: float, M: float, height: float, gravity: float) -> float:
    """The dart's speed from the height its block swings up to: ``v = ((m + M)/m) sqrt(2 g H)``.

    The ballistic pendulum read backwards: the swing gives ``V = sqrt(2 g H)`` (energy), the
    sticking ``m v = (m + M) V`` (momentum). ``m`` the dart and ``M`` the block, kg.
    """
    values = [_real(n, x) for n, x in (("m", m), ("M", M), ("height", height),
                                       ("gravity", gravity))]
    m, M, height, gravity = values
    check_positive("m", m, what="the dart's mass in kg")
    check_positive("M", M, what="the block's mass in kg")
    if not (0.0 <= height < math.inf):
        raise ValueError(f"height must be finite and >= 0 (the rise of the swing in m), "
                         f"got {height!r}")
    check_positive("gravity", gravity, what="an acceleration in m/s^2")
    return (m + M) / m * math.sqrt(2.0 * gravity * height)


@dataclass(frozen=True)
class Swing:
    r"""A pendulum of length ``L`` leaving the bottom at ``V``: its exact motion at any amplitude.

    Made by :func:`swing`. Time ``t`` (s) counts from the bottom; the methods are vectorised
    over ``t >= 0`` (any shape) and are periodic in it. The sign of ``speed`` is the direction
    of the swing (positive along +x).

    Attributes
    ----------
    speed, length, gravity : float
        ``V`` (m/s), ``L`` (m), ``g`` (m/s^2).
    height : float
        ``H = V^2/(2 g)``, m: the apex's height above the bottom.
    amplitude : float
        ``theta_max = 2 arcsin(k) = arccos(1 - H/L)``, rad.
    modulus : float
        ``k = |V|/(2 sqrt(g L)) = sin(theta_max/2)``.
    angular_frequency : float
        ``omega0 = sqrt(g/L)``, rad/s.
    t_apex : float
        ``K(k^2)/omega0``, s: the time to the apex (a quarter of the period).
    period : float
        ``4 K(k^2)/omega0``, s.

    Notes
    -----
    *Error bounds* (``u = 2**-53``; tests/core/test_pendulum.py against a 40-digit mpmath
    evaluation of the same formulas at the float inputs, over amplitudes up to 90 degrees and
    times up to two periods; the worst seen in brackets): ``height``, ``amplitude`` and
    ``modulus`` within ``4 u`` relative; ``t_apex`` and ``period`` within ``8 u`` relative;
    :meth:`displacement` and :meth:`rise` within ``16 u (1 + omega0 t)`` of ``L``,
    :meth:`velocity` within ``16 u (1 + omega0 t)`` of ``|V|`` and :meth:`angle` within
    ``16 u (1 + omega0 t)`` rad (10.4 u (1 + omega0 t)): the elliptic functions' error grows
    with their argument ``omega0 t`` (75 u at two periods of a 90-degree swing, 15 u in the
    first quarter). Energy ``(X'^2 + Y'^2)/2 + g Y`` stays within ``64 u (1 + omega0 t)`` of
    ``V^2/2``, relative.
    """

    speed: float
    length: float
    gravity: float
    height: float = field(init=False)
    amplitude: float = field(init=False)
    modulus: float = field(init=False)
    angular_frequency: float = field(init=False)
    t_apex: float = field(init=False)
    period: float = field(init=False)

    def __post_init__(self) -> None:
        for name in ("speed", "length", "gravity"):
            object.__setattr__(self, name, _real(name, getattr(self, name)))
        v, length, g = self.speed, self.length, self.gravity
        check_velocity("speed", v)
        check_positive("length", length, what="the string's length in m")
        check_positive("gravity", g, what="an acceleration in m/s^2")
        top = math.sqrt(2.0 * g * length)
        if abs(v) > top:
            raise ValueError(
                f"speed must be at most sqrt(2 g length) = {top!r} m/s in size for the strings "
                f"to stay taut (the block would rise above the pivots' height, "
                f"{length!r} m, and leave the circle), got {v!r}"
            )
        k = min(abs(v) / (2.0 * math.sqrt(g * length)), math.sqrt(0.5))
        omega0 = math.sqrt(g / length)
        quarter = _complete_k(k * k)
        values = {
            "height": v * v / (2.0 * g),
            "amplitude": 2.0 * math.asin(k),
            "modulus": k,
            "angular_frequency": omega0,
            "t_apex": quarter / omega0,
            "period": 4.0 * quarter / omega0,
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)

    def _jacobi(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        times = np.asarray(t, dtype=np.float64)
        bad = ~((times >= 0.0) & (times < math.inf))
        if np.any(bad):
            first = times[np.unravel_index(int(np.flatnonzero(bad)[0]), bad.shape)]
            raise ValueError(f"t must be a time in s, finite and >= 0 (since the bottom), got "
                             f"{float(first)!r}")
        from scipy.special import ellipj  # on first use: the core imports no SciPy

        sn, cn, dn, _ = ellipj(self.angular_frequency * times, self.modulus**2)
        return (np.asarray(sn, dtype=np.float64), np.asarray(cn, dtype=np.float64),
                np.asarray(dn, dtype=np.float64))

    def _sign(self) -> float:
        return -1.0 if self.speed < 0 else 1.0

    def angle(self, t: npt.ArrayLike) -> FloatArray:
        """The strings' angle from the vertical at ``t``, rad: ``2 atan2(k sn, dn)``."""
        sn, _, dn = self._jacobi(t)
        return np.asarray(self._sign() * 2.0 * np.arctan2(self.modulus * sn, dn),
                          dtype=np.float64)

    def displacement(self, t: npt.ArrayLike) -> FloatArray:
        """How far the block has moved sideways from the bottom at ``t``, m:
        ``L sin(theta) = 2 L k sn dn``."""
        sn, _, dn = self._jacobi(t)
        return np.asarray(self._sign() * 2.0 * self.length * self.modulus * sn * dn,
                          dtype=np.float64)

    def rise(self, t: npt.ArrayLike) -> FloatArray:
        """How high the block is above the bottom at ``t``, m: ``H sn^2`` (``H`` at the apex)."""
        sn, _, _ = self._jacobi(t)
        return np.asarray(self.height * sn * sn, dtype=np.float64)

    def velocity(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(sideways, upwards)`` velocity at ``t``, m/s: ``V cn (1 - 2 k^2 sn^2)`` and
        ``2 H omega0 sn cn dn``."""
        sn, cn, dn = self._jacobi(t)
        m = self.modulus**2
        side = self.speed * cn * (1.0 - 2.0 * m * sn * sn)
        up = 2.0 * self.height * self.angular_frequency * sn * cn * dn
        return np.asarray(side, dtype=np.float64), np.asarray(up, dtype=np.float64)


def _complete_k(m: float) -> float:
    """``K(m)``, the complete elliptic integral of the first kind (``pi/2`` at ``m = 0``)."""
    if m == 0.0:
        return math.pi / 2
    from scipy.special import ellipk  # on first use

    return float(ellipk(m))


def swing(speed: float, *, length: float, gravity: float) -> Swing:
    """The exact swing of a pendulum of length ``length`` (m) leaving the bottom at ``speed``
    (m/s) under ``gravity`` (m/s^2): see :class:`Swing` and the module docstring.

    Raises
    ------
    ValueError
        A bad input, naming it; a ``speed`` that would lift the block above the pivots
        (``|V| > sqrt(2 g L)``: the strings would go slack).
    """
    return Swing(speed, length, gravity)


def _times(times: npt.ArrayLike, t_end: float | None) -> FloatArray:
    array = np.atleast_1d(np.asarray(times, dtype=np.float64))
    if array.ndim != 1:
        raise ValueError(f"times must be a 1-D array of times in s, got shape {array.shape}")
    bad = ~(array >= 0.0) | ~(array < math.inf)
    if t_end is not None:
        bad |= array > t_end
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        allowed = (f"in [0, t_end={t_end!r}] (the run stopped at t_end)" if t_end is not None
                   else "finite and >= 0")
        raise ValueError(f"times must be {allowed}, got {float(array[k])!r} at index {k}")
    return array


@dataclass(frozen=True, eq=False)
class SwingRun:
    """A dart that has just stuck in a hanging block, and the pair's swing: a run for a scene.

    The same interface as :class:`Run` (``bodies``, ``restitution``, ``gravity``, ``t_end``,
    ``t_final``, ``n_events``, ``events``, ``event_times``, :meth:`positions`,
    :meth:`velocities`), so that the lessons' kit advances through it and the frame track
    records it as it does a simulated run. At ``t = 0`` the two bodies touch at the bottom of
    the swing and stick (one event, ``e = 0``: both leave at ``V``, :func:`perfectly_inelastic`);
    then they swing together. A body's coordinate is the horizontal position of its centre
    (m): ``x(0) + L sin(theta(t))``; :meth:`rises` gives the height above the bottom, the same
    for both (the block does not turn), which a scene draws from the coordinate as the point of
    the circle of radius ``length`` below the body's pivot.

    Attributes
    ----------
    swing : Swing
        The pendulum's exact motion (speed ``V``).
    length : float
        The strings' length ``L``, m.
    """

    bodies: tuple[Body, ...]
    restitution: tuple[float, ...]
    gravity: float
    t_end: float | None
    t_final: float
    n_events: int
    swing: Swing
    length: float
    events: tuple[Event, ...]

    @property
    def event_times(self) -> FloatArray:
        """The collision times, s (the sticking, at 0), as a read-only array."""
        out = np.array([e.time for e in self.events], dtype=np.float64)
        out.flags.writeable = False
        return out

    def positions(self, times: npt.ArrayLike) -> FloatArray:
        """Horizontal positions of the centres (m) at ``times`` (s): ``(len(times), 2)``."""
        t = _times(times, self.t_end)
        sideways = self.swing.displacement(t)
        return np.stack([b.x + sideways for b in self.bodies], axis=1)

    def velocities(self, times: npt.ArrayLike) -> FloatArray:
        """Horizontal velocities (m/s) at ``times``, ``(len(times), 2)``; at ``t = 0`` the
        velocity after the sticking."""
        t = _times(times, self.t_end)
        side, _ = self.swing.velocity(t)
        return np.stack([side, side], axis=1)

    def rises(self, times: npt.ArrayLike) -> FloatArray:
        """Height of both bodies above the bottom of the swing (m) at ``times``."""
        return self.swing.rise(_times(times, self.t_end))


def swing_run(bodies: Sequence[Body], *, length: float, gravity: float,
              t_end: float | None = None) -> SwingRun:
    """The swing of two touching bodies that stick together at ``t = 0`` at the bottom of a
    pendulum of length ``length`` (m) under ``gravity`` (m/s^2): see :class:`SwingRun`.

    ``bodies`` are the dart and the block as they touch, in increasing ``x``, finite masses,
    the first approaching the second (``v1 > v2``; the block hangs at rest, ``v2 = 0``, in the
    module's example). ``t_end`` (s), when given, is the last time the run answers.

    Raises
    ------
    ValueError
        A bad input, naming it: bodies that do not touch or do not approach, a speed after
        the sticking that would lift the pair above the pivots.
    """
    if not isinstance(bodies, Sequence) or len(bodies) != 2 or \
            not all(isinstance(b, Body) for b in bodies):
        raise TypeError(f"bodies must be two Body objects (the dart and the block), got "
                        f"{bodies!r}")
    first, second = bodies
    for k, b in enumerate(bodies):
        if b.fixed:
            raise ValueError(f"bodies[{k}] {b.name!r} must have a finite mass (a body that "
                             "swings), got inf")
    gap = (second.x - second.radius) - (first.x + first.radius)
    scale = abs(first.x) + abs(second.x) + first.radius + second.radius
    if abs(gap) > _TOUCH_ULPS * scale:
        raise ValueError(f"bodies must touch at t = 0 (the dart sticks in the block there), but "
                         f"{first.name!r} and {second.name!r} are {gap!r} m apart")
    if not first.v > second.v:
        raise ValueError(f"bodies[0].v must be greater than bodies[1].v (the dart must move into "
                         f"the block), got {first.v!r} and {second.v!r}")
    length = _real("length", length)
    gravity = _real("gravity", gravity)
    if t_end is not None:
        t_end = _real("t_end", t_end)
        if not (0.0 <= t_end < math.inf):
            raise ValueError(f"t_end must be finite and >= 0 (a time in s), got {t_end!r}")
    common = float(perfectly_inelastic(first.mass, second.mass, first.v, second.v))
    motion = swing(common, length=length, gravity=gravity)
    event = Event(0.0, 0, 1, first.v, second.v, common, common)
    return SwingRun(bodies=(first, second), restitution=(0.0,), gravity=gravity, t_end=t_end,
                    t_final=0.0 if t_end is None else t_end, n_events=1, swing=motion,
                    length=length, events=(event,))
