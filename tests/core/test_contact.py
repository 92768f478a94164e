"""Inside a contact: a linear spring and dashpot between the surfaces, in closed form.

The formulas are checked three ways: symbolically (sympy: they solve the equation of motion,
the force is zero where the contact ends, the dissipated energy is the integral of c x'^2), by
an independent numerical integration of both bodies (scipy's solve_ivp at rtol 1e-12, stopped
by an event where the force falls to zero), and against a 40-digit evaluation (mpmath) of the
same closed forms at the float inputs, which measures the rounding errors the docstring bounds.
Momentum and energy sums are formed exactly (Fractions of the returned floats), so the bounds
measure the core's rounding, not the test's.
"""

from __future__ import annotations

import dataclasses
import math
import subprocess
import sys
from fractions import Fraction
from typing import Any

import mpmath
import numpy as np
import pytest
import sympy as sp
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples
from scipy.integrate import solve_ivp

from collision_core import (
    Contact,
    collide,
    contact,
    kinetic_energy_lost,
    perfectly_inelastic,
    restitution,
)
from collision_core.spring_dashpot import RESTITUTION_MIN

EXAMPLES = settings(max_examples=examples(100), deadline=None)
ORACLE_EXAMPLES = settings(max_examples=examples(25), deadline=None)
U = 2.0**-53  # the unit roundoff

# The bounds of the docstrings of Contact and contact, in units of U.
RESTITUTION_ULPS = 4
COLLIDE_ULPS = 8
MOMENTUM_ULPS = 8
ENERGY_ULPS = 16
SHAPE_ULPS = 16  # overlap, force and velocities against their exact values, per scale
DURATION_ULPS = 8


def _log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    """10**p for p uniform in [low, high]: every scale in the range, not only the large ones."""
    return st.floats(low, high).map(lambda p: 10.0**p)


masses = _log_uniform(-6, 6)
stiffnesses = _log_uniform(-3, 12)
# u2 anywhere in +-1e3 m/s, and body 1 catching it up at 1e-3 to 2e3 m/s.
velocity_pairs = st.tuples(st.floats(-1e3, 1e3), _log_uniform(-3, math.log10(2e3))).map(
    lambda pair: (pair[0] + pair[1], pair[0])
)
restitutions = st.one_of(
    st.just(1.0),
    st.just(RESTITUTION_MIN),
    st.floats(RESTITUTION_MIN, 1.0),
    _log_uniform(-16, -1).map(lambda d: 1.0 - d),  # nearly elastic: a tiny dashpot
    _log_uniform(-16, -2).map(lambda d: RESTITUTION_MIN * (1.0 + d)),  # nearly critical
)


def _times(c: Contact) -> Any:
    """Times across the whole contact: a grid, both ends, the largest squeeze, next to 0."""
    grid = np.linspace(0.0, c.duration, 33)
    return np.concatenate([grid, [c.t_max_overlap, c.duration, 5e-324, c.duration * 1e-9]])


def _exact(x: float) -> Fraction:
    return Fraction(float(x))


