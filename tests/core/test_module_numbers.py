"""The lesson module's numbers, as regression tests (with the corrections of PHYSICS_NOTES.md).

Each test names the place in ``shared/seed/ncert-collisions-module.txt`` it checks. Where the
module states a limit as if it were an equality (special cases 2 and 3), the exact value for a
finite mass ratio is checked beside its limit, as the notes require a video to show them.
"""

from __future__ import annotations

import math
from fractions import Fraction

import pytest

from collision_core import (
    average_force,
    bounce_totals,
    collide,
    energy_transfer_fraction,
    fractional_energy_loss,
    impulse,
    kinetic_energy,
    landing_speed,
    rebound_height,
    restitution,
    restitution_from_heights,
)

G_MODULE = 10.0  # m/s^2, the module's value in the jumper example


def three_figures(x: float) -> float:
    return float(f"{x:.3g}")


def test_the_worked_example_gives_minus_10_and_0_metres_per_second() -> None:
    """0.01 kg at +5 m/s meets 0.03 kg at -5 m/s elastically: v1 = -10, v2 = 0 m/s."""
    assert collide(Fraction(1, 100), Fraction(3, 100), 5, -5) == (-10, 0)
    v1, v2 = collide(0.01, 0.03, 5.0, -5.0)
    assert v1 == pytest.approx(-10.0, abs=1e-14)
    assert v2 == pytest.approx(0.0, abs=1e-14)
    assert restitution(5.0, -5.0, v1, v2) == pytest.approx(1.0, rel=1e-15)


def test_a_ball_dropped_from_100_cm_that_rises_to_60_cm_has_e_0_7746() -> None:
    e = restitution_from_heights(100.0, 60.0)  # only the ratio matters: cm are fine
    assert round(e, 4) == 0.7746
    assert round(e, 2) == 0.77  # as the module rounds it
    assert e == restitution_from_heights(1.0, 0.6)
    assert rebound_height(100.0, e) == pytest.approx(60.0, rel=1e-15)  # h' = e^2 h


def test_equal_masses_exchange_velocities() -> None:
    """Special case 1: m1 = m2 gives v1 = u2 and v2 = u1 (exactly, for every pair of speeds)."""
    assert collide(Fraction(3), Fraction(3), Fraction(7), Fraction(-2)) == (-2, 7)
    assert collide(3.0, 3.0, 7.0, 0.0) == (0.0, 7.0)


@pytest.mark.parametrize("u1", [1.0, 4.0, -2.5])
def test_a_light_body_on_a_heavy_one_at_rest_rebounds_nearly_but_not_exactly_at_minus_u1(
    u1: float,
) -> None:
    """Special case 2, m2 >> m1: 0.1 kg on 10 kg gives v1 = -0.980 u1 and v2 = 0.0198 u1;
    only in the limit m2/m1 -> inf is it v1 = -u1, v2 = 0."""
    v1, v2 = collide(0.1, 10.0, u1, 0.0)
    assert three_figures(v1 / u1) == -0.980
    assert three_figures(v2 / u1) == 0.0198
    assert collide(Fraction(1, 10), Fraction(10), Fraction(1), 0) == (
        Fraction(-99, 101),
        Fraction(2, 101),
    )
    # The limit, approached as the ratio grows, and reached by a fixed wall.
    limit_v1, limit_v2 = collide(1.0, 1e12, u1, 0.0)
    assert limit_v1 / u1 == pytest.approx(-1.0, abs=1e-11)
    assert abs(limit_v2 / u1) < 1e-11
    assert collide(1.0, math.inf, u1, 0.0) == (-u1, 0.0)


@pytest.mark.parametrize("u1", [1.0, 4.0, -2.5])
def test_a_heavy_body_on_a_light_one_at_rest_sends_it_off_at_nearly_but_not_exactly_2_u1(
    u1: float,
) -> None:
    """Special case 3, m1 >> m2: 10 kg on 0.1 kg gives v1 = 0.980 u1 and v2 = 1.980 u1;
    only in the limit m1/m2 -> inf is it v1 = u1, v2 = 2 u1."""
    v1, v2 = collide(10.0, 0.1, u1, 0.0)
    assert three_figures(v1 / u1) == 0.980
    assert three_figures(v2 / u1) == 1.98
    assert collide(Fraction(10), Fraction(1, 10), Fraction(1), 0) == (
        Fraction(99, 101),
        Fraction(200, 101),
    )
    limit_v1, limit_v2 = collide(1e12, 1.0, u1, 0.0)
    assert limit_v1 / u1 == pytest.approx(1.0, abs=1e-11)
    assert limit_v2 / u1 == pytest.approx(2.0, abs=1e-11)


