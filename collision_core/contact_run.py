r"""A contact that lasts: two bodies move freely, press on each other through a spring and
dashpot, and part, as one run a scene can sample at any time.

:func:`simulate` resolves every collision in an instant; a lesson that opens up the contact
(the module's section 7, "inside the collision") needs the bodies' motion during it too.
:func:`contact_run` joins three closed forms, with no stepping:

* before the touch, free flight: ``x_i(t) = x_i + u_i t``, until the surfaces meet at
  ``t_touch = gap/(u1 - u2)``;
* the contact, :func:`contact`'s spring and dashpot: ``x_i(t_touch) + d_i(t - t_touch)``, with
  :meth:`Contact.displacements` (the overlap is the squeeze of the bumper), until the force
  falls to zero at ``t_part = t_touch + duration``;
* after it, free flight again at :func:`contact`'s ``v1, v2``:
  ``x_i(t_part) + v_i (t - t_part)``. With a dashpot the surfaces part still pressed in
  (:meth:`ContactRun.overlap` is ``2 zeta e w/omega0`` then, and falls to 0 as they separate);
  the spring between them gives up what it still holds through its own dashpot
  (:meth:`ContactRun.squeeze`), which is what a scene draws as its bumper.

Positions are continuous at both joins (``d(0) = 0``; the third piece starts from the second's
end), and so are the velocities (the contact starts at ``u1, u2`` and ends at ``v1, v2``).

The result, a :class:`ContactRun`, has :class:`Run`'s interface, so the lessons' kit advances
through it and the frame track records it like a simulated run. Its one event is the touch,
at ``t_touch``, carrying the velocities before and after the whole contact.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ._validate import FloatArray
from .simulate import Body, Event
from .spring_dashpot import Contact, contact

__all__ = ["ContactRun", "contact_run"]

_TOUCH_ULPS = 8.0 * 2.0**-53  # a gap within this of the positions is contact (as simulate)


@dataclass(frozen=True, eq=False)
class ContactRun:
    """Two bodies before, during and after one spring-dashpot contact (:func:`contact_run`).

    Attributes
    ----------
    bodies : tuple of Body
        The two bodies at ``t = 0`` (their start state), body 0 behind body 1.
    restitution : tuple of float
        ``(e,)``: the coefficient of restitution the contact was asked for.
    gravity : float
        0: the bodies move on a level line.
    t_end, t_final : float or None, float
        The stop time asked for, and ``t_end`` or, without one, ``t_part``: no collision after.
    n_events, events, event_times
        One event, the touch: at ``t_touch``, from ``u1, u2`` to the contact's ``v1, v2``.
    contact : Contact
        The contact itself (duration, force, overlap, energies, ...), its time counted from
        the touch.
    t_touch, t_part : float
        When the surfaces meet, and when the force falls to zero again (s).
    """

    bodies: tuple[Body, ...]
    restitution: tuple[float, ...]
    gravity: float
    t_end: float | None
    t_final: float
    n_events: int
    events: tuple[Event, ...]
    contact: Contact
    t_touch: float
    t_part: float

    @property
    def event_times(self) -> FloatArray:
        """The collision times, s (the touch), as a read-only array."""
        out = np.array([e.time for e in self.events], dtype=np.float64)
        out.flags.writeable = False
        return out

    def _times(self, times: npt.ArrayLike) -> FloatArray:
        array = np.atleast_1d(np.asarray(times, dtype=np.float64))
        if array.ndim != 1:
            raise ValueError(f"times must be a 1-D array of times in s, got shape {array.shape}")
        bad = ~(array >= 0.0) | ~(array < math.inf)
        if self.t_end is not None:
            bad |= array > self.t_end
        if bad.any():
            k = int(np.flatnonzero(bad)[0])
            allowed = (f"in [0, t_end={self.t_end!r}] (the run stopped at t_end)"
                       if self.t_end is not None else "finite and >= 0")
            raise ValueError(f"times must be {allowed}, got {float(array[k])!r} at index {k}")
        return array

    def _pieces(self, t: FloatArray
                ) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.bool_], FloatArray]:
        """Masks of the three pieces, and the time into the contact (clipped to it)."""
        before = t < self.t_touch
        after = t >= self.t_part
        inside = np.clip(t - self.t_touch, 0.0, self.contact.duration)
        return before, after, inside

    def positions(self, times: npt.ArrayLike) -> FloatArray:
        """Positions of the centres (m) at ``times`` (s): shape ``(len(times), 2)``."""
        t = self._times(times)
        before, after, inside = self._pieces(t)
        c = self.contact
        d1, d2 = c.displacements(inside)
        end1, end2 = c.displacements(c.duration)
        out = []
        for body, d, end, v in ((self.bodies[0], d1, end1, c.v1), (self.bodies[1], d2, end2, c.v2)):
            at_touch = body.x + body.v * self.t_touch
            x = np.where(before, body.x + body.v * t, at_touch + d)
            x = np.where(after, at_touch + float(end) + v * (t - self.t_part), x)
            out.append(x)
        return np.stack(out, axis=1)

    def velocities(self, times: npt.ArrayLike) -> FloatArray:
        """Velocities (m/s) at ``times``, ``(len(times), 2)``: ``u`` before, the contact's
        during it, ``v1, v2`` after."""
        t = self._times(times)
        before, after, inside = self._pieces(t)
        c = self.contact
        w1, w2 = c.velocities(inside)
        out = []
        for body, w, v in ((self.bodies[0], w1, c.v1), (self.bodies[1], w2, c.v2)):
            out.append(np.where(before, body.v, np.where(after, v, w)))
        return np.stack(out, axis=1)

    def contact_time(self, times: npt.ArrayLike) -> FloatArray:
        """The time into the contact at ``times`` (s): 0 before the touch, ``duration`` after
        the parting; what :class:`Contact`'s methods take."""
        return self._pieces(self._times(times))[2]

    def overlap(self, times: npt.ArrayLike) -> FloatArray:
        """How far the surfaces overlap (m) at ``times``, from the positions: 0 before the
        touch, the contact's overlap during it, and after the parting what is left of
        ``x(t_c) = 2 zeta e w/omega0`` (the surfaces part still pressed in) as the bodies
        separate at ``v2 - v1``, down to 0."""
        t = self._times(times)
        before, after, inside = self._pieces(t)
        c = self.contact
        left = float(c.overlap(c.duration)) - (c.v2 - c.v1) * (t - self.t_part)
        return np.where(before, 0.0, np.where(after, np.maximum(left, 0.0), c.overlap(inside)))

    @property
    def relaxation_time(self) -> float:
        """``c/k`` (s): how fast a massless surface's spring gives up what it still holds when
        the bodies part, through its own dashpot (0 without a dashpot)."""
        return self.contact.damping / self.contact.stiffness

    def squeeze(self, times: npt.ArrayLike) -> FloatArray:
        """How far the spring between the surfaces is compressed (m) at ``times``: 0 before the
        touch, the overlap during the contact, and after the parting the massless surface's
        own relaxation, ``x(t_c) exp(-(t - t_part) k/c)`` (``k x + c x' = 0``: no force, and
        the spring holds ``k x^2/2``, given up as heat). It is never less than
        :meth:`overlap`, so a drawn bumper never reaches into the other body."""
        t = self._times(times)
        before, after, inside = self._pieces(t)
        c = self.contact
        tau = self.relaxation_time
        left = float(c.overlap(c.duration))
        relaxed = left * np.exp(-(t - self.t_part) / tau) if tau > 0 else np.zeros_like(t)
        return np.where(before, 0.0, np.where(after, relaxed, c.overlap(inside)))