def test_without_a_dashpot_the_contact_lasts_pi_over_omega0_and_squeezes_w_over_omega0() -> None:
    m1, m2, u1, u2, k = 0.2, 0.5, 3.0, -1.0, 2.0e4
    c = contact(m1, m2, u1, u2, stiffness=k)
    mu = m1 * m2 / (m1 + m2)
    omega0 = math.sqrt(k / mu)
    assert c.damping_ratio == 0.0 and c.damping == 0.0 and c.restitution == 1.0
    assert c.reduced_mass == pytest.approx(mu, rel=4 * U)
    assert c.natural_frequency == pytest.approx(omega0, rel=4 * U)
    assert c.duration == pytest.approx(math.pi * math.sqrt(mu / k), rel=DURATION_ULPS * U)
    assert c.max_overlap == pytest.approx((u1 - u2) / omega0, rel=4 * U)
    assert c.t_max_overlap == c.duration / 2
    assert float(c.overlap(c.t_max_overlap)) == pytest.approx(c.max_overlap, rel=SHAPE_ULPS * U)
    # Spring only: the force is k x, zero at both ends, and the overlap returns to zero.
    assert float(c.force(0.0)) == 0.0 and float(c.force(c.duration)) == 0.0
    assert float(c.overlap(0.0)) == 0.0 and float(c.overlap(c.duration)) == 0.0
    t = np.linspace(0.0, c.duration, 17)
    np.testing.assert_allclose(c.force(t), k * c.overlap(t), rtol=0, atol=SHAPE_ULPS * U * k *
                               c.max_overlap)
    v1, v2 = collide(m1, m2, u1, u2, 1.0)
    speeds = abs(u1) + abs(u2)
    assert abs(c.v1 - v1) <= COLLIDE_ULPS * U * speeds
    assert abs(c.v2 - v2) <= COLLIDE_ULPS * U * speeds
    kinetic, stored, dissipated = c.energies(t)
    assert np.all(dissipated == 0.0)
    np.testing.assert_allclose(kinetic + stored, 0.5 * m1 * u1**2 + 0.5 * m2 * u2**2, rtol=1e-15)


def test_the_closed_forms_solve_the_spring_dashpot_equation_and_end_where_the_force_is_zero() -> (
    None
):
    t, w, omega0, mu = sp.symbols("t w omega0 mu", positive=True)
    zeta = sp.symbols("zeta", positive=True)
    nu = sp.sqrt(1 - zeta**2)
    k, c = mu * omega0**2, 2 * zeta * mu * omega0
    x = (w / omega0) * sp.exp(-zeta * omega0 * t) * sp.sin(nu * omega0 * t) / nu
    xdot = sp.diff(x, t)
    assert sp.simplify(mu * sp.diff(x, t, 2) + c * xdot + k * x) == 0
    assert x.subs(t, 0) == 0 and sp.simplify(xdot.subs(t, 0)) == w
    # The dissipated energy's closed form: its rate is c x'^2 and it starts at 0.
    dissipated = mu * w**2 / 2 * (1 - sp.exp(-2 * zeta * omega0 * t)
                                  + 2 * zeta * (omega0 * x / w) * (xdot / w))
    assert sp.simplify(sp.diff(dissipated, t) - c * xdot**2) == 0
    assert sp.simplify(dissipated.subs(t, 0)) == 0
    # The ends, at several damping ratios, to 50 digits.
    force = k * x + c * xdot
    for z in (sp.Rational(1, 20), sp.Rational(1, 3), sp.Rational(1, 2), sp.Rational(9, 10)):
        values = {zeta: z, w: sp.Rational(3, 2), omega0: sp.Rational(7, 3), mu: sp.Rational(2, 5)}
        t_c = 2 * sp.acos(z) / (sp.sqrt(1 - z**2) * values[omega0])
        e = sp.exp(-2 * z * sp.acos(z) / sp.sqrt(1 - z**2))
        at_end = {**values, t: t_c}
        at_max = {**values, t: t_c / 2}
        assert abs(sp.N(force.subs(at_end), 50)) < 1e-45
        assert abs(sp.N(xdot.subs(at_end) + e * values[w], 50)) < 1e-45
        assert abs(sp.N(xdot.subs(at_max), 50)) < 1e-45
        assert abs(sp.N(x.subs(at_max) - sp.sqrt(e) * values[w] / values[omega0], 50)) < 1e-45
        assert abs(sp.N(x.subs(at_end) - 2 * z * e * values[w] / values[omega0], 50)) < 1e-45
        # The textbook e is the rate where the overlap is back to zero: later than the end.
        t_zero = sp.pi / (sp.sqrt(1 - z**2) * values[omega0])
        textbook = sp.exp(-sp.pi * z / sp.sqrt(1 - z**2))
        assert abs(sp.N(xdot.subs({**values, t: t_zero}) + textbook * values[w], 50)) < 1e-45
        assert sp.N(t_zero - t_c) > 0