def test_the_jumper_who_lands_stiff_legged_feels_5000_newtons() -> None:
    """50 kg from 5 m with g = 10 m/s^2 lands at 10 m/s; stopped in 1/10 s: F = 5000 N."""
    u = -landing_speed(5.0, G_MODULE)  # downward
    assert u == -10.0
    assert impulse(50.0, u, 0.0) == 500.0
    force = average_force(50.0, u, 0.0, 0.1)
    assert force == pytest.approx(5000.0, rel=1e-15)
    assert force / (50.0 * G_MODULE) == pytest.approx(10.0, rel=1e-15)  # ten body weights
    assert average_force(50.0, u, 0.0, 1.0) == pytest.approx(force / 10, rel=1e-15)  # knees bent


@pytest.mark.parametrize(("m", "M"), [(Fraction(1, 100), Fraction(1)), (Fraction(2), Fraction(3))])
def test_the_dart_stuck_in_a_block_loses_the_fraction_M_over_m_plus_M(
    m: Fraction, M: Fraction
) -> None:
    """The example the module leaves unfinished (PHYSICS_NOTES correction 5)."""
    v = Fraction(7)
    assert fractional_energy_loss(m, M, v, 0, 0) == M / (m + M)
    V = m * v / (m + M)  # the module's common speed from momentum
    assert kinetic_energy(m + M, V) == (1 - M / (m + M)) * kinetic_energy(m, v)
    assert fractional_energy_loss(float(m), float(M), 7.0, 0.0) == pytest.approx(
        float(M / (m + M)), rel=1e-15
    )


def test_equal_masses_hand_over_all_the_energy_and_no_other_ratio_does() -> None:
    assert energy_transfer_fraction(1.0, 1.0) == 1.0
    assert energy_transfer_fraction(Fraction(5), Fraction(5)) == 1
    for ratio in (1.001, 2.0, 10.0, 100.0):
        assert energy_transfer_fraction(1.0, ratio) < 1.0
        assert energy_transfer_fraction(ratio, 1.0) == energy_transfer_fraction(1.0, ratio)
    assert energy_transfer_fraction(Fraction(10), Fraction(1, 10)) == Fraction(400, 10201)


def test_a_light_ball_dropped_on_a_heavy_one_rises_to_at_most_9_h() -> None:
    """PHYSICS_NOTES correction 4: elastic point balls, the heavy one rebounding from the floor
    first, send the light one to ((3M - m)/(M + m))^2 h, which tends to 9 h (not 3 m)."""
    h = 1.0
    u = landing_speed(h, 9.8)
    for m, M in [(0.1, 1.0), (0.01, 1.0), (1e-6, 1.0)]:
        up, _ = collide(M, math.inf, -u, 0.0)  # the heavy ball off the floor
        _, v_light = collide(M, m, up, -u)  # then the light ball, still falling, off the heavy
        rise = v_light**2 / (2 * 9.8)
        assert rise == pytest.approx(((3 * M - m) / (M + m)) ** 2 * h, rel=1e-12)
        assert rise < 9 * h
    assert rise == pytest.approx(9 * h, rel=1e-5)


def test_a_bouncing_ball_comes_to_rest_in_finite_time_and_path() -> None:
    """t0 (1 + e)/(1 - e) and h (1 + e^2)/(1 - e^2), for the module's ball (e = sqrt(0.6))."""
    e = math.sqrt(0.6)
    time_to_rest, path = bounce_totals(1.0, e, 9.8)
    t0 = math.sqrt(2 / 9.8)
    assert time_to_rest == pytest.approx(t0 * (1 + e) / (1 - e), rel=1e-15)
    assert path == pytest.approx(1.6 / 0.4, rel=1e-15)  # (1 + 0.6)/(1 - 0.6) = 4 m
