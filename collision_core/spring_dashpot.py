r"""Inside a contact: two bodies pressing on each other through a linear spring and dashpot.

:func:`collide` gives the velocities after a collision; this module opens up the short time in
between (module, section 7: "a useful way to visualise the deformation during collision is in
terms of a compressed spring"). Between the touching surfaces sits a linear spring of stiffness
``k`` (N/m) in parallel with a linear dashpot ``c`` (N s/m): the Kelvin--Voigt model. Body 1 is
behind body 2 (at smaller ``x``) and catches it up, ``u1 > u2``.

The overlap ``x(t) >= 0`` is how far the two surfaces have pushed into each other since they
first touched at ``t = 0``; its rate ``x' = v1 - v2`` starts at the approach speed
``w = u1 - u2``. With the reduced mass ``mu = m1 m2/(m1 + m2)``:

.. math::

    \mu x'' + c x' + k x = 0,\quad x(0) = 0,\ x'(0) = w;\qquad
    \omega_0 = \sqrt{k/\mu},\ \zeta = \frac{c}{2\sqrt{k\mu}},\ \nu = \sqrt{1 - \zeta^2},

.. math::

    x(t) = \frac{w}{\omega_0}\, e^{-\zeta\omega_0 t}\, \frac{\sin(\nu\omega_0 t)}{\nu}
    \quad(\zeta \le 1;\ \text{at } \zeta = 1,\ \sin(\nu\omega_0 t)/\nu \to \omega_0 t).

The force on body 2 is ``F = k x + c x' = -mu x''``. A dashpot cannot pull, so the contact
ends when ``F`` falls to zero, not when the overlap does. With ``phi = atan2(nu, zeta) =
arccos(zeta)`` every quantity is a decaying sine of a phase that falls linearly in time:

.. math::

    \frac{\omega_0 x}{w} = e^{-\zeta\tau}\frac{\sin(\nu\tau)}{\nu},\quad
    \frac{x'}{w} = e^{-\zeta\tau}\frac{\sin(\phi - \nu\tau)}{\nu},\quad
    \frac{F}{\mu\omega_0 w} = e^{-\zeta\tau}\frac{\sin(2\phi - \nu\tau)}{\nu},\qquad
    \tau = \omega_0 t.

So the largest squeeze is at ``nu tau = phi`` and the contact ends at ``nu tau = 2 phi``:

.. math::

    t_c = \frac{2\arccos\zeta}{\omega_0\sqrt{1 - \zeta^2}},\quad
    t_{max} = \frac{t_c}{2},\quad x_{max} = \sqrt{e}\,\frac{w}{\omega_0},\quad
    x'(t_c) = -e\,w,\quad
    e = \exp\!\Big(-\frac{2\zeta\arccos\zeta}{\sqrt{1 - \zeta^2}}\Big).

That ``e`` is not the textbook ``exp(-pi zeta/nu)``, which assumes the contact lasts until
``x = 0``: at ``zeta = 0.5`` it is 0.298, not 0.163 (Schwager and Poeschel, "Coefficient of
restitution and linear-dashpot model revisited", Granular Matter 9, 465 (2007)). It falls from
1 (no dashpot) to ``exp(-2) = 0.135`` at critical damping ``zeta = 1``; a smaller ``e`` needs an
overdamped dashpot, which this module does not model. The surfaces part while still pressed
in, ``x(t_c) = 2 zeta e w/omega0``: the spring still holds ``2 zeta^2 e^2 mu w^2`` then, which a
massless surface gives up to its own dashpot after the bodies have parted, so that in the end
the kinetic energy lost is :func:`kinetic_energy_lost`'s ``mu (1 - e^2) w^2/2``.

The derivation and its checks are in docs/PHYSICS.md ("Inside a contact").
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from fractions import Fraction

import numpy as np
import numpy.typing as npt

from ._validate import (
    HALVE_ABOVE,
    FloatArray,
    check_count,
    check_mass,
    check_positive,
    check_velocity,
    first_index,
)

__all__ = [
    "DEFAULT_MAX_ITERATIONS",
    "DEFAULT_TOL",
    "RESTITUTION_MIN",
    "Contact",
    "contact",
]

RESTITUTION_MIN = math.exp(-2.0)
"""The smallest ``e`` a linear spring and dashpot gives, ``exp(-2)``, at critical damping."""

DEFAULT_TOL = 1e-12
"""Default relative size of the last step of the search for the damping ratio."""

DEFAULT_MAX_ITERATIONS = 60
"""Default bound on the steps of the search for the damping ratio (5 is the most it took)."""

_REAL = (int, float, Fraction, np.integer, np.floating)


def _real_scalar(name: str, value: object) -> float:
    """A single real number as a float; an array (or anything else) is a TypeError."""
    if isinstance(value, bool) or not isinstance(value, _REAL):
        if isinstance(value, np.ndarray | list | tuple):
            raise TypeError(
                f"{name} must be a single number here (a contact is one pair of bodies), "
                f"got an array of shape {np.shape(value)}"
            )
        raise TypeError(f"{name} must be a real number, got {type(value).__name__} {value!r}")
    return float(value)


def _phases(zeta: float) -> tuple[float, float]:
    """``(nu, tau_max)``: ``nu = sqrt(1 - zeta^2)`` and the dimensionless time of the largest
    squeeze, ``omega0 t_max = atan2(nu, zeta)/nu`` (1 at critical damping, its limit).

    ``1 - zeta^2`` is formed as ``(1 - zeta)(1 + zeta)``: exact to an ulp near ``zeta = 1``,
    where ``nu`` is small. ``atan2`` of the computed ``nu`` (not ``acos(zeta)``) keeps the ratio
    a smooth function of ``zeta`` there, since both numerator and denominator use one ``nu``.
    """
    nu = math.sqrt((1.0 - zeta) * (1.0 + zeta))
    if nu == 0.0:
        return 0.0, 1.0
    return nu, math.atan2(nu, zeta) / nu


def _log_restitution(zeta: float) -> float:
    """``-ln e = zeta omega0 t_c = 2 zeta atan2(nu, zeta)/nu``, from 0 (``zeta = 0``) to 2."""
    return 2.0 * zeta * _phases(zeta)[1]


def _log_restitution_slope(zeta: float) -> float:
    """``d(-ln e)/d zeta = 2 (phi - zeta nu)/nu^3 = (y - sin y)/nu^3`` with ``y = 2 phi``.

    Between pi (``zeta = 0``) and 4/3 (``zeta = 1``). ``y - sin y`` cancels for small ``y``
    (near critical damping), where its series is summed instead; the slope only steers the
    search, whose stopping test does not depend on it.
    """
    nu = math.sqrt((1.0 - zeta) * (1.0 + zeta))
    if nu == 0.0:
        return 4.0 / 3.0
    y = 2.0 * math.atan2(nu, zeta)
    if y >= 1.0:
        return (y - math.sin(y)) / nu**3
    # y - sin y = sum_k (-1)^k y^(2k+3)/(2k+3)!; eight terms leave less than y^19/19!.
    term, total = y**3 / 6.0, 0.0
    for n in range(8):
        total += term
        term *= -y * y / ((2 * n + 4) * (2 * n + 5))
    return total / nu**3


def _damping_ratio(e: float, tol: float, max_iterations: int) -> float:
    """The ``zeta`` in [0, 1] whose contact has restitution ``e`` (``RESTITUTION_MIN <= e <= 1``).

    ``-ln e = L(zeta) = 2 zeta arccos(zeta)/sqrt(1 - zeta^2)`` has no closed-form inverse. ``L``
    rises monotonically from 0 to 2 with slope between 4/3 and pi, so Newton's method from
    ``zeta = L/pi`` (exact as ``e -> 1``) converges quadratically; every step is kept inside the
    bracket of the root (a bisection replaces a step that would leave it), so it cannot wander.
    The search stops after a step smaller than ``tol`` times ``zeta``: being quadratic, the
    result is then within rounding of the root.
    """
    if e == 1.0:
        return 0.0
    target = -math.log(e)
    if target >= 2.0:  # e is RESTITUTION_MIN itself (its float, within half an ulp of exp(-2))
        return 1.0
    lo, hi = 0.0, 1.0
    zeta = target / math.pi
    step = math.inf
    for _ in range(max_iterations):
        residual = _log_restitution(zeta) - target
        if residual == 0.0:
            return zeta
        if residual < 0.0:
            lo = zeta
        else:
            hi = zeta
        new = zeta - residual / _log_restitution_slope(zeta)
        if not lo < new < hi:
            new = 0.5 * (lo + hi)
        step, zeta = abs(new - zeta), new
        if step <= tol * zeta or hi - lo <= tol * zeta:
            return zeta
    raise RuntimeError(
        f"the damping ratio for restitution={e!r} was not found in max_iterations="
        f"{max_iterations} steps (the last step was {step / zeta:.3g} of zeta={zeta!r}, "
        f"tol={tol!r}); raise max_iterations or tol"
    )


def _check_restitution(e: float) -> None:
    refused = (
        f"restitution must be in [exp(-2), 1] = [{RESTITUTION_MIN!r}, 1] for a spring and dashpot "
        f"(exp(-2) is the smallest e a linear dashpot gives, at critical damping), got {e!r}"
    )
    if e == 0.0:
        raise ValueError(
            f"{refused}: bodies that stick are held by a latch, which a dashpot is not (it "
            "cannot pull); collide(m1, m2, u1, u2, e=0.0) or perfectly_inelastic(m1, m2, u1, u2) "
            "gives their common velocity"
        )
    if 0.0 < e < RESTITUTION_MIN:
        raise ValueError(
            f"{refused}: a smaller e needs an overdamped dashpot, which this model does not "
            "cover; collide(m1, m2, u1, u2, e) gives the velocities after for any e in [0, 1]"
        )
    if not RESTITUTION_MIN <= e <= 1.0:
        raise ValueError(refused)


def _check_bodies(m1: float, m2: float, u1: float, u2: float, stiffness: float) -> None:
    check_mass("m1", m1, allow_inf=False)
    check_mass("m2", m2, allow_inf=False)
    check_velocity("u1", u1)
    check_velocity("u2", u2)
    if not u1 > u2:
        raise ValueError(
            f"u1 must be > u2 (body 1, behind body 2, must catch it up for them to touch), got "
            f"u1={u1!r}, u2={u2!r}; swap the bodies if body 2 is the one behind"
        )
    check_positive("stiffness", stiffness, what="a spring constant in N/m")


@dataclass(frozen=True)
class Contact:
    r"""Two bodies pressing on each other through a linear spring and dashpot, checked on creation.

    Made by :func:`contact` from a coefficient of restitution; made directly, it takes the
    damping ratio ``zeta = c/(2 sqrt(k mu))`` instead. SI units: kg, m/s, N/m, s, m, N, J.
    Time ``t`` is counted from the first touch; the contact lasts until ``t = duration``. The
    methods are vectorised over ``t`` (any shape; a scalar gives 0-d arrays) and refuse a time
    outside ``[0, duration]``: before and after it the bodies move freely at ``u1, u2`` and
    ``v1, v2``, which the contact does not describe.

    Parameters
    ----------
    m1, m2 : float
        Masses, kg, finite and ``> 0``.
    u1, u2 : float
        Velocities at the first touch, m/s, finite, ``u1 > u2``: body 1 is behind body 2
        (at smaller ``x``) and catches it up.
    stiffness : float
        ``k``, N/m, finite and ``> 0``.
    damping_ratio : float
        ``zeta = gamma/omega0``, in ``[0, 1]`` (0: no dashpot; 1: critical damping).

    Attributes
    ----------
    reduced_mass : float
        ``mu = m1 m2/(m1 + m2)``, kg.
    natural_frequency : float
        ``omega0 = sqrt(k/mu)``, rad/s.
    damping : float
        ``c = 2 zeta sqrt(k mu) = 2 zeta mu omega0``, N s/m.
    restitution : float
        ``e = exp(-2 zeta arccos(zeta)/sqrt(1 - zeta^2))``, the model's own.
    duration : float
        ``t_c = 2 arccos(zeta)/(omega0 sqrt(1 - zeta^2))``, s: the force is 0 again
        (``pi/omega0`` without a dashpot, ``2/omega0`` at critical damping).
    t_max_overlap : float
        Time of the largest squeeze, s: exactly ``duration/2``.
    max_overlap : float
        The largest squeeze, ``sqrt(e) w/omega0``, m (``w/omega0`` without a dashpot).
    v1, v2 : float
        Velocities when the contact ends, m/s: ``velocities(duration)``, bit for bit; they are
        :func:`collide`'s ``(m1, m2, u1, u2, e)`` within the bound below.
    impulse : float
        ``J = integral of F dt = mu (1 + e) (u1 - u2) = m2 (v2 - u2)``, N s, on body 2.

    Notes
    -----
    *How it is computed.* Velocities are the centre-of-mass velocity
    ``v_cm = w1 u1 + w2 u2`` (the weights ``w_i = m_i/(m1 + m2)`` of :func:`collide`) plus the
    relative velocity split by the weights, ``v1 = v_cm + w2 x'``, ``v2 = v_cm - w1 x'``, so
    that the momentum is ``(m1 + m2) v_cm`` at every time up to the rounding of the weights.
    Each sine in the module docstring is evaluated on the half of the contact where its phase
    is small (``nu tau`` before the largest squeeze, ``nu omega0 (t_c - t)`` after it, the other
    form following by the addition theorem), so the force is ``>= 0`` and exactly 0 at
    ``t_c``, the overlap is ``>= 0``, and neither loses digits to a sine near pi. The energy
    dissipated so far has its own closed form,

    .. math::

        \int_0^t c x'^2\,dt = \tfrac12\mu w^2\,\big(-\mathrm{expm1}(-2\zeta\omega_0 t)
        + 2\zeta\,\tfrac{\omega_0 x}{w}\,\tfrac{x'}{w}\big),

    whose two terms do not cancel where it is small (``4 zeta omega0 t`` near the start, of
    order ``zeta`` throughout), so kinetic + stored + dissipated = the energy at the start is
    a test of the three formulas, not an identity of the code.

    *Error bounds* (``u = 2**-53``), tested over masses 1e-6 to 1e6 kg, ``|u2| <= 1e3`` m/s
    with ``u1 - u2`` from 1e-3 to 2e3 m/s, stiffnesses 1e-3 to 1e12 N/m and every ``e`` in
    ``[RESTITUTION_MIN, 1]`` (tests/core/test_contact.py, whose sums are exact Fractions of the
    returned floats and whose oracle is a 40-digit evaluation); in brackets the worst seen on
    20 000 random contacts (1 500 against the oracle):

    - ``restitution`` is within ``4 u`` of the ``e`` asked of :func:`contact` (1.5 u), and
      within ``4 u`` of the exact value for its float ``zeta`` (0.9 u);
    - ``v1, v2`` are within ``8 u (|u1| + |u2|)`` of :func:`collide`'s (4.9 u);
    - momentum ``m1 v1(t) + m2 v2(t)`` is within ``8 u (m1 |u1| + m2 |u2|)`` of
      ``m1 u1 + m2 u2`` at every time (3.7 u);
    - kinetic + stored + dissipated is within ``16 u`` of the energy at the start, relative
      (8.5 u); the dissipated energy alone is within ``16 u`` of that energy (2.3 u; 5.9 u of
      itself);
    - ``overlap``, ``force`` and ``velocities`` are within ``16 u`` of ``w/omega0``,
      ``mu omega0 w`` and ``|v_cm| + w`` of the exact values at the float time given (9.9 u,
      9.9 u and 5.0 u; the largest next to ``duration``, whose own rounding moves the end);
    - ``duration`` is within ``8 u`` relative of the exact ``t_c`` for the float ``zeta``
      (3.4 u), and no sampled overlap exceeds ``max_overlap`` by more than ``16 u`` of it.
    """

    m1: float
    m2: float
    u1: float
    u2: float
    stiffness: float
    damping_ratio: float
    reduced_mass: float = field(init=False)
    natural_frequency: float = field(init=False)
    damping: float = field(init=False)
    restitution: float = field(init=False)
    duration: float = field(init=False)
    t_max_overlap: float = field(init=False)
    max_overlap: float = field(init=False)
    v1: float = field(init=False)
    v2: float = field(init=False)
    impulse: float = field(init=False)
    # The pieces every method uses, formed once.
    _w1: float = field(init=False, repr=False, compare=False)
    _w2: float = field(init=False, repr=False, compare=False)
    _v_cm: float = field(init=False, repr=False, compare=False)
    _approach: float = field(init=False, repr=False, compare=False)
    _nu: float = field(init=False, repr=False, compare=False)
    _relative_energy: float = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in ("m1", "m2", "u1", "u2", "stiffness", "damping_ratio"):
            object.__setattr__(self, name, _real_scalar(name, getattr(self, name)))
        m1, m2, u1, u2, k, zeta = (self.m1, self.m2, self.u1, self.u2, self.stiffness,
                                   self.damping_ratio)
        _check_bodies(m1, m2, u1, u2, k)
        if not 0.0 <= zeta <= 1.0:
            raise ValueError(
                f"damping_ratio must be in [0, 1] (zeta = c/(2 sqrt(k mu)); above 1 the dashpot "
                f"is overdamped, which this model does not cover), got {zeta!r}"
            )
        # Masses above 2**1022 are halved (exactly) so that m1 + m2 cannot overflow.
        scale = 0.5 if max(m1, m2) > HALVE_ABOVE else 1.0
        total = m1 * scale + m2 * scale
        w1, w2 = m1 * scale / total, m2 * scale / total
        mu = m1 * w2 if m1 <= m2 else m2 * w1  # the light mass times the heavy weight
        approach = u1 - u2
        omega0 = math.sqrt(k / mu)
        # 4 times the energy: no body's m v^2 (at most twice the energy) overflows.
        energy = 0.5 * m1 * u1 * u1 + 0.5 * m2 * u2 * u2
        relative_energy = 0.5 * mu * approach * approach
        scales = (mu, approach, omega0, approach / omega0, mu * omega0 * approach,
                  4.0 * energy, relative_energy)
        if not all(0.0 < s < math.inf for s in scales):
            raise ValueError(
                "m1, m2, u1, u2 and stiffness must give a contact whose scales (mu, u1 - u2, "
                "omega0 = sqrt(k/mu), its length (u1 - u2)/omega0, its force mu omega0 (u1 - u2) "
                f"and its energy) are positive floats, got m1={m1!r}, m2={m2!r}, u1={u1!r}, "
                f"u2={u2!r}, stiffness={k!r}"
            )
        nu, tau_max = _phases(zeta)
        e = math.exp(-2.0 * zeta * tau_max)
        t_max = tau_max / omega0
        values = {
            "reduced_mass": mu,
            "natural_frequency": omega0,
            "damping": 2.0 * zeta * mu * omega0,
            "restitution": e,
            "duration": 2.0 * t_max,
            "t_max_overlap": t_max,
            "max_overlap": math.sqrt(e) * (approach / omega0),
            "impulse": mu * ((1.0 + e) * approach),
            "_w1": w1,
            "_w2": w2,
            "_v_cm": w1 * u1 + w2 * u2,
            "_approach": approach,
            "_nu": nu,
            "_relative_energy": relative_energy,
        }
        for name, value in values.items():
            object.__setattr__(self, name, value)
        v1, v2 = self.velocities(self.duration)
        object.__setattr__(self, "v1", float(v1))
        object.__setattr__(self, "v2", float(v2))

    def _times(self, t: npt.ArrayLike) -> FloatArray:
        try:
            array = np.asarray(t, dtype=np.float64)
        except (TypeError, ValueError):
            raise TypeError(
                f"t must be a time in s or an array of times, got {type(t).__name__} {t!r}"
            ) from None
        bad = ~((array >= 0.0) & (array <= self.duration))
        if np.any(bad):
            value = array[np.unravel_index(int(np.flatnonzero(bad)[0]), bad.shape)]
            raise ValueError(
                f"t must be in [0, duration] = [0, {self.duration!r}] s (the time since the "
                "first touch; before and after the contact the bodies move freely at u1, u2 and "
                f"v1, v2), got {float(value)!r}{first_index(bad)}"
            )
        return array

    def _relative_motion(
        self, t: FloatArray
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """``(tau, X, V, F)``: ``omega0 t``, ``omega0 x/w``, ``x'/w`` and ``F/(mu omega0 w)``.

        Before the largest squeeze the phase ``s = tau`` is counted from the touch, after it
        ``s = omega0 (t_c - t)`` from the end (the subtraction exact there); with
        ``S = sin(nu s)/nu`` and ``C = cos(nu s)`` the near-end quantity is ``decay S``, the
        far-end one ``decay (2 zeta C + (nu^2 - zeta^2) S)`` (``sin(2 phi - nu s)/nu``), and
        ``x'/w`` is ``decay (C - zeta S)`` or its mirror ``decay (zeta S - C)``.
        """
        zeta, nu, omega0 = self.damping_ratio, self._nu, self.natural_frequency
        tau = omega0 * t
        first = t <= self.t_max_overlap
        s = np.where(first, tau, omega0 * (self.duration - t))
        if nu == 0.0:
            sine, cosine = s, np.ones_like(s)
        else:
            sine, cosine = np.sin(nu * s) / nu, np.cos(nu * s)
        decay = np.exp(-zeta * tau)
        near = decay * sine
        far = decay * (2.0 * zeta * cosine + (1.0 - 2.0 * zeta * zeta) * sine)
        rate = decay * (cosine - zeta * sine)
        return tau, np.where(first, near, far), np.where(first, rate, -rate), np.where(
            first, far, near
        )

    def overlap(self, t: npt.ArrayLike) -> FloatArray:
        """How far the surfaces have pushed into each other at ``t``, m: ``x >= 0``.

        0 at the touch, ``max_overlap`` at ``t_max_overlap``, and still
        ``2 zeta e (u1 - u2)/omega0`` when the contact ends (the force, not the overlap, is 0
        then; without a dashpot both are).
        """
        _, x, _, _ = self._relative_motion(self._times(t))
        return np.asarray(x * (self._approach / self.natural_frequency), dtype=np.float64)

    def force(self, t: npt.ArrayLike) -> FloatArray:
        """The force on body 2 at ``t``, N: ``F = k x + c x' >= 0`` (body 1 feels ``-F``).

        ``c (u1 - u2)`` at the touch (a dashpot pushes at once), 0 at ``duration``.
        """
        _, _, _, f = self._relative_motion(self._times(t))
        scale = self.reduced_mass * self.natural_frequency * self._approach
        return np.asarray(f * scale, dtype=np.float64)

    def _split(self, rate: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The bodies' velocities from the relative one ``x' = w rate``, by the mass weights."""
        relative = rate * self._approach
        return (np.asarray(self._v_cm + self._w2 * relative, dtype=np.float64),
                np.asarray(self._v_cm - self._w1 * relative, dtype=np.float64))

    def velocities(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """``(v1, v2)`` at ``t``, m/s: ``v_cm + w2 x'`` and ``v_cm - w1 x'``.

        ``(u1, u2)`` at the touch and ``(v1, v2)`` at ``duration``; the momentum is the same at
        every time (the bound in the class notes).
        """
        _, _, rate, _ = self._relative_motion(self._times(t))
        return self._split(rate)

    def displacements(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray]:
        """How far each body's centre has moved since the first touch at ``t``, m.

        Integrating the velocities from 0 (where ``x = 0``): ``d1 = v_cm t + w2 x`` and
        ``d2 = v_cm t - w1 x``, so ``d1 - d2`` is the overlap and the centre of mass moves
        uniformly.
        """
        times = self._times(t)
        _, x, _, _ = self._relative_motion(times)
        overlap = x * (self._approach / self.natural_frequency)
        drift = self._v_cm * times
        return (np.asarray(drift + self._w2 * overlap, dtype=np.float64),
                np.asarray(drift - self._w1 * overlap, dtype=np.float64))

    def energies(self, t: npt.ArrayLike) -> tuple[FloatArray, FloatArray, FloatArray]:
        """``(kinetic, stored, dissipated)`` at ``t``, J; they add up to the energy at the start.

        Kinetic ``m1 v1^2/2 + m2 v2^2/2``; stored in the spring ``k x^2/2``; dissipated in the
        dashpot so far ``integral of c x'^2 dt`` by its closed form (class notes). When the
        contact ends the spring still holds ``2 zeta^2 e^2 mu (u1 - u2)^2`` (module notes).
        """
        tau, x, rate, _ = self._relative_motion(self._times(t))
        v1, v2 = self._split(rate)
        kinetic = 0.5 * self.m1 * v1 * v1 + 0.5 * self.m2 * v2 * v2
        stored = self._relative_energy * (x * x)
        zeta = self.damping_ratio
        dissipated = self._relative_energy * (-np.expm1(-2.0 * zeta * tau) + 2.0 * zeta * x * rate)
        return (np.asarray(kinetic, dtype=np.float64), np.asarray(stored, dtype=np.float64),
                np.asarray(dissipated, dtype=np.float64))


def contact(
    m1: float,
    m2: float,
    u1: float,
    u2: float,
    *,
    stiffness: float,
    restitution: float = 1.0,
    tol: float = DEFAULT_TOL,
    max_iterations: int = DEFAULT_MAX_ITERATIONS,
) -> Contact:
    r"""The contact of two bodies through a spring and the dashpot that gives ``restitution``.

    Body 1 at ``u1`` catches up body 2 at ``u2`` (``u1 > u2``); between their surfaces a linear
    spring ``k = stiffness`` in parallel with a linear dashpot (Kelvin--Voigt), whose damping
    ``c`` is chosen so that the bodies leave with exactly ``e = restitution``. The motion is in
    closed form (:class:`Contact`, and the module docstring for the formulas): the overlap is a
    damped oscillator of the reduced mass ``mu = m1 m2/(m1 + m2)``, and the contact ends when
    the force falls to zero (a dashpot cannot pull), which gives

    .. math::

        e = \exp\!\Big(-\frac{2\zeta\arccos\zeta}{\sqrt{1 - \zeta^2}}\Big),\qquad
        \zeta = \frac{c}{2\sqrt{k\mu}}

    (Schwager and Poeschel, Granular Matter 9, 465 (2007); not the textbook
    ``exp(-pi zeta/sqrt(1 - zeta^2))``, which ends the contact at zero overlap).

    Parameters
    ----------
    m1, m2 : float
        Masses, kg, finite and ``> 0`` (a fixed wall has no reduced-mass contact here).
    u1, u2 : float
        Velocities at the first touch, m/s, finite, ``u1 > u2``.
    stiffness : float
        Spring constant ``k``, N/m, finite and ``> 0``.
    restitution : float, default 1.0
        ``e`` in ``[exp(-2), 1] = [RESTITUTION_MIN, 1]``: 1 needs no dashpot, ``exp(-2) =
        0.1353`` critical damping, the most a linear dashpot can do without overdamping
        (not modelled). ``e = 0`` (sticking) is a latch, not a dashpot:
        :func:`perfectly_inelastic` gives that velocity.
    tol : float, default 1e-12
        Relative size of the last step at which the search for ``zeta`` stops; its steps are
        Newton's (quadratic), so the result is then within rounding of the root. In (0, 1).
    max_iterations : int, default 60
        Bound on the search's steps (at most 5 were needed at the default ``tol``, on 20 000
        values of ``e``).

    Returns
    -------
    Contact
        Its ``restitution`` is within ``4 u`` (``u = 2**-53``) of ``e``, its ``v1, v2`` within
        ``8 u (|u1| + |u2|)`` of ``collide(m1, m2, u1, u2, e)``; the other bounds are on
        :class:`Contact`.

    Raises
    ------
    ValueError
        A bad input, naming it; ``restitution`` outside ``[RESTITUTION_MIN, 1]`` with the
        smallest ``e`` in the message.
    RuntimeError
        If the search for ``zeta`` takes more than ``max_iterations`` steps.
    """
    m1, m2, u1, u2 = (_real_scalar(name, value)
                      for name, value in (("m1", m1), ("m2", m2), ("u1", u1), ("u2", u2)))
    k = _real_scalar("stiffness", stiffness)
    e = _real_scalar("restitution", restitution)
    tol = _real_scalar("tol", tol)
    _check_bodies(m1, m2, u1, u2, k)
    _check_restitution(e)
    if not 0.0 < tol < 1.0:
        raise ValueError(f"tol must be in (0, 1) (a relative step size), got {tol!r}")
    check_count("max_iterations", max_iterations, minimum=1)
    return Contact(m1, m2, u1, u2, k, _damping_ratio(e, tol, max_iterations))