# zeta, e of this model, the textbook exp(-pi zeta/sqrt(1 - zeta^2)), omega0 t_c: the table in
# docs/PHYSICS.md ("Inside a contact").
TABLE = [
    (0.0, 1.0, 1.0, 3.1416),
    (0.05, 0.8588, 0.8545, 3.0454),
    (0.1, 0.7441, 0.7292, 2.9561),
    (0.2, 0.5717, 0.5266, 2.7954),
    (0.3, 0.4510, 0.3723, 2.6545),
    (0.5, 0.2984, 0.1630, 2.4184),
    (0.7, 0.2103, 0.0460, 2.2276),
    (0.9, 0.1553, 0.0015, 2.0695),
    (1.0, 0.1353, 0.0, 2.0),
]


@pytest.mark.parametrize(("zeta", "e", "textbook", "tau_c"), TABLE)
def test_the_restitution_is_not_the_textbook_one_as_the_table_shows(
    zeta: float, e: float, textbook: float, tau_c: float
) -> None:
    c = Contact(1.0, 1.0, 1.0, 0.0, 2.0, zeta)  # mu = 0.5 kg, k = 2 N/m: omega0 = 2 rad/s
    assert round(c.restitution, 4) == e
    assert round(c.duration * c.natural_frequency, 4) == tau_c
    if zeta < 1.0:
        assert round(math.exp(-math.pi * zeta / math.sqrt(1 - zeta**2)), 4) == textbook
    # The restitution asked for gives the damping ratio back.
    assert contact(1.0, 1.0, 1.0, 0.0, stiffness=2.0, restitution=c.restitution).damping_ratio == (
        pytest.approx(zeta, rel=1e-13, abs=1e-15))


@pytest.mark.parametrize("e", [1.0, 0.95, 0.7, 0.5, 0.3, 0.2, 0.15, RESTITUTION_MIN])
def test_an_integration_of_both_bodies_ends_where_the_closed_form_does(e: float) -> None:
    m1, m2, u1, u2, k = 0.2, 0.5, 3.0, -1.0, 2.0e4
    c = contact(m1, m2, u1, u2, stiffness=k, restitution=e)
    damping = c.damping

    def motion(_: float, y: Any) -> list[float]:
        d1, v1, d2, v2, _dissipated = y
        force = k * (d1 - d2) + damping * (v1 - v2)
        return [v1, -force / m1, v2, force / m2, damping * (v1 - v2) ** 2]

    def force_zero(_: float, y: Any) -> float:
        return float(k * (y[0] - y[2]) + damping * (y[1] - y[3]))

    force_zero.terminal = True  # type: ignore[attr-defined]
    force_zero.direction = -1  # type: ignore[attr-defined]
    length = (u1 - u2) / c.natural_frequency
    solution = solve_ivp(motion, (0.0, 2.0 * c.duration), [0.0, u1, 0.0, u2, 0.0],
                         method="DOP853", rtol=1e-12, atol=1e-16 * length, events=force_zero,
                         dense_output=True)
    t_end = solution.t_events[0][0]
    assert t_end == pytest.approx(c.duration, rel=1e-10)
    _, v1, _, v2, _ = solution.y_events[0][0]
    assert (v1, v2) == (pytest.approx(c.v1, abs=1e-10), pytest.approx(c.v2, abs=1e-10))
    assert (v2 - v1) / (u1 - u2) == pytest.approx(e, abs=1e-10)
    t = np.linspace(0.0, c.duration, 29)
    d1, w1, d2, w2, dissipated = solution.sol(t)
    np.testing.assert_allclose(c.overlap(t), d1 - d2, rtol=0, atol=1e-10 * length)
    np.testing.assert_allclose(c.displacements(t), [d1, d2], rtol=0, atol=1e-10 * length)
    np.testing.assert_allclose(c.velocities(t), [w1, w2], rtol=0, atol=1e-10 * (u1 - u2))
    np.testing.assert_allclose(c.force(t), k * (d1 - d2) + damping * (w1 - w2), rtol=0,
                               atol=1e-10 * k * length)
    energy = 0.5 * m1 * u1**2 + 0.5 * m2 * u2**2
    np.testing.assert_allclose(c.energies(t)[2], dissipated, rtol=0, atol=1e-10 * energy)