def contact_run(bodies: Sequence[Body], *, stiffness: float, restitution: float = 1.0,
                t_end: float | None = None) -> ContactRun:
    """Body 0 catches up body 1, presses on it through a spring of stiffness ``stiffness``
    (N/m) and the dashpot that gives ``restitution``, and they part: :class:`ContactRun`.

    ``bodies`` are two finite masses in increasing ``x`` (``x1 - r1 >= x0 + r0``), body 0
    faster (``v0 > v1``), so that they touch at ``gap/(v0 - v1)``; the contact is
    :func:`contact` ``(m0, m1, v0, v1, stiffness=..., restitution=...)``. ``t_end`` (s), when
    given, is the last time the run answers (it may stop inside the contact).

    Raises
    ------
    ValueError
        A bad input, naming it (and :func:`contact`'s refusals: ``restitution`` below
        ``exp(-2)``, with the smallest it can give).
    """
    if not isinstance(bodies, Sequence) or len(bodies) != 2 or \
            not all(isinstance(b, Body) for b in bodies):
        raise TypeError(f"bodies must be two Body objects, got {bodies!r}")
    first, second = bodies
    for k, b in enumerate(bodies):
        if b.fixed:
            raise ValueError(f"bodies[{k}] {b.name!r} must have a finite mass (a wall has no "
                             "reduced-mass contact here), got inf")
    gap = (second.x - second.radius) - (first.x + first.radius)
    scale = abs(first.x) + abs(second.x) + first.radius + second.radius
    if gap < -_TOUCH_ULPS * scale:
        raise ValueError(f"bodies must be in increasing x without overlap, but {first.name!r} "
                         f"and {second.name!r} overlap by {-gap!r} m")
    if not first.v > second.v:
        raise ValueError(f"bodies[0].v must be greater than bodies[1].v (body 0 must catch up "
                         f"body 1 for them to touch), got {first.v!r} and {second.v!r}")
    if t_end is not None:
        if isinstance(t_end, bool) or not isinstance(t_end, int | float):
            raise TypeError(f"t_end must be a real number or None, got {t_end!r}")
        t_end = float(t_end)
        if not (0.0 <= t_end < math.inf):
            raise ValueError(f"t_end must be finite and >= 0 (a time in s), got {t_end!r}")
    c = contact(first.mass, second.mass, first.v, second.v, stiffness=stiffness,
                restitution=restitution)
    t_touch = max(gap, 0.0) / (first.v - second.v)
    t_part = t_touch + c.duration
    event = Event(t_touch, 0, 1, first.v, second.v, c.v1, c.v2)
    return ContactRun(bodies=(first, second), restitution=(float(restitution),), gravity=0.0,
                      t_end=t_end, t_final=t_part if t_end is None else t_end, n_events=1,
                      events=(event,), contact=c, t_touch=t_touch, t_part=t_part)
