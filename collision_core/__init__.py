"""Physics of collisions on a line: the tested core behind every lesson video.

Pure functions on floats, numpy arrays and exact :class:`fractions.Fraction` values, in SI
units (kg, m, s). Every number and every motion a lesson video shows comes from here.

- :mod:`collision_core.two_body`: two bodies meeting with any coefficient of restitution
  ``0 <= e <= 1`` (:func:`collide`), with a fixed wall as ``math.inf`` mass; momentum, kinetic
  energy and its loss, the energy handed over, impulse and average force.
- :mod:`collision_core.bounce`: a ball bouncing on a floor (rebound heights, the schedule of
  bounces, the time and path until it comes to rest).
- :mod:`collision_core.spring_dashpot`: inside one contact, a linear spring and dashpot between
  the surfaces in closed form (:func:`contact`): overlap, force, velocities and energies during
  the squeeze, ending when the force (not the overlap) falls to zero.
- :mod:`collision_core.contact_run`: a contact that lasts, as a run (:func:`contact_run`): free
  flight, the spring-dashpot contact, free flight again.
- :mod:`collision_core.pendulum`: the ballistic pendulum (:func:`swing_height`,
  :func:`ballistic_speed`) and a hanging pair's exact swing at any amplitude (:func:`swing`,
  :func:`swing_run`).
- :mod:`collision_core.simulate`: many bodies on a line, event by event, with exact collision
  times (:func:`simulate`).
- :mod:`collision_core.derivations`: the symbolic derivations behind the formulas. It needs
  sympy and is imported only on request (``import collision_core.derivations``), so importing
  this package imports neither sympy nor manim.

Bad input raises :class:`ValueError` naming the parameter, the value and what is allowed.
"""

from __future__ import annotations

from .bounce import (
    BounceSchedule,
    bounce_schedule,
    bounce_totals,
    landing_speed,
    rebound_height,
    restitution_from_heights,
)
from .contact_run import ContactRun, contact_run
from .pendulum import Swing, SwingRun, ballistic_speed, swing, swing_height, swing_run
from .simulate import Body, ContactBeyondFloatRange, Event, MaxEventsExceeded, Run, simulate
from .spring_dashpot import Contact, contact
from .two_body import (
    average_force,
    collide,
    energy_transfer_fraction,
    fractional_energy_loss,
    impulse,
    kinetic_energy,
    kinetic_energy_lost,
    momentum,
    perfectly_inelastic,
    restitution,
)

__all__ = [
    "Body",
    "BounceSchedule",
    "Contact",
    "ContactBeyondFloatRange",
    "ContactRun",
    "Event",
    "MaxEventsExceeded",
    "Run",
    "Swing",
    "SwingRun",
    "average_force",
    "ballistic_speed",
    "bounce_schedule",
    "bounce_totals",
    "collide",
    "contact",
    "contact_run",
    "energy_transfer_fraction",
    "fractional_energy_loss",
    "impulse",
    "kinetic_energy",
    "kinetic_energy_lost",
    "landing_speed",
    "momentum",
    "perfectly_inelastic",
    "rebound_height",
    "restitution",
    "restitution_from_heights",
    "simulate",
    "swing",
    "swing_height",
    "swing_run",
]