def test_the_smallest_restitution_is_critical_damping() -> None:
    c = contact(1.0, 3.0, 2.0, 0.0, stiffness=300.0, restitution=RESTITUTION_MIN)
    assert math.exp(-2.0) == RESTITUTION_MIN
    assert c.damping_ratio == 1.0 and c.restitution == RESTITUTION_MIN
    assert c.duration == pytest.approx(2.0 / c.natural_frequency, rel=4 * U)
    assert c.damping == pytest.approx(2.0 * math.sqrt(300.0 * c.reduced_mass), rel=4 * U)
    # Critical damping: x = w t exp(-omega0 t), F = mu w omega0 (2 - omega0 t) exp(-omega0 t).
    t = np.linspace(0.0, c.duration, 9)
    tau = c.natural_frequency * t
    np.testing.assert_allclose(c.overlap(t), 2.0 * t * np.exp(-tau), rtol=1e-14, atol=1e-300)
    np.testing.assert_allclose(c.force(t), c.reduced_mass * 2.0 * c.natural_frequency *
                               (2.0 - tau) * np.exp(-tau), rtol=1e-13, atol=1e-13)
    just_above = contact(1.0, 3.0, 2.0, 0.0, stiffness=300.0,
                         restitution=math.nextafter(RESTITUTION_MIN, 1.0))
    assert just_above.damping_ratio < 1.0
    assert just_above.restitution == pytest.approx(RESTITUTION_MIN, rel=RESTITUTION_ULPS * U)


def test_a_nearly_elastic_contact_keeps_its_tiny_dashpot() -> None:
    c = contact(1.0, 1.0, 1.0, 0.0, stiffness=1.0, restitution=1.0 - 2.0**-53)
    # -ln e = pi zeta to first order: zeta = 2**-53/pi, with full relative precision.
    assert c.damping_ratio == pytest.approx(2.0**-53 / math.pi, rel=1e-14)
    assert c.restitution == 1.0 - 2.0**-53
    assert c.duration == pytest.approx(math.pi / c.natural_frequency, rel=1e-14)
    assert c.energies(c.duration)[2] > 0.0


@EXAMPLES
@given(masses, masses, velocity_pairs, stiffnesses, restitutions)
@example(1.0, 1.0, (1.0, 0.0), 1.0, 1.0)
@example(1e-6, 1e6, (1e3, -1e3), 1e12, RESTITUTION_MIN)
@example(1e6, 1e-6, (-999.999, -1e3), 1e-3, 1.0 - 2.0**-53)
@example(1.0, 1000.0, (100.0, 0.0), 1.0, RESTITUTION_MIN)  # most of the energy lost (make stress)
def test_momentum_is_constant_and_the_energies_add_up_at_every_time(
    m1: float, m2: float, velocities: tuple[float, float], k: float, e: float
) -> None:
    u1, u2 = velocities
    c = contact(m1, m2, u1, u2, stiffness=k, restitution=e)
    t = _times(c)
    v1, v2 = c.velocities(t)
    start = _exact(m1) * _exact(u1) + _exact(m2) * _exact(u2)
    scale = m1 * abs(u1) + m2 * abs(u2)
    drift = max(abs(_exact(m1) * _exact(a) + _exact(m2) * _exact(b) - start)
                for a, b in zip(v1, v2, strict=True))
    assert drift <= MOMENTUM_ULPS * U * scale
    energy = (_exact(m1) * _exact(u1) ** 2 + _exact(m2) * _exact(u2) ** 2) / 2
    kinetic, stored, dissipated = c.energies(t)
    assert np.all(kinetic >= 0) and np.all(stored >= 0) and np.all(dissipated >= 0)
    worst = max(abs(_exact(a) + _exact(b) + _exact(d) - energy)
                for a, b, d in zip(kinetic, stored, dissipated, strict=True))
    assert worst <= ENERGY_ULPS * U * energy
    # At the end the kinetic energy is collide's, and the spring still holds 2 zeta^2 e^2 mu w^2.
    end_kinetic, end_stored, _ = c.energies(c.duration)
    lost = kinetic_energy_lost(m1, m2, u1, u2, c.restitution)
    assert float(end_kinetic) == pytest.approx(float(energy) - lost,
                                               abs=ENERGY_ULPS * U * float(energy))
    w = u1 - u2
    assert float(end_stored) == pytest.approx(
        2 * c.damping_ratio**2 * c.restitution**2 * c.reduced_mass * w * w, rel=SHAPE_ULPS * U)


