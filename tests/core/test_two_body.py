"""The two-body collision law and its energies: exact with Fractions, on floats and on arrays.

With Fraction inputs every identity of the physics holds exactly, so these tests use ``==``:
momentum is conserved, Newton's rule holds, kinetic energy is conserved at e = 1, and the energy
functions equal the energy differences they describe.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st
from hypothesis_examples import examples

from collision_core import (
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

EXAMPLES = settings(max_examples=examples(100), deadline=None)

positive_fractions = st.fractions(min_value=Fraction(1, 1000), max_value=1000).filter(
    lambda x: x > 0
)
fraction_speeds = st.fractions(min_value=-100, max_value=100, max_denominator=10**6)
fraction_restitutions = st.fractions(min_value=0, max_value=1, max_denominator=1000)


def kinetic(m: Fraction, v: Fraction) -> Fraction:
    return m * v * v / 2


@EXAMPLES
@given(
    positive_fractions, positive_fractions, fraction_speeds, fraction_speeds, fraction_restitutions
)
@example(Fraction(1, 100), Fraction(3, 100), Fraction(5), Fraction(-5), Fraction(1))
def test_exact_inputs_conserve_momentum_and_obey_newtons_rule_exactly(
    m1: Fraction, m2: Fraction, u1: Fraction, u2: Fraction, e: Fraction
) -> None:
    v1, v2 = collide(m1, m2, u1, u2, e)
    assert isinstance(v1, Fraction) and isinstance(v2, Fraction)
    assert m1 * v1 + m2 * v2 == m1 * u1 + m2 * u2
    assert v2 - v1 == -e * (u2 - u1)
    if u1 != u2:
        assert restitution(u1, u2, v1, v2) == e


@EXAMPLES
@given(
    positive_fractions, positive_fractions, fraction_speeds, fraction_speeds, fraction_restitutions
)
def test_the_energy_lost_is_exactly_the_drop_in_kinetic_energy(
    m1: Fraction, m2: Fraction, u1: Fraction, u2: Fraction, e: Fraction
) -> None:
    v1, v2 = collide(m1, m2, u1, u2, e)
    before = kinetic(m1, u1) + kinetic(m2, u2)
    after = kinetic(m1, v1) + kinetic(m2, v2)
    assert kinetic_energy_lost(m1, m2, u1, u2, e) == before - after
    if e == 1:
        assert after == before
    if before:
        assert fractional_energy_loss(m1, m2, u1, u2, e) == (before - after) / before


@EXAMPLES
@given(positive_fractions, positive_fractions, fraction_speeds)
def test_the_transfer_fraction_is_the_energy_handed_to_a_body_at_rest(
    m1: Fraction, m2: Fraction, u1: Fraction
) -> None:
    _, v2 = collide(m1, m2, u1, Fraction(0))
    fraction = energy_transfer_fraction(m1, m2)
    assert fraction == 4 * m1 * m2 / (m1 + m2) ** 2
    if u1:
        assert fraction == kinetic(m2, v2) / kinetic(m1, u1)
    assert fraction <= 1
    assert energy_transfer_fraction(m2, m1) == fraction


def test_equal_masses_exchange_velocities_in_an_elastic_collision() -> None:
    assert collide(2.0, 2.0, 3.0, -1.0) == (-1.0, 3.0)
    assert collide(Fraction(2), Fraction(2), Fraction(3), Fraction(0)) == (0, 3)


def test_perfectly_inelastic_bodies_move_on_with_the_centre_of_mass_velocity() -> None:
    assert perfectly_inelastic(Fraction(1), Fraction(3), Fraction(4), Fraction(0)) == 1
    v1, v2 = collide(0.1, 0.7, 0.3, -0.2, 0.0)
    common = perfectly_inelastic(0.1, 0.7, 0.3, -0.2)
    assert v1.hex() == v2.hex() == common.hex()  # the documented bit-for-bit identity


@pytest.mark.parametrize("e", [0.0, 0.25, 0.5, 1.0])
def test_a_ball_on_a_floor_rebounds_with_e_times_its_speed(e: float) -> None:
    v_ball, v_floor = collide(0.2, math.inf, -3.0, 0.0, e)
    assert v_floor == 0.0
    assert v_ball == pytest.approx(3.0 * e, rel=1e-15, abs=1e-15)
    v_floor, v_ball = collide(math.inf, 0.2, 0.0, -3.0, e)
    assert v_floor == 0.0
    assert v_ball == pytest.approx(3.0 * e, rel=1e-15, abs=1e-15)


def test_a_moving_wall_keeps_its_velocity_and_returns_the_ball_in_its_own_frame() -> None:
    # In the wall's frame the ball arrives at u - U and leaves at -e (u - U).
    v_ball, v_wall = collide(Fraction(1), math.inf, Fraction(3), Fraction(-2), Fraction(1, 2))
    assert v_wall == -2
    assert v_ball == (1 + Fraction(1, 2)) * -2 - Fraction(1, 2) * 3
    assert isinstance(v_ball, Fraction) and isinstance(v_wall, Fraction)


def test_a_wall_takes_no_energy_and_a_ball_loses_one_minus_e_squared() -> None:
    assert energy_transfer_fraction(1.0, math.inf) == 0.0
    assert kinetic_energy_lost(Fraction(2), math.inf, Fraction(3), 0, Fraction(1, 2)) == (
        Fraction(1, 2) * 2 * (1 - Fraction(1, 4)) * 9
    )
    assert fractional_energy_loss(Fraction(2), math.inf, Fraction(3), 0, Fraction(1, 2)) == (
        Fraction(3, 4)
    )
    # A moving wall has infinite kinetic energy: the fraction lost is 0.
    assert fractional_energy_loss(1.0, math.inf, 1.0, -1.0, 0.5) == 0.0
    assert fractional_energy_loss(Fraction(1), math.inf, Fraction(1), Fraction(-1)) == 0


def test_float_inputs_give_python_floats_and_fractions_give_fractions() -> None:
    v1, v2 = collide(1, 2, 3, 0)
    assert type(v1) is float and type(v2) is float
    exact = collide(Fraction(1), 2.0, 3, 0)  # one Fraction makes it exact; 2.0 is exactly 2
    assert exact == (Fraction(-1), Fraction(2))
    assert all(isinstance(x, Fraction) for x in exact)
    # 0.1 is converted exactly (it is a binary fraction close to, not equal to, 1/10).
    assert collide(Fraction(1), Fraction(1), 0.1, 0)[1] == Fraction(0.1)


def test_arrays_broadcast_without_changing_the_scalar_results() -> None:
    masses = np.array([[0.5], [1.0], [2.0]])
    speeds = np.array([1.0, -2.0, 3.0, 0.0])
    v1, v2 = collide(masses, 1.0, speeds, 0.25, 0.5)
    assert v1.shape == v2.shape == (3, 4)
    assert v1.dtype == np.float64
    for i in range(3):
        for j in range(4):
            assert (v1[i, j], v2[i, j]) == collide(float(masses[i, 0]), 1.0, speeds[j], 0.25, 0.5)


def test_sequences_are_taken_as_arrays() -> None:
    v1, v2 = collide([1.0, 2.0], [2.0, 1.0], 1.0, 0.0)
    assert isinstance(v1, np.ndarray)
    np.testing.assert_allclose(v1, [-1 / 3, 1 / 3])
    np.testing.assert_allclose(v2, [2 / 3, 4 / 3])


def test_walls_in_arrays_keep_their_velocities() -> None:
    v1, v2 = collide(np.array([1.0, math.inf, 2.0]), np.array([math.inf, 1.0, 2.0]), 1.0, -1.0)
    np.testing.assert_array_equal(v1, [-3.0, 1.0, -1.0])
    np.testing.assert_array_equal(v2, [-1.0, 3.0, 1.0])


def test_masses_near_the_top_of_the_float_range_do_not_overflow() -> None:
    biggest = np.finfo(np.float64).max
    assert collide(biggest, biggest, 1.0, -1.0) == (-1.0, 1.0)
    assert energy_transfer_fraction(biggest, biggest) == 1.0


def test_the_lightest_subnormal_mass_still_moves_the_other_body() -> None:
    _, v2 = collide(5e-324, 1.0, 1.0, 0.0)
    assert v2 == 1e-323  # 2 m1 u1/(m1 + m2), exactly representable


def test_restitution_is_the_speed_of_separation_over_the_speed_of_approach() -> None:
    assert restitution(5.0, -5.0, -10.0, 0.0) == 1.0
    assert restitution(2.0, 0.0, 1.0, 1.0) == 0.0
    # The formula does not care which body is called 1.
    assert restitution(0.0, 2.0, 1.0, 1.0) == 0.0
    assert restitution(Fraction(3), Fraction(1), Fraction(1), Fraction(2)) == Fraction(1, 2)
    # Data that do not describe a physical collision are reported as they are, not clamped.
    assert restitution(1.0, 0.0, 0.0, 2.0) == 2.0
    np.testing.assert_array_equal(restitution(np.array([2.0, 4.0]), 0.0, 0.0, 1.0), [0.5, 0.25])


def test_momentum_and_kinetic_energy_of_one_body() -> None:
    assert momentum(0.01, 5.0) == 0.05
    assert momentum(Fraction(1, 100), Fraction(5)) == Fraction(1, 20)
    assert kinetic_energy(50.0, 10.0) == 2500.0
    assert kinetic_energy(Fraction(1, 3), Fraction(3)) == Fraction(3, 2)
    np.testing.assert_array_equal(kinetic_energy(2.0, np.array([1.0, -3.0])), [1.0, 9.0])


def test_impulse_and_average_force_follow_the_change_of_momentum() -> None:
    assert impulse(50.0, -10.0, 0.0) == 500.0
    assert average_force(50.0, -10.0, 0.0, 0.1) == pytest.approx(5000.0, rel=1e-15)
    assert average_force(Fraction(50), -10, 0, Fraction(1, 10)) == 5000
    # Bending the knees: ten times the stopping time, a tenth of the force.
    assert average_force(50.0, -10.0, 0.0, 1.0) == 500.0
    assert average_force(50.0, 10.0, 0.0, 0.1) < 0  # the force opposes the motion


def test_energy_beyond_the_float_range_is_inf_without_a_warning() -> None:
    with np.errstate(all="raise"):
        assert kinetic_energy_lost(np.array([1e300]), 1e300, 1e8, -1e8, 0.0)[0] == math.inf
    assert kinetic_energy_lost(1e300, 1e300, 1e8, -1e8, 0.0) == math.inf