@EXAMPLES
@given(masses, masses, velocity_pairs, stiffnesses, restitutions)
@example(1.0, 1.0, (1.0, 0.0), 1.0, 1.0)
@example(1e-6, 1e6, (1e3, -1e3), 1e12, RESTITUTION_MIN)
def test_the_bodies_leave_as_collide_says_and_the_restitution_is_recovered(
    m1: float, m2: float, velocities: tuple[float, float], k: float, e: float
) -> None:
    u1, u2 = velocities
    c = contact(m1, m2, u1, u2, stiffness=k, restitution=e)
    assert abs(c.restitution - e) <= RESTITUTION_ULPS * U
    speeds = abs(u1) + abs(u2)
    v1, v2 = collide(m1, m2, u1, u2, e)
    assert abs(c.v1 - v1) <= COLLIDE_ULPS * U * speeds
    assert abs(c.v2 - v2) <= COLLIDE_ULPS * U * speeds
    assert (c.v1, c.v2) == tuple(float(v) for v in c.velocities(c.duration))
    # From the velocities, e is as accurate as the cancellation in v2 - v1 allows.
    assert restitution(u1, u2, c.v1, c.v2) == pytest.approx(
        e, abs=(COLLIDE_ULPS + 2) * U * speeds / (u1 - u2))
    start1, start2 = c.velocities(0.0)
    assert abs(float(start1) - u1) <= 4 * U * speeds and abs(float(start2) - u2) <= 4 * U * speeds
    # The impulse on body 2 is its change of momentum, and -1 times body 1's.
    assert c.impulse == pytest.approx(m2 * (c.v2 - u2), rel=1e-12, abs=8 * U * m2 * speeds)
    assert c.impulse == pytest.approx(m1 * (u1 - c.v1), rel=1e-12, abs=8 * U * m1 * speeds)


@EXAMPLES
@given(masses, masses, velocity_pairs, stiffnesses, restitutions)
@example(1.0, 1.0, (1.0, 0.0), 1.0, 1.0)
@example(1.0, 1.0, (1.0, 0.0), 1.0, RESTITUTION_MIN)
def test_the_force_pushes_and_the_overlap_is_never_negative(
    m1: float, m2: float, velocities: tuple[float, float], k: float, e: float
) -> None:
    u1, u2 = velocities
    c = contact(m1, m2, u1, u2, stiffness=k, restitution=e)
    t = _times(c)
    force, overlap = c.force(t), c.overlap(t)
    assert np.all(force >= 0.0) and np.all(overlap >= 0.0)
    assert float(c.force(c.duration)) == 0.0 and float(c.overlap(0.0)) == 0.0
    # A dashpot pushes at once: c (u1 - u2) at the touch (0 without one).
    scale = c.reduced_mass * c.natural_frequency * (u1 - u2)
    assert float(c.force(0.0)) == pytest.approx(c.damping * (u1 - u2), abs=SHAPE_ULPS * U * scale)
    # The largest squeeze: sqrt(e) w/omega0 at half the contact, and nothing above it.
    assert c.t_max_overlap == c.duration / 2
    assert np.all(overlap <= c.max_overlap * (1 + SHAPE_ULPS * U))
    assert float(c.overlap(c.t_max_overlap)) == pytest.approx(c.max_overlap,
                                                              rel=SHAPE_ULPS * U)
    assert c.max_overlap == pytest.approx(math.sqrt(c.restitution) * (u1 - u2) /
                                          c.natural_frequency, rel=8 * U)
    # The displacements: their difference is the overlap, their centre of mass moves uniformly.
    d1, d2 = c.displacements(t)
    v_cm = (m1 * u1 + m2 * u2) / (m1 + m2)
    reach = abs(v_cm) * t + c.max_overlap
    assert np.all(np.abs((d1 - d2) - overlap) <= 8 * U * reach)
    assert np.all(np.abs((m1 * d1 + m2 * d2) / (m1 + m2) - v_cm * t) <= 8 * U * reach)


def _oracle(c: Contact, t: float) -> dict[str, Any]:
    """The closed forms at 40 digits, for the float inputs and the float damping ratio."""
    mpf = mpmath.mpf
    m1, m2, zeta = mpf(c.m1), mpf(c.m2), mpf(c.damping_ratio)
    mu = m1 * m2 / (m1 + m2)
    omega0 = mpmath.sqrt(mpf(c.stiffness) / mu)
    w = mpf(c.u1) - mpf(c.u2)
    nu = mpmath.sqrt(1 - zeta**2)
    phi = mpmath.atan2(nu, zeta)

    def shape(phase: Any) -> Any:
        return mpmath.sin(nu * phase) / nu if nu else phase

    t_c = (2 * phi / nu if nu else mpf(2)) / omega0
    tau = omega0 * mpf(t)
    decay = mpmath.exp(-zeta * tau)
    x = w / omega0 * decay * shape(tau)
    rate = w * decay * shape(omega0 * (t_c / 2 - mpf(t)))
    v_cm = (m1 * mpf(c.u1) + m2 * mpf(c.u2)) / (m1 + m2)
    return {
        "duration": t_c,
        "restitution": mpmath.exp(-zeta * omega0 * t_c),
        "overlap": x,
        "force": mu * omega0 * w * decay * shape(omega0 * (t_c - mpf(t))),
        "v1": v_cm + m2 / (m1 + m2) * rate,
        "v2": v_cm - m1 / (m1 + m2) * rate,
        "dissipated": mu * w**2 / 2 * (1 - mpmath.exp(-2 * zeta * tau)
                                       + 2 * zeta * (omega0 * x / w) * (rate / w)),
        "scales": (w / omega0, mu * omega0 * w, abs(v_cm) + w),
    }


@ORACLE_EXAMPLES
@given(masses, masses, velocity_pairs, stiffnesses, restitutions)
@example(1.0, 1.0, (1.0, 0.0), 1.0, 1.0 - 1e-11)
def test_every_quantity_is_within_its_stated_bound_of_a_40_digit_evaluation(
    m1: float, m2: float, velocities: tuple[float, float], k: float, e: float
) -> None:
    u1, u2 = velocities
    c = contact(m1, m2, u1, u2, stiffness=k, restitution=e)
    t = np.linspace(0.0, c.duration, 9)
    overlap, force = c.overlap(t), c.force(t)
    v1, v2 = c.velocities(t)
    dissipated = c.energies(t)[2]
    with mpmath.workdps(40):
        exact = _oracle(c, c.duration)
        assert abs(exact["duration"] - c.duration) <= DURATION_ULPS * U * exact["duration"]
        assert abs(exact["restitution"] - c.restitution) <= RESTITUTION_ULPS * U
        energy = 0.5 * m1 * u1**2 + 0.5 * m2 * u2**2
        for i, time in enumerate(t):
            exact = _oracle(c, float(time))
            length, push, speed = exact["scales"]
            assert abs(exact["overlap"] - overlap[i]) <= SHAPE_ULPS * U * length
            assert abs(exact["force"] - force[i]) <= SHAPE_ULPS * U * push
            assert abs(exact["v1"] - v1[i]) <= SHAPE_ULPS * U * speed
            assert abs(exact["v2"] - v2[i]) <= SHAPE_ULPS * U * speed
            assert abs(exact["dissipated"] - dissipated[i]) <= SHAPE_ULPS * U * energy


def test_a_contact_made_directly_from_a_damping_ratio_is_the_same_contact() -> None:
    made = contact(0.3, 0.7, 2.0, -0.5, stiffness=5e3, restitution=0.6)
    direct = Contact(0.3, 0.7, 2.0, -0.5, 5e3, made.damping_ratio)
    assert direct == made
    with pytest.raises(dataclasses.FrozenInstanceError):
        made.duration = 1.0  # type: ignore[misc]
    assert Contact(1, 2, 1, 0, 10, Fraction(1, 2)).damping_ratio == 0.5  # numbers become floats


def test_times_keep_their_shape() -> None:
    c = contact(1.0, 2.0, 1.0, 0.0, stiffness=10.0, restitution=0.5)
    grid = np.linspace(0.0, c.duration, 6).reshape(2, 3)
    assert c.overlap(grid).shape == (2, 3)
    assert all(v.shape == (2, 3) for v in c.velocities(grid))
    assert all(v.shape == (2, 3) for v in c.displacements(grid))
    assert all(v.shape == (2, 3) for v in c.energies(grid))
    assert c.force(0.5 * c.duration).shape == ()
    assert c.overlap([0.0, c.duration]).shape == (2,)


# Bad input: every message names the parameter, shows the value and says what is allowed.
GOOD: dict[str, Any] = {"m1": 1.0, "m2": 2.0, "u1": 1.0, "u2": 0.0, "stiffness": 10.0,
                        "restitution": 0.5}
BAD = [
    *((name, value, rf"^{name} must be finite and > 0 \(a mass in kg\), got {value!r}$")
      for name in ("m1", "m2") for value in (0.0, -1.0, math.inf, math.nan)),
    *((name, value, rf"^{name} must be finite \(a velocity in m/s\), got {value!r}$")
      for name in ("u1", "u2") for value in (math.inf, -math.inf, math.nan)),
    ("u1", 0.0, r"^u1 must be > u2 \(body 1, behind body 2, must catch it up .* got u1=0\.0, "
     r"u2=0\.0"),
    ("u1", -1.0, r"^u1 must be > u2 .* got u1=-1\.0, u2=0\.0"),
    *(("stiffness", value, rf"^stiffness must be finite and > 0 \(a spring constant in N/m\), "
       rf"got {value!r}$") for value in (0.0, -1.0, math.inf, math.nan)),
    *(("restitution", value, rf"^restitution must be in \[exp\(-2\), 1\] = "
       rf"\[0\.1353352832366127, 1\] for a spring and dashpot \(exp\(-2\) is the smallest e a "
       rf"linear dashpot gives, at critical damping\), got {value!r}: a smaller e needs an "
       "overdamped dashpot")
      for value in (0.1, math.nextafter(RESTITUTION_MIN, 0.0))),
    *(("restitution", value, rf"^restitution must be in \[exp\(-2\), 1\] = "
       rf"\[0\.1353352832366127, 1\] .*, got {value!r}$")
      for value in (1.2, math.nextafter(1.0, 2.0), -0.5, math.nan, math.inf)),
    ("restitution", 0.0, r"^restitution must be in \[exp\(-2\), 1\] .* got 0\.0: bodies that "
     r"stick are held by a latch, which a dashpot is not .*perfectly_inelastic"),
    ("tol", 0.0, r"^tol must be in \(0, 1\) .*, got 0\.0$"),
    ("tol", math.nan, r"^tol must be in \(0, 1\) .*, got nan$"),
    ("max_iterations", 0, r"^max_iterations must be an integer >= 1, got 0$"),
]


@pytest.mark.parametrize(("name", "value", "message"), BAD,
                         ids=[f"{name}={value!r}" for name, value, _ in BAD])
def test_a_bad_value_is_refused_naming_the_parameter(name: str, value: Any, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        contact(**{**GOOD, name: value})


def test_sticking_is_left_to_collide() -> None:
    # The message's advice works: e = 0 is a common velocity, not a contact.
    v1, v2 = collide(1.0, 2.0, 1.0, 0.0, e=0.0)
    assert v1 == v2 == perfectly_inelastic(1.0, 2.0, 1.0, 0.0)


@pytest.mark.parametrize("t", [-1e-300, math.nan, math.inf, "later"])
def test_a_time_outside_the_contact_is_refused_not_clamped(t: Any) -> None:
    c = contact(1.0, 2.0, 1.0, 0.0, stiffness=10.0, restitution=0.5)
    error = TypeError if isinstance(t, str) else ValueError
    with pytest.raises(error, match=r"^t must be "):
        c.overlap(t)


def test_the_time_message_gives_the_contact_and_the_first_bad_time() -> None:
    c = contact(1.0, 2.0, 1.0, 0.0, stiffness=10.0, restitution=0.5)
    after = math.nextafter(c.duration, math.inf)
    for method in (c.overlap, c.force, c.velocities, c.displacements, c.energies):
        with pytest.raises(ValueError) as raised:
            method(np.array([0.0, c.duration, after]))
        assert str(raised.value) == (
            f"t must be in [0, duration] = [0, {c.duration!r}] s (the time since the first "
            "touch; before and after the contact the bodies move freely at u1, u2 and v1, v2), "
            f"got {after!r} at index 2"
        )


def test_a_contact_made_directly_checks_its_damping_ratio_and_its_bodies() -> None:
    with pytest.raises(ValueError, match=r"^damping_ratio must be in \[0, 1\] .* overdamped"):
        Contact(1.0, 2.0, 1.0, 0.0, 10.0, 1.5)
    with pytest.raises(ValueError, match=r"^damping_ratio must be in \[0, 1\] .*, got nan$"):
        Contact(1.0, 2.0, 1.0, 0.0, 10.0, math.nan)
    with pytest.raises(ValueError, match=r"^m2 must be finite and > 0"):
        Contact(1.0, -2.0, 1.0, 0.0, 10.0, 0.5)
    with pytest.raises(TypeError, match=r"^m1 must be a single number here .* shape \(2,\)"):
        contact(np.array([1.0, 2.0]), 1.0, 1.0, 0.0, stiffness=1.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"^stiffness must be a real number, got str"):
        contact(1.0, 1.0, 1.0, 0.0, stiffness="stiff")  # type: ignore[arg-type]


def test_scales_beyond_the_float_range_are_refused() -> None:
    with pytest.raises(ValueError, match=r"^m1, m2, u1, u2 and stiffness must give a contact "
                       r"whose scales .* got m1=1e-300, m2=1e-300, u1=1\.0, u2=0\.0, "
                       r"stiffness=1e\+300$"):
        contact(1e-300, 1e-300, 1.0, 0.0, stiffness=1e300)


def test_the_search_for_the_damping_says_when_its_bound_is_hit() -> None:
    with pytest.raises(RuntimeError, match=r"not found in max_iterations=1 steps .* raise "
                       r"max_iterations or tol$"):
        contact(1.0, 2.0, 1.0, 0.0, stiffness=10.0, restitution=0.5, max_iterations=1)
    # A looser tolerance stops sooner and is still close.
    loose = contact(1.0, 2.0, 1.0, 0.0, stiffness=10.0, restitution=0.5, tol=1e-3)
    assert loose.restitution == pytest.approx(0.5, abs=1e-5)


def test_the_contact_needs_no_scipy_sympy_or_manim_at_run_time() -> None:
    code = (
        "import sys, collision_core\n"
        "c = collision_core.contact(1.0, 2.0, 1.0, 0.0, stiffness=10.0, restitution=0.5)\n"
        "c.energies([0.0, c.duration]); c.force(c.t_max_overlap)\n"
        "heavy = sorted(m for m in sys.modules\n"
        "               if m.split('.')[0] in ('scipy', 'sympy', 'mpmath', 'manim'))\n"
        "print(' '.join(heavy))\n"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=False, timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "", f"the contact imported {result.stdout}"
